/* test_realize_fallback.c - realize_run's fallback to newton (realize.c, relax.fallback): a
 * relaxation by another method stopped on its budget goes on with newton from the state it
 * reached. The failing case is cheap: W = 16 folding dipoles, whose trust relaxation takes 160
 * iterations, capped at 100. The fallback converges to a verified minimum with newton's own
 * energy (1e-8 relative); its totals are those of the two runs one after the other; without
 * the fallback, or without a budget stop, the result is what it was. A saddle is left along
 * its negative mode (measure_negative_mode, relax_mode_descend), where the seeded
 * perturbation returns to it. */
#include "testutil.h"

#include <omp.h>
#include <string.h>

#include "chol.h"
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

/* The saddle of the new-user case (W = 24, kappa = 1e-2, f0 = 0.2, strand, seed 12): trust
 * converges to a folded hairpin whose tip points along the line of its welded ends, one node
 * on a negative curvature of -1.5e-9 (measured). */
static realize_params saddle_params(void)
{
    realize_params p = params("trust", 0);
    p.net.W = 24;
    p.net.kappa = 1e-2;
    p.net.f0 = 0.2;
    p.net.span = MOTOR_SPAN_STRAND;
    p.net.seed = 12;
    return p;
}

static net *saddle_net(const realize_params *p)
{
    char err[256];
    net *n = net_build(&p->net, err, sizeof err);
    assert_non_null(n);
    return n;
}

static double saddle_tol(const realize_params *p, const net *n)
{
    return fmax(p->ftol, 1e-12 * n->mu / n->s); /* realize's minimum_tol */
}

/* How many eigenvalues of n's Hessian at x lie below t, with the first crosslink held
 * (measure_is_minimum's translations). */
static int eigenvalues_below(const net *n, const double *x, double t)
{
    int k0 = 0;
    while (!n->is_crosslink[k0])
        k0++;
    int pin[2] = {2 * k0, 2 * k0 + 1};
    energy_hessian *h = energy_hessian_alloc(n);
    chol *c = chol_alloc(h->n, h->row_ptr, h->col, pin, 2);
    energy_hessian_eval(n, x, 0, h);
    int below = chol_count_below(c, h->val, t);
    chol_free(c);
    energy_hessian_free(h);
    return below;
}

static double curvature(const net *n, const double *x, const double *v)
{
    energy_hessian *h = energy_hessian_alloc(n);
    double *hv = malloc(sizeof(double) * h->n), q = 0;
    energy_hessian_eval(n, x, 0, h);
    energy_hessian_mul(h, v, hv);
    for (int i = 0; i < h->n; i++)
        q += v[i] * hv[i];
    free(hv);
    energy_hessian_free(h);
    return q;
}

/* The mechanism: the seeded perturbation returns trust to the saddle (its energy within
 * rounding, the minimum check failing again); measure_negative_mode finds the lowest mode
 * (its curvature within 1 % of the lowest eigenvalue, below -tol); along it a straight line
 * finds no descent (it stretches the hairpin's bonds at once), the bent trial points do, and
 * trust from there converges to a verified minimum below the saddle. At that minimum there is
 * no negative mode to find. */
static void test_saddle_mode(void **state)
{
    (void)state;
    realize_params p = saddle_params();
    net *n = saddle_net(&p);
    const int N2 = 2 * n->n_nodes;
    const double tol = saddle_tol(&p, n);
    double *x = malloc(sizeof(double) * 3 * N2), *y = x + N2, *v = x + 2 * N2;
    relax_report rs = relax_from(n, "trust", 5000, p.ftol, x, 1);
    assert_int_equal(rs.status, RELAX_CONVERGED);
    assert_int_equal(measure_is_minimum(n, x, 0, tol), 0);

    memcpy(y, x, sizeof(double) * N2);
    for (int i = 0; i < N2; i++)
        y[i] += p.perturb * n->noise[i];
    relax_report rp = relax_from(n, "trust", 5000, p.ftol, y, 0);
    assert_int_equal(rp.status, RELAX_CONVERGED);
    assert_rel(rp.energy, rs.energy, 1e-12); /* back at the saddle */
    assert_int_equal(measure_is_minimum(n, y, 0, tol), 0);

    assert_int_equal(measure_negative_mode(n, x, 0, tol, v), 1);
    const double q = curvature(n, x, v);
    printf("  saddle E %.15g, curvature along the mode %.4e (tol %.1e)\n", rs.energy, q, tol);
    assert_true(q < -tol);
    assert_int_equal(eigenvalues_below(n, x, q - 0.01 * fabs(q)), 0);

    objective o;
    relax_problem prob = objective_init(&o, n, 0), straight = prob;
    straight.retract = NULL;
    memcpy(y, x, sizeof(double) * N2);
    assert_int_equal(relax_mode_descend(&straight, y, v, p.perturb, 4.0), 0);
    assert_memory_equal(y, x, sizeof(double) * N2);
    assert_int_equal(relax_mode_descend(&prob, y, v, p.perturb, 4.0), 1);
    objective_free(&o);
    energy_parts e;
    assert_int_equal(energy_eval(n, y, 0, &e, NULL), 0);
    printf("  descent along the mode: E %.15g (%.2e below the saddle)\n", e.total,
           rs.energy - e.total);
    assert_true(e.total < rs.energy - 1e-12 * rs.energy);
    relax_report rm = relax_from(n, "trust", 5000, p.ftol, y, 0);
    assert_int_equal(rm.status, RELAX_CONVERGED);
    assert_true(rm.energy < rs.energy - 1e-12 * rs.energy);
    assert_int_equal(measure_is_minimum(n, y, 0, tol), 1);
    assert_int_equal(measure_negative_mode(n, y, 0, tol, v), 0);
    free(x);
    net_free(n);
}

/* realize leaves the saddle along its mode, with the fallback on (the default) or off, to
 * verified minima below the saddle and newton's own minimum from the start (measured
 * 1.87557924758), the same bytes on 1 and 2 threads. The escapes are trust's with the fallback
 * on too (newton's only for the last one allowed, realize.c relax_at), so both end on the same
 * bytes: with newton's escapes the fallback's state was another (E 1.87339663789 against
 * 1.87339663787). */
static void test_fallback_saddle(void **state)
{
    (void)state;
    realize_params p = saddle_params();
    net *n = saddle_net(&p);
    double *x = malloc(sizeof(double) * 2 * n->n_nodes);
    relax_report rs = relax_from(n, "trust", 5000, p.ftol, x, 1);
    realize_params pn = p;
    snprintf(pn.method, sizeof pn.method, "%s", "newton");
    realize_result rn;
    run(&pn, &rn);
    double *pos0 = malloc(sizeof(double) * 2 * n->n_nodes);
    for (int fallback = 0; fallback < 2; fallback++) {
        p.fallback = fallback;
        realize_result r, r2;
        run(&p, &r);
        if (fallback)
            assert_memory_equal(r.pos, pos0, sizeof(double) * 2 * n->n_nodes);
        else
            memcpy(pos0, r.pos, sizeof(double) * 2 * n->n_nodes);
        printf("  fallback %d: %s, %d escapes, E %.15g; the saddle %.15g, newton alone %.15g\n",
               fallback, r.stop_reason, r.saddle_escapes, r.e.total, rs.energy, rn.e.total);
        assert_true(r.converged);
        assert_true(r.saddle_escapes >= 1);
        assert_int_equal(measure_is_minimum(n, r.pos, 0, saddle_tol(&p, n)), 1);
        assert_true(r.e.total < rs.energy - 1e-12 * rs.energy);
        assert_true(r.e.total <= rn.e.total + 1e-8 * fabs(rn.e.total));
        omp_set_num_threads(2); /* the escape gives the same bytes on 2 threads */
        run(&p, &r2);
        omp_set_num_threads(1);
        assert_memory_equal(r.pos, r2.pos, sizeof(double) * 2 * n->n_nodes);
        realize_result_free(&r);
        realize_result_free(&r2);
    }
    free(pos0);
    free(x);
    net_free(n);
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
        cmocka_unit_test(test_saddle_mode),
        cmocka_unit_test(test_fallback_saddle),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
