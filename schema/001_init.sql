-- motornet results store, schema version 1: campaigns, their grid points, the realizations
-- of each point with their run state, one row of results per done realization, the strain
-- ramps, and the per-point summary. Applied by the program (src/app/store.c) inside one
-- transaction that also sets PRAGMA user_version = 1; docs/STORE.md describes it.

-- A campaign is a named job; resubmitting its job file adds only what is new.
CREATE TABLE campaigns (
    id           INTEGER PRIMARY KEY,
    name         TEXT NOT NULL UNIQUE,
    yaml         TEXT NOT NULL,               -- the latest submitted job file
    yaml_hash    TEXT NOT NULL,               -- FNV-1a 64 of yaml, hex
    seed         INTEGER NOT NULL,            -- campaign seed (realization seeds derive from it)
    code_version TEXT NOT NULL,
    created      TEXT NOT NULL                -- UTC, ISO 8601
) STRICT;

-- Every distinct job file submitted under a campaign (the first one included).
CREATE TABLE submissions (
    id                 INTEGER PRIMARY KEY,
    campaign_id        INTEGER NOT NULL REFERENCES campaigns(id),
    yaml               TEXT NOT NULL,
    yaml_hash          TEXT NOT NULL,
    code_version       TEXT NOT NULL,
    submitted          TEXT NOT NULL,
    new_points         INTEGER NOT NULL,
    new_realizations   INTEGER NOT NULL,
    UNIQUE (campaign_id, yaml_hash)
) STRICT;

-- A grid point: the parameters that define its results, unique by the hash of their
-- canonical text (sorted keys, shortest round-trip floats).
CREATE TABLE points (
    id          INTEGER PRIMARY KEY,
    campaign_id INTEGER NOT NULL REFERENCES campaigns(id),
    hash        TEXT NOT NULL,                -- FNV-1a 64 of canonical, hex
    W           INTEGER NOT NULL,
    Q           REAL NOT NULL,
    kappa       REAL NOT NULL,
    rho_m       REAL NOT NULL,
    f0          REAL NOT NULL,
    sigma_m     REAL NOT NULL,                -- motor stress rho_m * f0 (mu / l0)
    motor       TEXT NOT NULL CHECK (motor IN ('dipole', 'restlength')),
    n_sub       INTEGER NOT NULL,
    settings    TEXT NOT NULL,                -- measurements and relaxer settings, JSON
    canonical   TEXT NOT NULL,
    UNIQUE (campaign_id, hash)
) STRICT;

-- One realization of a point: its seed and its run state.
CREATE TABLE realizations (
    id          INTEGER PRIMARY KEY,
    point_id    INTEGER NOT NULL REFERENCES points(id),
    idx         INTEGER NOT NULL,             -- 0 .. realizations - 1
    seed        INTEGER NOT NULL,
    status      TEXT NOT NULL DEFAULT 'pending'
                CHECK (status IN ('pending', 'running', 'done', 'failed')),
    attempts    INTEGER NOT NULL DEFAULT 0,   -- times claimed (a clean interruption gives it back)
    error       TEXT,                         -- last failure
    runner      TEXT,                         -- host:pid of the claiming runner
    started     TEXT,
    finished    TEXT,
    wall_s      REAL,
    iterations  INTEGER,
    n_nodes     INTEGER,
    n_bonds     INTEGER,
    stop_reason TEXT,
    UNIQUE (point_id, idx)
) STRICT;
CREATE INDEX realizations_by_status ON realizations (status, idx, point_id);

-- The measurements of a done realization (NULL where not measured).
CREATE TABLE results (
    realization_id  INTEGER PRIMARY KEY REFERENCES realizations(id),
    G               REAL,                     -- linear shear modulus (exact linear response)
    G_fd            REAL,                     -- the same by finite differences
    G0              REAL,                     -- the same network without motors
    G_aff           REAL,                     -- affine reference
    Gamma           REAL,                     -- non-affinity
    sigma_c         REAL,                     -- critical stress (ramp)
    energy          REAL,                     -- total energy of the relaxed state
    e_stretch       REAL,
    e_bend          REAL,
    e_motor         REAL,
    bend_fraction   REAL,                     -- e_bend / (e_stretch + e_bend)
    sigma0          REAL,                     -- xy stress of the relaxed state
    max_force       REAL,
    converged       INTEGER NOT NULL,
    folded_fraction REAL,
    n_crosslinks    INTEGER,
    n_motors        INTEGER,
    n_filaments     INTEGER,
    maxwell         INTEGER,
    evaluations     INTEGER
) STRICT;

-- The strain ramp of a realization, one row per step.
CREATE TABLE curves (
    realization_id INTEGER NOT NULL REFERENCES realizations(id),
    step           INTEGER NOT NULL,
    gamma          REAL NOT NULL,
    sigma          REAL,
    K              REAL,
    energy         REAL,
    bend_fraction  REAL,
    PRIMARY KEY (realization_id, step)
) STRICT, WITHOUT ROWID;

-- Per point: its parameters, the number of done realizations, and mean and standard error
-- of G, G/G0 (per realization, on common networks), Gamma and sigma_c.
CREATE VIEW point_summary AS
WITH d AS (
    SELECT r.point_id, s.G, s.G / s.G0 AS G_G0, s.Gamma, s.sigma_c
    FROM realizations r JOIN results s ON s.realization_id = r.id
    WHERE r.status = 'done'
), m AS (
    SELECT point_id, count(*) AS n,
           count(G) AS nG, avg(G) AS G, count(G_G0) AS nR, avg(G_G0) AS G_G0,
           count(Gamma) AS nA, avg(Gamma) AS Gamma, count(sigma_c) AS nS, avg(sigma_c) AS sigma_c
    FROM d GROUP BY point_id
), v AS (
    SELECT d.point_id,
           sum((d.G - m.G) * (d.G - m.G)) AS sG,
           sum((d.G_G0 - m.G_G0) * (d.G_G0 - m.G_G0)) AS sR,
           sum((d.Gamma - m.Gamma) * (d.Gamma - m.Gamma)) AS sA,
           sum((d.sigma_c - m.sigma_c) * (d.sigma_c - m.sigma_c)) AS sS
    FROM d JOIN m ON m.point_id = d.point_id GROUP BY d.point_id
)
SELECT p.id AS point_id, p.campaign_id, c.name AS campaign, p.hash,
       p.W, p.Q, p.kappa, p.rho_m, p.f0, p.sigma_m, p.motor, p.n_sub,
       coalesce(m.n, 0) AS n,
       m.G, CASE WHEN m.nG > 1 THEN sqrt(v.sG / (m.nG - 1) / m.nG) END AS G_se,
       m.G_G0, CASE WHEN m.nR > 1 THEN sqrt(v.sR / (m.nR - 1) / m.nR) END AS G_G0_se,
       m.Gamma, CASE WHEN m.nA > 1 THEN sqrt(v.sA / (m.nA - 1) / m.nA) END AS Gamma_se,
       m.sigma_c, CASE WHEN m.nS > 1 THEN sqrt(v.sS / (m.nS - 1) / m.nS) END AS sigma_c_se
FROM points p
JOIN campaigns c ON c.id = p.campaign_id
LEFT JOIN m ON m.point_id = p.id
LEFT JOIN v ON v.point_id = p.id;
