-- motornet results store, schema version 7: why a realization failed, as data; the relaxer
-- settings of every attempt; and point identities without the relaxer's budget (method,
-- max_iter, max_seconds, fallback), so a larger budget or another method retries a point
-- instead of making a new one. The rehash calls two functions of motornet (store.c):
-- motornet_point_identity(canonical) drops the budget keys from a canonical text,
-- motornet_hash(text) is its FNV-1a 64 in hex (docs/CAMPAIGNS.md, "Points and hashes").

-- Why the last attempt failed (NULL unless it did): 'retry' (another attempt may pass:
-- relax.max_seconds used up, a broken run), 'repeats' (the same at every attempt with the
-- same relaxer settings: the iteration cap, a stall above the rounding floor), 'parameter'
-- (its parameters: never tried again).
ALTER TABLE realizations ADD COLUMN failure TEXT
    CHECK (failure IN ('retry', 'repeats', 'parameter'));
-- The relaxer settings of its last attempt: {"method","max_iter","max_seconds","fallback"}.
ALTER TABLE realizations ADD COLUMN relax TEXT;

-- Older stores said the kind in the error text: it becomes the column.
UPDATE realizations SET failure = CASE
    WHEN error LIKE 'parameter error (not retried): %' THEN 'parameter'
    WHEN error LIKE '% (not retried: it fails the same way at every attempt; --retry-failed)'
        THEN 'repeats'
    ELSE 'retry' END
WHERE status = 'failed';
UPDATE realizations SET error = replace(replace(error, 'parameter error (not retried): ', ''),
    ' (not retried: it fails the same way at every attempt; --retry-failed)', '')
WHERE error IS NOT NULL;
-- An attempt before this version ran with its point's relaxer settings (the JSON of
-- canon_point_relax: the numbers keep their text).
UPDATE realizations SET relax = (SELECT json_insert(json_remove(json_extract(p.settings,
        '$.relax'), '$.ftol'), '$.fallback', 'newton')
    FROM points p WHERE p.id = realizations.point_id)
WHERE attempts > 0;

-- Every finished attempt of a realization (from this version on): the relaxer settings it
-- ran with and how it ended.
CREATE TABLE attempts (
    realization_id INTEGER NOT NULL REFERENCES realizations(id),
    attempt        INTEGER NOT NULL,          -- realizations.attempts when it ran (1, 2, ...)
    relax          TEXT NOT NULL,             -- as realizations.relax
    status         TEXT NOT NULL CHECK (status IN ('done', 'failed')),
    failure        TEXT CHECK (failure IN ('retry', 'repeats', 'parameter')),
    error          TEXT,
    wall_s         REAL,
    finished       TEXT NOT NULL,
    PRIMARY KEY (realization_id, attempt)
) STRICT, WITHOUT ROWID;

-- The identity of a point: its canonical text without the budget keys. Points of one
-- campaign that differed only in their budget share one identity: the first of them takes
-- it, the others keep their hash and text (twins, as before).
CREATE TEMP TABLE identity AS
SELECT id, campaign_id, motornet_point_identity(canonical) AS canonical FROM points;
UPDATE points SET canonical = i.canonical, hash = motornet_hash(i.canonical),
    settings = json_remove(settings, '$.relax.method', '$.relax.max_iter',
                           '$.relax.max_seconds', '$.relax.fallback')
FROM temp.identity i
WHERE i.id = points.id AND i.id = (SELECT min(k.id) FROM temp.identity k
                                   WHERE k.campaign_id = i.campaign_id
                                     AND k.canonical = i.canonical);
DROP TABLE temp.identity;
