/* bench_continuation.c - what the continuation protocol along f0 costs and changes: for each
 * seed, the f0 series of one network (common random numbers: every f0 is the same network)
 * relaxed directly (each f0 from the perturbed affine state, realize_run) and by continuation
 * (each f0 from the relaxed state of the one before, realize_run_from), side by side in one
 * process. One row per seed, f0 and protocol: CPU s of the realization, iterations, G/G0,
 * the folded fraction, the stop rule. Defaults: realize's (trust, the stopping rule on G).
 *
 *   bench_continuation W SPAN F0_MIN F0_MAX N_F0 SEED_FIRST SEED_LAST [Q=0.25] [rho_m=0.061]
 *                      [kappa=1e-3]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "realize.h"

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void row(int seed, double f0, const char *proto, double cpu, const realize_result *r)
{
    printf("%d\t%.6g\t%s\t%.3f\t%d\t%.6g\t%.4f\t%s\t%d\n", seed, f0, proto, cpu, r->iterations,
           r->G / r->G0, r->folded_fraction, r->stop_rule, r->converged);
    fflush(stdout);
}

/* One realization at f0 from start (NULL: directly); its relaxed state replaces *state. */
static int run_point(const realize_params *base, double f0, int seed, const char *proto,
                     double **state, int *nodes)
{
    realize_params p = *base;
    p.net.f0 = f0;
    p.net.seed = (uint64_t)seed;
    realize_result r;
    char err[512] = "";
    double t0 = cpu_s();
    if (realize_run_from(&p, *state, *nodes, &r, err, sizeof err) != 0) {
        fprintf(stderr, "bench_continuation: seed %d f0 %g: %s\n", seed, f0, err);
        return -1;
    }
    row(seed, f0, proto, cpu_s() - t0, &r);
    free(*state);
    *state = r.pos;
    *nodes = r.n_nodes;
    r.pos = NULL;
    realize_result_free(&r);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 8) {
        fprintf(stderr, "usage: bench_continuation W SPAN F0_MIN F0_MAX N_F0 SEED_FIRST "
                        "SEED_LAST [Q=] [rho_m=] [kappa=]\n");
        return 2;
    }
    realize_params p;
    realize_params_default(&p);
    p.net.W = atoi(argv[1]);
    p.net.span = strcmp(argv[2], "strand") == 0 ? MOTOR_SPAN_STRAND : MOTOR_SPAN_SEGMENT;
    double f0_min = atof(argv[3]), f0_max = atof(argv[4]);
    int n_f0 = atoi(argv[5]), s_first = atoi(argv[6]), s_last = atoi(argv[7]);
    p.net.Q = 0.25;
    p.net.kappa = 1e-3;
    p.net.rho_m = 0.061;
    for (int i = 8; i < argc; i++) {
        if (!strncmp(argv[i], "Q=", 2))
            p.net.Q = atof(argv[i] + 2);
        else if (!strncmp(argv[i], "rho_m=", 6))
            p.net.rho_m = atof(argv[i] + 6);
        else if (!strncmp(argv[i], "kappa=", 6))
            p.net.kappa = atof(argv[i] + 6);
    }
    p.measure = MEASURE_LINEAR;
    p.fd_dgamma = 0;
    printf("seed\tf0\tprotocol\tcpu_s\titerations\tG_G0\tfolded\tstop_rule\tconverged\n");
    for (int seed = s_first; seed <= s_last; seed++) {
        double *chain = NULL;
        int chain_nodes = 0;
        for (int k = 0; k < n_f0; k++) {
            double f0 = n_f0 > 1 ? f0_min * pow(f0_max / f0_min, (double)k / (n_f0 - 1)) : f0_min;
            double *none = NULL;
            int zero = 0;
            if (run_point(&p, f0, seed, "direct", &none, &zero) ||
                run_point(&p, f0, seed, "continuation", &chain, &chain_nodes))
                return 1;
            free(none);
        }
        free(chain);
    }
    return 0;
}
