/* test_relax_trust.c - the trust method (the default relaxer) on networks: the hard cases
 * (folding dipoles at W = 16 and 24 for the segment and the strand span, restlength at f0 = 0.3,
 * kappa = 1e-7 and 10, Q = 0.5, the new user's W = 24 seed 14 at kappa = 1e-2, f0 = 0.2,
 * strand) converge to a verified minimum (no negative Hessian eigenvalue
 * beyond the tolerance, measure_is_minimum) whose energy is newton's within 1e-8 relative, or
 * lower, or, where trust lands in another minimum (the strand span), whose G/G0 is newton's
 * within the ensemble's tolerance (G_TOL_STRAND); the objective's retraction changes a trial
 * point only to second order, and near the end of a relaxation puts a step's bonds back to the
 * lengths the linear step predicts; the rigid turn of a floppy piece is an exact rotation, equal
 * to the linear step to first order, and refuses steps that deform the piece or are not
 * concentrated on one; same bytes with 1 and 2 threads (the cases: hard_cases.h). */
#include "testutil.h"

#include <omp.h>
#include <string.h>

#include "chain.h"
#include "hard_cases.h"
#include "../src/core/relax_impl.h" /* relax_rigid: trust's rigid turn of a floppy piece */
#include "energy.h"
#include "measure.h"
#include "net.h"
#include "objective.h"
#include "relax.h"

static net *build(const hard_case *c)
{
    net_params p;
    net_params_default(&p);
    p.W = c->W;
    p.Q = c->Q;
    p.kappa = c->kappa;
    p.rho_m = c->rho_m;
    p.f0 = c->f0;
    p.motor = c->motor;
    p.span = c->span;
    p.seed = c->seed;
    char err[256];
    net *n = net_build(&p, err, sizeof err);
    if (!n)
        fail_msg("%s: %s", c->name, err);
    return n;
}

/* Relaxes the prestressed state (gamma = 0, perturb 1e-3, as realize) with method m. */
static relax_report relax_net(const net *n, const char *m, double *x)
{
    net_initial_state(n, 0, 1e-3, x);
    objective o;
    relax_problem prob = objective_init(&o, n, 0);
    relax_settings s = {1e-9, relax_method_find(m)->default_max_iter, 0};
    relax_report r;
    relax_run(m, &prob, &s, x, &r);
    objective_free(&o);
    return r;
}

/* G of the relaxed state x (exact linear response). */
static double modulus(const net *n, const double *x)
{
    measure_linear_info li;
    char err[256];
    if (measure_linear(n, x, 0, &li, NULL, err, sizeof err) != 0)
        fail_msg("measure_linear: %s", err);
    return li.K;
}

/* G0: the motor-free twin of c, relaxed by newton. */
static double modulus_passive(const hard_case *c)
{
    hard_case pc = *c;
    pc.rho_m = pc.f0 = 0;
    net *n = build(&pc);
    double *x = malloc(sizeof(double) * 2 * n->n_nodes);
    assert_int_equal(relax_net(n, "newton", x).status, RELAX_CONVERGED);
    double G0 = modulus(n, x);
    free(x);
    net_free(n);
    return G0;
}

/* trust's state where it lands elsewhere than newton's (energy above newton's by more than
 * 1e-8 relative): G/G0 within c->g_tol of newton's. */
static void compare_moduli(const hard_case *c, const net *n, const double *xt, const double *xn)
{
    const double G0 = modulus_passive(c), Gt = modulus(n, xt), Gn = modulus(n, xn);
    printf("  %-20s elsewhere: G/G0 trust %.6f newton %.6f (G0 %.4e)\n", c->name, Gt / G0, Gn / G0,
           G0);
    assert_true(fabs(Gt - Gn) / G0 <= c->g_tol);
}

static void test_hard_cases(void **state)
{
    (void)state;
    for (size_t k = 0; k < N_HARD_CASES; k++) {
        const hard_case *c = &HARD_CASES[k];
        net *n = build(c);
        double *x = malloc(sizeof(double) * 4 * n->n_nodes), *xn = x + 2 * n->n_nodes;
        relax_report rn = relax_net(n, "newton", xn);
        relax_report rt = relax_net(n, "trust", x);
        printf("  %-20s newton %-10s %5d it E %.15g | trust %-10s %5d it E %.15g maxF %.1e\n",
               c->name, relax_status_name(rn.status), rn.iterations, rn.energy,
               relax_status_name(rt.status), rt.iterations, rt.energy, rt.max_force);
        assert_int_equal(rt.status, RELAX_CONVERGED);
        assert_true(rt.max_force <= 1e-9);
        /* realize's saddle test: eigenvalues below -ftol/l0 are real negative curvature */
        assert_int_equal(measure_is_minimum(n, x, 0, fmax(1e-9, 1e-12 * n->mu / n->s)), 1);
        /* the report's energy is the energy of the state returned */
        energy_parts e;
        assert_int_equal(energy_eval(n, x, 0, &e, NULL), 0);
        assert_rel(rt.energy, e.total, 1e-15);
        assert_int_equal(rn.status, RELAX_CONVERGED);
        /* + 1e-15: a passive state at gamma = 0 relaxes to E ~ 1e-17 ... 1e-16 (zero) */
        const int at_newton = rt.energy <= rn.energy + 1e-8 * fabs(rn.energy) + 1e-15;
        assert_int_equal(!at_newton, c->g_tol > 0);
        if (!at_newton)
            compare_moduli(c, n, x, xn);
        free(x);
        net_free(n);
    }
}

/* The retraction moves a trial point by O(|p|^2): halving a step quarters the move. */
static void test_retract_second_order(void **state)
{
    (void)state;
    hard_case c = {"dipole W=16",      16, 0.25, 1e-3, 0.061, 0.01, MOTOR_DIPOLE, 0,
                   MOTOR_SPAN_SEGMENT, 1};
    net *n = build(&c);
    const int N2 = 2 * n->n_nodes;
    double *x = malloc(sizeof(double) * 3 * N2), *xt = x + N2, *p = x + 2 * N2;
    relax_net(n, "trust", x); /* folded: closed V's exist */
    objective o;
    relax_problem prob = objective_init(&o, n, 0);
    assert_non_null(prob.retract);
    for (int i = 0; i < N2; i++)
        p[i] = 1e-2 * n->noise[i];
    double move[2];
    for (int k = 0; k < 2; k++) {
        double h = k ? 0.5 : 1;
        for (int i = 0; i < N2; i++)
            xt[i] = x[i] + h * p[i];
        double *copy = malloc(sizeof(double) * N2);
        memcpy(copy, xt, sizeof(double) * N2);
        prob.retract(prob.ctx, x, xt, INFINITY); /* the closed V's alone */
        move[k] = 0;
        for (int i = 0; i < N2; i++)
            move[k] = fmax(move[k], fabs(xt[i] - copy[i]));
        free(copy);
    }
    printf("  retraction move: %.3e at step 1, %.3e at step 1/2\n", move[0], move[1]);
    assert_true(move[0] > 0); /* there are closed V's to turn */
    assert_true(move[1] < 0.3 * move[0] && move[1] > 0.2 * move[0]);
    objective_free(&o);
    free(x);
    net_free(n);
}

/* The largest |l(xt) - l_lin| over the bonds, l_lin the length that the linear step from x to
 * xs predicts: l(x) + e . (d(xs) - d(x)), e the bond's direction at x (no image shifts). */
static double bond_length_error(const net *n, const double *x, const double *xs, const double *xt)
{
    double e = 0;
    for (int b = 0; b < n->n_bonds; b++) {
        const int a = n->bond_a[b], c = n->bond_c[b];
        const double d0x = x[2 * c] - x[2 * a], d0y = x[2 * c + 1] - x[2 * a + 1];
        const double dsx = xs[2 * c] - xs[2 * a], dsy = xs[2 * c + 1] - xs[2 * a + 1];
        const double l0 = hypot(d0x, d0y);
        const double lin = l0 + (d0x * (dsx - d0x) + d0y * (dsy - d0y)) / l0;
        e = fmax(e, fabs(hypot(xt[2 * c] - xt[2 * a], xt[2 * c + 1] - xt[2 * a + 1]) - lin));
    }
    return e;
}

/* A free filament of nb bonds (0.5 long) along x with a dipole motor f0 between its ends. */
static net *free_filament(int nb, double f0)
{
    net *n = chain_straight(nb, 0.5, 10, 10);
    n->n_sub = 2;
    n->kappa = 1e-3;
    n->f0 = f0;
    return n;
}

/* The bond-length retraction (objective.c) on a free filament turned about its first node
 * along the tangents (the straight step stretches bond k by l phi^2 / 2): at a max force below
 * its gate, on a network that a motor pulls, the bonds come back to the lengths the linear step
 * predicts (at most 5 % of the straight trial point's error is left: the sweeps stop at 1 %
 * of the first one's or after 50), by a move of second order
 * (halving the step quarters it); above the gate, or without motor forces, the retraction is
 * the closed V's alone, to the bit. */
static void test_bond_retract(void **state)
{
    (void)state;
    enum { NB = 6 };
    const int N2 = 2 * (NB + 1);
    for (int passive = 0; passive < 2; passive++) {
        net *n = free_filament(NB, passive ? 0 : 0.01);
        double x[N2], xs[N2], xv[N2], xb[N2], move[2];
        memcpy(x, n->pos0, sizeof x);
        objective o;
        relax_problem prob = objective_init(&o, n, 0);
        for (int k = 0; k < 2; k++) {
            const double phi = k ? 0.05 : 0.1;
            for (int i = 0; i <= NB; i++) {
                xs[2 * i] = x[2 * i] - phi * (x[2 * i + 1] - x[1]);
                xs[2 * i + 1] = x[2 * i + 1] + phi * (x[2 * i] - x[0]);
            }
            memcpy(xv, xs, sizeof xs);
            memcpy(xb, xs, sizeof xs);
            prob.retract(prob.ctx, x, xv, INFINITY);
            prob.retract(prob.ctx, x, xb, 0);
            move[k] = 0;
            for (int i = 0; i < N2; i++)
                move[k] = fmax(move[k], fabs(xb[i] - xv[i]));
            const double e_straight = bond_length_error(n, x, xs, xs),
                         e_bond = bond_length_error(n, x, xs, xb);
            printf("  %s, phi %g: bond-length error %.3e straight, %.3e retracted; move %.3e\n",
                   passive ? "f0 = 0" : "f0 = 0.01", phi, e_straight, e_bond, move[k]);
            if (!passive)
                assert_true(e_bond <= 0.05 * e_straight);
            memcpy(xb, xs, sizeof xs);
            prob.retract(prob.ctx, x, xb, 1e-5); /* above the gate */
            assert_memory_equal(xb, xv, sizeof xs);
        }
        if (passive)
            assert_true(move[0] == 0 && move[1] == 0);
        else
            assert_true(move[1] < 0.3 * move[0] && move[1] > 0.2 * move[0]);
        objective_free(&o);
        net_free(n);
    }
}

/* A chain of CHAIN nodes on the x axis, 0.5 apart, its Hessian pattern the chain's (each node
 * coupled to itself and its neighbours): the first ARM nodes are the floppy piece, hinged at
 * node ARM, the last one the step does not move. */
enum { CHAIN = 10, ARM = 5 };
typedef struct {
    int row_ptr[2 * CHAIN + 1], col[2 * CHAIN * 6];
    double val[2 * CHAIN * 6];
    relax_sparse H;
    double x[2 * CHAIN], v[2 * CHAIN], xt[2 * CHAIN];
    int mark[CHAIN];
} chain;

static void chain_init(chain *c)
{
    int e = 0;
    for (int i = 0; i < 2 * CHAIN; i++) {
        c->row_ptr[i] = e;
        for (int j = i / 2 - 1; j <= i / 2 + 1; j++)
            if (j >= 0 && j < CHAIN) {
                c->col[e] = 2 * j;
                c->val[e++] = 1;
                c->col[e] = 2 * j + 1;
                c->val[e++] = 1;
            }
    }
    c->row_ptr[2 * CHAIN] = e;
    c->H = (relax_sparse){2 * CHAIN, e, c->row_ptr, c->col, c->val};
    memset(c->v, 0, sizeof c->v);
    memset(c->mark, 0, sizeof c->mark);
    for (int k = 0; k < CHAIN; k++) {
        c->x[2 * k] = 0.5 * k;
        c->x[2 * k + 1] = 0.01 * k * k; /* a slightly bent arm */
    }
}

/* The linear step of a rotation by w about node ARM, on the arm's nodes. */
static void chain_turn_step(chain *c, double w)
{
    for (int k = 0; k < ARM; k++) {
        c->v[2 * k] = -w * (c->x[2 * k + 1] - c->x[2 * ARM + 1]);
        c->v[2 * k + 1] = w * (c->x[2 * k] - c->x[2 * ARM]);
    }
}

/* Max over the arm of |xt - (x + a v)| after the rigid turn by a of the found piece. */
static double chain_turn_gap(chain *c, const relax_rigid *rb, double a)
{
    for (int i = 0; i < 2 * CHAIN; i++)
        c->xt[i] = c->x[i] + a * c->v[i];
    relax_rigid_turn(rb, c->x, a, c->xt);
    double gap = 0;
    for (int i = 0; i < 2 * ARM; i++)
        gap = fmax(gap, fabs(c->xt[i] - c->x[i] - a * c->v[i]));
    return gap;
}

static void test_rigid_turn(void **state)
{
    (void)state;
    chain c;
    chain_init(&c);
    relax_rigid rb = {.mark = c.mark};
    chain_turn_step(&c, 0.2);
    assert_int_equal(relax_rigid_find(&rb, &c.H, c.x, c.v), 1);
    assert_int_equal(rb.n_piece, ARM);
    assert_abs_le(rb.omega - 0.2, 1e-12);
    assert_abs_le(rb.center[0] - c.x[2 * ARM], 1e-12);
    assert_abs_le(rb.center[1] - c.x[2 * ARM + 1], 1e-12);
    /* an exact rotation: every distance within the arm and to the hinge is kept */
    double g1 = chain_turn_gap(&c, &rb, 1);
    for (int k = 0; k <= ARM; k++)
        for (int j = 0; j < k; j++)
            assert_abs_le(hypot(c.xt[2 * k] - c.xt[2 * j], c.xt[2 * k + 1] - c.xt[2 * j + 1]) -
                              hypot(c.x[2 * k] - c.x[2 * j], c.x[2 * k + 1] - c.x[2 * j + 1]),
                          1e-14);
    for (int k = 0; k < ARM; k++)
        assert_abs_le(atan2(c.xt[2 * k + 1] - c.x[2 * ARM + 1], c.xt[2 * k] - c.x[2 * ARM]) -
                          atan2(c.x[2 * k + 1] - c.x[2 * ARM + 1], c.x[2 * k] - c.x[2 * ARM]) - 0.2,
                      1e-12);
    /* second order in the step: halving it quarters the move off the tangents */
    double g2 = chain_turn_gap(&c, &rb, 0.5);
    assert_true(g1 > 0 && g2 > 0.24 * g1 && g2 < 0.26 * g1);
    /* a step that also stretches the arm keeps the linear trial point */
    for (int k = 0; k < ARM; k++)
        c.v[2 * k] += 0.05 * (c.x[2 * k] - c.x[2 * ARM]);
    assert_int_equal(relax_rigid_find(&rb, &c.H, c.x, c.v), 0);
    /* so does a step spread over the whole chain (a translation: no piece turns) */
    for (int i = 0; i < 2 * CHAIN; i++)
        c.v[i] = i % 2 ? 0.01 : 0.02;
    assert_int_equal(relax_rigid_find(&rb, &c.H, c.x, c.v), 0);
}

/* Same parameters, same bytes, whatever the number of threads. */
static void test_threads(void **state)
{
    (void)state;
    hard_case c = {"dipole W=16",      16, 0.25, 1e-3, 0.061, 0.01, MOTOR_DIPOLE, 0,
                   MOTOR_SPAN_SEGMENT, 1};
    net *n = build(&c);
    const int N2 = 2 * n->n_nodes;
    double *x1 = malloc(sizeof(double) * N2), *x2 = malloc(sizeof(double) * N2);
    omp_set_num_threads(1);
    relax_report r1 = relax_net(n, "trust", x1);
    omp_set_num_threads(2);
    relax_report r2 = relax_net(n, "trust", x2);
    assert_int_equal(r1.status, RELAX_CONVERGED);
    assert_int_equal(r2.status, RELAX_CONVERGED);
    assert_int_equal(r1.iterations, r2.iterations);
    assert_memory_equal(x1, x2, sizeof(double) * N2);
    assert_memory_equal(&r1.energy, &r2.energy, sizeof r1.energy);
    free(x1);
    free(x2);
    net_free(n);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hard_cases),
        cmocka_unit_test(test_retract_second_order),
        cmocka_unit_test(test_bond_retract),
        cmocka_unit_test(test_rigid_turn),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
