/* net_checks.h - what test_net.c and test_net_motors.c share: building a network (or failing
 * the test), bond directions, union-find, and an independent model of the lattice re-derived
 * from the documented draw order (phantoms, dilution, pruning, the largest cluster). The
 * functions are static inline, as in testutil.h, so that a file using only some of them
 * compiles without unused-function warnings. */
#ifndef MOTORNET_NET_CHECKS_H
#define MOTORNET_NET_CHECKS_H

#include "testutil.h"

#include "net.h"

#include <gsl/gsl_rng.h>

#define H3 0.86602540378443864676 /* sqrt(3)/2 */

static inline net *build(const net_params *p)
{
    char err[256] = "";
    net *n = net_build(p, err, sizeof err);
    if (!n)
        print_error("net_build failed: %s\n", err);
    assert_non_null(n);
    return n;
}

static inline net_params params(int W, double Q, int n_sub, uint64_t seed)
{
    net_params p;
    net_params_default(&p);
    p.W = W;
    p.Q = Q;
    p.n_sub = n_sub;
    p.seed = seed;
    p.span = MOTOR_SPAN_SEGMENT; /* the candidates these checks count; strand tests set it */
    return p;
}

/* Bond vector at gamma = 0 from the stored positions and image shifts. */
static inline void bond_vec(const net *n, int b, double *dx, double *dy)
{
    int a = n->bond_a[b], c = n->bond_c[b];
    *dx = n->pos0[2 * c] - n->pos0[2 * a] + n->bond_nx[b] * n->Lx;
    *dy = n->pos0[2 * c + 1] - n->pos0[2 * a + 1] + n->bond_ny[b] * n->Ly;
}

/* Direction 0, 1, 2 of a bond of length s along 0, 60 or 120 deg; fails otherwise. */
static inline int bond_dir(const net *n, int b)
{
    static const double ex[3] = {1.0, 0.5, -0.5}, ey[3] = {0.0, H3, H3};
    double dx, dy;
    bond_vec(n, b, &dx, &dy);
    for (int d = 0; d < 3; d++)
        if (fabs(dx - n->s * ex[d]) < 1e-12 && fabs(dy - n->s * ey[d]) < 1e-12)
            return d;
    print_error("bond %d has d = (%.17g, %.17g), not s = %g along 0/60/120 deg\n", b, dx, dy, n->s);
    fail();
    return -1;
}

/* The lattice segment id 3 v + d of the net's segment g (bonds g n_sub .. g n_sub + n_sub - 1),
 * read off its first node's position and its direction. */
static inline int segment_of_group(const net *n, int g)
{
    int W = n->W, a = n->bond_a[g * n->n_sub];
    int j = (int)lround(n->pos0[2 * a + 1] / H3) % W;
    int i = ((int)lround(n->pos0[2 * a] - 0.5 * (j % 2)) % W + W) % W;
    return 3 * (j * W + i) + bond_dir(n, g * n->n_sub);
}

static inline int uf_find(int *parent, int x)
{
    while (parent[x] != x)
        x = parent[x] = parent[parent[x]];
    return x;
}

static inline void uf_join(int *parent, int a, int b)
{
    a = uf_find(parent, a);
    b = uf_find(parent, b);
    if (a != b)
        parent[a < b ? b : a] = a < b ? a : b;
}

/* The first bond of motor m's strand. */
static inline int motor_bond0(const net *n, int m)
{
    return n->strand_bonds[n->strand_ptr[n->motor_strand[m]]];
}

/* ---- An independent model of the lattice, re-derived from the documented draw order ---- */

typedef struct {
    int W, V;
    int nb[3][64 * 64], pv[3][64 * 64];
    unsigned char phantom[64 * 64], present[3 * 64 * 64];
} ref_lattice;

static inline void ref_neighbours(ref_lattice *R, int W)
{
    R->W = W;
    R->V = W * W;
    for (int j = 0; j < W; j++)
        for (int i = 0; i < W; i++) {
            int o = j % 2;
            int ti[3] = {i + 1, i + o, i - 1 + o}, tj[3] = {j, j + 1, j + 1};
            for (int d = 0; d < 3; d++) {
                int u = (tj[d] % W) * W + (ti[d] + W) % W;
                R->nb[d][j * W + i] = u;
                R->pv[d][u] = j * W + i;
            }
        }
}

/* Phantoms and dilution exactly as documented: W^2 uniform_int(3), then 3 W^2 uniforms. */
static inline void ref_dilute(ref_lattice *R, int W, double Q, uint64_t seed)
{
    ref_neighbours(R, W);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, (unsigned long)seed);
    for (int v = 0; v < R->V; v++)
        R->phantom[v] = (unsigned char)gsl_rng_uniform_int(r, 3);
    for (int k = 0; k < 3 * R->V; k++)
        R->present[k] = !(gsl_rng_uniform(r) < Q);
    gsl_rng_free(r);
}

static inline int ref_touch(const ref_lattice *R, int v, int d)
{
    return R->present[3 * v + d] || R->present[3 * R->pv[d][v] + d];
}

static inline int ref_xl_on(const ref_lattice *R, int v, int d)
{
    if (R->phantom[v] == d)
        return 0;
    for (int e = 0; e < 3; e++)
        if (e != R->phantom[v] && !ref_touch(R, v, e))
            return 0;
    return 1;
}

/* Segment-local pruning (a different algorithm from net.c's per-piece sweep): a segment
 * stays iff walking back from its start and forward from its end along present segments
 * meets a crosslink of its filament each way, and the two are different vertices (a ring
 * with a single crosslink meets the same one both ways). Repeated until nothing changes. */
static inline void ref_prune(ref_lattice *R)
{
    int changed = 1;
    while (changed) {
        changed = 0;
        for (int seg = 0; seg < 3 * R->V; seg++) {
            if (!R->present[seg])
                continue;
            int v = seg / 3, d = seg % 3, u = R->nb[d][v];
            int back = -1, fwd = -1, w = v;
            for (int step = 0; step <= 2 * R->W; step++) {
                if (ref_xl_on(R, w, d)) {
                    back = w;
                    break;
                }
                if (!R->present[3 * R->pv[d][w] + d])
                    break;
                w = R->pv[d][w];
            }
            w = u;
            for (int step = 0; step <= 2 * R->W; step++) {
                if (ref_xl_on(R, w, d)) {
                    fwd = w;
                    break;
                }
                if (!R->present[3 * w + d])
                    break;
                w = R->nb[d][w];
            }
            if (back < 0 || fwd < 0 || back == fwd) {
                R->present[seg] = 0;
                changed = 1;
            }
        }
    }
}

/* Largest cluster by node count (vertex nodes + (n_sub - 1) mid-nodes per segment); ties to
 * the cluster with the lowest node key (2 v crosslink node, 2 v + 1 phantom node). */
static inline void ref_largest_cluster(ref_lattice *R, int n_sub)
{
    static int parent[2 * 64 * 64];
    static long size[2 * 64 * 64];
    static unsigned char used[2 * 64 * 64];
    int K = 2 * R->V;
    for (int k = 0; k < K; k++) {
        parent[k] = k;
        size[k] = 0;
        used[k] = 0;
    }
    for (int seg = 0; seg < 3 * R->V; seg++) {
        if (!R->present[seg])
            continue;
        int v = seg / 3, d = seg % 3, u = R->nb[d][v];
        int a = 2 * v + (R->phantom[v] == d), c = 2 * u + (R->phantom[u] == d);
        used[a] = used[c] = 1;
        uf_join(parent, a, c);
    }
    for (int seg = 0; seg < 3 * R->V; seg++)
        if (R->present[seg])
            size[uf_find(parent, 2 * (seg / 3) + (R->phantom[seg / 3] == seg % 3))] += n_sub - 1;
    for (int k = 0; k < K; k++)
        size[uf_find(parent, k)] += used[k];
    int best = -1;
    for (int k = 0; k < K; k++)
        if (used[k] && (best < 0 || size[uf_find(parent, k)] > size[best]))
            best = uf_find(parent, k);
    for (int seg = 0; seg < 3 * R->V; seg++)
        if (R->present[seg] &&
            uf_find(parent, 2 * (seg / 3) + (R->phantom[seg / 3] == seg % 3)) != best)
            R->present[seg] = 0;
}

#endif
