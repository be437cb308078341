/* bench_linear.c - G by exact linear response (measure_linear: one Hessian, one CHOLMOD
 * factorization, one solve) against G_fd = (sigma(+h) - sigma(-h)) / 2h from two Newton
 * relaxations, as realize computes it: W = 64 (argv[1]), Q = 0.25, kappa = 1e-3, passive,
 * seed 1, at the state relaxed at gamma = 0 to max force 1e-12. One TSV row per variant of
 * G_fd (h, ftol). Columns: variant G G_fd rel_diff t_linear_s t_fd_s speedup, CPU seconds. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "energy.h"
#include "measure.h"
#include "net.h"
#include "objective.h"
#include "relax.h"

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static relax_status relax_newton_at(const net *n, double *x, double gamma, double ftol)
{
    objective o;
    relax_problem p = objective_init(&o, n, gamma);
    relax_settings s = {ftol, 2000, 0};
    relax_report r;
    relax_status st = relax_run("newton", &p, &s, x, &r);
    objective_free(&o);
    return st;
}

int main(int argc, char **argv)
{
    net_params p;
    net_params_default(&p);
    p.W = argc > 1 ? atoi(argv[1]) : 64;
    p.Q = 0.25;
    p.kappa = 1e-3;
    p.seed = 1;
    char err[256];
    net *n = net_build(&p, err, sizeof err);
    if (!n) {
        fprintf(stderr, "bench_linear: %s\n", err);
        return 1;
    }
    const int N2 = 2 * n->n_nodes;
    double *x = malloc(sizeof(double) * N2), *t = malloc(sizeof(double) * N2);
    if (!x || !t)
        return 1;
    net_initial_state(n, 0.0, 1e-3, x);
    if (relax_newton_at(n, x, 0.0, 1e-12) != RELAX_CONVERGED)
        fprintf(stderr, "bench_linear: reference relaxation did not reach 1e-12\n");

    measure_linear_info li;
    double c0 = cpu_s();
    int reps = 3;
    for (int k = 0; k < reps; k++)
        if (measure_linear(n, x, 0.0, &li, NULL, err, sizeof err) != 0) {
            fprintf(stderr, "bench_linear: %s\n", err);
            return 1;
        }
    const double t_lin = (cpu_s() - c0) / reps, G = li.K;

    const double hs[] = {1e-4, 1e-4, 1e-5, 1e-3}, fts[] = {1e-10, 1e-12, 1e-12, 1e-12};
    printf("variant\tG\tG_fd\trel_diff\tt_linear_s\tt_fd_s\tspeedup\n");
    for (int v = 0; v < 4; v++) {
        double h = hs[v], sig[2];
        c0 = cpu_s();
        for (int sgn = 0; sgn < 2; sgn++) {
            double dg = sgn ? -h : h;
            memcpy(t, x, sizeof(double) * N2);
            for (int i = 0; i < n->n_nodes; i++)
                t[2 * i] += dg * t[2 * i + 1];
            relax_newton_at(n, t, dg, fts[v]);
            energy_parts e;
            energy_eval(n, t, dg, &e, NULL);
            sig[sgn] = e.sigma;
        }
        double t_fd = cpu_s() - c0, Gfd = (sig[0] - sig[1]) / (2 * h);
        printf("h=%g,ftol=%g\t%.12e\t%.12e\t%.2e\t%.4f\t%.3f\t%.0f\n", h, fts[v], G, Gfd,
               fabs(Gfd - G) / fabs(G), t_lin, t_fd, t_fd / t_lin);
        fflush(stdout);
    }
    free(x);
    free(t);
    net_free(n);
    return 0;
}
