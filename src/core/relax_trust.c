/* relax_trust.c - trust-region Newton (Levenberg-Marquardt form) on the sparse Cholesky
 * factor, stepping on the objective's model Hessian and retraction (relax.h).
 *
 * The step solves (H + lambda I) p = -g with the CHOLMOD factor (chol.h); lambda is the
 * trust region's multiplier (a larger lambda is a smaller region) and moves with the gain
 * ratio rho = actual / predicted decrease of the quadratic model, as in Nielsen's rule
 * (Madsen, Nielsen & Tingleff, "Methods for non-linear least squares problems", 2004, 3.2):
 * lambda *= max(1/10, 1 - (2 rho - 1)^3) after a step that is taken (Nielsen: 1/3; 1/10 is
 * newton's rate, which passive networks need), lambda *= nu, nu *= 2
 * after one that is not. Where H is indefinite (a compressed segment past buckling) the
 * factorization fails and lambda is raised until it succeeds, so the step follows the
 * negative curvature, and the region remembers it. One factorization and one evaluation per
 * iteration, plus a few halvings of a rejected step on the same factor.
 *
 * What it adds to newton (docs/PERFORMANCE.md, "Why newton needs ~1000 iterations"): the
 * model Hessian (p->hess_model) replaces a dipole motor's cusp by its majorizer while the
 * motor closes, so folds do not overshoot; the retraction (p->retract) turns closed V's
 * (folded hairpins) instead of stretching them; where a step moves one small floppy piece as
 * a rigid body, its trial points turn the piece about its hinge (relax_rigid.c); the gain
 * ratio remembers the step scale that newton's backtracking forgets. Without hess_model and
 * retract it is a trust-region Newton on p->hess with the rigid turn.
 *
 * Energy differences drown in rounding near the minimum (a few hundred ulps of a sum of many
 * terms); below that a step is taken if it lowers the max force or, after a while there, if
 * the trapezoid rule on the gradients finds that it lowers the energy (relax_impl.h), as in
 * newton, and lambda moves by the gain ratio of the max force (trust_force_gain). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "chol.h"
#include "relax_impl.h"

#define BACKTRACK 3         /* halvings of a rejected step before the region shrinks */
#define NONFINITE_MAX 30    /* consecutive non-finite trial points before giving up */
#define LAMBDA_DOWN_MAX 10  /* Nielsen's largest fall of lambda after a good step */
#define GAIN_NOT_FINITE -2  /* trust_gain of a trial point with NaN or inf */

typedef struct {
    const relax_problem *p;
    const relax_settings *s;
    relax_report *r;
    int n;
    double *g, *step, *xt, *gt, *hp, *x_prev; /* n each; x_prev: the last Hessian's point */
    int have_prev;
    chol *c;
    double lambda, nu, lambda_floor; /* the region's multiplier, its growth, its floor */
    double t0;
    int in_rounding; /* trial points judged in the energy's rounding */
    relax_rigid rigid; /* the step's floppy piece, if it turns as a rigid body */
} trust;

/* y = H x for the full-pattern CSR H. */
static void sparse_mul(const relax_sparse *H, const double *x, double *y)
{
    for (int i = 0; i < H->n; i++) {
        double s = 0;
        for (int q = H->row_ptr[i]; q < H->row_ptr[i + 1]; q++)
            s += H->val[q] * x[H->col[q]];
        y[i] = s;
    }
}

/* Factors H + lambda I, raising lambda until it is positive definite (at an indefinite H the
 * step then follows the negative curvature). 0 on success. */
static int trust_factor(trust *t, const relax_sparse *H)
{
    int fs;
    for (;;) {
        fs = chol_factor(t->c, H->val, fmax(t->lambda, t->lambda_floor));
        if (fs != 1)
            return fs;
        t->lambda = fmax(t->nu * t->lambda, RELAX_LAMBDA_KICK * t->lambda_floor);
        t->nu *= 2;
    }
}

/* step = -(H + lambda I)^-1 g and the decrease -(g.p + p.Hp / 2) that the model predicts for
 * it. 0 on success. */
static int trust_solve(trust *t, const relax_sparse *H, double *gp_out, double *php_out)
{
    if (chol_solve(t->c, t->g, t->step) != 0)
        return -1;
    for (int i = 0; i < t->n; i++)
        t->step[i] = -t->step[i];
    sparse_mul(H, t->step, t->hp);
    double gp = 0, php = 0;
    for (int i = 0; i < t->n; i++) {
        gp += t->g[i] * t->step[i];
        php += t->step[i] * t->hp[i];
    }
    *gp_out = gp;
    *php_out = php;
    return 0;
}

/* The gain ratio on the max force, for a trial in the energy's rounding whose max force fell:
 * that fall over the one the model predicts (its gradient at x + a p is g + a H p), 1 where
 * it predicts none. Counting every fall as a perfect model (1) drops lambda 10x after a step
 * that barely lowers the force, back onto the lambda whose step has just failed, and the two
 * alternate at the tolerance: on the new user's seed 14 the curved trial point (relax.h's
 * retraction moves a crosslink's closed V whose tip is a folded motor's end, of stiffness
 * f0 / eps = 2000, by 1e-10 l0 off the model's point) lowers the force by 20 % where the
 * model predicts 99 %, for 4900 iterations at 1.4e-7 (docs/PERFORMANCE.md, "Curved trial
 * points at the tolerance"). With this ratio lambda stays up until the steps are small enough
 * for the curve. */
static double trust_force_gain(const trust *t, double a)
{
    double mp = 0;
    for (int i = 0; i + 1 < t->n; i += 2)
        mp = fmax(mp, hypot(t->g[i] + a * t->hp[i], t->g[i + 1] + a * t->hp[i + 1]));
    const double mf = relax_max_force(t->n, t->g), mt = relax_max_force(t->n, t->gt);
    return mf > mp ? (mf - mt) / (mf - mp) : 1;
}

/* The gain ratio of the trial xt (energy ft, gradient gt) of step length a against the
 * model's prediction pred for the step from x; GAIN_NOT_FINITE if the trial is not finite. In
 * the rounding of the energy (relax_rounding_verdict): the force's gain ratio if the max force
 * fell, the trapezoid estimate of the decrease over pred if the step goes downhill without
 * it, else -1. */
static double trust_gain(trust *t, const double *x, double f, double a, double pred, double ft)
{
    if (!relax_all_finite(t->n, ft, t->gt))
        return GAIN_NOT_FINITE;
    if (relax_in_rounding(pred, f)) {
        /* |pred|: an indefinite model can predict a rise, and a walk must go downhill */
        const double scale = fabs(pred);
        int walk = ++t->in_rounding > RELAX_ROUNDING_PATIENCE;
        int v = relax_rounding_verdict(t->n, x, t->xt, t->g, t->gt,
                                       RELAX_SUFFICIENT_DECREASE * scale, walk);
        /* any fall of the max force still takes the step: the ratio moves only lambda */
        return v == 2   ? fmax(trust_force_gain(t, a), 2 * RELAX_SUFFICIENT_DECREASE)
               : v == 1 ? relax_trapezoid_decrease(t->n, x, t->xt, t->g, t->gt) / scale
                        : -1;
    }
    return (f - ft) / pred;
}

/* Nielsen's update of lambda from the gain ratio rho; 1 if the step is taken. */
static int trust_update(trust *t, double rho)
{
    if (rho > RELAX_SUFFICIENT_DECREASE) {
        double a = 2 * rho - 1;
        t->lambda *= fmax(1.0 / LAMBDA_DOWN_MAX, 1 - a * a * a);
        t->nu = 2;
        if (t->lambda < t->lambda_floor)
            t->lambda = 0;
        return 1;
    }
    t->lambda = fmax(t->nu * t->lambda, RELAX_LAMBDA_KICK * t->lambda_floor);
    t->nu *= 2;
    return 0;
}

/* One iteration from x: the step p = -(H + lambda I)^-1 g; its trial point x + t p, moved by
 * the objective's retraction (relax.h) and the rigid turn of a floppy piece (relax_rigid.c),
 * is judged by the gain ratio against the model's decrease -(t g.p + t^2 p.Hp / 2). A
 * rejected full step is halved up to BACKTRACK times on the same factor before the region
 * shrinks (evaluations are ~100x cheaper than a factorization: Nocedal & Yuan's backtracking
 * trust region). Returns 1 if a step was taken
 * (xt, gt, *ft), 0 if not, -1 on a solver failure, GAIN_NOT_FINITE if not finite. */
static int trust_iterate(trust *t, const relax_sparse *H, const double *x, double f, double *ft)
{
    double gp, php, rho = GAIN_NOT_FINITE;
    if (trust_factor(t, H) != 0 || trust_solve(t, H, &gp, &php) != 0)
        return -1;
    const int rigid = t->rigid.mark && relax_rigid_find(&t->rigid, H, x, t->step);
    const double mf = relax_max_force(t->n, t->g);
    double a = 1;
    for (int k = 0; k <= BACKTRACK; k++, a *= 0.5) {
        relax_trial_point(t->p, rigid ? &t->rigid : NULL, x, t->step, a, mf, t->xt);
        *ft = relax_eval(t->p, t->xt, t->gt, t->r);
        rho = trust_gain(t, x, f, a, -(a * gp + 0.5 * a * a * php), *ft);
        if (rho > RELAX_SUFFICIENT_DECREASE)
            break;
    }
    const int not_finite = rho == GAIN_NOT_FINITE;
    if (a == 1)
        return trust_update(t, rho) ? 1 : not_finite ? GAIN_NOT_FINITE : 0;
    trust_update(t, -1); /* the full step failed: a smaller region next time */
    return rho > RELAX_SUFFICIENT_DECREASE ? 1 : not_finite ? GAIN_NOT_FINITE : 0;
}

/* The iterations from (x, f, t->g) until a stop; returns the status and leaves the state. */
static relax_status trust_loop(trust *t, double *x, double *f)
{
    const int n = t->n;
    int bad = 0;
    for (;;) {
        relax_status st = relax_check_stop(n, t->g, t->s, t->r, t->t0);
        if (st != RELAX_CONTINUE)
            return st;
        relax_sparse H;
        int hr = t->p->hess_model
                     ? t->p->hess_model(t->p->ctx, x, t->have_prev ? t->x_prev : NULL, &H)
                     : t->p->hess(t->p->ctx, x, &H);
        if (hr != 0)
            return RELAX_NO_MEMORY;
        memcpy(t->x_prev, x, sizeof(double) * n);
        t->have_prev = 1;
        if (!t->c && !(t->c = chol_alloc(n, H.row_ptr, H.col, NULL, 0)))
            return RELAX_NO_MEMORY;
        if (t->lambda_floor == 0)
            t->lambda_floor = relax_lambda_floor(&H);
        double ft;
        t->r->iterations++;
        int taken = trust_iterate(t, &H, x, *f, &ft);
        if (taken == -1)
            return RELAX_NO_MEMORY;
        if (taken == 1) {
            memcpy(x, t->xt, sizeof(double) * n);
            memcpy(t->g, t->gt, sizeof(double) * n);
            *f = ft;
            bad = 0;
        } else if (taken == GAIN_NOT_FINITE && ++bad > NONFINITE_MAX) {
            return RELAX_NOT_FINITE;
        } else if (t->lambda > RELAX_LAMBDA_GIVE_UP * t->lambda_floor) {
            return RELAX_NO_PROGRESS;
        }
    }
}

relax_status relax_trust_run(const relax_problem *p, const relax_settings *s, double *x,
                             relax_report *r)
{
    relax_status st = relax_begin(p, s, x, r);
    if (st != RELAX_CONTINUE)
        return st;
    if (!p->hess)
        return r->status = RELAX_BAD_INPUT;
    const int n = p->n;
    double *w = malloc(sizeof(double) * 6 * (size_t)n);
    if (!w)
        return r->status = RELAX_NO_MEMORY;
    trust t = {.p = p, .s = s, .r = r, .n = n, .nu = 2, .t0 = relax_now()};
    double **bufs[] = {&t.g, &t.step, &t.xt, &t.gt, &t.hp, &t.x_prev};
    for (int k = 0; k < 6; k++)
        *bufs[k] = w + (size_t)k * n;
    t.rigid.mark = calloc((size_t)n / 2, sizeof(int)); /* NULL: linear trial points only */
    double f = relax_eval(p, x, t.g, r);
    st = relax_all_finite(n, f, t.g) ? trust_loop(&t, x, &f) : RELAX_NOT_FINITE;
    relax_end(r, st, f, n, t.g);
    chol_free(t.c);
    free(t.rigid.mark);
    free(w);
    return st;
}
