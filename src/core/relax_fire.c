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
#include "vec.h"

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

/* The stiffest curvature omega^2 near x, by two power-iteration steps on finite differences
 * of the gradient (2 evaluations; u, xt, gt are scratch). A unit-free FIRE needs it: a time
 * step beyond 2 / omega blows up before FIRE's braking starts. 0 if unknown. */
static double stiffest(const relax_problem *p, const double *x, const double *g, double *u,
                       double *xt, double *gt, relax_report *r)
{
    int n = p->n;
    double un = sqrt(vec_dot(n, g, g)), xm = 0, lam = 0;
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
        lam = fmax(lam, vec_dot(n, u, gt));
        un = sqrt(vec_dot(n, gt, gt));
        if (!(un > 0))
            break;
        for (int i = 0; i < n; i++)
            u[i] = gt[i] / un;
    }
    return lam;
}

/* FIRE's state between steps. */
typedef struct {
    const relax_problem *p;
    relax_report *r;
    int n;
    double *g, *v, *x0, *g0; /* n each: gradient, velocity, the last point and its gradient */
    double f, dt, dtmax, dtmin, alpha;
    int n_pos, n_neg, bad;
} fire;

/* FIRE 2.0's power test before a step: P = F . v > 0 speeds up after N_DELAY steps, P <= 0
 * slows down, resets the mixing and undoes half of the uphill move (the inertia correction).
 * Returns 0, or 1 if stuck uphill for N_NEG_MAX steps. */
static int fire_power(fire *fr, double *x, int it)
{
    const int n = fr->n;
    double P = -vec_dot(n, fr->g, fr->v); /* power of the force F = -g */
    if (P > 0) {
        fr->n_pos++;
        fr->n_neg = 0;
        if (fr->n_pos > N_DELAY) {
            fr->dt = fmin(fr->dt * FINC, fr->dtmax);
            fr->alpha *= FALPHA;
        }
        return 0;
    }
    fr->n_pos = 0;
    if (++fr->n_neg > N_NEG_MAX)
        return 1;
    if (it >= N_DELAY) { /* FIRE 2.0's initial delay: no braking at the start */
        if (fr->dt * FDEC >= fr->dtmin)
            fr->dt *= FDEC;
        fr->alpha = ALPHA0;
    }
    /* The uphill move happened during the last step, so undo half of it before stopping. */
    for (int i = 0; i < n; i++) {
        x[i] -= 0.5 * fr->dt * fr->v[i];
        fr->v[i] = 0;
    }
    return 0;
}

/* One semi-implicit Euler step: v += dt F, then mix v toward F (ABC: divided by the bias
 * 1 - (1 - alpha)^(k+1) of a moving average restarted k steps ago), then x, then the new
 * gradient. A non-finite result goes back to the last point, at rest, with a smaller step.
 * Returns 0, or 1 after NONFINITE_MAX such back-offs in a row. */
static int fire_move(fire *fr, double *x)
{
    const int n = fr->n;
    double *v = fr->v, *g = fr->g;
    for (int i = 0; i < n; i++)
        v[i] -= fr->dt * g[i];
    double vv = vec_dot(n, v, v), ff = vec_dot(n, g, g);
    double mix = ff > 0 ? fr->alpha * sqrt(vv / ff) : 0;
    double abc = 1 / (1 - pow(1 - fr->alpha, fr->n_pos + 1));
    double vmax = 0;
    for (int i = 0; i < n; i++) {
        v[i] = abc * ((1 - fr->alpha) * v[i] - mix * g[i]);
        if (i % 2)
            vmax = fmax(vmax, hypot(v[i - 1], v[i]));
    }
    if (n % 2)
        vmax = fmax(vmax, fabs(v[n - 1]));
    /* The bias correction can overshoot: no node moves more than DMAX per step. */
    double h = fr->dt * vmax > DMAX ? DMAX / vmax : fr->dt;
    memcpy(fr->x0, x, (size_t)n * sizeof *x);
    memcpy(fr->g0, g, (size_t)n * sizeof *g);
    double f0 = fr->f;
    for (int i = 0; i < n; i++)
        x[i] += h * v[i];
    fr->f = relax_eval(fr->p, x, g, fr->r);
    if (relax_all_finite(n, fr->f, g)) {
        fr->bad = 0;
        return 0;
    }
    memcpy(x, fr->x0, (size_t)n * sizeof *x);
    memcpy(g, fr->g0, (size_t)n * sizeof *g);
    fr->f = f0;
    memset(v, 0, (size_t)n * sizeof *v);
    fr->dt = fmax(fr->dt * FDEC, fr->dtmin);
    fr->n_pos = 0;
    return ++fr->bad > NONFINITE_MAX;
}

/* The FIRE iterations; *polish is set when the max force has stalled (or FIRE is stuck
 * uphill) and cg should finish. */
static relax_status fire_loop(fire *fr, const relax_settings *s, double *x, double t0, int *polish)
{
    const int n = fr->n;
    double ref = relax_max_force(n, fr->g);
    int ref_it = 0;
    for (int it = 0;; it++) {
        double mf = relax_max_force(n, fr->g);
        if (relax_test_force(mf, s->ftol) == RELAX_CONVERGED)
            return RELAX_CONVERGED;
        if (mf < 0.5 * ref) {
            ref = mf;
            ref_it = it;
        } else if (it - ref_it > STALL) {
            *polish = 1;
            return RELAX_CONTINUE;
        }
        relax_status st = relax_check_budget(s, fr->r, t0);
        if (st != RELAX_CONTINUE)
            return st;
        fr->r->iterations++;
        if (fire_power(fr, x, it)) { /* stuck uphill: let the line search decide */
            *polish = 1;
            return RELAX_CONTINUE;
        }
        if (fire_move(fr, x))
            return RELAX_NOT_FINITE;
    }
}

/* cg from FIRE's point with what is left of the iteration and time budgets; the report adds
 * both phases' counts. */
static relax_status fire_polish(const relax_problem *p, const relax_settings *s, double *x,
                                relax_report *r, double t0)
{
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
    fire fr = {p, r, n, buf, buf + n, buf + 2 * n, buf + 3 * n, 0, 0, 0, 0, ALPHA0, 0, 0, 0};
    fr.f = relax_eval(p, x, fr.g, r);
    if (!relax_all_finite(n, fr.f, fr.g)) {
        relax_end(r, RELAX_NOT_FINITE, fr.f, n, fr.g);
        free(buf);
        return RELAX_NOT_FINITE;
    }
    double lam = stiffest(p, x, fr.g, fr.v, fr.x0, fr.g0, r), unit = lam > 0 ? 1 / sqrt(lam) : 1;
    memset(fr.v, 0, (size_t)n * sizeof *fr.v);
    fr.dt = DT0 * unit;
    fr.dtmax = TMAX * fr.dt;
    fr.dtmin = TMIN * fr.dt;
    int polish = 0;
    st = fire_loop(&fr, s, x, t0, &polish);
    relax_end(r, st, fr.f, n, fr.g);
    free(buf);
    return polish ? fire_polish(p, s, x, r, t0) : st;
}
