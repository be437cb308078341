/* objective.c - a network at fixed shear seen by a relaxer (objective.h). */
#include "objective.h"
#include "relax_impl.h"
const relax_rigid *relax_hack_rb;
double relax_hack_a;

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>

static double objective_fdf(void *ctx, const double *x, double *grad)
{
    objective *o = ctx;
    energy_parts e;
    /* A failed scratch allocation reads as a non-finite energy: the relaxer stops with
     * RELAX_NOT_FINITE and keeps its last finite state. */
    return energy_eval(o->n, x, o->gamma, &e, grad) == 0 ? e.total : NAN;
}

static int objective_hess(void *ctx, const double *x, relax_sparse *out)
{
    objective *o = ctx;
    if (!o->h && !(o->h = energy_hessian_alloc(o->n)))
        return -1;
    energy_hessian_eval(o->n, x, o->gamma, o->h);
    out->n = o->h->n;
    out->nnz = o->h->nnz;
    out->row_ptr = o->h->row_ptr;
    out->col = o->h->col;
    out->val = o->h->val;
    return 0;
}

/* Index of entry (i, j) in the CSR pattern (columns sorted within a row); -1 if absent. */
static int csr_find(const energy_hessian *h, int i, int j)
{
    int lo = h->row_ptr[i], hi = h->row_ptr[i + 1] - 1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;
        if (h->col[mid] == j)
            return mid;
        if (h->col[mid] < j)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

/* The sheared vector from node a to node c with image shift (nx, ny) (energy.c's). */
static void pair_vector(const net *n, const double *x, double gamma, int a, int c, int nx, int ny,
                        double *dx, double *dy)
{
    *dx = x[2 * c] - x[2 * a] + nx * n->Lx + ny * gamma * n->Ly;
    *dy = x[2 * c + 1] - x[2 * a + 1] + ny * n->Ly;
}

/* The motor's vector r between its crosslinks (energy.c's, without the sum of bonds). */
static void motor_vector(const net *n, const double *x, double gamma, int m, double *rx, double *ry)
{
    pair_vector(n, x, gamma, n->motor_i[m], n->motor_j[m], n->motor_nx[m], n->motor_ny[m], rx, ry);
}

/* Adds D to the (a, a), (c, c) blocks and -D to (a, c), (c, a). */
static void add_pair_block(energy_hessian *h, int a, int c, const double D[3])
{
    const int nd[2] = {a, c};
    for (int p = 0; p < 2; p++)
        for (int q = 0; q < 2; q++)
            for (int u = 0; u < 2; u++)
                for (int v = 0; v < 2; v++) {
                    int k = csr_find(h, 2 * nd[p] + u, 2 * nd[q] + v);
                    if (k >= 0)
                        h->val[k] += (p == q ? 1 : -1) * D[u + v];
                }
}

/* The exact Hessian with each dipole motor's cusp made safe. The motor term f0 rho(r),
 * rho = sqrt(r^2 + eps^2), has curvature f0/rho across r but only f0 eps^2/rho^3 along it,
 * so away from the fold (|r| >> eps) Newton's model of it is a cone's: along r it predicts
 * no stiffening, and a step toward the fold overshoots through it (Newton on sqrt(1 + x^2)
 * diverges for |x| > 1). Its majorizer f0 (rho_k + (r^2 - r_k^2) / (2 rho_k)), the
 * Weiszfeld step, has curvature f0/rho in every direction and sends an isolated motor to
 * its fold in one step. It is used for the motors that are away from their fold
 * (|r| > 2 eps) and still moving (|r| changed by more than 0.3 eps since x_prev); the
 * others keep the exact term, so the last iterations are Newton's. Thresholds measured at
 * W = 32 (docs/PERFORMANCE.md). */
static int objective_hess_model(void *ctx, const double *x, const double *x_prev, relax_sparse *out)
{
    objective *o = ctx;
    if (objective_hess(ctx, x, out) != 0)
        return -1;
    const net *n = o->n;
    if (n->motor != MOTOR_DIPOLE)
        return 0;
    const double eps = n->motor_eps;
    for (int m = 0; m < n->n_motors; m++) {
        double rx, ry, px, py;
        motor_vector(n, x, o->gamma, m, &rx, &ry);
        double r = hypot(rx, ry);
        if (r <= 2 * eps)
            continue;
        if (x_prev) {
            motor_vector(n, x_prev, o->gamma, m, &px, &py);
            if (fabs(hypot(px, py) - r) <= 0.3 * eps)
                continue;
        }
        double rho = sqrt(r * r + eps * eps), c = n->f0 / (rho * rho * rho);
        const double D[3] = {c * rx * rx, c * rx * ry, c * ry * ry};
        add_pair_block(o->h, n->motor_i[m], n->motor_j[m], D);
    }
    return 0;
}

/* The nodes with exactly two bonds: the result's [2 k], [2 k + 1] are node k's two bonds, -1
 * if it has another number of bonds. Built once per objective. */
static int *two_bond_nodes(const net *n)
{
    int *nb = malloc(sizeof(int) * 2 * (size_t)n->n_nodes),
        *deg = calloc((size_t)n->n_nodes, sizeof(int));
    if (!nb || !deg) {
        free(nb);
        free(deg);
        return NULL;
    }
    for (int b = 0; b < n->n_bonds; b++)
        for (int e = 0; e < 2; e++) {
            int k = e ? n->bond_c[b] : n->bond_a[b];
            if (deg[k] < 2)
                nb[2 * k + deg[k]] = b;
            deg[k]++;
        }
    for (int k = 0; k < n->n_nodes; k++)
        if (deg[k] != 2)
            nb[2 * k] = nb[2 * k + 1] = -1;
    free(deg);
    return nb;
}

/* The vector from node k to the other end of bond b. */
static void away_vector(const net *n, const double *x, double gamma, int b, int k, double *v)
{
    pair_vector(n, x, gamma, n->bond_a[b], n->bond_c[b], n->bond_nx[b], n->bond_ny[b], &v[0],
                &v[1]);
    if (n->bond_a[b] != k) {
        v[0] = -v[0];
        v[1] = -v[1];
    }
}

/* 1 if node k (two bonds b1, b2) is a closed V at x: its bonds' other ends nearly meet (angle
 * < 60 deg, ends closer than 0.2 of the tip's distance from their middle); u: from the middle
 * of the ends to the tip, ul its length. */
static int closed_v(const net *n, const double *x, double gamma, int k, int b1, int b2, double *u,
                    double *ul)
{
    double v1[2], v2[2];
    away_vector(n, x, gamma, b1, k, v1);
    away_vector(n, x, gamma, b2, k, v2);
    double l1 = hypot(v1[0], v1[1]), l2 = hypot(v2[0], v2[1]);
    u[0] = -0.5 * (v1[0] + v2[0]);
    u[1] = -0.5 * (v1[1] + v2[1]);
    *ul = hypot(u[0], u[1]);
    return (v1[0] * v2[0] + v1[1] * v2[1]) > 0.5 * l1 * l2 &&
           hypot(v1[0] - v2[0], v1[1] - v2[1]) <= 0.2 * *ul;
}

/* The closed V's (a node with two bonds whose other ends nearly meet: the tip of a folded motor
 * segment, or a crosslink where two filament ends have lined up). Turning one about the point
 * where its ends meet is a zero mode at linear order, and a linear step does it by moving the
 * tip along the tangent, which stretches both bonds by l phi^2 / 2: the steps are cut, for
 * hundreds of iterations at the end of a relaxation (docs/PERFORMANCE.md). This puts the tip
 * back at the distance from the middle of its ends that the linear step predicts (to first
 * order), on the ray through where the step put it, so a V can swing by a large angle in one
 * step. */
static void closed_v_retract(objective *o, const double *x, double *xt)
{
    const net *n = o->n;
    for (int k = 0; k < n->n_nodes; k++) {
        const int b1 = o->two_bond[2 * k], b2 = o->two_bond[2 * k + 1];
        double u[2], ul, w1[2], w2[2];
        if (b1 < 0 || !closed_v(n, x, o->gamma, k, b1, b2, u, &ul))
            continue;
        away_vector(n, xt, o->gamma, b1, k, w1);
        away_vector(n, xt, o->gamma, b2, k, w2);
        double vx = -0.5 * (w1[0] + w2[0]), vy = -0.5 * (w1[1] + w2[1]), vl = hypot(vx, vy);
        if (!(vl > 0))
            continue;
        double L = ul + (u[0] * (vx - u[0]) + u[1] * (vy - u[1])) / ul, f = L / vl - 1;
        xt[2 * k] += f * vx;
        xt[2 * k + 1] += f * vy;
    }
}

/* The bond-length retraction's roles of the nodes: held still, moved, held (the end of a
 * motor near its fold), a closed V's tip (held, its bonds left to closed_v_retract). */
enum { SHAKE_STILL, SHAKE_MOVE, SHAKE_HOLD, SHAKE_VTIP };

static double env_or(const char *k, double d)
{
    const char *s = getenv(k);
    return s ? atof(s) : d;
}

/* Marks the nodes' roles for the step xt - x; 0 if the step is zero. */
static int shake_mark(objective *o, const double *x, const double *xt)
{
    const net *n = o->n;
    double d2max = 0;
    for (int k = 0; k < n->n_nodes; k++) {
        const double dx = xt[2 * k] - x[2 * k], dy = xt[2 * k + 1] - x[2 * k + 1];
        d2max = fmax(d2max, dx * dx + dy * dy);
    }
    const double dm = env_or("DMAX", 1e300);
    if (!(d2max > 0) || d2max > dm * dm)
        return 0;
    const double share = env_or("SHARE", 0.1), hold = env_or("HOLD", 100);
    const double cut = share * share * d2max;
    for (int k = 0; k < n->n_nodes; k++) {
        const double dx = xt[2 * k] - x[2 * k], dy = xt[2 * k + 1] - x[2 * k + 1];
        o->role[k] = dx * dx + dy * dy >= cut ? SHAKE_MOVE : SHAKE_STILL;
    }
    for (int m = 0; n->motor == MOTOR_DIPOLE && m < n->n_motors; m++) {
        double rx, ry;
        motor_vector(n, x, o->gamma, m, &rx, &ry);
        if (rx * rx + ry * ry < hold * hold * n->motor_eps * n->motor_eps) {
            if (getenv("GATE"))
                return 0;
            o->role[n->motor_i[m]] = o->role[n->motor_j[m]] = SHAKE_HOLD;
        }
    }
    for (int k = 0; k < n->n_nodes; k++) {
        const int b1 = o->two_bond[2 * k], b2 = o->two_bond[2 * k + 1];
        double u[2], ul;
        if (b1 < 0)
            continue;
        const int near = o->role[k] == SHAKE_MOVE || o->role[n->bond_a[b1]] == SHAKE_MOVE ||
                         o->role[n->bond_c[b1]] == SHAKE_MOVE ||
                         o->role[n->bond_a[b2]] == SHAKE_MOVE ||
                         o->role[n->bond_c[b2]] == SHAKE_MOVE;
        if (near && closed_v(n, x, o->gamma, k, b1, b2, u, &ul))
            o->role[k] = SHAKE_VTIP;
    }
    return 1;
}

/* The bonds with a moved end, none a V's tip, and the length the linear step predicts for each:
 * l(x) + e . (xt_c - xt_a - (x_c - x_a)), e the bond's direction at x. A bond whose trial
 * length is off that by more than 0.1 of its length is left out (a large step: the descent
 * from a saddle). */
static int shake_bonds_collect(objective *o, const double *x, const double *xt)
{
    const net *n = o->n;
    int nc = 0;
    for (int b = 0; b < n->n_bonds; b++) {
        const int a = n->bond_a[b], c = n->bond_c[b];
        if ((o->role[a] != SHAKE_MOVE && o->role[c] != SHAKE_MOVE) || o->role[a] == SHAKE_VTIP ||
            o->role[c] == SHAKE_VTIP)
            continue;
        double d0[2], dt[2];
        pair_vector(n, x, o->gamma, a, c, n->bond_nx[b], n->bond_ny[b], &d0[0], &d0[1]);
        pair_vector(n, xt, o->gamma, a, c, n->bond_nx[b], n->bond_ny[b], &dt[0], &dt[1]);
        const double l0 = sqrt(d0[0] * d0[0] + d0[1] * d0[1]);
        const double L = l0 + (d0[0] * (dt[0] - d0[0]) + d0[1] * (dt[1] - d0[1])) / l0;
        if (!(fabs(sqrt(dt[0] * dt[0] + dt[1] * dt[1]) - L) <= 0.1 * l0))
            continue;
        o->shake_bond[nc] = b;
        o->shake_len[nc++] = L;
    }
    return nc;
}

/* Gauss-Seidel over the collected bonds (SHAKE): each moved end along its bond to the
 * predicted length, until the largest error is below SHAKE_TOL of the first one. */
static void shake_solve(objective *o, int nc, double *xt)
{
    const net *n = o->n;
    const double tol = env_or("STOL", 1e-3);
    const int cap = (int)env_or("SCAP", 50);
    double e0 = -1, emax = 1;
    for (int s = 0; s < cap && (e0 < 0 || emax > tol * e0); s++) {
        emax = 0;
        for (int q = 0; q < nc; q++) {
            const int b = o->shake_bond[q], a = n->bond_a[b], c = n->bond_c[b];
            const int wa = o->role[a] == SHAKE_MOVE, wc = o->role[c] == SHAKE_MOVE;
            if (!(wa + wc))
                continue;
            double dt[2];
            pair_vector(n, xt, o->gamma, a, c, n->bond_nx[b], n->bond_ny[b], &dt[0], &dt[1]);
            const double l = sqrt(dt[0] * dt[0] + dt[1] * dt[1]), e = l - o->shake_len[q],
                         f = e / (l * (wa + wc));
            emax = fmax(emax, fabs(e));
            xt[2 * a] += wa * f * dt[0];
            xt[2 * a + 1] += wa * f * dt[1];
            xt[2 * c] -= wc * f * dt[0];
            xt[2 * c + 1] -= wc * f * dt[1];
        }
        if (e0 < 0)
            e0 = emax;
        if (getenv("SSTAT")) {
            static long calls, sweeps, work;
            sweeps++;
            work += nc;
            if (s == 0 && ++calls % 200 == 0)
                fprintf(stderr, "shake calls %ld sweeps %ld bond-sweeps %ld (nc %d)\n", calls, sweeps, work, nc);
        }
    }
}

/* The retraction of a trial point (relax.h): the bonds of the step's moving region back to the
 * lengths the linear step predicts, then the closed V's turned. */
static void objective_retract(void *ctx, const double *x, double *xt)
{
    objective *o = ctx;
    const net *n = o->n;
    if (!o->two_bond && !(o->two_bond = two_bond_nodes(n)))
        return; /* out of memory: the plain linear step */
    if (getenv("SHAKE")) {
        if (!o->role) {
            o->role = malloc((size_t)n->n_nodes);
            o->shake_bond = malloc(sizeof(int) * (size_t)n->n_bonds);
            o->shake_len = malloc(sizeof(double) * (size_t)n->n_bonds);
        }
        if (o->role && o->shake_bond && o->shake_len && shake_mark(o, x, xt)) {
            static double *keep;
            const int safe = getenv("ESAFE") != NULL;
            if (safe) {
                keep = realloc(keep, sizeof(double) * 2 * (size_t)n->n_nodes);
                memcpy(keep, xt, sizeof(double) * 2 * (size_t)n->n_nodes);
            }
            int nc = shake_bonds_collect(o, x, xt);
            if (relax_hack_rb) {
                relax_rigid_turn(relax_hack_rb, x, relax_hack_a, xt);
                for (int q = 0; q < relax_hack_rb->n_piece; q++)
                    o->role[relax_hack_rb->piece[q]] = SHAKE_HOLD;
            }
            shake_solve(o, nc, xt);
            if (safe) {
                energy_parts e1, e2;
                energy_eval(n, keep, o->gamma, &e1, NULL);
                energy_eval(n, xt, o->gamma, &e2, NULL);
                if (e1.total < e2.total)
                    memcpy(xt, keep, sizeof(double) * 2 * (size_t)n->n_nodes);
            }
        }
    }
    closed_v_retract(o, x, xt);
}

relax_problem objective_init(objective *o, const net *n, double gamma)
{
    o->n = n;
    o->gamma = gamma;
    o->h = NULL;
    o->two_bond = NULL;
    o->role = NULL;
    o->shake_bond = NULL;
    o->shake_len = NULL;
    relax_problem p = {.n = 2 * n->n_nodes,
                       .fdf = objective_fdf,
                       .hess = objective_hess,
                       .ctx = o,
                       .hess_model = objective_hess_model,
                       .retract = objective_retract};
    return p;
}

void objective_free(objective *o)
{
    energy_hessian_free(o->h);
    o->h = NULL;
    free(o->two_bond);
    o->two_bond = NULL;
    free(o->role);
    free(o->shake_bond);
    free(o->shake_len);
    o->role = NULL;
    o->shake_bond = NULL;
    o->shake_len = NULL;
}
