/* nullspace.h - the numerical null space of a symmetric positive semi-definite matrix A,
 * found by block inverse iteration with a Cholesky factor of A (+ shift I) and Rayleigh-Ritz,
 * so that a linear solve can return the minimum-norm solution (MODEL.md: zero modes). No I/O. */
#ifndef MOTORNET_NULLSPACE_H
#define MOTORNET_NULLSPACE_H

#include "chol.h"

/* y = A x for vectors of n entries; must leave y zero on the degrees of freedom the factor
 * holds fixed, whatever x holds there. */
typedef void (*nullspace_mul)(void *ctx, double *x, double *y);

enum {
    NULLSPACE_BLOCK = 16, /* vectors per block */
    NULLSPACE_ITERS = 3   /* inverse iterations per block */
};

/* Finds an orthonormal basis (m vectors of n entries, *z, malloc'd, NULL when m = 0) of the
 * eigenvectors of A whose Rayleigh quotient is below tol in magnitude: blocks of NULLSPACE_BLOCK
 * vectors (the first one `start` minus what was found before, the others a fixed pseudo-random
 * sequence, zero on the held degrees of freedom), NULLSPACE_ITERS solves with M each,
 * Rayleigh-Ritz with A; the Ritz vectors with |quotient| < tol are kept, and a new block
 * (orthogonal to them) follows while every Ritz value of a block was null and m < max_modes. M
 * factors A + shift I, 0 <= shift << the smallest eigenvalue kept. Deterministic. Returns 0, or -1
 * on allocation failure (then *z is NULL, *m 0). */
int nullspace_find(int n, nullspace_mul mul, void *ctx, chol *M, const double *start, double tol,
                   int max_modes, double **z, int *m);

#endif
