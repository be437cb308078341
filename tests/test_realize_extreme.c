/* test_realize_extreme.c - the realization pipeline (realize.c) at the extremes of the
 * parameter space: kappa from 1e-7 to 10, Q = 0.5 below the rigidity threshold, motor force
 * f0 = mu (dipoles folding, restlength motor segments collapsing to a reported stall), a ramp
 * to gamma = 1, W = 8 and W = 128. Every run either converges or says why not, without NaN
 * (realize_checks.h's assert_sane); every test prints what it measured. */
#include "testutil.h"

#include <string.h>

#include "measure.h"
#include "net.h"
#include "realize.h"
#include "realize_checks.h"

/* The sanitizer pass (tests/run_all.sh sets MOTORNET_ASAN=1) runs 3-5x slower. */
static int under_asan(void)
{
    const char *s = getenv("MOTORNET_ASAN");
    return s && *s && strcmp(s, "0") != 0;
}

/* ---- the extremes ------------------------------------------------------------------------- */

/* Runs p and checks that it either converged or says why not, without NaN. */
static void extreme(realize_params *p, const char *what, realize_result *r)
{
    run(p, r);
    assert_sane(p, r);
    print_message("%-26s W=%-3d: converged %d (%s), %d iterations, max force %.1e, G = %.4e, "
                  "G_fd = %.4e, folded %.2f, %.2f s\n",
                  what, p->net.W, r->converged, r->stop_reason, r->iterations, r->max_force, r->G,
                  r->G_fd, r->folded_fraction, r->wall_s);
}

static void test_extreme_kappa(void **state)
{
    (void)state;
    const double kappas[] = {1e-7, 10};
    for (int k = 0; k < 2; k++) {
        realize_params p = params(16, 0.25, kappas[k], 1);
        realize_result r;
        extreme(&p, kappas[k] < 1 ? "kappa=1e-7" : "kappa=10", &r);
        assert_true(r.converged);
        assert_true(r.G > 0 && r.G < r.G_aff);
        /* G ~ kappa (bending) at 1e-7; G_fd at dgamma = 1e-4 is then already beyond the
         * linear regime (which shrinks with kappa), hence the looser tolerance. */
        assert_rel(r.G_fd, r.G, kappas[k] < 1 ? 1e-2 : 1e-5);
        realize_result_free(&r);
    }
}

/* Q = 0.5 is below the rigidity threshold of the stretching network: the largest cluster
 * is small and floppy, G tiny and >= 0 (up to rounding of a zero). */
static void test_extreme_sparse(void **state)
{
    (void)state;
    const uint64_t seeds[] = {1, 2, 3};
    for (int k = 0; k < 3; k++) {
        realize_params p = params(24, 0.5, 1e-3, seeds[k]);
        realize_result r;
        extreme(&p, "Q=0.5", &r);
        assert_true(r.converged);
        assert_true(r.G >= -1e-14 * r.G_aff);
        assert_true(r.G < 0.05 * r.G_aff);
        realize_result_free(&r);
    }
}

static void test_extreme_motor_force(void **state)
{
    (void)state;
    realize_params p = params(12, 0.25, 1e-3, 2);
    with_motors(&p, MOTOR_DIPOLE, 0.061, 1.0);
    realize_result r;
    extreme(&p, "f0=1 dipole", &r);
    assert_true(r.converged);
    assert_true(r.folded_fraction > 0.5);
    assert_true(r.G > r.G0);
    assert_rel(r.G_fd, r.G, 1e-5);
    realize_result_free(&r);

    /* restlength at f0 = mu: rest length s - delta/n_sub = 0, the motor segments collapse. */
    with_motors(&p, MOTOR_RESTLENGTH, 0.061, 1.0);
    p.max_iter = 300;
    extreme(&p, "f0=1 restlength", &r);
    /* the state stalls far above ftol (realize_stalled): nothing is measured */
    assert_true(isnan(r.G) && isnan(r.G_fd) && isnan(r.G0));
    assert_false(r.converged);
    assert_string_equal(r.stop_reason, "no_progress");
    assert_true(r.max_force > REALIZE_STALL_FACTOR * p.ftol);
    assert_true(realize_stalled(&p, &r));
    realize_result_free(&r);
}

static void test_extreme_ramp(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++) {
        realize_params p = params(8, 0.25, 1e-3, 3);
        if (m)
            with_motors(&p, MOTOR_DIPOLE, 0.1, 0.05);
        p.measure = MEASURE_LINEAR | MEASURE_RAMP;
        p.ramp_min = 1e-3;
        p.ramp_max = 1.0;
        p.ramp_steps = 12;
        realize_result r;
        extreme(&p, m ? "ramp to 1, dipole" : "ramp to 1", &r);
        assert_true(r.converged);
        assert_int_equal(r.n_curve, 12);
        const curve_point *end = &r.curve[r.n_curve - 1];
        double s, K;
        measure_affine(0.25, end->gamma, NULL, &s, &K);
        print_message("gamma=1: sigma = %.4f (affine %.4f), K = %.4f (affine %.4f), "
                      "sigma_c = %.3e\n",
                      end->sigma, s, end->K, K, r.sigma_c);
        assert_rel(end->gamma, 1.0, 1e-12);
        assert_true(end->K > 0 && end->sigma > 0);
        /* sigma_c is the passive one (docs/MODEL.md): along an active ramp K starts above c G0. */
        if (!m)
            assert_true(isfinite(r.sigma_c) && r.sigma_c > 0);
        realize_result_free(&r);
    }
}

static void test_extreme_size(void **state)
{
    (void)state;
    realize_params p = params(8, 0.25, 1e-3, 1);
    realize_result r;
    extreme(&p, "W=8", &r);
    assert_true(r.converged);
    assert_rel(r.G_fd, r.G, 1e-5);
    realize_result_free(&r);
    /* W = 128 (about 50,000 nodes) only in the plain build: under the sanitizers it alone
     * would take a large part of make check's budget. */
    if (under_asan()) {
        print_message("W=128 skipped under the sanitizers (MOTORNET_ASAN)\n");
        return;
    }
    p = params(128, 0.25, 1e-3, 1);
    p.fd_dgamma = 0;
    extreme(&p, "W=128", &r);
    assert_true(r.converged);
    assert_true(r.G > 0 && r.G < r.G_aff);
    realize_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_extreme_kappa),       cmocka_unit_test(test_extreme_sparse),
        cmocka_unit_test(test_extreme_motor_force), cmocka_unit_test(test_extreme_ramp),
        cmocka_unit_test(test_extreme_size),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
