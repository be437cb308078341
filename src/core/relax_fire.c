/* relax_fire.c - FIRE 2.0 (Guenole et al., Comput. Mater. Sci. 175 (2020) 109584):
 * semi-implicit Euler, inertia correction (half step back on P <= 0), initial delay,
 * dtmax/dtmin, N_delay, with ABC-FIRE's bias-corrected mixing (Echeverri Restrepo & Andric,
 * Comput. Mater. Sci. 218 (2023) 111978). Unit masses, unit-free forces.
 * Final phase: FIRE's time step is held down by the stiffest (or kinked) mode, e.g. a folded
 * dipole, so the soft modes then crawl (LAMMPS's FIRE stalls near 1e-7 this way). When the
 * max force has not halved in STALL steps, the run is finished by cg (the shared line search)
 * from FIRE's point; the report adds both phases' counts. */
#include <stdlib.h>
#include <string.h>

#include "relax_impl.h"

/* The published defaults (LAMMPS min_style fire), with time in units of 1/omega, omega^2
 * the stiffest curvature measured at the start (see stiffest()): dt0 = 0.1 / omega resolves
 * the fastest mode, dtmax = 10 dt0 stays inside semi-implicit Euler's limit 2 / omega. */
#define DT0 0.1 /* times 1/omega */
#define TMAX 10.0
#define TMIN 0.02
#define N_DELAY 20     /* steps with P > 0 before dt may grow */
#define N_NEG_MAX 2000 /* consecutive P <= 0 steps: stuck */
#define FINC 1.1
#define FDEC 0.5
#define ALPHA0 0.25
#define FALPHA 0.99
#define DMAX 0.1         /* largest displacement of a node in one step */
#define NONFINITE_MAX 30 /* back-offs after a NaN/inf before giving up */
#define STALL 1000       /* steps without halving the max force: hand over to the polish */

static double dot(int n, const double *a, const double *b)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}

/* The stiffest curvature omega^2 near x, by two power-iteration steps on finite differences
 * of the gradient (2 evaluations; u, xt, gt are scratch). A unit-free FIRE needs it: a time
 * step beyond 2 / omega blows up before FIRE's braking starts. 0 if unknown. */
static double stiffest(const relax_problem *p, const double *x, const double *g, double *u,
                       double *xt, double *gt, relax_report *r)
{
    int n = p->n;
    double un = sqrt(dot(n, g, g)), xm = 0, lam = 0;
    if (!(un > 0))
        return 0;
    for (int i = 0; i < n; i++) {
        u[i] = g[i] / un;
        xm = fmax(xm, fabs(x[i]));
    }
    double h = 1e-6 * (1 + xm);
    for (int k = 0; k < 2; k++) {
        for (int i = 0; i < n; i++)
            xt[i] = x[i] + h * u[i];
        double f = relax_eval(p, xt, gt, r);
        if (!relax_all_finite(n, f, gt))
            break;
        for (int i = 0; i < n; i++)
            gt[i] = (gt[i] - g[i]) / h; /* ~ H u */
        lam = fmax(lam, dot(n, u, gt));
        un = sqrt(dot(n, gt, gt));
        if (!(un > 0))
            break;
        for (int i = 0; i < n; i++)
            u[i] = gt[i] / un;
    }
    return lam;
}

relax_status relax_fire_run(const relax_problem *p, const relax_settings *s, double *x,
                            relax_report *r)
{
    relax_status st = relax_begin(p, s, x, r);
    if (st != RELAX_CONTINUE)
        return st;
    double t0 = relax_now();
    int n = p->n;
    double *buf = calloc(4 * (size_t)n, sizeof *buf);
    if (!buf)
        return r->status = RELAX_NO_MEMORY;
    double *g = buf, *v = buf + n, *x0 = buf + 2 * n, *g0 = buf + 3 * n;

    double f = relax_eval(p, x, g, r), f0;
    if (!relax_all_finite(n, f, g)) {
        relax_end(r, RELAX_NOT_FINITE, f, n, g);
        free(buf);
        return RELAX_NOT_FINITE;
    }
    double lam = stiffest(p, x, g, v, x0, g0, r), unit = lam > 0 ? 1 / sqrt(lam) : 1;
    memset(v, 0, (size_t)n * sizeof *v);
    double dt = DT0 * unit, dtmax = TMAX * dt, dtmin = TMIN * dt, alpha = ALPHA0;
    int n_pos = 0, n_neg = 0, bad = 0, ref_it = 0, polish = 0;
    double ref = relax_max_force(n, g);

    for (int it = 0;; it++) {
        double mf = relax_max_force(n, g);
        if (relax_test_force(mf, s->ftol) == RELAX_CONVERGED) {
            st = RELAX_CONVERGED;
            break;
        }
        if (mf < 0.5 * ref) {
            ref = mf;
            ref_it = it;
        } else if (it - ref_it > STALL) {
            polish = 1;
            break;
        }
        if ((st = relax_check_budget(s, r, t0)) != RELAX_CONTINUE)
            break;
        r->iterations++;
        double P = -dot(n, g, v); /* power of the force F = -g */
        if (P > 0) {
            n_pos++;
            n_neg = 0;
            if (n_pos > N_DELAY) {
                dt = fmin(dt * FINC, dtmax);
                alpha *= FALPHA;
            }
        } else {
            n_pos = 0;
            if (++n_neg > N_NEG_MAX) { /* stuck uphill: let the line search decide */
                polish = 1;
                break;
            }
            if (it >= N_DELAY) { /* FIRE 2.0's initial delay: no braking at the start */
                if (dt * FDEC >= dtmin)
                    dt *= FDEC;
                alpha = ALPHA0;
            }
            /* Inertia correction: the uphill move happened during the last step, so undo
             * half of it before stopping. */
            for (int i = 0; i < n; i++) {
                x[i] -= 0.5 * dt * v[i];
                v[i] = 0;
            }
        }
        /* Semi-implicit Euler: v += dt F, then mix v toward F (ABC: divided by the bias
         * 1 - (1 - alpha)^(k+1) of a moving average restarted k steps ago), then x. */
        for (int i = 0; i < n; i++)
            v[i] -= dt * g[i];
        double vv = dot(n, v, v), ff = dot(n, g, g);
        double mix = ff > 0 ? alpha * sqrt(vv / ff) : 0;
        double abc = 1 / (1 - pow(1 - alpha, n_pos + 1));
        double vmax = 0;
        for (int i = 0; i < n; i++) {
            v[i] = abc * ((1 - alpha) * v[i] - mix * g[i]);
            if (i % 2)
                vmax = fmax(vmax, hypot(v[i - 1], v[i]));
        }
        if (n % 2)
            vmax = fmax(vmax, fabs(v[n - 1]));
        /* The bias correction can overshoot: no node moves more than DMAX per step. */
        double h = dt * vmax > DMAX ? DMAX / vmax : dt;
        memcpy(x0, x, (size_t)n * sizeof *x);
        memcpy(g0, g, (size_t)n * sizeof *g);
        f0 = f;
        for (int i = 0; i < n; i++)
            x[i] += h * v[i];
        f = relax_eval(p, x, g, r);
        if (!relax_all_finite(n, f, g)) {
            /* Back to the last finite point, at rest, with a smaller step. */
            memcpy(x, x0, (size_t)n * sizeof *x);
            memcpy(g, g0, (size_t)n * sizeof *g);
            f = f0;
            memset(v, 0, (size_t)n * sizeof *v);
            dt = fmax(dt * FDEC, dtmin);
            n_pos = 0;
            if (++bad > NONFINITE_MAX) {
                st = RELAX_NOT_FINITE;
                break;
            }
            continue;
        }
        bad = 0;
    }
    relax_end(r, st, f, n, g);
    free(buf);
    if (!polish)
        return st;
    /* The polish gets what is left of the iteration and time budgets. */
    relax_settings s2 = {s->ftol, s->max_iter - r->iterations, 0};
    if (s2.max_iter <= 0)
        return r->status = RELAX_MAX_ITER;
    if (s->max_seconds > 0 && (s2.max_seconds = s->max_seconds - (relax_now() - t0)) <= 0)
        return r->status = RELAX_TIMEOUT;
    relax_report r2;
    relax_cg_run(p, &s2, x, &r2);
    r->status = r2.status;
    r->iterations += r2.iterations;
    r->evaluations += r2.evaluations;
    r->energy = r2.energy;
    r->max_force = r2.max_force;
    return r->status;
}
