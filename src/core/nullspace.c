/* nullspace.c - the part of the numerical null space of a symmetric positive semi-definite
 * matrix A that a right-hand side b reaches (nullspace.h), by shift-invert Krylov + Rayleigh-
 * Ritz. The factor M of A + shift I (shift at the null threshold) multiplies a null direction
 * by about 1/shift and a mode of eigenvalue lambda by 1/(lambda + shift): the null modes form
 * one tight cluster of M^-1, so the Krylov vectors M^-k b gather b's whole null component in
 * a few directions whatever the number of null modes (a cluster of equal eigenvalues acts on
 * b as one vector), and the physical modes fade from them at (shift / lambda)^k. The work is a
 * few dozen solves and O(n k^2) vector operations for k <= NULLSPACE_MAX_KRYLOV, independent
 * of how many mechanisms the network has. */
#include "nullspace.h"

#include <gsl/gsl_eigen.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vec.h"

static void remove_along(int n, double *x, const double *q, int k)
{
    for (int j = 0; j < k; j++) {
        const double *qj = q + (size_t)j * n;
        double d = vec_dot(n, x, qj);
        for (int i = 0; i < n; i++)
            x[i] -= d * qj[i];
    }
}

/* Orthogonalizes x against the k orthonormal columns of Q and the m of Z (twice: "twice is
 * enough") and normalizes it. Returns its norm after, relative to before (0: x was inside
 * their span to rounding). */
static double orthonormalize(int n, double *x, const double *Q, int k, const double *Z, int m)
{
    double before = sqrt(vec_dot(n, x, x));
    for (int pass = 0; pass < 2; pass++) {
        remove_along(n, x, Z, m);
        remove_along(n, x, Q, k);
    }
    double after = sqrt(vec_dot(n, x, x));
    if (!(after > 1e-12 * before))
        return 0;
    for (int i = 0; i < n; i++)
        x[i] /= after;
    return after / before;
}

/* Rayleigh-Ritz with T = X^T A X (k x k, row-major, X orthonormal with k columns of n): the
 * number of Ritz values below tol in magnitude and, if Z is not NULL, their Ritz vectors in
 * Z (orthonormal). Returns the count, or -1 on allocation failure. */
static int ritz_null(int n, const double *X, const double *T, int k, double tol, double *Z)
{
    gsl_matrix *S = gsl_matrix_alloc(k, k), *Y = gsl_matrix_alloc(k, k);
    gsl_vector *theta = gsl_vector_alloc(k);
    gsl_eigen_symmv_workspace *w = gsl_eigen_symmv_alloc(k);
    int found = -1;
    if (S && Y && theta && w) {
        for (int a = 0; a < k; a++)
            for (int b = 0; b < k; b++)
                gsl_matrix_set(S, a, b, T[a * k + b]);
        gsl_eigen_symmv(S, theta, Y, w);
        gsl_eigen_symmv_sort(theta, Y, GSL_EIGEN_SORT_VAL_ASC);
        found = 0;
        for (int r = 0; r < k; r++) {
            if (!(fabs(gsl_vector_get(theta, r)) < tol))
                continue; /* a negative curvature (not a minimum) is no null direction */
            if (Z) {
                double *z = Z + (size_t)found * n;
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
            }
            found++;
        }
    }
    gsl_eigen_symmv_free(w);
    gsl_vector_free(theta);
    gsl_matrix_free(Y);
    gsl_matrix_free(S);
    return found;
}

/* Adds column k of X (A x in AX) to the projected matrix T (row-major, k + 1 columns: T is
 * rewritten at the new size from the old k x k one). */
static void project_grow(int n, const double *X, const double *AX, int k, double *T)
{
    for (int a = k - 1; a >= 0; a--) /* old entries to their places in a (k+1)-wide array */
        for (int b = k - 1; b >= 0; b--)
            T[a * (k + 1) + b] = T[a * k + b];
    const double *ax = AX + (size_t)k * n;
    for (int a = 0; a <= k; a++) {
        double t = 0.5 * (vec_dot(n, X + (size_t)a * n, ax) +
                          vec_dot(n, X + (size_t)k * n, AX + (size_t)a * n));
        T[a * (k + 1) + k] = T[k * (k + 1) + a] = t;
    }
}

/* The Krylov basis X of span{M^-1 b, M^-2 b, ...} (orthonormal, orthogonal to known; AX = A X
 * and T = X^T A X alongside), grown until its number of null Ritz values has not grown for
 * NULLSPACE_PATIENCE vectors, the space is exhausted, or NULLSPACE_MAX_KRYLOV. Returns its
 * size, or -1 on failure. */
static int krylov_grow(int n, nullspace_mul mul, void *ctx, chol *M, const double *b,
                       const double *known, int n_known, double tol, double *X, double *AX,
                       double *T, long *solves)
{
    int found = 0, since = 0, k = 0;
    const double *prev = b;
    while (k < NULLSPACE_MAX_KRYLOV && since < NULLSPACE_PATIENCE) {
        double *x = X + (size_t)k * n;
        if (chol_solve(M, prev, x) != 0)
            return -1;
        ++*solves;
        if (orthonormalize(n, x, X, k, known, n_known) == 0)
            break; /* the Krylov space is exhausted: b reaches no further mode */
        mul(ctx, x, AX + (size_t)k * n);
        project_grow(n, X, AX, k, T);
        int f = ritz_null(n, X, T, ++k, tol, NULL);
        if (f < 0)
            return -1;
        since = f > found ? 0 : since + 1;
        found = f;
        prev = x;
    }
    return k;
}

int nullspace_find(int n, nullspace_mul mul, void *ctx, chol *M, const double *b,
                   const double *known, int n_known, double tol, double **z, int *m,
                   long *solves)
{
    const int kmax = NULLSPACE_MAX_KRYLOV;
    *z = NULL;
    *m = 0;
    double *X = malloc(sizeof(double) * 2 * (size_t)kmax * n);
    double *T = malloc(sizeof(double) * (size_t)kmax * kmax);
    if (!X || !T) {
        free(X);
        free(T);
        return -1;
    }
    double *AX = X + (size_t)kmax * n;
    int k = krylov_grow(n, mul, ctx, M, b, known, n_known, tol, X, AX, T, solves);
    int nm = k > 0 ? ritz_null(n, X, T, k, tol, NULL) : k;
    double *Z = nm > 0 ? malloc(sizeof(double) * (size_t)nm * n) : NULL;
    if (nm > 0 && (!Z || ritz_null(n, X, T, k, tol, Z) != nm))
        nm = -1;
    free(X);
    free(T);
    if (nm <= 0) {
        free(Z);
        return nm < 0 ? -1 : 0;
    }
    *z = Z;
    *m = nm;
    return 0;
}
