/* nullspace.c - block inverse iteration + Rayleigh-Ritz for the numerical null space of a
 * symmetric positive semi-definite matrix (nullspace.h). The factor M of A + shift I
 * amplifies a null direction by 1/(shift + roundoff) against 1/(lambda + shift) for an
 * eigenvalue lambda, so a few solves turn any block into (nearly) a subspace of the null
 * space when that has at least as many dimensions as the block, and into the null space plus
 * the softest other modes when it has fewer: Rayleigh-Ritz with A then tells them apart. */
#include "nullspace.h"

#include <gsl/gsl_eigen.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "vec.h"

/* The fixed pseudo-random start vectors (splitmix64): the same on every run and thread. */
static void fill_random(int n, uint64_t seed, double *x)
{
    uint64_t s = seed * 0x9E3779B97F4A7C15u;
    for (int i = 0; i < n; i++) {
        uint64_t z = (s += 0x9E3779B97F4A7C15u);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
        z ^= z >> 31;
        x[i] = (double)(z >> 11) * 0x1.0p-53 - 0.5;
    }
}

static void remove_along(int n, double *x, const double *q, int k)
{
    for (int j = 0; j < k; j++) {
        const double *qj = q + (size_t)j * n;
        double d = vec_dot(n, x, qj);
        for (int i = 0; i < n; i++)
            x[i] -= d * qj[i];
    }
}

/* Orthonormalizes the k columns of X against the m columns of Z and each other (modified
 * Gram-Schmidt, twice: "twice is enough"). A column that was (nearly) inside the span of
 * the others is replaced by a fresh pseudo-random vector passed once through M, so the block
 * keeps its rank. *seed advances with every such vector. */
static void orthonormalize(int n, double *X, int k, const double *Z, int m, chol *M, uint64_t *seed)
{
    for (int j = 0; j < k; j++) {
        double *x = X + (size_t)j * n;
        for (int attempt = 0;; attempt++) {
            double before = sqrt(vec_dot(n, x, x));
            for (int pass = 0; pass < 2; pass++) {
                remove_along(n, x, Z, m);
                remove_along(n, x, X, j);
            }
            double after = sqrt(vec_dot(n, x, x));
            if (after > 1e-10 * before || attempt == 3) {
                double s = after > 0 ? 1 / after : 0;
                for (int i = 0; i < n; i++)
                    x[i] *= s;
                break;
            }
            fill_random(n, (*seed)++, x);
            remove_along(n, x, Z, m);
            chol_solve(M, x, x);
        }
    }
}

/* Rayleigh-Ritz of A on the orthonormal block X (k columns; AX scratch): appends the Ritz
 * vectors with |Rayleigh quotient| below tol to Z (at most max_modes in all). Returns how many
 * it appended, or -1 on allocation failure. */
static int ritz_null(int n, nullspace_mul mul, void *ctx, double *X, double *AX, int k, double tol,
                     double *Z, int m, int max_modes)
{
    for (int j = 0; j < k; j++)
        mul(ctx, X + (size_t)j * n, AX + (size_t)j * n);
    gsl_matrix *T = gsl_matrix_alloc(k, k), *Y = gsl_matrix_alloc(k, k);
    gsl_vector *theta = gsl_vector_alloc(k);
    gsl_eigen_symmv_workspace *w = gsl_eigen_symmv_alloc(k);
    int found = -1;
    if (T && Y && theta && w) {
        for (int a = 0; a < k; a++)
            for (int b = 0; b <= a; b++) {
                double t = 0.5 * (vec_dot(n, X + (size_t)a * n, AX + (size_t)b * n) +
                                  vec_dot(n, X + (size_t)b * n, AX + (size_t)a * n));
                gsl_matrix_set(T, a, b, t);
                gsl_matrix_set(T, b, a, t);
            }
        gsl_eigen_symmv(T, theta, Y, w);
        gsl_eigen_symmv_sort(theta, Y, GSL_EIGEN_SORT_VAL_ASC);
        found = 0;
        for (int r = 0; r < k && m + found < max_modes; r++) {
            if (!(fabs(gsl_vector_get(theta, r)) < tol))
                continue; /* a negative curvature (not a minimum) is no null direction */
            double *z = Z + (size_t)(m + found) * n;
            memset(z, 0, sizeof(double) * n);
            for (int j = 0; j < k; j++) {
                double y = gsl_matrix_get(Y, j, r);
                const double *x = X + (size_t)j * n;
                for (int i = 0; i < n; i++)
                    z[i] += y * x[i];
            }
            double s = 1 / sqrt(vec_dot(n, z, z));
            for (int i = 0; i < n; i++)
                z[i] *= s;
            found++;
        }
    }
    gsl_eigen_symmv_free(w);
    gsl_vector_free(theta);
    gsl_matrix_free(Y);
    gsl_matrix_free(T);
    return found;
}

int nullspace_find(int n, nullspace_mul mul, void *ctx, chol *M, const double *start,
                   const double *known, int n_known, double tol, int max_modes, double **z, int *m)
{
    const int k = NULLSPACE_BLOCK;
    *z = NULL;
    *m = 0;
    /* Z holds the known directions first, then the modes found (moved to its front at the
     * end), so that every block is kept orthogonal to both. */
    double *X = malloc(sizeof(double) * 2 * (size_t)k * n);
    double *Z = malloc(sizeof(double) * (size_t)(n_known + k) * n);
    if (!X || !Z) {
        free(X);
        free(Z);
        return -1;
    }
    memcpy(Z, known, sizeof(double) * (size_t)n_known * n);
    double *AX = X + (size_t)k * n;
    uint64_t seed = 1;
    int nm = 0, rc = 0;
    for (int block = 0; nm < max_modes; block++) {
        double *Z1 = realloc(Z, sizeof(double) * (size_t)(n_known + nm + k) * n);
        if (!Z1) {
            rc = -1;
            break;
        }
        Z = Z1;
        memcpy(X, start, sizeof(double) * n);
        for (int j = 1; j < k; j++)
            fill_random(n, seed++, X + (size_t)j * n);
        orthonormalize(n, X, k, Z, n_known + nm, M, &seed);
        for (int it = 0; it < NULLSPACE_ITERS && rc == 0; it++) {
            for (int j = 0; j < k; j++)
                if (chol_solve(M, X + (size_t)j * n, X + (size_t)j * n) != 0)
                    rc = -1;
            orthonormalize(n, X, k, Z, n_known + nm, M, &seed);
        }
        int found =
            rc ? -1 : ritz_null(n, mul, ctx, X, AX, k, tol, Z + (size_t)n_known * n, nm, max_modes);
        if (found < 0) {
            rc = -1;
            break;
        }
        nm += found;
        if (found < k)
            break; /* the block reached past the null space: it is all found */
    }
    free(X);
    if (rc != 0 || nm == 0) {
        free(Z);
        return rc;
    }
    memmove(Z, Z + (size_t)n_known * n, sizeof(double) * (size_t)nm * n);
    *z = Z;
    *m = nm;
    return 0;
}
