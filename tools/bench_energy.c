/* bench_energy.c - ns per (bond + bend) term of one energy+gradient evaluation (energy_eval)
 * on one core, for W = 64, Q = 0.25, kappa = 1e-3 with dipole motors (rho_M 0.061, f0 0.01),
 * at the perturbed affine state at gamma = 0.01. Also times the parts that bound it: a pure
 * gather/scatter pass over the bonds (memory) and the sqrt + division per bond (arithmetic),
 * so the table says which one the evaluation is close to. Usage: bench_energy [W [reps]].
 * Prints one table row per measurement; the last line is a JSON summary. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "energy.h"
#include "net.h"

/* CPU time of this thread: on a machine shared with other jobs, wall time counts the time
 * the scheduler gives to others; CPU time does not (cache pollution remains, hence BEST_OF). */
static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Best of `reps` timings (seconds per call) of `calls` calls of body. The minimum is the
 * number least disturbed by the other users of this shared machine. */
#define BEST_OF(reps, calls, result, body)                                                         \
    do {                                                                                           \
        double best_ = 1e300;                                                                      \
        for (int r_ = 0; r_ < (reps); r_++) {                                                      \
            double t_ = now();                                                                     \
            for (int c_ = 0; c_ < (calls); c_++) {                                                 \
                body;                                                                              \
            }                                                                                      \
            t_ = (now() - t_) / (calls);                                                           \
            if (t_ < best_)                                                                        \
                best_ = t_;                                                                        \
        }                                                                                          \
        (result) = best_;                                                                          \
    } while (0)

static volatile double sink;

/* The memory part of energy_eval alone: per bond gather both ends and the topology, write
 * per-bond scratch, gather it again per triple, scatter per bond to the nodes. No sqrt/div. */
static void gather_scatter(const net *n, const double *pos, double *w, double *grad)
{
    const int nb = n->n_bonds;
    double acc = 0;
    for (int b = 0; b < nb; b++) {
        int a = n->bond_a[b], c = n->bond_c[b];
        double dx = pos[2 * c] - pos[2 * a] + n->bond_nx[b] * n->Lx;
        double dy = pos[2 * c + 1] - pos[2 * a + 1] + n->bond_ny[b] * n->Ly;
        w[3 * b] = dx;
        w[3 * b + 1] = dy;
        w[3 * b + 2] = dx * dy - n->bond_rest[b];
    }
    for (int t = 0; t < n->n_tri; t++) {
        int b1 = n->tri_b1[t], b2 = n->tri_b2[t];
        acc += w[3 * b1] * w[3 * b2 + 1] + w[3 * b1 + 2] * w[3 * b2 + 2];
    }
    memset(grad, 0, sizeof(double) * 2 * (size_t)n->n_nodes);
    for (int b = 0; b < nb; b++) {
        int a = n->bond_a[b], c = n->bond_c[b];
        grad[2 * a] -= w[3 * b];
        grad[2 * a + 1] -= w[3 * b + 1];
        grad[2 * c] += w[3 * b];
        grad[2 * c + 1] += w[3 * b + 1];
    }
    sink = acc;
}

/* The arithmetic part alone: one sqrt and one division per bond on contiguous data. */
static void sqrt_div(int nb, const double *d2, double *out)
{
    for (int b = 0; b < nb; b++)
        out[b] = 1.0 / sqrt(d2[b]);
}

int main(int argc, char **argv)
{
    int W = argc > 1 ? atoi(argv[1]) : 64, reps = argc > 2 ? atoi(argv[2]) : 7;
    net_params p;
    net_params_default(&p);
    p.W = W;
    p.Q = 0.25;
    p.kappa = 1e-3;
    p.rho_m = 0.061;
    p.f0 = 0.01;
    p.motor = MOTOR_DIPOLE;
    p.span = MOTOR_SPAN_SEGMENT; /* the case these timings are kept for */
    p.seed = 1;
    char err[256];
    net *n = net_build(&p, err, sizeof err);
    if (!n) {
        fprintf(stderr, "bench_energy: %s\n", err);
        return 1;
    }
    const int N = n->n_nodes, terms = n->n_bonds + n->n_tri;
    double *pos = malloc(sizeof(double) * 2 * N), *grad = malloc(sizeof(double) * 2 * N);
    double *w = malloc(sizeof(double) * 3 * n->n_bonds), *d2 = malloc(sizeof(double) * n->n_bonds);
    double *o = malloc(sizeof(double) * n->n_bonds);
    if (!pos || !grad || !w || !d2 || !o)
        return 1;
    const double gamma = 0.01;
    net_initial_state(n, gamma, 1e-3, pos);
    for (int b = 0; b < n->n_bonds; b++)
        d2[b] = 0.25 + 1e-3 * (b % 7);
    energy_parts e;
    /* Calls per timing: about 0.1 s each. */
    int calls = (int)(4e6 / terms) + 1;
    double t_eg, t_e, t_mem, t_arith;
    energy_eval(n, pos, gamma, &e, grad); /* warm up caches and the allocator */
    BEST_OF(reps, calls, t_eg, energy_eval(n, pos, gamma, &e, grad));
    BEST_OF(reps, calls, t_e, energy_eval(n, pos, gamma, &e, NULL));
    BEST_OF(reps, calls, t_mem, gather_scatter(n, pos, w, grad));
    BEST_OF(reps, calls, t_arith, sqrt_div(n->n_bonds, d2, o));
    energy_eval(n, pos, gamma, &e, grad);
    double gmax = energy_max_force(N, grad);

    size_t bytes = sizeof(double) * 2 * N * 2                      /* pos, grad */
                   + (sizeof(int) * 4 + sizeof(double) * 6) * (size_t)n->n_bonds /* topology, rest, scratch */
                   + sizeof(int) * 2 * (size_t)n->n_tri + sizeof(int) * 5 * (size_t)n->n_motors;
    printf("# energy_eval, W = %d, Q = 0.25, kappa = 1e-3, dipole motors rho_M = 0.061 f0 = 0.01, "
           "gamma = 0.01 (perturbed affine state), one core, CPU time, best of %d x %d calls\n",
           W, reps, calls);
    printf("# nodes %d, bonds %d, bend triples %d, motors %d, terms (bond + bend) %d, working set "
           "%.2f MB\n",
           N, n->n_bonds, n->n_tri, n->n_motors, terms, bytes / 1e6);
    printf("%-44s %12s %14s\n", "measurement", "us/call", "ns/term");
    printf("%-44s %12.1f %14.2f\n", "energy + gradient (energy_eval)", 1e6 * t_eg, 1e9 * t_eg / terms);
    printf("%-44s %12.1f %14.2f\n", "energy only (grad = NULL)", 1e6 * t_e, 1e9 * t_e / terms);
    printf("%-44s %12.1f %14.2f\n", "gather/scatter only (no sqrt/div)", 1e6 * t_mem,
           1e9 * t_mem / terms);
    printf("%-44s %12.1f %14.2f\n", "1/sqrt per bond only (contiguous)", 1e6 * t_arith,
           1e9 * t_arith / terms);
    printf("{\"W\": %d, \"terms\": %d, \"ns_per_term\": %.3f, \"ns_per_term_energy_only\": %.3f, "
           "\"ns_per_term_gather_scatter\": %.3f, \"ns_per_term_sqrt_div\": %.3f, "
           "\"energy\": %.17g, \"sigma\": %.17g, \"max_force\": %.17g}\n",
           W, terms, 1e9 * t_eg / terms, 1e9 * t_e / terms, 1e9 * t_mem / terms,
           1e9 * t_arith / terms, e.total, e.sigma, gmax);
    free(pos);
    free(grad);
    free(w);
    free(d2);
    free(o);
    net_free(n);
    return 0;
}
