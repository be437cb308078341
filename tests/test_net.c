/* test_net.c - network generation (net.c): exact counts of the intact lattice, structural
 * invariants of diluted networks rechecked from the bond list, an independent brute-force
 * re-derivation of dilution and pruning, statistics over seeds, motors, parameter errors,
 * determinism. */
#include "testutil.h"

#include "net.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <string.h>

#define H3 0.86602540378443864676 /* sqrt(3)/2 */

static net *build(const net_params *p)
{
    char err[256] = "";
    net *n = net_build(p, err, sizeof err);
    if (!n)
        print_error("net_build failed: %s\n", err);
    assert_non_null(n);
    return n;
}

static net_params params(int W, double Q, int n_sub, uint64_t seed)
{
    net_params p;
    net_params_default(&p);
    p.W = W;
    p.Q = Q;
    p.n_sub = n_sub;
    p.seed = seed;
    return p;
}

/* Bond vector at gamma = 0 from the stored positions and image shifts. */
static void bond_vec(const net *n, int b, double *dx, double *dy)
{
    int a = n->bond_a[b], c = n->bond_c[b];
    *dx = n->pos0[2 * c] - n->pos0[2 * a] + n->bond_nx[b] * n->Lx;
    *dy = n->pos0[2 * c + 1] - n->pos0[2 * a + 1] + n->bond_ny[b] * n->Ly;
}

/* Direction 0, 1, 2 of a bond of length s along 0, 60 or 120 deg; fails otherwise. */
static int bond_dir(const net *n, int b)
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

static int uf_find(int *parent, int x)
{
    while (parent[x] != x)
        x = parent[x] = parent[parent[x]];
    return x;
}

static void uf_join(int *parent, int a, int b)
{
    a = uf_find(parent, a);
    b = uf_find(parent, b);
    if (a != b)
        parent[a < b ? b : a] = a < b ? a : b;
}

/* The bond list's incidence, recomputed for check_structure: each bond's lattice direction,
 * and per node and direction the bond leaving it (out) and the one arriving (in), or -1. */
typedef struct {
    int *dir, *out, *in;
} incidence;

/* Counts and positions that follow from the sizes alone. */
static void check_counts(const net *n)
{
    int N = n->n_nodes, B = n->n_bonds, ns = n->n_sub;
    assert_int_equal(B, n->n_segments * ns);
    assert_rel(n->s, 1.0 / ns, 1e-15);
    assert_int_equal(net_maxwell_count(n, 0), 2 * N - 2 - B);
    assert_int_equal(net_maxwell_count(n, 1), 2 * N - 2 - B - n->n_tri);
    for (int k = 0; k < N; k++) {
        assert_true(n->pos0[2 * k] >= 0 && n->pos0[2 * k] < n->Lx);
        assert_true(n->pos0[2 * k + 1] >= 0 && n->pos0[2 * k + 1] < n->Ly);
    }
}

/* One filament per direction per node; a segment's bonds consecutive: same direction and
 * piece, chained a -> c. */
static incidence check_bonds(const net *n)
{
    int N = n->n_nodes, B = n->n_bonds, ns = n->n_sub;
    incidence I = {malloc(B * sizeof(int)), malloc(3 * N * sizeof(int)),
                   malloc(3 * N * sizeof(int))};
    for (int k = 0; k < 3 * N; k++)
        I.out[k] = I.in[k] = -1;
    for (int b = 0; b < B; b++) {
        I.dir[b] = bond_dir(n, b); /* length s along a lattice direction */
        int a = n->bond_a[b], c = n->bond_c[b];
        assert_true(a >= 0 && a < N && c >= 0 && c < N && a != c);
        assert_int_equal(I.out[3 * a + I.dir[b]], -1);
        assert_int_equal(I.in[3 * c + I.dir[b]], -1);
        I.out[3 * a + I.dir[b]] = b;
        I.in[3 * c + I.dir[b]] = b;
    }
    for (int g = 0; g < n->n_segments; g++)
        for (int k = 1; k < ns; k++) {
            int b = g * ns + k;
            assert_int_equal(I.dir[b], I.dir[b - 1]);
            assert_int_equal(n->bond_c[b - 1], n->bond_a[b]);
            assert_int_equal(n->bond_fil[b], n->bond_fil[b - 1]);
        }
    return I;
}

/* Crosslinks: nodes where bonds of two different directions meet. */
static void check_crosslinks(const net *n, const incidence *I)
{
    int n_xl = 0;
    for (int k = 0; k < n->n_nodes; k++) {
        int ndir = 0;
        for (int d = 0; d < 3; d++) {
            int has = I->out[3 * k + d] >= 0 || I->in[3 * k + d] >= 0;
            ndir += has;
            /* A filament end (one bond along d here) must be a crosslink after pruning. */
            if (has && (I->out[3 * k + d] < 0 || I->in[3 * k + d] < 0))
                assert_true(n->is_crosslink[k]);
        }
        assert_true(ndir >= 1 && ndir <= 2);
        assert_int_equal(n->is_crosslink[k], ndir == 2);
        n_xl += ndir == 2;
    }
    assert_int_equal(n->n_crosslinks, n_xl);
}

/* Triples: exactly the pairs (bond into a node, bond out of it along the same direction).
 * Returns the union-find forest of bonds chained by triples (the pieces). */
static int *check_triples(const net *n, const incidence *I)
{
    int B = n->n_bonds, want_tri = 0;
    int *seen = calloc(B, sizeof *seen), *parent = malloc(B * sizeof *parent);
    for (int b = 0; b < B; b++)
        parent[b] = b;
    for (int b = 0; b < B; b++)
        want_tri += I->out[3 * n->bond_c[b] + I->dir[b]] >= 0;
    assert_int_equal(n->n_tri, want_tri);
    for (int t = 0; t < n->n_tri; t++) {
        int b1 = n->tri_b1[t], b2 = n->tri_b2[t];
        assert_int_equal(n->bond_c[b1], n->bond_a[b2]);
        assert_int_equal(I->out[3 * n->bond_c[b1] + I->dir[b1]], b2);
        assert_int_equal(seen[b1]++, 0);
        uf_join(parent, b1, b2);
    }
    free(seen);
    return parent;
}

/* Pieces = bonds chained by triples: one id each, >= 2 distinct crosslinks each (a crosslink
 * is on two pieces, counted once on each); node_fil is the piece of one of the node's bonds. */
static void check_pieces(const net *n, const incidence *I, int *parent)
{
    int N = n->n_nodes, B = n->n_bonds, F = n->n_filaments, n_comp = 0;
    int *fil_of_root = malloc(B * sizeof(int)), *root_of_fil = malloc((F + 1) * sizeof(int));
    int *xl_count = calloc(F + 1, sizeof(int));
    for (int b = 0; b < B; b++)
        fil_of_root[b] = -1;
    for (int f = 0; f < F; f++)
        root_of_fil[f] = -1;
    for (int b = 0; b < B; b++) {
        int r = uf_find(parent, b), f = n->bond_fil[b];
        assert_true(f >= 0 && f < F);
        if (fil_of_root[r] < 0) {
            fil_of_root[r] = f;
            assert_int_equal(root_of_fil[f], -1); /* distinct pieces have distinct ids */
            root_of_fil[f] = r;
            n_comp++;
        }
        assert_int_equal(fil_of_root[r], f);
    }
    assert_int_equal(n_comp, F);
    for (int k = 0; k < N; k++) {
        int ok = 0;
        for (int d = 0; d < 3; d++) {
            int bo = I->out[3 * k + d], bi = I->in[3 * k + d];
            int bb = bo >= 0 ? bo : bi;
            if (n->is_crosslink[k] && bb >= 0)
                xl_count[n->bond_fil[bb]]++;
            ok |= (bo >= 0 && n->bond_fil[bo] == n->node_fil[k]) ||
                  (bi >= 0 && n->bond_fil[bi] == n->node_fil[k]);
        }
        assert_true(ok);
    }
    for (int f = 0; f < F; f++)
        assert_true(xl_count[f] >= 2);
    free(fil_of_root);
    free(root_of_fil);
    free(xl_count);
}

/* Nodes: the segments' end (vertex) nodes plus n_sub - 1 mid-nodes per segment; one connected
 * cluster; motor candidates: segments whose two end nodes are crosslinks. */
static void check_nodes(const net *n)
{
    int N = n->n_nodes, ns = n->n_sub, n_ends = 0, n_cand = 0;
    unsigned char *is_end = calloc(N + 1, 1);
    for (int g = 0; g < n->n_segments; g++) {
        int e[2] = {n->bond_a[g * ns], n->bond_c[g * ns + ns - 1]};
        for (int k = 0; k < 2; k++)
            if (!is_end[e[k]]) {
                is_end[e[k]] = 1;
                n_ends++;
            }
        n_cand += n->is_crosslink[e[0]] && n->is_crosslink[e[1]];
    }
    assert_int_equal(N, n_ends + n->n_segments * (ns - 1));
    for (int k = 0; k < N; k++)
        if (n->is_crosslink[k])
            assert_true(is_end[k]);
    assert_int_equal(n->n_motor_candidates, n_cand);
    free(is_end);

    int *np = malloc((N + 1) * sizeof *np);
    for (int k = 0; k < N; k++)
        np[k] = k;
    for (int b = 0; b < n->n_bonds; b++)
        uf_join(np, n->bond_a[b], n->bond_c[b]);
    for (int k = 0; k < N; k++)
        assert_int_equal(uf_find(np, k), 0);
    free(np);
}

/* Invariants any built network must satisfy, recomputed from the bond list alone. */
static void check_structure(const net *n)
{
    check_counts(n);
    incidence I = check_bonds(n);
    check_crosslinks(n, &I);
    int *parent = check_triples(n, &I);
    check_pieces(n, &I, parent);
    check_nodes(n);
    free(parent);
    free(I.dir);
    free(I.out);
    free(I.in);
}

/* The first bond of motor m's strand. */
static int motor_bond0(const net *n, int m)
{
    return n->strand_bonds[n->strand_ptr[n->motor_strand[m]]];
}

/* ---- An independent model of the lattice, re-derived from the documented draw order ---- */

typedef struct {
    int W, V;
    int nb[3][64 * 64], pv[3][64 * 64];
    unsigned char phantom[64 * 64], present[3 * 64 * 64];
} ref_lattice;

static void ref_neighbours(ref_lattice *R, int W)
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
static void ref_dilute(ref_lattice *R, int W, double Q, uint64_t seed)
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

static int ref_touch(const ref_lattice *R, int v, int d)
{
    return R->present[3 * v + d] || R->present[3 * R->pv[d][v] + d];
}

static int ref_xl_on(const ref_lattice *R, int v, int d)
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
static void ref_prune(ref_lattice *R)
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
static void ref_largest_cluster(ref_lattice *R, int n_sub)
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

/* Pieces of the reference lattice: counts all runs and, separately, runs that are not
 * intact rings (their count, sum and sum of squares of lengths). */
static void ref_pieces(const ref_lattice *R, int *n_all, int *n_open, double *sum, double *sum2)
{
    static unsigned char visited[64 * 64];
    int line[128];
    *n_all = *n_open = 0;
    *sum = *sum2 = 0;
    for (int d = 0; d < 3; d++) {
        memset(visited, 0, sizeof visited);
        for (int v0 = 0; v0 < R->V; v0++) {
            if (visited[v0])
                continue;
            int len = 0, v = v0;
            do {
                visited[v] = 1;
                line[len++] = v;
                v = R->nb[d][v];
            } while (v != v0);
            int gap = -1;
            for (int k = 0; k < len; k++)
                if (!R->present[3 * line[k] + d])
                    gap = k;
            if (gap < 0) {
                (*n_all)++;
                continue;
            }
            int run = 0;
            for (int t = 1; t <= len; t++) {
                if (R->present[3 * line[(gap + t) % len] + d]) {
                    run++;
                } else if (run > 0) {
                    (*n_all)++;
                    (*n_open)++;
                    *sum += run;
                    *sum2 += (double)run * run;
                    run = 0;
                }
            }
        }
    }
}

/* The lattice segment id 3 v + d of the net's segment g (bonds g n_sub .. g n_sub + n_sub - 1),
 * read off its first node's position and its direction. */
static int segment_of_group(const net *n, int g)
{
    int W = n->W, a = n->bond_a[g * n->n_sub];
    int j = (int)lround(n->pos0[2 * a + 1] / H3) % W;
    int i = ((int)lround(n->pos0[2 * a] - 0.5 * (j % 2)) % W + W) % W;
    return 3 * (j * W + i) + bond_dir(n, g * n->n_sub);
}

/* Compares a built network with the reference derivation: the same lattice segments survive,
 * the two non-phantom directions share one node per vertex and the phantom has its own. */
static void check_against_reference(const net *n, const net_params *p)
{
    static ref_lattice R;
    ref_dilute(&R, p->W, p->Q, p->seed);
    int pc[3] = {0, 0, 0};
    for (int v = 0; v < R.V; v++)
        pc[R.phantom[v]]++;
    for (int d = 0; d < 3; d++)
        assert_int_equal(n->phantom_count[d], pc[d]);
    int n_dil = 0;
    for (int k = 0; k < 3 * R.V; k++)
        n_dil += R.present[k];
    assert_int_equal(n->n_segments_diluted, n_dil);
    assert_int_equal(n->n_segments_built, 3 * R.V);
    int n_all, n_open;
    double sum, sum2;
    ref_pieces(&R, &n_all, &n_open, &sum, &sum2);
    assert_int_equal(n->n_pieces_diluted, n_all);
    assert_rel(n->mean_length_diluted, (double)n_dil / n_all, 1e-14);

    ref_prune(&R);
    ref_largest_cluster(&R, p->n_sub);

    int ns = p->n_sub, n_seg = 0;
    static int node_at[3 * 64 * 64][2]; /* the net's node of segment (v, d) at v and at u */
    static unsigned char got[3 * 64 * 64];
    memset(got, 0, sizeof got);
    for (int k = 0; k < 3 * R.V; k++)
        n_seg += R.present[k];
    assert_int_equal(n->n_segments, n_seg);
    for (int g = 0; g < n->n_segments; g++) {
        int b0 = g * ns, a = n->bond_a[b0], seg = segment_of_group(n, g);
        assert_true(R.present[seg]); /* a surviving segment the reference also keeps */
        assert_int_equal(got[seg]++, 0);
        node_at[seg][0] = a;
        node_at[seg][1] = n->bond_c[b0 + ns - 1];
    }
    /* Node sharing at every vertex. */
    for (int v = 0; v < R.V; v++) {
        int node[3] = {-1, -1, -1};
        for (int d = 0; d < 3; d++) {
            int so = 3 * v + d, si = 3 * R.pv[d][v] + d;
            if (R.present[so])
                node[d] = node_at[so][0];
            if (R.present[si]) {
                if (node[d] >= 0)
                    assert_int_equal(node[d], node_at[si][1]);
                node[d] = node_at[si][1];
            }
        }
        int ph = R.phantom[v], e1 = (ph + 1) % 3, e2 = (ph + 2) % 3;
        if (node[e1] >= 0 && node[e2] >= 0) {
            assert_int_equal(node[e1], node[e2]);
            assert_true(n->is_crosslink[node[e1]]);
        }
        for (int e = 0; e < 3; e++)
            if (e != ph && node[e] >= 0 && node[ph] >= 0)
                assert_int_not_equal(node[e], node[ph]);
        if (node[ph] >= 0)
            assert_false(n->is_crosslink[node[ph]]);
    }
}

/* ---- Tests ------------------------------------------------------------------------------- */

static void test_intact_lattice(void **state)
{
    (void)state;
    const int W = 8, W2 = W * W;
    for (int ns = 1; ns <= 3; ns++) {
        net_params p = params(W, 0.0, ns, 5);
        net *n = build(&p);
        assert_int_equal(n->n_segments_built, 3 * W2);
        assert_int_equal(n->n_segments_diluted, 3 * W2);
        assert_int_equal(n->n_segments, 3 * W2);
        assert_int_equal(n->n_nodes, 2 * W2 + 3 * W2 * (ns - 1));
        assert_int_equal(n->n_bonds, 3 * W2 * ns);
        assert_int_equal(n->n_tri, 3 * W2 * ns); /* every line is a closed ring */
        assert_int_equal(n->n_crosslinks, W2);
        /* W lines at 0 deg (W long), W/2 at 60 and at 120 deg (2W long). */
        assert_int_equal(n->n_filaments, 2 * W);
        assert_int_equal(n->n_pieces_diluted, 2 * W);
        assert_rel(n->mean_length_diluted, 3.0 * W2 / (2 * W), 1e-15);
        assert_rel(n->Lx, W, 1e-15);
        assert_rel(n->Ly, W * sqrt(3.0) / 2, 1e-15);
        assert_rel(net_area(n), W * W * sqrt(3.0) / 2, 1e-15);
        assert_int_equal(net_maxwell_count(n, 0), 2 * n->n_nodes - 2 - 3 * W2 * ns);
        assert_int_equal(n->phantom_count[0] + n->phantom_count[1] + n->phantom_count[2], W2);
        for (int b = 0; b < n->n_bonds; b++) {
            double dx, dy;
            bond_vec(n, b, &dx, &dy);
            assert_rel(hypot(dx, dy), 1.0 / ns, 1e-14);
            assert_rel(n->bond_rest[b], 1.0 / ns, 0);
        }
        /* Along a ring all bonds are parallel, so every triple is straight. */
        for (int t = 0; t < n->n_tri; t++)
            assert_int_equal(bond_dir(n, n->tri_b1[t]), bond_dir(n, n->tri_b2[t]));
        /* Vertex nodes sit exactly on the lattice. */
        int on_lattice = 0;
        for (int k = 0; k < n->n_nodes; k++) {
            double y = n->pos0[2 * k + 1] / H3;
            int j = (int)lround(y);
            double x = n->pos0[2 * k] - 0.5 * (j % 2);
            on_lattice += fabs(y - j) < 1e-12 && fabs(x - lround(x)) < 1e-12;
        }
        assert_int_equal(on_lattice, 2 * W2);
        assert_rel(n->mu, 1.0, 0);
        assert_rel(n->s, 1.0 / ns, 0);
        assert_int_equal(n->W, W);
        assert_int_equal(n->n_sub, ns);
        check_structure(n);
        check_against_reference(n, &p);
        net_free(n);
    }
}

static void test_diluted_small(void **state)
{
    (void)state;
    /* W = 8, Q = 1/4 and seed 7: checked in detail; then many seeds and n_sub values with
     * the same independent checks. */
    net_params p = params(8, 0.25, 2, 7);
    net *n = build(&p);
    assert_int_equal(n->n_segments_built, 192);
    assert_true(n->n_segments_diluted < 192 && n->n_segments < n->n_segments_diluted);
    check_structure(n);
    check_against_reference(n, &p);
    print_message("W=8 Q=0.25 seed=7: %d -> %d -> %d segments, %d nodes, %d crosslinks, "
                  "%d pieces, Maxwell %d (%d with bending)\n",
                  n->n_segments_built, n->n_segments_diluted, n->n_segments, n->n_nodes,
                  n->n_crosslinks, n->n_filaments, net_maxwell_count(n, 0),
                  net_maxwell_count(n, 1));
    net_free(n);
    for (uint64_t seed = 1; seed <= 40; seed++)
        for (int ns = 1; ns <= 3; ns++) {
            double Q = seed % 2 ? 0.25 : 0.15;
            net_params q = params(8, Q, ns, seed);
            n = build(&q);
            check_structure(n);
            check_against_reference(n, &q);
            net_free(n);
        }
}

/* Nothing survives at Q = 0.99: an empty but valid network (G = 0), not an error. */
static void test_empty(void **state)
{
    (void)state;
    net_params p = params(8, 0.99, 2, 1);
    net *n = build(&p);
    assert_int_equal(n->n_nodes, 0);
    assert_int_equal(n->n_bonds, 0);
    assert_int_equal(n->n_tri, 0);
    assert_int_equal(n->n_filaments, 0);
    assert_int_equal(n->n_motor_candidates, 0);
    assert_int_equal(net_maxwell_count(n, 1), -2);
    net_free(n);
}

static void test_statistics(void **state)
{
    (void)state;
    const int W = 16, n_seeds = 200;
    const double Q = 0.25;
    long ph[3] = {0, 0, 0}, n_vert = 0, n_built = 0, n_dil = 0, n_after = 0, n_open = 0;
    double sum = 0, sum2 = 0;
    static ref_lattice R;
    for (int k = 0; k < n_seeds; k++) {
        net_params p = params(W, Q, 2, 1000 + k);
        net *n = build(&p);
        for (int d = 0; d < 3; d++)
            ph[d] += n->phantom_count[d];
        n_vert += W * W;
        n_built += n->n_segments_built;
        n_dil += n->n_segments_diluted;
        n_after += n->n_segments;
        ref_dilute(&R, W, Q, p.seed);
        int na, no;
        double s1, s2;
        ref_pieces(&R, &na, &no, &s1, &s2);
        assert_int_equal(n->n_pieces_diluted, na);
        n_open += no;
        sum += s1;
        sum2 += s2;
        net_free(n);
    }
    /* Each tolerance is 4 standard errors of the estimate from this sample. */
    for (int d = 0; d < 3; d++) {
        double f = (double)ph[d] / n_vert, se = sqrt((1.0 / 3) * (2.0 / 3) / n_vert);
        print_message("phantom direction %d: %.5f (1/3 +- %.5f)\n", d, f, 4 * se);
        assert_abs_le(f - 1.0 / 3, 4 * se);
    }
    double removed = 1.0 - (double)n_dil / n_built, se_q = sqrt(Q * (1 - Q) / n_built);
    print_message("removed fraction: %.5f (Q = %.2f +- %.5f)\n", removed, Q, 4 * se_q);
    assert_abs_le(removed - Q, 4 * se_q);
    double mean = sum / n_open, var = sum2 / n_open - mean * mean;
    double se_l = sqrt(var / n_open);
    print_message("mean piece length before pruning: %.4f over %ld pieces (1/Q = %.4f +- %.4f)\n",
                  mean, n_open, 1 / Q, 4 * se_l);
    assert_abs_le(mean - 1 / Q, 4 * se_l);
    double pruned = 1.0 - (double)n_after / n_dil;
    print_message("fraction of surviving segments pruned at Q = 1/4, W = %d: %.4f\n", W, pruned);
    /* MODEL.md: "about 30 %". */
    assert_true(pruned > 0.2 && pruned < 0.4);
}

/* n is n0 with motors: the same network and noise. */
static void check_same_network(const net *n, const net *n0)
{
    /* Same network and noise as without motors. */
    assert_int_equal(n->n_nodes, n0->n_nodes);
    assert_int_equal(n->n_bonds, n0->n_bonds);
    assert_int_equal(n->n_tri, n0->n_tri);
    size_t N = n->n_nodes, B = n->n_bonds, T = n->n_tri;
    assert_memory_equal(n->pos0, n0->pos0, 2 * N * sizeof(double));
    assert_memory_equal(n->noise, n0->noise, 2 * N * sizeof(double));
    assert_memory_equal(n->is_crosslink, n0->is_crosslink, N);
    assert_memory_equal(n->bond_a, n0->bond_a, B * sizeof(int));
    assert_memory_equal(n->bond_c, n0->bond_c, B * sizeof(int));
    assert_memory_equal(n->bond_nx, n0->bond_nx, B * sizeof(int));
    assert_memory_equal(n->bond_ny, n0->bond_ny, B * sizeof(int));
    assert_memory_equal(n->tri_b1, n0->tri_b1, T * sizeof(int));
    assert_memory_equal(n->tri_b2, n0->tri_b2, T * sizeof(int));
}

/* Each motor on its own segment (n_sub bonds from a segment start, crosslinks at both ends, of
 * length l0 = 1 at the built state); restlength motors shorten their bonds by f0 / n_sub. */
static void check_motor_segments(const net *n, int ns, int restlength, double f0)
{
    size_t B = n->n_bonds;
    unsigned char *is_motor_bond = calloc(B, 1);
    for (int m = 0; m < n->n_motors; m++) {
        int b0 = motor_bond0(n, m);
        assert_int_equal(b0 % ns, 0); /* starts a segment */
        assert_int_equal(n->motor_i[m], n->bond_a[b0]);
        assert_int_equal(n->motor_j[m], n->bond_c[b0 + ns - 1]);
        assert_true(n->is_crosslink[n->motor_i[m]]);
        assert_true(n->is_crosslink[n->motor_j[m]]);
        int sx = 0, sy = 0;
        for (int k = 0; k < ns; k++) {
            assert_int_equal(is_motor_bond[b0 + k], 0); /* distinct segments */
            is_motor_bond[b0 + k] = 1;
            sx += n->bond_nx[b0 + k];
            sy += n->bond_ny[b0 + k];
        }
        assert_int_equal(n->motor_nx[m], sx);
        assert_int_equal(n->motor_ny[m], sy);
        /* r_ij at the built state is the segment: length l0 = 1. */
        int i = n->motor_i[m], j = n->motor_j[m];
        double rx = n->pos0[2 * j] - n->pos0[2 * i] + sx * n->Lx;
        double ry = n->pos0[2 * j + 1] - n->pos0[2 * i + 1] + sy * n->Ly;
        assert_rel(hypot(rx, ry), 1.0, 1e-14);
    }
    for (size_t b = 0; b < B; b++) {
        double want_rest = (restlength && is_motor_bond[b]) ? 1.0 / ns - f0 / ns : 1.0 / ns;
        assert_rel(n->bond_rest[b], want_rest, 1e-15);
    }
    free(is_motor_bond);
}

static void test_motors(void **state)
{
    (void)state;
    for (int ns = 2; ns <= 3; ns++) {
        net_params p0 = params(16, 0.25, ns, 3);
        net *n0 = build(&p0);
        assert_int_equal(n0->n_motors, 0);
        for (int model = 0; model <= 1; model++) {
            net_params p = p0;
            p.rho_m = 0.061;
            p.f0 = 0.3;
            p.motor = model ? MOTOR_RESTLENGTH : MOTOR_DIPOLE;
            net *n = build(&p);
            int want = (int)lround(0.061 * 16 * 16 * sqrt(3.0) / 2);
            assert_int_equal(want, 14);
            assert_int_equal(n->n_motors, want);
            assert_rel(n->f0, 0.3, 0);
            assert_rel(n->motor_eps, 1e-4, 0);
            assert_rel(n->kappa, 1e-3, 0);
            assert_int_equal(n->motor, p.motor);
            check_same_network(n, n0);
            size_t N = n->n_nodes;
            check_motor_segments(n, ns, model, 0.3);
            /* Folded fraction: none at the built state; one motor folded by hand. */
            double *pos = malloc(2 * N * sizeof *pos);
            net_initial_state(n, 0.0, 0.0, pos);
            assert_rel(net_folded_fraction(n, pos, 0.0), 0.0, 0);
            int i = n->motor_i[0], j = n->motor_j[0];
            pos[2 * j] = pos[2 * i] - n->motor_nx[0] * n->Lx + 0.1;
            pos[2 * j + 1] = pos[2 * i + 1] - n->motor_ny[0] * n->Ly + 0.1;
            assert_rel(net_folded_fraction(n, pos, 0.0), 1.0 / n->n_motors, 1e-15);
            free(pos);
            net_free(n);
        }
        net_free(n0);
    }
    /* Dipole and restlength pick the same segments for the same seed. */
    net_params p = params(16, 0.25, 2, 11);
    p.rho_m = 0.1;
    net *a = build(&p);
    p.motor = MOTOR_RESTLENGTH;
    p.f0 = 1.0;
    net *b = build(&p);
    assert_memory_equal(a->motor_strand, b->motor_strand, a->n_motors * sizeof(int));
    for (int m = 0; m < b->n_motors; m++)
        assert_rel(b->bond_rest[motor_bond0(b, m)], 0.0, 0); /* f0 = mu: s - 1/n_sub = 0 */
    net_free(a);
    net_free(b);

    /* Too many motors for the candidates is an error naming rho_m. */
    char err[256] = "";
    p = params(8, 0.25, 2, 3);
    p.rho_m = 10.0;
    assert_null(net_build(&p, err, sizeof err));
    assert_int_equal(strncmp(err, "rho_m ", 6), 0);
    assert_non_null(strstr(err, "crosslinks"));
    /* Every candidate can be used. */
    p = params(8, 0.0, 2, 3);
    net *c = build(&p);
    int n_cand = c->n_motor_candidates;
    net_free(c);
    p.rho_m = n_cand / (64 * sqrt(3.0) / 2);
    c = build(&p);
    assert_int_equal(c->n_motors, n_cand);
    net_free(c);
}

/* A hand-built filament of two segments (n_sub = 2) through vertex node 2: nodes 0 - 1 - 2 -
 * 3 - 4 with mid-nodes 1 and 3; the last bond crosses the box (image shift nx = 1). */
static net *two_segments(int middle_is_crosslink)
{
    net *n = net_alloc(5, 4, 3, 0);
    assert_non_null(n);
    n->n_sub = 2;
    n->s = 0.5;
    n->Lx = n->Ly = 10;
    for (int b = 0; b < 4; b++) {
        n->bond_a[b] = b;
        n->bond_c[b] = b + 1;
        n->bond_rest[b] = 0.5;
        n->pos0[2 * b] = 8 + 0.5 * b;
    }
    n->pos0[8] = 0.0; /* node 4 at x = 10 - 10 */
    n->bond_nx[3] = 1;
    for (int t = 0; t < 3; t++) {
        n->tri_b1[t] = t;
        n->tri_b2[t] = t + 1;
    }
    n->is_crosslink[0] = n->is_crosslink[4] = 1;
    n->is_crosslink[2] = (unsigned char)middle_is_crosslink;
    assert_int_equal(net_strands_find(n), 0);
    return n;
}

static void test_strands_hand_built(void **state)
{
    (void)state;
    /* Through a phantom (non-crosslink) vertex: one strand, m = 2, all four bonds in order. */
    net *n = two_segments(0);
    assert_int_equal(n->n_strands, 1);
    assert_int_equal(n->strand_len[0], 2);
    assert_int_equal(n->strand_i[0], 0);
    assert_int_equal(n->strand_j[0], 4);
    assert_int_equal(n->strand_nx[0], 1);
    assert_int_equal(n->strand_ny[0], 0);
    assert_int_equal(n->strand_ptr[1] - n->strand_ptr[0], 4);
    for (int q = 0; q < 4; q++)
        assert_int_equal(n->strand_bonds[q], q);
    assert_int_equal(n->n_strands_by_len[1], 1);
    assert_true(net_strand_is_candidate(n, 0, MOTOR_SPAN_STRAND));
    assert_false(net_strand_is_candidate(n, 0, MOTOR_SPAN_SEGMENT));
    /* r_ij of the strand is the sum of its bond vectors: length 2 l0 across the box. */
    double r[2];
    net_image_vector(n, n->pos0, 0.0, n->strand_i[0], n->strand_j[0], n->strand_nx[0],
                     n->strand_ny[0], &r[0], &r[1]);
    assert_rel(r[0], 2.0, 1e-15);
    net_free(n);

    /* A crosslink between the two segments: two strands of m = 1, split at node 2. */
    n = two_segments(1);
    assert_int_equal(n->n_strands, 2);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(n->strand_len[k], 1);
        assert_int_equal(n->strand_i[k], 2 * k);
        assert_int_equal(n->strand_j[k], 2 * k + 2);
        assert_int_equal(n->strand_nx[k], k);
        assert_true(net_strand_is_candidate(n, k, MOTOR_SPAN_SEGMENT));
    }
    assert_int_equal(n->n_strands_by_len[0], 2);
    /* A restlength motor on the second strand shortens exactly its two bonds. */
    assert_int_equal(n->n_motors, 0);
    net *m = net_alloc(5, 4, 3, 1);
    memcpy(m->bond_a, n->bond_a, 4 * sizeof(int));
    memcpy(m->bond_c, n->bond_c, 4 * sizeof(int));
    memcpy(m->bond_nx, n->bond_nx, 4 * sizeof(int));
    memcpy(m->tri_b1, n->tri_b1, 3 * sizeof(int));
    memcpy(m->tri_b2, n->tri_b2, 3 * sizeof(int));
    memcpy(m->is_crosslink, n->is_crosslink, 5);
    m->n_sub = 2;
    m->s = 0.5;
    m->f0 = 0.2;
    m->motor = MOTOR_RESTLENGTH;
    for (int b = 0; b < 4; b++)
        m->bond_rest[b] = 0.5;
    assert_int_equal(net_strands_find(m), 0);
    net_motor_place(m, 0, 1);
    assert_int_equal(m->motor_strand[0], 1);
    assert_int_equal(m->motor_len[0], 1);
    const double want[4] = {0.5, 0.5, 0.4, 0.4};
    for (int b = 0; b < 4; b++)
        assert_rel(m->bond_rest[b], want[b], 1e-15);
    net_free(m);
    net_free(n);
}

/* Strand counts by m on W = 16 lattices against a count done here by walking the reference
 * lattice's filaments from crosslink to crosslink; strand motors on distinct strands, the same
 * network and noise for both spans. */
static void test_strand_counts(void **state)
{
    (void)state;
    static ref_lattice R;
    for (uint64_t seed = 1; seed <= 4; seed++) {
        net_params p = params(16, 0.25, 2, seed);
        net *n = build(&p);
        ref_dilute(&R, p.W, p.Q, p.seed);
        ref_prune(&R);
        ref_largest_cluster(&R, p.n_sub);
        int want[4] = {0, 0, 0, 0}, total = 0, segs = 0;
        for (int seg = 0; seg < 3 * R.V; seg++) {
            int v = seg / 3, d = seg % 3;
            if (!R.present[seg] || !ref_xl_on(&R, v, d))
                continue;
            int m = 0, w = v;
            do {
                assert_true(R.present[3 * w + d]);
                w = R.nb[d][w];
                m++;
            } while (!ref_xl_on(&R, w, d));
            want[m < 4 ? m - 1 : 3]++;
            total++;
            segs += m;
        }
        int n_seg = 0;
        for (int k = 0; k < 3 * R.V; k++)
            n_seg += R.present[k];
        assert_int_equal(segs, n_seg); /* every segment in exactly one strand */
        assert_int_equal(n->n_strands, total);
        for (int g = 0; g < 4; g++)
            assert_int_equal(n->n_strands_by_len[g], want[g]);
        assert_true(want[1] > 0 && want[3] > 0); /* strands longer than a segment do occur */
        /* every bond exactly once */
        unsigned char *seen = calloc(n->n_bonds, 1);
        for (int q = 0; q < n->strand_ptr[n->n_strands]; q++)
            assert_int_equal(seen[n->strand_bonds[q]]++, 0);
        assert_int_equal(n->strand_ptr[n->n_strands], n->n_bonds);
        free(seen);

        p.rho_m = 0.2;
        p.span = MOTOR_SPAN_STRAND;
        net *s = build(&p);
        assert_int_equal(s->n_motor_candidates, total);
        assert_memory_equal(s->pos0, n->pos0, 2 * sizeof(double) * n->n_nodes);
        assert_memory_equal(s->noise, n->noise, 2 * sizeof(double) * n->n_nodes);
        unsigned char *used = calloc(s->n_strands, 1);
        long len_sum = 0;
        for (int m = 0; m < s->n_motors; m++) {
            int k = s->motor_strand[m];
            assert_int_equal(used[k]++, 0);
            assert_int_equal(s->motor_len[m], s->strand_len[k]);
            assert_int_equal(s->motor_i[m], s->strand_i[k]);
            assert_int_equal(s->motor_j[m], s->strand_j[k]);
            assert_true(s->is_crosslink[s->motor_i[m]] && s->is_crosslink[s->motor_j[m]]);
            /* at the built state the strand is straight: |r_ij| = m l0 */
            double rx, ry;
            net_image_vector(s, s->pos0, 0.0, s->motor_i[m], s->motor_j[m], s->motor_nx[m],
                             s->motor_ny[m], &rx, &ry);
            assert_rel(hypot(rx, ry), s->motor_len[m], 1e-13);
            len_sum += s->motor_len[m];
        }
        assert_rel(net_motor_length_mean(s), (double)len_sum / s->n_motors, 1e-15);
        free(used);
        net_free(s);
        net_free(n);
    }
}

/* The documented stream, replayed: phantoms, dilution, then 2 n_nodes ziggurat Gaussians in
 * node order, then a partial Fisher-Yates over the candidates in segment-id order. This pins
 * the realization of a seed on every machine. */
static void test_stream_replay(void **state)
{
    (void)state;
    static ref_lattice R;
    net_params p = params(16, 0.25, 2, 77);
    p.rho_m = 0.2;
    net *n = build(&p);
    ref_dilute(&R, p.W, p.Q, p.seed);
    ref_prune(&R);
    ref_largest_cluster(&R, p.n_sub);
    int cand[3 * 16 * 16], n_cand = 0;
    for (int seg = 0; seg < 3 * R.V; seg++)
        if (R.present[seg] && ref_xl_on(&R, seg / 3, seg % 3) &&
            ref_xl_on(&R, R.nb[seg % 3][seg / 3], seg % 3))
            cand[n_cand++] = seg;
    assert_int_equal(n->n_motor_candidates, n_cand);

    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, (unsigned long)p.seed);
    for (int k = 0; k < 4 * R.V; k++) /* W^2 phantom draws, then 3 W^2 dilution draws */
        (void)(k < R.V ? (double)gsl_rng_uniform_int(r, 3) : gsl_rng_uniform(r));
    for (int k = 0; k < 2 * n->n_nodes; k++)
        assert_true(gsl_ran_gaussian_ziggurat(r, 1.0) == n->noise[k]);
    int want = (int)lround(0.2 * net_area(n));
    assert_int_equal(n->n_motors, want);
    for (int m = 0; m < want; m++) {
        int pick = m + (int)gsl_rng_uniform_int(r, (unsigned long)(n_cand - m));
        int tmp = cand[m];
        cand[m] = cand[pick];
        cand[pick] = tmp;
        assert_int_equal(segment_of_group(n, motor_bond0(n, m) / n->n_sub), cand[m]);
    }
    gsl_rng_free(r);
    net_free(n);
}

static void test_folded_shear(void **state)
{
    (void)state;
    /* Hand-built: a motor across the top/bottom boundary under shear gamma. */
    net *n = net_alloc(2, 0, 0, 1);
    assert_non_null(n);
    n->Lx = n->Ly = 10.0;
    double gamma = 0.2;
    n->motor_i[0] = 0;
    n->motor_j[0] = 1;
    n->motor_ny[0] = 1;
    double pos[4] = {5.0, 9.9, 5.0 - gamma * 10.0 + 0.05, 0.05};
    /* r = (0.05, 0.15): folded at gamma, not at 0 or -gamma (where |r_x| = 2 or 4). */
    assert_rel(net_folded_fraction(n, pos, gamma), 1.0, 0);
    assert_rel(net_folded_fraction(n, pos, 0.0), 0.0, 0);
    assert_rel(net_folded_fraction(n, pos, -gamma), 0.0, 0);
    n->motor_nx[0] = 1;
    pos[2] -= 10.0;
    assert_rel(net_folded_fraction(n, pos, gamma), 1.0, 0);
    assert_int_equal(net_maxwell_count(n, 1), 2 * 2 - 2);
    net_free(n);
    net_free(NULL);
    assert_null(net_alloc(-1, 0, 0, 0));
    net *e = net_alloc(0, 0, 0, 0);
    assert_non_null(e);
    assert_rel(net_folded_fraction(e, NULL, 0.0), 0.0, 0);
    net_free(e);
}

static void test_initial_state_and_noise(void **state)
{
    (void)state;
    net_params p = params(16, 0.25, 2, 9);
    net *n = build(&p);
    size_t N = n->n_nodes;
    double *pos = malloc(2 * N * sizeof *pos);
    net_initial_state(n, 0.05, 1e-3, pos);
    double mean = 0, m2 = 0;
    for (size_t k = 0; k < N; k++) {
        assert_rel(pos[2 * k], n->pos0[2 * k] + 0.05 * n->pos0[2 * k + 1] + 1e-3 * n->noise[2 * k],
                   1e-15);
        assert_rel(pos[2 * k + 1], n->pos0[2 * k + 1] + 1e-3 * n->noise[2 * k + 1], 1e-15);
    }
    for (size_t k = 0; k < 2 * N; k++) {
        mean += n->noise[k];
        m2 += n->noise[k] * n->noise[k];
    }
    mean /= 2 * N;
    m2 /= 2 * N;
    /* Unit Gaussians: mean 0 +- 4/sqrt(n), second moment 1 +- 4 sqrt(2/n). */
    assert_abs_le(mean, 4 / sqrt(2.0 * N));
    assert_abs_le(m2 - 1, 4 * sqrt(2.0 / (2.0 * N)));
    net_initial_state(n, 0.0, 0.0, pos);
    assert_memory_equal(pos, n->pos0, 2 * N * sizeof(double));
    free(pos);
    net_free(n);
}

static void expect_rejected(net_params p, const char *name)
{
    char err[256] = "";
    assert_int_equal(net_params_check(&p, err, sizeof err), -1);
    size_t len = strlen(name);
    if (strncmp(err, name, len) != 0 || err[len] != ' ') {
        print_error("message for %s does not start with its name: \"%s\"\n", name, err);
        fail();
    }
    char err2[256] = "";
    assert_null(net_build(&p, err2, sizeof err2));
    assert_string_equal(err, err2);
}

static void test_bad_params(void **state)
{
    (void)state;
    net_params p;
    net_params_default(&p);
    char err[256] = "";
    assert_int_equal(net_params_check(&p, err, sizeof err), 0);
    assert_int_equal(p.W, 16);
    assert_rel(p.Q, 0.25, 0);
    assert_rel(p.kappa, 1e-3, 0);
    assert_rel(p.rho_m, 0, 0);
    assert_rel(p.f0, 0, 0);
    assert_int_equal(p.motor, MOTOR_DIPOLE);
    assert_int_equal(p.n_sub, 2);
    assert_rel(p.motor_eps, 1e-4, 0);
    assert_true(p.seed == 1);

    net_params q;
#define BAD(field, value, name)                                                                    \
    do {                                                                                           \
        q = p;                                                                                     \
        q.field = value;                                                                           \
        expect_rejected(q, name);                                                                  \
    } while (0)
    BAD(W, 7, "W");
    BAD(W, 9, "W");
    BAD(W, 6, "W");
    BAD(W, 0, "W");
    BAD(W, -8, "W");
    BAD(W, 1 << 20, "W");
    BAD(Q, 1.0, "Q");
    BAD(Q, -0.01, "Q");
    BAD(Q, NAN, "Q");
    BAD(Q, INFINITY, "Q");
    BAD(f0, 1.0000001, "f0");
    BAD(f0, -1e-9, "f0");
    BAD(f0, NAN, "f0");
    BAD(f0, INFINITY, "f0");
    BAD(kappa, -1e-6, "kappa");
    BAD(kappa, NAN, "kappa");
    BAD(kappa, INFINITY, "kappa");
    BAD(rho_m, -0.1, "rho_m");
    BAD(rho_m, NAN, "rho_m");
    BAD(rho_m, INFINITY, "rho_m");
    BAD(n_sub, 0, "n_sub");
    BAD(n_sub, -2, "n_sub");
    BAD(motor_eps, 0.0, "motor_eps");
    BAD(motor_eps, NAN, "motor_eps");
    BAD(motor_eps, INFINITY, "motor_eps");
    BAD(motor, (motor_model)7, "motor");
#undef BAD
    /* The limits themselves are allowed. */
    q = p;
    q.W = 8;
    q.Q = 0.0;
    q.f0 = 1.0;
    q.kappa = 0.0;
    q.n_sub = 1;
    assert_int_equal(net_params_check(&q, err, sizeof err), 0);
}

static void test_determinism(void **state)
{
    (void)state;
    net_params p = params(16, 0.25, 2, 42);
    p.rho_m = 0.061;
    p.f0 = 0.01;
    p.motor = MOTOR_RESTLENGTH;
    net *a = build(&p), *b = build(&p);
    assert_int_equal(a->n_nodes, b->n_nodes);
    assert_int_equal(a->n_bonds, b->n_bonds);
    assert_int_equal(a->n_tri, b->n_tri);
    assert_int_equal(a->n_motors, b->n_motors);
    assert_int_equal(a->n_filaments, b->n_filaments);
    assert_int_equal(a->n_crosslinks, b->n_crosslinks);
    size_t N = a->n_nodes, B = a->n_bonds, T = a->n_tri, M = a->n_motors;
    assert_memory_equal(a->pos0, b->pos0, 2 * N * sizeof(double));
    assert_memory_equal(a->noise, b->noise, 2 * N * sizeof(double));
    assert_memory_equal(a->is_crosslink, b->is_crosslink, N);
    assert_memory_equal(a->node_fil, b->node_fil, N * sizeof(int));
    assert_memory_equal(a->bond_a, b->bond_a, B * sizeof(int));
    assert_memory_equal(a->bond_c, b->bond_c, B * sizeof(int));
    assert_memory_equal(a->bond_nx, b->bond_nx, B * sizeof(int));
    assert_memory_equal(a->bond_ny, b->bond_ny, B * sizeof(int));
    assert_memory_equal(a->bond_rest, b->bond_rest, B * sizeof(double));
    assert_memory_equal(a->bond_fil, b->bond_fil, B * sizeof(int));
    assert_memory_equal(a->tri_b1, b->tri_b1, T * sizeof(int));
    assert_memory_equal(a->tri_b2, b->tri_b2, T * sizeof(int));
    assert_memory_equal(a->motor_i, b->motor_i, M * sizeof(int));
    assert_memory_equal(a->motor_j, b->motor_j, M * sizeof(int));
    assert_memory_equal(a->motor_nx, b->motor_nx, M * sizeof(int));
    assert_memory_equal(a->motor_ny, b->motor_ny, M * sizeof(int));
    assert_memory_equal(a->motor_strand, b->motor_strand, M * sizeof(int));
    /* A different seed gives a different network. */
    p.seed = 43;
    net *c = build(&p);
    assert_true(c->n_bonds != a->n_bonds || memcmp(c->bond_a, a->bond_a, B * sizeof(int)) != 0);
    net_free(a);
    net_free(b);
    net_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_intact_lattice),
        cmocka_unit_test(test_diluted_small),
        cmocka_unit_test(test_empty),
        cmocka_unit_test(test_statistics),
        cmocka_unit_test(test_motors),
        cmocka_unit_test(test_stream_replay),
        cmocka_unit_test(test_strands_hand_built),
        cmocka_unit_test(test_strand_counts),
        cmocka_unit_test(test_folded_shear),
        cmocka_unit_test(test_initial_state_and_noise),
        cmocka_unit_test(test_bad_params),
        cmocka_unit_test(test_determinism),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
