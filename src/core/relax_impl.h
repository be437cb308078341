/* relax_impl.h - what the relaxer files share and nothing else sees: the run functions
 * behind relax.c's method table, input checks, evaluation counting and the wall clock. */
#ifndef MOTORNET_RELAX_IMPL_H
#define MOTORNET_RELAX_IMPL_H

#include <math.h>
#include <time.h>

#include "clock.h"
#include "relax.h"

relax_status relax_cg_run(const relax_problem *p, const relax_settings *s, double *x,
                          relax_report *r);
relax_status relax_fire_run(const relax_problem *p, const relax_settings *s, double *x,
                            relax_report *r);
relax_status relax_gsl_cg_run(const relax_problem *p, const relax_settings *s, double *x,
                              relax_report *r);
relax_status relax_newton_run(const relax_problem *p, const relax_settings *s, double *x,
                              relax_report *r);
relax_status relax_trust_run(const relax_problem *p, const relax_settings *s, double *x,
                             relax_report *r);
relax_status relax_gsl_bfgs2_run(const relax_problem *p, const relax_settings *s, double *x,
                                 relax_report *r);

/* Zeroes the report and checks what every method needs; RELAX_CONTINUE if usable. */
relax_status relax_begin(const relax_problem *p, const relax_settings *s, const double *x,
                         relax_report *r);

/* Seconds on the monotonic clock (clock.h): the budget must not jump with the wall clock. */
static inline double relax_now(void) { return clock_now_s(); }

/* True once the budget (if any) is used up. */
static inline int relax_out_of_time(const relax_settings *s, double t0)
{
    return s->max_seconds > 0 && relax_now() - t0 >= s->max_seconds;
}

/* The budget every method obeys: the iteration cap, then the wall time; else RELAX_CONTINUE. */
static inline relax_status relax_check_budget(const relax_settings *s, const relax_report *r,
                                              double t0)
{
    if (r->iterations >= s->max_iter)
        return RELAX_MAX_ITER;
    if (relax_out_of_time(s, t0))
        return RELAX_TIMEOUT;
    return RELAX_CONTINUE;
}

/* The whole stop rule: converged on the max force at g, else the budget. */
static inline relax_status relax_check_stop(int n, const double *g, const relax_settings *s,
                                            const relax_report *r, double t0)
{
    if (relax_test_force(relax_max_force(n, g), s->ftol) == RELAX_CONVERGED)
        return RELAX_CONVERGED;
    return relax_check_budget(s, r, t0);
}

/* One counted evaluation of the objective. */
static inline double relax_eval(const relax_problem *p, const double *x, double *g, relax_report *r)
{
    r->evaluations++;
    return p->fdf(p->ctx, x, g);
}

/* 1 if f and every g[i] are finite. */
static inline int relax_all_finite(int n, double f, const double *g)
{
    if (!isfinite(f))
        return 0;
    for (int i = 0; i < n; i++)
        if (!isfinite(g[i]))
            return 0;
    return 1;
}

/* Ends a run: fills the report's status and final values, returns the status. */
static inline relax_status relax_end(relax_report *r, relax_status st, double f, int n,
                                     const double *g)
{
    r->status = st;
    r->energy = f;
    r->max_force = relax_max_force(n, g);
    return st;
}

#endif
