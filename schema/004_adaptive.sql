-- motornet results store, schema version 4: the realizations rule of each campaign, as last
-- submitted: a fixed count, or an adaptive rule (docs/ADAPTIVE.md).
-- A campaign of an older store has no row here: it is a fixed count.

CREATE TABLE campaign_rules (
    campaign_id INTEGER PRIMARY KEY REFERENCES campaigns(id),
    adaptive    INTEGER NOT NULL CHECK (adaptive IN (0, 1)),
    min         INTEGER NOT NULL,             -- realizations per point at submission
    max         INTEGER NOT NULL,             -- at most (= min for a fixed count)
    batch       INTEGER NOT NULL,             -- realizations added at a time
    target      REAL,                         -- relative s.e. of the mean to reach (adaptive)
    quantity    TEXT                          -- of what (the rule's `of`; adaptive)
                CHECK (quantity IN ('G', 'G_G0', 'Gamma', 'sigma_c'))
) STRICT;
