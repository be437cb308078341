/* energy.c - energy, gradient, virial stress and Hessian of the discretized extensible
 * wormlike chain with motors under Lees-Edwards shear (docs/MODEL.md "Energy", "Motors").
 * Every term depends on node positions only through bond vectors d, so each term first
 * computes dE/dd ("bond gradients"); one final pass scatters those to the nodes and sums the
 * xy virial (1/A) sum (dE/dd)_x d_y. The stress is then exactly what LAMMPS reports. */
#include "energy.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "relax.h"

int energy_eval(const net *n, const double *pos, double gamma, energy_parts *e, double *grad)
{
    const int nb = n->n_bonds;
    /* Per bond: d (2), 1/|d|, dE/dd (2). */
    double *w = malloc(sizeof(double) * 5 * (size_t)(nb > 0 ? nb : 1));
    if (!w)
        return -1;
    double *dxy = w, *inv = w + 2 * nb, *gd = w + 3 * nb;
    const double k = n->mu / n->s, cb = n->kappa / n->s;
    double es = 0, eb = 0, em = 0;

    for (int b = 0; b < nb; b++) {
        double dx, dy;
        net_image_vector(n, pos, gamma, n->bond_a[b], n->bond_c[b], n->bond_nx[b], n->bond_ny[b],
                         &dx, &dy);
        double len = sqrt(dx * dx + dy * dy), il = 1.0 / len, ext = len - n->bond_rest[b];
        es += 0.5 * k * ext * ext;
        dxy[2 * b] = dx;
        dxy[2 * b + 1] = dy;
        inv[b] = il;
        gd[2 * b] = k * ext * il * dx;
        gd[2 * b + 1] = k * ext * il * dy;
    }

    /* Bending: E = (kappa/s)(1 - t1.t2); dE/dd1 = -(kappa/s) (t2 - c t1)/|d1|. */
    for (int t = 0; t < n->n_tri; t++) {
        int b1 = n->tri_b1[t], b2 = n->tri_b2[t];
        double i1 = inv[b1], i2 = inv[b2];
        double t1x = dxy[2 * b1] * i1, t1y = dxy[2 * b1 + 1] * i1;
        double t2x = dxy[2 * b2] * i2, t2y = dxy[2 * b2 + 1] * i2;
        double c = t1x * t2x + t1y * t2y;
        /* 1 - t1.t2 = |t1 - t2|^2 / 2, without the cancellation of 1 - c near straight. */
        eb += 0.5 * cb * ((t1x - t2x) * (t1x - t2x) + (t1y - t2y) * (t1y - t2y));
        gd[2 * b1] -= cb * (t2x - c * t1x) * i1;
        gd[2 * b1 + 1] -= cb * (t2y - c * t1y) * i1;
        gd[2 * b2] -= cb * (t1x - c * t2x) * i2;
        gd[2 * b2 + 1] -= cb * (t1y - c * t2y) * i2;
    }

    double virial = 0;
    if (grad)
        memset(grad, 0, sizeof(double) * 2 * (size_t)n->n_nodes);
    for (int b = 0; b < nb; b++) {
        virial += gd[2 * b] * dxy[2 * b + 1];
        if (grad) {
            int a = n->bond_a[b], c = n->bond_c[b];
            grad[2 * a] -= gd[2 * b];
            grad[2 * a + 1] -= gd[2 * b + 1];
            grad[2 * c] += gd[2 * b];
            grad[2 * c + 1] += gd[2 * b + 1];
        }
    }
    /* Dipole motors: E = f0 sqrt(r^2 + eps^2), r between the strand's two crosslinks (for
     * the segment span: one segment's) with the strand's summed image shift (the same vector
     * as the sum of its bond vectors, image shifts right through the box, but without the
     * rounding of that sum, which matters at a fold, r -> 0). Restlength motors live in the
     * rest lengths. */
    if (n->motor == MOTOR_DIPOLE) {
        const double eps2 = n->motor_eps * n->motor_eps;
        for (int m = 0; m < n->n_motors; m++) {
            int i = n->motor_i[m], j = n->motor_j[m];
            double rx, ry;
            net_image_vector(n, pos, gamma, i, j, n->motor_nx[m], n->motor_ny[m], &rx, &ry);
            double rho = sqrt(rx * rx + ry * ry + eps2);
            em += n->f0 * rho;
            double gx = n->f0 * rx / rho, gy = n->f0 * ry / rho;
            virial += gx * ry;
            if (grad) {
                grad[2 * i] -= gx;
                grad[2 * i + 1] -= gy;
                grad[2 * j] += gx;
                grad[2 * j + 1] += gy;
            }
        }
    }
    free(w);
    e->stretch = es;
    e->bend = eb;
    e->motor = em;
    e->total = es + eb + em;
    e->sigma = virial / net_area(n);
    return 0;
}

double energy_max_force(int n_nodes, const double *grad)
{
    return relax_max_force(2 * n_nodes, grad); /* the one norm of the stop rule */
}

/* ---- Hessian ----------------------------------------------------------------------------
 * Pattern: 2x2 blocks between nodes that share a term. Node p's neighbours q (sorted) are
 * nb[nb_ptr[p] .. nb_ptr[p+1]); scalar rows 2p and 2p+1 each hold 2 deg(p) entries, so block
 * (p, k-th neighbour) starts at val[row_ptr[2p] + 2k] and continues at + 2 deg(p) on row
 * 2p+1. Each term stores the offsets of its blocks, in the order of its (variable, end)
 * pairs: a term of m bond variables has (2m)^2 blocks; end 0 is node a (sign -1), end 1 c. */

typedef struct {
    int node[4]; /* node of (variable i, end e) at index 2i + e */
    int m;       /* bond variables: 1 (stretch, motor) or 2 (bend) */
} term_nodes;

static term_nodes tri_nodes(const net *n, int t)
{
    int b1 = n->tri_b1[t], b2 = n->tri_b2[t];
    term_nodes tn = {{n->bond_a[b1], n->bond_c[b1], n->bond_a[b2], n->bond_c[b2]}, 2};
    return tn;
}

static term_nodes pair_nodes(int a, int c)
{
    term_nodes tn = {{a, c, 0, 0}, 1};
    return tn;
}

static int cmp_u64(const void *x, const void *y)
{
    uint64_t a = *(const uint64_t *)x, b = *(const uint64_t *)y;
    return (a > b) - (a < b);
}

/* Offset of block (p, q) in val, found by bisection in p's sorted neighbour list. */
static int block_offset(const int *nb_ptr, const int *nb, const int *row_ptr, int p, int q)
{
    int lo = nb_ptr[p], hi = nb_ptr[p + 1] - 1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (nb[mid] < q)
            lo = mid + 1;
        else
            hi = mid;
    }
    return row_ptr[2 * p] + 2 * (lo - nb_ptr[p]);
}

static int n_motor_terms(const net *n)
{
    return n->motor == MOTOR_DIPOLE ? n->n_motors : 0;
}

static term_nodes term_of(const net *n, int kind, int i)
{
    if (kind == 0)
        return pair_nodes(n->bond_a[i], n->bond_c[i]);
    if (kind == 1)
        return tri_nodes(n, i);
    return pair_nodes(n->motor_i[i], n->motor_j[i]);
}

energy_hessian *energy_hessian_alloc(const net *n)
{
    const int N = n->n_nodes, nm = n_motor_terms(n);
    const int count[3] = {n->n_bonds, n->n_tri, nm};
    size_t n_keys = 4 * (size_t)n->n_bonds + 16 * (size_t)n->n_tri + 4 * (size_t)nm + N;
    uint64_t *keys = malloc(sizeof *keys * n_keys);
    energy_hessian *h = calloc(1, sizeof *h);
    int *nb_ptr = calloc((size_t)N + 1, sizeof(int));
    if (!keys || !h || !nb_ptr)
        goto fail;

    size_t k = 0;
    for (int p = 0; p < N; p++)
        keys[k++] = (uint64_t)p * N + p;
    for (int kind = 0; kind < 3; kind++)
        for (int i = 0; i < count[kind]; i++) {
            term_nodes tn = term_of(n, kind, i);
            for (int u = 0; u < 2 * tn.m; u++)
                for (int v = 0; v < 2 * tn.m; v++)
                    keys[k++] = (uint64_t)tn.node[u] * N + tn.node[v];
        }
    qsort(keys, k, sizeof *keys, cmp_u64);
    size_t n_nb = 0;
    for (size_t i = 0; i < k; i++)
        if (i == 0 || keys[i] != keys[i - 1])
            keys[n_nb++] = keys[i];

    int *nb = malloc(sizeof(int) * (n_nb ? n_nb : 1));
    h->n = 2 * N;
    h->nnz = (int)(4 * n_nb);
    h->row_ptr = malloc(sizeof(int) * (2 * (size_t)N + 1));
    h->col = malloc(sizeof(int) * (size_t)h->nnz);
    h->val = calloc((size_t)h->nnz, sizeof(double));
    h->e_ug = calloc(2 * (size_t)N, sizeof(double));
    h->off_bond = malloc(sizeof(int) * 4 * (size_t)(n->n_bonds + 1));
    h->off_tri = malloc(sizeof(int) * 16 * (size_t)(n->n_tri + 1));
    h->off_motor = malloc(sizeof(int) * 4 * (size_t)(nm + 1));
    if (!nb || !h->row_ptr || !h->col || !h->val || !h->e_ug || !h->off_bond || !h->off_tri ||
        !h->off_motor) {
        free(nb);
        goto fail;
    }
    for (size_t i = 0; i < n_nb; i++) {
        nb_ptr[keys[i] / N + 1]++;
        nb[i] = (int)(keys[i] % N);
    }
    for (int p = 0; p < N; p++)
        nb_ptr[p + 1] += nb_ptr[p];
    for (int p = 0; p < N; p++) {
        int deg = nb_ptr[p + 1] - nb_ptr[p];
        h->row_ptr[2 * p] = 4 * nb_ptr[p];
        h->row_ptr[2 * p + 1] = 4 * nb_ptr[p] + 2 * deg;
        for (int j = 0; j < deg; j++) {
            int q = nb[nb_ptr[p] + j];
            h->col[h->row_ptr[2 * p] + 2 * j] = h->col[h->row_ptr[2 * p + 1] + 2 * j] = 2 * q;
            h->col[h->row_ptr[2 * p] + 2 * j + 1] = h->col[h->row_ptr[2 * p + 1] + 2 * j + 1] =
                2 * q + 1;
        }
    }
    h->row_ptr[2 * N] = h->nnz;

    int *offs[3] = {h->off_bond, h->off_tri, h->off_motor};
    for (int kind = 0; kind < 3; kind++)
        for (int i = 0; i < count[kind]; i++) {
            term_nodes tn = term_of(n, kind, i);
            int nb2 = 2 * tn.m;
            for (int u = 0; u < nb2; u++)
                for (int v = 0; v < nb2; v++)
                    offs[kind][(size_t)i * nb2 * nb2 + u * nb2 + v] =
                        block_offset(nb_ptr, nb, h->row_ptr, tn.node[u], tn.node[v]);
        }
    free(nb);
    free(nb_ptr);
    free(keys);
    return h;
fail:
    free(keys);
    free(nb_ptr);
    energy_hessian_free(h);
    return NULL;
}

void energy_hessian_free(energy_hessian *h)
{
    if (!h)
        return;
    free(h->row_ptr);
    free(h->col);
    free(h->val);
    free(h->e_ug);
    free(h->off_bond);
    free(h->off_tri);
    free(h->off_motor);
    free(h);
}

/* Adds one term's second derivatives. H holds the 2x2 blocks d2E/dd_i dd_j (row-major,
 * H[(i m + j) * 4 ..]) for its m bond variables; ny[i] is variable i's shift, whose
 * d(d_i)/dgamma = (ny Ly, 0) feeds E_ug and E_gg. */
static void add_term(energy_hessian *h, const term_nodes *tn, const int *off, const double *H,
                     const int *ny, double Ly)
{
    const int m = tn->m, nb2 = 2 * m;
    for (int u = 0; u < nb2; u++) {
        int i = u / 2, p = tn->node[u];
        double su = (u % 2) ? 1.0 : -1.0;
        int L = h->row_ptr[2 * p + 1] - h->row_ptr[2 * p];
        for (int v = 0; v < nb2; v++) {
            int j = v / 2;
            double s = su * ((v % 2) ? 1.0 : -1.0);
            const double *B = H + (i * m + j) * 4;
            int o = off[u * nb2 + v];
            h->val[o] += s * B[0];
            h->val[o + 1] += s * B[1];
            h->val[o + L] += s * B[2];
            h->val[o + L + 1] += s * B[3];
        }
        /* d(grad at p)/dgamma = su * sum_j H_ij (ny_j Ly, 0). */
        for (int j = 0; j < m; j++) {
            const double *B = H + (i * m + j) * 4;
            h->e_ug[2 * p] += su * B[0] * ny[j] * Ly;
            h->e_ug[2 * p + 1] += su * B[2] * ny[j] * Ly;
        }
    }
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++)
            h->e_gg += H[(i * m + j) * 4] * ny[i] * ny[j] * Ly * Ly;
}

/* d2/dd2 of the stretch term k/2 (|d| - l)^2: k [(1 - l/|d|) I + (l/|d|) t t^T]. */
static void stretch_block(double k, double l, double dx, double dy, double *B)
{
    double len = sqrt(dx * dx + dy * dy), tx = dx / len, ty = dy / len, a = 1.0 - l / len;
    B[0] = k * (a + (1 - a) * tx * tx);
    B[1] = B[2] = k * (1 - a) * tx * ty;
    B[3] = k * (a + (1 - a) * ty * ty);
}

void energy_hessian_eval(const net *n, const double *pos, double gamma, energy_hessian *h)
{
    memset(h->val, 0, sizeof(double) * (size_t)h->nnz);
    memset(h->e_ug, 0, sizeof(double) * (size_t)h->n);
    h->e_gg = 0;
    const double k = n->mu / n->s, cb = n->kappa / n->s, Ly = n->Ly;

    for (int b = 0; b < n->n_bonds; b++) {
        double dx, dy, B[4];
        net_image_vector(n, pos, gamma, n->bond_a[b], n->bond_c[b], n->bond_nx[b], n->bond_ny[b],
                         &dx, &dy);
        stretch_block(k, n->bond_rest[b], dx, dy, B);
        term_nodes tn = pair_nodes(n->bond_a[b], n->bond_c[b]);
        add_term(h, &tn, h->off_bond + 4 * b, B, &n->bond_ny[b], Ly);
    }

    /* Bending, with c = t1.t2, P = I - t t^T, u1 = t2 - c t1, u2 = t1 - c t2:
     *   H11 = C (t1 u1^T + u1 t1^T + c P1) / |d1|^2,  H22 likewise,
     *   H12 = -C P1 P2 / (|d1| |d2|). */
    for (int t = 0; t < n->n_tri; t++) {
        int b1 = n->tri_b1[t], b2 = n->tri_b2[t];
        double d1x, d1y, d2x, d2y;
        net_image_vector(n, pos, gamma, n->bond_a[b1], n->bond_c[b1], n->bond_nx[b1],
                         n->bond_ny[b1], &d1x, &d1y);
        net_image_vector(n, pos, gamma, n->bond_a[b2], n->bond_c[b2], n->bond_nx[b2],
                         n->bond_ny[b2], &d2x, &d2y);
        double l1 = sqrt(d1x * d1x + d1y * d1y), l2 = sqrt(d2x * d2x + d2y * d2y);
        double t1[2] = {d1x / l1, d1y / l1}, t2[2] = {d2x / l2, d2y / l2};
        double c = t1[0] * t2[0] + t1[1] * t2[1];
        double u1[2] = {t2[0] - c * t1[0], t2[1] - c * t1[1]};
        double u2[2] = {t1[0] - c * t2[0], t1[1] - c * t2[1]};
        double H[16];
        for (int r = 0; r < 2; r++)
            for (int q = 0; q < 2; q++) {
                double P1 = (r == q) - t1[r] * t1[q], P2 = (r == q) - t2[r] * t2[q];
                H[0 + 2 * r + q] = cb * (t1[r] * u1[q] + u1[r] * t1[q] + c * P1) / (l1 * l1);
                H[12 + 2 * r + q] = cb * (t2[r] * u2[q] + u2[r] * t2[q] + c * P2) / (l2 * l2);
                double P1P2 = 0;
                for (int s = 0; s < 2; s++)
                    P1P2 += ((r == s) - t1[r] * t1[s]) * ((s == q) - t2[s] * t2[q]);
                H[4 + 2 * r + q] = -cb * P1P2 / (l1 * l2);
            }
        for (int r = 0; r < 2; r++) /* H21 = H12^T */
            for (int q = 0; q < 2; q++)
                H[8 + 2 * r + q] = H[4 + 2 * q + r];
        term_nodes tn = tri_nodes(n, t);
        int ny[2] = {n->bond_ny[b1], n->bond_ny[b2]};
        add_term(h, &tn, h->off_tri + 16 * t, H, ny, Ly);
    }

    /* Dipole motors: d2/dr2 of f0 sqrt(r^2 + eps^2) = f0 (I/rho - r r^T/rho^3). */
    const double eps2 = n->motor_eps * n->motor_eps;
    for (int m = 0; m < n_motor_terms(n); m++) {
        double rx, ry;
        net_image_vector(n, pos, gamma, n->motor_i[m], n->motor_j[m], n->motor_nx[m],
                         n->motor_ny[m], &rx, &ry);
        double rho = sqrt(rx * rx + ry * ry + eps2), r3 = rho * rho * rho;
        double B[4] = {n->f0 * (1 / rho - rx * rx / r3), -n->f0 * rx * ry / r3,
                       -n->f0 * rx * ry / r3, n->f0 * (1 / rho - ry * ry / r3)};
        term_nodes tn = pair_nodes(n->motor_i[m], n->motor_j[m]);
        add_term(h, &tn, h->off_motor + 4 * m, B, &n->motor_ny[m], Ly);
    }
}

void energy_hessian_mul(const energy_hessian *h, const double *x, double *y)
{
    for (int r = 0; r < h->n; r++) {
        double s = 0;
        for (int q = h->row_ptr[r]; q < h->row_ptr[r + 1]; q++)
            s += h->val[q] * x[h->col[q]];
        y[r] = s;
    }
}
