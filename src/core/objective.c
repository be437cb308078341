/* objective.c - a network at fixed shear seen by a relaxer (objective.h). */
#include "objective.h"

#include <math.h>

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
static void pair_vector(const net *n, const double *x, double gamma, int a, int c, int nx,
                        int ny, double *dx, double *dy)
{
    *dx = x[2 * c] - x[2 * a] + nx * n->Lx + ny * gamma * n->Ly;
    *dy = x[2 * c + 1] - x[2 * a + 1] + ny * n->Ly;
}

/* The motor's vector r between its crosslinks (energy.c's, without the sum of bonds). */
static void motor_vector(const net *n, const double *x, double gamma, int m, double *rx,
                         double *ry)
{
    pair_vector(n, x, gamma, n->motor_i[m], n->motor_j[m], n->motor_nx[m], n->motor_ny[m], rx,
                ry);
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
static int objective_hess_model(void *ctx, const double *x, const double *x_prev,
                                relax_sparse *out)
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

/* The retraction of a trial point (relax.h): every hairpin tip (a mid-node whose triple is
 * folded, t1.t2 < -1/2, between two nearly welded ends) is put back at the bond lengths that
 * the linear step predicts (l + t . dd for each of its two bonds), on the ray from the
 * middle of its two ends through where the step put it. A linear step turns a hairpin by
 * moving its tip along the tangent, which stretches both bonds by l phi^2 / 2; the
 * retraction turns it instead, so a hairpin can swing by a large angle in one step. */
static void objective_retract(void *ctx, const double *x, double *xt)
{
    objective *o = ctx;
    const net *n = o->n;
    for (int t = 0; t < n->n_tri; t++) {
        const int b[2] = {n->tri_b1[t], n->tri_b2[t]}, m = n->bond_c[b[0]];
        if (n->is_crosslink[m])
            continue;
        double d[2][2], e[2][2];
        for (int k = 0; k < 2; k++) {
            pair_vector(n, x, o->gamma, n->bond_a[b[k]], n->bond_c[b[k]], n->bond_nx[b[k]],
                        n->bond_ny[b[k]], &d[k][0], &d[k][1]);
            pair_vector(n, xt, o->gamma, n->bond_a[b[k]], n->bond_c[b[k]], n->bond_nx[b[k]],
                        n->bond_ny[b[k]], &e[k][0], &e[k][1]);
        }
        double l0 = hypot(d[0][0], d[0][1]), l1 = hypot(d[1][0], d[1][1]);
        double c = (d[0][0] * d[1][0] + d[0][1] * d[1][1]) / (l0 * l1);
        /* u: from the middle of the two ends to the tip, at x and at xt */
        double ux = 0.5 * (d[0][0] - d[1][0]), uy = 0.5 * (d[0][1] - d[1][1]);
        double vx = 0.5 * (e[0][0] - e[1][0]), vy = 0.5 * (e[0][1] - e[1][1]);
        double ul = hypot(ux, uy), vl = hypot(vx, vy);
        if (!(c < -0.5) || !(vl > 0) || hypot(d[0][0] + d[1][0], d[0][1] + d[1][1]) > 0.2 * ul)
            continue;
        /* |u| to first order in the step, then the tip on the ray of v at that distance */
        double L = ul + (ux * (vx - ux) + uy * (vy - uy)) / ul, k = L / vl - 1;
        xt[2 * m] += k * vx;
        xt[2 * m + 1] += k * vy;
    }
}

relax_problem objective_init(objective *o, const net *n, double gamma)
{
    o->n = n;
    o->gamma = gamma;
    o->h = NULL;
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
}
