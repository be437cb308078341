-- motornet results store, schema version 4: realizations unstable to shear (G < 0) are
-- marked and left out of the point means; the motor-free twin's Gamma; the active views of
-- docs/REPRODUCTION.md as views of the store.

-- 1 when G < 0: the relaxed state is unstable to shear (kept, but not averaged).
ALTER TABLE results ADD COLUMN shear_unstable INTEGER;
-- Gamma of the motor-free twin (the network of G0), NULL where nonaffine is not measured.
ALTER TABLE results ADD COLUMN Gamma0 REAL;
UPDATE results SET shear_unstable = (G < 0) WHERE G IS NOT NULL;

-- Per point: its parameters (with the motor span of version 3) and settings, the number of done realizations n, how many of
-- them are unstable to shear (n_unstable), and over the stable ones (G >= 0 or G not
-- measured) the mean and standard error of G, G/G0 (per realization, on common networks),
-- Gamma and sigma_c, and the means of the motor-free twin's G0 and Gamma0.
DROP VIEW point_summary;
CREATE VIEW point_summary AS
WITH d AS (
    SELECT r.point_id, s.G, s.G / s.G0 AS G_G0, s.Gamma, s.sigma_c, s.G0, s.Gamma0
    FROM realizations r JOIN results s ON s.realization_id = r.id
    WHERE r.status = 'done' AND coalesce(s.shear_unstable, 0) = 0
), u AS (
    SELECT r.point_id, count(*) AS n, total(s.shear_unstable = 1) AS n_unstable
    FROM realizations r JOIN results s ON s.realization_id = r.id
    WHERE r.status = 'done' GROUP BY r.point_id
), m AS (
    SELECT point_id,
           count(G) AS nG, avg(G) AS G, count(G_G0) AS nR, avg(G_G0) AS G_G0,
           count(Gamma) AS nA, avg(Gamma) AS Gamma, count(sigma_c) AS nS, avg(sigma_c) AS sigma_c,
           avg(G0) AS G0, avg(Gamma0) AS Gamma0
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
       p.W, p.Q, p.kappa, p.rho_m, p.f0, p.sigma_m, p.motor, p.n_sub, p.settings,
       coalesce(u.n, 0) AS n, CAST(coalesce(u.n_unstable, 0) AS INTEGER) AS n_unstable,
       m.G, CASE WHEN m.nG > 1 THEN sqrt(v.sG / (m.nG - 1) / m.nG) END AS G_se,
       m.G_G0, CASE WHEN m.nR > 1 THEN sqrt(v.sR / (m.nR - 1) / m.nR) END AS G_G0_se,
       m.Gamma, CASE WHEN m.nA > 1 THEN sqrt(v.sA / (m.nA - 1) / m.nA) END AS Gamma_se,
       m.sigma_c, CASE WHEN m.nS > 1 THEN sqrt(v.sS / (m.nS - 1) / m.nS) END AS sigma_c_se,
       p.motor_span, m.G0, m.Gamma0
FROM points p
JOIN campaigns c ON c.id = p.campaign_id
LEFT JOIN u ON u.point_id = p.id
LEFT JOIN m ON m.point_id = p.id
LEFT JOIN v ON v.point_id = p.id;

-- The active points (docs/REPRODUCTION.md): per point with motors, the point_summary means
-- with the mean folded fraction of its motors (stable realizations) and the number of
-- realizations with G < 0 (n_negative, the point's n_unstable).
CREATE VIEW act AS
SELECT p.campaign, p.motor, p.n_sub, p.Q, p.kappa, p.rho_m, p.f0, p.sigma_m, p.n, p.G, p.G_se,
       p.G_G0, p.G_G0_se, p.Gamma, p.Gamma_se,
       (SELECT avg(s.folded_fraction) FROM realizations r JOIN results s ON s.realization_id = r.id
        WHERE r.point_id = p.point_id AND r.status = 'done'
          AND coalesce(s.shear_unstable, 0) = 0) AS folded,
       p.n_unstable AS n_negative
FROM point_summary p WHERE p.rho_m > 0;

-- sigma_c of every active series (campaign, motor, n_sub, Q, kappa, rho_M): the first sigma_M
-- at which the mean G/G0 reaches 2, interpolated linearly in ln(G/G0) vs ln(sigma_M) between
-- the last point below 2 and the first at or above (tools/plot_figures.py does the same);
-- no row if the first point is already at or above 2.
CREATE VIEW active_sigma_c AS
WITH o AS (SELECT act.*,
             lag(sigma_m) OVER w AS s1, lag(G_G0) OVER w AS r1,
             row_number() OVER w AS k
           FROM act WINDOW w AS (PARTITION BY campaign, motor, n_sub, Q, kappa, rho_m
                                 ORDER BY sigma_m)),
first AS (SELECT campaign, motor, n_sub, Q, kappa, rho_m, min(k) AS k FROM o WHERE G_G0 >= 2
          GROUP BY campaign, motor, n_sub, Q, kappa, rho_m)
SELECT o.campaign, o.motor, o.n_sub, o.Q, o.kappa, o.rho_m,
       CASE WHEN o.k > 1 THEN exp(ln(o.s1) + (ln(2) - ln(o.r1)) * (ln(o.sigma_m) - ln(o.s1))
                                  / (ln(o.G_G0) - ln(o.r1))) END AS sigma_c,
       CASE WHEN o.k > 1 THEN exp(ln(o.s1) + (ln(2) - ln(o.r1)) * (ln(o.sigma_m) - ln(o.s1))
                                  / (ln(o.G_G0) - ln(o.r1))) / o.rho_m END AS f0_c
FROM o JOIN first f USING (campaign, motor, n_sub, Q, kappa, rho_m) WHERE o.k = f.k AND o.k > 1;
