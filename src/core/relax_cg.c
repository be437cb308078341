/* relax_cg.c - nonlinear conjugate gradient, Polak-Ribiere+ (beta = max(0, PR), Gilbert &
 * Nocedal 1992) on the shared Hager-Zhang strong-Wolfe line search. Restarts with steepest
 * descent when the direction is not downhill (PR+ already restarts when beta < 0) and after
 * a weak line search; a failed steepest-descent search means no progress is possible. No
 * restart every n steps: at condition 1e6 CG needs many times n steps in floating point, and
 * the periodic restart only threw its progress away (measured). */
#include <stdlib.h>
#include <string.h>

#include "linesearch.h"
#include "relax_impl.h"
#include "vec.h"

typedef struct {
    const relax_problem *p;
    relax_report *r;
    const double *x, *d;
    double *xt, *gt; /* the trial point and its gradient */
} line;

/* phi(alpha) = E(x + alpha d) for the line search. */
static double line_phi(void *ctx, double alpha, double *dphi)
{
    line *l = ctx;
    int n = l->p->n;
    for (int i = 0; i < n; i++)
        l->xt[i] = l->x[i] + alpha * l->d[i];
    double f = relax_eval(l->p, l->xt, l->gt, l->r);
    double s = 0;
    for (int i = 0; i < n; i++)
        s += l->gt[i] * l->d[i];
    *dphi = s;
    return f;
}

/* Hager-Zhang's first step: move the largest coordinate by ~1 %, whatever the units. */
static double first_step(int n, const double *x, double f, const double *g)
{
    double xm = 0, gm = 0;
    for (int i = 0; i < n; i++) {
        xm = fmax(xm, fabs(x[i]));
        gm = fmax(gm, fabs(g[i]));
    }
    if (xm > 0)
        return 0.01 * xm / gm;
    if (f != 0)
        return 0.01 * fabs(f) / vec_dot(n, g, g);
    return 1;
}

relax_status relax_cg_run(const relax_problem *p, const relax_settings *s, double *x,
                          relax_report *r)
{
    relax_status st = relax_begin(p, s, x, r);
    if (st != RELAX_CONTINUE)
        return st;
    double t0 = relax_now();
    int n = p->n;
    double *buf = malloc(4 * (size_t)n * sizeof *buf);
    if (!buf)
        return r->status = RELAX_NO_MEMORY;
    double *g = buf, *d = buf + n, *xt = buf + 2 * n, *gt = buf + 3 * n;
    double *xc = x; /* the current point: x or xt, swapped on every accepted step */

    double f = relax_eval(p, xc, g, r);
    if (!relax_all_finite(n, f, g)) {
        relax_end(r, RELAX_NOT_FINITE, f, n, g);
        free(buf);
        return RELAX_NOT_FINITE;
    }
    linesearch_params prm = linesearch_defaults();
    double gg = vec_dot(n, g, g), alpha = first_step(n, xc, f, g), dg_prev = 0;
    int restart = 1;

    for (;;) {
        if ((st = relax_check_stop(n, g, s, r, t0)) != RELAX_CONTINUE)
            break;
        /* d = -g + beta d; beta was computed when the step was accepted (below) */
        double dg = vec_dot(n, g, d);
        if (restart || !(dg < 0)) {
            for (int i = 0; i < n; i++)
                d[i] = -g[i];
            dg = -gg;
            restart = 1;
        }
        /* Nocedal & Wright's guess: the same first-order change as the last step. */
        if (dg_prev < 0) {
            double a0 = alpha * dg_prev / dg;
            if (isfinite(a0) && a0 > 0)
                alpha = a0;
        }

        line l = {p, r, xc, d, xt, gt};
        linesearch_result ls;
        linesearch_status lst = linesearch_hz(line_phi, &l, f, dg, alpha, &prm, &ls);
        r->iterations++;
        if (lst == LINESEARCH_FAILED || lst == LINESEARCH_NOT_FINITE ||
            lst == LINESEARCH_BAD_INPUT) {
            if (!restart) { /* the conjugate direction may be poor: retry downhill */
                restart = 1;
                dg_prev = 0;
                continue;
            }
            st = lst == LINESEARCH_NOT_FINITE ? RELAX_NOT_FINITE : RELAX_NO_PROGRESS;
            break;
        }
        alpha = ls.alpha;
        if (!ls.is_last) /* the buffers hold another trial: recompute the accepted one */
            line_phi(&l, alpha, &ls.dphi);
        /* beta_PR+ = max(0, g+ . (g+ - g) / g.g), then d+ = -g+ + beta d */
        double gtg = vec_dot(n, gt, gt), beta = (gtg - vec_dot(n, gt, g)) / gg;
        if (!(beta > 0) || lst == LINESEARCH_NO_WOLFE)
            beta = 0; /* beta = 0 is the restart: a weak step breaks conjugacy */
        for (int i = 0; i < n; i++)
            d[i] = -gt[i] + beta * d[i];
        double *tmp = xc;
        xc = xt;
        xt = tmp;
        memcpy(g, gt, (size_t)n * sizeof *g);
        f = ls.phi;
        gg = gtg;
        dg_prev = dg;
        restart = 0;
    }
    if (xc != x)
        memcpy(x, xc, (size_t)n * sizeof *x);
    relax_end(r, st, f, n, g);
    free(buf);
    return st;
}
