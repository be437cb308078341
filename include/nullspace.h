/* nullspace.h - the null directions of a symmetric positive semi-definite matrix A that a
 * right-hand side b reaches, found by shift-invert Krylov and Rayleigh-Ritz with a Cholesky
 * factor of A + shift I, so that a linear solve can return the minimum-norm solution
 * (docs/MODEL.md: zero modes). No I/O. */
#ifndef MOTORNET_NULLSPACE_H
#define MOTORNET_NULLSPACE_H

#include "chol.h"

/* y = A x for vectors of n entries. */
typedef void (*nullspace_mul)(void *ctx, double *x, double *y);

enum {
    NULLSPACE_MAX_KRYLOV = 24, /* Krylov vectors at most */
    NULLSPACE_PATIENCE = 3     /* Krylov vectors without a new null Ritz vector before stopping */
};

/* Finds an orthonormal basis (m vectors of n entries, *z, malloc'd, NULL when m = 0) of the
 * null directions of A (|Rayleigh quotient| below tol) that b reaches: those of the Krylov
 * space span{M^-1 b, M^-2 b, ...}, orthogonal to the n_known orthonormal vectors `known`
 * (null directions the caller already knows). A null mode orthogonal to b (and to every M^-k b) is not found: it changes no solution of
 * A x = b that starts from b's Krylov space. M is a factor for which chol_solve(M, x) is
 * (A + shift)^-1 x plus a combination of `known` whenever x is orthogonal to them (shift at
 * the null threshold, well below the smallest eigenvalue kept): e.g. A + shift I with degrees
 * of freedom pinned to remove exactly the `known` directions. *solves counts the solves with M
 * (added to). Deterministic. Returns 0, or -1 on failure (then *z is NULL, *m 0). */
int nullspace_find(int n, nullspace_mul mul, void *ctx, chol *M, const double *b,
                   const double *known, int n_known, double tol, double **z, int *m,
                   long *solves);

#endif
