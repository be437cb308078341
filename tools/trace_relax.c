/* trace_relax.c - why a relaxation takes the iterations it takes: runs one method
 * on the prestressed state of realize (gamma = 0, perturb 1e-3) and, seen from outside the
 * method through its two callbacks, prints one line per Hessian request (= one Newton-type
 * iteration): the energy evaluations since the last one (1 = full step taken, k = k - 1
 * halvings, 40 = rejected), the accepted fraction t of the step, the Levenberg-Marquardt
 * shift lambda that the step implies, lambda_eff = -(g + H s/t) . s / (s . s) (0 for a pure
 * Newton step), the max force, the motors folded (r < 0.3) and the motors whose fold state
 * changed since the last iteration. A summary at the end. Nothing here changes the method.
 *
 * Environment (to take trust apart): NOMODEL=1 steps on the exact Hessian instead of the
 * objective's model Hessian, NORETRACT=1 drops the retraction, DUMP=K prints the geometry
 * around the node with the max force at iteration K (DUMPNODE=J: around node J instead),
 * STEPDUMP=K the 12 nodes that moved most in each step of iterations K..K+5 (the floppy piece
 * a walk moves, relax_rigid.c). Each line ends with the node of the max force and the node that
 * moved most in the step.
 *
 *   trace_relax METHOD W F0 [motor=dipole|restlength] [span=segment|strand] [rho_m=0.061]
 *               [kappa=1e-3] [Q=0.25] [seed=1] [ftol=1e-9] [quiet]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "energy.h"
#include "net.h"
#include "objective.h"
#include "relax.h"

typedef struct {
    const net *n;
    relax_problem base;
    int N2, quiet;
    long n_fdf, fdf_at_hess;
    double *x_prev, *g_prev, *g_last, *x_last, *Hv, *folded_r;
    relax_sparse H_prev;
    double *Hval;
    int *fold_prev, iter, n_full, n_damped, n_reject, n_changes, n_unfold;
    int last_change_iter, *first_fold_iter;
    double drmax;
    energy_parts e_prev, e_cur;
    const double *model_prev; /* (const double *)1: exact Hessian */
} tracer;

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double tr_fdf(void *ctx, const double *x, double *g)
{
    tracer *t = ctx;
    double f = t->base.fdf(t->base.ctx, x, g);
    if (getenv("PARTS")) {
        energy_parts e;
        energy_eval(t->n, x, 0, &e, NULL);
        if (t->iter > 0 && memcmp(x, t->x_prev, sizeof(double) * t->N2)) {
            double gp = 0, php = 0;
            for (int i = 0; i < t->N2; i++) {
                double hv = 0, pi = x[i] - t->x_prev[i];
                for (int q = t->H_prev.row_ptr[i]; q < t->H_prev.row_ptr[i + 1]; q++)
                    hv += t->Hval[q] * (x[t->H_prev.col[q]] - t->x_prev[t->H_prev.col[q]]);
                gp += t->g_prev[i] * pi;
                php += pi * hv;
            }
            printf("   trial dE %.3e pred %.3e | dstretch %.3e dbend %.3e dmotor %.3e\n",
                   e.total - t->e_prev.total, gp + 0.5 * php, e.stretch - t->e_prev.stretch,
                   e.bend - t->e_prev.bend, e.motor - t->e_prev.motor);
        } else
            t->e_cur = e;
    }
    memcpy(t->x_last, x, sizeof(double) * t->N2);
    t->drmax = 0;
    for (int m = 0; m < t->n->n_motors && t->iter > 0; m++) {
        int i = t->n->motor_i[m], j = t->n->motor_j[m];
        double dx = (x[2 * j] - x[2 * i]) - (t->x_prev[2 * j] - t->x_prev[2 * i]);
        double dy = (x[2 * j + 1] - x[2 * i + 1]) - (t->x_prev[2 * j + 1] - t->x_prev[2 * i + 1]);
        t->drmax = fmax(t->drmax, hypot(dx, dy) / t->n->motor_eps);
    }
    memcpy(t->g_last, g, sizeof(double) * t->N2);
    t->n_fdf++;
    return f;
}

static double motor_r(const net *n, const double *x, int m)
{
    int i = n->motor_i[m], j = n->motor_j[m];
    double rx = x[2 * j] - x[2 * i] + n->motor_nx[m] * n->Lx;
    double ry = x[2 * j + 1] - x[2 * i + 1] + n->motor_ny[m] * n->Ly;
    return hypot(rx, ry);
}

/* 1 if node k is an inner node of motor m's strand (a node of its bonds other than its two
 * ends; net.h: strand motor_strand[m], -1 on a hand-built motor without one). */
static int motor_inner(const net *n, int m, int k)
{
    int s = n->motor_strand[m];
    if (s < 0 || k == n->motor_i[m] || k == n->motor_j[m])
        return 0;
    for (int q = n->strand_ptr[s]; q < n->strand_ptr[s + 1]; q++) {
        int b = n->strand_bonds[q];
        if (n->bond_a[b] == k || n->bond_c[b] == k)
            return 1;
    }
    return 0;
}

static void dump(const net *n, const double *x, const double *g, int k)
{
    printf("node %d force (%.3e, %.3e) crosslink %d\n", k, g[2 * k], g[2 * k + 1],
           n->is_crosslink[k]);
    for (int b = 0; b < n->n_bonds; b++) {
        int a = n->bond_a[b], c = n->bond_c[b];
        if (a != k && c != k)
            continue;
        double dx = x[2 * c] - x[2 * a] + n->bond_nx[b] * n->Lx,
               dy = x[2 * c + 1] - x[2 * a + 1] + n->bond_ny[b] * n->Ly;
        printf("  bond %d: %d -> %d d (%.6f, %.6f) len-rest %.3e fil %d xl(a)=%d xl(c)=%d\n", b, a,
               c, dx, dy, hypot(dx, dy) - n->bond_rest[b], n->bond_fil[b], n->is_crosslink[a],
               n->is_crosslink[c]);
        for (int q = 0; q < n->n_bonds; q++) {
            int a2 = n->bond_a[q], c2 = n->bond_c[q];
            if (q == b || !(a2 == a || a2 == c || c2 == a || c2 == c))
                continue;
            double ex = x[2 * c2] - x[2 * a2] + n->bond_nx[q] * n->Lx,
                   ey = x[2 * c2 + 1] - x[2 * a2 + 1] + n->bond_ny[q] * n->Ly;
            printf("     nb bond %d: %d -> %d dir (%.4f, %.4f) len %.6f fil %d\n", q, a2, c2,
                   ex / hypot(ex, ey), ey / hypot(ex, ey), hypot(ex, ey), n->bond_fil[q]);
        }
    }
    for (int m = 0; m < n->n_motors; m++)
        if (motor_inner(n, m, k) || n->motor_i[m] == k || n->motor_j[m] == k)
            printf("  motor %d: %d -> %d, r/eps %.4f\n", m, n->motor_i[m], n->motor_j[m],
                   motor_r(n, x, m) / n->motor_eps);
}

/* The nodes that moved most in the last step, largest first, with their displacement. */
static void step_dump(const tracer *t, const double *x)
{
    enum { TOP = 12 };
    int top[TOP];
    double sz[TOP];
    for (int q = 0; q < TOP; q++)
        top[q] = -1, sz[q] = 0;
    for (int k = 0; k < t->N2 / 2; k++) {
        double s = hypot(x[2 * k] - t->x_prev[2 * k], x[2 * k + 1] - t->x_prev[2 * k + 1]);
        for (int q = 0; q < TOP; q++)
            if (s > sz[q]) {
                memmove(top + q + 1, top + q, sizeof(int) * (TOP - 1 - q));
                memmove(sz + q + 1, sz + q, sizeof(double) * (TOP - 1 - q));
                top[q] = k, sz[q] = s;
                break;
            }
    }
    printf("  moved:");
    for (int q = 0; q < TOP && top[q] >= 0; q++)
        printf(" %d (%.2e, %.2e) at (%.4f, %.4f);", top[q], x[2 * top[q]] - t->x_prev[2 * top[q]],
               x[2 * top[q] + 1] - t->x_prev[2 * top[q] + 1], x[2 * top[q]], x[2 * top[q] + 1]);
    printf("\n");
}

static int tr_hess(void *ctx, const double *x, relax_sparse *out)
{
    tracer *t = ctx;
    const int N2 = t->N2;
    long evals = t->n_fdf - t->fdf_at_hess;
    int moved = t->iter > 0 && memcmp(x, t->x_prev, sizeof(double) * N2) != 0;
    double lam = NAN, tfrac = NAN;
    if (t->iter > 0 && moved) {
        tfrac = ldexp(1.0, -(int)(evals - 1));
        /* s = x - x_prev = t p, (H + lambda I) p = -g: lambda = -(g + H p).p / p.p */
        double num = 0, den = 0;
        for (int i = 0; i < N2; i++) {
            double hv = 0;
            for (int q = t->H_prev.row_ptr[i]; q < t->H_prev.row_ptr[i + 1]; q++)
                hv += t->Hval[q] * (x[t->H_prev.col[q]] - t->x_prev[t->H_prev.col[q]]);
            double p = (x[i] - t->x_prev[i]) / tfrac;
            num += (t->g_prev[i] + hv / tfrac) * p;
            den += p * p;
        }
        lam = -num / den;
        if (evals == 1)
            t->n_full++;
        else
            t->n_damped++;
    } else if (t->iter > 0)
        t->n_reject++;
    /* the gradient at x: the last evaluation was at x unless the last step was rejected */
    int nf = 0, changes = 0;
    char list[256] = "";
    size_t len = 0;
    for (int m = 0; m < t->n->n_motors; m++) {
        double r = motor_r(t->n, x, m);
        int f = r < 0.3;
        nf += f;
        if (t->iter > 0 && f != t->fold_prev[m]) {
            changes++;
            t->n_changes++;
            t->n_unfold += !f;
            t->last_change_iter = t->iter;
            if (len < sizeof list - 16)
                len += (size_t)snprintf(list + len, sizeof list - len, " %c%d", f ? '+' : '-', m);
        }
        if (f && t->first_fold_iter[m] < 0)
            t->first_fold_iter[m] = t->iter;
        t->fold_prev[m] = f;
    }
    double mf = energy_max_force(N2 / 2, t->g_last);
    int kmax = 0;
    double smax = 0;
    int kstep = -1;
    for (int k = 0; k < N2 / 2; k++) {
        if (hypot(t->g_last[2 * k], t->g_last[2 * k + 1]) >= mf)
            kmax = k;
        double sk = hypot(x[2 * k] - t->x_prev[2 * k], x[2 * k + 1] - t->x_prev[2 * k + 1]);
        if (sk > smax)
            smax = sk, kstep = k;
    }
    const char *kind = "net";
    double rk = 0;
    for (int m = 0; m < t->n->n_motors; m++) {
        if (t->n->motor_i[m] == kmax || t->n->motor_j[m] == kmax)
            kind = "motor_end", rk = motor_r(t->n, x, m) / t->n->motor_eps;
        if (motor_inner(t->n, m, kmax))
            kind = "motor_mid", rk = motor_r(t->n, x, m) / t->n->motor_eps;
    }
    if (!t->quiet)
        printf(
            "it %5d evals %2ld t %-9.3g lambda %-10.3g maxF %-9.3g step %-9.3g at %s r/eps %-8.3g "
            "dr/eps %-8.3g folded %3d changed %d%s node %d stepnode %d\n",
            t->iter, evals, tfrac, lam, mf, smax, kind, rk, t->drmax, nf, changes, list, kmax,
            kstep);
    if (getenv("STEPDUMP") && t->iter >= atoi(getenv("STEPDUMP")) &&
        t->iter < atoi(getenv("STEPDUMP")) + 6)
        step_dump(t, x);
    if (getenv("DUMP") && t->iter == atoi(getenv("DUMP")))
        dump(t->n, x, t->g_last, getenv("DUMPNODE") ? atoi(getenv("DUMPNODE")) : kmax);
    int rc = t->model_prev != (const double *)1
                 ? t->base.hess_model(t->base.ctx, x, t->model_prev, out)
                 : t->base.hess(t->base.ctx, x, out);
    t->model_prev = (const double *)1;
    if (rc == 0) {
        if (!t->Hval && !(t->Hval = malloc(sizeof(double) * (size_t)out->nnz)))
            return -1;
        t->H_prev = *out;
        memcpy(t->Hval, out->val, sizeof(double) * out->nnz);
    }
    memcpy(t->x_prev, x, sizeof(double) * N2);
    memcpy(t->g_prev, t->g_last, sizeof(double) * N2);
    energy_eval(t->n, x, 0, &t->e_prev, NULL);
    t->fdf_at_hess = t->n_fdf;
    t->iter++;
    return rc;
}

static int tr_hess_model(void *ctx, const double *x, const double *x_prev, relax_sparse *out)
{
    tracer *t = ctx;
    t->model_prev = x_prev;
    return tr_hess(ctx, x, out);
}

static void tr_retract(void *ctx, const double *x, double *xt, double max_force)
{
    tracer *t = ctx;
    t->base.retract(t->base.ctx, x, xt, max_force);
}

static const char *arg(int argc, char **argv, const char *key, const char *def)
{
    size_t k = strlen(key);
    for (int i = 4; i < argc; i++)
        if (!strncmp(argv[i], key, k) && argv[i][k] == '=')
            return argv[i] + k + 1;
    return def;
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: trace_relax METHOD W F0 [key=value ...] [quiet]\n");
        return 2;
    }
    net_params p;
    net_params_default(&p);
    p.W = atoi(argv[2]);
    p.f0 = atof(argv[3]);
    p.rho_m = atof(arg(argc, argv, "rho_m", "0.061"));
    p.kappa = atof(arg(argc, argv, "kappa", "1e-3"));
    p.Q = atof(arg(argc, argv, "Q", "0.25"));
    p.seed = strtoull(arg(argc, argv, "seed", "1"), NULL, 10);
    p.motor =
        strcmp(arg(argc, argv, "motor", "dipole"), "restlength") ? MOTOR_DIPOLE : MOTOR_RESTLENGTH;
    p.span = strcmp(arg(argc, argv, "span", "segment"), "strand") ? MOTOR_SPAN_SEGMENT
                                                                   : MOTOR_SPAN_STRAND;
    if (p.f0 == 0)
        p.rho_m = 0;
    double ftol = atof(arg(argc, argv, "ftol", "1e-9"));
    char err[256];
    net *n = net_build(&p, err, sizeof err);
    if (!n) {
        fprintf(stderr, "trace_relax: %s\n", err);
        return 1;
    }
    const int N2 = 2 * n->n_nodes;
    tracer t = {0};
    t.n = n;
    t.model_prev = (const double *)1;
    t.N2 = N2;
    t.quiet = argc > 4 && !strcmp(argv[argc - 1], "quiet");
    objective o;
    t.base = objective_init(&o, n, 0);
    double *buf = calloc(5 * (size_t)N2, sizeof(double));
    t.x_prev = buf;
    t.g_prev = buf + N2;
    t.g_last = buf + 2 * N2;
    t.x_last = buf + 3 * N2;
    double *x = buf + 4 * N2;
    t.fold_prev = calloc((size_t)n->n_motors + 1, sizeof(int));
    t.first_fold_iter = malloc(sizeof(int) * ((size_t)n->n_motors + 1));
    for (int m = 0; m < n->n_motors; m++)
        t.first_fold_iter[m] = -1;
    net_initial_state(n, 0, 1e-3, x);
    relax_problem prob = {.n = N2,
                          .fdf = tr_fdf,
                          .hess = tr_hess,
                          .ctx = &t,
                          .hess_model = getenv("NOMODEL") ? NULL : tr_hess_model,
                          .retract = t.base.retract && !getenv("NORETRACT") ? tr_retract : NULL};
    relax_settings s = {ftol, relax_method_find(argv[1]) ? 5000 : 1, 0};
    relax_report r;
    double c0 = cpu_s();
    relax_status st = relax_run(argv[1], &prob, &s, x, &r);
    double cpu = cpu_s() - c0;
    int nf_end = 0, hist[8] = {0}, rh[5] = {0};
    for (int m = 0; m < n->n_motors; m++) {
        double rm = motor_r(n, x, m) / n->motor_eps;
        nf_end += rm * n->motor_eps < 0.3;
        rh[rm < 0.3 ? 0 : rm < 1 ? 1 : rm < 3 ? 2 : rm < 10 ? 3 : 4]++;
        int k = t.first_fold_iter[m];
        if (k >= 0)
            hist[k < 8 ? 0 : k < 32 ? 1 : k < 128 ? 2 : k < 512 ? 3 : 4]++;
    }
    printf("summary: %s %s W %d f0 %g: %s, %d iterations (%d full steps, %d damped/backtracked, "
           "%d rejected), %d evaluations, %.2f CPU s, maxF %.2e, E %.12e; motors %d, folded at "
           "end %d; fold-state changes %d (%d unfoldings), last at iteration %d; first fold "
           "at it <8: %d, <32: %d, <128: %d, <512: %d, later: %d\n",
           argv[1], p.motor == MOTOR_DIPOLE ? "dipole" : "restlength", p.W, p.f0,
           relax_status_name(st), r.iterations, t.n_full, t.n_damped, t.n_reject, r.evaluations,
           cpu, r.max_force, r.energy, n->n_motors, nf_end, t.n_changes, t.n_unfold,
           t.last_change_iter, hist[0], hist[1], hist[2], hist[3], hist[4]);
    printf("motors at the end, r / eps: < 0.3: %d, < 1: %d, < 3: %d, < 10: %d, >= 10: %d\n", rh[0],
           rh[1], rh[2], rh[3], rh[4]);
    objective_free(&o);
    free(buf);
    free(t.Hval);
    free(t.fold_prev);
    free(t.first_fold_iter);
    net_free(n);
    return 0;
}
