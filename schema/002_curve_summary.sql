-- motornet results store, schema version 2: the mean strain ramp of each point, the usual
-- question about curves.

-- Per point and ramp step: the mean gamma, sigma, K over its done realizations.
CREATE VIEW curve_summary AS
SELECT r.point_id, cu.step, count(*) AS n,
       avg(cu.gamma) AS gamma, avg(cu.sigma) AS sigma, avg(cu.K) AS K,
       avg(cu.energy) AS energy, avg(cu.bend_fraction) AS bend_fraction
FROM curves cu
JOIN realizations r ON r.id = cu.realization_id
WHERE r.status = 'done'
GROUP BY r.point_id, cu.step;
