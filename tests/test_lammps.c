/* test_lammps.c - the peer test: export networks with export_lammps, evaluate them
 * with LAMMPS (`lmp`, Debian package lammps, `run 0`) and compare LAMMPS's potential energy
 * and xy pressure with motornet's energy and stress: pe = E, -pxy = sigma (2D: LAMMPS divides
 * the virial by the area Lx Ly), relative difference <= 1e-9. Without lmp the test fails
 * (`make deps` installs it). Also: the image flags in the data file, a sheared box whose tilt
 * needs reducing, a hand-built folded dipole motor (the table's documented accuracy), and
 * the error paths. */
#include "testutil.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <string.h>
#include <unistd.h>

#include "energy.h"
#include "export.h"
#include "net.h"

#define PEER_TOL 1e-9

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "%s/motornet_lammps_XXXXXX",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static net *build_span(int W, double rho_m, double f0, motor_model motor, motor_span span)
{
    net_params p;
    net_params_default(&p);
    p.W = W;
    p.span = span;
    p.Q = 0.25;
    p.kappa = 1e-3;
    p.rho_m = rho_m;
    p.f0 = f0;
    p.motor = motor;
    p.seed = 7;
    char err[256];
    net *n = net_build(&p, err, sizeof err);
    if (!n)
        print_error("net_build: %s\n", err);
    assert_non_null(n);
    return n;
}

static net *build(double rho_m, double f0, motor_model motor)
{
    return build_span(16, rho_m, f0, motor, MOTOR_SPAN_SEGMENT);
}

typedef struct {
    double pe, pxy;
} lmp_out;

/* Runs lmp on path.in; fails the test if lmp is missing or prints no result line. */
static lmp_out run_lammps(const char *path)
{
    if (system("command -v lmp >/dev/null 2>&1") != 0) {
        print_error("lmp not found: the peer test needs LAMMPS (`make deps` installs the "
                    "Debian package lammps)\n");
        fail();
    }
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "OMP_NUM_THREADS=1 lmp -nocite -log none -in '%s.in' 2>&1", path);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    char line[4096], tail[8][4096];
    int nl = 0, found = 0;
    lmp_out o = {NAN, NAN};
    while (fgets(line, sizeof line, p)) {
        snprintf(tail[nl++ % 8], sizeof tail[0], "%s", line);
        if (sscanf(line, "MOTORNET_LAMMPS pe %lf pxy %lf", &o.pe, &o.pxy) == 2)
            found = 1;
    }
    int st = pclose(p);
    if (!found || st != 0) {
        print_error("lmp on %s.in (status %d) printed no result; last lines:\n", path, st);
        for (int k = nl > 8 ? nl - 8 : 0; k < nl; k++)
            print_error("  %s", tail[k % 8]);
        fail();
    }
    return o;
}

static double rel(double got, double want)
{
    return fabs(got - want) / fabs(want);
}

/* Exports (n, pos, gamma), runs LAMMPS, asserts agreement with energy_eval to tol and prints
 * the measured relative differences. */
static void peer_check(const net *n, const double *pos, double gamma, const char *name, double tol)
{
    char path[512], err[512];
    snprintf(path, sizeof path, "%s/%s.data", tmpdir, name);
    if (export_lammps(n, pos, gamma, path, err, sizeof err) != 0) {
        print_error("export_lammps: %s\n", err);
        fail();
    }
    energy_parts e;
    energy_eval(n, pos, gamma, &e, NULL);
    lmp_out o = run_lammps(path);
    print_message("%-22s E = %.17g  LAMMPS pe = %.17g  rel %.2e | sigma = %.17g  -pxy = "
                  "%.17g  rel %.2e\n",
                  name, e.total, o.pe, rel(o.pe, e.total), e.sigma, -o.pxy, rel(-o.pxy, e.sigma));
    assert_rel(o.pe, e.total, tol);
    assert_rel(-o.pxy, e.sigma, tol);
}

/* The seeded state (amp 1e-3) and a strongly perturbed one (extra Gaussian 0.05 l0). */
static void two_states(const net *n, const char *name)
{
    const double gamma = 0.02;
    double *pos = malloc(sizeof(double) * 2 * n->n_nodes);
    assert_non_null(pos);
    net_initial_state(n, gamma, 1e-3, pos);
    char nm[64];
    snprintf(nm, sizeof nm, "%s_seeded", name);
    peer_check(n, pos, gamma, nm, PEER_TOL);

    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 12345);
    for (int i = 0; i < 2 * n->n_nodes; i++)
        pos[i] += gsl_ran_gaussian(r, 0.05);
    gsl_rng_free(r);
    snprintf(nm, sizeof nm, "%s_perturbed", name);
    peer_check(n, pos, gamma, nm, PEER_TOL);
    free(pos);
}

static void test_passive(void **state)
{
    (void)state;
    net *n = build(0, 0, MOTOR_DIPOLE);
    assert_int_equal(n->n_motors, 0);
    two_states(n, "passive");
    net_free(n);
}

static void test_dipole(void **state)
{
    (void)state;
    net *n = build(0.061, 0.01, MOTOR_DIPOLE);
    assert_true(n->n_motors > 0);
    two_states(n, "dipole");
    net_free(n);
}

static void test_restlength(void **state)
{
    (void)state;
    net *n = build(0.061, 0.01, MOTOR_RESTLENGTH);
    assert_true(n->n_motors > 0);
    two_states(n, "restlength");
    net_free(n);
}

/* Strand motors (W = 24, so that every strand is shorter than half the box and its motor
 * bond is LAMMPS's closest image): a dipole strand is one table bond between its two
 * crosslinks, a restlength strand's bonds are type 2; seeded, perturbed and strongly sheared
 * (tilt reduced). */
static void test_strands(void **state)
{
    (void)state;
    for (int model = 0; model < 2; model++) {
        motor_model mm = model ? MOTOR_RESTLENGTH : MOTOR_DIPOLE;
        net *n = build_span(24, 0.1, 0.02, mm, MOTOR_SPAN_STRAND);
        int longer = 0;
        for (int m = 0; m < n->n_motors; m++)
            longer += n->motor_len[m] > 1;
        print_message("%s strands: %d motors, %d longer than one segment, mean %.3f l0\n",
                      model ? "restlength" : "dipole", n->n_motors, longer,
                      net_motor_length_mean(n));
        assert_true(longer >= 5);
        two_states(n, model ? "restlength_strand" : "dipole_strand");
        double *pos = malloc(sizeof(double) * 2 * n->n_nodes);
        net_initial_state(n, 0.6, 1e-3, pos);
        peer_check(n, pos, 0.6, model ? "restlength_strand_g0.6" : "dipole_strand_g0.6", PEER_TOL);
        free(pos);
        net_free(n);
    }
}

/* gamma Ly > Lx/2: LAMMPS refuses the tilt, the export reduces it by Lx (the same lattice of
 * images); energies and stress are unchanged. */
static void test_large_tilt(void **state)
{
    (void)state;
    net *n = build(0.061, 0.01, MOTOR_DIPOLE);
    const double gamma = 0.75; /* gamma Ly = 10.4 > Lx/2 = 8 */
    double *pos = malloc(sizeof(double) * 2 * n->n_nodes);
    net_initial_state(n, gamma, 1e-3, pos);
    peer_check(n, pos, gamma, "dipole_gamma0.75", PEER_TOL);
    free(pos);
    net_free(n);
}

/* Reads the data file's atoms and checks the image flags: unwrapped positions differ from
 * motornet's by box vectors, and every bond but those closing loops around the torus is the
 * plain difference of unwrapped positions. */
static void test_image_flags(void **state)
{
    (void)state;
    net *n = build(0.061, 0.01, MOTOR_DIPOLE);
    const double gamma = 0.02;
    double *pos = malloc(sizeof(double) * 2 * n->n_nodes);
    double *u = malloc(sizeof(double) * 2 * n->n_nodes);
    net_initial_state(n, gamma, 1e-3, pos);
    char path[512], err[512], line[512];
    snprintf(path, sizeof path, "%s/images.data", tmpdir);
    assert_int_equal(export_lammps(n, pos, gamma, path, err, sizeof err), 0);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    double xy = NAN, Lx = n->Lx, Ly = n->Ly;
    int in_atoms = 0, read = 0;
    while (fgets(line, sizeof line, f)) {
        double a, b, c;
        if (sscanf(line, "%lf %lf %lf xy xz yz", &a, &b, &c) == 3 && strstr(line, "xy xz yz"))
            xy = a;
        if (!strncmp(line, "Atoms", 5)) {
            in_atoms = 1;
            continue;
        }
        if (in_atoms && !strncmp(line, "Bonds", 5))
            break;
        int id, mol, type, ix, iy, iz;
        double x, y, z;
        if (in_atoms && sscanf(line, "%d %d %d %lf %lf %lf %d %d %d", &id, &mol, &type, &x, &y, &z,
                               &ix, &iy, &iz) == 9) {
            assert_true(id >= 1 && id <= n->n_nodes);
            assert_int_equal(mol, n->node_fil[id - 1] + 1);
            assert_int_equal(type, 1);
            assert_true(y >= 0 && y < Ly);
            double sx = x - xy * y / Ly; /* inside the triclinic cell */
            assert_true(sx >= -1e-12 && sx < Lx + 1e-12);
            u[2 * (id - 1)] = x + ix * Lx + iy * xy;
            u[2 * (id - 1) + 1] = y + iy * Ly;
            read++;
        }
    }
    fclose(f);
    assert_int_equal(read, n->n_nodes);
    assert_rel(xy, gamma * Ly, 1e-15);
    /* unwrapped - motornet = integer box vectors */
    for (int i = 0; i < n->n_nodes; i++) {
        double ky = (u[2 * i + 1] - pos[2 * i + 1]) / Ly;
        double kx = (u[2 * i] - pos[2 * i] - round(ky) * xy) / Lx;
        assert_abs_le(ky - round(ky), 1e-9);
        assert_abs_le(kx - round(kx), 1e-9);
    }
    int broken = 0;
    for (int b = 0; b < n->n_bonds; b++) {
        int a = n->bond_a[b], c = n->bond_c[b];
        double dx = pos[2 * c] - pos[2 * a] + n->bond_nx[b] * Lx + n->bond_ny[b] * gamma * Ly;
        double dy = pos[2 * c + 1] - pos[2 * a + 1] + n->bond_ny[b] * Ly;
        double ex = u[2 * c] - u[2 * a] - dx, ey = u[2 * c + 1] - u[2 * a + 1] - dy;
        if (hypot(ex, ey) > 1e-9)
            broken++;
    }
    /* Loops winding around the torus need at least one "broken" bond each; a breadth-first
     * tree leaves of the order of the box perimeter in bonds, far fewer than all. */
    print_message("image flags: %d of %d bonds not continuous in unwrapped coordinates\n", broken,
                  n->n_bonds);
    assert_true(broken > 0 && broken < n->n_bonds / 5);
    free(pos);
    free(u);
    net_free(n);
}

/* A hand-built segment of two bonds with a dipole motor between its ends, folded to r ~ eps
 * and open: the tabulated motor bond against energy_eval. The table's spline error is
 * largest at r ~ eps (measured 1.1e-10 f0 with h = 2^-16, docs/LAMMPS.md) and ~1e-16 f0 at
 * an open motor. */
static void test_folded_motor(void **state)
{
    (void)state;
    const double L = 8;
    net *n = net_alloc(3, 2, 1, 1);
    assert_non_null(n);
    n->W = 8;
    n->n_sub = 2;
    n->Lx = L;
    n->Ly = L * sqrt(3) / 2;
    n->mu = 1;
    n->kappa = 1e-3;
    n->s = 0.5;
    n->f0 = 0.01;
    n->motor_eps = 1e-4;
    n->motor = MOTOR_DIPOLE;
    n->n_filaments = 1;
    for (int b = 0; b < 2; b++) {
        n->bond_a[b] = b;
        n->bond_c[b] = b + 1;
        n->bond_rest[b] = 0.5;
    }
    n->tri_b1[0] = 0;
    n->tri_b2[0] = 1;
    n->is_crosslink[0] = n->is_crosslink[2] = 1;
    assert_int_equal(net_strands_find(n), 0);
    assert_int_equal(n->n_strands, 1);
    net_motor_place(n, 0, 0); /* the motor from node 0 to node 2 */
    assert_int_equal(n->motor_i[0], 0);
    assert_int_equal(n->motor_j[0], 2);
    const double rs[] = {0.0, 3e-5, 1e-4, 2.5e-4, 1e-3, 0.3, 0.9};
    double worst_e = 0, worst_s = 0;
    for (size_t k = 0; k < sizeof rs / sizeof rs[0]; k++) {
        /* a hinge: ends at distance r (along x, tilted for a non-zero xy stress) */
        double r = rs[k], th = 0.3, cx = 4, cy = 3;
        double pos[6];
        double h = sqrt(fmax(0.25 - r * r / 4, 0));
        pos[0] = cx - r / 2 * cos(th);
        pos[1] = cy - r / 2 * sin(th);
        pos[4] = cx + r / 2 * cos(th);
        pos[5] = cy + r / 2 * sin(th);
        pos[2] = cx - h * sin(th) + 0.01;
        pos[3] = cy + h * cos(th);
        char name[64], path[512], err[512];
        snprintf(name, sizeof name, "folded_%zu", k);
        snprintf(path, sizeof path, "%s/%s.data", tmpdir, name);
        assert_int_equal(export_lammps(n, pos, 0.01, path, err, sizeof err), 0);
        energy_parts e;
        energy_eval(n, pos, 0.01, &e, NULL);
        lmp_out o = run_lammps(path);
        double de = fabs(o.pe - e.total), ds = fabs(-o.pxy - e.sigma) * net_area(n);
        print_message("folded motor r = %-8g E = %.17g rel %.2e  (abs %.2e = %.2e f0) | "
                      "A sigma abs diff %.2e\n",
                      r, e.total, de / e.total, de, de / n->f0, ds);
        worst_e = fmax(worst_e, de / n->f0);
        /* at r = 0 exactly LAMMPS's bond force F(r)/r is 0/0 (NaN pxy): skip the stress */
        if (r > 0) {
            assert_false(isnan(o.pxy));
            worst_s = fmax(worst_s, ds / n->f0);
        }
    }
    /* documented bound: <= 1e-9 f0 in the energy and in A sigma, per folded motor */
    assert_true(worst_e <= 1e-9);
    assert_true(worst_s <= 1e-9);
    net_free(n);
}

static void test_errors(void **state)
{
    (void)state;
    net *n = build(0, 0, MOTOR_DIPOLE);
    double *pos = malloc(sizeof(double) * 2 * n->n_nodes);
    net_initial_state(n, 0, 1e-3, pos);
    char err[512] = "";
    assert_int_equal(export_lammps(n, pos, 0, "/nonexistent-dir/x.data", err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent-dir/x.data"));
    char path[512];
    snprintf(path, sizeof path, "%s/with space.data", tmpdir);
    assert_int_equal(export_lammps(n, pos, 0, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "with space"));
    pos[3] = NAN;
    snprintf(path, sizeof path, "%s/nan.data", tmpdir);
    assert_int_equal(export_lammps(n, pos, 0, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "not finite"));
    free(pos);
    net_free(n);

    net_params p;
    net_params_default(&p);
    p.W = 7;
    assert_int_equal(export_lammps_realization(&p, 0, 1e-3, path, err, sizeof err), -1);
    assert_true(strlen(err) > 0);
}

/* The --no-relax plumbing: the same files as export_lammps on net_initial_state. */
static void test_realization(void **state)
{
    (void)state;
    net_params p;
    net_params_default(&p);
    p.rho_m = 0.061;
    p.f0 = 0.01;
    p.seed = 7;
    char path[512], err[512];
    snprintf(path, sizeof path, "%s/realization.data", tmpdir);
    assert_int_equal(export_lammps_realization(&p, 0.02, 1e-3, path, err, sizeof err), 0);
    net *n = net_build(&p, err, sizeof err);
    assert_non_null(n);
    double *pos = malloc(sizeof(double) * 2 * n->n_nodes);
    net_initial_state(n, 0.02, 1e-3, pos);
    energy_parts e;
    energy_eval(n, pos, 0.02, &e, NULL);
    lmp_out o = run_lammps(path);
    assert_rel(o.pe, e.total, PEER_TOL);
    assert_rel(-o.pxy, e.sigma, PEER_TOL);
    free(pos);
    net_free(n);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_passive),     cmocka_unit_test(test_dipole),
        cmocka_unit_test(test_restlength),  cmocka_unit_test(test_large_tilt),
        cmocka_unit_test(test_image_flags), cmocka_unit_test(test_folded_motor),
        cmocka_unit_test(test_errors),      cmocka_unit_test(test_realization),
        cmocka_unit_test(test_strands),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
