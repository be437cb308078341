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

typedef struct {
    const relax_problem *p;
    relax_report *r;
    int n;
    double *g, *step, *xt, *gt; /* n each */
    chol *c;
    double lambda, lambda_min;
} newton;

/* Raises lambda until H + lambda I is positive definite, then step = -(H + lambda I)^-1 g.
 * Returns the step's slope g . step, or NAN on failure. */
static double newton_step(newton *nw, const relax_sparse *H)
{
    if (nw->lambda_min == 0) {
        double dmax = 0;
        for (int i = 0; i < nw->n; i++)
            for (int q = H->row_ptr[i]; q < H->row_ptr[i + 1]; q++)
                if (H->col[q] == i)
                    dmax = fmax(dmax, fabs(H->val[q]));
        nw->lambda_min = 1e-12 * (dmax > 0 ? dmax : 1);
    }
    int fs;
    for (;;) {
        fs = chol_factor(nw->c, H->val, fmax(nw->lambda, nw->lambda_min));
        if (fs != 1)
            break;
        nw->lambda = fmax(10 * nw->lambda, 1e4 * nw->lambda_min);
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

/* Backtracking: Armijo on the energy while the predicted decrease -slope is well above the
 * energy's rounding; below that (|slope| < 1e-12 |f|, a few hundred ulps of a sum of many
 * terms) energy differences are noise, and a step is taken only if it lowers the max force.
 * Armijo alone is fooled there: with folded dipoles (stiff modes, curvature f0/eps) next to
 * near-floppy ones, a step that moves far along a floppy mode "passes" on noise, raises the
 * force a hundredfold and keeps lambda from growing, and the method cycles instead of
 * converging. Returns the accepted fraction t of the step (xt, gt, *ft), or 0. */
static double newton_search(newton *nw, const double *x, double f, double slope, double *ft)
{
    const int n = nw->n;
    const double mf = relax_max_force(n, nw->g), fround = 1e-12 * fmax(fabs(f), 1e-300);
    const int in_rounding = -slope < fround;
    double t = 1;
    for (int k = 0; k < 40; k++, t *= 0.5) {
        for (int i = 0; i < n; i++)
            nw->xt[i] = x[i] + t * nw->step[i];
        *ft = relax_eval(nw->p, nw->xt, nw->gt, nw->r);
        if (!relax_all_finite(n, *ft, nw->gt))
            continue;
        if (in_rounding ? relax_max_force(n, nw->gt) < mf : *ft <= f + 1e-4 * t * slope)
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
            nw->lambda = fmax(10 * nw->lambda, 1e4 * nw->lambda_min);
            if (nw->lambda > 1e16 * nw->lambda_min)
                return RELAX_NO_PROGRESS;
            continue;
        }
        memcpy(x, nw->xt, sizeof(double) * n);
        memcpy(nw->g, nw->gt, sizeof(double) * n);
        *f = ft;
        nw->lambda = t == 1 ? nw->lambda / 10 : fmax(4 * nw->lambda, 1e4 * nw->lambda_min);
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
    newton nw = {p, r, n, w, w + n, w + 2 * n, w + 3 * n, NULL, 0, 0};
    const double t0 = relax_now();
    double f = relax_eval(p, x, nw.g, r);
    relax_status st = newton_loop(&nw, s, x, &f, t0);
    relax_end(r, st, f, n, nw.g);
    chol_free(nw.c);
    free(w);
    return st;
}
