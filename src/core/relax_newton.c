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
#include <time.h>

#include "chol.h"
#include "relax_impl.h"

relax_status relax_newton_run(const relax_problem *p, const relax_settings *s, double *x,
                              relax_report *r)
{
    const int n = p->n;
    if (relax_begin(p, s, x, r) != RELAX_CONTINUE || !p->hess)
        return r->status = RELAX_BAD_INPUT;
    double *w = malloc(sizeof(double) * 4 * (size_t)n);
    if (!w) {
        r->status = RELAX_NO_MEMORY;
        return r->status;
    }
    double *g = w, *step = w + n, *xt = w + 2 * n, *gt = w + 3 * n;
    chol *c = NULL;
    const double t0 = relax_now();
    double f = p->fdf(p->ctx, x, g);
    r->evaluations = 1;
    double lambda = 0, lambda_min = 0;
    relax_status st = RELAX_CONTINUE;

    while (st == RELAX_CONTINUE) {
        if (!relax_all_finite(n, f, g)) {
            st = RELAX_NOT_FINITE;
            break;
        }
        r->max_force = relax_max_force(n, g);
        if ((st = relax_check_stop(n, g, s, r, t0)) != RELAX_CONTINUE)
            break;
        relax_sparse H;
        if (p->hess(p->ctx, x, &H) != 0) {
            st = RELAX_NO_MEMORY;
            break;
        }
        if (!c && !(c = chol_alloc(n, H.row_ptr, H.col, NULL, 0))) {
            st = RELAX_NO_MEMORY;
            break;
        }
        if (lambda_min == 0) {
            double dmax = 0;
            for (int i = 0; i < n; i++)
                for (int q = H.row_ptr[i]; q < H.row_ptr[i + 1]; q++)
                    if (H.col[q] == i)
                        dmax = fmax(dmax, fabs(H.val[q]));
            lambda_min = 1e-12 * (dmax > 0 ? dmax : 1);
        }
        /* Raise lambda until H + lambda I is positive definite. */
        int fs;
        for (;;) {
            fs = chol_factor(c, H.val, fmax(lambda, lambda_min));
            if (fs != 1)
                break;
            lambda = fmax(10 * lambda, 1e4 * lambda_min);
        }
        if (fs != 0 || chol_solve(c, g, step) != 0) {
            st = RELAX_NO_MEMORY;
            break;
        }
        double slope = 0;
        for (int i = 0; i < n; i++) {
            step[i] = -step[i];
            slope += step[i] * g[i];
        }
        /* Backtracking: Armijo on the energy while the predicted decrease -slope is well
         * above the energy's rounding; below that (|slope| < 1e-12 |f|, a few hundred ulps
         * of a sum of many terms) energy differences are noise, and a step is taken only if
         * it lowers the max force. Armijo alone is fooled there: with folded dipoles (stiff
         * modes, curvature f0/eps) next to near-floppy ones, a step that moves far along a
         * floppy mode "passes" on noise, raises the force a hundredfold and keeps lambda
         * from growing, and the method cycles instead of converging. */
        const double mf = r->max_force, fround = 1e-12 * fmax(fabs(f), 1e-300);
        const int in_rounding = -slope < fround;
        double t = 1, ft = f;
        int accepted = 0;
        for (int k = 0; k < 40 && !accepted; k++, t *= 0.5) {
            for (int i = 0; i < n; i++)
                xt[i] = x[i] + t * step[i];
            ft = p->fdf(p->ctx, xt, gt);
            r->evaluations++;
            if (!relax_all_finite(n, ft, gt))
                continue;
            if (in_rounding ? relax_max_force(n, gt) < mf : ft <= f + 1e-4 * t * slope)
                accepted = 1;
        }
        r->iterations++;
        if (!accepted) {
            /* No lowering along this step: damp harder, and give up once lambda dwarfs H. */
            lambda = fmax(10 * lambda, 1e4 * lambda_min);
            if (lambda > 1e16 * lambda_min)
                st = RELAX_NO_PROGRESS;
            continue;
        }
        t *= 2; /* undo the last halving */
        memcpy(x, xt, sizeof(double) * n);
        memcpy(g, gt, sizeof(double) * n);
        f = ft;
        lambda = t == 1 ? lambda / 10 : fmax(4 * lambda, 1e4 * lambda_min);
        if (lambda < lambda_min)
            lambda = 0;
    }
    r->status = st;
    r->energy = f;
    r->max_force = relax_max_force(n, g);
    chol_free(c);
    free(w);
    return st;
}
