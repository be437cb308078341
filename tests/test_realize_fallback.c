/* test_realize_fallback.c - realize_run's fallback to newton (realize.c, relax.fallback): a
 * relaxation by another method stopped on its budget goes on with newton from the state it
 * reached. The failing case is cheap: W = 16 folding dipoles, whose trust relaxation takes 160
 * iterations, capped at 100. The fallback converges to a verified minimum with newton's own
 * energy (1e-8 relative); its totals are those of the two runs one after the other; a saddle
 * is left by newton where trust returns to it; without the fallback, or without a budget
 * stop, the result is what it was. */
#include "testutil.h"

#include <omp.h>
#include <string.h>

#include "energy.h"
#include "measure.h"
#include "net.h"
#include "objective.h"
#include "realize.h"
#include "relax.h"

#define CAP 100 /* trust needs 160 iterations on this network (measured) */

static realize_params params(const char *method, int max_iter)
{
    realize_params p;
    realize_params_default(&p);
    p.net.W = 16;
    p.net.Q = 0.25;
    p.net.kappa = 1e-3;
    p.net.rho_m = 0.061;
    p.net.f0 = 0.01;
    p.net.span = MOTOR_SPAN_SEGMENT; /* the case measured (CAP) */
    p.net.seed = 1;
    p.measure = 0; /* the prestressed state only: one relaxation */
    snprintf(p.method, sizeof p.method, "%s", method);
    p.max_iter = max_iter;
    return p;
}

static void run(const realize_params *p, realize_result *r)
{
    char err[256] = "";
    int rc = realize_run(p, r, err, sizeof err);
    if (rc != 0)
        print_error("realize_run failed: %s\n", err);
    assert_int_equal(rc, 0);
}

/* method on x (from realize's start state when start is set), as realize runs it. */
static relax_report relax_from(const net *n, const char *method, int max_iter, double ftol,
                               double *x, int start)
{
    if (start)
        net_initial_state(n, 0, 1e-3, x);
    objective o;
    relax_problem prob = objective_init(&o, n, 0);
    relax_settings s = {ftol, max_iter, 0};
    relax_report r;
    relax_run(method, &prob, &s, x, &r);
    objective_free(&o);
    return r;
}

/* trust capped at CAP stops on max_iter; the fallback's newton takes the state to a minimum
 * whose energy is newton's own from the same start; the totals add the two runs, done by
 * hand here; the state is the one newton reaches from trust's. */
static void test_fallback_converges(void **state)
{
    (void)state;
    realize_params p = params("trust", CAP);
    char err[256];
    net *n = net_build(&p.net, err, sizeof err);
    assert_non_null(n);
    const int N2 = 2 * n->n_nodes;
    double *x = malloc(sizeof(double) * N2), *y = malloc(sizeof(double) * N2);
    relax_report rt = relax_from(n, "trust", CAP, 1e-9, x, 1);
    assert_int_equal(rt.status, RELAX_MAX_ITER); /* the case fails on its budget */
    relax_report rf = relax_from(n, "newton", CAP, 1e-9, x, 0);
    assert_int_equal(rf.status, RELAX_CONVERGED);
    relax_report rn = relax_from(n, "newton", 5000, 1e-9, y, 1);
    assert_int_equal(rn.status, RELAX_CONVERGED);

    realize_result r;
    run(&p, &r);
    printf("  trust %d it (max_iter, max force %.2e) + newton %d it: E %.15g, %s; newton alone "
           "%d it: E %.15g\n",
           rt.iterations, rt.max_force, rf.iterations, r.e.total, r.stop_reason, rn.iterations,
           rn.energy);
    assert_int_equal(r.relax_fallback, 1);
    assert_true(r.converged);
    assert_int_equal(r.stop, RELAX_CONVERGED); /* after realize's minimum check */
    assert_int_equal(r.iterations, rt.iterations + rf.iterations);
    assert_int_equal(r.evaluations, rt.evaluations + rf.evaluations);
    assert_true(r.max_force <= p.ftol);
    assert_memory_equal(&r.max_force, &rf.max_force, sizeof r.max_force);
    assert_memory_equal(r.pos, x, sizeof(double) * N2);
    assert_int_equal(measure_is_minimum(n, r.pos, 0, fmax(p.ftol, 1e-12 * n->mu / n->s)), 1);
    assert_true(r.e.total <= rn.energy + 1e-8 * fabs(rn.energy));
    assert_rel(r.e.total, rn.energy, 1e-8); /* the same minimum here (measured 6.5e-11) */
    realize_result_free(&r);
    free(x);
    free(y);
    net_free(n);
}

/* relax.fallback: none keeps the budget failure; newton never falls back (its max_iter stays
 * a failure); a trust run that converges alone is untouched (no fallback, same bytes as with
 * the fallback off). */
static void test_no_fallback(void **state)
{
    (void)state;
    realize_params p = params("trust", CAP);
    p.fallback = 0;
    realize_result r;
    run(&p, &r);
    assert_int_equal(r.stop, RELAX_MAX_ITER);
    assert_int_equal(r.iterations, CAP);
    assert_int_equal(r.relax_fallback, 0);
    realize_result_free(&r);

    p = params("newton", CAP); /* newton needs 371 here */
    run(&p, &r);
    assert_int_equal(r.stop, RELAX_MAX_ITER);
    assert_int_equal(r.iterations, CAP);
    assert_int_equal(r.relax_fallback, 0);
    realize_result_free(&r);

    realize_result a, b;
    p = params("trust", 0);
    p.measure = MEASURE_LINEAR;
    run(&p, &a);
    p.fallback = 0;
    run(&p, &b);
    assert_true(a.converged);
    assert_int_equal(a.relax_fallback, 0);
    assert_int_equal(a.iterations, b.iterations);
    assert_memory_equal(&a.G, &b.G, sizeof a.G);
    assert_memory_equal(a.pos, b.pos, sizeof(double) * 2 * a.n_nodes);
    realize_result_free(&a);
    realize_result_free(&b);
}

/* The fallback applies to every relaxation: with the linear measurements the motor-free twin
 * (G0) relaxes too. At a cap of 3 trust stops on both; newton's 3 do not finish the
 * prestressed state (the realization stays max_iter, its first failure) but finish the twin,
 * whose G0 is then newton's own to the accuracy of ftol 1e-9 (measured 2e-7 relative). */
static void test_fallback_every_relaxation(void **state)
{
    (void)state;
    realize_params p = params("trust", 3);
    p.measure = MEASURE_LINEAR;
    p.fd_dgamma = 0;
    realize_result r;
    run(&p, &r);
    realize_params q = params("newton", 0);
    q.net.rho_m = 0;
    q.measure = MEASURE_LINEAR;
    q.fd_dgamma = 0;
    realize_result g0;
    run(&q, &g0);
    char err[256];
    net *n = net_build(&q.net, err, sizeof err);
    assert_non_null(n);
    double *x = malloc(sizeof(double) * 2 * n->n_nodes);
    relax_report rt = relax_from(n, "trust", 3, 1e-9, x, 1);
    relax_report rf = relax_from(n, "newton", 3, 1e-9, x, 0);
    printf("  cap 3: %d fallbacks, %d iterations, %s; twin: trust %s + newton %d it, G0 %.15g "
           "(newton alone %.15g)\n",
           r.relax_fallback, r.iterations, r.stop_reason, relax_status_name(rt.status),
           rf.iterations, r.G0, g0.G);
    assert_int_equal(rt.status, RELAX_MAX_ITER);
    assert_int_equal(rf.status, RELAX_CONVERGED);
    assert_int_equal(r.relax_fallback, 2);
    assert_int_equal(r.stop, RELAX_MAX_ITER);
    assert_int_equal(r.iterations, 3 + 3 + 3 + rf.iterations);
    assert_rel(r.G0, g0.G, 1e-6);
    free(x);
    net_free(n);
    realize_result_free(&r);
    realize_result_free(&g0);
}

/* no_progress is a budget stop too: gsl-cg on a passive W = 12 network stalls (no_progress)
 * at max force 1.7e-8, above ftol; newton from there converges in 2 iterations. */
static void test_fallback_no_progress(void **state)
{
    (void)state;
    realize_params p = params("gsl-cg", 0);
    p.net.W = 12;
    p.net.rho_m = 0;
    p.ftol = 1e-12;
    char err[256];
    net *n = net_build(&p.net, err, sizeof err);
    assert_non_null(n);
    double *x = malloc(sizeof(double) * 2 * n->n_nodes);
    relax_report rc = relax_from(n, "gsl-cg", 500000, p.ftol, x, 1);
    relax_report rf = relax_from(n, "newton", 5000, p.ftol, x, 0);
    realize_result r;
    run(&p, &r);
    printf("  gsl-cg %s after %d it at max force %.2e, newton %d it to %.2e: %s\n",
           relax_status_name(rc.status), rc.iterations, rc.max_force, rf.iterations, r.max_force,
           r.stop_reason);
    assert_int_equal(rc.status, RELAX_NO_PROGRESS);
    assert_int_equal(rf.status, RELAX_CONVERGED);
    assert_int_equal(r.relax_fallback, 1);
    assert_true(r.converged);
    assert_int_equal(r.iterations, rc.iterations + rf.iterations);
    assert_true(r.max_force <= p.ftol);
    assert_memory_equal(r.pos, x, sizeof(double) * 2 * n->n_nodes);
    realize_result_free(&r);
    free(x);
    net_free(n);
}

/* A saddle's escapes are newton's: on this strand network trust (the default) returns to the
 * same saddle after each of the 4 seeded perturbations (fallback none: stop 'saddle');
 * with the fallback newton leaves it for a verified minimum, below newton's own from the
 * start (measured: 1.87339663807 against 1.87557924758). */
static void test_fallback_saddle(void **state)
{
    (void)state;
    realize_params p = params("trust", 0);
    p.net.W = 24;
    p.net.kappa = 1e-2;
    p.net.f0 = 0.2;
    p.net.span = MOTOR_SPAN_STRAND;
    p.net.seed = 12;
    realize_result r;
    p.fallback = 0;
    run(&p, &r);
    assert_false(r.converged);
    assert_string_equal(r.stop_reason, "saddle");
    realize_result_free(&r);
    p.fallback = 1;
    run(&p, &r);
    realize_params pn = p;
    snprintf(pn.method, sizeof pn.method, "%s", "newton");
    realize_result rn;
    run(&pn, &rn);
    printf("  trust + newton escapes: %s, %d escapes, E %.12g; newton alone: E %.12g\n",
           r.stop_reason, r.saddle_escapes, r.e.total, rn.e.total);
    assert_true(r.converged);
    assert_true(r.saddle_escapes >= 1);
    char err[256];
    net *n = net_build(&p.net, err, sizeof err);
    assert_non_null(n);
    assert_int_equal(measure_is_minimum(n, r.pos, 0, fmax(p.ftol, 1e-12 * n->mu / n->s)), 1);
    assert_true(r.e.total <= rn.e.total + 1e-8 * fabs(rn.e.total));
    net_free(n);
    realize_result_free(&r);
    realize_result_free(&rn);
}

/* Same bytes with 1 and 2 threads. */
static void test_threads(void **state)
{
    (void)state;
    realize_params p = params("trust", CAP);
    realize_result r1, r2;
    omp_set_num_threads(1);
    run(&p, &r1);
    omp_set_num_threads(2);
    run(&p, &r2);
    assert_int_equal(r1.relax_fallback, 1);
    assert_int_equal(r1.iterations, r2.iterations);
    assert_memory_equal(r1.pos, r2.pos, sizeof(double) * 2 * r1.n_nodes);
    assert_memory_equal(&r1.e.total, &r2.e.total, sizeof r1.e.total);
    realize_result_free(&r1);
    realize_result_free(&r2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fallback_converges),
        cmocka_unit_test(test_no_fallback),
        cmocka_unit_test(test_fallback_every_relaxation),
        cmocka_unit_test(test_fallback_no_progress),
        cmocka_unit_test(test_fallback_saddle),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
