/* store.h - the SQLite results store: the one place that knows the schema (schema/NNN_name.sql,
 * compiled in at build time), its forward migrations, the runner lock, the few transactions
 * of a campaign (submit, claim, write a result, fail, release), the summaries of run and
 * status, and the merge of shards. The only SQL of the program is in store*.c. Every function
 * returns 0 (or a count) on success and a negative STORE_* code with a message in err. */
#ifndef MOTORNET_STORE_H
#define MOTORNET_STORE_H

#include <sqlite3.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "job.h"
#include "realize.h"

#define STORE_APPLICATION_ID 0x4d4e4554 /* "MNET" */

enum {
    STORE_OK = 0,
    STORE_ERROR = -1,   /* SQLite or I/O failure */
    STORE_FULL = -2,    /* database or disk full: stop, free space, resume */
    STORE_LOCKED = -3,  /* another live runner holds the database */
    STORE_REFUSED = -4, /* not a motornet database, or written by a newer motornet */
    STORE_CONFLICT = -5 /* the job contradicts the stored campaign (e.g. another seed) */
};

/* The migrations, in order: migration i takes user_version i to i + 1. */
typedef struct {
    const char *file; /* its source, schema/NNN_*.sql (the test compares the two) */
    const char *sql;
} store_migration;
extern const store_migration store_migrations[];
extern const int store_n_migrations; /* == the current schema version */

typedef struct store store;

/* STORE_READ_CURRENT: for reading through this build's views (status, summary): an older
 * store is migrated first where the file can be written, else refused with the reason.
 * STORE_READONLY never writes (merge's shards are read as they are). STORE_READWRITE_ROLLBACK
 * writes with a rollback journal instead of WAL: no -wal and -shm files beside the database,
 * not even while it is read (a merge target on a shared file system, docs/CLUSTER.md). */
enum { STORE_READWRITE = 0, STORE_READONLY = 1, STORE_READ_CURRENT = 2, STORE_READWRITE_ROLLBACK = 3 };

/* Opens (and with STORE_READWRITE creates) the database at path, refusing a file that is not
 * SQLite, a SQLite file of another application (application_id, or tables without it) and a
 * newer schema version, all without changing a byte of it. A read-write open sets WAL,
 * foreign keys and a busy timeout and migrates an older schema forward. */
int store_open(const char *path, int mode, store **out, char *err, size_t errlen);
void store_close(store *s);

/* The connection, for tests (the program itself asks only through store*.c). */
sqlite3 *store_db(store *s);

/* The schema version of the open database. */
int store_version(store *s);

/* Takes the runner lock (an fcntl write lock on the file PATH.lock, held until store_close;
 * the kernel drops it when the process dies, so a crash cannot leave it stuck, and the file
 * itself stays). STORE_LOCKED with the holder's pid in the message when another live runner
 * has it. */
int store_lock(store *s, char *err, size_t errlen);

/* The pid of a live runner holding path's lock (the caller's own lock included), 0 if none. */
long store_runner_pid(const char *path);

/* With the lock held: every row still 'running' belongs to a dead runner and goes back to
 * 'pending' (its attempt stays counted). Returns the number of rows taken back. */
int store_reclaim(store *s, char *err, size_t errlen);

typedef struct {
    int64_t campaign_id;
    int created; /* the campaign is new */
    int new_points, new_realizations;
    int new_twins; /* new points with a stored twin: same parameters, other settings */
    char twin_old[384], twin_new[384]; /* the settings of one such pair */
    char twin_point[160];              /* the stored one of that pair: "point ID (W=.. f0=..)" */
    int near_twins; /* new points one of whose Q, kappa, rho_M, f0 is within STORE_NEAR of a
                       stored point's, all else equal: a value typed another way? */
    char near[320]; /* one of them: "f0 = 0.0063 is 0.38 % from the stored 0.0063245553 ..." */
} store_added;

/* How close a new axis value must be to a stored one to be called a near twin. */
#define STORE_NEAR 0.01

/* Adds the job's campaign, points and realizations (with their seeds) in one transaction;
 * what exists already is left alone, so resubmitting the same job adds nothing and a new
 * axis value adds only the new points. Fills point_ids[i] for job point i (may be NULL).
 * STORE_CONFLICT if a campaign of that name has another seed. */
int store_add_campaign(store *s, const job *j, const char *code_version, store_added *a,
                       int64_t *point_ids, char *err, size_t errlen);

/* The twins (changed settings) and near twins (a value within STORE_NEAR) among a's new
 * points, one line each, naming a stored one; nothing if there are none. */
void store_added_warn(FILE *f, const store_added *a, const char *campaign);

/* What store_add_campaign would add for j (new_points, new_realizations, near_twins), without
 * writing: for validate --db. */
int store_preview(store *s, const job *j, store_added *a, char *err, size_t errlen);

typedef struct {
    long long found; /* 1 if the campaign existed */
    long long points, realizations, results, curves;
} store_dropped;

/* Deletes the campaign named name with its points, realizations, results, curves and
 * submissions in one transaction (the runner lock must be held: store_lock). found = 0 if
 * there is no such campaign. */
int store_drop_campaign(store *s, const char *name, store_dropped *d, char *err, size_t errlen);

/* Restricts the following claims and counts to the job's points (their ids from
 * store_add_campaign) and to realization indices below j->realizations (an adaptive rule's
 * max). j must outlive the run: growth takes its rule and seeds from it. */
int store_run_begin(store *s, const job *j, const int64_t *point_ids, char *err, size_t errlen);

/* After store_run_begin: restricts the run further to shard (0-based) of nshards, the
 * realizations with shard_of(point hash, idx, nshards) == shard (shard.h). */
int store_run_shard(store *s, const job *j, int shard, int nshards, char *err, size_t errlen);

typedef struct {
    int64_t realization_id, point_id;
    int point_index; /* into the job's points */
    int idx, attempts;
    int was_failed; /* it had failed before (a retry) */
    uint64_t seed;
} store_task;

/* Why a realization failed (realizations.failure and attempts.failure): the outcome
 * classes of realize.h (realize_outcome) and one of the runner's own. */
enum {
    STORE_FAILED_RETRY = REALIZE_FAILED_RETRY,     /* another attempt may pass: 'retry' */
    STORE_FAILED_REPEATS = REALIZE_FAILED_REPEATS, /* the same at every attempt with the same
                                                      relaxer settings: 'repeats' */
    STORE_FAILED_PARAMETER                         /* its parameters: never again, 'parameter' */
};

/* "retry", "repeats", "parameter" for STORE_FAILED_*. */
const char *store_failure_name(int kind);

/* Claims one realization of the run: 'pending' ones first, then 'failed' ones that another
 * attempt may pass: never a 'parameter' failure; any other whose last attempt ran with other
 * relaxer settings than the run's point (a larger budget, another method: job_point.relax);
 * else a 'retry' one with fewer than max_attempts attempts, and a 'repeats' one so only when
 * the run retries those (store_run_retry_repeats). In order of (idx, point) so that a partial
 * campaign covers the grid. Marks it 'running' by runner (host:pid). Returns 1 with *t filled,
 * 0 if none is left. */
int store_claim(store *s, int max_attempts, const char *runner, store_task *t, char *err,
                size_t errlen);

/* One transaction: the results row, the curve rows, the realization 'done' with the relaxer
 * settings it ran with, its row in attempts and, under an adaptive rule, the point's next
 * batch if this result finished one that calls for it. */
int store_write_result(store *s, const store_task *t, const realize_result *r, char *err,
                       size_t errlen);

/* The realization 'failed' (kind STORE_FAILED_*) with its error message (kept), wall time
 * and relaxer settings, its row in attempts (and, as store_write_result, the next batch), in
 * one transaction. */
int store_fail(store *s, const store_task *t, int kind, const char *message, double wall_s,
               char *err, size_t errlen);

/* Gives an unfinished claim back ('pending', the attempt not counted): a clean interruption. */
int store_release(store *s, const store_task *t, char *err, size_t errlen);

/* ---- adaptive sampling (store_adapt.c; the rule is job.h's job_rule) */

/* Where a point stands under an adaptive rule. */
enum {
    STORE_SAMPLING = 1, /* some of its realizations are not finished (done or failed) */
    STORE_MET,          /* all finished, at least min done and the rel. s.e. <= the target */
    STORE_MAX_REACHED,  /* all finished, not met, and n = max */
    STORE_BATCH_DUE,    /* all finished, not met (fewer than min done or above the target),
                           n < max: a run adds a batch */
    STORE_FAILING       /* as batch due, but more than half of the finished ones failed: none */
};

typedef struct {
    int n;                            /* its realizations below the rule's max are idx 0 .. n - 1 */
    int rows, finished, failed, done; /* done = finished - failed */
    int usable;       /* done, stable (G >= 0), with a finite value of the rule's quantity */
    double mean, rse; /* of the quantity over the usable ones (rse INFINITY below 2 values,
                         NAN under a rule without a target) */
    int state;        /* STORE_SAMPLING .. STORE_FAILING */
} store_point_state;

/* "sampling", "met", "max reached", "batch due", "failing" (and "fixed" for 0). */
const char *store_state_name(int state);

/* After store_run_begin (and store_run_shard): with an adaptive rule, adds the next batch of
 * every point of the run for which it is due, in one transaction: the catch-up of a resumed
 * run, of a changed rule and of merged shards. Returns the rows added (>= 0). */
int store_run_grow(store *s, char *err, size_t errlen);

/* The rows added by adaptive growth since the last call: by the results and failures that
 * finished a batch (store_run_grow returns its own). */
int store_run_take_grown(store *s);

typedef struct {
    long long total, done, failed, pending, running;
    long long exhausted; /* failed and not claimed again by this run (store_claim) */
    long long exhausted_kind[STORE_FAILED_PARAMETER + 1]; /* of those, by STORE_FAILED_* */
    long long other_relax; /* failed with other relaxer settings than the run's: retried */
} store_counts;

/* Counts over the run's realizations (after store_run_begin). */
int store_run_counts(store *s, int max_attempts, store_counts *c, char *err, size_t errlen);

/* Whether this run's claims and counts take the 'repeats' failures of its relaxer settings
 * too, each once (not those that this runner failed itself); off after store_run_begin. */
void store_run_retry_repeats(store *s, int on);

/* ---- reading summaries (store_status.c): a query's rows one at a time. */
typedef struct store_rows store_rows;

/* One point from the point_summary view: the run's (after store_run_begin) or a campaign's. */
typedef struct {
    char campaign[128];
    long long point_id; /* points.id: what draw --point takes */
    int W, n_sub, n, n_unstable;
    double Q, kappa, rho_m, f0;
    char motor[24], motor_span[16]; /* the model (dipole, restlength); segment or strand */
    int has_G, has_G_se, has_G_G0, has_G_G0_se; /* 0 where the view has NULL */
    double G, G_se, G_G0, G_G0_se;
    store_point_state ad; /* under the run's adaptive rule (ad.state 0 for a fixed count) */
} store_point_row;

/* The run's points, ordered by their parameters: W, Q, kappa, rho_M, f0, motor, motor_span,
 * n_sub, then settings (so that added values take their place among the others). */
int store_run_summary(store *s, store_rows **out, char *err, size_t errlen);
/* Every stored point (only the named campaign's if not NULL): campaign by campaign (in the
 * order they were created), each ordered by its parameters. */
int store_summary(store *s, const char *campaign, store_rows **out, char *err, size_t errlen);
/* 1 with the next row in *r, 0 after the last one, STORE_ERROR with the message in err. */
int store_run_summary_next(store_rows *q, store_point_row *r, char *err, size_t errlen);

/* One point of a campaign with its realizations counted by status. */
typedef struct {
    long long campaign_id, point_id;
    char name[128], created[40];
    int W, n_sub;
    double Q, kappa, rho_m, f0;
    char motor[24], motor_span[16]; /* the model (dipole, restlength); segment or strand */
    long long count[5];             /* realizations: total, done, failed, pending, running */
    int has_wall;                   /* a done realization exists: wall is their mean wall time */
    double wall;
    long long unstable;   /* done realizations unstable to shear (G < 0) */
    job_rule rule;        /* the campaign's (rule.adaptive 0 for a fixed count) */
    store_point_state ad; /* under an adaptive rule (ad.state 0 for a fixed count) */
} store_status_row;

/* Every point of every campaign (only of the one named campaign if not NULL), campaign by
 * campaign, each ordered by its parameters. */
int store_status(store *s, const char *campaign, store_rows **out, char *err, size_t errlen);
int store_status_next(store_rows *q, store_status_row *r, char *err, size_t errlen);

void store_rows_close(store_rows *q);

/* A stored realization with what it takes to compute it again: its point's hash and the job
 * files of its campaign (every submission, the latest first), whose expansion holds the point. */
typedef struct {
    long long realization_id, point_id;
    int idx;
    uint64_t seed;
    char hash[17], campaign[128];
    int n_yaml;
    char **yaml;
} store_realization;

/* The realization with id rid (if rid >= 0), else that of point pid with index idx. 1 found
 * (free with store_realization_free), 0 no such realization, STORE_ERROR with the message. */
int store_find_realization(store *s, long long rid, long long pid, int idx, store_realization *out,
                           char *err, size_t errlen);
void store_realization_free(store_realization *r);

/* ---- merging shards (store_merge.c) */

/* A campaign as merge compares them. */
typedef struct {
    char name[64], yaml_hash[17];
    long long seed;
} store_campaign_id;

typedef struct {
    store_campaign_id *c;
    int n, cap;
} store_campaigns;

/* Appends c to cs (free cs->c when done). 0, or -1 out of memory. */
int store_campaigns_add(store_campaigns *cs, const store_campaign_id *c);

/* The campaigns of an open store (path for messages), appended to cs in id order. */
int store_read_campaigns(store *s, const char *path, store_campaigns *cs, char *err, size_t errlen);

typedef struct {
    long long new_real, updated, results, curves, missing, in_shard_done;
} store_merge_counts;

/* Call before the first store_open of the process: lets ATTACH open a shard read-only. */
void store_merge_begin(void);

/* Merges the shard database at path into s (open read-write, locked) in one transaction,
 * counting what came in (missing: realizations of its campaigns still not done in s).
 * STORE_REFUSED if the shard's seeds differ from s's. */
int store_merge_shard(store *s, const char *path, store_merge_counts *mc, char *err, size_t errlen);

#endif
