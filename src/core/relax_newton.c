/* relax_newton.c - damped Newton (Levenberg-Marquardt) with a sparse Cholesky factorization.
 *
 * Each iteration factors H + lambda I (CHOLMOD, chol.h) and steps p = -(H + lambda I)^-1 g,
 * with a backtracking line search. lambda is raised until the factorization succeeds, so at a
 * saddle (a straight compressed segment) the step follows the negative curvature that the
 * seeded perturbation exposes, and it falls back toward 0 after full steps, so the method ends
 * with quadratic convergence. The translations make H singular; lambda never goes below a
 * tiny fraction of the largest diagonal entry, and the gradient has no translation part. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "chol.h"
#include "relax_impl.h"

#define BACKTRACK_MAX 40 /* halvings of a step before it counts as not lowering the energy */
#define LAMBDA_UP 10     /* lambda's growth after a failed factorization or a failed step */
#define LAMBDA_DOWN 10   /* its fall after a full step */
#define LAMBDA_CUT 4     /* its growth after a step the line search had to cut */

typedef struct {
    const relax_problem *p;
    relax_report *r;
    int n;
    double *g, *step, *xt, *gt; /* n each */
    chol *c;
    double lambda, lambda_min;
    int in_rounding; /* iterations whose step was judged in the energy's rounding */
} newton;

/* Raises lambda until H + lambda I is positive definite, then step = -(H + lambda I)^-1 g.
 * Returns the step's slope g . step, or NAN on failure. */
static double newton_step(newton *nw, const relax_sparse *H)
{
    if (nw->lambda_min == 0)
        nw->lambda_min = relax_lambda_floor(H);
    int fs;
    for (;;) {
        fs = chol_factor(nw->c, H->val, fmax(nw->lambda, nw->lambda_min));
        if (fs != 1)
            break;
        nw->lambda = fmax(LAMBDA_UP * nw->lambda, RELAX_LAMBDA_KICK * nw->lambda_min);
    }
    if (fs != 0 || chol_solve(nw->c, nw->g, nw->step) != 0)
        return NAN;
    double slope = 0;
    for (int i = 0; i < nw->n; i++) {
        nw->step[i] = -nw->step[i];
        slope += nw->step[i] * nw->g[i];
    }
    return slope;
}

/* Backtracking: Armijo on the energy while the predicted decrease -slope is above the
 * energy's rounding (relax_in_rounding); below it energy differences are noise, and a step is
 * taken if it lowers the max force or, after RELAX_ROUNDING_PATIENCE such iterations, if the
 * trapezoid rule on the gradients finds that it lowers the energy with a bounded rise of the
 * force (relax_rounding_verdict). Armijo on the noise is fooled
 * there: with folded dipoles (stiff modes, curvature f0/eps) next to near-floppy ones, a step
 * that moves far along a floppy mode "passes", raises the force a hundredfold and keeps
 * lambda from growing, and the method cycles instead of converging. Returns the accepted
 * fraction t of the step (xt, gt, *ft), or 0. */
static double newton_search(newton *nw, const double *x, double f, double slope, double *ft)
{
    const int n = nw->n;
    const int in_rounding = relax_in_rounding(-slope, f);
    const int walk = (nw->in_rounding += in_rounding) > RELAX_ROUNDING_PATIENCE;
    double t = 1;
    for (int k = 0; k < BACKTRACK_MAX; k++, t *= 0.5) {
        for (int i = 0; i < n; i++)
            nw->xt[i] = x[i] + t * nw->step[i];
        *ft = relax_eval(nw->p, nw->xt, nw->gt, nw->r);
        if (!relax_all_finite(n, *ft, nw->gt))
            continue;
        double need = -RELAX_SUFFICIENT_DECREASE * t * slope;
        if (in_rounding ? relax_rounding_verdict(n, x, nw->xt, nw->g, nw->gt, need, walk) > 0
                        : f - *ft >= need)
            return t;
    }
    return 0;
}

/* The iterations from (x, *f, nw->g) until a stop. */
static relax_status newton_loop(newton *nw, const relax_settings *s, double *x, double *f,
                                double t0)
{
    const int n = nw->n;
    for (;;) {
        if (!relax_all_finite(n, *f, nw->g))
            return RELAX_NOT_FINITE;
        relax_status st = relax_check_stop(n, nw->g, s, nw->r, t0);
        if (st != RELAX_CONTINUE)
            return st;
        relax_sparse H;
        if (nw->p->hess(nw->p->ctx, x, &H) != 0)
            return RELAX_NO_MEMORY;
        if (!nw->c && !(nw->c = chol_alloc(n, H.row_ptr, H.col, NULL, 0)))
            return RELAX_NO_MEMORY;
        double slope = newton_step(nw, &H), ft = *f;
        if (isnan(slope))
            return RELAX_NO_MEMORY;
        double t = newton_search(nw, x, *f, slope, &ft);
        nw->r->iterations++;
        if (t == 0) {
            /* No lowering along this step: damp harder, and give up once lambda dwarfs H. */
            nw->lambda = fmax(LAMBDA_UP * nw->lambda, RELAX_LAMBDA_KICK * nw->lambda_min);
            if (nw->lambda > RELAX_LAMBDA_GIVE_UP * nw->lambda_min)
                return RELAX_NO_PROGRESS;
            continue;
        }
        memcpy(x, nw->xt, sizeof(double) * n);
        memcpy(nw->g, nw->gt, sizeof(double) * n);
        *f = ft;
        nw->lambda = t == 1 ? nw->lambda / LAMBDA_DOWN
                            : fmax(LAMBDA_CUT * nw->lambda, RELAX_LAMBDA_KICK * nw->lambda_min);
        if (nw->lambda < nw->lambda_min)
            nw->lambda = 0;
    }
}

relax_status relax_newton_run(const relax_problem *p, const relax_settings *s, double *x,
                              relax_report *r)
{
    const int n = p->n;
    if (relax_begin(p, s, x, r) != RELAX_CONTINUE || !p->hess)
        return r->status = RELAX_BAD_INPUT;
    double *w = malloc(sizeof(double) * 4 * (size_t)n);
    if (!w)
        return r->status = RELAX_NO_MEMORY;
    newton nw = {p, r, n, w, w + n, w + 2 * n, w + 3 * n, NULL, 0, 0, 0};
    const double t0 = relax_now();
    double f = relax_eval(p, x, nw.g, r);
    relax_status st = newton_loop(&nw, s, x, &f, t0);
    relax_end(r, st, f, n, nw.g);
    chol_free(nw.c);
    free(w);
    return st;
}
