/* vec.h - the vector and sparse-matrix helpers the core's numerics share. No I/O. */
#ifndef MOTORNET_VEC_H
#define MOTORNET_VEC_H

#include <math.h>

/* a . b over n doubles, summed in index order (deterministic). */
static inline double vec_dot(int n, const double *a, const double *b)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}

/* The largest |diagonal entry| of an n x n CSR matrix (0 if it has none): the scale of the
 * shifts and thresholds under a Hessian that has zero modes. */
static inline double csr_max_diagonal(int n, const int *row_ptr, const int *col,
                                      const double *val)
{
    double dmax = 0;
    for (int r = 0; r < n; r++)
        for (int q = row_ptr[r]; q < row_ptr[r + 1]; q++)
            if (col[q] == r)
                dmax = fmax(dmax, fabs(val[q]));
    return dmax;
}

#endif
