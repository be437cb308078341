/* test_store.c - the SQLite store: the embedded schema equals schema/NNN_*.sql files, forward
 * migration, refusal of newer, foreign and non-SQLite files (left byte-identical),
 * resubmission, claims, retries, reclaim after a dead runner, adaptive growth from crafted
 * results, the runner lock, and a full database followed by a resume. Run from the repository root.
 */
#define STORE_TEST_DIR "/tmp/motornet_test_store_XXXXXX"
#include "store_testutil.h"

#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "store.h"

static void path_of(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "%s/%s", tmpdir, name);
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    *len = fread(b, 1, (size_t)n, f);
    b[*len] = 0;
    fclose(f);
    return b;
}

static store *open_rw(const char *path)
{
    store *s = NULL;
    char err[512];
    if (store_open(path, STORE_READWRITE, &s, err, sizeof err)) {
        print_error("%s\n", err);
        fail();
    }
    return s;
}

/* A new store at path (file in the test directory), with the job of text submitted and a run
 * of it begun: what a test of the run's claims starts from. ids: the job's points. */
static store *run_begun(char *path, size_t len, const char *file, const char *text, job **j,
                        int64_t *ids)
{
    char err[512];
    path_of(path, len, file);
    store *s = open_rw(path);
    *j = load(text);
    store_added a;
    assert_int_equal(store_lock(s, err, sizeof err), 0);
    assert_int_equal(store_add_campaign(s, *j, "test", &a, ids, err, sizeof err), 0);
    assert_int_equal(store_run_begin(s, *j, ids, err, sizeof err), 0);
    return s;
}

static void test_schema_files_match(void **state)
{
    (void)state;
    assert_true(store_n_migrations >= 2);
    for (int i = 0; i < store_n_migrations; i++) {
        size_t n;
        char *text = slurp(store_migrations[i].file, &n);
        if (!text) {
            print_error("cannot read %s\n", store_migrations[i].file);
            fail();
        }
        assert_int_equal(n, strlen(store_migrations[i].sql));
        assert_memory_equal(text, store_migrations[i].sql, n);
        free(text);
    }
}

static void test_fresh(void **state)
{
    (void)state;
    char p[300];
    path_of(p, sizeof p, "fresh.db");
    store *s = open_rw(p);
    assert_int_equal(store_version(s), store_n_migrations);
    assert_int_equal(q1(s, "PRAGMA user_version"), store_n_migrations);
    assert_int_equal(q1(s, "PRAGMA application_id"), STORE_APPLICATION_ID);
    assert_int_equal(q1(s, "PRAGMA foreign_keys"), 1);
    assert_int_equal(q1(s, "SELECT count(*) FROM sqlite_schema WHERE name IN ('campaigns', "
                           "'points', 'realizations', 'results', 'curves', 'point_summary', "
                           "'curve_summary')"),
                     7);
    /* the columns users' scripts rely on */
    assert_int_equal(q1(s, "SELECT count(*) FROM (SELECT id, hash, W, Q, kappa, rho_m, f0, motor "
                           "FROM points UNION ALL SELECT id, point_id, seed, status, 0, 0, 0, 0 "
                           "FROM realizations UNION ALL SELECT realization_id, G, G0, Gamma, "
                           "sigma_c, folded_fraction, 0, 0 FROM results UNION ALL SELECT "
                           "realization_id, gamma, sigma, K, 0, 0, 0, 0 FROM curves)"),
                     0);
    store_close(s);
    /* read-only open of the same file works */
    char err[512];
    assert_int_equal(store_open(p, STORE_READ_CURRENT, &s, err, sizeof err), 0);
    store_close(s);
}

static void test_migrate_older(void **state)
{
    (void)state;
    char p[300];
    path_of(p, sizeof p, "v1.db");
    sqlite3 *db;
    assert_int_equal(sqlite3_open(p, &db), SQLITE_OK);
    assert_int_equal(sqlite3_exec(db, store_migrations[0].sql, NULL, NULL, NULL), SQLITE_OK);
    char pr[128];
    snprintf(pr, sizeof pr, "PRAGMA application_id = %d; PRAGMA user_version = 1;",
             STORE_APPLICATION_ID);
    assert_int_equal(sqlite3_exec(db, pr, NULL, NULL, NULL), SQLITE_OK);
    assert_int_equal(sqlite3_exec(db,
                                  "INSERT INTO campaigns VALUES (1, 'old', 'x: 1', 'h', 1, "
                                  "'v', 'now')",
                                  NULL, NULL, NULL),
                     SQLITE_OK);
    sqlite3_close(db);
    store *s = open_rw(p);
    assert_int_equal(store_version(s), store_n_migrations);
    assert_int_equal(q1(s, "PRAGMA user_version"), store_n_migrations);
    assert_int_equal(q1(s, "SELECT count(*) FROM campaigns WHERE name = 'old'"), 1);
    assert_int_equal(q1(s, "SELECT count(*) FROM sqlite_schema WHERE name = 'curve_summary'"), 1);
    store_close(s);
}

/* A version-2 store (before the motor span) with a point, a done realization and its result
 * opens, even for reading, as the newest version: the point is a 'segment' point with its hash, the
 * result keeps its values and has NULL span columns, point_summary shows the span; the realization
 * has a NULL relax_fallback. */
static void test_migrate_span(void **state)
{
    (void)state;
    char p[300];
    path_of(p, sizeof p, "v2.db");
    sqlite3 *db;
    assert_int_equal(sqlite3_open(p, &db), SQLITE_OK);
    for (int i = 0; i < 2; i++)
        assert_int_equal(sqlite3_exec(db, store_migrations[i].sql, NULL, NULL, NULL), SQLITE_OK);
    char pr[128];
    snprintf(pr, sizeof pr, "PRAGMA application_id = %d; PRAGMA user_version = 2;",
             STORE_APPLICATION_ID);
    assert_int_equal(sqlite3_exec(db, pr, NULL, NULL, NULL), SQLITE_OK);
    assert_int_equal(
        sqlite3_exec(db,
                     "INSERT INTO campaigns VALUES (1, 'old', 'x: 1', 'h', 1, 'v', 'now');"
                     "INSERT INTO points (id, campaign_id, hash, W, Q, kappa, rho_m, f0, sigma_m, "
                     "motor, n_sub, settings, canonical) VALUES (1, 1, '8eecc8f5cae4c9bf', 16, "
                     "0.25, 0.001, 0.061, 0.01, 0.00061, 'dipole', 2, '{}', 'c');"
                     "INSERT INTO realizations (id, point_id, idx, seed, status) VALUES (1, 1, "
                     "0, 7, 'done');"
                     "INSERT INTO results (realization_id, G, G0, converged, folded_fraction) "
                     "VALUES (1, 0.5, 0.25, 1, 0.125);",
                     NULL, NULL, NULL),
        SQLITE_OK);
    sqlite3_close(db);
    /* opened for reading (status, summary): an older store is migrated first, rows kept */
    store *s = NULL;
    char err[512];
    assert_int_equal(store_open(p, STORE_READ_CURRENT, &s, err, sizeof err), 0);
    assert_int_equal(store_version(s), store_n_migrations);
    assert_true(store_n_migrations >= 3);
    /* (version 7 rehashes the point: test_store_retry.c) */
    assert_int_equal(q1(s, "SELECT count(*) FROM points WHERE motor_span = 'segment'"), 1);
    assert_int_equal(q1(s, "SELECT count(*) FROM results WHERE G = 0.5 AND folded_fraction = "
                           "0.125 AND motor_length_mean IS NULL AND folded_m1 IS NULL AND "
                           "folded_m4 IS NULL"),
                     1);
    assert_int_equal(q1(s, "SELECT count(*) FROM point_summary WHERE motor_span = 'segment' AND "
                           "n = 1 AND G_G0 = 2"),
                     1);
    /* version 6: a row from before the fallback existed has none recorded (NULL, not 0) */
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations WHERE status = 'done' AND "
                           "relax_fallback IS NULL"),
                     1);
    store_close(s);
    /* the column refuses an unknown span */
    assert_int_equal(sqlite3_open(p, &db), SQLITE_OK);
    assert_int_equal(sqlite3_exec(db, "UPDATE points SET motor_span = 'rope'", NULL, NULL, NULL),
                     SQLITE_CONSTRAINT);
    sqlite3_close(db);
}

/* Opening must fail with STORE_REFUSED and leave the file as it was. */
static void expect_refused(const char *p, const char *needle)
{
    size_t n0, n1;
    char *before = slurp(p, &n0);
    assert_non_null(before);
    store *s = (store *)1;
    char err[512] = "";
    assert_int_equal(store_open(p, STORE_READWRITE, &s, err, sizeof err), STORE_REFUSED);
    assert_null(s);
    if (!strstr(err, needle)) {
        print_error("message '%s' lacks '%s'\n", err, needle);
        fail();
    }
    char *after = slurp(p, &n1);
    assert_int_equal(n0, n1);
    assert_memory_equal(before, after, n0);
    free(before);
    free(after);
}

static void test_refuse(void **state)
{
    (void)state;
    char p[300];
    sqlite3 *db;
    char pr[128];
    /* newer schema */
    path_of(p, sizeof p, "newer.db");
    assert_int_equal(sqlite3_open(p, &db), SQLITE_OK);
    snprintf(pr, sizeof pr,
             "CREATE TABLE campaigns (id INTEGER); PRAGMA application_id = %d; "
             "PRAGMA user_version = 99;",
             STORE_APPLICATION_ID);
    assert_int_equal(sqlite3_exec(db, pr, NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(db);
    expect_refused(p, "schema version 99 is newer than this motornet's");
    /* another application's database: tables without our application_id */
    path_of(p, sizeof p, "foreign.db");
    assert_int_equal(sqlite3_open(p, &db), SQLITE_OK);
    assert_int_equal(
        sqlite3_exec(db, "CREATE TABLE t (x); INSERT INTO t VALUES (1);", NULL, NULL, NULL),
        SQLITE_OK);
    sqlite3_close(db);
    expect_refused(p, "not a motornet store");
    /* another application's id, even without tables */
    path_of(p, sizeof p, "foreign_id.db");
    assert_int_equal(sqlite3_open(p, &db), SQLITE_OK);
    assert_int_equal(sqlite3_exec(db, "PRAGMA application_id = 1234; PRAGMA user_version = 1;",
                                  NULL, NULL, NULL),
                     SQLITE_OK);
    sqlite3_close(db);
    expect_refused(p, "application_id 0x000004d2");
    /* not SQLite at all */
    path_of(p, sizeof p, "notes.txt");
    FILE *f = fopen(p, "w");
    fputs("W: 16\nthis is not a database, and it is long enough to look like a header\n", f);
    fclose(f);
    expect_refused(p, "not a SQLite database");
}

static const char *JOB1 = "name: c\nkappa: [1e-3, 1e-2]\nf0: [0, 0.01]\nrealizations: 3\nseed: 5\n";
static const char *JOB2 = "name: c\nkappa: [1e-3, 1e-2, 1e-1]\nf0: [0, 0.01]\nrealizations: 3\n"
                          "seed: 5\n";

static void test_resubmit(void **state)
{
    (void)state;
    char p[300], err[512];
    path_of(p, sizeof p, "resubmit.db");
    store *s = open_rw(p);
    job *j = load(JOB1);
    store_added a;
    int64_t ids[8];
    assert_int_equal(store_add_campaign(s, j, "test", &a, ids, err, sizeof err), 0);
    assert_true(a.created);
    assert_int_equal(a.new_points, 4);
    assert_int_equal(a.new_realizations, 12);
    /* seeds: from the campaign seed, W, Q, idx */
    assert_int_equal(q1(s, "SELECT count(DISTINCT seed) FROM realizations"), 3);
    char sql[200];
    snprintf(sql, sizeof sql, "SELECT count(*) FROM realizations WHERE idx = 2 AND seed = %lld",
             (long long)canon_seed(5, 16, 0.25, 2));
    assert_int_equal(q1(s, sql), 4);
    /* the same job again: nothing */
    int64_t ids2[8];
    assert_int_equal(store_add_campaign(s, j, "test", &a, ids2, err, sizeof err), 0);
    assert_false(a.created);
    assert_int_equal(a.new_points, 0);
    assert_int_equal(a.new_realizations, 0);
    assert_memory_equal(ids, ids2, sizeof ids[0] * 4);
    assert_int_equal(q1(s, "SELECT count(*) FROM submissions"), 1);
    assert_int_equal(q1(s, "SELECT count(*) FROM points"), 4);
    job_free(j);
    /* one more kappa value: only its two points */
    j = load(JOB2);
    int64_t ids3[8];
    assert_int_equal(store_add_campaign(s, j, "test", &a, ids3, err, sizeof err), 0);
    assert_int_equal(a.new_points, 2);
    assert_int_equal(a.new_realizations, 6);
    assert_int_equal(q1(s, "SELECT count(*) FROM points"), 6);
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations"), 18);
    assert_int_equal(q1(s, "SELECT count(*) FROM submissions"), 2);
    assert_int_equal(q1(s, "SELECT count(*) FROM campaigns"), 1);
    for (int i = 0; i < 4; i++) /* the old points keep their ids */
        assert_int_equal(ids3[i], ids[i]);
    job_free(j);
    /* another seed under the same name is a conflict that names the campaign */
    j = load("name: c\nkappa: 1e-3\nseed: 6\n");
    assert_int_equal(store_add_campaign(s, j, "test", &a, NULL, err, sizeof err), STORE_CONFLICT);
    char want[600];
    snprintf(want, sizeof want,
             "t.yaml:3:1: seed 6 differs from the seed 5 of the campaign 'c' "
             "already in %s: give this job another name",
             p);
    assert_string_equal(err, want);
    assert_non_null(strstr(err, "t.yaml:3:1: seed 6 differs from the seed 5 of the campaign 'c'"));
    assert_int_equal(q1(s, "SELECT count(*) FROM points"), 6);
    job_free(j);
    store_close(s);
}

static realize_result fake_result(int steps)
{
    realize_result r;
    memset(&r, 0, sizeof r);
    r.G = 1e-3;
    r.G_fd = 1.01e-3;
    r.G0 = 5e-4;
    r.G_aff = 0.32;
    r.Gamma = NAN;
    r.sigma_c = NAN;
    r.e.total = 1e-6;
    r.e.stretch = 3e-7;
    r.e.bend = 7e-7;
    r.converged = 1;
    r.iterations = 10;
    r.n_nodes = 100;
    r.n_bonds = 200;
    r.wall_s = 0.5;
    strcpy(r.stop_reason, "converged");
    r.n_curve = steps;
    r.curve = steps ? calloc((size_t)steps, sizeof *r.curve) : NULL;
    for (int i = 0; i < steps; i++) {
        r.curve[i].gamma = 0.01 * (i + 1);
        r.curve[i].sigma = 1e-5 * (i + 1);
        r.curve[i].K = 1e-3;
    }
    return r;
}

static void test_claim_retry_reclaim(void **state)
{
    (void)state;
    char p[300], err[512];
    job *j;
    int64_t ids[4];
    store *s = run_begun(p, sizeof p, "claim.db", JOB1, &j, ids);
    store_task t[12];
    /* claims come in (idx, point) order */
    for (int i = 0; i < 12; i++) {
        assert_int_equal(store_claim(s, 2, "host:1", &t[i], err, sizeof err), 1);
        assert_int_equal(t[i].idx, i / 4);
        assert_int_equal(t[i].point_index, i % 4);
        assert_int_equal(t[i].attempts, 1);
        assert_true(t[i].seed == canon_seed(5, 16, 0.25, t[i].idx));
    }
    store_task none;
    assert_int_equal(store_claim(s, 2, "host:1", &none, err, sizeof err), 0);
    realize_result r = fake_result(5);
    for (int i = 0; i < 8; i++)
        assert_int_equal(store_write_result(s, &t[i], &r, err, sizeof err), 0);
    assert_int_equal(store_write_result(s, &t[0], &r, err, sizeof err), STORE_ERROR); /* done */
    assert_int_equal(store_fail(s, &t[8], STORE_FAILED_RETRY, "bad luck", 0.1, err, sizeof err), 0);
    assert_int_equal(store_release(s, &t[9], err, sizeof err), 0);
    store_counts c;
    assert_int_equal(store_run_counts(s, 2, &c, err, sizeof err), 0);
    assert_int_equal(c.total, 12);
    assert_int_equal(c.done, 8);
    assert_int_equal(c.failed, 1);
    assert_int_equal(c.pending, 1);
    assert_int_equal(c.running, 2);
    assert_int_equal(q1(s, "SELECT count(*) FROM curves"), 40);
    assert_int_equal(q1(s, "SELECT n FROM point_summary WHERE point_id = 1"), 2);
    assert_int_equal(q1(s, "SELECT attempts FROM realizations WHERE status = 'pending'"), 0);
    /* the runner dies: two rows stay 'running'; the next one takes them back */
    store_close(s);
    s = open_rw(p);
    assert_int_equal(store_lock(s, err, sizeof err), 0);
    assert_int_equal(store_reclaim(s, err, sizeof err), 2);
    assert_int_equal(store_run_begin(s, j, ids, err, sizeof err), 0);
    store_task u;
    int got = 0, retried = 0;
    while (store_claim(s, 2, "host:2", &u, err, sizeof err) == 1) {
        if (u.realization_id == t[8].realization_id) {
            retried++; /* the failed one, once more (max 2 attempts), failing again */
            assert_int_equal(u.attempts, 2);
            assert_int_equal(store_fail(s, &u, STORE_FAILED_RETRY, "bad luck again", 0.1, err, sizeof err), 0);
        } else
            assert_int_equal(store_write_result(s, &u, &r, err, sizeof err), 0);
        got++;
    }
    assert_int_equal(got, 4); /* the released one, the two reclaimed ones, the retry */
    assert_int_equal(retried, 1);
    assert_int_equal(store_run_counts(s, 2, &c, err, sizeof err), 0);
    assert_int_equal(c.done, 11);
    assert_int_equal(c.failed, 1);
    assert_int_equal(c.exhausted, 1);
    assert_int_equal(c.running + c.pending, 0);
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations WHERE error = 'bad luck again'"), 1);
    /* every (point, idx) done at most once, a result per done row and nothing orphaned */
    assert_int_equal(q1(s, "SELECT count(*) FROM results"), 11);
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations r LEFT JOIN results s ON "
                           "s.realization_id = r.id WHERE (r.status = 'done') != "
                           "(s.realization_id IS NOT NULL)"),
                     0);
    realize_result_free(&r);
    job_free(j);
    store_close(s);
}

/* The state of the run's points under the rule, via store_status (point order). */
static void adaptive_states(store *s, store_point_state *ps, int n)
{
    store_rows *q;
    store_status_row row;
    char err[512];
    assert_int_equal(store_status(s, "a", &q, err, sizeof err), 0);
    for (int i = 0; i < n; i++) {
        assert_int_equal(store_status_next(q, &row, err, sizeof err), 1);
        assert_int_equal(row.rule.adaptive, 1);
        ps[i] = row.ad;
    }
    assert_int_equal(store_status_next(q, &row, err, sizeof err), 0);
    store_rows_close(q);
}

/* Adaptive growth decided by the store from crafted results: point A (f0 = 0) has G = 1,
 * -5 (unstable: left out), 3 | 1, failed | 3, 2, so its relative s.e. of G is 0.5 at n = 3,
 * 0.4 at 5 (a failure finishes that batch: the decision commits with it) and 0.2236 at 7 =
 * max; point B has G = 2 thrice: 0, met at min. Then a larger max, caught up at run start. */
static void test_adaptive(void **state)
{
    (void)state;
    static const double GA[] = {1, -5, 3, 1, NAN, 3, 2, 4, 4};
    const char *text = "name: a\nW: 8\nf0: [0, 0.01]\nrho_M: 0.1\n"
                       "realizations: {min: 3, max: 7, target: 0.1, of: G, batch: 2}\n";
    char p[300], err[512];
    job *j;
    int64_t ids[2];
    store *s = run_begun(p, sizeof p, "adaptive.db", text, &j, ids);
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations"), 6); /* min rows at submission */
    assert_int_equal(store_run_grow(s, err, sizeof err), 0); /* nothing finished: nothing due */
    realize_result r = fake_result(0);
    store_task t;
    int n_claims = 0;
    while (store_claim(s, 1, "host:1", &t, err, sizeof err) == 1) {
        n_claims++;
        double g = t.point_index == 0 ? GA[t.idx] : 2;
        if (t.point_index == 0 && t.idx == 2) /* A's first batch not yet finished: no growth */
            assert_int_equal(q1(s, "SELECT count(*) FROM realizations WHERE point_id = 1"), 3);
        if (isnan(g)) {
            assert_int_equal(store_fail(s, &t, STORE_FAILED_RETRY, "crafted", 0.1, err, sizeof err), 0);
            continue;
        }
        r.G = g;
        assert_int_equal(store_write_result(s, &t, &r, err, sizeof err), 0);
    }
    assert_int_equal(n_claims, 10);
    assert_int_equal(store_run_take_grown(s), 4);
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations WHERE point_id = 1"), 7);
    assert_int_equal(q1(s, "SELECT max(idx) FROM realizations WHERE point_id = 1"), 6);
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations WHERE point_id = 2"), 3);
    assert_true(q1(s, "SELECT min(seed = (SELECT seed FROM realizations WHERE point_id = 2 AND "
                      "idx = r.idx)) FROM realizations r WHERE point_id = 1 AND idx < 3") == 1);
    assert_true((uint64_t)q1(s, "SELECT seed FROM realizations WHERE point_id = 1 AND idx = 6") ==
                canon_seed(j->seed, 8, 0.25, 6));
    store_point_state ps[2];
    adaptive_states(s, ps, 2);
    assert_int_equal(ps[0].state, STORE_MAX_REACHED);
    assert_int_equal(ps[0].n, 7);
    assert_int_equal(ps[0].usable, 5);
    assert_float_equal(ps[0].mean, 2, 1e-15);
    assert_float_equal(ps[0].rse, 1 / sqrt(5) / 2, 1e-15);
    assert_int_equal(ps[1].state, STORE_MET);
    assert_int_equal(ps[1].n, 3);
    assert_true(ps[1].rse == 0);
    /* max 9: the catch-up adds A's next batch (7, 8) at once, B stays met */
    job *j2 = load("name: a\nW: 8\nf0: [0, 0.01]\nrho_M: 0.1\n"
                   "realizations: {min: 3, max: 9, target: 0.1, of: G, batch: 2}\n");
    store_added a;
    assert_int_equal(store_add_campaign(s, j2, "test", &a, ids, err, sizeof err), 0);
    assert_int_equal(a.new_realizations, 0);
    assert_int_equal(q1(s, "SELECT max FROM campaign_rules"), 9);
    assert_int_equal(store_run_begin(s, j2, ids, err, sizeof err), 0);
    assert_int_equal(store_run_grow(s, err, sizeof err), 2);
    assert_int_equal(store_run_grow(s, err, sizeof err), 0); /* idempotent */
    adaptive_states(s, ps, 2);
    assert_int_equal(ps[0].state, STORE_SAMPLING);
    assert_int_equal(ps[0].n, 9);
    n_claims = 0;
    while (store_claim(s, 1, "host:1", &t, err, sizeof err) == 1) {
        assert_int_equal(t.point_index, 0);
        assert_true(t.idx >= 7);
        r.G = GA[t.idx];
        assert_int_equal(store_write_result(s, &t, &r, err, sizeof err), 0);
        n_claims++;
    }
    assert_int_equal(n_claims, 2);
    adaptive_states(s, ps, 2); /* 1, 3, 1, 3, 2, 4, 4: mean 18/7 */
    assert_int_equal(ps[0].state, STORE_MAX_REACHED);
    assert_int_equal(ps[0].usable, 7);
    assert_float_equal(ps[0].mean, 18.0 / 7, 1e-15);
    realize_result_free(&r);
    job_free(j);
    job_free(j2);
    store_close(s);
}

/* A point whose finished realizations failed in the majority gets no batch (STORE_FAILING)
 * and grows again once a retry turns a failure into a result. {min 2, max 8, batch 2}: idx 0
 * fails, 1 gives G = 1 (half failed: due, rows 2, 3 added), 2 and 3 fail (3 of 4: failing).
 * With a second attempt, idx 0's retry (G = 3) leaves 2 of 4 failed: due again, rows 4, 5. */
static void test_adaptive_failing(void **state)
{
    (void)state;
    char p[300], err[512];
    job *j;
    int64_t ids[1];
    store *s = run_begun(p, sizeof p, "adaptive_failing.db",
                         "name: a\nW: 8\nf0: 0\nrealizations: {min: 2, max: 8, target: 0.01, "
                         "of: G}\n",
                         &j, ids);
    realize_result r = fake_result(0);
    r.G = 1;
    store_task t;
    while (store_claim(s, 1, "host:1", &t, err, sizeof err) == 1)
        assert_int_equal(t.idx == 1 ? store_write_result(s, &t, &r, err, sizeof err)
                                    : store_fail(s, &t, STORE_FAILED_RETRY, "crafted", 0.1, err, sizeof err),
                         0);
    store_point_state ps;
    adaptive_states(s, &ps, 1);
    assert_true(ps.n == 4 && ps.failed == 3 && ps.state == STORE_FAILING);
    assert_string_equal(store_state_name(ps.state), "failing");
    assert_int_equal(store_run_grow(s, err, sizeof err), 0); /* the catch-up adds nothing */
    assert_int_equal(store_claim(s, 2, "host:1", &t, err, sizeof err), 1);
    assert_true(t.idx == 0 && t.attempts == 2);
    r.G = 3;
    assert_int_equal(store_write_result(s, &t, &r, err, sizeof err), 0);
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations"), 6);
    adaptive_states(s, &ps, 1);
    assert_true(ps.failed == 2 && ps.state == STORE_SAMPLING);
    realize_result_free(&r);
    job_free(j);
    store_close(s);
}

static void test_lock(void **state)
{
    (void)state;
    char p[300], err[512];
    path_of(p, sizeof p, "lock.db");
    store *s = open_rw(p);
    assert_int_equal(store_lock(s, err, sizeof err), 0);
    assert_int_equal(store_runner_pid(p), (long)getpid());
    pid_t child = fork();
    if (child == 0) { /* a second runner */
        store *s2 = NULL;
        char e2[512];
        int rc = store_open(p, STORE_READWRITE, &s2, e2, sizeof e2);
        if (rc == 0)
            rc = store_lock(s2, e2, sizeof e2);
        int ok = rc == STORE_LOCKED && strstr(e2, "another motornet run (pid") &&
                 store_runner_pid(p) == (long)getppid();
        if (!ok)
            fprintf(stderr, "child: rc %d, '%s', holder %ld\n", rc, e2, store_runner_pid(p));
        store_close(s2);
        _exit(ok ? 0 : 1);
    }
    int status;
    assert_int_equal(waitpid(child, &status, 0), child);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    /* a runner that dies without cleaning up leaves no lock behind */
    store_close(s);
    child = fork();
    if (child == 0) {
        store *s2 = NULL;
        char e2[512];
        if (store_open(p, STORE_READWRITE, &s2, e2, sizeof e2) || store_lock(s2, e2, sizeof e2))
            _exit(1);
        _exit(0); /* no store_close: the kernel drops the lock */
    }
    assert_int_equal(waitpid(child, &status, 0), child);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    s = open_rw(p);
    assert_int_equal(store_lock(s, err, sizeof err), 0);
    store_close(s);
}

/* A full database stops the writes with STORE_FULL and a clear message, loses nothing, and
 * the campaign completes once there is room again. */
static void test_full_then_resume(void **state)
{
    (void)state;
    char p[300], err[512];
    job *j;
    int64_t ids[10];
    store *s =
        run_begun(p, sizeof p, "full.db",
                  "name: full\nkappa: {logspace: [1e-4, 1e-1, 10]}\nrealizations: 10\n", &j, ids);
    long long pages = q1(s, "PRAGMA page_count");
    char sql[100];
    snprintf(sql, sizeof sql, "PRAGMA max_page_count = %lld", pages + 3);
    assert_int_equal(sqlite3_exec(store_db(s), sql, NULL, NULL, NULL), SQLITE_OK);
    realize_result r = fake_result(200);
    store_task t;
    int written = 0, rc = 0;
    while ((rc = store_claim(s, 3, "host:1", &t, err, sizeof err)) == 1) {
        rc = store_write_result(s, &t, &r, err, sizeof err);
        if (rc)
            break;
        written++;
    }
    assert_int_equal(rc, STORE_FULL);
    assert_non_null(strstr(err, "the database or the disk is full (free space, then run the "
                                "same command again to resume)"));
    assert_true(written < 100);
    assert_int_equal(q1(s, "SELECT count(*) FROM results"), written);
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations WHERE status = 'done'"), written);
    store_close(s); /* the failed one stays 'running' until the next runner reclaims it */

    s = open_rw(p); /* room again */
    assert_int_equal(store_lock(s, err, sizeof err), 0);
    assert_int_equal(store_reclaim(s, err, sizeof err), 1);
    assert_int_equal(store_run_begin(s, j, ids, err, sizeof err), 0);
    while ((rc = store_claim(s, 3, "host:2", &t, err, sizeof err)) == 1)
        assert_int_equal(store_write_result(s, &t, &r, err, sizeof err), 0);
    assert_int_equal(rc, 0);
    assert_int_equal(q1(s, "SELECT count(*) FROM results"), 100);
    assert_int_equal(q1(s, "SELECT count(*) FROM curves"), 100 * 200);
    assert_int_equal(q1(s, "SELECT count(*) FROM realizations WHERE status = 'done'"), 100);
    assert_int_equal(q1(s, "SELECT max(attempts) FROM realizations"), 2);
    sqlite3_stmt *st;
    assert_int_equal(sqlite3_prepare_v2(store_db(s), "PRAGMA integrity_check", -1, &st, NULL),
                     SQLITE_OK);
    assert_int_equal(sqlite3_step(st), SQLITE_ROW);
    assert_string_equal((const char *)sqlite3_column_text(st, 0), "ok");
    sqlite3_finalize(st);
    realize_result_free(&r);
    job_free(j);
    store_close(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_schema_files_match),
        cmocka_unit_test(test_fresh),
        cmocka_unit_test(test_migrate_older),
        cmocka_unit_test(test_migrate_span),
        cmocka_unit_test(test_refuse),
        cmocka_unit_test(test_resubmit),
        cmocka_unit_test(test_claim_retry_reclaim),
        cmocka_unit_test(test_adaptive),
        cmocka_unit_test(test_adaptive_failing),
        cmocka_unit_test(test_lock),
        cmocka_unit_test(test_full_then_resume),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
