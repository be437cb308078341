/* linesearch.h - one line search for every relaxer: Hager-Zhang (2005, 2006) bracketing
 * with secant^2 steps, stopping at a strong-Wolfe point, exact or "approximate" (HZ's energy
 * slack: near a minimum energy differences drown in rounding while the directional
 * derivative stays accurate, so the decrease test then trusts the derivative). */
#ifndef MOTORNET_LINESEARCH_H
#define MOTORNET_LINESEARCH_H

/* phi(alpha) = E(x + alpha d); fills *dphi = dE/dalpha. Non-finite values are allowed: the
 * search treats them as "too far" and shrinks the step. */
typedef double (*linesearch_fn)(void *ctx, double alpha, double *dphi);

typedef struct {
    double c1;    /* sufficient decrease: phi(a) <= phi(0) + c1 a phi'(0) */
    double c2;    /* curvature: |phi'(a)| <= c2 |phi'(0)| (small for CG, 0.9 quasi-Newton) */
    double eps;   /* approximate decrease: phi(a) <= phi(0) + eps |phi(0)| */
    int max_eval; /* evaluations per search: the search always ends */
} linesearch_params;

/* The values every relaxer uses, not tuned per problem. c2 = 0.03 (not the textbook 0.1):
 * CG on ill-conditioned quadratics needs near-exact steps to stay conjugate; measured in
 * test_relax, 0.1 costs 1.7x the evaluations at condition 1e6, 0.01 costs more on folds. */
static inline linesearch_params linesearch_defaults(void)
{
    linesearch_params p = {1e-4, 0.03, 1e-10, 50};
    return p;
}

typedef enum {
    LINESEARCH_OK = 0,     /* alpha satisfies strong Wolfe (exact or approximate) */
    LINESEARCH_NO_WOLFE,   /* budget or bracket used up; alpha is the lowest phi found, with
                              phi <= phi(0) + eps |phi(0)| */
    LINESEARCH_FAILED,     /* no acceptable point at all: alpha = 0 */
    LINESEARCH_NOT_FINITE, /* every trial was NaN or inf: alpha = 0 */
    LINESEARCH_BAD_INPUT   /* phi(0) not finite, phi'(0) >= 0, or alpha0 <= 0 */
} linesearch_status;

typedef struct {
    double alpha, phi, dphi; /* the returned point */
    int evaluations;         /* calls of fn */
    int is_last;             /* 1 if alpha was the last point evaluated (caller's buffers) */
} linesearch_result;

/* Searches along d from alpha0 (> 0) given phi(0) and phi'(0) < 0. */
linesearch_status linesearch_hz(linesearch_fn fn, void *ctx, double phi0, double dphi0,
                                double alpha0, const linesearch_params *prm,
                                linesearch_result *out);

#endif
