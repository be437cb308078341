/* test_realize_grule.c - the stopping rule on G (realize.c, realize_params.g_rtol): the main
 * relaxation goes down the tolerances 1e-6, 1e-7, ... ftol, each rung a verified minimum with
 * G by the linear response, and stops where two consecutive rungs' G agree within g_rtol.
 * Two W = 16 folding-dipole networks (measured): on one G still moves by 5e-3 between the
 * rungs 1e-6 and 1e-7 (a motor still folding), so the rule must go on, past 1e-7, and give the
 * G of the rule-off run; on the other G agrees between 1e-7 and 1e-8 to 5e-8 while the run
 * to ftol takes ~100 more iterations, so the rule must stop there, earlier, with G within
 * g_rtol of the rule-off G. The iteration cap holds for the rungs together; without a
 * measurement of G the rule is off. Same bytes on 1 and 2 threads. */
#include "realize_checks.h"

#include <math.h>
#include <omp.h>

#include "measure.h"
#include "objective.h"
#include "relax.h"

#define G_RTOL 1e-4

/* W = 16 dipoles at the default ftol with trust, the rule at g_rtol (realize_checks.h's
 * params are the accurate preset's, newton to ftol 1e-10). */
static realize_params ladder_params(int span, double f0, uint64_t seed, double g_rtol)
{
    realize_params p = params(16, 0.25, 1e-3, seed);
    with_motors(&p, MOTOR_DIPOLE, 0.061, f0);
    p.net.span = span;
    p.ftol = 1e-9;
    snprintf(p.method, sizeof p.method, "trust");
    p.fd_dgamma = 0;
    p.g_rtol = g_rtol;
    return p;
}

/* The rule on (g_rtol) and off on the same network into a and b. */
static void run_on_off(const realize_params *on, realize_result *a, realize_result *b)
{
    realize_params off = *on;
    off.g_rtol = 0;
    run(on, a);
    run(&off, b);
}

/* G by the linear response at the state trust reaches from realize's start at ftol. */
static double g_at_tolerance(const realize_params *p, double ftol)
{
    char err[256];
    net *n = net_build(&p->net, err, sizeof err);
    assert_non_null(n);
    double *x = malloc(sizeof(double) * 2 * n->n_nodes);
    assert_non_null(x);
    net_initial_state(n, 0, p->perturb, x);
    objective o;
    relax_problem prob = objective_init(&o, n, 0);
    relax_settings s = {ftol, 5000, 0};
    relax_report rep;
    assert_int_equal(relax_run("trust", &prob, &s, x, &rep), RELAX_CONVERGED);
    objective_free(&o);
    measure_linear_info li;
    assert_int_equal(measure_linear(n, x, 0, &li, NULL, err, sizeof err), 0);
    free(x);
    net_free(n);
    return li.K;
}

/* Segment span, f0 = 0.01, seed 3: at max force 1e-6 a motor is still folding and G is 5e-3
 * off the minimum's, so the rule goes on past the rung 1e-7 (where G differs from the 1e-6
 * rung's by as much; it stops where 1e-7 and 1e-8 agree, measured), and its G is the rule-off
 * run's within g_rtol. */
static void test_rule_stops_later(void **state)
{
    (void)state;
    realize_params on = ladder_params(MOTOR_SPAN_SEGMENT, 0.01, 3, G_RTOL);
    realize_result a, b;
    run_on_off(&on, &a, &b);
    assert_true(a.converged && b.converged);
    double g_loose = g_at_tolerance(&on, 1e-6);
    print_message("G at 1e-6 %.12g, rule %.12g (%s at %g), rule off %.12g (%s at %g)\n", g_loose,
                  a.G, a.stop_rule, a.stop_ftol, b.G, b.stop_rule, b.stop_ftol);
    assert_true(rel(g_loose, b.G) > 10 * G_RTOL); /* the premise: G still moving at 1e-6 */
    assert_true(a.stop_ftol < 1e-7 * (1 - 1e-9)); /* went on to a tighter rung */
    assert_true(rel(a.G, b.G) <= G_RTOL);
    assert_string_equal(b.stop_rule, "ftol");
    assert_true(b.stop_ftol == on.ftol);
    realize_result_free(&a);
    realize_result_free(&b);
}

/* Strand span, f0 = 0.02, seed 4: G at the rungs 1e-6 and 1e-7 agrees within g_rtol with the
 * same motors folded, so the rule stops at 1e-7, a verified minimum there, in fewer
 * iterations than the run to ftol (measured 118 against 129), G within g_rtol (factor 1) of
 * its. */
static void test_rule_stops_earlier(void **state)
{
    (void)state;
    realize_params on = ladder_params(MOTOR_SPAN_STRAND, 0.02, 4, G_RTOL);
    realize_result a, b;
    run_on_off(&on, &a, &b);
    assert_true(a.converged && b.converged);
    print_message("rule: G %.12g, %s at %g, %d iterations; off: G %.12g, %d iterations\n", a.G,
                  a.stop_rule, a.stop_ftol, a.iterations, b.G, b.iterations);
    assert_string_equal(a.stop_rule, "G");
    assert_true(a.stop_ftol > on.ftol && fabs(a.stop_ftol - 1e-7) < 1e-20);
    assert_true(a.max_force <= a.stop_ftol);
    assert_true(a.iterations < b.iterations);
    assert_true(rel(a.G, b.G) <= G_RTOL);
    assert_true(a.G0 == b.G0); /* the motor-free twin relaxes to ftol either way */
    assert_int_equal(is_minimum_at(&on, a.pos, a.stop_ftol), 1);
    realize_result_free(&a);
    realize_result_free(&b);
}

/* The rungs are one relaxation: the method's iteration cap holds for all of them together.
 * With max_iter 100 (the run to ftol needs 211 iterations, the rule's 198 on this network) and no
 * fallback, both stop on the cap after the same 100 iterations, plus the twin's. */
static void test_rule_shares_the_cap(void **state)
{
    (void)state;
    realize_params on = ladder_params(MOTOR_SPAN_STRAND, 0.02, 2, G_RTOL);
    on.max_iter = 100;
    on.fallback = 0;
    realize_result a, b;
    run_on_off(&on, &a, &b);
    assert_int_equal(a.stop, RELAX_MAX_ITER);
    assert_int_equal(b.stop, RELAX_MAX_ITER);
    assert_int_equal(a.iterations, b.iterations);
    realize_result_free(&a);
    realize_result_free(&b);
}

/* Without a measurement of G there is nothing to stop on: the rule relaxes to ftol. */
static void test_rule_needs_g(void **state)
{
    (void)state;
    realize_params p = ladder_params(MOTOR_SPAN_STRAND, 0.02, 2, G_RTOL);
    p.measure = 0;
    realize_result r;
    run(&p, &r);
    assert_true(r.converged);
    assert_string_equal(r.stop_rule, "ftol");
    assert_true(r.max_force <= p.ftol);
    realize_result_free(&r);
}

/* Same bytes with 1 and 2 threads, the rule on. */
static void test_threads(void **state)
{
    (void)state;
    realize_params p = ladder_params(MOTOR_SPAN_STRAND, 0.02, 2, G_RTOL);
    realize_result r1, r2;
    omp_set_num_threads(1);
    run(&p, &r1);
    omp_set_num_threads(2);
    run(&p, &r2);
    assert_int_equal(r1.iterations, r2.iterations);
    assert_memory_equal(r1.pos, r2.pos, sizeof(double) * 2 * r1.n_nodes);
    assert_memory_equal(&r1.G, &r2.G, sizeof r1.G);
    assert_memory_equal(&r1.stop_ftol, &r2.stop_ftol, sizeof r1.stop_ftol);
    realize_result_free(&r1);
    realize_result_free(&r2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rule_stops_later),
        cmocka_unit_test(test_rule_stops_earlier),
        cmocka_unit_test(test_rule_shares_the_cap),
        cmocka_unit_test(test_rule_needs_g),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
