/* realize_checks.h - what test_realize.c, test_realize_extreme.c, test_realize_grule.c and
 * test_realize_default.c share: realize_params at the tolerances those tests assert, motors on
 * them, a realize_run that must succeed, the minimum check at a stop tolerance, and the sanity
 * of every number of its result. The functions are static inline, as in testutil.h, so that a
 * file using only some of them compiles without unused-function warnings. */
#ifndef MOTORNET_REALIZE_CHECKS_H
#define MOTORNET_REALIZE_CHECKS_H

#include "testutil.h"

#include <math.h>
#include <string.h>

#include "measure.h"
#include "net.h"
#include "realize.h"

static inline realize_params params(int W, double Q, double kappa, uint64_t seed)
{
    realize_params p;
    realize_params_default(&p);
    p.net.W = W;
    p.net.Q = Q;
    p.net.kappa = kappa;
    p.net.seed = seed;
    p.net.span = MOTOR_SPAN_SEGMENT; /* the motors these checks were measured with; strand
                                        checks set their span */
    /* The tolerances asserted below (G_fd vs G to 1e-5, methods agreeing to 1e-6, G >= 0 of
     * near-floppy networks) are those of ftol 1e-10, the `accurate` preset; the default 1e-9
     * is set for the force floor of folded dipoles (docs/ACCURACY.md). */
    p.ftol = 1e-10;
    p.g_rtol = 0;                                         /* the accurate preset's: to ftol */
    snprintf(p.method, sizeof p.method, "%s", "newton"); /* the accurate preset's relaxer */
    return p;
}

static inline void with_motors(realize_params *p, motor_model m, double rho_m, double f0)
{
    p->net.motor = m;
    p->net.rho_m = rho_m;
    p->net.f0 = f0;
}

/* |a - b| / |b|. */
static inline double rel(double a, double b)
{
    return fabs(a - b) / fabs(b);
}

/* 1 if pos is a verified minimum of p's network at the tolerance ftol it was relaxed to, by
 * realize's own check (realize.c minimum_tol: ftol, floored at the Hessian's rounding). */
static inline int is_minimum_at(const realize_params *p, const double *pos, double ftol)
{
    char err[256];
    net *n = net_build(&p->net, err, sizeof err);
    assert_non_null(n);
    int ok = measure_is_minimum(n, pos, 0, fmax(ftol, 1e-12 * n->mu / n->s));
    net_free(n);
    return ok;
}

static inline void run(const realize_params *p, realize_result *r)
{
    char err[256] = "";
    int rc = realize_run(p, r, err, sizeof err);
    if (rc != 0)
        print_error("realize_run failed: %s\n", err);
    assert_int_equal(rc, 0);
}

/* Every number of a result is finite or NAN-where-not-measured, never NaN where measured. */
static inline void assert_sane(const realize_params *p, const realize_result *r)
{
    assert_true(isfinite(r->e.total) && isfinite(r->e.sigma) && isfinite(r->max_force));
    assert_true(isfinite(r->folded_fraction));
    assert_true(r->stop_reason[0] != '\0');
    if (r->converged)
        assert_string_equal(r->stop_reason, "converged");
    else
        assert_true(strcmp(r->stop_reason, "converged") != 0);
    if ((p->measure & MEASURE_LINEAR) && realize_stalled(p, r)) {
        /* a stall far above ftol is no equilibrium: nothing is measured after it (G itself
         * is, if the state converged and a later relaxation stalled) */
        assert_true(isnan(r->G0) && (p->fd_dgamma == 0 || isnan(r->G_fd)));
    } else if (p->measure & MEASURE_LINEAR) {
        assert_true(isfinite(r->G) && isfinite(r->G0) && isfinite(r->G_aff));
        if (p->fd_dgamma > 0)
            assert_true(isfinite(r->G_fd));
    }
    for (int k = 0; k < r->n_curve; k++) {
        const curve_point *c = &r->curve[k];
        assert_true(isfinite(c->gamma) && isfinite(c->sigma) && isfinite(c->K) &&
                    isfinite(c->energy) && isfinite(c->bend_fraction));
    }
    for (int i = 0; i < 2 * r->n_nodes; i++)
        assert_true(isfinite(r->pos[i]));
}

#endif
