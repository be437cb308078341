/* nullspace.h - the numerical null space of a symmetric positive semi-definite matrix A,
 * found by block inverse iteration with a Cholesky factor of A (+ shift I) and Rayleigh-Ritz,
 * so that a linear solve can return the minimum-norm solution (MODEL.md: zero modes). No I/O. */
#ifndef MOTORNET_NULLSPACE_H
#define MOTORNET_NULLSPACE_H

#include "chol.h"

/* y = A x for vectors of n entries. */
typedef void (*nullspace_mul)(void *ctx, double *x, double *y);

enum {
    NULLSPACE_BLOCK = 16, /* vectors per block */
    NULLSPACE_ITERS = 3   /* inverse iterations per block */
};

/* Finds an orthonormal basis (m vectors of n entries, *z, malloc'd, NULL when m = 0) of the
 * eigenvectors of A whose Rayleigh quotient is below tol in magnitude, orthogonal to the
 * n_known orthonormal vectors `known` (null directions the caller already knows). Blocks of
 * NULLSPACE_BLOCK vectors (the first `start`, the others a fixed pseudo-random sequence), kept
 * orthogonal to `known` and to the modes found so far, get NULLSPACE_ITERS solves with M
 * each, then Rayleigh-Ritz with A: the Ritz vectors with |quotient| < tol are kept, and a new
 * block follows while every Ritz value of a block was null and m < max_modes. M is a factor
 * for which chol_solve(M, x) = A^+ x plus a combination of `known` whenever x is orthogonal
 * to them: e.g. A (+ shift I, shift << the smallest eigenvalue kept) with degrees of freedom
 * pinned to remove exactly the `known` directions (the eigenvectors are then A's own, not
 * those of the pinned A, which differ by O(quotient / gap) for a mode that is only nearly
 * null). Deterministic. Returns 0, or -1 on allocation failure (then *z is NULL, *m 0). */
int nullspace_find(int n, nullspace_mul mul, void *ctx, chol *M, const double *start,
                   const double *known, int n_known, double tol, int max_modes, double **z, int *m);

#endif
