/* store_status.c - the store's summaries for `run` and `status` (store.h): the point summary
 * of a run and the per-point counts of the campaigns, read one row at a time. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "store_impl.h"

struct store_rows {
    sqlite3 *db;
    sqlite3_stmt *st;
    job_rule rule;    /* of the run (store_run_summary), or of the row's campaign */
    int per_row_rule; /* store_summary: the rule is read with each row */
};

/* The adaptive state of the row's point into *ps (rule r), or 0 with ps->state 0 if fixed. */
static int eval(store_rows *q, int64_t point_id, const job_rule *r, store_point_state *ps,
                char *err, size_t errlen)
{
    memset(ps, 0, sizeof *ps);
    if (!r->adaptive || store_point_eval(q->db, point_id, r, NULL, ps) == SQLITE_OK)
        return 0;
    err_set(err, errlen, "%s", sqlite3_errmsg(q->db));
    return STORE_ERROR;
}

static int rows_open(store *s, const char *sql, store_rows **out, char *err, size_t errlen)
{
    *out = NULL;
    store_rows *q = calloc(1, sizeof *q);
    if (!q) {
        err_set(err, errlen, "out of memory");
        return STORE_ERROR;
    }
    q->db = store_db(s);
    if (sqlite3_prepare_v2(q->db, sql, -1, &q->st, NULL) != SQLITE_OK) {
        err_set(err, errlen, "%s", sqlite3_errmsg(q->db));
        free(q);
        return STORE_ERROR;
    }
    *out = q;
    return 0;
}

/* 1 at a row, 0 at the end, STORE_ERROR with the message. */
static int rows_step(store_rows *q, char *err, size_t errlen)
{
    int rc = sqlite3_step(q->st);
    if (rc == SQLITE_ROW)
        return 1;
    if (rc == SQLITE_DONE)
        return 0;
    err_set(err, errlen, "%s", sqlite3_errmsg(q->db));
    return STORE_ERROR;
}

static void text(sqlite3_stmt *st, int col, char *buf, size_t len)
{
    snprintf(buf, len, "%s", (const char *)sqlite3_column_text(st, col));
}

void store_rows_close(store_rows *q)
{
    if (!q)
        return;
    sqlite3_finalize(q->st);
    free(q);
}

#define SUMMARY_COLS                                                                               \
    "SELECT ps.campaign, ps.W, ps.Q, ps.kappa, ps.rho_m, ps.f0, ps.motor, ps.motor_span, "         \
    "ps.n_sub, ps.n, ps.n_unstable, ps.G, ps.G_se, ps.G_G0, ps.G_G0_se, ps.point_id "

/* The order of a table's points (store.h): by the parameters in the order of the columns,
 * then settings (twin points); t is the alias of the points' table, with its dot. */
#define PARAM_ORDER(t)                                                                             \
    t "W, " t "Q, " t "kappa, " t "rho_m, " t "f0, " t "motor, " t "motor_span, " t "n_sub, " t    \
      "settings"

int store_run_summary(store *s, store_rows **out, char *err, size_t errlen)
{
    int rc = rows_open(s,
                       SUMMARY_COLS
                       "FROM point_summary ps JOIN temp.run_points t ON "
                       "t.point_id = ps.point_id ORDER BY " PARAM_ORDER("ps.") ", ps.point_id",
                       out, err, errlen);
    if (rc == 0 && s->run_job)
        (*out)->rule = s->run_job->rule;
    return rc;
}

/* The columns of the rule of campaign c (no row: a fixed count). Every store that is read has
 * campaign_rules: store_open migrates an older one or refuses it. */
#define RULE_COLS "cr.adaptive, cr.min, cr.max, cr.batch, cr.target, cr.quantity"

/* The rule in the six RULE_COLS columns from col on (all NULL: a fixed count). */
static void read_rule(sqlite3_stmt *st, int col, job_rule *u)
{
    memset(u, 0, sizeof *u);
    u->adaptive = sqlite3_column_int(st, col) == 1;
    u->min = sqlite3_column_int(st, col + 1);
    u->max = sqlite3_column_int(st, col + 2);
    u->batch = sqlite3_column_int(st, col + 3);
    u->target = sqlite3_column_type(st, col + 4) == SQLITE_NULL
                    ? INFINITY /* none */
                    : sqlite3_column_double(st, col + 4);
    const char *of = (const char *)sqlite3_column_text(st, col + 5);
    for (int k = 0; of && job_of_names[k]; k++)
        if (!strcmp(of, job_of_names[k]))
            u->of = k;
}

int store_summary(store *s, const char *campaign, store_rows **out, char *err, size_t errlen)
{
    int rc = rows_open(s,
                       SUMMARY_COLS ", " RULE_COLS " FROM point_summary ps LEFT JOIN campaign_rules "
                                    "cr ON cr.campaign_id = ps.campaign_id WHERE ?1 IS NULL OR "
                                    "ps.campaign = ?1 ORDER BY ps.campaign_id, " PARAM_ORDER("ps.")
                                    ", ps.point_id",
                       out, err, errlen);
    if (rc == 0) {
        (*out)->per_row_rule = 1;
        if (campaign)
            sqlite3_bind_text((*out)->st, 1, campaign, -1, SQLITE_TRANSIENT);
    }
    return rc;
}

/* The column as a double, with *has 0 where it is NULL. */
static double opt_real(sqlite3_stmt *st, int col, int *has)
{
    *has = sqlite3_column_type(st, col) != SQLITE_NULL;
    return sqlite3_column_double(st, col);
}

int store_run_summary_next(store_rows *q, store_point_row *r, char *err, size_t errlen)
{
    int rc = rows_step(q, err, errlen);
    if (rc != 1)
        return rc;
    sqlite3_stmt *st = q->st;
    text(st, 0, r->campaign, sizeof r->campaign);
    r->W = sqlite3_column_int(st, 1);
    r->Q = sqlite3_column_double(st, 2);
    r->kappa = sqlite3_column_double(st, 3);
    r->rho_m = sqlite3_column_double(st, 4);
    r->f0 = sqlite3_column_double(st, 5);
    text(st, 6, r->motor, sizeof r->motor);
    text(st, 7, r->motor_span, sizeof r->motor_span);
    r->n_sub = sqlite3_column_int(st, 8);
    r->n = sqlite3_column_int(st, 9);
    r->n_unstable = sqlite3_column_int(st, 10);
    r->G = opt_real(st, 11, &r->has_G);
    r->G_se = opt_real(st, 12, &r->has_G_se);
    r->G_G0 = opt_real(st, 13, &r->has_G_G0);
    r->G_G0_se = opt_real(st, 14, &r->has_G_G0_se);
    r->point_id = sqlite3_column_int64(st, 15);
    if (q->per_row_rule) /* summary: each campaign's own rule */
        read_rule(st, 16, &q->rule);
    return eval(q, r->point_id, &q->rule, &r->ad, err, errlen) ? STORE_ERROR : 1;
}

int store_status(store *s, const char *campaign, store_rows **out, char *err, size_t errlen)
{
    const char *sql =
        "SELECT c.id, c.name, c.created, p.W, p.Q, p.kappa, p.rho_m, p.f0, "
        "p.motor, p.n_sub, "
        "count(*), total(r.status = 'done'), "
        "total(r.status = 'failed'), total(r.status = 'pending'), "
        "total(r.status = 'running'), avg(CASE WHEN r.status = 'done' THEN "
        "r.wall_s END), p.id, " RULE_COLS ", total(r.status = 'done' AND s.shear_unstable = 1), "
        "p.motor_span FROM campaigns c "
        "JOIN points p ON p.campaign_id = c.id JOIN realizations r ON r.point_id = p.id "
        "LEFT JOIN results s ON s.realization_id = r.id "
        "LEFT JOIN campaign_rules cr ON cr.campaign_id = c.id WHERE ?1 IS NULL OR c.name = "
        "?1 GROUP BY p.id ORDER BY c.id, " PARAM_ORDER("p.") ", p.id";
    int rc = rows_open(s, sql, out, err, errlen);
    if (rc == 0 && campaign)
        sqlite3_bind_text((*out)->st, 1, campaign, -1, SQLITE_STATIC);
    return rc;
}

int store_status_next(store_rows *q, store_status_row *r, char *err, size_t errlen)
{
    int rc = rows_step(q, err, errlen);
    if (rc != 1)
        return rc;
    sqlite3_stmt *st = q->st;
    r->campaign_id = sqlite3_column_int64(st, 0);
    text(st, 1, r->name, sizeof r->name);
    text(st, 2, r->created, sizeof r->created);
    r->W = sqlite3_column_int(st, 3);
    r->Q = sqlite3_column_double(st, 4);
    r->kappa = sqlite3_column_double(st, 5);
    r->rho_m = sqlite3_column_double(st, 6);
    r->f0 = sqlite3_column_double(st, 7);
    text(st, 8, r->motor, sizeof r->motor);
    r->n_sub = sqlite3_column_int(st, 9);
    for (int k = 0; k < 5; k++)
        r->count[k] = sqlite3_column_int64(st, 10 + k);
    r->has_wall = sqlite3_column_type(st, 15) != SQLITE_NULL;
    r->wall = sqlite3_column_double(st, 15);
    r->point_id = sqlite3_column_int64(st, 16);
    r->unstable = sqlite3_column_int64(st, 23);
    text(st, 24, r->motor_span, sizeof r->motor_span);
    read_rule(st, 17, &r->rule);
    return eval(q, r->point_id, &r->rule, &r->ad, err, errlen) ? STORE_ERROR : 1;
}

int store_find_realization(store *s, long long rid, long long pid, int idx, store_realization *out,
                           char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    sqlite3 *db = store_db(s);
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(db,
                           "SELECT r.id, r.point_id, r.idx, r.seed, p.hash, c.name, c.id FROM "
                           "realizations r JOIN points p ON p.id = r.point_id JOIN campaigns c ON "
                           "c.id = p.campaign_id WHERE CASE WHEN ?1 >= 0 THEN r.id = ?1 ELSE "
                           "r.point_id = ?2 AND r.idx = ?3 END",
                           -1, &st, NULL) != SQLITE_OK) {
        err_set(err, errlen, "%s", sqlite3_errmsg(db));
        return STORE_ERROR;
    }
    sqlite3_bind_int64(st, 1, rid);
    sqlite3_bind_int64(st, 2, pid);
    sqlite3_bind_int(st, 3, idx);
    int rc = sqlite3_step(st);
    long long cid = 0;
    if (rc == SQLITE_ROW) {
        out->realization_id = sqlite3_column_int64(st, 0);
        out->point_id = sqlite3_column_int64(st, 1);
        out->idx = sqlite3_column_int(st, 2);
        out->seed = (uint64_t)sqlite3_column_int64(st, 3);
        text(st, 4, out->hash, sizeof out->hash);
        text(st, 5, out->campaign, sizeof out->campaign);
        cid = sqlite3_column_int64(st, 6);
    }
    sqlite3_finalize(st);
    if (rc != SQLITE_ROW) {
        if (rc != SQLITE_DONE)
            err_set(err, errlen, "%s", sqlite3_errmsg(db));
        return rc == SQLITE_DONE ? 0 : STORE_ERROR;
    }
    if (sqlite3_prepare_v2(db,
                           "SELECT yaml FROM submissions WHERE campaign_id = ?1 ORDER BY id DESC",
                           -1, &st, NULL) != SQLITE_OK) {
        err_set(err, errlen, "%s", sqlite3_errmsg(db));
        return STORE_ERROR;
    }
    sqlite3_bind_int64(st, 1, cid);
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        char **m = realloc(out->yaml, (size_t)(out->n_yaml + 1) * sizeof *m);
        if (m)
            out->yaml = m;
        const char *y = (const char *)sqlite3_column_text(st, 0);
        char *c = y ? strdup(y) : NULL;
        if (!m || !c) {
            free(c);
            rc = SQLITE_NOMEM;
            break;
        }
        out->yaml[out->n_yaml++] = c;
    }
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) {
        err_set(err, errlen, "reading the campaign's job files: %s", sqlite3_errstr(rc));
        store_realization_free(out);
        return STORE_ERROR;
    }
    return 1;
}

void store_realization_free(store_realization *r)
{
    for (int i = 0; i < r->n_yaml; i++)
        free(r->yaml[i]);
    free(r->yaml);
    r->yaml = NULL;
    r->n_yaml = 0;
}
