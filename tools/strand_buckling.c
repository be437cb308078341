/* strand_buckling.c - one strand of m = 1..4 lattice segments (m n_sub bonds, no crosslink
 * inside, ends free to hinge) under a dipole motor f0 between its ends (docs/MODEL.md "Motor
 * span"): its buckling load (the f0 at which the straight, compressed strand stops being a
 * minimum: the lowest Hessian eigenvalue beside the three rigid-body zero modes crosses zero)
 * and its folding load (the smallest f0 at which the relaxed strand has |r_ij| < 0.3 m l0,
 * relaxed by Newton from the straight state plus a 1e-3 l0 half-sine), beside the discrete chain's
 * 4 kappa n^2 sin^2(pi / (2 n)) / L^2 (n = m n_sub bonds, L = m l0) and the continuum
 * pi^2 kappa / (m l0)^2. Built with tools/strand_buckling.sh; prints a Markdown table.
 *
 *   strand_buckling KAPPA N_SUB...   (e.g. strand_buckling 1e-3 2 4) */
#include <gsl/gsl_eigen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "energy.h"
#include "net.h"
#include "objective.h"
#include "relax.h"

/* A straight strand along x, every bond compressed to s (1 - F), with a dipole motor f0. */
static net *strand(int m, int n_sub, double kappa, double f0, double F)
{
    const int nb = m * n_sub;
    net *n = net_alloc(nb + 1, nb, nb - 1, 1);
    if (!n)
        return NULL;
    n->W = 8;
    n->n_sub = n_sub;
    n->Lx = n->Ly = 100.0; /* far larger than the strand: no image ever matters */
    n->s = 1.0 / n_sub;
    n->kappa = kappa;
    n->f0 = f0;
    n->motor_eps = 1e-4;
    n->motor = MOTOR_DIPOLE;
    for (int k = 0; k <= nb; k++) {
        n->pos0[2 * k] = 10.0 + k * n->s * (1 - F);
        n->pos0[2 * k + 1] = 10.0;
    }
    for (int b = 0; b < nb; b++) {
        n->bond_a[b] = b;
        n->bond_c[b] = b + 1;
        n->bond_rest[b] = n->s;
    }
    for (int t = 0; t < nb - 1; t++) {
        n->tri_b1[t] = t;
        n->tri_b2[t] = t + 1;
    }
    n->is_crosslink[0] = n->is_crosslink[nb] = 1;
    if (net_strands_find(n) != 0 || n->n_strands != 1) {
        net_free(n);
        return NULL;
    }
    net_motor_place(n, 0, 0);
    return n;
}

/* The buckling eigenvalue of the straight strand at equilibrium under f0: the fourth
 * nearest zero, after the three rigid-body modes. */
static double fourth_eigenvalue(int m, int n_sub, double kappa, double f0)
{
    net *n = strand(m, n_sub, kappa, f0, f0); /* bond force = f0: mu (|d|/s - 1) = -f0 */
    energy_hessian *h = energy_hessian_alloc(n);
    energy_hessian_eval(n, n->pos0, 0.0, h);
    int dim = h->n;
    gsl_matrix *A = gsl_matrix_calloc(dim, dim);
    for (int r = 0; r < dim; r++)
        for (int q = h->row_ptr[r]; q < h->row_ptr[r + 1]; q++)
            gsl_matrix_set(A, r, h->col[q], h->val[q]);
    gsl_vector *ev = gsl_vector_alloc(dim);
    gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc(dim);
    gsl_eigen_symm(A, ev, w);
    /* The three rigid-body modes are the eigenvalues nearest zero; the buckling mode is the
     * next one in |lambda|, of either sign. */
    double *a = malloc(sizeof(double) * ev->size);
    for (size_t i = 0; i < ev->size; i++)
        a[i] = gsl_vector_get(ev, i);
    for (int k = 0; k < 4; k++) /* selection of the four smallest |lambda| */
        for (size_t i = k + 1; i < ev->size; i++)
            if (fabs(a[i]) < fabs(a[k])) {
                double t = a[i];
                a[i] = a[k];
                a[k] = t;
            }
    double lam = a[3];
    free(a);
    gsl_eigen_symm_free(w);
    gsl_vector_free(ev);
    gsl_matrix_free(A);
    energy_hessian_free(h);
    net_free(n);
    return lam;
}

/* |r_ij| / (m l0) of the strand relaxed under f0 from the straight state plus a half-sine. */
static double relaxed_span(int m, int n_sub, double kappa, double f0, int *converged)
{
    net *n = strand(m, n_sub, kappa, f0, 0.0);
    const int N = n->n_nodes;
    double *x = malloc(sizeof(double) * 2 * N);
    for (int k = 0; k < N; k++) {
        x[2 * k] = n->pos0[2 * k];
        x[2 * k + 1] = n->pos0[2 * k + 1] + 1e-3 * sin(M_PI * k / (N - 1));
    }
    objective o;
    relax_problem prob = objective_init(&o, n, 0.0);
    relax_settings s = {1e-12, 5000, 0};
    relax_report rep;
    *converged = relax_run("newton", &prob, &s, x, &rep) == RELAX_CONVERGED;
    objective_free(&o);
    double rx, ry;
    net_image_vector(n, x, 0.0, n->motor_i[0], n->motor_j[0], n->motor_nx[0], n->motor_ny[0], &rx,
                     &ry);
    free(x);
    net_free(n);
    return hypot(rx, ry) / m;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: strand_buckling KAPPA N_SUB...\n");
        return 2;
    }
    const double kappa = atof(argv[1]);
    printf("| m | n_sub | buckling f_b / kappa | discrete 4 n^2 sin^2(pi/2n) / m^2 | "
           "pi^2 / m^2 | folding f_fold / kappa | r/(m l0) at 1.02 f_b | at 1.5 f_b |\n"
           "| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (int a = 2; a < argc; a++) {
        int n_sub = atoi(argv[a]);
        for (int m = 1; m <= 4; m++) {
            int nb = m * n_sub, conv_all = 1, conv;
            double disc = 4.0 * nb * nb * pow(sin(M_PI / (2.0 * nb)), 2) / (m * m);
            /* buckling: bisect the sign of the fourth eigenvalue */
            double lo = 0.2 * disc * kappa, hi = 3 * disc * kappa;
            for (int it = 0; it < 60; it++) {
                double mid = 0.5 * (lo + hi);
                *(fourth_eigenvalue(m, n_sub, kappa, mid) > 0 ? &lo : &hi) = mid;
            }
            double fb = 0.5 * (lo + hi);
            /* folding: scan up from f_b by 2 % steps, then bisect */
            double flo = fb, fhi = NAN;
            for (double f = fb * 1.02; f < 50 * fb; f *= 1.02) {
                int folded = relaxed_span(m, n_sub, kappa, f, &conv) < 0.3;
                conv_all &= conv;
                if (folded) {
                    fhi = f;
                    break;
                }
                flo = f;
            }
            for (int it = 0; it < 30 && isfinite(fhi); it++) {
                double mid = 0.5 * (flo + fhi);
                int folded = relaxed_span(m, n_sub, kappa, mid, &conv) < 0.3;
                conv_all &= conv;
                *(folded ? &fhi : &flo) = mid;
            }
            double r1 = relaxed_span(m, n_sub, kappa, 1.02 * fb, &conv);
            conv_all &= conv;
            double r2 = relaxed_span(m, n_sub, kappa, 1.5 * fb, &conv);
            conv_all &= conv;
            printf("| %d | %d | %.4f | %.4f | %.4f | %.4f%s | %.3f | %.3f |\n", m, n_sub,
                   fb / kappa, disc, M_PI * M_PI / (m * m), fhi / kappa,
                   conv_all ? "" : " (not all relaxations converged)", r1, r2);
        }
    }
    return 0;
}
