-- motornet results store, schema version 9: what ended the main relaxation of a done
-- realization (relax.g_rtol, docs/ACCURACY.md): 'ftol' (max force <= relax.ftol) or 'G' (the
-- stopping rule on G: the shear modulus agreed within g_rtol between two tolerances of the
-- ladder 1e-6, 1e-7, ... ftol), and the tolerance it reached (stop_ftol: ftol, or the rung).
-- NULL for the rows written before this version (they all relaxed to ftol) and for rows not
-- done.
ALTER TABLE realizations ADD COLUMN stop_rule TEXT;
ALTER TABLE realizations ADD COLUMN stop_ftol REAL;
