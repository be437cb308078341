/* relax_impl.h - what the relaxer files share and nothing else sees: the run functions
 * behind relax.c's method table, input checks, evaluation counting and the wall clock. */
#ifndef MOTORNET_RELAX_IMPL_H
#define MOTORNET_RELAX_IMPL_H

#include <math.h>
#include <time.h>

#include "clock.h"
#include "relax.h"
#include "vec.h"

/* The damping of the two Newton-type methods (newton, trust), in units of the floor under
 * lambda, RELAX_LAMBDA_FLOOR times the largest |diagonal entry| of the first Hessian (H has
 * the translations as zero modes, so lambda = 0 is never factored). */
#define RELAX_LAMBDA_FLOOR 1e-12 /* of max |H_ii| */
#define RELAX_LAMBDA_KICK 1e4    /* the least lambda after a failure: 1e-8 max |H_ii| */
#define RELAX_LAMBDA_GIVE_UP 1e16 /* lambda beyond this dwarfs H: no step lowers anything */
/* Energy differences below this fraction of |f| are rounding (a few hundred ulps of a sum of
 * many terms): there the energy is no evidence, and a step is judged by its gradients. */
#define RELAX_ENERGY_ROUNDING 1e-12
#define RELAX_SUFFICIENT_DECREASE 1e-4 /* Armijo's c1; trust's least gain ratio of a step */

/* The floor under lambda for the Hessian H (RELAX_LAMBDA_FLOOR of its largest |diagonal|). */
static inline double relax_lambda_floor(const relax_sparse *H)
{
    double dmax = csr_max_diagonal(H->n, H->row_ptr, H->col, H->val);
    return RELAX_LAMBDA_FLOOR * (dmax > 0 ? dmax : 1);
}

/* The decrease f(x) - f(xt) by the trapezoid rule on the gradients, -(g + gt) . (xt - x) / 2:
 * exact for a quadratic, off by O(|xt - x|^3) otherwise, and free of the energy's rounding
 * (its terms are products of forces and displacements, not differences of large sums). It
 * judges steps where energy differences are rounding and the max force does not fall: a test
 * on the max force alone refuses every step down a weak negative curvature (the force grows
 * there), so a state beside a near-saddle stalls at a force just above ftol. */
static inline double relax_trapezoid_decrease(int n, const double *x, const double *xt,
                                              const double *g, const double *gt)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += (g[i] + gt[i]) * (xt[i] - x[i]);
    return -0.5 * s;
}

/* How much a step judged in the energy's rounding may raise the max force and still count
 * as a descent when the trapezoid rule says the energy fell: a walk down a weak negative
 * curvature raises the force slowly, a step across a folded dipole's cusp 10-100x. */
#define RELAX_ROUNDING_FORCE_GROWTH 2.0
/* Steps judged in the energy's rounding (newton: iterations; trust: trial points) before the
 * trapezoid rule joins the max-force test: a relaxation that converges sooner keeps the trajectory of the force test alone
 * (which is the faster one there: 160 against 909 iterations on tests/test_relax_trust.c's
 * W = 16 dipole), one that drains at the tolerance for longer is let walk downhill (W = 32
 * dipole seed 3: trust's 5000-iteration cap at 1.6e-9 becomes convergence). */
#define RELAX_ROUNDING_PATIENCE 200

/* How a trial step xt - x is judged where energy differences are rounding: 2 if it lowers
 * the max force (progress toward the stop rule); else, once walk is set (the method has spent
 * RELAX_ROUNDING_PATIENCE iterations in the rounding), 1 if the trapezoid rule finds a
 * decrease of at least need with the max force grown by at most RELAX_ROUNDING_FORCE_GROWTH
 * (a walk downhill); else 0. */
static inline int relax_rounding_verdict(int n, const double *x, const double *xt,
                                         const double *g, const double *gt, double need, int walk)
{
    double mf = relax_max_force(n, g), mt = relax_max_force(n, gt);
    if (mt < mf)
        return 2;
    return walk && mt <= RELAX_ROUNDING_FORCE_GROWTH * mf &&
           relax_trapezoid_decrease(n, x, xt, g, gt) >= need;
}

/* 1 if a predicted decrease pred of the energy f is within its rounding. */
static inline int relax_in_rounding(double pred, double f)
{
    return pred < RELAX_ENERGY_ROUNDING * fmax(fabs(f), 1e-300);
}

/* A floppy piece of a step, turned as a rigid body (relax_rigid.c): trust's trial points turn
 * it about its center of rotation where the linear step would move it along tangents. */
#define RELAX_RIGID_NODES 64 /* the most nodes of a piece */
typedef struct {
    int *mark;                                /* n / 2 zeros: scratch of the search */
    int piece[RELAX_RIGID_NODES], n_piece;    /* the piece's nodes; 0: no rigid piece */
    double residual[2 * RELAX_RIGID_NODES];   /* the step minus its rigid part, per node */
    double center[2], omega;                  /* the rotation of the full step */
} relax_rigid;

/* Finds the piece of step v at x (the connected nodes of its largest displacements, through
 * H's pattern) and fits a rotation to it; 1 if v moves a small piece as a rigid body. */
int relax_rigid_find(relax_rigid *rb, const relax_sparse *H, const double *x, const double *v);
/* Puts the piece's nodes of the trial point xt = x + a v where turning the piece by a omega
 * about its center (plus a times the fit's residual) takes them. */
void relax_rigid_turn(const relax_rigid *rb, const double *x, double a, double *xt);

/* The trial point of a step: xt = x + a step, moved onto the curved valley it cuts across by
 * the objective's retraction (closed V's; the bond lengths below its force, given the max force
 * at x, max_force) and the rigid turn of the step's floppy piece rb (NULL: none). Trust's trial
 * points and the descent from a saddle (relax_mode.c). */
static inline void relax_trial_point(const relax_problem *p, const relax_rigid *rb,
                                     const double *x, const double *step, double a,
                                     double max_force, double *xt)
{
    for (int i = 0; i < p->n; i++)
        xt[i] = x[i] + a * step[i];
    if (p->retract)
        p->retract(p->ctx, x, xt, max_force);
    if (rb)
        relax_rigid_turn(rb, x, a, xt);
}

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
