/* store_submit.c - submitting a campaign to the store (store_add_campaign, store.h): the
 * campaign, its points and their realizations with their seeds, in one transaction; and
 * dropping one (store_drop_campaign). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canon.h"
#include "err.h"
#include "names.h"
#include "store_impl.h"

/* A failed step returns the SQLite code (never 0) for store_sql_fail. */
static int prepare(store *s, sqlite3_stmt **st, const char *sql)
{
    return sqlite3_prepare_v2(s->db, sql, -1, st, NULL) == SQLITE_OK ? 0 : SQLITE_ERROR;
}

static int step_done(sqlite3_stmt *st)
{
    int rc = sqlite3_step(st);
    return rc == SQLITE_DONE ? 0 : rc ? rc : SQLITE_ERROR;
}

/* A job that names no motor_span takes the default span, strand (job_span_defaulted): on a
 * campaign that already has segment points (made when segment was the default) it would make
 * a campaign of other points. STORE_CONFLICT (rolled back, message in err) then, else 0 or a
 * SQLite code. */
static int check_span(store *s, const job *j, int64_t campaign_id, char *err, size_t errlen)
{
    if (!job_span_defaulted(j))
        return 0;
    sqlite3_stmt *st = NULL;
    int rc = prepare(s, &st, "SELECT count(*) FROM points WHERE campaign_id = ?1 AND "
                             "motor_span = 'segment'");
    if (rc)
        return rc;
    sqlite3_bind_int64(st, 1, campaign_id);
    rc = sqlite3_step(st);
    long long n = rc == SQLITE_ROW ? sqlite3_column_int64(st, 0) : 0;
    sqlite3_finalize(st);
    if (rc != SQLITE_ROW)
        return rc ? rc : SQLITE_ERROR;
    if (n == 0)
        return 0;
    sqlite3_exec(s->db, "ROLLBACK", NULL, NULL, NULL);
    err_set(err, errlen,
            "%s: names no motor_span, so its motors span strands (the default), but the campaign "
            "'%s' in %s has %lld point%s with motor_span segment (the default before): add "
            "'motor_span: segment' to %s to keep the campaign, or 'motor_span: strand' for "
            "strand points beside them; nothing was run",
            j->file, j->name, s->path, n, n == 1 ? "" : "s", j->file);
    return STORE_CONFLICT;
}

/* The campaign of the job's name: found (its job hash into old_hash) or inserted. Returns 0,
 * STORE_CONFLICT (rolled back, message in err) for another seed or a span the campaign does
 * not have (check_span), or a SQLite code. */
static int find_campaign(store *s, const job *j, const char *code_version, store_added *a,
                         char old_hash[17], char *err, size_t errlen)
{
    sqlite3_stmt *st = NULL;
    int rc = prepare(s, &st, "SELECT id, seed, yaml_hash FROM campaigns WHERE name = ?1");
    if (rc)
        return rc;
    store_bind_text(st, 1, j->name);
    rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        a->campaign_id = sqlite3_column_int64(st, 0);
        uint64_t seed = (uint64_t)sqlite3_column_int64(st, 1);
        snprintf(old_hash, 17, "%s", (const char *)sqlite3_column_text(st, 2));
        sqlite3_finalize(st);
        if (seed == j->seed)
            return check_span(s, j, a->campaign_id, err, errlen);
        sqlite3_exec(s->db, "ROLLBACK", NULL, NULL, NULL);
        err_set(err, errlen,
                "%s:%d:%d: seed %llu differs from the seed %llu of the campaign "
                "'%s' already in %s: give this job another name",
                j->file, j->seed_line ? j->seed_line : 1, j->seed_col ? j->seed_col : 1,
                (unsigned long long)j->seed, (unsigned long long)seed, j->name, s->path);
        return STORE_CONFLICT;
    }
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE)
        return rc ? rc : SQLITE_ERROR;
    if ((rc = prepare(s, &st,
                      "INSERT INTO campaigns (name, yaml, yaml_hash, seed, code_version, "
                      "created) VALUES (?1, ?2, ?3, ?4, ?5, " NOW ")")))
        return rc;
    store_bind_text(st, 1, j->name);
    sqlite3_bind_text(st, 2, j->yaml, (int)j->yaml_len, SQLITE_TRANSIENT);
    store_bind_text(st, 3, j->yaml_hash);
    sqlite3_bind_int64(st, 4, (sqlite3_int64)j->seed);
    store_bind_text(st, 5, code_version);
    rc = step_done(st);
    sqlite3_finalize(st);
    if (rc)
        return rc;
    a->campaign_id = sqlite3_last_insert_rowid(s->db);
    a->created = 1;
    return 0;
}

/* Point i of the job (inserted, or found) and its realizations; its id into *pid. */
static int add_point(store *s, const job *j, int i, store_added *a, sqlite3_stmt *ins_p,
                     sqlite3_stmt *sel_p, sqlite3_stmt *ins_r, int64_t *pid)
{
    const job_point *pt = &j->points[i];
    const net_params *np = &pt->p.net;
    int rc;
    sqlite3_reset(ins_p);
    sqlite3_bind_int64(ins_p, 1, a->campaign_id);
    store_bind_text(ins_p, 2, pt->hash);
    sqlite3_bind_int(ins_p, 3, np->W);
    sqlite3_bind_double(ins_p, 4, np->Q);
    sqlite3_bind_double(ins_p, 5, np->kappa);
    sqlite3_bind_double(ins_p, 6, np->rho_m);
    sqlite3_bind_double(ins_p, 7, np->f0);
    sqlite3_bind_double(ins_p, 8, np->rho_m * np->f0);
    store_bind_text(ins_p, 9, motor_name(np->motor));
    sqlite3_bind_int(ins_p, 10, np->n_sub);
    store_bind_text(ins_p, 11, pt->settings);
    store_bind_text(ins_p, 12, pt->canon);
    store_bind_text(ins_p, 13, span_name(np->span));
    if ((rc = step_done(ins_p)))
        return rc;
    if (sqlite3_changes(s->db) == 1) {
        *pid = sqlite3_last_insert_rowid(s->db);
        a->new_points++;
    } else {
        sqlite3_reset(sel_p);
        sqlite3_bind_int64(sel_p, 1, a->campaign_id);
        store_bind_text(sel_p, 2, pt->hash);
        if ((rc = sqlite3_step(sel_p)) != SQLITE_ROW)
            return rc ? rc : SQLITE_ERROR;
        *pid = sqlite3_column_int64(sel_p, 0);
    }
    for (int k = 0; k < j->rule.min; k++) { /* an adaptive rule adds the rest as it goes */
        sqlite3_reset(ins_r);
        sqlite3_bind_int64(ins_r, 1, *pid);
        sqlite3_bind_int(ins_r, 2, k);
        sqlite3_bind_int64(ins_r, 3, (sqlite3_int64)canon_seed(j->seed, np->W, np->Q, k));
        if ((rc = step_done(ins_r)))
            return rc;
        a->new_realizations += sqlite3_changes(s->db);
    }
    return 0;
}

/* Every point of the job with its realizations. */
static int add_points(store *s, const job *j, store_added *a, int64_t *point_ids)
{
    sqlite3_stmt *ins_p = NULL, *sel_p = NULL, *ins_r = NULL;
    int rc;
    if (!(rc = prepare(s, &ins_p,
                       "INSERT INTO points (campaign_id, hash, W, Q, kappa, rho_m, f0, sigma_m, "
                       "motor, n_sub, settings, canonical, motor_span) VALUES (?1, ?2, ?3, ?4, "
                       "?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13) ON CONFLICT (campaign_id, hash) "
                       "DO NOTHING")) &&
        !(rc = prepare(s, &sel_p, "SELECT id FROM points WHERE campaign_id = ?1 AND hash = ?2")) &&
        !(rc = prepare(s, &ins_r,
                       "INSERT INTO realizations (point_id, idx, seed) VALUES (?1, "
                       "?2, ?3) ON CONFLICT (point_id, idx) DO NOTHING")))
        for (int i = 0; i < j->n_points && !rc; i++) {
            int64_t pid = 0;
            rc = add_point(s, j, i, a, ins_p, sel_p, ins_r, &pid);
            if (point_ids)
                point_ids[i] = pid;
        }
    sqlite3_finalize(ins_p);
    sqlite3_finalize(sel_p);
    sqlite3_finalize(ins_r);
    return rc;
}

/* Another job file for this campaign: keep it, and make it the current one. */
static int add_submission(store *s, const job *j, const char *code_version, const store_added *a)
{
    sqlite3_stmt *st = NULL;
    int rc = prepare(s, &st,
                     "INSERT INTO submissions (campaign_id, yaml, yaml_hash, code_version, "
                     "submitted, new_points, new_realizations) VALUES (?1, ?2, ?3, ?4, " NOW
                     ", ?5, ?6) ON CONFLICT (campaign_id, yaml_hash) DO NOTHING");
    if (rc)
        return rc;
    sqlite3_bind_int64(st, 1, a->campaign_id);
    sqlite3_bind_text(st, 2, j->yaml, (int)j->yaml_len, SQLITE_TRANSIENT);
    store_bind_text(st, 3, j->yaml_hash);
    store_bind_text(st, 4, code_version);
    sqlite3_bind_int(st, 5, a->new_points);
    sqlite3_bind_int(st, 6, a->new_realizations);
    rc = step_done(st);
    sqlite3_finalize(st);
    if (rc ||
        (rc = prepare(s, &st, "UPDATE campaigns SET yaml = ?2, yaml_hash = ?3 WHERE id = ?1")))
        return rc;
    sqlite3_bind_int64(st, 1, a->campaign_id);
    sqlite3_bind_text(st, 2, j->yaml, (int)j->yaml_len, SQLITE_TRANSIENT);
    store_bind_text(st, 3, j->yaml_hash);
    rc = step_done(st);
    sqlite3_finalize(st);
    return rc;
}

/* "point ID (W=.. Q=.. kappa=.. rho_M=.. f0=.. motor span)" of the points row id. */
static void point_text(sqlite3_stmt *st, int col, char *buf, size_t len)
{
    snprintf(buf, len, "point %lld (W=%d Q=%.6g kappa=%.6g rho_M=%.6g f0=%.6g %s %s)",
             (long long)sqlite3_column_int64(st, col), sqlite3_column_int(st, col + 1),
             sqlite3_column_double(st, col + 2), sqlite3_column_double(st, col + 3),
             sqlite3_column_double(st, col + 4), sqlite3_column_double(st, col + 5),
             (const char *)sqlite3_column_text(st, col + 6),
             (const char *)sqlite3_column_text(st, col + 7));
}

/* What one stored row (hash, Q, kappa, rho_m, f0, settings, then point_text's columns) is to
 * job point pt: 1 the point itself, 2 a twin (the same parameters, other settings), 3 a near
 * twin (all equal but one of Q, kappa, rho_M, f0 within STORE_NEAR: its index into *k), 0
 * none. */
static int relation(sqlite3_stmt *st, const job_point *pt, int *k)
{
    const net_params *np = &pt->p.net;
    const double mine[4] = {np->Q, np->kappa, np->rho_m, np->f0};
    if (!strcmp((const char *)sqlite3_column_text(st, 0), pt->hash))
        return 1;
    int differ = 0;
    for (int i = 0; i < 4; i++)
        if (sqlite3_column_double(st, 1 + i) != mine[i])
            differ++, *k = i;
    int same = !strcmp((const char *)sqlite3_column_text(st, 5), pt->settings);
    if (!differ)
        return same ? 0 : 2;
    double o = sqlite3_column_double(st, 1 + *k);
    return differ == 1 && same && fabs(o - mine[*k]) <= STORE_NEAR * fmax(fabs(o), fabs(mine[*k]))
               ? 3
               : 0;
}

/* The job's points that are not stored yet and have a twin or a near twin stored under the
 * campaign (relation): their numbers, and the first of each into a. */
static int find_twins(store *s, const job *j, store_added *a)
{
    sqlite3_stmt *st;
    int rc = prepare(s, &st,
                     "SELECT p.hash, p.Q, p.kappa, p.rho_m, p.f0, p.settings, p.id, p.W, p.Q, "
                     "p.kappa, p.rho_m, p.f0, p.motor, p.motor_span FROM points p JOIN campaigns "
                     "c ON c.id = p.campaign_id WHERE c.name = ?1 AND p.W = ?2 AND p.motor = ?3 "
                     "AND p.n_sub = ?4 AND p.motor_span = ?5 ORDER BY p.id");
    static const char *const key[4] = {"Q", "kappa", "rho_M", "f0"};
    for (int i = 0; i < j->n_points && !rc; i++) {
        const job_point *pt = &j->points[i];
        const net_params *np = &pt->p.net;
        sqlite3_reset(st);
        store_bind_text(st, 1, j->name);
        sqlite3_bind_int(st, 2, np->W);
        store_bind_text(st, 3, motor_name(np->motor));
        sqlite3_bind_int(st, 4, np->n_sub);
        store_bind_text(st, 5, span_name(np->span));
        int found[4] = {0}, k = 0;
        char twin[sizeof a->twin_point], old[sizeof a->twin_old], near[sizeof a->near];
        while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
            int r = relation(st, pt, &k);
            if (r == 2 && !found[2]) {
                point_text(st, 6, twin, sizeof twin);
                snprintf(old, sizeof old, "%s", (const char *)sqlite3_column_text(st, 5));
            } else if (r == 3 && !found[3]) {
                char v[32], w[32];
                double o = sqlite3_column_double(st, 1 + k);
                const double mine[4] = {np->Q, np->kappa, np->rho_m, np->f0};
                snprintf(near, sizeof near, "%s = %s is %.2g %% from the stored %s = %s", key[k],
                         canon_format_double(mine[k], v, sizeof v), 100 * fabs(o - mine[k]) / fabs(o),
                         key[k], canon_format_double(o, w, sizeof w));
            }
            found[r] = 1;
        }
        rc = rc == SQLITE_DONE ? 0 : rc;
        if (found[1])
            continue;
        if (found[2] && !a->new_twins++) {
            snprintf(a->twin_point, sizeof a->twin_point, "%s", twin);
            snprintf(a->twin_old, sizeof a->twin_old, "%s", old);
            snprintf(a->twin_new, sizeof a->twin_new, "%s", pt->settings);
        }
        if (found[3] && !a->near_twins++)
            snprintf(a->near, sizeof a->near, "%s", near);
    }
    sqlite3_finalize(st);
    return rc;
}

/* The campaign's realizations rule: the job's, the latest submitted (campaign_rules). */
static int set_rule(store *s, const job *j, int64_t campaign_id)
{
    sqlite3_stmt *st = NULL;
    int rc = prepare(s, &st,
                     "INSERT INTO campaign_rules (campaign_id, adaptive, min, max, batch, target, "
                     "quantity) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7) ON CONFLICT (campaign_id) DO "
                     "UPDATE SET adaptive = excluded.adaptive, min = excluded.min, max = "
                     "excluded.max, batch = excluded.batch, target = excluded.target, quantity = "
                     "excluded.quantity");
    if (rc)
        return rc;
    const job_rule *r = &j->rule;
    sqlite3_bind_int64(st, 1, campaign_id);
    sqlite3_bind_int(st, 2, r->adaptive);
    sqlite3_bind_int(st, 3, r->min);
    sqlite3_bind_int(st, 4, r->max);
    sqlite3_bind_int(st, 5, r->batch);
    if (r->adaptive) {
        if (isfinite(r->target)) { /* a rule without a target: both NULL */
            sqlite3_bind_double(st, 6, r->target);
            store_bind_text(st, 7, job_of_names[r->of]);
        }
    }
    rc = step_done(st);
    sqlite3_finalize(st);
    return rc;
}

int store_add_campaign(store *s, const job *j, const char *code_version, store_added *a,
                       int64_t *point_ids, char *err, size_t errlen)
{
    int rc;
    char old_hash[17] = "";
    memset(a, 0, sizeof *a);
    if ((rc = store_exec(s, "BEGIN IMMEDIATE", "submit", err, errlen)))
        return rc;
    rc = find_campaign(s, j, code_version, a, old_hash, err, errlen);
    if (rc == STORE_CONFLICT)
        return rc;
    if (!rc)
        rc = set_rule(s, j, a->campaign_id);
    if (!rc)
        rc = find_twins(s, j, a);
    if (!rc)
        rc = add_points(s, j, a, point_ids);
    if (!rc && strcmp(old_hash, j->yaml_hash) != 0)
        rc = add_submission(s, j, code_version, a);
    if (rc) {
        rc = store_sql_fail(s, rc, "submit", err, errlen);
        return rc == STORE_OK ? STORE_ERROR : rc;
    }
    return store_exec(s, "COMMIT", "submit", err, errlen);
}

int store_drop_campaign(store *s, const char *name, store_dropped *d, char *err, size_t errlen)
{
    memset(d, 0, sizeof *d);
    if (s->lock_fd < 0) {
        err_set(err, errlen, "%s: dropping a campaign needs the runner lock", s->path);
        return STORE_ERROR;
    }
    static const char *const sql[] = {
        "DELETE FROM curves WHERE realization_id IN (SELECT r.id FROM realizations r JOIN "
        "points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = ?1)",
        "DELETE FROM attempts WHERE realization_id IN (SELECT r.id FROM realizations r JOIN "
        "points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = ?1)",
        "DELETE FROM results WHERE realization_id IN (SELECT r.id FROM realizations r JOIN "
        "points p ON p.id = r.point_id JOIN campaigns c ON c.id = p.campaign_id WHERE c.name = ?1)",
        "DELETE FROM realizations WHERE point_id IN (SELECT p.id FROM points p JOIN campaigns c "
        "ON c.id = p.campaign_id WHERE c.name = ?1)",
        "DELETE FROM points WHERE campaign_id IN (SELECT id FROM campaigns WHERE name = ?1)",
        "DELETE FROM submissions WHERE campaign_id IN (SELECT id FROM campaigns WHERE name = ?1)",
        "DELETE FROM campaign_rules WHERE campaign_id IN (SELECT id FROM campaigns WHERE name = "
        "?1)",
        "DELETE FROM campaigns WHERE name = ?1",
    };
    long long *counts[] = {&d->curves, NULL, &d->results, &d->realizations,
                           &d->points, NULL, NULL,        &d->found};
    int rc = store_exec(s, "BEGIN IMMEDIATE", "drop", err, errlen);
    for (size_t k = 0; !rc && k < sizeof sql / sizeof sql[0]; k++) {
        sqlite3_stmt *st;
        if (sqlite3_prepare_v2(s->db, sql[k], -1, &st, NULL) != SQLITE_OK)
            return store_sql_fail(s, SQLITE_ERROR, "drop", err, errlen);
        store_bind_text(st, 1, name);
        int src = sqlite3_step(st);
        sqlite3_finalize(st);
        if (src != SQLITE_DONE)
            return store_sql_fail(s, src, "drop", err, errlen);
        if (counts[k])
            *counts[k] = sqlite3_changes(s->db);
    }
    return rc ? rc : store_exec(s, "COMMIT", "drop", err, errlen);
}

int store_preview(store *s, const job *j, store_added *a, char *err, size_t errlen)
{
    memset(a, 0, sizeof *a);
    sqlite3_stmt *sel = NULL, *cnt = NULL;
    int rc = prepare(s, &sel,
                     "SELECT p.id FROM points p JOIN campaigns c ON c.id = p.campaign_id WHERE "
                     "c.name = ?1 AND p.hash = ?2");
    if (!rc)
        rc = prepare(s, &cnt, "SELECT count(*) FROM realizations WHERE point_id = ?1 AND idx < ?2");
    for (int i = 0; i < j->n_points && !rc; i++) {
        sqlite3_reset(sel);
        store_bind_text(sel, 1, j->name);
        store_bind_text(sel, 2, j->points[i].hash);
        int src = sqlite3_step(sel);
        if (src == SQLITE_DONE) {
            a->new_points++;
            a->new_realizations += j->realizations;
            continue;
        }
        if (src != SQLITE_ROW) {
            rc = src;
            break;
        }
        sqlite3_reset(cnt);
        sqlite3_bind_int64(cnt, 1, sqlite3_column_int64(sel, 0));
        sqlite3_bind_int(cnt, 2, j->realizations);
        if ((src = sqlite3_step(cnt)) != SQLITE_ROW) {
            rc = src;
            break;
        }
        a->new_realizations += j->realizations - sqlite3_column_int(cnt, 0);
    }
    sqlite3_finalize(sel);
    sqlite3_finalize(cnt);
    if (!rc)
        rc = find_twins(s, j, a);
    return rc ? store_sql_fail(s, rc, "preview", err, errlen) : 0;
}

void store_added_warn(FILE *f, const store_added *a, const char *campaign)
{
    if (a->new_twins)
        fprintf(f,
                "%d of the new points are new only because their settings differ from points "
                "already stored under campaign '%s' (same parameters; tell them apart by "
                "point_summary.settings): the stored %s has %s, the new one %s\n",
                a->new_twins, campaign, a->twin_point, a->twin_old, a->twin_new);
    if (a->near_twins)
        fprintf(f,
                "warning: %d new points lie within %g %% of a point stored under campaign '%s' "
                "in one value: %s; if both mean the same point, write the stored value\n",
                a->near_twins, 100 * STORE_NEAR, campaign, a->near);
}
