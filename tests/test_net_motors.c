/* test_net_motors.c - motors and strands of network generation (net.c): motors on their own
 * segments (dipole and restlength, the same network and noise as without them), strands of
 * hand-built filaments and strand counts against the reference lattice of net_checks.h, the
 * documented random stream replayed up to the motor placement, folded fractions under shear,
 * the initial state and its noise. The lattice itself is tested in test_net.c. */
#include "testutil.h"

#include "net.h"
#include "net_checks.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <string.h>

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_motors),
        cmocka_unit_test(test_stream_replay),
        cmocka_unit_test(test_strands_hand_built),
        cmocka_unit_test(test_strand_counts),
        cmocka_unit_test(test_folded_shear),
        cmocka_unit_test(test_initial_state_and_noise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
