-- motornet results store, schema version 6: how many relaxations of a done realization fell
-- back to newton (relax.fallback, docs/PERFORMANCE.md): a relaxation by another method that
-- stopped on its budget (max_iter, no_progress) goes on with newton from the state it reached.
-- 0 where none did; NULL for the rows written before this version (no fallback existed then).
ALTER TABLE realizations ADD COLUMN relax_fallback INTEGER;
