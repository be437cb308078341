/* objective.c - a network at fixed shear seen by a relaxer (objective.h). */
#include "objective.h"

#include <math.h>
#include <stdlib.h>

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
 * of the ends to the tip, *ul its length. */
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

/* The closed V's: a node with two bonds whose other ends nearly meet (the tip of a folded motor
 * segment, or a crosslink where two filament ends have lined up). Turning it about the point
 * where its ends meet is a zero mode at linear order, and a linear step does it by moving the
 * tip along the tangent, which stretches both bonds by l phi^2 / 2: the steps are cut, for
 * hundreds of iterations at the end of a relaxation (docs/PERFORMANCE.md). This puts the tip
 * back at the distance from the middle of its ends that the linear step predicts (to first
 * order), on the ray through where the step put it, so a V can swing by a large angle in one
 * step. */
static void closed_v_retract(const objective *o, const double *x, double *xt)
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

/* The bond-length retraction (bond_retract), as measured in docs/PERFORMANCE.md: it acts below
 * this max force (mu; the ladder's top rung, REALIZE_G_LADDER_TOP: the folds are over), on the
 * nodes that move at least OBJECTIVE_BOND_SHARE of the largest move, holds the ends of motors
 * within OBJECTIVE_BOND_HOLD eps of their fold, and sweeps until the largest length error is
 * below OBJECTIVE_BOND_TOL of the first sweep's (the first removes ~99 %, each later one ~6 %),
 * at most OBJECTIVE_BOND_SWEEPS times. */
#define OBJECTIVE_BOND_FORCE 1e-6
#define OBJECTIVE_BOND_SHARE 0.1
#define OBJECTIVE_BOND_HOLD 100
#define OBJECTIVE_BOND_TOL 1e-2
#define OBJECTIVE_BOND_SWEEPS 50

/* The roles of the nodes in the bond-length retraction (bond_retract). */
enum { BOND_STILL, BOND_MOVE, BOND_HOLD, BOND_VTIP };

/* Marks each node's role for the step xt - x: moved (at least OBJECTIVE_BOND_SHARE of the
 * largest move), held (the end of a motor within OBJECTIVE_BOND_HOLD eps of its fold, whose
 * stiffness f0 / eps a correction of its length would meet), a closed V's tip next to the moving
 * region (left to closed_v_retract), or still. 0 if the step is zero. */
static int bond_roles(objective *o, const double *x, const double *xt)
{
    const net *n = o->n;
    double d2max = 0;
    for (int i = 0; i < 2 * n->n_nodes; i += 2)
        d2max = fmax(d2max, (xt[i] - x[i]) * (xt[i] - x[i]) +
                                (xt[i + 1] - x[i + 1]) * (xt[i + 1] - x[i + 1]));
    if (!(d2max > 0))
        return 0;
    const double cut = OBJECTIVE_BOND_SHARE * OBJECTIVE_BOND_SHARE * d2max;
    for (int k = 0; k < n->n_nodes; k++) {
        const double dx = xt[2 * k] - x[2 * k], dy = xt[2 * k + 1] - x[2 * k + 1];
        o->role[k] = dx * dx + dy * dy >= cut ? BOND_MOVE : BOND_STILL;
    }
    const double hold = OBJECTIVE_BOND_HOLD * n->motor_eps;
    for (int m = 0; n->motor == MOTOR_DIPOLE && m < n->n_motors; m++) {
        double rx, ry;
        motor_vector(n, x, o->gamma, m, &rx, &ry);
        if (rx * rx + ry * ry < hold * hold)
            o->role[n->motor_i[m]] = o->role[n->motor_j[m]] = BOND_HOLD;
    }
    for (int k = 0; k < n->n_nodes; k++) {
        const int b1 = o->two_bond[2 * k], b2 = o->two_bond[2 * k + 1];
        double u[2], ul;
        if (b1 < 0)
            continue;
        const int near = o->role[k] == BOND_MOVE || o->role[n->bond_a[b1]] == BOND_MOVE ||
                         o->role[n->bond_c[b1]] == BOND_MOVE ||
                         o->role[n->bond_a[b2]] == BOND_MOVE || o->role[n->bond_c[b2]] == BOND_MOVE;
        if (near && closed_v(n, x, o->gamma, k, b1, b2, u, &ul))
            o->role[k] = BOND_VTIP;
    }
    return 1;
}

/* The bonds with a moved end and no V's tip, with the length the linear step predicts for each,
 * l(x) + e . (d(xt) - d(x)), e the bond's direction at x; a bond whose trial length is off that
 * by more than 0.1 of its length is left out (a step too large for a correction). Returns how
 * many, in o->bond_list and o->bond_len. */
static int bond_targets(objective *o, const double *x, const double *xt)
{
    const net *n = o->n;
    int nb = 0;
    for (int b = 0; b < n->n_bonds; b++) {
        const int a = n->bond_a[b], c = n->bond_c[b];
        if ((o->role[a] != BOND_MOVE && o->role[c] != BOND_MOVE) || o->role[a] == BOND_VTIP ||
            o->role[c] == BOND_VTIP)
            continue;
        double d0[2], dt[2];
        pair_vector(n, x, o->gamma, a, c, n->bond_nx[b], n->bond_ny[b], &d0[0], &d0[1]);
        pair_vector(n, xt, o->gamma, a, c, n->bond_nx[b], n->bond_ny[b], &dt[0], &dt[1]);
        const double l0 = hypot(d0[0], d0[1]);
        const double L = l0 + (d0[0] * (dt[0] - d0[0]) + d0[1] * (dt[1] - d0[1])) / l0;
        if (!(fabs(hypot(dt[0], dt[1]) - L) <= 0.1 * l0))
            continue;
        o->bond_list[nb] = b;
        o->bond_len[nb++] = L;
    }
    return nb;
}

/* Gauss-Seidel over the nb bonds of bond_targets (SHAKE's iteration): each bond's moved ends
 * along it to its predicted length, until the largest error is below OBJECTIVE_BOND_TOL of the
 * first sweep's or after OBJECTIVE_BOND_SWEEPS sweeps. */
static void bond_solve(objective *o, int nb, double *xt)
{
    const net *n = o->n;
    double e_first = -1, e_max = 1;
    for (int s = 0; s < OBJECTIVE_BOND_SWEEPS && !(e_max <= OBJECTIVE_BOND_TOL * e_first); s++) {
        e_max = 0;
        for (int q = 0; q < nb; q++) {
            const int b = o->bond_list[q], a = n->bond_a[b], c = n->bond_c[b];
            const int wa = o->role[a] == BOND_MOVE, wc = o->role[c] == BOND_MOVE;
            double dt[2];
            pair_vector(n, xt, o->gamma, a, c, n->bond_nx[b], n->bond_ny[b], &dt[0], &dt[1]);
            const double l = hypot(dt[0], dt[1]), e = l - o->bond_len[q], f = e / (l * (wa + wc));
            e_max = fmax(e_max, fabs(e));
            xt[2 * a] += wa * f * dt[0];
            xt[2 * a + 1] += wa * f * dt[1];
            xt[2 * c] -= wc * f * dt[0];
            xt[2 * c + 1] -= wc * f * dt[1];
        }
        if (e_first < 0)
            e_first = e_max;
    }
}

/* The bond-length retraction (objective_retract): the bonds of the step's moving region back to
 * the lengths the linear step predicts. A floppy piece that is no rigid body (a linkage of
 * filaments turning about their crosslinks) walks down its valley in steps that the stretch of
 * its turning bonds cuts, a model error of fourth order in the step (docs/PERFORMANCE.md, "The
 * bond-length retraction"). Out of memory it leaves xt as it is. */
static void bond_retract(objective *o, const double *x, double *xt)
{
    const net *n = o->n;
    if (!o->role) {
        o->role = malloc((size_t)n->n_nodes);
        o->bond_list = malloc(sizeof(int) * (size_t)n->n_bonds);
        o->bond_len = malloc(sizeof(double) * (size_t)n->n_bonds);
    }
    if (o->role && o->bond_list && o->bond_len && bond_roles(o, x, xt))
        bond_solve(o, bond_targets(o, x, xt), xt);
}

/* The retraction of a trial point (relax.h): below OBJECTIVE_BOND_FORCE, on a network that motors
 * pull, the moving region's bond lengths (bond_retract); then the closed V's (closed_v_retract).
 * Above it the cascade of folds is under way, and the bond lengths are left alone: there
 * they move the cascade into other minima at a higher cost. Without motor forces a network
 * relaxes from its perturbed affine state in a few Newton steps, which the correction would
 * only shift. */
static void objective_retract(void *ctx, const double *x, double *xt, double max_force)
{
    objective *o = ctx;
    const net *n = o->n;
    if (!o->two_bond && !(o->two_bond = two_bond_nodes(n)))
        return; /* out of memory: the plain linear step */
    if (max_force < OBJECTIVE_BOND_FORCE && n->n_motors > 0 && n->f0 > 0)
        bond_retract(o, x, xt);
    closed_v_retract(o, x, xt);
}

relax_problem objective_init(objective *o, const net *n, double gamma)
{
    o->n = n;
    o->gamma = gamma;
    o->h = NULL;
    o->two_bond = NULL;
    o->role = NULL;
    o->bond_list = NULL;
    o->bond_len = NULL;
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
    free(o->role);
    free(o->bond_list);
    free(o->bond_len);
    o->two_bond = NULL;
    o->role = NULL;
    o->bond_list = NULL;
    o->bond_len = NULL;
}
