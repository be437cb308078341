/* realize.c - one realization, from parameters to measurements (docs/MODEL.md protocol):
 * build the network, perturb, relax at the working strain (the prestressed state when there
 * are motors), then measure linear response, non-affinity and the strain ramp from there.
 * G0 comes from the very same network (same seed) without motors. */
#include "realize.h"
#include "err.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clock.h"
#include "measure.h"
#include "objective.h"
#include "relax.h"

void realize_params_default(realize_params *p)
{
    memset(p, 0, sizeof *p);
    net_params_default(&p->net);
    p->perturb = 1e-3;
    p->relax = 1;
    snprintf(p->method, sizeof p->method, "%s", REALIZE_DEFAULT_METHOD);
    p->fallback = 1;
    p->ftol = 1e-9; /* docs/ACCURACY.md; folded dipoles floor near 2e-10 */
    p->g_rtol = REALIZE_DEFAULT_G_RTOL;
    p->max_iter = 0; /* the method's own default */
    p->measure = MEASURE_LINEAR;
    p->ramp_min = 1e-3;
    p->ramp_max = 1.0;
    p->ramp_steps = 20;
    p->ramp_log = 1;
    p->sigma_c_factor = 2.0;
    p->fd_dgamma = 1e-4;
}

int realize_params_preset(realize_params *p, const char *name)
{
    int fast = !strcmp(name, "fast");
    if (!fast && strcmp(name, "accurate"))
        return -1;
    /* accurate: newton, which reaches ftol 1e-10 where trust can stall at its floor (a Q = 0
     * ramp stops no_progress at 1e-9, fallback included: docs/PERFORMANCE.md) */
    snprintf(p->method, sizeof p->method, "%s", fast ? REALIZE_DEFAULT_METHOD : "newton");
    p->ftol = fast ? 1e-8 : 1e-10;
    p->g_rtol = fast ? REALIZE_DEFAULT_G_RTOL : 0; /* accurate: relax to the full ftol, always */
    p->max_iter = 0; /* the method's own cap: folded dipoles at W = 32 take ~900 iterations */
    p->fd_dgamma = fast ? 0 : 1e-4;
    return 0;
}

/* State of one realize_run: its settings, clock and accumulated relaxation report. */
typedef struct {
    const realize_params *p;
    realize_result *r;
    double t0;
    int first_failure_recorded;
    int recorded_severe; /* the stop recorded leaves no result (stop_is_severe) */
    int out_of_time;     /* the time budget is used up: measure nothing more */
    int stalled;         /* a relaxation stalled above the rounding floor: the same */
    int escaping;        /* relaxing away from a saddle the last time (relax_at): with newton
                            if fallback */
    double ftol;         /* the tolerance of the relaxations under way: p->ftol, or a rung of
                            the ladder (relax_ladder) */
    double last_force;   /* the max force where the last relaxation ended */
    int on_ladder;       /* the main relaxation goes down the ladder (relax_ladder) */
    int ladder_iters;    /* the iterations of the realization's method on the ladder so far */
    int have_G;          /* r->G and du hold the linear response at the final state (the
                            ladder's last rung), so measure_all does not compute it again */
} run_state;

/* A max force that a stall (no_progress) leaves above REALIZE_STALL_FACTOR ftol: no
 * equilibrium (the one test for realize_stalled and the relaxations of a realization). */
static int above_floor(double max_force, double ftol)
{
    return !(max_force <= REALIZE_STALL_FACTOR * ftol);
}

/* No further relaxation or measurement: every later number would come from an unrelaxed
 * state, so it stays NAN (stop_reason says timeout or no_progress). */
static int halted(const run_state *rs)
{
    return rs->out_of_time || rs->stalled;
}

/* The wall-time left of the realization's budget into s->max_seconds (0: no budget); -1, with
 * out_of_time set, when it is used up. */
static int time_left(run_state *rs, relax_settings *s)
{
    const realize_params *p = rs->p;
    s->max_seconds = 0;
    if (p->max_seconds > 0) {
        s->max_seconds = p->max_seconds - (clock_now_s() - rs->t0);
        if (s->max_seconds <= 0) {
            rs->out_of_time = 1;
            return -1;
        }
    }
    return 0;
}

/* Runs method on pos from a fresh objective (so that a method runs exactly as it would from
 * that state alone) with the realization's settings and method's iteration cap. On the ladder
 * (relax_ladder) the rungs are one relaxation: the realization's method has the cap once, so
 * its iterations on the earlier rungs count against it on the later ones. */
static relax_status relax_method_at(run_state *rs, const net *n, double *pos, double gamma,
                                    const char *method, relax_report *rep)
{
    const realize_params *p = rs->p;
    const relax_method *m = relax_method_find(method); /* checked by realize_run */
    int shared = rs->on_ladder && !strcmp(method, p->method);
    int cap =
        (p->max_iter > 0 ? p->max_iter : m->default_max_iter) - (shared ? rs->ladder_iters : 0);
    relax_settings s = {rs->ftol, cap, 0};
    if (cap <= 0) { /* used up on the earlier rungs */
        rep->iterations = rep->evaluations = 0;
        rep->max_force = rs->last_force;
        return rep->status = RELAX_MAX_ITER;
    }
    if (time_left(rs, &s)) {
        rep->iterations = rep->evaluations = 0;
        rep->max_force = NAN;
        return rep->status = RELAX_TIMEOUT;
    }
    objective o;
    relax_problem prob = objective_init(&o, n, gamma);
    relax_status st = relax_run(method, &prob, &s, pos, rep);
    if (st == RELAX_TIMEOUT)
        rs->out_of_time = 1;
    if (shared)
        rs->ladder_iters += rep->iterations;
    objective_free(&o);
    return st;
}

/* Whether a relaxation by the realization's method that stopped with st goes on with newton:
 * a method other than newton stopped by its budget (its iteration cap, or no step that lowers
 * the energy: trust near its floor, cg at the rounding floor) leaves a state newton can take
 * to the minimum; a broken run (not_finite, no_memory, bad_input) or a used-up time budget
 * does not. The methods are deterministic, so a retry would stop the same way. */
static int falls_back(const realize_params *p, relax_status st)
{
    return p->fallback && strcmp(p->method, "newton") != 0 &&
           (st == RELAX_MAX_ITER || st == RELAX_NO_PROGRESS);
}

/* One relaxation of pos at gamma (with newton's fallback), folded into the realization's
 * totals: iterations and evaluations of both runs, the max force where it ended. With the
 * fallback on, the last relaxation away from a saddle is newton's (relax_at). */
static relax_status relax_once(run_state *rs, const net *n, double *pos, double gamma)
{
    realize_result *r = rs->r;
    if (rs->stalled)
        return RELAX_NO_PROGRESS; /* nothing more is relaxed after a stall */
    relax_report rep;
    const char *method = rs->escaping && rs->p->fallback ? "newton" : rs->p->method;
    relax_status st = relax_method_at(rs, n, pos, gamma, method, &rep);
    if (falls_back(rs->p, st)) {
        r->iterations += rep.iterations;
        r->evaluations += rep.evaluations;
        r->relax_fallback++;
        st = relax_method_at(rs, n, pos, gamma, "newton", &rep);
    }
    r->iterations += rep.iterations;
    r->evaluations += rep.evaluations;
    r->max_force = fmax(r->max_force, rep.max_force);
    rs->last_force = rep.max_force;
    if (st == RELAX_NO_PROGRESS && above_floor(rep.max_force, rs->p->ftol))
        rs->stalled = 1;
    return st;
}

const char *realize_stop_name(int stop)
{
    return stop == REALIZE_SADDLE        ? "saddle"
           : stop == REALIZE_NOT_RELAXED ? "not_relaxed"
                                         : relax_status_name((relax_status)stop);
}

int realize_stalled(const realize_params *p, const realize_result *r)
{
    return r->stop == RELAX_NO_PROGRESS && above_floor(r->max_force, p->ftol);
}

static void set_stop(realize_result *r, int stop)
{
    r->stop = stop;
    snprintf(r->stop_reason, sizeof r->stop_reason, "%s", realize_stop_name(stop));
}

/* The one list of the stops that leave no result (realize.h, realize_outcome): a budget, a
 * broken run, a stall above the rounding floor (stalled). A saddle or a stall at the floor is
 * a result with converged = 0. */
static int stop_outcome(int stop, int stalled)
{
    if (stop == RELAX_MAX_ITER || (stop == RELAX_NO_PROGRESS && stalled))
        return REALIZE_FAILED_REPEATS;
    if (stop == RELAX_TIMEOUT || stop == RELAX_NOT_FINITE || stop == RELAX_NO_MEMORY ||
        stop == RELAX_BAD_INPUT)
        return REALIZE_FAILED_RETRY;
    return REALIZE_RESULT;
}

static int stop_is_severe(const run_state *rs, int stop)
{
    return stop_outcome(stop, rs->stalled) != REALIZE_RESULT;
}

int realize_outcome(const realize_params *p, const realize_result *r)
{
    return r->converged ? REALIZE_RESULT : stop_outcome(r->stop, realize_stalled(p, r));
}

/* The realization's stop: the first failure, unless a later one leaves no result where the
 * first did (a saddle or a stall at the floor, then a timeout or a stall above it). */
static void record_failure(run_state *rs, int stop)
{
    int severe = stop_is_severe(rs, stop);
    if (rs->first_failure_recorded && !(severe && !rs->recorded_severe))
        return;
    rs->r->converged = 0;
    set_stop(rs->r, stop);
    rs->first_failure_recorded = 1;
    rs->recorded_severe = severe;
}

#define MAX_ESCAPES 4

/* Saddle test tolerance: a state relaxed to max force ftol carries residual forces of that
 * size, which shift the curvature of (near-)floppy modes by about ftol/l0 either way, so only
 * eigenvalues below -ftol/l0 are taken as real negative curvature (and never less than a
 * rounding floor relative to the stretch stiffness mu/s). Buckling modes past threshold are
 * far below that. */
static double minimum_tol(double ftol, const net *n)
{
    return fmax(ftol, 1e-12 * n->mu / n->s);
}

/* How far (l0, the largest node displacement) the descent from a saddle looks along its
 * negative mode: a floppy piece is a few bonds long (relax_rigid.c). The measured descent
 * from the W = 96 saddle (docs/PERFORMANCE.md, "Saddles") ends at 1 l0. */
#define ESCAPE_REACH 4.0

/* Moves pos off the saddle it converged to: downhill along its negative mode
 * (measure_negative_mode, relax_mode_descend), starting at the perturbation's amplitude;
 * where that finds no descent, by the seeded perturbation. The noise alone does not leave a
 * weak saddle: its share on the mode is ~0.5 %, and the force it raises there, |lambda| times
 * that, lies far below ftol (W = 96 segment: every escape returned to the saddle). 0, or -1
 * out of memory. */
static int leave_saddle(const run_state *rs, const net *n, double *pos, double gamma)
{
    const realize_params *p = rs->p;
    double *v = malloc(sizeof(double) * 2 * (size_t)n->n_nodes);
    int moved = v ? measure_negative_mode(n, pos, gamma, minimum_tol(rs->ftol, n), v) : -1;
    if (moved == 1) {
        objective o;
        relax_problem prob = objective_init(&o, n, gamma);
        moved = relax_mode_descend(&prob, pos, v, p->perturb, ESCAPE_REACH);
        objective_free(&o);
    }
    free(v);
    if (moved < 0)
        return -1;
    if (!moved)
        for (int i = 0; i < 2 * n->n_nodes; i++)
            pos[i] += p->perturb * n->noise[i];
    return 0;
}

/* Relaxes pos at gamma and makes sure the result is a minimum. A state with zero force can
 * be a saddle (a compressed straight segment beyond its buckling load: exactly so when
 * symmetry keeps it straight, e.g. along a ramp at Q = 0, where each step starts from an
 * equilibrium plus an affine increment). Every relaxer stops there, so the state is moved off
 * it (leave_saddle) and relaxed again. */
static void relax_at(run_state *rs, const net *n, double *pos, double gamma)
{
    const realize_params *p = rs->p;
    relax_status st = relax_once(rs, n, pos, gamma);
    for (int k = 0; st == RELAX_CONVERGED; k++) {
        int m = measure_is_minimum(n, pos, gamma, minimum_tol(rs->ftol, n));
        if (m == 1)
            return;
        if (m < 0) {
            record_failure(rs, RELAX_NO_MEMORY);
            return;
        }
        if (k == MAX_ESCAPES || !(p->perturb > 0)) {
            record_failure(rs, REALIZE_SADDLE);
            return;
        }
        rs->r->saddle_escapes++;
        if (leave_saddle(rs, n, pos, gamma) != 0) {
            record_failure(rs, RELAX_NO_MEMORY);
            return;
        }
        /* The escapes are the realization's method's but the last, which is newton's with the
         * fallback on: trust's model Hessian (a majorizer for closing motors) can hide a
         * negative curvature that newton's exact one follows, so trust can end on a saddle
         * again, but its escape takes tens of iterations where newton's takes hundreds (W =
         * 128 segment: 11, 17 and 34 against 369; docs/PERFORMANCE.md, "Saddles"). */
        rs->escaping = k == MAX_ESCAPES - 1;
        st = relax_once(rs, n, pos, gamma);
        rs->escaping = 0;
    }
    record_failure(rs, st);
}

static void shear_affinely(const net *n, double *pos, double dgamma)
{
    for (int i = 0; i < n->n_nodes; i++)
        pos[2 * i] += dgamma * pos[2 * i + 1];
}

/* The stress at a state into *sigma: 0, or -1 with the message if the energy's scratch space
 * cannot be allocated. */
static int stress_at(const net *n, const double *pos, double gamma, double *sigma, char *err,
                     size_t errlen)
{
    energy_parts e;
    if (energy_eval(n, pos, gamma, &e, NULL) != 0) {
        err_set(err, errlen, "out of memory for the energy of %d nodes", n->n_nodes);
        return -1;
    }
    *sigma = e.sigma;
    return 0;
}

/* The differential modulus K at a relaxed state (and du/dgamma if du is not NULL). */
static int linear_modulus(const net *n, const double *pos, double gamma, double *K, double *du,
                          char *err, size_t errlen)
{
    measure_linear_info li;
    if (measure_linear(n, pos, gamma, &li, du, err, errlen) != 0)
        return -1;
    *K = li.K;
    return 0;
}

static int run_ramp(run_state *rs, const net *n, double *pos, double gamma0, double G0, char *err,
                    size_t errlen)
{
    const realize_params *p = rs->p;
    realize_result *r = rs->r;
    int ns = p->ramp_steps;
    r->curve = calloc((size_t)ns, sizeof *r->curve);
    double *sig = malloc(sizeof(double) * ns), *K = malloc(sizeof(double) * ns);
    if (!r->curve || !sig || !K) {
        free(sig);
        free(K);
        err_set(err, errlen, "ramp: out of memory");
        return -1;
    }
    double g_prev = gamma0;
    for (int k = 0; k < ns; k++) {
        double f = ns > 1 ? (double)k / (ns - 1) : 1.0;
        double g = p->ramp_log ? p->ramp_min * pow(p->ramp_max / p->ramp_min, f)
                               : p->ramp_min + f * (p->ramp_max - p->ramp_min);
        shear_affinely(n, pos, g - g_prev);
        g_prev = g;
        relax_at(rs, n, pos, g);
        if (halted(rs))
            break; /* the curve keeps the steps that were finished */
        energy_parts e;
        if (energy_eval(n, pos, g, &e, NULL) != 0) {
            free(sig);
            free(K);
            err_set(err, errlen, "ramp: out of memory for the energy");
            return -1;
        }
        curve_point *c = &r->curve[k];
        c->gamma = g;
        c->sigma = e.sigma;
        c->energy = e.total;
        c->bend_fraction = realize_bend_fraction(&e);
        if (linear_modulus(n, pos, g, &c->K, NULL, err, errlen) != 0) {
            free(sig);
            free(K);
            return -1;
        }
        sig[k] = c->sigma;
        K[k] = c->K;
        r->n_curve = k + 1;
    }
    r->sigma_c = measure_sigma_c(ns, sig, K, p->sigma_c_factor, G0);
    free(sig);
    free(K);
    return 0;
}

/* G_fd: the stress of the states relaxed at gamma +- h, centred difference. */
static int measure_g_fd(run_state *rs, const net *n, const double *pos, double *tmp, char *err,
                        size_t errlen)
{
    const realize_params *p = rs->p;
    double sp, sm, h = p->fd_dgamma;
    memcpy(tmp, pos, sizeof(double) * 2 * n->n_nodes);
    shear_affinely(n, tmp, h);
    relax_at(rs, n, tmp, p->gamma + h);
    if (stress_at(n, tmp, p->gamma + h, &sp, err, errlen))
        return -1;
    memcpy(tmp, pos, sizeof(double) * 2 * n->n_nodes);
    shear_affinely(n, tmp, -h);
    relax_at(rs, n, tmp, p->gamma - h);
    if (stress_at(n, tmp, p->gamma - h, &sm, err, errlen))
        return -1;
    rs->r->G_fd = halted(rs) ? NAN : (sp - sm) / (2 * h);
    return 0;
}

/* G0 (and Gamma0 with MEASURE_NONAFFINE): the same network and noise without motors, relaxed
 * the same way (tmp: scratch). */
static int measure_g0(run_state *rs, const net *n, double *tmp, char *err, size_t errlen)
{
    const realize_params *p = rs->p;
    realize_result *r = rs->r;
    r->G0 = r->G;
    r->Gamma0 = r->Gamma;
    if (n->n_motors == 0)
        return 0;
    net_params pp = p->net;
    pp.rho_m = 0;
    net *passive = net_build(&pp, err, errlen);
    if (!passive)
        return -1;
    net_initial_state(passive, p->gamma, p->perturb, tmp);
    if (p->relax)
        relax_at(rs, passive, tmp, p->gamma);
    int rc = 0, na = (p->measure & MEASURE_NONAFFINE) != 0;
    double *du0 = na ? malloc(sizeof(double) * 2 * (size_t)passive->n_nodes) : NULL;
    if (na && !du0) {
        err_set(err, errlen, "out of memory for the motor-free twin");
        rc = -1;
    } else if (halted(rs)) {
        r->G0 = NAN;
    } else if ((rc = linear_modulus(passive, tmp, p->gamma, &r->G0, du0, err, errlen)) == 0 && na) {
        r->Gamma0 = measure_nonaffinity(passive, tmp, du0, NULL);
    }
    free(du0);
    net_free(passive);
    return rc;
}

/* Whether the realization measures the linear response G (linear, or the ramp and the
 * non-affinity, which need it). */
static int measures_g(const realize_params *p)
{
    return (p->measure & (MEASURE_LINEAR | MEASURE_RAMP | MEASURE_NONAFFINE)) != 0;
}

/* The measurements at the relaxed state pos: G, G_aff, Gamma, G_fd, G0, then the ramp, none
 * once halted (the linear response of a stalled W = 32 state took 85 s and 80 MB, its
 * relaxation 2 s). */
static int measure_all(run_state *rs, const net *n, const double *pos, double *tmp, double *du,
                       char *err, size_t errlen)
{
    const realize_params *p = rs->p;
    realize_result *r = rs->r;
    if (halted(rs) || !measures_g(p))
        return 0;
    if (!rs->have_G && linear_modulus(n, pos, p->gamma, &r->G, du, err, errlen) != 0)
        return -1;
    measure_affine(p->net.Q, 0.0, NULL, NULL, &r->G_aff);
    if (p->measure & MEASURE_NONAFFINE) {
        r->na_field = malloc(sizeof(double) * 4 * (size_t)(n->n_crosslinks + 1));
        if (!r->na_field) {
            err_set(err, errlen, "out of memory for the non-affine field");
            return -1;
        }
        r->Gamma = measure_nonaffinity(n, pos, du, r->na_field);
        r->n_na = n->n_crosslinks;
    }
    if ((p->measure & MEASURE_LINEAR) && p->fd_dgamma > 0 && p->relax &&
        measure_g_fd(rs, n, pos, tmp, err, errlen))
        return -1;
    if (measure_g0(rs, n, tmp, err, errlen))
        return -1;
    if (!halted(rs) && (p->measure & MEASURE_RAMP)) {
        /* The ramp starts from the relaxed (prestressed) state; sigma_c against G0. */
        memcpy(tmp, pos, sizeof(double) * 2 * n->n_nodes);
        if (run_ramp(rs, n, tmp, p->gamma, r->G0, err, errlen) != 0)
            return -1;
    }
    return 0;
}

/* The failure a rung of the ladder may have recorded, to take back (relax_ladder). */
typedef struct {
    int converged, stop, first_failure_recorded, recorded_severe;
} failure_mark;

static failure_mark failure_mark_get(const run_state *rs)
{
    return (failure_mark){rs->r->converged, rs->r->stop, rs->first_failure_recorded,
                          rs->recorded_severe};
}

static void failure_mark_restore(run_state *rs, failure_mark m)
{
    rs->r->converged = m.converged;
    set_stop(rs->r, m.stop);
    rs->first_failure_recorded = m.first_failure_recorded;
    rs->recorded_severe = m.recorded_severe;
}

/* The first rung of the ladder below the max force mf (the state is there already above it):
 * REALIZE_G_LADDER_TOP / 10^k that the linear response resolves, or ftol. Each rung is 1 / 10^j
 * with 10^j exact, so that it is the double of its decimal (1e-7, not 1e-6 / 10). */
static double ladder_rung_below(const realize_params *p, double mf)
{
    char err[256];
    for (double inv = round(1 / REALIZE_G_LADDER_TOP); 1 / inv > p->ftol * (1 + 1e-9); inv *= 10) {
        double tol = 1 / inv;
        if (tol < mf && measure_linear_check(p->net.kappa, p->net.W, tol, err, sizeof err) == 0)
            return tol;
    }
    return p->ftol;
}

static void set_stop_rule(realize_result *r, const char *rule, double tol)
{
    snprintf(r->stop_rule, sizeof r->stop_rule, "%s", rule);
    r->stop_ftol = tol;
}

/* The stopping rule on G (realize_params.g_rtol): the main relaxation goes down the ladder's
 * tolerances, each rung a verified minimum (relax_at) with G by the linear response there,
 * and stops where two consecutive rungs' G agree within g_rtol relative, or at ftol. Most of
 * an active relaxation's iterations take the max force from ~1e-6 to ftol while G moves by
 * less than 1e-4 relative (docs/ACCURACY.md). A rung that ends on a saddle or a stall at the
 * floor is no result yet: its failure is taken back and the next rung relaxes on from there,
 * compared with no G before it; a failure that leaves no result (a cap, a timeout, a stall
 * above the floor) ends the realization as at ftol. r->max_force is the last rung's. */
static int relax_ladder(run_state *rs, const net *n, double *pos, double *du, char *err,
                        size_t errlen)
{
    const realize_params *p = rs->p;
    realize_result *r = rs->r;
    double mf = INFINITY, G_prev = NAN, folded_prev = NAN, mf0 = r->max_force;
    rs->on_ladder = 1;
    for (rs->ftol = INFINITY;;) {
        /* below the state's max force and the last rung (a stall at the floor can end above it) */
        rs->ftol = ladder_rung_below(p, fmin(mf, rs->ftol));
        int last = rs->ftol == p->ftol;
        failure_mark mark = failure_mark_get(rs);
        r->max_force = mf0;
        rs->have_G = 0;
        relax_at(rs, n, pos, p->gamma);
        mf = rs->last_force;
        if (last || halted(rs) || rs->recorded_severe)
            break;
        if (!r->converged) { /* a saddle: the next rung goes on from it */
            failure_mark_restore(rs, mark);
            G_prev = folded_prev = NAN;
            continue;
        }
        if (linear_modulus(n, pos, p->gamma, &r->G, du, err, errlen) != 0)
            return -1;
        rs->have_G = 1;
        if (mf <= p->ftol) { /* past ftol on this rung: checked as a minimum at ftol too */
            int escapes = r->saddle_escapes;
            rs->ftol = p->ftol;
            relax_at(rs, n, pos, p->gamma);
            rs->have_G = r->saddle_escapes == escapes; /* the state as it was: its G stands */
            set_stop_rule(r, "ftol", p->ftol);
            break;
        }
        double folded = net_folded_fraction(n, pos, p->gamma);
        if (fabs(r->G - G_prev) <= p->g_rtol * fabs(r->G) && folded == folded_prev) {
            set_stop_rule(r, "G", rs->ftol);
            break;
        }
        G_prev = r->G;
        folded_prev = folded;
    }
    if (!r->stop_rule[0]) /* ftol, or the rung where a failure ended it */
        set_stop_rule(r, "ftol", rs->ftol);
    rs->ftol = p->ftol;
    rs->on_ladder = 0;
    return 0;
}

/* The relaxation of the realization's network at gamma: to ftol, or by the stopping rule on
 * G where it is on, G is measured and motors pull (f0 > 0). A passive network's relaxation is
 * quadratic from 1e-6 on (1-2 iterations to ftol), so a rung's linear response and minimum
 * check would cost more than they save (W = 64: 1.61 CPU s against 1.22); with f0 = 0 the
 * network is its motor-free twin, G = G0 to the bit. */
static int relax_main(run_state *rs, const net *n, double *pos, double *du, char *err,
                      size_t errlen)
{
    const realize_params *p = rs->p;
    if (!p->relax)
        return 0;
    if (p->g_rtol > 0 && n->n_motors > 0 && p->net.f0 > 0 && measures_g(p))
        return relax_ladder(rs, n, pos, du, err, errlen);
    relax_at(rs, n, pos, p->gamma);
    set_stop_rule(rs->r, "ftol", p->ftol);
    return 0;
}

static void count_network(const net *n, realize_result *r)
{
    r->n_nodes = n->n_nodes;
    r->n_bonds = n->n_bonds;
    r->n_bend = n->n_tri;
    r->n_crosslinks = n->n_crosslinks;
    r->n_motors = n->n_motors;
    r->n_filaments = n->n_filaments;
    for (int g = 0; g < NET_LENGTH_GROUPS; g++)
        r->n_strands += n->n_strands_by_len[g];
    r->maxwell = net_maxwell_count(n, 0);
    r->area = net_area(n);
}

int realize_run(const realize_params *p, realize_result *r, char *err, size_t errlen)
{
    return realize_run_from(p, NULL, 0, r, err, errlen);
}

int realize_run_from(const realize_params *p, const double *start, int start_nodes,
                     realize_result *r, char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    r->G = r->G_fd = r->G0 = r->G_aff = r->Gamma = r->Gamma0 = r->sigma_c = NAN;
    r->stop_ftol = NAN;
    r->converged = 1;
    set_stop(r, p->relax ? RELAX_CONVERGED : REALIZE_NOT_RELAXED);
    if (realize_params_check(p, err, errlen) != 0)
        return -1;
    run_state rs = {.p = p, .r = r, .t0 = clock_now_s(), .ftol = p->ftol};
    net *n = net_build(&p->net, err, errlen);
    if (!n)
        return -1;
    const int N = n->n_nodes;
    double *pos = malloc(sizeof(double) * 2 * N), *tmp = malloc(sizeof(double) * 2 * N);
    double *du = malloc(sizeof(double) * 2 * N);
    int rc = -1;
    if (!pos || !tmp || !du) {
        err_set(err, errlen, "out of memory for %d nodes", N);
        goto done;
    }
    count_network(n, r);
    if (start && start_nodes != N) {
        err_set(err, errlen, "the start state has %d nodes, the network %d", start_nodes, N);
        goto done;
    }
    if (start)
        memcpy(pos, start, sizeof(double) * 2 * N);
    else
        net_initial_state(n, p->gamma, p->perturb, pos);
    if (relax_main(&rs, n, pos, du, err, errlen) != 0)
        goto done;
    if (energy_eval(n, pos, p->gamma, &r->e, NULL) != 0) {
        err_set(err, errlen, "out of memory for the energy of %d nodes", N);
        goto done;
    }
    r->folded_fraction = net_folded_fraction(n, pos, p->gamma);
    r->motor_length_mean = net_motor_length_mean(n);
    net_folded_by_length(n, pos, p->gamma, r->folded_by_length, r->motors_by_length);
    if (measure_all(&rs, n, pos, tmp, du, err, errlen) != 0)
        goto done;
    r->pos = pos;
    pos = NULL;
    rc = 0;
done:
    r->wall_s = clock_now_s() - rs.t0;
    net_free(n);
    free(pos);
    free(tmp);
    free(du);
    if (rc != 0)
        realize_result_free(r);
    return rc;
}

void realize_result_free(realize_result *r)
{
    free(r->curve);
    free(r->na_field);
    free(r->pos);
    r->pos = NULL;
    r->curve = NULL;
    r->na_field = NULL;
    r->n_curve = r->n_na = 0;
}
