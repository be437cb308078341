/* bench_relax.c - the relaxer benchmark: W = 64, Q = 0.25, kappa = 1e-3 at
 * gamma = 0.01 from the perturbed affine state (net_initial_state, perturb 1e-3), relaxed to
 * max force <= ftol by each method, timed in one process. Also writes the same initial state
 * for LAMMPS (export_lammps), so LAMMPS minimizes exactly the state motornet starts from.
 *
 *   bench_relax CASE W FTOL MAX_SECONDS METHOD...   one TSV row per method on stdout
 *   bench_relax CASE W export PATH                  writes PATH, PATH.in (PATH.table)
 *
 * CASE: passive | restlength | dipole (rho_M = 0.061, f0 = 0.01). Columns: case method
 * status iterations evaluations hessians wall_s cpu_s fdf_s hess_s energy max_force, where
 * fdf_s and hess_s are the CPU seconds spent in energy+gradient and in Hessian assembly (the
 * rest of a Newton run is the factorization and solves). The final energy and max force are
 * recomputed from the returned state with energy_eval. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "energy.h"
#include "export.h"
#include "net.h"
#include "objective.h"
#include "relax.h"

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The core's network objective, with CPU time and call counts of its two callbacks. */
typedef struct {
    objective inner;
    relax_problem base;
    long n_fdf, n_hess;
    double t_fdf, t_hess;
} timed_objective;

static double obj_fdf(void *ctx, const double *x, double *grad)
{
    timed_objective *o = ctx;
    double t = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    double f = o->base.fdf(o->base.ctx, x, grad);
    o->n_fdf++;
    o->t_fdf += clock_s(CLOCK_PROCESS_CPUTIME_ID) - t;
    return f;
}

static int obj_hess(void *ctx, const double *x, relax_sparse *out)
{
    timed_objective *o = ctx;
    double t = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    int rc = o->base.hess(o->base.ctx, x, out);
    o->n_hess++;
    o->t_hess += clock_s(CLOCK_PROCESS_CPUTIME_ID) - t;
    return rc;
}

static int set_case(net_params *p, const char *c)
{
    if (!strcmp(c, "passive"))
        return 0;
    p->rho_m = 0.061;
    p->f0 = 0.01;
    p->span = MOTOR_SPAN_SEGMENT; /* the case these timings are kept for */
    if (!strcmp(c, "restlength"))
        p->motor = MOTOR_RESTLENGTH;
    else if (!strcmp(c, "dipole"))
        p->motor = MOTOR_DIPOLE;
    else
        return -1;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr,
                "usage: bench_relax CASE W FTOL MAX_SECONDS METHOD... | CASE W export PATH\n");
        return 2;
    }
    net_params p;
    net_params_default(&p);
    p.W = atoi(argv[2]);
    p.Q = 0.25;
    p.kappa = 1e-3;
    p.seed = 1;
    const double gamma = 0.01, perturb = 1e-3;
    char err[256];
    if (set_case(&p, argv[1]) != 0) {
        fprintf(stderr, "bench_relax: unknown case '%s'\n", argv[1]);
        return 2;
    }
    net *n = net_build(&p, err, sizeof err);
    if (!n) {
        fprintf(stderr, "bench_relax: %s\n", err);
        return 1;
    }
    const int N = n->n_nodes;
    double *x0 = malloc(sizeof(double) * 2 * N), *x = malloc(sizeof(double) * 2 * N);
    double *g = malloc(sizeof(double) * 2 * N);
    if (!x0 || !x || !g)
        return 1;
    net_initial_state(n, gamma, perturb, x0);
    if (!strcmp(argv[3], "export")) {
        if (export_lammps(n, x0, gamma, argv[4], err, sizeof err) != 0) {
            fprintf(stderr, "bench_relax: %s\n", err);
            return 1;
        }
        return 0;
    }
    const double ftol = atof(argv[3]), max_s = atof(argv[4]);
    for (int k = 5; k < argc; k++) {
        const char *m = argv[k];
        memcpy(x, x0, sizeof(double) * 2 * N);
        timed_objective o = {0};
        o.base = objective_init(&o.inner, n, gamma);
        relax_problem prob = {.n = 2 * N, .fdf = obj_fdf, .hess = obj_hess, .ctx = &o};
        /* realize's caps: 2000 Newton iterations, 500000 for the gradient methods. */
        relax_settings s = {ftol, !strcmp(m, "newton") ? 2000 : 500000, max_s};
        relax_report rep;
        double w0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
        relax_status st = relax_run(m, &prob, &s, x, &rep);
        double wall = clock_s(CLOCK_MONOTONIC) - w0, cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
        energy_parts e;
        energy_eval(n, x, gamma, &e, g);
        printf("%s\t%s\t%s\t%d\t%d\t%ld\t%.3f\t%.3f\t%.3f\t%.3f\t%.15e\t%.3e\n", argv[1], m,
               relax_status_name(st), rep.iterations, rep.evaluations, o.n_hess, wall, cpu, o.t_fdf,
               o.t_hess, e.total, energy_max_force(N, g));
        fflush(stdout);
        objective_free(&o.inner);
    }
    free(x0);
    free(x);
    free(g);
    net_free(n);
    return 0;
}
