/* test_realize.c - the realization pipeline (realize.c) and the measurements (measure.c) on
 * problems with known answers: the affine Q = 0 network, linear response against finite
 * differences, the bending and stretching regimes, stress against energy differences,
 * relaxed states that are minima (dense Hessian spectra, also with folded dipoles), the
 * relaxers agreeing with each other, a time budget, a start state (realize_run_from). The
 * extremes of the parameter space are in test_realize_extreme.c. Every test prints what it
 * measured (cmocka's print_message) so that the numbers can be quoted. */
#include "testutil.h"

#include <gsl/gsl_eigen.h>
#include <string.h>

#include "energy.h"
#include "measure.h"
#include "net.h"
#include "objective.h"
#include "realize.h"
#include "realize_checks.h"
#include "relax.h"

#define G_AFF0 0.43301270189221932338 /* sqrt(3)/4: G_aff at Q = 0 */

static net *build(const net_params *p)
{
    char err[256] = "";
    net *n = net_build(p, err, sizeof err);
    if (!n)
        print_error("net_build failed: %s\n", err);
    assert_non_null(n);
    return n;
}

/* ---- a relaxer on a network, outside realize_run ------------------------------------------ */

static relax_report relax_state(const char *method, const net *n, double *pos, double gamma,
                                double ftol)
{
    objective o;
    relax_problem prob = objective_init(&o, n, gamma); /* the pipeline's own objective */
    relax_settings s = {ftol, relax_method_find(method)->default_max_iter, 0};
    relax_report rep;
    relax_run(method, &prob, &s, pos, &rep);
    objective_free(&o);
    return rep;
}

static double max_force_at(const net *n, const double *pos, double gamma)
{
    double *g = malloc(sizeof(double) * 2 * n->n_nodes);
    energy_parts e;
    energy_eval(n, pos, gamma, &e, g);
    double f = energy_max_force(n->n_nodes, g);
    free(g);
    return f;
}

/* The lowest eigenvalue of the dense Hessian outside the two translation zero modes, and
 * (in *top) the largest. The translations t_x, t_y are exact zero modes (H t = 0), so
 * H + c (t_x t_x' + t_y t_y') moves them to c, above the spectrum, and leaves the rest. */
static double lowest_eigenvalue(const net *n, const double *pos, double gamma, double *top)
{
    energy_hessian *h = energy_hessian_alloc(n);
    assert_non_null(h);
    energy_hessian_eval(n, pos, gamma, h);
    const int N = h->n;
    gsl_matrix *A = gsl_matrix_calloc(N, N);
    double c = 0; /* twice the Gershgorin bound: above the largest eigenvalue */
    for (int r = 0; r < N; r++) {
        double row = 0;
        for (int q = h->row_ptr[r]; q < h->row_ptr[r + 1]; q++) {
            gsl_matrix_set(A, r, h->col[q], h->val[q]);
            row += fabs(h->val[q]);
        }
        c = fmax(c, 2 * row);
    }
    for (int r = 0; r < N; r++)
        for (int q = r % 2; q < N; q += 2)
            *gsl_matrix_ptr(A, r, q) += 2.0 * c / N; /* c t t', t = (1, 0, 1, 0, ..)/sqrt(N/2) */
    gsl_vector *ev = gsl_vector_alloc(N);
    gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc(N);
    assert_int_equal(gsl_eigen_symm(A, ev, w), 0);
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < N; i++) {
        double e = gsl_vector_get(ev, i);
        lo = fmin(lo, e);
        if (fabs(e - c) > 1e-6 * c) /* skip the two moved translations */
            hi = fmax(hi, e);
    }
    gsl_eigen_symm_free(w);
    gsl_vector_free(ev);
    gsl_matrix_free(A);
    energy_hessian_free(h);
    *top = hi;
    return lo;
}

/* ---- Q = 0: the affine network ------------------------------------------------------------ */

/* Without dilution the affine state is an equilibrium at every strain: G = sqrt(3)/4. G_fd's
 * central difference has the truncation error dgamma^2 sigma'''/(6 G) of the affine curve
 * itself (2.8e-9 at the default 1e-4), so it is taken at dgamma = 1e-5 here (2.8e-11). */
static void test_q0_modulus(void **state)
{
    (void)state;
    const double kappas[] = {1e-3, 1.0};
    for (int k = 0; k < 2; k++) {
        realize_params p = params(8, 0.0, kappas[k], 1);
        p.fd_dgamma = 1e-5;
        realize_result r;
        run(&p, &r);
        assert_sane(&p, &r);
        print_message("Q=0 kappa=%g: G/G_aff-1 = %.2e (linear response), %.2e (G_fd), "
                      "%d iterations\n",
                      kappas[k], r.G / G_AFF0 - 1, r.G_fd / G_AFF0 - 1, r.iterations);
        assert_true(r.converged);
        assert_rel(r.G, G_AFF0, 1e-9);
        assert_rel(r.G_fd, G_AFF0, 1e-9);
        assert_rel(r.G_aff, G_AFF0, 1e-15);
        realize_result_free(&r);
    }
}

static realize_params q0_ramp(double kappa)
{
    realize_params p = params(8, 0.0, kappa, 1);
    p.measure = MEASURE_LINEAR | MEASURE_RAMP;
    p.ramp_min = 0.01;
    p.ramp_max = 0.1;
    p.ramp_steps = 10;
    p.ramp_log = 0;
    p.fd_dgamma = 0;
    return p;
}

/* kappa = 1: no segment buckles (the compressed 120-degree segments carry at most
 * mu * 0.043 at gamma = 0.1, well below 8 kappa), so the ramp stays affine. */
static void test_q0_ramp_affine(void **state)
{
    (void)state;
    realize_params p = q0_ramp(1.0);
    realize_result r;
    run(&p, &r);
    assert_sane(&p, &r);
    assert_true(r.converged);
    assert_int_equal(r.n_curve, 10);
    double worst_s = 0, worst_k = 0;
    for (int k = 0; k < r.n_curve; k++) {
        const curve_point *c = &r.curve[k];
        double e, s, K;
        measure_affine(0.0, c->gamma, &e, &s, &K);
        assert_rel(c->sigma, s, 1e-8);
        assert_rel(c->K, K, 1e-8);
        assert_rel(c->energy, e * r.area, 1e-8);
        worst_s = fmax(worst_s, fabs(c->sigma / s - 1));
        worst_k = fmax(worst_k, fabs(c->K / K - 1));
    }
    print_message("Q=0 kappa=1 ramp to 0.1: max rel dev sigma %.1e, K %.1e\n", worst_s, worst_k);
    realize_result_free(&r);
}

/* kappa = 1e-3: the compressed 120-degree segments pass their buckling load early on the
 * ramp. Every ramp step starts from an equilibrium plus an affine increment, so by symmetry
 * the straight affine state stays an equilibrium with zero force: a relaxer that stops there
 * is on a saddle. realize_run finds it (measure_is_minimum) and leaves it; K and sigma fall
 * clearly below the affine curve. */
static void test_q0_ramp_buckles(void **state)
{
    (void)state;
    realize_params p = q0_ramp(1e-3);
    realize_result r;
    run(&p, &r);
    assert_sane(&p, &r);
    assert_true(r.converged);
    assert_true(r.saddle_escapes >= 1);
    for (int k = 0; k < r.n_curve; k++) {
        const curve_point *c = &r.curve[k];
        double s, K;
        measure_affine(0.0, c->gamma, NULL, &s, &K);
        if (k == 0 || k == r.n_curve - 1)
            print_message("Q=0 kappa=1e-3 gamma=%.2f: K/K_aff = %.3f, sigma/sigma_aff = %.3f, "
                          "E_bend/E = %.3f\n",
                          c->gamma, c->K / K, c->sigma / s, c->bend_fraction);
        assert_true(c->K <= K * (1 + 1e-9) && c->sigma <= s * (1 + 1e-9)); /* affine bounds */
        if (c->gamma >= 0.05) {
            assert_true(c->K < 0.8 * K);
            assert_true(c->sigma < 0.8 * s);
            assert_true(c->bend_fraction > 0.01);
        }
    }
    print_message("Q=0 kappa=1e-3 ramp: %d saddles left, %d iterations\n", r.saddle_escapes,
                  r.iterations);
    realize_result_free(&r);

    /* Without the perturbation there is nothing to leave the saddle with: reported. */
    p.perturb = 0;
    run(&p, &r);
    assert_sane(&p, &r);
    assert_false(r.converged);
    assert_string_equal(r.stop_reason, "saddle");
    realize_result_free(&r);

    /* The check itself, on the exact affine state at gamma = 0.05. */
    net_params np = p.net;
    for (int k = 0; k < 2; k++) {
        np.kappa = k ? 1.0 : 1e-3;
        net *n = build(&np);
        double *pos = malloc(sizeof(double) * 2 * n->n_nodes);
        net_initial_state(n, 0.05, 0, pos);
        assert_true(max_force_at(n, pos, 0.05) < 1e-12);
        assert_int_equal(measure_is_minimum(n, pos, 0.05, 1e-10), k ? 1 : 0);
        free(pos);
        net_free(n);
    }
}

/* ---- linear response against finite differences -------------------------------------------- */

static void test_linear_vs_fd(void **state)
{
    (void)state;
    const double kappas[] = {1e-5, 1e-3, 1e-1};
    const char *names[] = {"passive", "dipole", "restlength"};
    double worst = 0;
    for (int m = 0; m < 3; m++)
        for (int k = 0; k < 3; k++) {
            realize_params p = params(12, 0.25, kappas[k], 5);
            if (m)
                with_motors(&p, m == 1 ? MOTOR_DIPOLE : MOTOR_RESTLENGTH, 0.061, 0.01);
            p.ftol = 1e-12;
            p.fd_dgamma = 1e-5;
            realize_result r;
            run(&p, &r);
            assert_sane(&p, &r);
            assert_true(r.converged);
            double d = r.G_fd / r.G - 1;
            print_message("%-10s kappa=%g: G = %.6e, G_fd/G - 1 = %+.2e, G0 = %.3e, folded %.2f, "
                          "%d iterations\n",
                          names[m], kappas[k], r.G, d, r.G0, r.folded_fraction, r.iterations);
            assert_true(r.G > 0);
            assert_rel(r.G_fd, r.G, 1e-5);
            worst = fmax(worst, fabs(d));
            if (m)
                assert_true(r.n_motors > 0);
            realize_result_free(&r);
        }
    print_message("linear response vs G_fd: worst %.2e\n", worst);
}

/* Strand motors below their folding threshold (the longest strands buckle first, near
 * pi^2 kappa / (m l0)^2: f0 = 2e-4 at kappa = 1e-3 is below it up to m = 7): linear response
 * against G_fd to 1e-5, nothing folded, the span reported. Segment motors: mean span exactly
 * 1, every motor of m = 1. */
static void test_strand_linear_vs_fd(void **state)
{
    (void)state;
    const double kappas[] = {1e-3, 1e-1}, f0s[] = {2e-4, 0.01};
    for (int m = 0; m < 2; m++)
        for (int k = 0; k < 2; k++) {
            realize_params p = params(16, 0.25, kappas[k], 3);
            with_motors(&p, m ? MOTOR_RESTLENGTH : MOTOR_DIPOLE, 0.1, f0s[k]);
            p.net.span = MOTOR_SPAN_STRAND;
            p.ftol = 1e-12;
            p.fd_dgamma = 1e-5;
            realize_result r;
            run(&p, &r);
            assert_sane(&p, &r);
            assert_true(r.converged);
            double d = r.G_fd / r.G - 1;
            print_message("strand %-10s kappa=%g f0=%g: G = %.6e, G_fd/G - 1 = %+.2e, G0 = %.3e, "
                          "mean span %.3f, folded %.2f\n",
                          m ? "restlength" : "dipole", kappas[k], f0s[k], r.G, d, r.G0,
                          r.motor_length_mean, r.folded_fraction);
            assert_true(r.G > 0);
            assert_rel(r.G_fd, r.G, 1e-5);
            assert_true(r.motor_length_mean > 1.2);
            assert_rel(r.folded_fraction, 0.0, 0);
            int total = 0;
            for (int g = 0; g < 4; g++) {
                total += r.motors_by_length[g];
                assert_true(r.motors_by_length[g] == 0 || r.folded_by_length[g] == 0.0);
            }
            assert_int_equal(total, r.n_motors);
            realize_result_free(&r);
        }
    realize_params p = params(12, 0.25, 1e-3, 5);
    with_motors(&p, MOTOR_DIPOLE, 0.061, 0.01);
    p.fd_dgamma = 0;
    realize_result r;
    run(&p, &r);
    assert_true(r.motor_length_mean == 1.0);
    assert_int_equal(r.motors_by_length[0], r.n_motors);
    assert_true(r.folded_by_length[0] == r.folded_fraction);
    assert_true(isnan(r.folded_by_length[1]) && isnan(r.folded_by_length[3]));
    realize_result_free(&r);
}

/* ---- the two regimes ----------------------------------------------------------------------- */

static double modulus(int W, double Q, double kappa, uint64_t seed)
{
    realize_params p = params(W, Q, kappa, seed);
    p.fd_dgamma = 0;
    realize_result r;
    run(&p, &r);
    assert_sane(&p, &r);
    assert_true(r.converged);
    double G = r.G;
    realize_result_free(&r);
    return G;
}

static void test_bending_dominated(void **state)
{
    (void)state;
    double g5 = modulus(24, 0.25, 1e-5, 1), g6 = modulus(24, 0.25, 1e-6, 1);
    print_message("W=24 Q=0.25: G(1e-5) = %.4e, G(1e-6) = %.4e, ratio %.4f\n", g5, g6, g5 / g6);
    assert_rel(g5 / g6, 10.0, 0.1);
}

static void test_stretching_dominated(void **state)
{
    (void)state;
    double g1 = modulus(24, 0.25, 1.0, 1), g10 = modulus(24, 0.25, 10.0, 1), G_aff;
    measure_affine(0.25, 0, NULL, NULL, &G_aff);
    print_message("W=24 Q=0.25: G(1) = %.4e, G(10) = %.4e, G_aff = %.4e, G(10)/G(1) = %.3f\n", g1,
                  g10, G_aff, g10 / g1);
    assert_true(g1 < G_aff);
    assert_true(g10 < G_aff);
    assert_true(g10 >= g1);
    assert_true(g10 / g1 < 1.5);
}

/* ---- sigma is the derivative of the relaxed energy ---------------------------------------- */

static void test_sigma_is_dE(void **state)
{
    (void)state;
    const double gamma = 0.05, h = 1e-5;
    for (int m = 0; m < 2; m++) {
        realize_params p = params(12, 0.25, 1e-3, 2);
        if (m)
            with_motors(&p, MOTOR_DIPOLE, 0.061, 0.02);
        p.gamma = gamma;
        p.measure = 0;
        realize_result r;
        run(&p, &r);
        assert_sane(&p, &r);
        assert_true(r.converged);
        net *n = build(&p.net);
        const int N2 = 2 * n->n_nodes;
        double *x = malloc(sizeof(double) * N2), E[2];
        for (int s = 0; s < 2; s++) {
            double dg = s ? -h : h;
            memcpy(x, r.pos, sizeof(double) * N2);
            for (int i = 0; i < n->n_nodes; i++)
                x[2 * i] += dg * x[2 * i + 1];
            relax_report rep = relax_state("newton", n, x, gamma + dg, p.ftol);
            assert_int_equal(rep.status, RELAX_CONVERGED);
            energy_parts e;
            energy_eval(n, x, gamma + dg, &e, NULL);
            E[s] = e.total;
        }
        double fd = (E[0] - E[1]) / (2 * h * net_area(n));
        print_message("%s gamma=%g: sigma = %.10e, dE/dgamma/A = %.10e (rel %.1e)\n",
                      m ? "dipole f0=0.02" : "passive", gamma, r.e.sigma, fd, fd / r.e.sigma - 1);
        assert_rel(fd, r.e.sigma, 1e-6);
        free(x);
        net_free(n);
        realize_result_free(&r);
    }
}

/* ---- relaxed states are minima -------------------------------------------------------------- */

/* Relaxes p and checks the state is a minimum; returns how many saddles realize_run had to
 * leave by re-perturbing (0 when the relaxer found the minimum by itself). */
static int check_minimum(const realize_params *p, const char *what)
{
    realize_result r;
    run(p, &r);
    assert_sane(p, &r);
    if (!r.converged)
        print_error("%s W=%d: %s after %d iterations, max force %.2e\n", what, p->net.W,
                    r.stop_reason, r.iterations, r.max_force);
    assert_true(r.converged);
    net *n = build(&p->net);
    double f = max_force_at(n, r.pos, p->gamma), top;
    double lo = lowest_eigenvalue(n, r.pos, p->gamma, &top);
    print_message("%-28s W=%d: max force %.1e (ftol %.0e), lowest eigenvalue %+.2e "
                  "(largest %.2e), folded %.2f, %d saddles left\n",
                  what, p->net.W, f, p->ftol, lo, top, r.folded_fraction, r.saddle_escapes);
    assert_true(f <= p->ftol);
    assert_true(lo >= -1e-10);
    assert_int_equal(measure_is_minimum(n, r.pos, p->gamma, 1e-10), 1);
    int escapes = r.saddle_escapes;
    net_free(n);
    realize_result_free(&r);
    return escapes;
}

static void test_minima_passive(void **state)
{
    (void)state;
    const int Ws[] = {8, 10, 12};
    for (int k = 0; k < 3; k++) {
        realize_params p = params(Ws[k], 0.25, 1e-3, 7);
        p.gamma = 0.05;
        p.measure = 0;
        check_minimum(&p, "passive kappa=1e-3 g=0.05");
    }
    realize_params p = params(10, 0.25, 1e-5, 3);
    p.gamma = 0.2;
    p.measure = 0;
    check_minimum(&p, "passive kappa=1e-5 g=0.2");
}

/* Active states with motors far above their buckling load (about 8 kappa = 8e-3): dipole
 * segments fold (r_ij -> 0, where eps = 1e-4 makes the motor term's curvature f0/eps), and
 * the state is still a minimum. Newton leaves the straight (saddle) state by itself: the
 * seeded perturbation exposes the negative curvature and the LM shift, raised until the
 * factorization is positive definite, follows it (no re-perturbation by realize_run). */
static void test_minima_active(void **state)
{
    (void)state;
    const int Ws[] = {8, 10};
    for (int k = 0; k < 2; k++) {
        realize_params p = params(Ws[k], 0.25, 1e-3, 4);
        with_motors(&p, MOTOR_DIPOLE, 0.1, 0.1);
        p.measure = 0;
        assert_int_equal(check_minimum(&p, "dipole f0=0.1"), 0);
        realize_result r;
        run(&p, &r);
        assert_true(r.folded_fraction > 0);
        realize_result_free(&r);
    }
    realize_params p = params(10, 0.25, 1e-3, 4);
    with_motors(&p, MOTOR_DIPOLE, 0.1, 1.0);
    p.measure = 0;
    assert_int_equal(check_minimum(&p, "dipole f0=1"), 0);
    with_motors(&p, MOTOR_RESTLENGTH, 0.1, 0.1);
    check_minimum(&p, "restlength f0=0.1");
}

/* ---- the relaxers agree -------------------------------------------------------------------- */

static void test_methods_agree(void **state)
{
    (void)state;
    const char *methods[] = {"newton", "cg", "fire"};
    const double gamma = 0.01;
    for (int m = 0; m < 2; m++) {
        double E[3], G[3];
        for (int k = 0; k < 3; k++) {
            realize_params p = params(10, 0.25, 1e-3, 6);
            if (m)
                with_motors(&p, MOTOR_RESTLENGTH, 0.061, 0.01);
            snprintf(p.method, sizeof p.method, "%s", methods[k]);
            p.gamma = gamma;
            p.fd_dgamma = 0;
            realize_result r;
            run(&p, &r);
            assert_sane(&p, &r);
            assert_true(r.converged);
            E[k] = r.e.total;
            G[k] = r.G;
            print_message("%s %-6s: E = %.12e, K = %.10e, %d iterations, %d evaluations\n",
                          m ? "restlength" : "passive", methods[k], E[k], G[k], r.iterations,
                          r.evaluations);
            realize_result_free(&r);
        }
        for (int k = 1; k < 3; k++) {
            assert_rel(E[k], E[0], 1e-8);
            assert_rel(G[k], G[0], 1e-6);
        }
    }
}

/* A time budget that runs out leaves every measurement NAN and says "timeout", never before
 * the budget (this realization takes several seconds without it). That the relaxers stop
 * within one iteration of it is test_relax.c's test_timeout, counted in evaluations. */
static void test_time_budget(void **state)
{
    (void)state;
    realize_params p = params(32, 0.25, 1e-3, 1);
    with_motors(&p, MOTOR_DIPOLE, 0.061, 0.01);
    p.measure = MEASURE_LINEAR | MEASURE_RAMP;
    p.max_seconds = 0.2;
    realize_result r;
    run(&p, &r);
    assert_false(r.converged);
    assert_string_equal(r.stop_reason, "timeout");
    assert_true(isnan(r.G) && isnan(r.G0) && isnan(r.G_fd) && isnan(r.sigma_c));
    print_message("0.2 s budget: stopped after %.3f s wall, %d iterations\n", r.wall_s,
                  r.iterations);
    assert_true(r.wall_s >= 0.2);
    realize_result_free(&r);
}

/* A severe stop overrides an earlier mild one: gsl-cg without the newton fallback stalls on
 * this W = 8 state at the rounding floor (no_progress at 3e-10, within 1000 ftol: a result,
 * 11316 iterations, measured), and with a cap of 12000 a later ramp step reaches the cap.
 * The realization must say max_iter (a failure that repeats), not the first stop. */
static void test_later_cap_overrides_floor_stall(void **state)
{
    (void)state;
    realize_params p = params(8, 0.25, 1e-3, 1);
    snprintf(p.method, sizeof p.method, "gsl-cg");
    p.fallback = 0;
    p.max_iter = 12000;
    p.fd_dgamma = 0;
    p.measure = 0;
    realize_result r;
    run(&p, &r);
    print_message("state alone: %s at max force %.3g after %d iterations\n", r.stop_reason,
                  r.max_force, r.iterations);
    assert_string_equal(r.stop_reason, "no_progress");
    assert_true(r.max_force > p.ftol && !realize_stalled(&p, &r) && r.iterations < p.max_iter);
    realize_result_free(&r);

    p.measure = MEASURE_LINEAR | MEASURE_RAMP;
    p.ramp_min = 1e-3;
    p.ramp_max = 1.0;
    p.ramp_steps = 12;
    p.ramp_log = 1;
    run(&p, &r);
    print_message("with the ramp: %s at max force %.3g, %d ramp steps\n", r.stop_reason,
                  r.max_force, r.n_curve);
    assert_false(r.converged);
    assert_string_equal(r.stop_reason, "max_iter");
    realize_result_free(&r);
}

/* realize_run_from: from the relaxed state of the same parameters the realization takes a
 * few iterations (7, with the motor-free twin's) and ends at the same G, where from the
 * affine state this W = 16 folding network takes 561; a start state of another node count is
 * refused. */
static void test_start_state(void **state)
{
    (void)state;
    realize_params p = params(16, 0.25, 1e-3, 1);
    with_motors(&p, MOTOR_DIPOLE, 0.061, 0.02);
    p.fd_dgamma = 0;
    realize_result a, b;
    run(&p, &a);
    char err[256] = "";
    assert_int_equal(realize_run_from(&p, a.pos, a.n_nodes, &b, err, sizeof err), 0);
    print_message("from the affine state %d iterations, G %.10g; from its relaxed state %d, "
                  "G %.10g\n", a.iterations, a.G, b.iterations, b.G);
    assert_true(a.converged && b.converged);
    assert_true(b.iterations * 20 <= a.iterations);
    assert_true(fabs(b.G - a.G) <= 1e-6 * fabs(a.G));
    realize_result_free(&b);
    assert_int_equal(realize_run_from(&p, a.pos, a.n_nodes - 1, &b, err, sizeof err), -1);
    print_message("%s\n", err);
    assert_non_null(strstr(err, "start state has"));
    realize_result_free(&a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_q0_modulus),
        cmocka_unit_test(test_q0_ramp_affine),
        cmocka_unit_test(test_q0_ramp_buckles),
        cmocka_unit_test(test_linear_vs_fd),
        cmocka_unit_test(test_strand_linear_vs_fd),
        cmocka_unit_test(test_bending_dominated),
        cmocka_unit_test(test_stretching_dominated),
        cmocka_unit_test(test_sigma_is_dE),
        cmocka_unit_test(test_minima_passive),
        cmocka_unit_test(test_minima_active),
        cmocka_unit_test(test_methods_agree),
        cmocka_unit_test(test_time_budget),
        cmocka_unit_test(test_later_cap_overrides_floor_stall),
        cmocka_unit_test(test_start_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
