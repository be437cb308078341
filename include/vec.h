/* vec.h - the dense vector helpers the core's numerics share. No I/O. */
#ifndef MOTORNET_VEC_H
#define MOTORNET_VEC_H

/* a . b over n doubles, summed in index order (deterministic). */
static inline double vec_dot(int n, const double *a, const double *b)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}

#endif
