/* test_realize_default.c - realize's default relaxation (trust, the stopping rule on G at
 * REALIZE_DEFAULT_G_RTOL, the newton fallback, ftol 1e-9) on the hard cases of
 * hard_cases.h (folding dipoles at W = 16 and 24 on both spans, restlength at f0 = 0.3, kappa =
 * 1e-7 and 10, Q = 0.5, passive, the new user's seed 14): each ends converged, a verified
 * minimum at the tolerance it stopped at (stop_ftol), at newton's energy within 1e-8 relative
 * or lower, or, where it lands in another minimum (the case's g_tol), with G/G0 within g_tol of
 * newton's, or, where the rule stopped a rung above ftol in newton's minimum, with G within
 * 10 g_rtol of newton's. newton relaxes to ftol (g_rtol 0) as the reference. Same bytes
 * with 1 and 2 threads. */
#include "realize_checks.h"

#include <math.h>
#include <omp.h>

#include "hard_cases.h"
#include "measure.h"

/* realize's defaults on case c, G by linear response only. */
static realize_params default_params(const hard_case *c)
{
    realize_params p;
    realize_params_default(&p);
    p.net.W = c->W;
    p.net.Q = c->Q;
    p.net.kappa = c->kappa;
    p.net.seed = c->seed;
    p.net.span = c->span;
    with_motors(&p, c->motor, c->rho_m, c->f0);
    p.fd_dgamma = 0;
    return p;
}

/* The default's result d against newton's n on the network of p: a verified minimum at its
 * tolerance, and newton's energy, or G close to newton's. */
static void check_against_newton(const hard_case *c, const realize_params *p,
                                 const realize_result *d, const realize_result *n)
{
    print_message("%-20s default %s (%s at %g) %4d it E %.15g G/G0 %.6f | newton %4d it E "
                  "%.15g G/G0 %.6f\n",
                  c->name, d->stop_reason, d->stop_rule, d->stop_ftol, d->iterations, d->e.total,
                  d->G / d->G0, n->iterations, n->e.total, n->G / n->G0);
    assert_true(d->converged && n->converged);
    assert_true(d->max_force <= d->stop_ftol);
    assert_int_equal(is_minimum_at(p, d->pos, d->stop_ftol), 1);
    /* + 1e-15: a passive or restlength state may relax to E ~ 1e-16 (zero) */
    if (d->e.total <= n->e.total + 1e-8 * fabs(n->e.total) + 1e-15)
        return;
    if (c->g_tol > 0)
        assert_true(fabs(d->G - n->G) / n->G0 <= c->g_tol);
    else /* newton's minimum, left a rung above ftol by the rule */
        assert_true(strcmp(d->stop_rule, "G") == 0 && rel(d->G, n->G) <= 10 * p->g_rtol);
}

static void test_hard_cases(void **state)
{
    (void)state;
    for (size_t k = 0; k < N_HARD_CASES; k++) {
        realize_params p = default_params(&HARD_CASES[k]), pn = p;
        assert_true(strcmp(p.method, "trust") == 0 && p.g_rtol > 0 && p.fallback == 1);
        snprintf(pn.method, sizeof pn.method, "newton");
        pn.g_rtol = 0;
        realize_result d, n;
        run(&p, &d);
        run(&pn, &n);
        assert_sane(&p, &d);
        check_against_newton(&HARD_CASES[k], &p, &d, &n);
        realize_result_free(&d);
        realize_result_free(&n);
    }
}

/* The default on a W = 24 folding network gives the same bytes on 1 and 2 threads. */
static void test_threads(void **state)
{
    (void)state;
    realize_params p = default_params(&HARD_CASES[1]);
    realize_result a, b;
    omp_set_num_threads(1);
    run(&p, &a);
    omp_set_num_threads(2);
    run(&p, &b);
    assert_true(a.n_nodes == b.n_nodes && a.iterations == b.iterations);
    assert_memory_equal(a.pos, b.pos, sizeof(double) * 2 * (size_t)a.n_nodes);
    assert_memory_equal(&a.G, &b.G, sizeof a.G);
    assert_memory_equal(&a.e.total, &b.e.total, sizeof a.e.total);
    realize_result_free(&a);
    realize_result_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hard_cases),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
