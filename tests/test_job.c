/* test_job.c - the job loader: grid expansion (lists, ranges, zip), canonical texts and
 * hashes, realization seeds, and every file of tests/bad_jobs with its exact message. Run from
 * the repository root. */
#include "job_checks.h"

#include <math.h>
#include <dirent.h>
#include <string.h>

#include "job.h"

static void test_lists(void **state)
{
    (void)state;
    job *j = load("name: lists\nW: 16\nkappa: [1e-3, 1e-2]\nf0: [0, 0.01, 0.02]\n"
                  "realizations: 3\nseed: 7\n");
    assert_string_equal(j->name, "lists");
    assert_int_equal(j->seed, 7);
    assert_int_equal(j->realizations, 3);
    assert_int_equal(j->n_points, 6);
    assert_int_equal(job_total(j), 18);
    /* kappa outer, f0 inner (the last axis varies fastest) */
    const double kappa[] = {1e-3, 1e-3, 1e-3, 1e-2, 1e-2, 1e-2};
    const double f0[] = {0, 0.01, 0.02, 0, 0.01, 0.02};
    for (int i = 0; i < 6; i++) {
        assert_true(j->points[i].p.net.kappa == kappa[i]);
        assert_true(j->points[i].p.net.f0 == f0[i]);
        assert_int_equal(j->points[i].p.net.W, 16);
    }
    /* all hashes distinct */
    for (int a = 0; a < 6; a++)
        for (int b = 0; b < a; b++)
            assert_string_not_equal(j->points[a].hash, j->points[b].hash);
    job_free(j);
}

/* realizations as a mapping: the rule's values, batch defaulting to min, the bounds of the
 * grid; the same points (hashes) as a fixed count, so the two share realizations. */
static void test_adaptive_rule(void **state)
{
    (void)state;
    job *a = load("W: 16\nf0: [0, 0.02]\nrealizations: {min: 4, max: 32, target: 0.05, of: "
                  "sigma_c}\nmeasure: [linear, ramp]\n");
    assert_int_equal(a->rule.adaptive, 1);
    assert_int_equal(a->rule.min, 4);
    assert_int_equal(a->rule.max, 32);
    assert_int_equal(a->rule.batch, 4);
    assert_true(a->rule.target == 0.05);
    assert_int_equal(a->rule.of, JOB_OF_SIGMA_C);
    assert_string_equal(job_of_names[a->rule.of], "sigma_c");
    assert_int_equal(a->realizations, 32);
    assert_int_equal(job_total(a), 64);
    assert_int_equal(job_total_min(a), 8);
    job *b = load("W: 16\nf0: [0, 0.02]\nrealizations:\n  min: 2\n  max: 3\n  target: 1e-3\n"
                  "  of: G\n  batch: 1\nmeasure: [linear, ramp]\n");
    assert_int_equal(b->rule.batch, 1);
    assert_int_equal(b->rule.of, JOB_OF_G);
    /* a top-up rule: no target (INFINITY), batches of 1, and its clause says so */
    job *t = load("W: 16\nf0: [0, 0.02]\nrealizations: {min: 8, max: 12}\nmeasure: [ramp]\n");
    assert_int_equal(t->rule.adaptive, 1);
    assert_int_equal(t->rule.batch, 1);
    assert_true(isinf(t->rule.target));
    char until[128];
    job_rule_until(&t->rule, until, sizeof until);
    assert_string_equal(until, "8 are done (a failed realization is replaced by the next seed)");
    job_rule_until(&b->rule, until, sizeof until);
    assert_string_equal(until, "the relative standard error of the mean of G <= 0.001");
    job *f = load("W: 16\nf0: [0, 0.02]\nrealizations: 8\nmeasure: [linear, ramp]\n");
    assert_int_equal(f->rule.adaptive, 0);
    assert_int_equal(f->rule.min, 8);
    assert_int_equal(f->rule.max, 8);
    assert_int_equal(f->rule.batch, 8);
    for (int i = 0; i < 2; i++) {
        assert_string_equal(a->points[i].hash, f->points[i].hash);
        assert_string_equal(b->points[i].hash, f->points[i].hash);
    }
    job_free(a);
    job_free(b);
    job_free(t);
    job_free(f);
}

static void test_defaults_and_name(void **state)
{
    (void)state;
    realize_params d;
    realize_params_default(&d);
    job *j = load("kappa: 0.01\n");
    assert_string_equal(j->name, "t"); /* the file's base name */
    assert_int_equal(j->n_points, 1);
    assert_int_equal(j->realizations, 1);
    assert_int_equal(j->points[0].p.net.W, d.net.W);
    assert_true(j->points[0].p.net.Q == d.net.Q);
    assert_true(j->points[0].p.net.kappa == 0.01);
    assert_int_equal(j->points[0].p.net.n_sub, d.net.n_sub);
    assert_int_equal(j->points[0].p.measure, MEASURE_LINEAR);
    job_free(j);
}

static void test_ranges(void **state)
{
    (void)state;
    job *j = load("kappa: {logspace: [1e-5, 1e-1, 5]}\n");
    const double want[] = {1e-5, 1e-4, 1e-3, 1e-2, 1e-1};
    assert_int_equal(j->n_points, 5);
    for (int i = 0; i < 5; i++)
        assert_true(j->points[i].p.net.kappa == want[i]); /* exactly the written decimals */
    job_free(j);
    j = load("f0: {linspace: [0, 0.02, 5]}\nW: {linspace: [8, 32, 4]}\n");
    const double f0[] = {0, 0.005, 0.01, 0.015, 0.02};
    const int W[] = {8, 16, 24, 32};
    assert_int_equal(j->n_points, 20);
    for (int i = 0; i < 20; i++) {
        assert_int_equal(j->points[i].p.net.W, W[i / 5]);
        assert_true(j->points[i].p.net.f0 == f0[i % 5]);
    }
    job_free(j);
    j = load("rho_M: {logspace: [0.061, 0.061, 1]}\n");
    assert_int_equal(j->n_points, 1);
    assert_true(j->points[0].p.net.rho_m == 0.061);
    job_free(j);
}

static void test_zip(void **state)
{
    (void)state;
    job *j = load("kappa: [1e-3, 1e-2, 1e-1]\nf0: [0.008, 0.08, 0.8]\nrho_M: [0, 0.061]\n"
                  "motor: [dipole, restlength]\nzip: [[kappa, f0]]\nrealizations: 2\n");
    assert_int_equal(j->n_points, 3 * 2 * 2);
    for (int i = 0; i < j->n_points; i++) {
        const net_params *n = &j->points[i].p.net;
        assert_true(n->f0 == 8 * n->kappa || fabs(n->f0 - 8 * n->kappa) < 1e-15);
    }
    /* order: kappa/f0 group (at kappa's place), rho_M, motor */
    assert_true(j->points[0].p.net.kappa == 1e-3 && j->points[0].p.net.rho_m == 0 &&
                j->points[0].p.net.motor == MOTOR_DIPOLE);
    assert_true(j->points[1].p.net.motor == MOTOR_RESTLENGTH);
    assert_true(j->points[2].p.net.rho_m == 0.061);
    assert_true(j->points[4].p.net.kappa == 1e-2 && j->points[4].p.net.f0 == 0.08);
    job_free(j);
    /* two groups */
    j = load("kappa: [1e-3, 1e-2]\nf0: [0, 0.01]\nQ: [0.2, 0.3]\nrho_M: [0.05, 0.1]\n"
             "zip: [[kappa, f0], [Q, rho_M]]\n");
    assert_int_equal(j->n_points, 4);
    job_free(j);
}

static void test_settings(void **state)
{
    (void)state;
    job *j =
        load("measure: [sigma_c, nonaffine]\nramp: {min: 0.01, max: 2, steps: 30, spacing: lin}\n"
             "preset: fast\nrelax: {ftol: 1e-9, max_iter: 500}\nperturb: 0.002\n");
    const realize_params *p = &j->points[0].p;
    assert_int_equal(p->measure, MEASURE_LINEAR | MEASURE_RAMP | MEASURE_NONAFFINE);
    assert_true(p->ramp_min == 0.01 && p->ramp_max == 2 && p->ramp_steps == 30 && !p->ramp_log);
    assert_true(p->ftol == 1e-9); /* relax overrides the preset */
    assert_int_equal(p->max_iter, 500);
    assert_true(p->perturb == 0.002);
    assert_non_null(strstr(j->points[0].settings, "\"ramp\":{\"min\":0.01,\"max\":2,\"steps\":30"));
    job_free(j);
    j = load("relax: {method: cg}\npreset: fast\n");
    p = &j->points[0].p;
    /* the preset (docs/ACCURACY.md), whatever the key order, then relax on top of it */
    assert_true(p->ftol == 1e-8 && p->max_iter == 0 && p->fd_dgamma == 0);
    assert_string_equal(p->method, "cg");
    job_free(j);
}

/* The relaxer's budget (method, max_iter, max_seconds, fallback, g_rtol) is not part of a
 * point: every budget gives the same canonical text, hash and settings, and only the relax
 * JSON of its attempts tells them apart; the tolerance is part of it. */
static void test_budget_not_identity(void **state)
{
    (void)state;
    job *a = load("W: 16\nrelax: {method: trust}\n");
    job *b = load("W: 16\nrelax: {method: trust, fallback: newton}\n");
    job *c = load("W: 16\nrelax: {fallback: none, method: cg, max_iter: 20000, max_seconds: 60, "
                  "g_rtol: 1e-5}\n");
    job *d = load("W: 16\nrelax: {method: trust, ftol: 1e-7}\n");
    assert_int_equal(a->points[0].p.fallback, 1);
    assert_int_equal(c->points[0].p.fallback, 0);
    for (int k = 0; k < 2; k++) {
        const job_point *x = &(k ? c : b)->points[0];
        assert_string_equal(a->points[0].hash, x->hash);
        assert_string_equal(a->points[0].canon, x->canon);
        assert_string_equal(a->points[0].settings, x->settings);
    }
    for (int i = 0; canon_budget_keys[i]; i++)
        assert_null(strstr(c->points[0].canon, canon_budget_keys[i]));
    assert_string_equal(a->points[0].relax,
                        "{\"method\":\"trust\",\"max_iter\":0,\"max_seconds\":0,\"fallback\":\"newton\","
                        "\"g_rtol\":0.0001}");
    assert_string_equal(a->points[0].relax, b->points[0].relax);
    assert_string_equal(c->points[0].relax,
                        "{\"method\":\"cg\",\"max_iter\":20000,\"max_seconds\":6e+01,\"fallback\":\"none\","
                        "\"g_rtol\":1e-05}");
    assert_string_not_equal(a->points[0].hash, d->points[0].hash);
    /* the canonical text of an older store loses exactly its budget keys */
    char buf[512];
    canon_identity_text("Q=0.25;W=16;fallback=none;ftol=1e-09;kappa=0.001;max_iter=0;"
                        "max_seconds=0;measure=linear;method=newton;motor=dipole;",
                        buf, sizeof buf);
    assert_string_equal(buf, "Q=0.25;W=16;ftol=1e-09;kappa=0.001;measure=linear;motor=dipole;");
    job_free(a);
    job_free(b);
    job_free(c);
    job_free(d);
}

/* f0 in multiples of kappa: each point's f0 is the multiple times its kappa, rounded to the
 * short decimal a user would write, and the points are those of the same values written out
 * (same hashes); a zip keeps working on the multiples. */
static void test_axis_in_units_of_kappa(void **state)
{
    (void)state;
    job *r = load("kappa: [1e-3, 1e-2]\nrho_M: 0.5\nf0: {times: kappa, values: [0.3, 3, 30]}\n");
    job *l = load("kappa: [1e-3, 1e-2]\nrho_M: 0.5\nf0: {times: kappa, logspace: [0.3, 30, 3]}\n");
    static const double want[6] = {0.0003, 0.003, 0.03, 0.003, 0.03, 0.3};
    assert_int_equal(r->n_points, 6);
    for (int i = 0; i < 6; i++) {
        assert_true(r->points[i].p.net.f0 == want[i]);
        assert_string_equal(r->points[i].hash, l->points[i].hash);
    }
    job *a = load("kappa: 1e-3\nrho_M: 0.5\nf0: [0.0003, 0.003, 0.03]\n");
    for (int i = 0; i < 3; i++)
        assert_string_equal(a->points[i].hash, r->points[i].hash);
    job *z = load("kappa: [1e-3, 1e-2]\nf0: {times: kappa, values: [2, 5]}\nzip: [[kappa, f0]]\n");
    assert_int_equal(z->n_points, 2);
    assert_true(z->points[0].p.net.f0 == 0.002 && z->points[1].p.net.f0 == 0.05);
    job_free(r);
    job_free(l);
    job_free(a);
    job_free(z);
}

static void test_canonical_hash_stable(void **state)
{
    (void)state;
    job *a = load("kappa: 1e-3\nf0: [0, 1e-2]\nrho_M: 0.061\nW: 16\n");
    job *b = load("W: 16\nrho_M: 6.1e-2\nf0: [0.0, 0.010]\nkappa: 0.001\nseed: 1\n");
    assert_int_equal(a->n_points, 2);
    assert_int_equal(b->n_points, 2);
    for (int i = 0; i < 2; i++) {
        assert_string_equal(a->points[i].canon, b->points[i].canon);
        assert_string_equal(a->points[i].hash, b->points[i].hash);
    }
    assert_string_not_equal(a->yaml_hash, b->yaml_hash);
    assert_non_null(strstr(a->points[0].canon, "kappa=0.001;"));
    /* keys sorted: W < f0 < kappa < ... < rho_m (strcmp order) */
    const char *c = a->points[1].canon;
    assert_true(strstr(c, "W=16;") < strstr(c, "f0=0.01;"));
    assert_true(strstr(c, "f0=0.01;") < strstr(c, "kappa=0.001;"));
    assert_true(strstr(c, "kappa=0.001;") < strstr(c, "rho_m=0.061;"));
    /* ramp settings enter the hash only when the ramp is measured */
    job *r1 = load("kappa: 1e-3\nramp: {min: 0.01, max: 1, steps: 10}\n");
    job *r2 = load("kappa: 1e-3\n");
    job *r3 = load("kappa: 1e-3\nmeasure: [linear, ramp]\n");
    assert_string_equal(r1->points[0].hash, r2->points[0].hash);
    assert_string_not_equal(r2->points[0].hash, r3->points[0].hash);
    job_free(r1);
    job_free(r2);
    job_free(r3);
    job_free(a);
    job_free(b);
}

/* The motor span axis: a list varies it like motor; a segment point keeps the canonical text
 * it had before the span existed, a strand point hashes differently and names its span.
 * Pinned: the hashes of schema version 7 (without the relaxer budget; a store's older hashes
 * 8eecc8f5cae4c9bf and 7a8fd90c2dc27d0c migrate to these, test_store). A job with motors that
 * names no span takes strand (job_span_defaulted), one without motors segment, and a stored
 * text without it still finds the segment points it made when segment was the default. */
static void test_motor_span_axis(void **state)
{
    (void)state;
    /* relax.method newton: the relaxer of that store (the default then) */
    job *a = load("W: 16\nkappa: 1e-3\nrho_M: 0.061\nf0: 0.01\nmotor: [dipole, restlength]\n"
                  "motor_span: segment\nrelax: {method: newton}\n");
    job *b = load("W: 16\nkappa: 1e-3\nrho_M: 0.061\nf0: 0.01\nmotor: [dipole, restlength]\n"
                  "motor_span: [segment, strand]\nrelax: {method: newton}\n");
    assert_int_equal(a->n_points, 2);
    assert_int_equal(b->n_points, 4);
    assert_string_equal(a->points[0].hash, "b5a4fad91c7308a6");
    assert_string_equal(a->points[1].hash, "90f0bfe5c5b51da5");
    for (int i = 0; i < 4; i++) {
        const job_point *pt = &b->points[i];
        assert_int_equal(pt->p.net.motor, i / 2 ? MOTOR_RESTLENGTH : MOTOR_DIPOLE);
        assert_int_equal(pt->p.net.span, i % 2 ? MOTOR_SPAN_STRAND : MOTOR_SPAN_SEGMENT);
        if (i % 2 == 0) {
            assert_string_equal(pt->hash, a->points[i / 2].hash);
            assert_null(strstr(pt->canon, "motor_span"));
        } else {
            assert_string_not_equal(pt->hash, a->points[i / 2].hash);
            assert_non_null(strstr(pt->canon, "motor_span=strand;"));
        }
    }
    assert_int_equal(a->points[0].p.net.span, MOTOR_SPAN_SEGMENT);
    job *c = load("motor_span: strand\n");
    assert_int_equal(c->points[0].p.net.span, MOTOR_SPAN_STRAND);
    const char *unnamed = "W: 16\nkappa: 1e-3\nrho_M: 0.061\nf0: 0.01\nmotor: [dipole, restlength]\n"
                          "relax: {method: newton}\n";
    job *d = load(unnamed);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(d->points[i].p.net.span, MOTOR_SPAN_STRAND);
        assert_string_equal(d->points[i].hash, b->points[2 * i + 1].hash);
    }
    job *e = load("W: 16\nrho_M: 0\nf0: [0, 0.01]\n");
    assert_int_equal(e->points[0].p.net.span, MOTOR_SPAN_SEGMENT);
    assert_int_equal(job_span_defaulted(d), 1);
    assert_int_equal(job_span_defaulted(a), 0);
    assert_int_equal(job_span_defaulted(c), 0);
    assert_int_equal(job_span_defaulted(e), 0);
    realize_params p;
    for (int i = 0; i < 4; i++) {
        assert_int_equal(job_point_find(&unnamed, 1, b->points[i].hash, 5, &p), 1);
        assert_int_equal(p.net.span, b->points[i].p.net.span);
        assert_true(p.net.seed == 5);
    }
    job_free(a);
    job_free(b);
    job_free(c);
    job_free(d);
    job_free(e);
}

static void test_hash_functions_pinned(void **state)
{
    (void)state;
    /* FNV-1a 64 reference values */
    assert_true(canon_fnv1a64("", 0) == 0xcbf29ce484222325ULL);
    assert_true(canon_fnv1a64("a", 1) == 0xaf63dc4c8601ec8cULL);
    assert_true(canon_fnv1a64("foobar", 6) == 0x85944171f73967e8ULL);
    char buf[40];
    assert_string_equal(canon_format_double(1e-3, buf, sizeof buf), "0.001");
    assert_string_equal(canon_format_double(0.001, buf, sizeof buf), "0.001");
    assert_string_equal(canon_format_double(1e-5, buf, sizeof buf), "1e-05");
    assert_string_equal(canon_format_double(-0.0, buf, sizeof buf), "0");
    assert_string_equal(canon_format_double(0.1 + 0.2, buf, sizeof buf), "0.30000000000000004");
    assert_string_equal(canon_format_double(16, buf, sizeof buf), "16");
    /* the seed mapping is part of the store's contract: pinned */
    assert_true(canon_seed(1, 16, 0.25, 0) == 0x54e44e08987627fdULL);
    assert_true(canon_seed(1, 16, 0.25, 0) < (1ULL << 63));
}

static void test_seeds_common_random_numbers(void **state)
{
    (void)state;
    job *j = load("W: [16, 20]\nQ: [0.2, 0.25]\nkappa: [1e-3, 1e-2]\nrho_M: [0, 0.061]\n"
                  "f0: [0, 0.01]\nmotor: [dipole, restlength]\nn_sub: [2, 3]\nseed: 42\n"
                  "realizations: 2\n");
    assert_int_equal(j->n_points, 128);
    for (int a = 0; a < j->n_points; a++)
        for (int b = 0; b < j->n_points; b++) {
            const net_params *x = &j->points[a].p.net, *y = &j->points[b].p.net;
            uint64_t sx = canon_seed(42, x->W, x->Q, 1), sy = canon_seed(42, y->W, y->Q, 1);
            if (x->W == y->W && x->Q == y->Q)
                assert_true(sx == sy);
            else
                assert_true(sx != sy);
        }
    assert_true(canon_seed(42, 16, 0.25, 0) != canon_seed(42, 16, 0.25, 1));
    assert_true(canon_seed(42, 16, 0.25, 0) != canon_seed(43, 16, 0.25, 0));
    assert_true(canon_seed(42, 16, 0.25, 0) == canon_seed(42, 16, 2.5e-1, 0));
    job_free(j);
}

static void test_force(void **state)
{
    (void)state;
    const char *big = "kappa: {logspace: [1e-5, 1e-1, 1000]}\nf0: {linspace: [0, 0.02, 200]}\n";
    job *j = NULL;
    char err[512];
    assert_int_equal(job_load_text(big, strlen(big), "big.yaml", 0, &j, err, sizeof err), -1);
    assert_null(j);
    assert_int_equal(job_load_text(big, strlen(big), "big.yaml", 1, &j, err, sizeof err), 0);
    assert_int_equal(j->n_points, 200000);
    job_free(j);
}

static int read_text(const char *path, char *buf, size_t len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    size_t n = fread(buf, 1, len - 1, f);
    fclose(f);
    buf[n] = 0;
    while (n && (buf[n - 1] == '\n' || buf[n - 1] == '\r'))
        buf[--n] = 0;
    return 0;
}

/* Each tests/bad_jobs/NAME.yaml has NAME.expect: the exact one-line message. */
static void test_bad_jobs(void **state)
{
    (void)state;
    DIR *d = opendir("tests/bad_jobs");
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        size_t l = strlen(e->d_name);
        if (l < 6 || strcmp(e->d_name + l - 5, ".yaml"))
            continue;
        char path[512], exp_path[512], want[1024], err[1024];
        snprintf(path, sizeof path, "tests/bad_jobs/%s", e->d_name);
        snprintf(exp_path, sizeof exp_path, "tests/bad_jobs/%.*s.expect", (int)(l - 5), e->d_name);
        assert_int_equal(read_text(exp_path, want, sizeof want), 0);
        job *j = (job *)1;
        int rc = job_load(path, 0, &j, err, sizeof err);
        if (rc != -1 || strcmp(err, want)) {
            print_error("%s:\n  got  '%s'\n  want '%s'\n", path, rc ? err : "(accepted)", want);
            fail();
        }
        assert_null(j);
        n++;
    }
    closedir(d);
    assert_true(n >= 15);
}

static void test_shipped_jobs_load(void **state)
{
    (void)state;
    const char *files[] = {"jobs/example.yaml", "jobs/quick.yaml"};
    for (int i = 0; i < 2; i++) {
        job *j = NULL;
        char err[512];
        if (job_load(files[i], 0, &j, err, sizeof err)) {
            print_error("%s\n", err);
            fail();
        }
        assert_true(j->n_points >= 1);
        job_free(j);
    }
    job *j = NULL;
    char err[512];
    assert_int_equal(job_load("tests/bad_jobs/no_such_file.yaml", 0, &j, err, sizeof err), -1);
    assert_string_equal(err,
                        "tests/bad_jobs/no_such_file.yaml: cannot open: No such file or directory");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lists),
        cmocka_unit_test(test_defaults_and_name),
        cmocka_unit_test(test_adaptive_rule),
        cmocka_unit_test(test_ranges),
        cmocka_unit_test(test_zip),
        cmocka_unit_test(test_settings),
        cmocka_unit_test(test_canonical_hash_stable),
        cmocka_unit_test(test_budget_not_identity),
        cmocka_unit_test(test_axis_in_units_of_kappa),
        cmocka_unit_test(test_hash_functions_pinned),
        cmocka_unit_test(test_motor_span_axis),
        cmocka_unit_test(test_seeds_common_random_numbers),
        cmocka_unit_test(test_force),
        cmocka_unit_test(test_bad_jobs),
        cmocka_unit_test(test_shipped_jobs_load),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
