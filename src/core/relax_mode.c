/* relax_mode.c - the descent from a saddle along a direction of its negative curvature
 * (relax.h).
 *
 * A relaxer stops where the max force is below ftol, and on a weak saddle that can be a
 * state whose negative curvature is a few ftol/l0: the tip of a folded hairpin that points
 * along the line of its welded ends (docs/PERFORMANCE.md, "Saddles"). A perturbation of
 * amplitude d raises the force along that mode by |lambda| d, far below ftol, so the relaxer
 * stops again at once, back at the saddle. Moré and Sorensen's answer ("On the use of
 * directions of negative curvature in a modified Newton method", Math. Programming 16, 1979)
 * is a search along the direction itself: here trial points x + a v of growing a, bent onto
 * the valley as trust's trial points are (the hairpin's tip swings about its weld instead of
 * stretching its bonds, which would stop a straight line after 1e-5 l0), the lowest energy
 * kept. The relaxation from there starts below the saddle's energy, and every method lowers
 * the energy, so it cannot come back. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "relax_impl.h"

/* The step v scaled to a largest node displacement of 1, pointing downhill (g.v <= 0). */
static void mode_step(int n, const double *g, const double *v, double *step)
{
    double vmax = 0, gv = 0;
    for (int k = 0; k < n / 2; k++)
        vmax = fmax(vmax, hypot(v[2 * k], v[2 * k + 1]));
    for (int i = 0; i < n; i++)
        gv += g[i] * v[i];
    const double scale = (gv > 0 ? -1 : 1) / vmax;
    for (int i = 0; i < n; i++)
        step[i] = scale * v[i];
}

/* The floppy piece that step turns as a rigid body (relax_rigid.c) into rb, found through
 * the pattern of p's Hessian at x; 0 if none (or no Hessian, or no memory for the search). */
static int mode_piece(const relax_problem *p, const double *x, const double *step,
                      relax_rigid *rb)
{
    relax_sparse H;
    rb->mark = calloc((size_t)p->n / 2, sizeof(int));
    int found = rb->mark && p->hess && p->hess(p->ctx, x, &H) == 0 &&
                relax_rigid_find(rb, &H, x, step);
    free(rb->mark);
    rb->mark = NULL;
    return found;
}

int relax_mode_descend(const relax_problem *p, double *x, const double *v, double a0,
                       double a_max)
{
    const int n = p->n;
    if (!(a0 > 0))
        return 0; /* no step to double */
    double *w = malloc(sizeof(double) * 4 * (size_t)n);
    if (!w)
        return -1;
    double *g = w, *step = w + n, *xt = w + 2 * n, *best = w + 3 * n;
    const double f = p->fdf(p->ctx, x, g);
    const double rounding = RELAX_ENERGY_ROUNDING * fabs(f);
    mode_step(n, g, v, step);
    relax_rigid rb;
    const int rigid = mode_piece(p, x, step, &rb);
    double fbest = f;
    for (double a = a0; a <= a_max; a *= 2) {
        /* INFINITY: a saddle is no end of a relaxation (the bond lengths are left alone) */
        relax_trial_point(p, rigid ? &rb : NULL, x, step, a, INFINITY, xt);
        const double ft = p->fdf(p->ctx, xt, g);
        if (!relax_all_finite(n, ft, g) || ft > fbest + rounding)
            break; /* past the valley's bottom */
        if (ft < fbest) {
            fbest = ft;
            memcpy(best, xt, sizeof(double) * n);
        }
    }
    const int moved = fbest < f - rounding;
    if (moved)
        memcpy(x, best, sizeof(double) * n);
    free(w);
    return moved;
}
