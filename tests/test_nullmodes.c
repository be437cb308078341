/* test_nullmodes.c - the minimum-norm linear response (measure_linear, nullspace.c) where H
 * has zero modes beyond the two translations: against a dense pseudo-inverse (GSL's SVD of
 * the full H, singular values below 1e-11 of the largest diagonal cut) on small networks with
 * mechanisms, where the pinned Cholesky solution that measure_linear used to return is far
 * off; no mode found on a rigid network; the W = 64 realization where the bug was found; G /
 * kappa constant over kappa where the command resolves it; kappa = 0; hundreds of mechanisms. */
#include "testutil.h"

#include <gsl/gsl_linalg.h>
#include <string.h>

#include "chol.h"
#include "energy.h"
#include "measure.h"
#include "nullspace.h"
#include "net.h"
#include "realize.h"

static int under_asan(void)
{
    const char *s = getenv("MOTORNET_ASAN");
    return s && *s && strcmp(s, "0") != 0;
}

static realize_params params(int W, double Q, uint64_t seed)
{
    realize_params p;
    realize_params_default(&p);
    p.net.W = W;
    p.net.Q = Q;
    p.net.seed = seed;
    strcpy(p.method, "trust");
    p.ftol = 1e-8;
    p.measure = 0;
    p.fd_dgamma = 0;
    return p;
}

/* The relaxed state of p (*pos, malloc'd) and its network. */
static net *relaxed(const realize_params *p, double **pos)
{
    realize_result r;
    char err[256];
    assert_int_equal(realize_run(p, &r, err, sizeof err), 0);
    assert_true(r.converged);
    net *n = net_build(&p->net, err, sizeof err);
    assert_non_null(n);
    *pos = malloc(sizeof(double) * 2 * n->n_nodes);
    memcpy(*pos, r.pos, sizeof(double) * 2 * n->n_nodes);
    realize_result_free(&r);
    return n;
}

/* The dense reference: v = H^+ (-E_ug) from the SVD of the full H with singular values below
 * cut * max diag H dropped, K = (E_gg + E_ug . v) / A. Returns how many were dropped; *gap
 * receives the ratio between the smallest kept and the largest dropped one. */
static int dense_min_norm(const net *n, const double *pos, double cut, double *v, double *K,
                          double *gap)
{
    energy_hessian *h = energy_hessian_alloc(n);
    energy_hessian_eval(n, pos, 0, h);
    const int m = h->n;
    gsl_matrix *U = gsl_matrix_calloc(m, m), *V = gsl_matrix_alloc(m, m);
    gsl_vector *S = gsl_vector_alloc(m), *work = gsl_vector_alloc(m);
    double dmax = 0;
    for (int r = 0; r < m; r++)
        for (int q = h->row_ptr[r]; q < h->row_ptr[r + 1]; q++) {
            gsl_matrix_set(U, r, h->col[q], h->val[q]);
            if (h->col[q] == r)
                dmax = fmax(dmax, fabs(h->val[q]));
        }
    assert_int_equal(gsl_linalg_SV_decomp(U, V, S, work), 0);
    int dropped = 0;
    double kept_min = INFINITY, dropped_max = 0;
    memset(v, 0, sizeof(double) * m);
    for (int k = 0; k < m; k++) {
        double s = gsl_vector_get(S, k);
        if (s < cut * dmax) {
            dropped++;
            dropped_max = fmax(dropped_max, s);
            continue;
        }
        kept_min = fmin(kept_min, s);
        double ub = 0;
        for (int i = 0; i < m; i++)
            ub -= gsl_matrix_get(U, i, k) * h->e_ug[i];
        for (int i = 0; i < m; i++)
            v[i] += gsl_matrix_get(V, i, k) * ub / s;
    }
    double eu = 0;
    for (int i = 0; i < m; i++)
        eu += h->e_ug[i] * v[i];
    *K = (h->e_gg + eu) / net_area(n);
    *gap = kept_min / dropped_max;
    print_message("dense H (%d dof): %d singular values below %.0e max diag H (largest %.2e, "
                  "smallest kept %.2e, relative to max diag %.2f)\n",
                  m, dropped, cut, dropped_max / dmax, kept_min / dmax, dmax);
    gsl_vector_free(work);
    gsl_vector_free(S);
    gsl_matrix_free(V);
    gsl_matrix_free(U);
    energy_hessian_free(h);
    return dropped;
}

/* What measure_linear returned before the null space was treated: the Cholesky solution with
 * one crosslink pinned (shift as little as the factorization needs), minus its mean. */
static void pinned_solution(const net *n, const double *pos, double *v)
{
    energy_hessian *h = energy_hessian_alloc(n);
    energy_hessian_eval(n, pos, 0, h);
    int p0 = 0;
    while (!n->is_crosslink[p0])
        p0++;
    int pin[2] = {2 * p0, 2 * p0 + 1};
    chol *c = chol_alloc(h->n, h->row_ptr, h->col, pin, 2);
    double shift = 0;
    while (chol_factor(c, h->val, shift) == 1)
        shift = shift > 0 ? 10 * shift : 1e-13;
    double *b = malloc(sizeof(double) * h->n);
    for (int i = 0; i < h->n; i++)
        b[i] = -h->e_ug[i];
    chol_solve(c, b, v);
    double mx = 0, my = 0;
    for (int i = 0; i < n->n_nodes; i++) {
        mx += v[2 * i] / n->n_nodes;
        my += v[2 * i + 1] / n->n_nodes;
    }
    for (int i = 0; i < n->n_nodes; i++) {
        v[2 * i] -= mx;
        v[2 * i + 1] -= my;
    }
    free(b);
    chol_free(c);
    energy_hessian_free(h);
}

static double rel_dist(int m, const double *a, const double *b)
{
    double d = 0, s = 0;
    for (int i = 0; i < m; i++) {
        d += (a[i] - b[i]) * (a[i] - b[i]);
        s += b[i] * b[i];
    }
    return sqrt(d / s);
}

/* W = 8 networks whose pinned solution carries mechanisms (seed 10: one mode, the pinned
 * solution's Gamma 133826; seed 66: five, with the shifted factor and the deflated CG): du,
 * K and Gamma equal the dense pseudo-inverse's to 1e-8 (measured: 2.7e-10 and 4.5e-10 in
 * du, K to 2e-10), while the pinned solution's Gamma is off by more than half its value. */
static void check_against_dense(uint64_t seed, int modes)
{
    realize_params p = params(8, 0.25, seed);
    double *pos;
    net *n = relaxed(&p, &pos);
    const int m = 2 * n->n_nodes;
    double *du = malloc(sizeof(double) * m), *ref = malloc(sizeof(double) * m);
    double *old = malloc(sizeof(double) * m), K_ref, gap;
    measure_linear_info li;
    char err[256];
    assert_int_equal(measure_linear(n, pos, 0, &li, du, err, sizeof err), 0);
    int dropped = dense_min_norm(n, pos, 1e-11, ref, &K_ref, &gap);
    pinned_solution(n, pos, old);
    double G = measure_nonaffinity(n, pos, du, NULL),
           G_ref = measure_nonaffinity(n, pos, ref, NULL);
    double G_old = measure_nonaffinity(n, pos, old, NULL);
    print_message("W=8 seed %llu: %d null modes; |du - du_ref|/|du_ref| %.1e, K %.12e (ref "
                  "%.12e), Gamma %.10g (ref %.10g, pinned solution %.6g); shift %.1e, %d refinement steps, "
                  "residual %.1e\n",
                  (unsigned long long)seed, li.null_modes, rel_dist(m, du, ref), li.K, K_ref, G,
                  G_ref, G_old, li.shift, li.refinements, li.residual);
    assert_true(gap > 1e3); /* the cut sits in a gap of the spectrum: the reference is sharp */
    assert_int_equal(dropped, 2 + modes);
    assert_int_equal(li.null_modes, modes);
    assert_true(rel_dist(m, du, ref) < 1e-8);
    assert_rel(li.K, K_ref, 1e-8);
    assert_rel(G, G_ref, 1e-8);
    assert_true(fabs(G_old - G_ref) > 0.5 * G_ref);
    free(old);
    free(ref);
    free(du);
    free(pos);
    net_free(n);
}

static void test_one_mechanism(void **state)
{
    (void)state;
    check_against_dense(10, 1);
}

static void test_five_mechanisms(void **state)
{
    (void)state;
    check_against_dense(66, 5);
}

/* The undiluted lattice is rigid: no mode beyond the translations, and the dense reference
 * drops exactly those two. */
static void test_rigid_none(void **state)
{
    (void)state;
    realize_params p = params(8, 0.0, 3);
    double *pos;
    net *n = relaxed(&p, &pos);
    double *du = malloc(sizeof(double) * 2 * n->n_nodes),
           *ref = malloc(sizeof(double) * 2 * n->n_nodes);
    double K_ref, gap;
    measure_linear_info li;
    char err[256];
    assert_int_equal(measure_linear(n, pos, 0, &li, du, err, sizeof err), 0);
    assert_int_equal(li.null_modes, 0);
    assert_int_equal(dense_min_norm(n, pos, 1e-11, ref, &K_ref, &gap), 2);
    assert_rel(li.K, K_ref, 1e-10);
    free(ref);
    free(du);
    free(pos);
    net_free(n);
}

/* The realization where the bug was found (W = 64, the paper's size; Gamma was 214548, the
 * other seven of its campaign point 31-60 once treated): Gamma within the normal range, G
 * within 1 % of the finite difference G_fd (G moved +0.21 % from 9.7517e-4: two mechanisms
 * couple to the shear, z . E_ug ~ 1e-7 at stiffness ~2e-12, and the finite difference at
 * dgamma 1e-4 moves them by more than their linear range). */
static void test_paper_size_seed(void **state)
{
    (void)state;
    realize_params p = params(64, 0.25, 8491439254375995328u);
    p.measure = MEASURE_LINEAR | MEASURE_NONAFFINE;
    p.fd_dgamma = under_asan() ? 0 : 1e-4; /* three W = 64 relaxations are slow under ASan */
    realize_result r;
    char err[256];
    assert_int_equal(realize_run(&p, &r, err, sizeof err), 0);
    print_message("W=64 seed %llu: G %.8e, G_fd %.8e, Gamma %.4g\n", (unsigned long long)p.net.seed,
                  r.G, r.G_fd, r.Gamma);
    assert_true(r.Gamma > 20 && r.Gamma < 200);
    if (p.fd_dgamma > 0)
        assert_rel(r.G, r.G_fd, 1e-2);
    realize_result_free(&r);
}

/* G of the passive W = 16 network `seed` at kappa by the default command, at the ftol that a
 * refusal names ("needs ftol <= X"). Returns 0 with *G, or 1 when the command refuses kappa
 * (below the resolvable range: the message must say which kappa it resolves). */
static int kappa_G(uint64_t seed, double kappa, double *G, double *G_aff, int *stop)
{
    realize_params p;
    realize_params_default(&p);
    p.net.W = 16;
    p.net.Q = 0.25;
    p.net.kappa = kappa;
    p.net.seed = seed;
    p.fd_dgamma = 0;
    char err[256];
    if (realize_params_check(&p, err, sizeof err) != 0) {
        const char *f = strstr(err, "needs ftol <= ");
        if (!f) {
            print_message("refused: %s\n", err);
            assert_non_null(strstr(err, "kappa >= "));
            return 1;
        }
        p.ftol = strtod(f + strlen("needs ftol <= "), NULL);
        assert_int_equal(realize_params_check(&p, err, sizeof err), 0);
    }
    realize_result r;
    assert_int_equal(realize_run(&p, &r, err, sizeof err), 0);
    *G = r.G;
    *G_aff = r.G_aff;
    *stop = r.stop;
    print_message("seed %llu kappa %g ftol %g: %s, G %.6e, G / G_aff %.1e\n",
                  (unsigned long long)seed, kappa, p.ftol, r.stop_reason, r.G, r.G / r.G_aff);
    realize_result_free(&r);
    return 0;
}

/* In the bending regime G ~ kappa exactly, so G / kappa of one network is a constant: within
 * 1 % of its kappa = 1e-5 value over kappa = 1e-12 ... 1e-4, two seeds, or the command refuses
 * and names the kappa it resolves (every kappa >= 1e-8 is resolved at W = 16). A threshold
 * fixed in units of H's diagonal projects the soft bending modes out below kappa ~ 1e-8 and
 * makes G 5-25x too large. (At kappa = 1e-3 G / kappa is 0.9 % and 1.2 % below: the
 * stretching share, the start of the crossover, measured.) */
static void test_kappa_sweep(void **state)
{
    (void)state;
    const double kappas[] = {1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4};
    for (uint64_t seed = 1; seed <= 2; seed++) {
        double ref, G, G_aff;
        int stop;
        assert_int_equal(kappa_G(seed, 1e-5, &ref, &G_aff, &stop), 0);
        ref /= 1e-5;
        for (size_t k = 0; k < sizeof kappas / sizeof kappas[0]; k++) {
            const double kappa = kappas[k];
            if (kappa_G(seed, kappa, &G, &G_aff, &stop) != 0) {
                assert_true(kappa < MEASURE_KAPPA_MIN);
                continue;
            }
            assert_int_equal(stop, RELAX_CONVERGED);
            assert_rel(G / kappa, ref, 1e-2);
        }
    }
}

/* kappa = 0: a central-force network below the isostatic point is floppy, G = 0. The default
 * ftol is refused with the setting that resolves it; there G is within 1e-9 of G_aff of
 * zero, and the unstressed floppy minimum is no saddle. */
static void test_kappa_zero(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 2; seed++) {
        double G, G_aff;
        int stop;
        assert_int_equal(kappa_G(seed, 0, &G, &G_aff, &stop), 0);
        assert_true(fabs(G) <= 1e-9 * G_aff);
        assert_int_equal(stop, RELAX_CONVERGED);
    }
}

/* Hundreds of independent mechanisms (kappa = 0 at W = 12 and 24: every floppy mode of the
 * central-force network is one, 352 and 1474 of them): the work beyond the factorizations is
 * a bounded number of solves, the same bound at both sizes however many modes (the block
 * search it replaces needed about one solve per mode, and a Gram-Schmidt over all of them),
 * and the response is still the dense pseudo-inverse's at W = 12. */
static void test_many_mechanisms(void **state)
{
    (void)state;
    const long bound = 2 * NULLSPACE_MAX_KRYLOV + MEASURE_REFINE_MAX + 1;
    for (int W = 12; W <= 24; W += 12) {
        realize_params p = params(W, 0.25, 1);
        p.net.kappa = 0;
        p.ftol = MEASURE_FTOL_FLOPPY;
        double *pos;
        net *n = relaxed(&p, &pos);
        const int m = 2 * n->n_nodes;
        double *du = malloc(sizeof(double) * m);
        measure_linear_info li;
        char err[256];
        assert_int_equal(measure_linear(n, pos, 0, &li, du, err, sizeof err), 0);
        print_message("W=%d kappa 0: %d null modes, %d reached by the shear, %ld solves, K %.3e\n",
                      W, li.null_modes, li.coupled_modes, li.solves, li.K);
        assert_true(li.null_modes > 250 * (W / 12));
        assert_true(li.solves <= bound);
        if (W == 12) {
            double *ref = malloc(sizeof(double) * m), K_ref, gap;
            int dropped = dense_min_norm(n, pos, MEASURE_NULL_TOL0, ref, &K_ref, &gap);
            assert_int_equal(dropped, 2 + li.null_modes);
            assert_true(rel_dist(m, du, ref) < 1e-8);
            assert_true(fabs(li.K) < 1e-9 && fabs(K_ref) < 1e-9);
            free(ref);
        }
        free(du);
        free(pos);
        net_free(n);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_mechanism),
        cmocka_unit_test(test_five_mechanisms),
        cmocka_unit_test(test_rigid_none),
        cmocka_unit_test(test_paper_size_seed),
        cmocka_unit_test(test_kappa_sweep),
        cmocka_unit_test(test_kappa_zero),
        cmocka_unit_test(test_many_mechanisms),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
