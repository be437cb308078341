/* test_net.c - network generation (net.c): exact counts of the intact lattice, structural
 * invariants of diluted networks rechecked from the bond list, an independent brute-force
 * re-derivation of dilution and pruning (the reference model of net_checks.h), statistics over
 * seeds, parameter errors, determinism. Motors, strands, the noise and the documented random
 * stream are in test_net_motors.c. */
#include "testutil.h"

#include "net.h"
#include "net_checks.h"

#include <string.h>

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
    /* docs/MODEL.md: "about 30 %". */
    assert_true(pruned > 0.2 && pruned < 0.4);
}

static void expect_rejected(net_params p, const char *name)
{
    char err[256] = "";
    assert_int_equal(net_params_check(&p, err, sizeof err), -1);
    size_t len = strlen(name);
    if (strncmp(err, name, len) != 0 || (err[len] != ':' && err[len] != ' ')) {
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
    assert_int_equal(p.span, MOTOR_SPAN_STRAND);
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
    BAD(rho_m, -0.1, "rho_M");
    BAD(rho_m, NAN, "rho_M");
    BAD(rho_m, INFINITY, "rho_M");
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
        cmocka_unit_test(test_intact_lattice), cmocka_unit_test(test_diluted_small),
        cmocka_unit_test(test_empty),          cmocka_unit_test(test_statistics),
        cmocka_unit_test(test_bad_params),     cmocka_unit_test(test_determinism),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
