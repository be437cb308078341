/* test_energy.c - energy, gradient, stress and Hessian against finite differences, exact
 * affine results, invariances and the discrete buckling threshold of one segment. */
#include "testutil.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_rng.h>
#include <string.h>

#include "chain.h"
#include "energy.h"
#include "net.h"

/* The motor span of the networks build() makes; the tests that take derivatives run once per
 * span (strand motors join crosslinks m >= 1 segments apart). */
static motor_span g_span = MOTOR_SPAN_SEGMENT;

static net *build(int W, double Q, double kappa, double rho_m, double f0, motor_model motor,
                  int n_sub, uint64_t seed)
{
    net_params p;
    net_params_default(&p);
    p.W = W;
    p.Q = Q;
    p.kappa = kappa;
    p.rho_m = rho_m;
    p.f0 = f0;
    p.motor = motor;
    p.n_sub = n_sub;
    p.seed = seed;
    p.span = g_span;
    char err[256];
    net *n = net_build(&p, err, sizeof err);
    if (!n)
        print_error("net_build: %s\n", err);
    assert_non_null(n);
    /* A strand network worth testing has motors across more than one segment. */
    if (g_span == MOTOR_SPAN_STRAND && n->n_motors > 0)
        assert_true(net_motor_length_mean(n) > 1.2);
    return n;
}

static double energy_at(const net *n, const double *pos, double gamma, double *grad)
{
    energy_parts e;
    assert_int_equal(energy_eval(n, pos, gamma, &e, grad), 0);
    return e.total;
}

static double *state(const net *n, double gamma, double amp)
{
    double *pos = malloc(sizeof(double) * 2 * n->n_nodes);
    net_initial_state(n, gamma, amp, pos);
    return pos;
}

/* Richardson-extrapolated central difference of f at step h: error O(h^4). */
#define RICHARDSON(f, h) ((4.0 * ((f)((h) / 2)) - (f)(h)) / 3.0)

/* ---- gradient and stress against finite differences -------------------------------- */

static void check_gradient(net *n, double gamma, double amp)
{
    double *pos = state(n, gamma, amp), *g = malloc(sizeof(double) * 2 * n->n_nodes);
    energy_at(n, pos, gamma, g);
    double gmax = 0;
    for (int i = 0; i < 2 * n->n_nodes; i++)
        gmax = fmax(gmax, fabs(g[i]));
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    for (int k = 0; k < 200; k++) {
        int i = (int)gsl_rng_uniform_int(r, 2 * n->n_nodes);
        double x0 = pos[i], h = 1e-5;
        pos[i] = x0 + h;
        double ep = energy_at(n, pos, gamma, NULL);
        pos[i] = x0 - h;
        double em = energy_at(n, pos, gamma, NULL);
        pos[i] = x0;
        assert_rel_floor((ep - em) / (2 * h), g[i], 1e-6, gmax, "dE/du_i");
    }
    gsl_rng_free(r);
    free(pos);
    free(g);
}

static void test_gradient_fd(void **st)
{
    (void)st;
    const motor_model models[2] = {MOTOR_DIPOLE, MOTOR_RESTLENGTH};
    for (int m = 0; m < 2; m++) {
        net *n = build(16, 0.25, 1e-2, 0.061, 0.01, models[m], 2, 5);
        assert_true(n->n_motors > 0);
        check_gradient(n, 0.03, 0.05);
        net_free(n);
    }
    net *n = build(12, 0.2, 1e-3, 0.1, 0.5, MOTOR_DIPOLE, 3, 9);
    check_gradient(n, -0.07, 0.1);
    net_free(n);
}

/* sigma = (1/A) dE/dgamma when every node moves affinely with gamma. */
static const net *g_net;
static const double *g_pos;
static double g_gamma;
static double affine_energy(double dg)
{
    int N = g_net->n_nodes;
    double *p = malloc(sizeof(double) * 2 * N);
    for (int i = 0; i < N; i++) {
        p[2 * i] = g_pos[2 * i] + dg * g_pos[2 * i + 1];
        p[2 * i + 1] = g_pos[2 * i + 1];
    }
    double e = energy_at(g_net, p, g_gamma + dg, NULL);
    free(p);
    return e;
}
static double affine_slope(double h)
{
    return (affine_energy(h) - affine_energy(-h)) / (2 * h);
}

static void test_sigma_is_affine_derivative(void **st)
{
    (void)st;
    const motor_model models[2] = {MOTOR_DIPOLE, MOTOR_RESTLENGTH};
    for (int m = 0; m < 2; m++) {
        net *n = build(16, 0.25, 1e-3, 0.061, 0.02, models[m], 2, 11);
        double *pos = state(n, 0.04, 0.05);
        energy_parts e;
        energy_eval(n, pos, 0.04, &e, NULL);
        g_net = n;
        g_pos = pos;
        g_gamma = 0.04;
        assert_rel(RICHARDSON(affine_slope, 1e-3) / net_area(n), e.sigma, 1e-8);
        free(pos);
        net_free(n);
    }
}

/* ---- Hessian ------------------------------------------------------------------------- */

static void test_hessian_fd(void **st)
{
    (void)st;
    const motor_model models[2] = {MOTOR_DIPOLE, MOTOR_RESTLENGTH};
    for (int m = 0; m < 2; m++) {
        net *n = build(12, 0.25, 1e-2, 0.1, 0.05, models[m], 2, 21);
        const int N2 = 2 * n->n_nodes;
        const double gamma = 0.05;
        double *pos = state(n, gamma, 0.05);
        energy_hessian *h = energy_hessian_alloc(n);
        assert_non_null(h);
        energy_hessian_eval(n, pos, gamma, h);

        /* symmetry of the assembled matrix */
        for (int r = 0; r < h->n; r++)
            for (int q = h->row_ptr[r]; q < h->row_ptr[r + 1]; q++) {
                int c = h->col[q], k = h->row_ptr[c];
                while (h->col[k] != r)
                    k++;
                assert_rel_floor(h->val[k], h->val[q], 1e-12, 1e-10, "H symmetric");
            }

        /* H v against the central difference of the gradient along a random v */
        double *v = malloc(sizeof(double) * N2), *hv = malloc(sizeof(double) * N2);
        double *gp = malloc(sizeof(double) * N2), *gm = malloc(sizeof(double) * N2);
        double *x = malloc(sizeof(double) * N2);
        gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
        for (int i = 0; i < N2; i++)
            v[i] = gsl_rng_uniform(r) - 0.5;
        energy_hessian_mul(h, v, hv);
        const double eps = 1e-5;
        for (int i = 0; i < N2; i++)
            x[i] = pos[i] + eps * v[i];
        energy_at(n, x, gamma, gp);
        for (int i = 0; i < N2; i++)
            x[i] = pos[i] - eps * v[i];
        energy_at(n, x, gamma, gm);
        double hmax = 0;
        for (int i = 0; i < N2; i++)
            hmax = fmax(hmax, fabs(hv[i]));
        for (int i = 0; i < N2; i++)
            assert_rel_floor((gp[i] - gm[i]) / (2 * eps), hv[i], 1e-6, hmax, "H v");

        /* E_ug: d(grad)/dgamma at fixed nodes */
        energy_at(n, pos, gamma + eps, gp);
        energy_at(n, pos, gamma - eps, gm);
        double umax = 0;
        for (int i = 0; i < N2; i++)
            umax = fmax(umax, fabs(h->e_ug[i]));
        assert_true(umax > 0);
        for (int i = 0; i < N2; i++)
            assert_rel_floor((gp[i] - gm[i]) / (2 * eps), h->e_ug[i], 1e-6, umax, "E_ug");

        /* E_gg: second difference of E in gamma at fixed nodes (Richardson) */
        double e0 = energy_at(n, pos, gamma, NULL);
        double hs[2] = {2e-3, 1e-3}, d2[2];
        for (int k = 0; k < 2; k++)
            d2[k] = (energy_at(n, pos, gamma + hs[k], NULL) - 2 * e0 +
                     energy_at(n, pos, gamma - hs[k], NULL)) /
                    (hs[k] * hs[k]);
        assert_rel((4 * d2[1] - d2[0]) / 3, h->e_gg, 1e-6);

        gsl_rng_free(r);
        free(v), free(hv), free(gp), free(gm), free(x), free(pos);
        energy_hessian_free(h);
        net_free(n);
    }
}

/* The same checks with strand motors (dipole: one term between crosslinks m segments apart;
 * restlength: every bond of the strand shortened). */
static void test_strand_gradient_fd(void **st)
{
    g_span = MOTOR_SPAN_STRAND;
    test_gradient_fd(st);
    g_span = MOTOR_SPAN_SEGMENT;
}
static void test_strand_sigma_is_affine_derivative(void **st)
{
    g_span = MOTOR_SPAN_STRAND;
    test_sigma_is_affine_derivative(st);
    g_span = MOTOR_SPAN_SEGMENT;
}
static void test_strand_hessian_fd(void **st)
{
    g_span = MOTOR_SPAN_STRAND;
    test_hessian_fd(st);
    g_span = MOTOR_SPAN_SEGMENT;
}

/* ---- exact affine state at Q = 0 ------------------------------------------------------ */

static double affine_energy_density(double Q, double gamma)
{
    const double th[3] = {0, M_PI / 3, 2 * M_PI / 3};
    double s = 0;
    for (int k = 0; k < 3; k++) {
        double sn = sin(th[k]), cs = cos(th[k]);
        double lam = sqrt(1 + 2 * gamma * sn * cs + gamma * gamma * sn * sn);
        s += (lam - 1) * (lam - 1);
    }
    return 0.5 * (2 / sqrt(3.0)) * (1 - Q) * s;
}

static void test_affine_equilibrium_q0(void **st)
{
    (void)st;
    net *n = build(16, 0.0, 1e-3, 0, 0, MOTOR_DIPOLE, 2, 1);
    const double gamma = 0.05;
    double *pos = state(n, gamma, 0.0), *g = malloc(sizeof(double) * 2 * n->n_nodes);
    energy_parts e;
    energy_eval(n, pos, gamma, &e, g);
    assert_abs_le(energy_max_force(n->n_nodes, g), 1e-12);
    assert_rel(e.total / net_area(n), affine_energy_density(0, gamma), 1e-10);
    assert_abs_le(e.bend, 1e-12);
    free(pos);
    free(g);
    net_free(n);
}

/* ---- invariances -------------------------------------------------------------------- */

static void test_translation_and_wrap_invariance(void **st)
{
    (void)st;
    net *n = build(16, 0.25, 1e-3, 0.061, 0.02, MOTOR_DIPOLE, 2, 3);
    const double gamma = 0.08;
    double *pos = state(n, gamma, 0.05);
    double e0 = energy_at(n, pos, gamma, NULL);
    for (int i = 0; i < n->n_nodes; i++) {
        pos[2 * i] += 0.37;
        pos[2 * i + 1] -= 1.91;
    }
    assert_rel(energy_at(n, pos, gamma, NULL), e0, 1e-12);

    /* Wrap every third node by a box vector: x by -Lx, or by -(gamma Ly, Ly) in y, and
     * adjust the image shifts of every bond and motor that touches it. */
    for (int p = 0; p < n->n_nodes; p += 3) {
        int wx = (p % 2) ? 1 : 0, wy = (p % 2) ? 0 : 1;
        pos[2 * p] -= wx * n->Lx + wy * gamma * n->Ly;
        pos[2 * p + 1] -= wy * n->Ly;
        for (int b = 0; b < n->n_bonds; b++) {
            if (n->bond_a[b] == p)
                n->bond_nx[b] -= wx, n->bond_ny[b] -= wy;
            if (n->bond_c[b] == p)
                n->bond_nx[b] += wx, n->bond_ny[b] += wy;
        }
        for (int m = 0; m < n->n_motors; m++) {
            if (n->motor_i[m] == p)
                n->motor_nx[m] -= wx, n->motor_ny[m] -= wy;
            if (n->motor_j[m] == p)
                n->motor_nx[m] += wx, n->motor_ny[m] += wy;
        }
    }
    assert_rel(energy_at(n, pos, gamma, NULL), e0, 1e-12);
    free(pos);
    net_free(n);
}

/* ---- hand-built chains: motor term and buckling ------------------------------------- */

/* A straight chain of n_sub bonds along x from (0,0), ends at nodes 0 and n_sub, with its
 * bending triples, in a box far larger than the chain, without its motor (chain.h). */
static net *chain(int n_sub, double kappa, double length)
{
    net *n = chain_straight(n_sub, length / n_sub, 0, 0);
    n->W = 0;
    n->n_sub = n_sub;
    n->kappa = kappa;
    n->s = 1.0 / n_sub;
    for (int b = 0; b < n_sub; b++)
        n->bond_rest[b] = n->s;
    n->n_motors = 0;
    return n;
}

static void test_dipole_motor_term(void **st)
{
    (void)st;
    net *n = chain(2, 0.0, 1.0);
    n->n_motors = 1;
    n->f0 = 0.3;
    double pos[6] = {0, 0, 0.4, 0.1, 0.8, -0.2}, g[6];
    energy_parts e;
    energy_eval(n, pos, 0.0, &e, g);
    double r2 = 0.8 * 0.8 + 0.2 * 0.2;
    assert_rel(e.motor, 0.3 * sqrt(r2 + 1e-8), 1e-14);
    /* Folded: both ends at the same point. The motor force is f0 r/rho -> 0, finite. */
    double folded[6] = {0, 0, 0.5, 0, 1e-12, 0};
    energy_eval(n, folded, 0.0, &e, g);
    for (int i = 0; i < 6; i++)
        assert_true(isfinite(g[i]));
    assert_rel(e.motor, 0.3 * sqrt(1e-24 + 1e-8), 1e-12);
    /* Node 2 feels the motor, f0 r/rho = 0.3 * 1e-12/1e-4, plus its bond's compression
     * (mu/s) * 1e-12; node 0 the opposite motor force. */
    assert_rel(g[4], 0.3 * 1e-12 / sqrt(1e-24 + 1e-8) + 2e-12, 1e-6);
    assert_rel(g[0], -0.3 * 1e-12 / sqrt(1e-24 + 1e-8), 1e-6);
    net_free(n);
}

/* Lowest eigenvalue of the Hessian restricted to the interior nodes (ends held). */
static double lowest_interior_eigenvalue(net *n, const double *pos)
{
    energy_hessian *h = energy_hessian_alloc(n);
    energy_hessian_eval(n, pos, 0.0, h);
    int lo = 2, m = 2 * (n->n_nodes - 2);
    gsl_matrix *A = gsl_matrix_calloc(m, m);
    for (int r = lo; r < lo + m; r++)
        for (int q = h->row_ptr[r]; q < h->row_ptr[r + 1]; q++)
            if (h->col[q] >= lo && h->col[q] < lo + m)
                gsl_matrix_set(A, r - lo, h->col[q] - lo, h->val[q]);
    gsl_vector *ev = gsl_vector_alloc(m);
    gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc(m);
    gsl_eigen_symm(A, ev, w);
    double lmin = gsl_vector_min(ev);
    gsl_eigen_symm_free(w);
    gsl_vector_free(ev);
    gsl_matrix_free(A);
    energy_hessian_free(h);
    return lmin;
}

/* Straight chain compressed so that every bond carries force F: |d| = s (1 - F/mu). */
static double buckling_eigenvalue(int n_sub, double kappa, double F)
{
    net *n = chain(n_sub, kappa, 1.0 * (1 - F));
    double lmin = lowest_interior_eigenvalue(n, n->pos0);
    net_free(n);
    return lmin;
}

static void test_segment_buckling_threshold(void **st)
{
    (void)st;
    const double kappa = 1e-3;
    const int subs[2] = {2, 4};
    for (int k = 0; k < 2; k++) {
        int ns = subs[k];
        double sn = sin(M_PI / (2 * ns));
        double Fb = 4 * kappa * ns * ns * sn * sn; /* docs/MODEL.md, l0 = 1 */
        /* The axial compression shifts the threshold by a factor ~ (1 - F) ~ 1 %. */
        assert_true(buckling_eigenvalue(ns, kappa, 0.97 * Fb) > 0);
        assert_true(buckling_eigenvalue(ns, kappa, 1.03 * Fb) < 0);
    }
    /* n_sub = 2, exactly: the transverse stiffness of the mid-node vanishes where
     * F (1 - F) = 8 kappa. */
    double Fx = (1 - sqrt(1 - 32 * kappa)) / 2;
    assert_true(buckling_eigenvalue(2, kappa, Fx * (1 - 1e-6)) > 0);
    assert_true(buckling_eigenvalue(2, kappa, Fx * (1 + 1e-6)) < 0);
}

/* A strand of m segments (m n_sub bonds, crosslinks only at its ends, found by
 * net_strands_find) with a dipole motor f0 = F between its ends, straight and compressed so
 * that every bond carries F: the Hessian eigenvalue fourth nearest zero (the three nearest are
 * the rigid-body modes of the free, hinged strand). */
static double strand_fourth_eigenvalue(int m, int n_sub, double kappa, double F)
{
    const int nb = m * n_sub;
    net *n = chain_straight(nb, (1.0 / n_sub) * (1 - F), 10, 0);
    n->n_sub = n_sub;
    n->kappa = kappa;
    n->s = 1.0 / n_sub;
    n->f0 = F;
    for (int b = 0; b < nb; b++)
        n->bond_rest[b] = n->s;
    n->is_crosslink[0] = n->is_crosslink[nb] = 1;
    assert_int_equal(net_strands_find(n), 0);
    assert_int_equal(n->n_strands, 1);
    assert_int_equal(n->strand_len[0], m);
    net_motor_place(n, 0, 0);
    energy_hessian *h = energy_hessian_alloc(n);
    energy_hessian_eval(n, n->pos0, 0.0, h);
    gsl_matrix *A = gsl_matrix_calloc(h->n, h->n);
    for (int r = 0; r < h->n; r++)
        for (int q = h->row_ptr[r]; q < h->row_ptr[r + 1]; q++)
            gsl_matrix_set(A, r, h->col[q], h->val[q]);
    gsl_vector *ev = gsl_vector_alloc(h->n);
    gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc(h->n);
    gsl_eigen_symm(A, ev, w);
    /* The three rigid-body modes are the eigenvalues nearest zero; the buckling mode is the
     * next one in |lambda|, of either sign. */
    double *a = malloc(sizeof(double) * ev->size);
    for (size_t i = 0; i < ev->size; i++)
        a[i] = gsl_vector_get(ev, i);
    for (int k = 0; k < 4; k++) /* selection of the four smallest |lambda| */
        for (size_t i = k + 1; i < ev->size; i++)
            if (fabs(a[i]) < fabs(a[k])) {
                double t = a[i];
                a[i] = a[k];
                a[k] = t;
            }
    double lam = a[3];
    free(a);
    gsl_eigen_symm_free(w);
    gsl_vector_free(ev);
    gsl_matrix_free(A);
    energy_hessian_free(h);
    net_free(n);
    return lam;
}

/* A strand of m segments under a dipole buckles where F (1 - F) = 4 kappa n_sub^2
 * sin^2(pi / (2 m n_sub)), the discrete pinned chain of m n_sub bonds (-> pi^2 kappa / m^2
 * as n_sub grows; the (1 - F) is the compression of the bonds). Checked to 1e-6 either side. */
static void test_strand_buckling_threshold(void **st)
{
    (void)st;
    const double kappa = 1e-3;
    for (int ns = 2; ns <= 4; ns += 2)
        for (int m = 1; m <= 4; m++) {
            double sn = sin(M_PI / (2.0 * m * ns)), c = 4 * kappa * ns * ns * sn * sn;
            double Fx = (1 - sqrt(1 - 4 * c)) / 2;
            double lo = strand_fourth_eigenvalue(m, ns, kappa, Fx * (1 - 1e-6));
            double hi = strand_fourth_eigenvalue(m, ns, kappa, Fx * (1 + 1e-6));
            print_message("strand m = %d, n_sub = %d: f_b = %.6f kappa, eigenvalues %+.2e below, "
                          "%+.2e above\n",
                          m, ns, Fx / kappa, lo, hi);
            assert_true(lo > 0);
            assert_true(hi < 0);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gradient_fd),
        cmocka_unit_test(test_sigma_is_affine_derivative),
        cmocka_unit_test(test_hessian_fd),
        cmocka_unit_test(test_strand_gradient_fd),
        cmocka_unit_test(test_strand_sigma_is_affine_derivative),
        cmocka_unit_test(test_strand_hessian_fd),
        cmocka_unit_test(test_affine_equilibrium_q0),
        cmocka_unit_test(test_translation_and_wrap_invariance),
        cmocka_unit_test(test_dipole_motor_term),
        cmocka_unit_test(test_segment_buckling_threshold),
        cmocka_unit_test(test_strand_buckling_threshold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
