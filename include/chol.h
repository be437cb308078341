/* chol.h - sparse Cholesky factorization (SuiteSparse CHOLMOD) of a symmetric matrix given
 * in full-pattern CSR form, with a chosen set of degrees of freedom held fixed (removed).
 * Used by the exact linear response and by the Newton relaxer. Simplicial factorization, so
 * results do not depend on BLAS threading. */
#ifndef MOTORNET_CHOL_H
#define MOTORNET_CHOL_H

typedef struct chol chol;

/* Prepares factorizations of the n x n matrix with pattern (row_ptr, col) minus the rows and
 * columns listed in pinned (n_pinned entries, any order). NULL on allocation failure. */
chol *chol_alloc(int n, const int *row_ptr, const int *col, const int *pinned, int n_pinned);
void chol_free(chol *c);

/* Factors A + shift I on the free degrees of freedom (val: the nnz values of the pattern).
 * Returns 0 on success, 1 if that matrix is not positive definite, -1 on failure. After a
 * failure at column k whose elimination subtree is small, the next calls first factor the
 * principal submatrix on that subtree and return 1 at once if it fails (the same answer,
 * for a fraction of the cost: docs/PERFORMANCE.md, "Factorizations"). */
int chol_factor(chol *c, const double *val, double shift);

/* How many of chol_factor's "not positive definite" answers came from the probe. */
long chol_probe_hits(const chol *c);

/* x = (A + shift I)^-1 b on the free degrees of freedom; x is 0 on the pinned ones. b and x
 * have n entries and may alias. Returns 0, or -1 on failure. */
int chol_solve(chol *c, const double *b, double *x);

#endif
