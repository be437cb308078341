/* store_run.c - the transactions of a run (store.h): its points and shard, claims, results,
 * failures, releases and counts. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clock.h"
#include "err.h"
#include "shard.h"
#include "store_impl.h"

static int cmp_pair(const void *a, const void *b)
{
    const int64_t *x = a, *y = b;
    return (x[0] > y[0]) - (x[0] < y[0]);
}

/* s->run_next: each run position's group (job_point.group) as a cycle of run positions. */
static int link_groups(store *s, const job *j)
{
    free(s->run_next);
    s->run_next = malloc((size_t)j->n_points * sizeof *s->run_next);
    int *last = malloc((size_t)j->n_points * sizeof *last); /* per group: its last position */
    if (!s->run_next || !last) {
        free(last);
        return -1;
    }
    for (int g = 0; g < j->n_points; g++)
        last[g] = -1;
    for (int i = 0; i < j->n_points; i++) {
        int g = j->points[s->run_index[i]].group;
        if (last[g] < 0) {
            s->run_next[i] = i;
        } else { /* insert i after the group's last position, before its first */
            s->run_next[i] = s->run_next[last[g]];
            s->run_next[last[g]] = i;
        }
        last[g] = i;
    }
    free(last);
    return 0;
}

int store_run_begin(store *s, const job *j, const int64_t *point_ids, char *err, size_t errlen)
{
    int rc;
    int64_t *pairs = malloc((size_t)j->n_points * 2 * sizeof *pairs);
    free(s->run_ids);
    free(s->run_index);
    s->run_ids = malloc((size_t)j->n_points * sizeof *s->run_ids);
    s->run_index = malloc((size_t)j->n_points * sizeof *s->run_index);
    if (!pairs || !s->run_ids || !s->run_index) {
        free(pairs);
        err_set(err, errlen, "%s: out of memory", s->path);
        return STORE_ERROR;
    }
    for (int i = 0; i < j->n_points; i++)
        pairs[2 * i] = point_ids[i], pairs[2 * i + 1] = i;
    qsort(pairs, (size_t)j->n_points, 2 * sizeof *pairs, cmp_pair);
    for (int i = 0; i < j->n_points; i++)
        s->run_ids[i] = pairs[2 * i], s->run_index[i] = (int)pairs[2 * i + 1];
    if (link_groups(s, j)) {
        free(pairs);
        err_set(err, errlen, "%s: out of memory", s->path);
        return STORE_ERROR;
    }
    s->n_run = j->n_points;
    s->claim_floor = 0;
    s->retry_repeats = 0;
    s->run_job = j;
    s->n_grown = 0;
    free(pairs);

    /* relax: the relaxer settings the run gives the point's realizations (job_point.relax);
     * smod, srem: the run's realizations of a point are those with idx % smod = srem (one
     * shard of a partitioned campaign; 1, 0 for all of them) */
    if ((rc = store_exec(s,
                         "CREATE TEMP TABLE IF NOT EXISTS run_points (point_id INTEGER PRIMARY "
                         "KEY, nreal INTEGER NOT NULL, relax TEXT NOT NULL, smod INTEGER NOT "
                         "NULL DEFAULT 1, srem INTEGER NOT NULL DEFAULT 0); DELETE FROM "
                         "temp.run_points;",
                         "run", err, errlen)))
        return rc;
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(
            s->db, "INSERT INTO temp.run_points (point_id, nreal, relax) VALUES (?1, ?2, ?3)", -1,
            &st, NULL) != SQLITE_OK)
        return store_sql_fail(s, SQLITE_ERROR, "run", err, errlen);
    if ((rc = store_exec(s, "BEGIN", "run", err, errlen))) {
        sqlite3_finalize(st);
        return rc;
    }
    for (int i = 0; i < s->n_run; i++) {
        sqlite3_reset(st);
        sqlite3_bind_int64(st, 1, s->run_ids[i]);
        sqlite3_bind_int(st, 2, j->realizations);
        store_bind_text(st, 3, j->points[s->run_index[i]].relax);
        if ((rc = sqlite3_step(st)) != SQLITE_DONE) {
            sqlite3_finalize(st);
            return store_sql_fail(s, rc, "run", err, errlen);
        }
    }
    sqlite3_finalize(st);
    return store_exec(s, "COMMIT", "run", err, errlen);
}

int store_run_shard(store *s, const job *j, int shard, int nshards, char *err, size_t errlen)
{
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(s->db,
                           "UPDATE temp.run_points SET smod = ?2, srem = ?3 WHERE "
                           "point_id = ?1",
                           -1, &st, NULL) != SQLITE_OK)
        return store_sql_fail(s, SQLITE_ERROR, "shard", err, errlen);
    int rc = store_exec(s, "BEGIN", "shard", err, errlen);
    for (int i = 0; !rc && i < s->n_run; i++) {
        /* the point's realizations in the shard: idx % N == shard_residue (shard.h) */
        sqlite3_reset(st);
        sqlite3_bind_int64(st, 1, s->run_ids[i]);
        sqlite3_bind_int(st, 2, nshards);
        sqlite3_bind_int(st, 3, shard_residue(j->points[s->run_index[i]].hash, shard, nshards));
        if ((rc = sqlite3_step(st)) != SQLITE_DONE) {
            sqlite3_finalize(st);
            return store_sql_fail(s, rc, "shard", err, errlen);
        }
        rc = 0;
    }
    sqlite3_finalize(st);
    return rc ? rc : store_exec(s, "COMMIT", "shard", err, errlen);
}

static int run_index_of(const store *s, int64_t point_id)
{
    int lo = 0, hi = s->n_run - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (s->run_ids[mid] == point_id)
            return s->run_index[mid];
        if (s->run_ids[mid] < point_id)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

/* Both claims walk the status index in (idx, point) order and stop at the first row of the
 * run, so a claim costs the same at 100 or 100,000 rows. The pending claim starts at the idx
 * of the previous one (claims go in that order, so none of the run's pending rows lies below
 * it): without that floor a shard's claims would walk past every pending row of the other
 * shards (54 ms per claim late in a 25,000-realization shard of 100,000). */
#define CLAIM_SQL(cond)                                                                            \
    "UPDATE realizations SET status = 'running', attempts = attempts + 1, runner = ?1, "           \
    "started = " NOW " WHERE id = (SELECT r.id FROM realizations r JOIN temp.run_points t "        \
    "ON t.point_id = r.point_id WHERE " cond " AND r.idx < t.nreal AND r.idx % t.smod = "          \
    "t.srem ORDER BY r.idx, "                                                                      \
    "r.point_id LIMIT 1) RETURNING id, point_id, idx, seed, attempts"

/* Whether the failed row r of the run's point t is tried again (store.h, store_claim): max
 * the attempts, retry whether 'repeats' failures are too, runner this runner's name. */
#define RETRIED_SQL(max, retry, runner)                                                            \
    "(coalesce(r.failure, 'retry') <> 'parameter' AND (coalesce(r.relax, '') <> t.relax OR "       \
    "(r.attempts < " max " AND (coalesce(r.failure, 'retry') = 'retry' OR (" retry " AND "         \
    "coalesce(r.runner, '') <> " runner ")))))"

int store_claim(store *s, int max_attempts, const char *runner, store_task *t, char *err,
                size_t errlen)
{
    for (int pass = 0; pass < 2; pass++) {
        sqlite3_stmt **st = pass ? &s->claim_failed : &s->claim_pending;
        int rc =
            store_prep(s, st,
                       pass ? CLAIM_SQL("r.status = 'failed' AND " RETRIED_SQL("?2", "?4", "?1"))
                            : CLAIM_SQL("r.status = 'pending' AND r.idx >= ?3"),
                       err, errlen);
        if (rc)
            return rc;
        store_bind_text(*st, 1, runner);
        snprintf(s->claim_runner, sizeof s->claim_runner, "%s", runner);
        if (pass) {
            sqlite3_bind_int(*st, 2, max_attempts);
            sqlite3_bind_int(*st, 4, s->retry_repeats);
        } else
            sqlite3_bind_int(*st, 3, s->claim_floor);
        rc = sqlite3_step(*st);
        if (rc == SQLITE_ROW) {
            t->realization_id = sqlite3_column_int64(*st, 0);
            t->point_id = sqlite3_column_int64(*st, 1);
            t->idx = sqlite3_column_int(*st, 2);
            t->seed = (uint64_t)sqlite3_column_int64(*st, 3);
            t->attempts = sqlite3_column_int(*st, 4);
            t->point_index = run_index_of(s, t->point_id);
            t->was_failed = pass;
            if (!pass)
                s->claim_floor = t->idx;
            rc = sqlite3_step(*st);
            sqlite3_reset(*st);
            if (rc != SQLITE_DONE)
                return store_sql_fail(s, rc, "claim", err, errlen);
            if (t->point_index < 0) {
                err_set(err, errlen, "%s: claimed point %lld is not in the run", s->path,
                        (long long)t->point_id);
                return STORE_ERROR;
            }
            return 1;
        }
        sqlite3_reset(*st);
        if (rc != SQLITE_DONE)
            return store_sql_fail(s, rc, "claim", err, errlen);
        if (!pass && s->claim_floor > 0) { /* a row given back below the floor: look again */
            s->claim_floor = 0;
            pass--;
        }
    }
    return 0;
}

/* The relaxer settings the run gives t's point (job_point.relax). */
static const char *task_relax(const store *s, const store_task *t)
{
    return s->run_job->points[t->point_index].relax;
}

/* Runs the persistent statement *st (prepared from sql once) on the realization id. */
static int step_on(store *s, sqlite3_stmt **st, const char *sql, int64_t id, const char *what,
                   char *err, size_t errlen)
{
    int rc = store_prep(s, st, sql, err, errlen);
    if (rc)
        return rc;
    sqlite3_bind_int64(*st, 1, id);
    rc = sqlite3_step(*st);
    sqlite3_reset(*st);
    return rc == SQLITE_DONE ? 0 : store_sql_fail(s, rc, what, err, errlen);
}

/* The realization's row in attempts: what it just finished, as its row says, inside the
 * caller's transaction. */
static int record_attempt(store *s, const store_task *t, const char *what, char *err, size_t errlen)
{
    return step_on(s, &s->ins_attempt,
                   "INSERT INTO attempts (realization_id, attempt, relax, status, failure, error, "
                   "wall_s, finished) SELECT id, attempts, relax, status, failure, error, wall_s, "
                   "finished FROM realizations WHERE id = ?1 ON CONFLICT (realization_id, "
                   "attempt) DO NOTHING",
                   t->realization_id, what, err, errlen);
}

/* The three statements of a result, prepared once per store. */
static int prep_result(store *s, char *err, size_t errlen)
{
    int rc;
    if ((rc = store_prep(
             s, &s->ins_result,
             "INSERT INTO results (realization_id, G, G_fd, G0, G_aff, Gamma, sigma_c, "
             "energy, e_stretch, e_bend, e_motor, bend_fraction, sigma0, max_force, "
             "converged, folded_fraction, n_crosslinks, n_motors, n_filaments, maxwell, "
             "evaluations, motor_length_mean, folded_m1, folded_m2, folded_m3, folded_m4, "
             "shear_unstable, Gamma0) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, "
             "?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27, "
             "?28)",
             err, errlen)) ||
        (rc = store_prep(s, &s->ins_curve,
                         "INSERT INTO curves (realization_id, step, gamma, sigma, K, energy, "
                         "bend_fraction) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                         err, errlen)) ||
        (rc = store_prep(
             s, &s->set_done,
             "UPDATE realizations SET status = 'done', error = NULL, failure = NULL, finished "
             "= " NOW ", wall_s = ?2, iterations = ?3, n_nodes = ?4, n_bonds = ?5, "
             "stop_reason = ?6, relax_fallback = ?7, relax = ?8, stop_rule = ?9, stop_ftol = ?10 "
             "WHERE id = ?1 AND status = 'running'",
             err, errlen)))
        return rc;
    return 0;
}

/* The results row's values into the prepared insert. */
static void bind_result(store *s, const store_task *t, const realize_result *r)
{
    sqlite3_stmt *st = s->ins_result;
    sqlite3_bind_int64(st, 1, t->realization_id);
    store_bind_real(st, 2, r->G);
    store_bind_real(st, 3, r->G_fd);
    store_bind_real(st, 4, r->G0);
    store_bind_real(st, 5, r->G_aff);
    store_bind_real(st, 6, r->Gamma);
    store_bind_real(st, 7, r->sigma_c);
    store_bind_real(st, 8, r->e.total);
    store_bind_real(st, 9, r->e.stretch);
    store_bind_real(st, 10, r->e.bend);
    store_bind_real(st, 11, r->e.motor);
    store_bind_real(st, 12, realize_bend_fraction(&r->e));
    store_bind_real(st, 13, r->e.sigma);
    store_bind_real(st, 14, r->max_force);
    sqlite3_bind_int(st, 15, r->converged != 0);
    store_bind_real(st, 16, r->folded_fraction);
    sqlite3_bind_int(st, 17, r->n_crosslinks);
    sqlite3_bind_int(st, 18, r->n_motors);
    sqlite3_bind_int(st, 19, r->n_filaments);
    sqlite3_bind_int(st, 20, r->maxwell);
    sqlite3_bind_int(st, 21, r->evaluations);
    store_bind_real(st, 22, r->motor_length_mean); /* NAN (NULL) without motors */
    for (int g = 0; g < NET_LENGTH_GROUPS; g++)    /* columns folded_m1 .. folded_m4 */
        store_bind_real(st, 23 + g, r->folded_by_length[g]);
    if (isfinite(r->G))
        sqlite3_bind_int(st, 27, r->G < 0);
    else
        sqlite3_bind_null(st, 27);
    store_bind_real(st, 28, r->Gamma0);
}

/* The ramp's rows, one per step. */
static int insert_curves(store *s, const store_task *t, const realize_result *r, char *err,
                         size_t errlen)
{
    sqlite3_stmt *st;
    int rc;
    for (int i = 0; i < r->n_curve; i++) {
        const curve_point *c = &r->curve[i];
        st = s->ins_curve;
        sqlite3_reset(st);
        sqlite3_bind_int64(st, 1, t->realization_id);
        sqlite3_bind_int(st, 2, i);
        sqlite3_bind_double(st, 3, isfinite(c->gamma) ? c->gamma : 0);
        store_bind_real(st, 4, c->sigma);
        store_bind_real(st, 5, c->K);
        store_bind_real(st, 6, c->energy);
        store_bind_real(st, 7, c->bend_fraction);
        if ((rc = sqlite3_step(st)) != SQLITE_DONE)
            return store_sql_fail(s, rc, "write curve", err, errlen);
    }
    return 0;
}

/* The realization 'done' with its run facts; STORE_ERROR (rolled back) if it was no longer
 * 'running' (reclaimed by another runner meanwhile). */
static int mark_done(store *s, const store_task *t, const realize_result *r, char *err,
                     size_t errlen)
{
    sqlite3_stmt *st = s->set_done;
    int rc;
    sqlite3_bind_int64(st, 1, t->realization_id);
    store_bind_real(st, 2, r->wall_s);
    sqlite3_bind_int(st, 3, r->iterations);
    sqlite3_bind_int(st, 4, r->n_nodes);
    sqlite3_bind_int(st, 5, r->n_bonds);
    store_bind_text(st, 6, r->stop_reason);
    sqlite3_bind_int(st, 7, r->relax_fallback);
    store_bind_text(st, 8, task_relax(s, t));
    if (r->stop_rule[0])
        store_bind_text(st, 9, r->stop_rule);
    else
        sqlite3_bind_null(st, 9);
    store_bind_real(st, 10, r->stop_ftol);
    if ((rc = sqlite3_step(st)) != SQLITE_DONE)
        return store_sql_fail(s, rc, "write result", err, errlen);
    if (sqlite3_changes(s->db) != 1) {
        sqlite3_exec(s->db, "ROLLBACK", NULL, NULL, NULL);
        err_set(err, errlen, "%s: realization %lld is no longer running", s->path,
                (long long)t->realization_id);
        return STORE_ERROR;
    }
    return 0;
}

int store_write_result(store *s, const store_task *t, const realize_result *r, char *err,
                       size_t errlen)
{
    int rc;
    if ((rc = prep_result(s, err, errlen)))
        return rc;
    int sync = clock_now_s() - s->last_sync > SYNC_INTERVAL;
    if (sync && (rc = store_exec(s, "PRAGMA synchronous = FULL", "write result", err, errlen)))
        return rc;
    if ((rc = store_exec(s, "BEGIN IMMEDIATE", "write result", err, errlen)))
        return rc;
    bind_result(s, t, r);
    if ((rc = sqlite3_step(s->ins_result)) != SQLITE_DONE)
        return store_sql_fail(s, rc, "write result", err, errlen);
    if ((rc = insert_curves(s, t, r, err, errlen)) || (rc = mark_done(s, t, r, err, errlen)) ||
        (rc = record_attempt(s, t, "attempt", err, errlen)))
        return rc;
    if ((rc = store_grow_after(s, t->point_id)) < 0)
        return store_sql_fail(s, -rc, "adaptive growth", err, errlen);
    if ((rc = store_exec(s, "COMMIT", "write result", err, errlen)))
        return rc;
    if (sync) {
        s->last_sync = clock_now_s();
        return store_exec(s, "PRAGMA synchronous = NORMAL", "write result", err, errlen);
    }
    return 0;
}

int store_fail(store *s, const store_task *t, int kind, const char *message, double wall_s,
               char *err, size_t errlen)
{
    int rc = store_prep(s, &s->set_failed,
                        "UPDATE realizations SET status = 'failed', failure = ?4, error = ?2, "
                        "relax = ?5, finished = " NOW
                        ", wall_s = ?3 WHERE id = ?1 AND status = 'running'",
                        err, errlen);
    if (rc || (rc = store_exec(s, "BEGIN IMMEDIATE", "record failure", err, errlen)))
        return rc;
    sqlite3_bind_int64(s->set_failed, 1, t->realization_id);
    store_bind_text(s->set_failed, 2, message);
    store_bind_real(s->set_failed, 3, wall_s);
    store_bind_text(s->set_failed, 4, store_failure_name(kind));
    store_bind_text(s->set_failed, 5, task_relax(s, t));
    rc = sqlite3_step(s->set_failed);
    sqlite3_reset(s->set_failed);
    if (rc != SQLITE_DONE)
        return store_sql_fail(s, rc, "record failure", err, errlen);
    if ((rc = record_attempt(s, t, "record failure", err, errlen)))
        return rc;
    /* a failure may finish a batch: the decision commits with it */
    if ((rc = store_grow_after(s, t->point_id)) < 0)
        return store_sql_fail(s, -rc, "adaptive growth", err, errlen);
    return store_exec(s, "COMMIT", "record failure", err, errlen);
}

int store_release(store *s, const store_task *t, char *err, size_t errlen)
{
    return step_on(s, &s->set_released,
                   "UPDATE realizations SET status = 'pending', attempts = max(attempts - 1, 0), "
                   "runner = NULL, started = NULL WHERE id = ?1 AND status = 'running'",
                   t->realization_id, "release", err, errlen);
}

void store_run_retry_repeats(store *s, int on)
{
    s->retry_repeats = on != 0;
}

int store_run_counts(store *s, int max_attempts, store_counts *c, char *err, size_t errlen)
{
    sqlite3_stmt *st;
    memset(c, 0, sizeof *c);
#define STAYS "r.status = 'failed' AND NOT " RETRIED_SQL("?1", "?2", "?3")
    if (sqlite3_prepare_v2(
            s->db,
            "SELECT count(*), total(r.status = 'done'), total(r.status = 'failed'), "
            "total(r.status = 'pending'), total(r.status = 'running'), total(" STAYS " AND "
            "coalesce(r.failure, 'retry') = 'retry'), total(" STAYS " AND r.failure = "
            "'repeats'), total(" STAYS " AND r.failure = 'parameter'), total(r.status = "
            "'failed' AND coalesce(r.failure, 'retry') <> 'parameter' AND coalesce(r.relax, '') "
            "<> t.relax) FROM temp.run_points t "
            "JOIN realizations r ON r.point_id = t.point_id AND r.idx < t.nreal AND r.idx % "
            "t.smod = t.srem",
            -1, &st, NULL) != SQLITE_OK)
        return store_sql_fail(s, SQLITE_ERROR, "count", err, errlen);
#undef STAYS
    sqlite3_bind_int(st, 1, max_attempts);
    sqlite3_bind_int(st, 2, s->retry_repeats);
    store_bind_text(st, 3, s->claim_runner); /* '' before the first claim: none is its own */
    int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        c->total = sqlite3_column_int64(st, 0);
        c->done = sqlite3_column_int64(st, 1);
        c->failed = sqlite3_column_int64(st, 2);
        c->pending = sqlite3_column_int64(st, 3);
        c->running = sqlite3_column_int64(st, 4);
        for (int k = STORE_FAILED_RETRY; k <= STORE_FAILED_PARAMETER; k++)
            c->exhausted += c->exhausted_kind[k] = sqlite3_column_int64(st, 4 + k);
        c->other_relax = sqlite3_column_int64(st, 8);
    }
    sqlite3_finalize(st);
    return rc == SQLITE_ROW ? 0 : store_sql_fail(s, rc, "count", err, errlen);
}

const char *store_failure_name(int kind)
{
    static const char *const names[] = {"?", "retry", "repeats", "parameter"};
    return kind >= STORE_FAILED_RETRY && kind <= STORE_FAILED_PARAMETER ? names[kind] : "?";
}
