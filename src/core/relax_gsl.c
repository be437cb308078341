/* relax_gsl.c - GSL's multimin minimizers behind the relaxer interface, for the benchmark:
 * "gsl-cg" (conjugate_pr) and "gsl-bfgs2" (vector_bfgs2), with our stop rule, counters and
 * non-finite handling around GSL's own iteration. */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>

#include "relax_impl.h"

/* GSL's suggested values: first trial step and line-minimization tolerance. */
#define GSL_STEP 0.01
#define GSL_TOL 0.1

typedef struct {
    const relax_problem *p;
    relax_report *r;
    double *scratch; /* gradient GSL did not ask for */
} gsl_ctx;

static double wrap_f(const gsl_vector *x, void *ctx)
{
    gsl_ctx *c = ctx;
    return relax_eval(c->p, x->data, c->scratch, c->r);
}

static void wrap_df(const gsl_vector *x, void *ctx, gsl_vector *g)
{
    gsl_ctx *c = ctx;
    relax_eval(c->p, x->data, g->data, c->r);
}

static void wrap_fdf(const gsl_vector *x, void *ctx, double *f, gsl_vector *g)
{
    gsl_ctx *c = ctx;
    *f = relax_eval(c->p, x->data, g->data, c->r);
}

static relax_status gsl_run(const gsl_multimin_fdfminimizer_type *T, const relax_problem *p,
                            const relax_settings *s, double *x, relax_report *r)
{
    relax_status st = relax_begin(p, s, x, r);
    if (st != RELAX_CONTINUE)
        return st;
    double t0 = relax_now();
    int n = p->n;
    double *buf = malloc(2 * (size_t)n * sizeof *buf);
    gsl_vector *gx = gsl_vector_alloc((size_t)n);
    gsl_multimin_fdfminimizer *m = gsl_multimin_fdfminimizer_alloc(T, (size_t)n);
    if (!buf || !gx || !m) {
        free(buf);
        if (gx)
            gsl_vector_free(gx);
        if (m)
            gsl_multimin_fdfminimizer_free(m);
        return r->status = RELAX_NO_MEMORY;
    }
    double *g = buf; /* the gradient at x, the last finite iterate */
    gsl_ctx c = {p, r, buf + n};
    gsl_multimin_function_fdf fn = {wrap_f, wrap_df, wrap_fdf, (size_t)n, &c};
    memcpy(gx->data, x, (size_t)n * sizeof *x);
    gsl_multimin_fdfminimizer_set(m, &fn, gx, GSL_STEP, GSL_TOL);
    double f = m->f;
    memcpy(g, m->gradient->data, (size_t)n * sizeof *g);
    if (!relax_all_finite(n, f, g))
        st = RELAX_NOT_FINITE;

    while (st == RELAX_CONTINUE) {
        if ((st = relax_check_stop(n, g, s, r, t0)) != RELAX_CONTINUE)
            break;
        int gs = gsl_multimin_fdfminimizer_iterate(m);
        r->iterations++;
        if (!relax_all_finite(n, m->f, m->gradient->data)) {
            st = RELAX_NOT_FINITE; /* x, f, g still hold the last finite iterate */
            break;
        }
        memcpy(x, m->x->data, (size_t)n * sizeof *x);
        memcpy(g, m->gradient->data, (size_t)n * sizeof *g);
        f = m->f;
        if (gs != GSL_SUCCESS) /* GSL_ENOPROG: its line search cannot go further */
            st = relax_test_force(relax_max_force(n, g), s->ftol) == RELAX_CONVERGED
                     ? RELAX_CONVERGED
                     : RELAX_NO_PROGRESS;
    }
    relax_end(r, st, f, n, g);
    gsl_multimin_fdfminimizer_free(m);
    gsl_vector_free(gx);
    free(buf);
    return st;
}

relax_status relax_gsl_cg_run(const relax_problem *p, const relax_settings *s, double *x,
                              relax_report *r)
{
    return gsl_run(gsl_multimin_fdfminimizer_conjugate_pr, p, s, x, r);
}

relax_status relax_gsl_bfgs2_run(const relax_problem *p, const relax_settings *s, double *x,
                                 relax_report *r)
{
    return gsl_run(gsl_multimin_fdfminimizer_vector_bfgs2, p, s, x, r);
}
