-- motornet results store, schema version 8: the paired ratios of a realization against its
-- motor-free twin (the same network and noise: common random numbers make them pairs), and
-- per point their robust summaries. G/G0 and Gamma/Gamma0 are skewed across networks (a few
-- networks can carry a mean), so the median and the geometric mean exp(mean ln) stand beside
-- the plain mean; the bootstrap interval of the median is tools/robust_ratio.py's.

-- Per done realization stable to shear (as in point_summary) with motors: G / G0 and
-- Gamma / Gamma0, and their natural logs (NULL where a ratio is not positive or not measured).
CREATE VIEW realization_ratio AS
SELECT r.point_id, r.id AS realization_id, r.idx,
       s.G / s.G0 AS G_G0, s.Gamma / s.Gamma0 AS Gamma_Gamma0,
       CASE WHEN s.G / s.G0 > 0 THEN ln(s.G / s.G0) END AS ln_G_G0,
       CASE WHEN s.Gamma / s.Gamma0 > 0 THEN ln(s.Gamma / s.Gamma0) END AS ln_Gamma_Gamma0
FROM realizations r JOIN results s ON s.realization_id = r.id JOIN points p ON p.id = r.point_id
WHERE r.status = 'done' AND coalesce(s.shear_unstable, 0) = 0 AND p.rho_m > 0;

-- Per point with motors, for each ratio: n (the realizations with the ratio), the mean, its
-- standard error, the median (the middle value, or the mean of the two middle ones) and the
-- geometric mean exp(mean ln) over the realizations whose ratio is positive (n_ln of them).
CREATE VIEW ratio_summary AS
WITH x AS (
    SELECT point_id, 'G' AS q, G_G0 AS x, ln_G_G0 AS lx FROM realization_ratio
    WHERE G_G0 IS NOT NULL
    UNION ALL
    SELECT point_id, 'Gamma', Gamma_Gamma0, ln_Gamma_Gamma0 FROM realization_ratio
    WHERE Gamma_Gamma0 IS NOT NULL
), o AS (
    SELECT x.*, row_number() OVER w AS k, count(*) OVER w AS n, avg(x) OVER w AS mean
    FROM x WINDOW w AS (PARTITION BY point_id, q ORDER BY x
                        ROWS BETWEEN UNBOUNDED PRECEDING AND UNBOUNDED FOLLOWING)
), s AS (
    SELECT point_id, q, n, mean,
           CASE WHEN n > 1 THEN sqrt(sum((x - mean) * (x - mean)) / (n - 1) / n) END AS se,
           avg(CASE WHEN k IN ((n + 1) / 2, (n + 2) / 2) THEN x END) AS median,
           exp(avg(lx)) AS geo, count(lx) AS n_ln
    FROM o GROUP BY point_id, q
)
SELECT p.point_id, p.campaign, p.W, p.Q, p.kappa, p.rho_m, p.f0, p.sigma_m, p.motor,
       p.motor_span, p.n_sub, p.settings,
       g.n AS n_G, g.mean AS G_G0_mean, g.se AS G_G0_se, g.median AS G_G0_median,
       g.geo AS G_G0_geo, g.n_ln AS n_G_ln,
       a.n AS n_Gamma, a.mean AS Gamma_Gamma0_mean, a.se AS Gamma_Gamma0_se,
       a.median AS Gamma_Gamma0_median, a.geo AS Gamma_Gamma0_geo, a.n_ln AS n_Gamma_ln
FROM point_summary p
LEFT JOIN s g ON g.point_id = p.point_id AND g.q = 'G'
LEFT JOIN s a ON a.point_id = p.point_id AND a.q = 'Gamma'
WHERE p.rho_m > 0;
