/* test_store_retry.c - what the store does with a failed realization: the failure kind as a
 * column, the relaxer settings of every attempt, a retry under other relaxer settings on the
 * same point, and a store of schema version 6 that keeps its points and resumes without new
 * ones. */
#define STORE_TEST_DIR "/tmp/motornet_test_retry_XXXXXX"
#include "store_testutil.h"

#include <string.h>
#include <unistd.h>

#include "store.h"

/* The point W = 16, kappa = 1e-3, rho_M = 0.061, f0 = 0.01 (hash 8eecc8f5cae4c9bf) as stores
 * before version 7 wrote it: the relaxer's budget in its canonical text and settings. */
#define OLD_CANONICAL                                                                              \
    "Q=0.25;W=16;f0=0.01;fd_dgamma=0.0001;ftol=1e-09;kappa=0.001;max_iter=0;max_seconds=0;"        \
    "measure=linear;method=newton;motor=dipole;motor_eps=0.0001;n_sub=2;perturb=0.001;rho_m=0."    \
    "061;"
#define OLD_SETTINGS                                                                               \
    "{\"measure\":\"linear\",\"perturb\":0.001,\"relax\":{\"method\":\"newton\",\"ftol\":1e-09,"   \
    "\"max_iter\":0,\"max_seconds\":0},\"motor_eps\":0.0001}"
/* the job as written for that store (its points are segment points, the default then), and
 * as it keeps them now that a job with motors that names no span means strand */
#define JOB_UNNAMED "name: old\nseed: 1\nW: 16\nkappa: 1e-3\nrho_M: 0.061\nf0: 0.01\nrealizations: 2\n"
#define JOB JOB_UNNAMED "motor_span: segment\n"

/* A version-6 store of campaign 'old' (JOB): idx 0 done, idx 1 failed on the iteration cap
 * with the error text of that version. */
static void write_v6_store(const char *p)
{
    sqlite3 *db;
    assert_int_equal(sqlite3_open(p, &db), SQLITE_OK);
    for (int i = 0; i < 6; i++)
        assert_int_equal(sqlite3_exec(db, store_migrations[i].sql, NULL, NULL, NULL), SQLITE_OK);
    char sql[2048];
    snprintf(sql, sizeof sql,
             "PRAGMA application_id = %d; PRAGMA user_version = 6;"
             "INSERT INTO campaigns VALUES (1, 'old', 'x: 1', 'h', 1, 'v', 'now');"
             "INSERT INTO points (id, campaign_id, hash, W, Q, kappa, rho_m, f0, sigma_m, motor, "
             "n_sub, settings, canonical) VALUES (1, 1, '8eecc8f5cae4c9bf', 16, 0.25, 0.001, "
             "0.061, 0.01, 0.00061, 'dipole', 2, '" OLD_SETTINGS "', '" OLD_CANONICAL "');"
             "INSERT INTO realizations (id, point_id, idx, seed, status, attempts, runner) "
             "VALUES (1, 1, 0, %lld, 'done', 1, 'h:1');"
             "INSERT INTO results (realization_id, G, G0, converged) VALUES (1, 0.5, 0.25, 1);"
             "INSERT INTO realizations (id, point_id, idx, seed, status, attempts, runner, "
             "error) VALUES (2, 1, 1, %lld, 'failed', 1, 'h:1', 'over budget: relax.max_iter = "
             "5 reached (not retried: it fails the same way at every attempt; --retry-failed)');",
             STORE_APPLICATION_ID, (long long)canon_seed(1, 16, 0.25, 0),
             (long long)canon_seed(1, 16, 0.25, 1));
    assert_int_equal(sqlite3_exec(db, sql, NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(db);
}

/* Submits j and begins its run: no new point, no new realization, no twin. */
static void resubmit(store *s, const job *j, store_counts *c)
{
    char err[512];
    store_added a;
    int64_t id = 0;
    assert_int_equal(store_add_campaign(s, j, "test", &a, &id, err, sizeof err), 0);
    assert_int_equal(a.new_points, 0);
    assert_int_equal(a.new_realizations, 0);
    assert_int_equal(a.new_twins, 0);
    assert_int_equal(id, 1);
    assert_int_equal(store_run_begin(s, j, &id, err, sizeof err), 0);
    assert_int_equal(store_run_counts(s, 3, c, err, sizeof err), 0);
}

/* The old store migrates: the point takes the identity the job gives it now (the hash that
 * test_job pins), the failure's kind leaves its text for the column, its attempt gets the
 * point's relaxer settings. Resubmitted with the same budget nothing is new and nothing runs
 * (the cap would repeat); with a larger relax.max_iter nothing is new either, and the failed
 * realization is claimed again, its attempt recorded with the settings it ran with. */
static void test_old_store_retries_on_same_point(void **state)
{
    (void)state;
    char p[300], err[512];
    snprintf(p, sizeof p, "%s/v6.db", tmpdir);
    write_v6_store(p);
    store *s = NULL;
    assert_int_equal(store_open(p, STORE_READWRITE, &s, err, sizeof err), 0);
    assert_int_equal(q1(s, "SELECT count(*) FROM points WHERE hash = 'b5a4fad91c7308a6' AND "
                           "instr(canonical, 'max_iter') = 0 AND settings = '{\"measure\":"
                           "\"linear\",\"perturb\":0.001,\"relax\":{\"ftol\":1e-09},"
                           "\"motor_eps\":0.0001}'"),
                     1);
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations WHERE id = 2 AND failure = "
                           "'repeats' AND error = 'over budget: relax.max_iter = 5 reached'"),
                     1);
    /* the old store's relaxer was newton, the default of its time, without the stopping rule
     * on G (g_rtol 0: the JSON of its attempts has no g_rtol) */
    job *same = load(JOB "relax: {method: newton, g_rtol: 0}\n"),
        *larger = load(JOB "relax: {method: newton, g_rtol: 0, max_iter: 20000}\n");
    assert_int_equal(q1(s, "SELECT count(DISTINCT relax) FROM realizations"), 1);
    char sql[600];
    snprintf(sql, sizeof sql, "SELECT count(*) FROM realizations WHERE relax = '%s'",
             same->points[0].relax);
    assert_int_equal(q1(s, sql), 2);

    /* without motor_span it would make strand points beside the segment ones: refused, unchanged */
    job *unnamed = load(JOB_UNNAMED "relax: {method: newton}\n");
    store_added a;
    int64_t id = 0;
    assert_int_equal(store_add_campaign(s, unnamed, "test", &a, &id, err, sizeof err),
                     STORE_CONFLICT);
    assert_non_null(strstr(err, "has 1 point with motor_span segment"));
    assert_non_null(strstr(err, "add 'motor_span: segment' to t.yaml to keep the campaign"));
    assert_int_equal(q1(s, "SELECT count(*) FROM points"), 1);
    assert_int_equal(q1(s, "SELECT count(*) FROM submissions"), 0);
    job_free(unnamed);

    store_counts c;
    store_task t;
    resubmit(s, same, &c);
    assert_int_equal(c.done, 1);
    assert_int_equal(c.exhausted, 1);
    assert_int_equal(c.exhausted_kind[STORE_FAILED_REPEATS], 1);
    assert_int_equal(c.other_relax, 0);
    assert_int_equal(store_claim(s, 3, "me:1", &t, err, sizeof err), 0);

    resubmit(s, larger, &c);
    assert_int_equal(c.exhausted, 0);
    assert_int_equal(c.other_relax, 1);
    assert_int_equal(store_claim(s, 3, "me:1", &t, err, sizeof err), 1);
    assert_int_equal(t.idx, 1);
    assert_int_equal(t.was_failed, 1);
    assert_int_equal(store_fail(s, &t, STORE_FAILED_REPEATS, "cap again", 0.5, err, sizeof err), 0);
    assert_int_equal(store_run_counts(s, 3, &c, err, sizeof err), 0);
    assert_int_equal(c.exhausted_kind[STORE_FAILED_REPEATS], 1);
    assert_int_equal(store_claim(s, 3, "me:1", &t, err, sizeof err), 0);
    snprintf(sql, sizeof sql,
             "SELECT count(*) FROM attempts WHERE realization_id = 2 AND attempt = 2 AND "
             "status = 'failed' AND failure = 'repeats' AND error = 'cap again' AND relax = '%s'",
             larger->points[0].relax);
    assert_int_equal(q1(s, sql), 1);
    store_close(s);
    job_free(same);
    job_free(larger);
}

/* Each kind as the claims see it: a parameter error never again, whatever the settings; a
 * 'retry' one while attempts are left; a 'repeats' one only under --retry-failed (each once,
 * not the runner's own) or other relaxer settings. The column refuses other kinds. */
static void test_failure_kinds(void **state)
{
    (void)state;
    char p[300], err[512];
    snprintf(p, sizeof p, "%s/kinds.db", tmpdir);
    store *s = NULL;
    assert_int_equal(store_open(p, STORE_READWRITE, &s, err, sizeof err), 0);
    job *j = load("name: k\nW: 16\nf0: [0, 0.01, 0.02]\nrealizations: 1\n");
    job *other = load("name: k\nW: 16\nf0: [0, 0.01, 0.02]\nrealizations: 1\n"
                      "relax: {method: newton}\n"); /* not the default trust */
    int64_t ids[3];
    store_added a;
    store_counts c;
    assert_int_equal(store_add_campaign(s, j, "test", &a, ids, err, sizeof err), 0);
    assert_int_equal(store_run_begin(s, j, ids, err, sizeof err), 0);
    const int kinds[3] = {STORE_FAILED_PARAMETER, STORE_FAILED_RETRY, STORE_FAILED_REPEATS};
    for (int k = 0; k < 3; k++) {
        store_task t;
        assert_int_equal(store_claim(s, 2, "a:1", &t, err, sizeof err), 1);
        assert_int_equal(store_fail(s, &t, kinds[t.point_index], "x", 0.1, err, sizeof err), 0);
    }
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations r JOIN points p ON p.id = "
                           "r.point_id WHERE (p.f0 = 0 AND r.failure = 'parameter') OR (p.f0 = "
                           "0.01 AND r.failure = 'retry') OR (p.f0 = 0.02 AND r.failure = "
                           "'repeats')"),
                     3);
    assert_int_equal(store_run_counts(s, 2, &c, err, sizeof err), 0);
    assert_int_equal(c.exhausted, 2); /* the parameter error and the repeating one */
    store_task t;
    assert_int_equal(store_claim(s, 2, "a:1", &t, err, sizeof err), 1);
    assert_int_equal(t.point_index, 1); /* the 'retry' one, attempt 2 of 2 */
    assert_int_equal(store_fail(s, &t, STORE_FAILED_RETRY, "x", 0.1, err, sizeof err), 0);
    assert_int_equal(store_claim(s, 2, "a:1", &t, err, sizeof err), 0);
    store_run_retry_repeats(s, 1);
    assert_int_equal(store_claim(s, 2, "a:1", &t, err, sizeof err), 0); /* its own failure */
    assert_int_equal(store_claim(s, 2, "b:2", &t, err, sizeof err), 1);
    assert_int_equal(t.point_index, 2);
    assert_int_equal(store_release(s, &t, err, sizeof err), 0);
    /* other relaxer settings: every one but the parameter error, attempts or not */
    assert_int_equal(store_run_begin(s, other, ids, err, sizeof err), 0);
    assert_int_equal(store_run_counts(s, 2, &c, err, sizeof err), 0);
    assert_int_equal(c.exhausted, 1);
    assert_int_equal(c.exhausted_kind[STORE_FAILED_PARAMETER], 1);
    int seen = 0;
    while (store_claim(s, 2, "c:3", &t, err, sizeof err) == 1) {
        assert_int_not_equal(t.point_index, 0);
        seen++;
        assert_int_equal(store_fail(s, &t, STORE_FAILED_REPEATS, "y", 0.1, err, sizeof err), 0);
    }
    assert_int_equal(seen, 2);
    assert_int_not_equal(
        sqlite3_exec(store_db(s), "UPDATE realizations SET failure = 'bad'", NULL, NULL, NULL),
        SQLITE_OK);
    store_close(s);
    job_free(j);
    job_free(other);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_old_store_retries_on_same_point),
        cmocka_unit_test(test_failure_kinds),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
