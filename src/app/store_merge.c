/* store_merge.c - merging a shard database into the store (store.h, for `motornet merge`):
 * ATTACH the shard read-only and one transaction of INSERT ... SELECT keyed by (campaign name,
 * point hash, realization idx): new rows come in, a done realization of the shard replaces a
 * pending or failed one of the target, and a done one of the target is never touched. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "store_impl.h"

void store_merge_begin(void)
{
    sqlite3_config(SQLITE_CONFIG_URI, 1); /* ATTACH 'file:...?mode=ro' (a no-op if started) */
}

int store_campaigns_add(store_campaigns *cs, const store_campaign_id *c)
{
    if (cs->n == cs->cap) {
        int cap = cs->cap ? 2 * cs->cap : 4;
        store_campaign_id *p = realloc(cs->c, (size_t)cap * sizeof *p);
        if (!p)
            return -1;
        cs->c = p, cs->cap = cap;
    }
    cs->c[cs->n++] = *c;
    return 0;
}

/* The campaigns of an open store. */
int store_read_campaigns(store *s, const char *path, store_campaigns *cs, char *err, size_t errlen)
{
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(store_db(s), "SELECT name, yaml_hash, seed FROM campaigns ORDER BY id",
                           -1, &st, NULL) != SQLITE_OK) {
        err_set(err, errlen, "%s: cannot read its campaigns: %s", path,
                sqlite3_errmsg(store_db(s)));
        return -1;
    }
    int rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        store_campaign_id c;
        snprintf(c.name, sizeof c.name, "%s", (const char *)sqlite3_column_text(st, 0));
        snprintf(c.yaml_hash, sizeof c.yaml_hash, "%s", (const char *)sqlite3_column_text(st, 1));
        c.seed = sqlite3_column_int64(st, 2);
        if (store_campaigns_add(cs, &c)) {
            sqlite3_finalize(st);
            err_set(err, errlen, "out of memory");
            return -1;
        }
    }
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) {
        err_set(err, errlen, "%s: cannot read its campaigns: %s", path,
                sqlite3_errmsg(store_db(s)));
        return -1;
    }
    return 0;
}

/* A file name as a read-only SQLite URI ("file:" + the path percent-escaped + "?mode=ro"). */
static int ro_uri(const char *path, char *out, size_t len)
{
    size_t o = 0;
    int n = snprintf(out, len, "file:");
    o = (size_t)n;
    for (const char *p = path; *p; p++) {
        unsigned char c = (unsigned char)*p;
        int plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    strchr("/._-~", c);
        if (o + 4 >= len)
            return -1;
        if (plain)
            out[o++] = (char)c;
        else
            o += (size_t)snprintf(out + o, len - o, "%%%02X", c);
    }
    if (o + 10 >= len)
        return -1;
    snprintf(out + o, len - o, "?mode=ro");
    return 0;
}

/* The statements of one shard's transaction, in order; the name says what it counts. */
static const struct {
    const char *what, *sql;
} merge_steps[] = {
    {NULL, "CREATE TEMP TABLE IF NOT EXISTS merge_map (sid INTEGER PRIMARY KEY, mpoint INTEGER "
           "NOT NULL, idx INTEGER NOT NULL, srank INTEGER NOT NULL, mid INTEGER, mrank INTEGER); "
           "DELETE FROM temp.merge_map"},
    {"campaigns", "INSERT INTO main.campaigns (name, yaml, yaml_hash, seed, code_version, "
                  "created) SELECT name, yaml, yaml_hash, seed, code_version, created FROM "
                  "shard.campaigns WHERE true ON CONFLICT (name) DO NOTHING"},
    {NULL, "INSERT INTO main.submissions (campaign_id, yaml, yaml_hash, code_version, submitted, "
           "new_points, new_realizations) SELECT mc.id, ss.yaml, ss.yaml_hash, ss.code_version, "
           "ss.submitted, ss.new_points, ss.new_realizations FROM shard.submissions ss JOIN "
           "shard.campaigns sc ON sc.id = ss.campaign_id JOIN main.campaigns mc ON mc.name = "
           "sc.name WHERE true ON CONFLICT (campaign_id, yaml_hash) DO NOTHING"},
    /* the rule of a campaign new to the target (the target's own rule stays) */
    {NULL, "INSERT INTO main.campaign_rules (campaign_id, adaptive, min, max, batch, target, "
           "quantity) SELECT mc.id, sr.adaptive, sr.min, sr.max, sr.batch, sr.target, "
           "sr.quantity FROM shard.campaign_rules sr JOIN shard.campaigns sc ON sc.id = "
           "sr.campaign_id JOIN main.campaigns mc ON mc.name = sc.name WHERE true ON CONFLICT "
           "(campaign_id) DO NOTHING"},
    {"points", "INSERT INTO main.points (campaign_id, hash, W, Q, kappa, rho_m, f0, sigma_m, "
               "motor, n_sub, settings, canonical, motor_span) SELECT mc.id, sp.hash, sp.W, sp.Q, "
               "sp.kappa, sp.rho_m, sp.f0, sp.sigma_m, sp.motor, sp.n_sub, sp.settings, "
               "sp.canonical, sp.motor_span FROM "
               "shard.points sp JOIN shard.campaigns sc ON sc.id = sp.campaign_id JOIN "
               "main.campaigns mc ON mc.name = sc.name WHERE true ON CONFLICT (campaign_id, hash) "
               "DO NOTHING"},
    /* rank: done 3 > failed 2 > pending, running 1 (a 'running' row's runner is dead or
     * elsewhere: it comes in as pending) */
    {NULL, "INSERT INTO temp.merge_map (sid, mpoint, idx, srank, mid, mrank) SELECT sr.id, mp.id, "
           "sr.idx, CASE sr.status WHEN 'done' THEN 3 WHEN 'failed' THEN 2 ELSE 1 END, mr.id, "
           "CASE mr.status WHEN 'done' THEN 3 WHEN 'failed' THEN 2 ELSE 1 END FROM "
           "shard.realizations sr JOIN shard.points sp ON sp.id = sr.point_id JOIN "
           "shard.campaigns sc ON sc.id = sp.campaign_id JOIN main.campaigns mc ON mc.name = "
           "sc.name JOIN main.points mp ON mp.campaign_id = mc.id AND mp.hash = sp.hash LEFT "
           "JOIN main.realizations mr ON mr.point_id = mp.id AND mr.idx = sr.idx"},
    {"seed check", "SELECT count(*) FROM temp.merge_map m JOIN main.realizations r ON r.id = "
                   "m.mid JOIN shard.realizations sr ON sr.id = m.sid WHERE r.seed != sr.seed"},
    {"new realizations",
     "INSERT INTO main.realizations (point_id, idx, seed, status, attempts, error, runner, "
     "started, finished, wall_s, iterations, n_nodes, n_bonds, stop_reason, relax_fallback, "
     "failure, relax, stop_rule, stop_ftol) SELECT m.mpoint, "
     "m.idx, sr.seed, CASE WHEN sr.status = 'running' THEN 'pending' ELSE sr.status END, "
     "sr.attempts, sr.error, CASE WHEN sr.status = 'running' THEN NULL ELSE sr.runner END, CASE "
     "WHEN sr.status = 'running' THEN NULL ELSE sr.started END, sr.finished, sr.wall_s, "
     "sr.iterations, sr.n_nodes, sr.n_bonds, sr.stop_reason, sr.relax_fallback, sr.failure, "
     "sr.relax, sr.stop_rule, sr.stop_ftol FROM temp.merge_map m JOIN "
     "shard.realizations sr ON sr.id = m.sid WHERE m.mid IS NULL ORDER BY m.mpoint, m.idx"},
    {NULL, "UPDATE temp.merge_map SET mid = (SELECT r.id FROM main.realizations r WHERE "
           "r.point_id = merge_map.mpoint AND r.idx = merge_map.idx), mrank = 0 WHERE mid IS "
           "NULL"},
    {"updated realizations",
     "UPDATE main.realizations AS r SET status = sr.status, attempts = sr.attempts, error = "
     "sr.error, runner = sr.runner, started = sr.started, finished = sr.finished, wall_s = "
     "sr.wall_s, iterations = sr.iterations, n_nodes = sr.n_nodes, n_bonds = sr.n_bonds, "
     "stop_reason = sr.stop_reason, relax_fallback = sr.relax_fallback, failure = sr.failure, "
     "relax = sr.relax, stop_rule = sr.stop_rule, stop_ftol = sr.stop_ftol FROM temp.merge_map m "
     "JOIN shard.realizations sr ON sr.id = "
     "m.sid WHERE r.id = m.mid AND m.mrank > 0 AND m.srank > m.mrank"},
    {"results",
     "INSERT INTO main.results (realization_id, G, G_fd, G0, G_aff, Gamma, sigma_c, energy, "
     "e_stretch, e_bend, e_motor, bend_fraction, sigma0, max_force, converged, folded_fraction, "
     "n_crosslinks, n_motors, n_filaments, maxwell, evaluations, motor_length_mean, "
     "folded_m1, folded_m2, folded_m3, folded_m4, shear_unstable, Gamma0) SELECT m.mid, s.G, "
     "s.G_fd, s.G0, s.G_aff, s.Gamma, s.sigma_c, s.energy, s.e_stretch, s.e_bend, s.e_motor, "
     "s.bend_fraction, s.sigma0, s.max_force, s.converged, s.folded_fraction, s.n_crosslinks, "
     "s.n_motors, s.n_filaments, s.maxwell, s.evaluations, s.motor_length_mean, s.folded_m1, "
     "s.folded_m2, s.folded_m3, s.folded_m4, s.shear_unstable, s.Gamma0 FROM temp.merge_map m "
     "JOIN "
     "shard.results s ON s.realization_id = m.sid WHERE m.srank = 3 AND m.mrank < 3 ORDER BY "
     "m.mid ON CONFLICT (realization_id) DO NOTHING"},
    {"curves", "INSERT INTO main.curves (realization_id, step, gamma, sigma, K, energy, "
               "bend_fraction) SELECT m.mid, c.step, c.gamma, c.sigma, c.K, c.energy, "
               "c.bend_fraction FROM temp.merge_map m JOIN shard.curves c ON c.realization_id = "
               "m.sid WHERE m.srank = 3 AND m.mrank < 3 ORDER BY m.mid, c.step ON CONFLICT "
               "(realization_id, step) DO NOTHING"},
    /* the attempts made in the shard (those the target has already stay) */
    {NULL, "INSERT INTO main.attempts (realization_id, attempt, relax, status, failure, error, "
           "wall_s, finished) SELECT m.mid, a.attempt, a.relax, a.status, a.failure, a.error, "
           "a.wall_s, a.finished FROM temp.merge_map m JOIN shard.attempts a ON "
           "a.realization_id = m.sid WHERE true ON CONFLICT (realization_id, attempt) DO "
           "NOTHING"},
    {"missing", "SELECT count(*) FROM main.realizations r JOIN main.points p ON p.id = "
                "r.point_id JOIN main.campaigns c ON c.id = p.campaign_id WHERE r.status != "
                "'done' AND c.name IN (SELECT name FROM shard.campaigns)"},
};
#define N_STEPS (int)(sizeof merge_steps / sizeof merge_steps[0])

int store_merge_shard(store *s, const char *path, store_merge_counts *mc, char *err, size_t errlen)
{
    sqlite3 *db = s->db;
    char uri[4200];
    memset(mc, 0, sizeof *mc);
    if (ro_uri(path, uri, sizeof uri)) {
        err_set(err, errlen, "%s: path too long", path);
        return STORE_ERROR;
    }
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(db, "ATTACH ?1 AS shard", -1, &st, NULL) != SQLITE_OK) {
        err_set(err, errlen, "%s: cannot attach: %s", path, sqlite3_errmsg(db));
        return STORE_ERROR;
    }
    sqlite3_bind_text(st, 1, uri, -1, SQLITE_STATIC);
    int rc = sqlite3_step(st);
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) {
        err_set(err, errlen, "%s: cannot attach: %s", path, sqlite3_errmsg(db));
        return STORE_ERROR;
    }
    int status = 0;
    if (sqlite3_exec(db, "BEGIN IMMEDIATE", NULL, NULL, NULL) != SQLITE_OK) {
        err_set(err, errlen, "%s: cannot begin: %s", path, sqlite3_errmsg(db));
        status = STORE_ERROR;
    }
    for (int i = 0; i < N_STEPS && !status; i++) {
        if (!merge_steps[i].what || !strcmp(merge_steps[i].what, "campaigns")) {
            char *e = NULL;
            if (sqlite3_exec(db, merge_steps[i].sql, NULL, NULL, &e) != SQLITE_OK) {
                err_set(err, errlen, "%s: merge: %s", path, e ? e : sqlite3_errmsg(db));
                status = sqlite3_errcode(db) == SQLITE_FULL ? STORE_FULL : STORE_ERROR;
            }
            sqlite3_free(e);
            continue;
        }
        if (sqlite3_prepare_v2(db, merge_steps[i].sql, -1, &st, NULL) != SQLITE_OK) {
            err_set(err, errlen, "%s: merge (%s): %s", path, merge_steps[i].what,
                    sqlite3_errmsg(db));
            status = STORE_ERROR;
            break;
        }
        rc = sqlite3_step(st);
        long long n = rc == SQLITE_ROW ? sqlite3_column_int64(st, 0) : sqlite3_changes(db);
        if (rc == SQLITE_ROW)
            rc = sqlite3_step(st);
        sqlite3_finalize(st);
        if (rc != SQLITE_DONE) {
            err_set(err, errlen, "%s: merge (%s): %s", path, merge_steps[i].what,
                    sqlite3_errmsg(db));
            status = sqlite3_errcode(db) == SQLITE_FULL ? STORE_FULL : STORE_ERROR;
            break;
        }
        const char *w = merge_steps[i].what;
        if (!strcmp(w, "seed check") && n > 0) {
            err_set(err, errlen,
                    "%s: %lld realizations have other seeds than in the target: "
                    "not the same campaign (refusing)",
                    path, n);
            status = STORE_REFUSED;
        } else if (!strcmp(w, "new realizations"))
            mc->new_real = n;
        else if (!strcmp(w, "updated realizations"))
            mc->updated = n;
        else if (!strcmp(w, "results"))
            mc->results = n;
        else if (!strcmp(w, "curves"))
            mc->curves = n;
        else if (!strcmp(w, "missing"))
            mc->missing = n;
    }
    if (!status && sqlite3_exec(db, "COMMIT", NULL, NULL, NULL) != SQLITE_OK) {
        err_set(err, errlen, "%s: commit: %s", path, sqlite3_errmsg(db));
        status = sqlite3_errcode(db) == SQLITE_FULL ? STORE_FULL : STORE_ERROR;
    }
    if (status && !sqlite3_get_autocommit(db))
        sqlite3_exec(db, "ROLLBACK", NULL, NULL, NULL);
    sqlite3_exec(db, "DETACH shard", NULL, NULL, NULL);
    return status;
}
