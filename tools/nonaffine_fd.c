/* nonaffine_fd.c - checks one realization's non-affinity Gamma (linear response) against a
 * finite difference, and says where its non-affine displacement sits. Relaxes the network as
 * realize does (method trust, fallback newton) at ftol, then from that state relaxes at
 * gamma = +-h (affinely sheared start, newton, the same ftol) and takes v_fd = (x+ - x-) / 2h;
 * Gamma_fd is measure_nonaffinity of v_fd. Prints one line: Gamma (linear response), Gamma_fd,
 * the null modes projected out of v, the motors folded at 0, +h and -h, the share of
 * sum |u_na|^2 on the top 1 % of crosslinks and the box fraction of the smallest disc (about
 * the top node, periodic) holding half of it. With a FILE argument it writes the field
 * "x y dx dy" per crosslink there.
 *
 *   nonaffine_fd W RHO_M F0 SPAN SEED [ftol=1e-12] [h=1e-5] [FILE]
 *
 * Built against the library as tools/strand_buckling.sh does (after `make`):
 *   cc -std=c11 -D_XOPEN_SOURCE=700 -O2 -Iinclude -I/usr/include/suitesparse -fopenmp \
 *      tools/nonaffine_fd.c build/libmotornet.a -lgsl -lgslcblas -lcholmod -lm \
 *      -o build/tools/nonaffine_fd
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "measure.h"
#include "net.h"
#include "objective.h"
#include "realize.h"
#include "relax.h"

static int cmp_desc(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x < y) - (x > y);
}

static int cmp_asc(const void *a, const void *b)
{
    return cmp_desc(b, a);
}

/* Relaxes pos at strain g by newton to ftol; returns the status. */
static relax_status relax_newton(const net *n, double *pos, double g, double ftol)
{
    objective o = {0};
    relax_problem pr = objective_init(&o, n, g);
    relax_settings s = {ftol, 2000, 0};
    relax_report rep;
    relax_status st = relax_run("newton", &pr, &s, pos, &rep);
    objective_free(&o);
    return st;
}

/* Share of sum w on the top 1 % of the nc entries, and the box fraction of the smallest disc
 * about the largest entry's node that holds half of sum w (minimum image). */
static void concentration(const double *field, int nc, double Lx, double Ly, double *top1,
                          double *half_area)
{
    double *w = malloc(sizeof(double) * nc), *d = malloc(sizeof(double) * 2 * nc), tot = 0;
    int imax = 0;
    for (int k = 0; k < nc; k++) {
        w[k] = field[4 * k + 2] * field[4 * k + 2] + field[4 * k + 3] * field[4 * k + 3];
        tot += w[k];
        if (w[k] > w[imax])
            imax = k;
    }
    for (int k = 0; k < nc; k++) {
        double dx = field[4 * k] - field[4 * imax], dy = field[4 * k + 1] - field[4 * imax + 1];
        dx -= Lx * round(dx / Lx);
        dy -= Ly * round(dy / Ly);
        d[2 * k] = hypot(dx, dy);
        d[2 * k + 1] = w[k];
    }
    qsort(w, nc, sizeof(double), cmp_desc);
    double s = 0;
    for (int k = 0; k < (nc + 99) / 100; k++)
        s += w[k];
    *top1 = s / tot;
    /* the (distance, weight) pairs by distance, nearest first */
    qsort(d, nc, 2 * sizeof(double), cmp_asc);
    s = 0;
    double r = 0;
    for (int k = 0; k < nc && s < 0.5 * tot; k++) {
        s += d[2 * k + 1];
        r = d[2 * k];
    }
    *half_area = M_PI * r * r / (Lx * Ly);
    free(w);
    free(d);
}

int main(int argc, char **argv)
{
    if (argc < 6) {
        fprintf(stderr, "usage: nonaffine_fd W RHO_M F0 segment|strand SEED [ftol] [h] [FILE]\n");
        return 2;
    }
    realize_params p;
    realize_params_default(&p);
    p.net.W = atoi(argv[1]);
    p.net.rho_m = atof(argv[2]);
    p.net.f0 = atof(argv[3]);
    p.net.span = strcmp(argv[4], "strand") == 0 ? MOTOR_SPAN_STRAND : MOTOR_SPAN_SEGMENT;
    p.net.seed = strtoull(argv[5], NULL, 10);
    p.ftol = argc > 6 ? atof(argv[6]) : 1e-12;
    double h = argc > 7 ? atof(argv[7]) : 1e-5;
    strcpy(p.method, "trust");
    p.measure = MEASURE_LINEAR | MEASURE_NONAFFINE;
    p.fd_dgamma = 0;
    char err[256];
    realize_result r;
    if (realize_run(&p, &r, err, sizeof err) != 0) {
        fprintf(stderr, "nonaffine_fd: %s\n", err);
        return 1;
    }
    net *n = net_build(&p.net, err, sizeof err);
    int N2 = 2 * n->n_nodes;
    double *v = malloc(sizeof(double) * N2), *xp = malloc(sizeof(double) * N2),
           *xm = malloc(sizeof(double) * N2);
    measure_linear_info li;
    if (measure_linear(n, r.pos, 0, &li, v, err, sizeof err) != 0) {
        fprintf(stderr, "nonaffine_fd: %s\n", err);
        return 1;
    }
    memcpy(xp, r.pos, sizeof(double) * N2);
    memcpy(xm, r.pos, sizeof(double) * N2);
    for (int i = 0; i < n->n_nodes; i++) {
        xp[2 * i] += h * r.pos[2 * i + 1];
        xm[2 * i] -= h * r.pos[2 * i + 1];
    }
    relax_status sp = relax_newton(n, xp, h, p.ftol), sm = relax_newton(n, xm, -h, p.ftol);
    for (int i = 0; i < N2; i++)
        v[i] = (xp[i] - xm[i]) / (2 * h);
    double gfd = measure_nonaffinity(n, r.pos, v, NULL), top1, half;
    concentration(r.na_field, r.n_na, n->Lx, n->Ly, &top1, &half);
    printf("seed %s G %.6g Gamma %.6g Gamma_fd %.6g (h %g, %s/%s) null_modes %d shift %.3g "
           "folded %.4f/%.4f/%.4f top1%% %.3f half_disc_area %.4f Gamma0 %.6g stop %s\n",
           argv[5], r.G, r.Gamma, gfd, h, relax_status_name(sp), relax_status_name(sm),
           li.null_modes, li.shift, r.folded_fraction, net_folded_fraction(n, xp, h),
           net_folded_fraction(n, xm, -h), top1, half, r.Gamma0, r.stop_reason);
    if (argc > 8) {
        FILE *f = fopen(argv[8], "w");
        for (int k = 0; f && k < r.n_na; k++)
            fprintf(f, "%.9g %.9g %.9g %.9g\n", r.na_field[4 * k], r.na_field[4 * k + 1],
                    r.na_field[4 * k + 2], r.na_field[4 * k + 3]);
        if (f)
            fclose(f);
    }
    free(v);
    free(xp);
    free(xm);
    net_free(n);
    realize_result_free(&r);
    return 0;
}
