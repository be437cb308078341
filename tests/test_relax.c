/* test_relax.c - every relaxer on problems with known minima (ill-conditioned quadratic,
 * Rosenbrock, a spring chain with a soft direction, a folding motor ring), its stop reasons
 * (NaN, iteration cap, timeout, bad input), and the line search on its own. */
#include "testutil.h"

#include <string.h>
#include <time.h>

#include "../src/core/relax_impl.h" /* the rounding rule of newton and trust */
#include "clock.h"
#include "linesearch.h"
#include "relax.h"

#define PI 3.14159265358979323846

static const char *const all_methods[] = {"cg", "fire", "gsl-cg", "gsl-bfgs2"};
#define N_ALL 4

/* ---- objectives -------------------------------------------------------------------- */

/* E = E0 + 1/2 (x-c)' H L H (x-c), H a Householder reflection (so the problem is not
 * diagonal), L log-spaced from 1 down to 1/cond. E0 = 0.5 puts the energy differences of
 * the last iterations far below rounding, as in the soft networks. */
typedef struct {
    int n, calls, bomb; /* bomb > 0: NaN from that evaluation on */
    double cond, e0, *u, *lam, *c, *y;
    long sleep_ns;  /* per evaluation, for the timeout test */
    double budget;  /* > 0: count the evaluations later than budget s after the first */
    double t_first; /* the first evaluation's time (clock_now_s), no earlier than the start */
    int late;       /* evaluations after t_first + budget, all of them past the deadline */
} quad;

static double quad_fdf(void *ctx, const double *x, double *g)
{
    quad *q = ctx;
    int n = q->n;
    q->calls++;
    if (q->budget > 0) {
        double now = clock_now_s();
        if (q->calls == 1)
            q->t_first = now;
        else if (now - q->t_first > q->budget)
            q->late++;
    }
    if (q->sleep_ns) {
        struct timespec t = {0, q->sleep_ns};
        nanosleep(&t, NULL);
    }
    double uu = 0, ud = 0;
    for (int i = 0; i < n; i++) {
        uu += q->u[i] * q->u[i];
        ud += q->u[i] * (x[i] - q->c[i]);
    }
    double e = 0, uz = 0;
    for (int i = 0; i < n; i++) {
        q->y[i] = x[i] - q->c[i] - 2 * ud / uu * q->u[i]; /* y = H (x - c) */
        e += 0.5 * q->lam[i] * q->y[i] * q->y[i];
        q->y[i] *= q->lam[i];
        uz += q->u[i] * q->y[i];
    }
    for (int i = 0; i < n; i++)
        g[i] = q->y[i] - 2 * uz / uu * q->u[i]; /* g = H L y */
    if (q->bomb && q->calls >= q->bomb)
        return NAN;
    return q->e0 + e;
}

static quad *quad_new(int n, double cond, double e0)
{
    quad *q = calloc(1, sizeof *q);
    q->n = n;
    q->cond = cond;
    q->e0 = e0;
    q->u = malloc(4 * (size_t)n * sizeof(double));
    q->lam = q->u + n;
    q->c = q->u + 2 * n;
    q->y = q->u + 3 * n;
    for (int i = 0; i < n; i++) {
        q->u[i] = sin(i + 1.0) + 0.5;
        q->lam[i] = pow(cond, -(double)i / (n - 1));
        q->c[i] = cos(0.7 * i);
    }
    return q;
}

static void quad_free(quad *q)
{
    free(q->u);
    free(q);
}

/* Extended Rosenbrock (More, Garbow, Hillstrom): independent pairs, minimum 0 at all ones. */
static double rosen_fdf(void *ctx, const double *x, double *g)
{
    int n = *(int *)ctx;
    double e = 0;
    for (int i = 0; i < n; i += 2) {
        double a = x[i + 1] - x[i] * x[i], b = 1 - x[i];
        e += 100 * a * a + b * b;
        g[i] = -400 * a * x[i] - 2 * b;
        g[i + 1] = 200 * a;
    }
    return e;
}

/* A chain of m unit springs (rest 1) from a stiff tether at the origin to a soft one
 * (k = 1e-4) at ((m-1) 1.1, 0): the stretch of the whole chain and its transverse sag are
 * soft. Uniform tension T = D / C with D = 0.1 (m-1), C = 1 + (m-1) + 1e4. */
#define CHAIN_KB 1e-4
typedef struct {
    int m;
    double xend;
} chain;

static double spring(const double *x, int i, int j, double k, double l, double *g)
{
    double dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
    double r = sqrt(dx * dx + dy * dy), s = k * (r - l) / r;
    g[2 * i] -= s * dx;
    g[2 * i + 1] -= s * dy;
    g[2 * j] += s * dx;
    g[2 * j + 1] += s * dy;
    return 0.5 * k * (r - l) * (r - l);
}

static double tether(const double *x, int i, double k, double x0, double y0, double *g)
{
    double dx = x[2 * i] - x0, dy = x[2 * i + 1] - y0;
    g[2 * i] += k * dx;
    g[2 * i + 1] += k * dy;
    return 0.5 * k * (dx * dx + dy * dy);
}

static double chain_fdf(void *ctx, const double *x, double *g)
{
    chain *c = ctx;
    memset(g, 0, 2 * (size_t)c->m * sizeof *g);
    double e = tether(x, 0, 1, 0, 0, g) + tether(x, c->m - 1, CHAIN_KB, c->xend, 0, g);
    for (int i = 0; i + 1 < c->m; i++)
        e += spring(x, i, i + 1, 1, 1, g);
    return e;
}

/* A ring of m nodes with nearest (rest 1) and next-nearest (rest 1.9) springs and two
 * dipole motors E = f0 sqrt(r^2 + eps^2) (docs/MODEL.md, eps = 1e-4) pulling node pairs two
 * apart together: f0 beats the spring between them, so each folds to r ~ 3 eps, where the
 * motor is ~1e3 times stiffer than the ring's soft modes. Nonconvex, prestressed. */
typedef struct {
    int m;
    double f0;
} ring;

static double motor(const double *x, int i, int j, double f0, double *g)
{
    double dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
    double q = sqrt(dx * dx + dy * dy + 1e-8), s = f0 / q;
    g[2 * i] -= s * dx;
    g[2 * i + 1] -= s * dy;
    g[2 * j] += s * dx;
    g[2 * j + 1] += s * dy;
    return f0 * q;
}

static double ring_fdf(void *ctx, const double *x, double *g)
{
    ring *rg = ctx;
    int m = rg->m;
    memset(g, 0, 2 * (size_t)m * sizeof *g);
    double e = 0;
    for (int i = 0; i < m; i++) {
        e += spring(x, i, (i + 1) % m, 1, 1, g);
        e += spring(x, i, (i + 2) % m, 1, 1.9, g);
    }
    e += motor(x, 0, 2, rg->f0, g) + motor(x, m / 2, m / 2 + 2, rg->f0, g);
    return e;
}

static void ring_start(int m, double *x)
{
    double R = 1 / (2 * sin(PI / m));
    for (int i = 0; i < m; i++) {
        double t = 2 * PI * i / m;
        x[2 * i] = R * cos(t) + 0.05 * sin(3.1 * i);
        x[2 * i + 1] = R * sin(t) + 0.05 * cos(2.3 * i);
    }
}

/* ---- helpers ----------------------------------------------------------------------- */

static relax_report run(const char *method, relax_problem *p, double *x, double ftol, int max_iter,
                        const char *what)
{
    relax_settings s = {ftol, max_iter, 0};
    relax_report r;
    relax_status st = relax_run(method, p, &s, x, &r);
    assert_int_equal(st, r.status);
    printf("  %-10s %-16s %-11s iter %6d  eval %6d  E %.15g  maxF %.2e\n", method, what,
           relax_status_name(r.status), r.iterations, r.evaluations, r.energy, r.max_force);
    return r;
}

/* Ours (cg, fire) must converge. GSL's minimizers decide on energy differences, so where
 * those drown in rounding they stop early: they must then say so (no_progress, with the
 * max force above ftol) and be near the minimum (loose, the caller's check). */
static void assert_converged_or_honest(int k, relax_report r, double ftol, double loose)
{
    if (k < 2 || r.status == RELAX_CONVERGED) {
        assert_int_equal(r.status, RELAX_CONVERGED);
        assert_true(r.max_force <= ftol);
        return;
    }
    assert_int_equal(r.status, RELAX_NO_PROGRESS);
    assert_true(r.max_force > ftol && r.max_force < loose);
}

static void assert_all_finite(int n, const double *x)
{
    for (int i = 0; i < n; i++)
        assert_true(isfinite(x[i]));
}

/* ---- tests ------------------------------------------------------------------------- */

static void test_quadratic(void **state)
{
    (void)state;
    int n = 2000;
    quad *q = quad_new(n, 1e4, 0.5);
    relax_problem p = {.n = n, .fdf = quad_fdf, .ctx = q};
    double *x = malloc((size_t)n * sizeof *x);
    for (int k = 0; k < N_ALL; k++) {
        for (int i = 0; i < n; i++)
            x[i] = 0;
        relax_report r = run(all_methods[k], &p, x, 1e-10, 200000, "quad n=2000 1e4");
        assert_converged_or_honest(k, r, 1e-10, 1e-6);
        /* |x - c| <= |g| / lambda_min */
        double err = 0;
        for (int i = 0; i < n; i++)
            err = fmax(err, fabs(x[i] - q->c[i]));
        assert_abs_le(err, k < 2 ? 1e-5 : 1e-2);
        assert_rel(r.energy, 0.5, k < 2 ? 1e-14 : 1e-9);
    }
    /* With E0 = 0 the energy differences stay resolvable: GSL's CG gets there too. */
    q->e0 = 0;
    for (int i = 0; i < n; i++)
        x[i] = 0;
    relax_report r = run("gsl-cg", &p, x, 1e-10, 200000, "quad E0=0");
    assert_int_equal(r.status, RELAX_CONVERGED);
    free(x);
    quad_free(q);
}

/* CG alone at condition 1e6: the iteration count is what a preconditioner would save. */
static void test_quadratic_cond1e6(void **state)
{
    (void)state;
    int n = 400;
    quad *q = quad_new(n, 1e6, 0.5);
    relax_problem p = {.n = n, .fdf = quad_fdf, .ctx = q};
    double *x = calloc((size_t)n, sizeof *x);
    relax_report r = run("cg", &p, x, 1e-10, 20000, "quad n=400 1e6");
    assert_int_equal(r.status, RELAX_CONVERGED);
    double err = 0;
    for (int i = 0; i < n; i++)
        err = fmax(err, fabs(x[i] - q->c[i]));
    assert_abs_le(err, 1e-3); /* |g| / lambda_min with lambda_min = 1e-6 */
    free(x);
    quad_free(q);
}

static void test_rosenbrock(void **state)
{
    (void)state;
    for (int k = 0; k < N_ALL; k++) {
        int n = 2;
        double x[2] = {-1.2, 1};
        relax_problem p = {.n = n, .fdf = rosen_fdf, .ctx = &n};
        relax_report r = run(all_methods[k], &p, x, 1e-10, 100000, "rosenbrock 2");
        assert_converged_or_honest(k, r, 1e-10, 1e-6);
        double tol = r.status == RELAX_CONVERGED ? 1e-9 : 1e-6;
        assert_abs_le(x[0] - 1, tol);
        assert_abs_le(x[1] - 1, tol);
        assert_abs_le(r.energy, tol * tol);
    }
}

static void test_rosenbrock_extended(void **state)
{
    (void)state;
    int n = 100;
    double x[100];
    relax_problem p = {.n = n, .fdf = rosen_fdf, .ctx = &n};
    for (int k = 0; k < N_ALL; k++) {
        for (int i = 0; i < n; i += 2) {
            x[i] = -1.2;
            x[i + 1] = 1;
        }
        relax_report r = run(all_methods[k], &p, x, 1e-10, 100000, "rosenbrock 100");
        assert_converged_or_honest(k, r, 1e-10, 1e-6);
        for (int i = 0; i < n; i++)
            assert_abs_le(x[i] - 1, r.status == RELAX_CONVERGED ? 1e-9 : 1e-6);
    }
}

static void test_chain(void **state)
{
    (void)state;
    enum { M = 20 };
    chain c = {M, 1.1 * (M - 1)};
    relax_problem p = {.n = 2 * M, .fdf = chain_fdf, .ctx = &c};
    double T = 0.1 * (M - 1) / (1 + (M - 1) + 1 / CHAIN_KB);
    double emin = 0.5 * T * T * (1 + (M - 1) + 1 / CHAIN_KB);
    for (int k = 0; k < N_ALL; k++) {
        double x[2 * M];
        for (int i = 0; i < M; i++) {
            x[2 * i] = i;
            x[2 * i + 1] = i ? 0.2 * sin(1.3 * i) : 0;
        }
        relax_report r = run(all_methods[k], &p, x, 1e-10, 200000, "spring chain");
        assert_converged_or_honest(k, r, 1e-10, 1e-6);
        int ok = r.status == RELAX_CONVERGED;
        assert_rel(r.energy, emin, ok ? 1e-8 : 1e-4);
        for (int i = 0; i < M; i++) {
            assert_abs_le(x[2 * i] - (T + i * (1 + T)), ok ? 1e-5 : 1e-2);
            assert_abs_le(x[2 * i + 1], ok ? 1e-4 : 1e-1); /* the sag: stiffness ~T/m^2 */
        }
    }
}

/* CG and FIRE from the same start land on the same folded minimum. */
static void test_fold_same_energy(void **state)
{
    (void)state;
    enum { M = 12 };
    ring rg = {M, 2.5};
    relax_problem p = {.n = 2 * M, .fdf = ring_fdf, .ctx = &rg};
    double e[2];
    const char *m2[] = {"cg", "fire"};
    for (int k = 0; k < 2; k++) {
        double x[2 * M];
        ring_start(M, x);
        relax_report r = run(m2[k], &p, x, 1e-10, 200000, "folding ring");
        assert_int_equal(r.status, RELAX_CONVERGED);
        double r02 = hypot(x[4] - x[0], x[5] - x[1]);
        assert_true(r02 < 1e-3); /* folded */
        e[k] = r.energy;
    }
    assert_rel(e[1], e[0], 1e-10);
}

static void test_not_finite(void **state)
{
    (void)state;
    int n = 200;
    for (int k = 0; k < N_ALL; k++) {
        quad *q = quad_new(n, 1e4, 0.5);
        q->bomb = 40;
        relax_problem p = {.n = n, .fdf = quad_fdf, .ctx = q};
        double *x = calloc((size_t)n, sizeof *x), g[200];
        q->bomb = 0;
        double e0 = quad_fdf(q, x, g);
        q->calls = 0;
        q->bomb = 40;
        relax_report r = run(all_methods[k], &p, x, 1e-10, 100000, "NaN after 40");
        assert_int_equal(r.status, RELAX_NOT_FINITE);
        assert_all_finite(n, x);
        assert_true(isfinite(r.energy) && r.energy <= e0);
        /* the report describes the x returned */
        q->bomb = 0;
        assert_rel(quad_fdf(q, x, g), r.energy, 1e-15);
        free(x);
        quad_free(q);
    }
}

static void test_max_iter(void **state)
{
    (void)state;
    for (int k = 0; k < N_ALL; k++) {
        int n = 2;
        double x[2] = {-1.2, 1};
        relax_problem p = {.n = n, .fdf = rosen_fdf, .ctx = &n};
        relax_report r = run(all_methods[k], &p, x, 1e-10, 7, "cap 7");
        assert_int_equal(r.status, RELAX_MAX_ITER);
        assert_int_equal(r.iterations, 7);
        assert_true(r.evaluations >= 7);
        assert_true(r.energy < 24.2); /* went downhill from E(-1.2, 1) = 24.2 */
    }
}

/* A time budget stops every method with RELAX_TIMEOUT, never before the budget, and within
 * the iteration under way when it runs out: the evaluations after it are at most one line
 * search (50). Counted in evaluations, not seconds, so a loaded machine cannot fail it. */
static void test_timeout(void **state)
{
    (void)state;
    int n = 2000;
    quad *q = quad_new(n, 1e4, 0.5);
    q->sleep_ns = 200000;
    relax_problem p = {.n = n, .fdf = quad_fdf, .ctx = q};
    double *x = calloc((size_t)n, sizeof *x);
    for (int k = 0; k < N_ALL; k++) {
        relax_settings s = {1e-14, 1000000, 0.05};
        relax_report r;
        q->calls = q->late = 0;
        q->budget = s.max_seconds;
        double t0 = clock_now_s();
        assert_int_equal(relax_run(all_methods[k], &p, &s, x, &r), RELAX_TIMEOUT);
        assert_true(clock_now_s() - t0 >= s.max_seconds);
        print_message("%s: %d evaluations, %d after the budget\n", all_methods[k], q->calls,
                      q->late);
        assert_true(q->late <= 50);
        assert_true(r.iterations > 0 && r.evaluations > 0 && isfinite(r.energy));
    }
    free(x);
    quad_free(q);
}

static void test_bad_input(void **state)
{
    (void)state;
    int n = 2;
    double x[2] = {0, 0};
    relax_problem p = {.n = n, .fdf = rosen_fdf, .ctx = &n};
    relax_settings s = {1e-10, 10, 0};
    relax_report r;
    assert_int_equal(relax_run("newton-magic", &p, &s, x, &r), RELAX_BAD_INPUT);
    assert_int_equal(r.status, RELAX_BAD_INPUT);
    assert_int_equal(r.evaluations, 0);
    assert_null(relax_method_find("nope"));
    for (int k = 0; k < N_ALL; k++) {
        const relax_method *m = relax_method_find(all_methods[k]);
        assert_non_null(m);
        assert_string_equal(m->name, all_methods[k]);
        assert_non_null(strstr(relax_method_names(), all_methods[k]));
    }
    s.max_iter = 0;
    assert_int_equal(relax_run("cg", &p, &s, x, &r), RELAX_BAD_INPUT);
    s.max_iter = 10;
    x[0] = NAN;
    assert_int_equal(relax_run("fire", &p, &s, x, &r), RELAX_BAD_INPUT);
    assert_string_equal(relax_status_name(RELAX_TIMEOUT), "timeout");
    assert_string_equal(relax_status_name(RELAX_CONVERGED), "converged");
}

static void test_max_force(void **state)
{
    (void)state;
    double g[5] = {3, 4, 1, 1, -6};
    assert_rel(relax_max_force(4, g), 5, 1e-15);
    assert_rel(relax_max_force(5, g), 6, 1e-15);
    g[2] = NAN;
    assert_true(isnan(relax_max_force(4, g)));
    assert_int_equal(relax_test_force(1e-11, 1e-10), RELAX_CONVERGED);
    assert_int_equal(relax_test_force(1e-9, 1e-10), RELAX_CONTINUE);
}

static void test_deterministic(void **state)
{
    (void)state;
    enum { M = 12 };
    ring rg = {M, 2.5};
    relax_problem p = {.n = 2 * M, .fdf = ring_fdf, .ctx = &rg};
    for (int k = 0; k < N_ALL; k++) {
        double x1[2 * M], x2[2 * M];
        relax_settings s = {1e-10, 300, 0};
        relax_report r1, r2;
        ring_start(M, x1);
        ring_start(M, x2);
        relax_status s1 = relax_run(all_methods[k], &p, &s, x1, &r1);
        relax_status s2 = relax_run(all_methods[k], &p, &s, x2, &r2);
        /* the same stop for the same reason: a real stop of the method on this floppy ring
         * (converged, its cap, or the rounding floor), never an error */
        assert_true(s1 == RELAX_CONVERGED || s1 == RELAX_MAX_ITER || s1 == RELAX_NO_PROGRESS);
        assert_int_equal(s2, s1);
        assert_true(r1.iterations > 0 && isfinite(r1.max_force) && r1.max_force > 0);
        assert_true(s1 != RELAX_CONVERGED || r1.max_force <= s.ftol);
        assert_int_equal(r1.status, s1);
        assert_memory_equal(x1, x2, sizeof x1);
        assert_int_equal(r1.evaluations, r2.evaluations);
        assert_int_equal(r1.iterations, r2.iterations);
    }
}

/* ---- the line search alone ------------------------------------------------------------ */

/* phi = exp(a) - e a: minimizer a = 1, phi'(0) = 1 - e. */
static double ls_expo(void *ctx, double a, double *d)
{
    (*(int *)ctx)++;
    *d = exp(a) - exp(1);
    return exp(a) - exp(1) * a;
}

/* The same, but NaN beyond a = 3: the search must back off. */
static double ls_expo_nan(void *ctx, double a, double *d)
{
    double f = ls_expo(ctx, a, d);
    return a > 3 ? NAN : f;
}

/* phi = 1 + 1e-20 ((a-1)^2 - 1): every phi(a) rounds to 1, phi' is exact. Only the
 * derivative can find the minimizer a = 1 (the approximate-Wolfe case). */
static double ls_flat(void *ctx, double a, double *d)
{
    (*(int *)ctx)++;
    *d = 2e-20 * (a - 1);
    return 1 + 1e-20 * ((a - 1) * (a - 1) - 1);
}

static void check_wolfe(linesearch_fn fn, double a0, const linesearch_params *prm, double tol_a)
{
    int calls = 0;
    linesearch_result res;
    double d0;
    double f0 = fn(&calls, 0, &d0);
    calls = 0;
    assert_int_equal(linesearch_hz(fn, &calls, f0, d0, a0, prm, &res), LINESEARCH_OK);
    assert_int_equal(res.evaluations, calls);
    assert_true(calls <= prm->max_eval);
    double d;
    double f = fn(&calls, res.alpha, &d);
    assert_true(fabs(d) <= prm->c2 * fabs(d0)); /* strong Wolfe, curvature */
    assert_true(f <= f0 + prm->c1 * res.alpha * d0 || f <= f0 + prm->eps * fabs(f0));
    assert_rel(res.phi, f, 0);
    assert_abs_le(res.alpha - 1, tol_a);
}

static void test_linesearch(void **state)
{
    (void)state;
    linesearch_params prm = linesearch_defaults();
    check_wolfe(ls_expo, 0.01, &prm, 0.5); /* from below */
    check_wolfe(ls_expo, 50, &prm, 0.5);   /* far beyond */
    check_wolfe(ls_expo_nan, 10, &prm, 0.5);
    prm.c2 = 1e-10; /* a tight curvature condition pins the minimizer */
    check_wolfe(ls_expo, 0.3, &prm, 1e-9);
    check_wolfe(ls_expo_nan, 20, &prm, 1e-9);
    check_wolfe(ls_flat, 0.01, &prm, 1e-9);
    check_wolfe(ls_flat, 1e3, &prm, 1e-9);

    /* bad input and an uphill direction */
    linesearch_result res;
    int calls = 0;
    assert_int_equal(linesearch_hz(ls_expo, &calls, 0, 1, 1, &prm, &res), LINESEARCH_BAD_INPUT);
    assert_int_equal(calls, 0);
}

static double ls_allnan(void *ctx, double a, double *d)
{
    (*(int *)ctx)++;
    *d = a;
    return NAN;
}

static void test_linesearch_not_finite(void **state)
{
    (void)state;
    linesearch_params prm = linesearch_defaults();
    linesearch_result res;
    int calls = 0;
    assert_int_equal(linesearch_hz(ls_allnan, &calls, 0, -1, 1, &prm, &res), LINESEARCH_NOT_FINITE);
    assert_int_equal(calls, prm.max_eval);
    assert_true(res.alpha == 0);
}

/* The rule for steps in the energy's rounding, on E = E0 + x0^2 (-1e-6) / 2 + (x1^2 + x2^2 +
 * x3^2) / 2 at x = (1e-3, 0, 0, 0): a step along the weak negative curvature raises the max force
 * 1.1x and lowers E by 1.05e-13, which the trapezoid rule gives exactly (E is quadratic); it is
 * taken only once the method has waited (walk), a step that lowers the force always, one that
 * raises it 100x never. */
static void test_rounding_rule(void **state)
{
    (void)state;
    const double x[4] = {1e-3, 0, 0, 0}, g[4] = {-1e-9, 0, 0, 0};
    const double down[4] = {1.1e-3, 0, 0, 0}, g_down[4] = {-1.1e-9, 0, 0, 0};
    double trap = relax_trapezoid_decrease(4, x, down, g, g_down);
    assert_rel(trap, 0.5e-6 * (1.1e-3 * 1.1e-3 - 1e-6), 1e-12);
    assert_true(relax_in_rounding(trap, 0.5)); /* 1e-13 of E0 = 0.5 */
    const double need = RELAX_SUFFICIENT_DECREASE * trap;
    assert_int_equal(relax_rounding_verdict(4, x, down, g, g_down, need, 0), 0);
    assert_int_equal(relax_rounding_verdict(4, x, down, g, g_down, need, 1), 1);
    /* the same displacement with the force 100x up (a step across a folded dipole's cusp) */
    const double g_cusp[4] = {-1e-7, 0, 0, 0};
    assert_true(relax_trapezoid_decrease(4, x, down, g, g_cusp) > need);
    assert_int_equal(relax_rounding_verdict(4, x, down, g, g_cusp, need, 1), 0);
    /* back toward the saddle: the force falls, taken whatever the energy says */
    const double up[4] = {0.9e-3, 0, 0, 0}, g_up[4] = {-0.9e-9, 0, 0, 0};
    assert_true(relax_trapezoid_decrease(4, x, up, g, g_up) < 0);
    assert_int_equal(relax_rounding_verdict(4, x, up, g, g_up, need, 0), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linesearch),
        cmocka_unit_test(test_linesearch_not_finite),
        cmocka_unit_test(test_max_force),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_rosenbrock),
        cmocka_unit_test(test_rosenbrock_extended),
        cmocka_unit_test(test_chain),
        cmocka_unit_test(test_quadratic),
        cmocka_unit_test(test_quadratic_cond1e6),
        cmocka_unit_test(test_fold_same_energy),
        cmocka_unit_test(test_not_finite),
        cmocka_unit_test(test_max_iter),
        cmocka_unit_test(test_timeout),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_rounding_rule),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
