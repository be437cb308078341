/* test_api.c - the library's entry points (motornet_api.h) called the way the Python package
 * calls them (options as "--key=value" texts, a view of the result, stored job texts): the view
 * holds realize_run's own arrays and the JSON of the same parameters to the bit; bad options
 * give MN_EPARAM with the core's message and no result; a stored point runs with its job's
 * parameters; two threads at once give the bytes of one. Under ASan too (make check). */
#include "testutil.h"

#include <pthread.h>
#include <string.h>

#include "job.h"
#include "motornet_api.h"
#include "realize_cmd.h"

/* The JSON text without its run time (the last field, "wall_s": ...}). */
static void strip_wall(const char *json, char *out, size_t n)
{
    snprintf(out, n, "%s", json);
    char *w = strstr(out, "\"wall_s\"");
    assert_non_null(w);
    *w = 0;
}

static void assert_same_json(const char *a, const char *b)
{
    static char sa[1 << 16], sb[1 << 16];
    strip_wall(a, sa, sizeof sa);
    strip_wall(b, sb, sizeof sb);
    assert_string_equal(sa, sb);
}

/* The view against realize_run's result r for the same parameters p (and JSON with the
 * non-affine field when field). */
static void assert_view_is(const mn_view *v, const realize_params *p, const realize_result *r,
                           int field)
{
    assert_int_equal(v->n_nodes, r->n_nodes);
    assert_int_equal(v->n_bonds, r->n_bonds);
    assert_int_equal(v->n_motors, r->n_motors);
    assert_memory_equal(v->pos, r->pos, 2 * sizeof(double) * (size_t)r->n_nodes);
    assert_int_equal(v->n_na, r->na_field ? r->n_na : 0);
    if (v->n_na)
        assert_memory_equal(v->na_field, r->na_field, 4 * sizeof(double) * (size_t)r->n_na);
    assert_int_equal(v->n_curve, r->curve ? r->n_curve : 0);
    for (int k = 0; k < v->n_curve; k++) {
        assert_true(v->curve[5 * k] == r->curve[k].gamma);
        assert_true(v->curve[5 * k + 2] == r->curve[k].K);
    }
    int folded = 0, crosslinks = 0, len = 0;
    for (int m = 0; m < v->n_motors; m++) {
        folded += v->motor_folded[m];
        len += v->motor_len[m];
        assert_true(v->motor_i[m] >= 0 && v->motor_i[m] < v->n_nodes);
        assert_true(v->is_crosslink[v->motor_i[m]] && v->is_crosslink[v->motor_j[m]]);
    }
    for (int i = 0; i < v->n_nodes; i++)
        crosslinks += v->is_crosslink[i];
    assert_int_equal(crosslinks, r->n_crosslinks);
    if (v->n_motors) {
        assert_true((double)folded / v->n_motors == r->folded_fraction);
        assert_true((double)len / v->n_motors == r->motor_length_mean);
    }
    char *json = realize_cmd_json(p, r, field);
    assert_same_json(v->json, json);
    free(json);
}

static const char *const strand_args[] = {"--W=8",
                                          "--seed=3",
                                          "--rho-m=0.061",
                                          "--f0=0.01",
                                          "--motor-span=strand",
                                          "--measure=linear,nonaffine",
                                          "--ramp",
                                          "1e-3:1:4:log"};
#define N_STRAND_ARGS ((int)(sizeof strand_args / sizeof strand_args[0]))

static void strand_params(realize_params *p)
{
    realize_params_default(p);
    p->net.W = 8;
    p->net.seed = 3;
    p->net.rho_m = 0.061;
    p->net.f0 = 0.01;
    p->net.span = MOTOR_SPAN_STRAND;
    p->measure = MEASURE_LINEAR | MEASURE_NONAFFINE | MEASURE_RAMP;
    p->ramp_min = 1e-3, p->ramp_max = 1, p->ramp_steps = 4, p->ramp_log = 1;
}

static void test_realize_is_the_core(void **state)
{
    (void)state;
    mn_result *res = NULL;
    char err[512];
    assert_int_equal(mn_realize(N_STRAND_ARGS, strand_args, &res, err, sizeof err), MN_OK);
    mn_view v;
    mn_result_view(res, &v);
    realize_params p;
    strand_params(&p);
    realize_result r;
    assert_int_equal(realize_run(&p, &r, err, sizeof err), 0);
    assert_true(r.n_motors > 0 && r.n_na > 0 && r.n_curve == 4);
    assert_view_is(&v, &p, &r, 0);
    assert_non_null(strstr(v.json, "\"motor_span\": \"strand\""));
    realize_result_free(&r);
    mn_result_free(res);
}

typedef struct {
    const char *args[2];
    int code;
    const char *message;
} bad_case;

static void test_bad_options(void **state)
{
    (void)state;
    const bad_case bad[] = {
        {{"--W=7"}, MN_EPARAM, "W: 7 is out of range (W must be even, W >= 8)"},
        {{"--Q=1"}, MN_EPARAM, "Q: 1 is out of range (0 <= Q < 1)"},
        {{"--f0=2"}, MN_EPARAM, "f0: 2 is out of range (0 <= f0 <= 1, in units of mu)"},
        {{"--motor=x"}, MN_EPARAM, "--motor must be dipole or restlength (got 'x')"},
        {{"--ftol=0"}, MN_EPARAM, "ftol: 0 is out of range (ftol > 0)"},
        {{"--W=abc"}, MN_EPARAM, "--W: not a valid value: 'abc'"},
        {{"--kappa=nan"}, MN_EPARAM, "--kappa: not a valid value: 'nan'"},
        {{"--fo=1"}, MN_EPARAM, "unknown option '--fo' (did you mean '--f0'?)"},
        {{"--field=1"}, MN_EPARAM, "--field takes no value"},
        {{"--seed"}, MN_EPARAM, "--seed needs a value"},
        {{"--W=8", "--rho-m=5"}, MN_ERUN, NULL},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        mn_result *res = (mn_result *)&res; /* set to NULL by the call */
        char err[512] = "";
        int argc = bad[k].args[1] ? 2 : 1;
        assert_int_equal(mn_realize(argc, bad[k].args, &res, err, sizeof err), bad[k].code);
        assert_null(res);
        if (bad[k].message)
            assert_string_equal(err, bad[k].message);
        else
            assert_true(strlen(err) > 10);
    }
}

static void test_stored(void **state)
{
    (void)state;
    const char *yaml = "name: t\nW: 8\nrho_M: 0.061\nf0: [0, 0.01]\n"
                       "measure: [linear, ramp]\nramp: {min: 1e-3, max: 1, steps: 3}\n";
    job *j = NULL;
    char err[512];
    assert_int_equal(job_load_text(yaml, strlen(yaml), "t.yaml", 0, &j, err, sizeof err), 0);
    realize_params p = j->points[1].p;
    p.net.seed = 77;
    const char *texts[] = {"name: other\nW: 8\n", yaml};
    mn_result *res = NULL;
    assert_int_equal(mn_realize_stored(2, texts, j->points[1].hash, 77, 1, &res, err, sizeof err),
                     MN_OK);
    /* draw --db's measurements: no ramp, the non-affinity with field */
    p.measure = MEASURE_LINEAR | MEASURE_NONAFFINE;
    realize_result r;
    assert_int_equal(realize_run(&p, &r, err, sizeof err), 0);
    mn_view v;
    mn_result_view(res, &v);
    assert_view_is(&v, &p, &r, 1);
    assert_int_equal(v.n_curve, 0);
    assert_non_null(strstr(v.json, "\"nonaffine_field\": [["));
    realize_result_free(&r);
    mn_result_free(res);
    res = (mn_result *)&res;
    assert_int_equal(mn_realize_stored(1, texts, j->points[1].hash, 77, 0, &res, err, sizeof err),
                     MN_EPARAM);
    assert_null(res);
    assert_non_null(strstr(err, "is in none of the 1 job files"));
    job_free(j);
}

static void *run_strand(void *arg)
{
    mn_result **out = arg;
    char err[512];
    return mn_realize(N_STRAND_ARGS, strand_args, out, err, sizeof err) == MN_OK ? *out : NULL;
}

static void test_threads(void **state)
{
    (void)state;
    mn_result *res[2] = {NULL, NULL};
    pthread_t t[2];
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_create(&t[k], NULL, run_strand, &res[k]), 0);
    for (int k = 0; k < 2; k++) {
        void *got;
        assert_int_equal(pthread_join(t[k], &got), 0);
        assert_non_null(got);
    }
    mn_view a, b;
    mn_result_view(res[0], &a);
    mn_result_view(res[1], &b);
    assert_same_json(a.json, b.json);
    assert_memory_equal(a.pos, b.pos, 2 * sizeof(double) * (size_t)a.n_nodes);
    mn_result_free(res[0]);
    mn_result_free(res[1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_realize_is_the_core),
        cmocka_unit_test(test_bad_options),
        cmocka_unit_test(test_stored),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
