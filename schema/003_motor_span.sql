-- motornet results store, schema version 3: the motor span (MODEL.md "Motor span"). A point
-- says which two crosslinks its motors join: 'segment' (one lattice segment, the only span
-- before this version, so every existing point is one) or 'strand' (consecutive crosslinks
-- of a filament, m >= 1 segments). A result gives the mean span of its motors and the folded
-- fraction (|r_ij| < 0.3 m l0) by span length.
ALTER TABLE points ADD COLUMN motor_span TEXT NOT NULL DEFAULT 'segment'
    CHECK (motor_span IN ('segment', 'strand'));

ALTER TABLE results ADD COLUMN motor_length_mean REAL;  -- mean m of the motors, in l0
ALTER TABLE results ADD COLUMN folded_m1 REAL;          -- folded fraction among m = 1 motors
ALTER TABLE results ADD COLUMN folded_m2 REAL;          -- ... m = 2 (NULL: no such motor)
ALTER TABLE results ADD COLUMN folded_m3 REAL;
ALTER TABLE results ADD COLUMN folded_m4 REAL;          -- ... m >= 4

-- point_summary as in version 1, with the span beside the motor model.
DROP VIEW point_summary;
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
       m.sigma_c, CASE WHEN m.nS > 1 THEN sqrt(v.sS / (m.nS - 1) / m.nS) END AS sigma_c_se,
       p.motor_span
FROM points p
JOIN campaigns c ON c.id = p.campaign_id
LEFT JOIN m ON m.point_id = p.id
LEFT JOIN v ON v.point_id = p.id;
