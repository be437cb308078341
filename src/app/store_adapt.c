/* store_adapt.c - adaptive sampling in the store (store.h, docs/ADAPTIVE.md): the state of a
 * point under its campaign's rule, and the growth of a point by one batch. A point's rows are
 * always idx 0 .. n - 1. Once all of them are finished (done or failed), the next batch
 * [n, min(n + batch, max)) is added iff n < max, fewer than min of them are done (a failure
 * is replaced) or the relative standard error of the mean of the rule's quantity over the
 * point's stable (G >= 0), done realizations exceeds the target (or fewer than 2 values are
 * usable; a rule without a target has none to exceed), and no more than half of its finished rows
 * failed (a point that fails in the majority would otherwise grow to max on failures: a
 * night of stalls that adds no value). The decision reads nothing but those rows' statuses
 * and results, in idx order, so every process that sees them decides the same. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canon.h"
#include "store_impl.h"

/* The quantity of a results row s, by JOB_OF_* (G/G0 is NULL where G0 = 0). */
static const char *const of_sql[JOB_N_OF] = {"s.G", "s.G / s.G0", "s.Gamma", "s.sigma_c"};

/* The rows of the point below max (the rule, as the run, sees only those): n (max idx + 1:
 * they are idx 0 .. n - 1), how many, how many of them are finished and how many failed. A
 * run (relax: its relaxer settings for the point, NULL outside a run) retries every failure
 * of other settings first (store_claim): those are not finished yet, so no decision is made
 * on them. */
static int count_rows(sqlite3 *db, int64_t point_id, int max, const char *relax,
                      store_point_state *ps)
{
    sqlite3_stmt *st;
#define FINAL_FAILURE                                                                              \
    "status = 'failed' AND (?3 IS NULL OR coalesce(relax, '') = ?3 OR failure = 'parameter')"
    int rc = sqlite3_prepare_v2(db,
                                "SELECT coalesce(max(idx) + 1, 0), count(*), total(status = "
                                "'done' OR (" FINAL_FAILURE ")), total(" FINAL_FAILURE
                                ") FROM realizations WHERE point_id = ?1 AND idx < ?2",
                                -1, &st, NULL);
#undef FINAL_FAILURE
    if (rc != SQLITE_OK)
        return rc;
    sqlite3_bind_int64(st, 1, point_id);
    sqlite3_bind_int(st, 2, max);
    if (relax)
        sqlite3_bind_text(st, 3, relax, -1, SQLITE_STATIC);
    rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        ps->n = sqlite3_column_int(st, 0);
        ps->rows = sqlite3_column_int(st, 1);
        ps->finished = (int)sqlite3_column_int64(st, 2);
        ps->failed = (int)sqlite3_column_int64(st, 3);
        ps->done = ps->finished - ps->failed;
        rc = SQLITE_OK;
    }
    sqlite3_finalize(st);
    return rc;
}

/* Mean and relative standard error of the usable values, summed in idx order. */
static int quantity_stats(sqlite3 *db, int64_t point_id, int of, int max, store_point_state *ps)
{
    char sql[400];
    snprintf(sql, sizeof sql,
             "SELECT %s FROM realizations r JOIN results s ON s.realization_id = r.id WHERE "
             "r.point_id = ?1 AND r.idx < ?2 AND r.status = 'done' AND s.G >= 0 ORDER BY r.idx",
             of_sql[of]);
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(db, sql, -1, &st, NULL);
    if (rc != SQLITE_OK)
        return rc;
    sqlite3_bind_int64(st, 1, point_id);
    sqlite3_bind_int(st, 2, max);
    double sum = 0, *x = NULL;
    int k = 0, cap = 0;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        if (sqlite3_column_type(st, 0) == SQLITE_NULL || !isfinite(sqlite3_column_double(st, 0)))
            continue;
        if (k == cap) {
            cap = cap ? 2 * cap : 64;
            double *nx = realloc(x, (size_t)cap * sizeof *x);
            if (!nx) {
                rc = SQLITE_NOMEM;
                break;
            }
            x = nx;
        }
        x[k] = sqlite3_column_double(st, 0);
        sum += x[k++];
    }
    sqlite3_finalize(st);
    if (rc == SQLITE_DONE) {
        double mean = k ? sum / k : NAN, ss = 0;
        for (int i = 0; i < k; i++)
            ss += (x[i] - mean) * (x[i] - mean);
        ps->usable = k;
        ps->mean = mean;
        ps->rse = k < 2 || mean == 0 ? INFINITY : sqrt(ss / (k - 1) / k) / fabs(mean);
        rc = SQLITE_OK;
    }
    free(x);
    return rc;
}

int store_point_eval(sqlite3 *db, int64_t point_id, const job_rule *r, const char *relax,
                     store_point_state *ps)
{
    memset(ps, 0, sizeof *ps);
    ps->mean = NAN;
    ps->rse = INFINITY;
    int rc = count_rows(db, point_id, r->max, relax, ps);
    if (rc == SQLITE_OK && ps->finished == ps->rows)
        rc = quantity_stats(db, point_id, r->of, r->max, ps);
    if (rc != SQLITE_OK)
        return rc;
    if (ps->finished < ps->rows)
        ps->state = STORE_SAMPLING;
    else if (ps->done >= r->min && ps->rse <= r->target)
        ps->state = STORE_MET;
    else if (ps->n >= r->max)
        ps->state = STORE_MAX_REACHED;
    else if (2 * ps->failed > ps->finished)
        ps->state = STORE_FAILING;
    else
        ps->state = STORE_BATCH_DUE;
    if (!isfinite(r->target))
        ps->rse = NAN; /* the rule asked for no error: none is shown */
    return SQLITE_OK;
}

/* Adds rows idx from .. to - 1 of the run's point i (those missing). Returns the rows added
 * (>= 0), or a SQLite error code as -rc. */
static int add_rows(store *s, int i, int from, int to)
{
    const job *j = s->run_job;
    const net_params *np = &j->points[s->run_index[i]].p.net;
    sqlite3_stmt *st;
    int rc;
    if (from >= to)
        return 0;
    if ((rc = sqlite3_prepare_v2(s->db,
                                 "INSERT INTO realizations (point_id, idx, seed) VALUES (?1, ?2, "
                                 "?3) ON CONFLICT (point_id, idx) DO NOTHING",
                                 -1, &st, NULL)) != SQLITE_OK)
        return -rc;
    int added = 0;
    for (int k = from; k < to; k++) {
        sqlite3_reset(st);
        sqlite3_bind_int64(st, 1, s->run_ids[i]);
        sqlite3_bind_int(st, 2, k);
        sqlite3_bind_int64(st, 3, (sqlite3_int64)canon_seed(j->seed, np->W, np->Q, k));
        if ((rc = sqlite3_step(st)) != SQLITE_DONE) {
            sqlite3_finalize(st);
            return -(rc ? rc : SQLITE_ERROR);
        }
        added += sqlite3_changes(s->db);
    }
    sqlite3_finalize(st);
    s->n_grown += added;
    if (added && from < s->claim_floor)
        s->claim_floor = from; /* the new rows lie below the claims so far */
    return added;
}

/* Adds the next batch of the run's point i (s->run_ids[i]) and of the points of its group
 * (s->run_next, job_rule.group) if it is due. The group waits until every member's rows are
 * finished; then each member is brought to the group's largest n, and one batch more is due
 * when a member's is (store_point_eval) and none is failing: so they keep the same indices.
 * Returns the rows added (>= 0), or a SQLite error code as -rc. Inside the caller's write
 * transaction. */
static int grow_point(store *s, int i)
{
    const job_rule *r = &s->run_job->rule;
    int n_max = 0, due = 0, failing = 0, rc, added = 0;
    int k = i;
    do {
        store_point_state ps;
        if ((rc = store_point_eval(s->db, s->run_ids[k], r,
                                   s->run_job->points[s->run_index[k]].relax, &ps)) != SQLITE_OK)
            return -rc;
        if (ps.state == STORE_SAMPLING)
            return 0;
        n_max = ps.n > n_max ? ps.n : n_max;
        due |= ps.state == STORE_BATCH_DUE;
        failing |= ps.state == STORE_FAILING;
        k = s->run_next[k];
    } while (k != i);
    int end = due && !failing ? (n_max + r->batch < r->max ? n_max + r->batch : r->max) : n_max;
    do {
        store_point_state ps;
        if ((rc = store_point_eval(s->db, s->run_ids[k], r,
                                   s->run_job->points[s->run_index[k]].relax, &ps)) != SQLITE_OK)
            return -rc;
        int a = add_rows(s, k, ps.n, end);
        if (a < 0)
            return a;
        added += a;
        k = s->run_next[k];
    } while (k != i);
    return added;
}

static int run_position(const store *s, int64_t point_id)
{
    int lo = 0, hi = s->n_run - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (s->run_ids[mid] == point_id)
            return mid;
        if (s->run_ids[mid] < point_id)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

int store_grow_after(store *s, int64_t point_id)
{
    if (!s->run_job || !s->run_job->rule.adaptive)
        return 0;
    int i = run_position(s, point_id);
    return i < 0 ? 0 : grow_point(s, i);
}

int store_run_grow(store *s, char *err, size_t errlen)
{
    if (!s->run_job || !s->run_job->rule.adaptive)
        return 0;
    int rc = store_exec(s, "BEGIN IMMEDIATE", "adaptive growth", err, errlen), added = 0;
    int grown0 = s->n_grown; /* store_run_take_grown counts only the growth of the results */
    for (int i = 0; !rc && i < s->n_run; i++) {
        int a = grow_point(s, i);
        if (a < 0)
            return store_sql_fail(s, -a, "adaptive growth", err, errlen);
        added += a;
    }
    s->n_grown = grown0;
    if (!rc)
        rc = store_exec(s, "COMMIT", "adaptive growth", err, errlen);
    return rc ? rc : added;
}

int store_run_take_grown(store *s)
{
    int n = s->n_grown;
    s->n_grown = 0;
    return n;
}

const char *store_state_name(int state)
{
    static const char *const names[] = {"fixed",       "sampling",  "met",
                                        "max reached", "batch due", "failing"};
    return state >= 0 && state <= STORE_FAILING ? names[state] : "?";
}
