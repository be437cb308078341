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
 * STORE_READONLY never writes (merge's shards are read as they are). */
enum { STORE_READWRITE = 0, STORE_READONLY = 1, STORE_READ_CURRENT = 2 };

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
} store_added;

/* Adds the job's campaign, points and realizations (with their seeds) in one transaction;
 * what exists already is left alone, so resubmitting the same job adds nothing and a new
 * axis value adds only the new points. Fills point_ids[i] for job point i (may be NULL).
 * STORE_CONFLICT if a campaign of that name has another seed. */
int store_add_campaign(store *s, const job *j, const char *code_version, store_added *a,
                       int64_t *point_ids, char *err, size_t errlen);

/* What store_add_campaign would add for j (new_points, new_realizations), without writing:
 * for validate --db. */
int store_preview(store *s, const job *j, store_added *a, char *err, size_t errlen);

/* How many of j's points are in the store only under REALIZE_FORMER_DEFAULT_METHOD: the
 * points a job that names no relax.method made before the default relaxer changed, which
 * its points (REALIZE_DEFAULT_METHOD in their canonical text) no longer match. 0 when j names
 * a method. Into *n; 0, or a store error. */
int store_former_default_points(store *s, const job *j, int *n, char *err, size_t errlen);

/* Prints (stderr, "motornet CMD: note: ...") what store_former_default_points found, and how
 * to continue those points, when it found any. */
void store_note_former_default(store *s, const job *j, const char *cmd);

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

/* The start of the error of a realization that failed on its parameters (the same at every
 * attempt): never claimed again, counted as exhausted. */
#define STORE_PARAM_ERROR "parameter error (not retried): "

/* The end of the error of a realization that failed the way it would at every attempt (an
 * iteration cap, a stall above the rounding floor: the relaxers give the same bytes each
 * time): not claimed again, counted as exhausted, unless the run retries them
 * (store_run_retry_repeats: `run --retry-failed`, after a change of the relaxer). */
#define STORE_REPEATS_ERROR " (not retried: it fails the same way at every attempt; --retry-failed)"

/* Claims one realization of the run: 'pending' ones first, then 'failed' ones with fewer than
 * max_attempts attempts (and no STORE_PARAM_ERROR, nor STORE_REPEATS_ERROR unless the run
 * retries those), in order of (idx, point) so that a partial
 * campaign covers the grid. Marks it 'running' by runner (host:pid). Returns 1 with *t filled, 0 if
 * none is left. */
int store_claim(store *s, int max_attempts, const char *runner, store_task *t, char *err,
                size_t errlen);

/* One transaction: the results row, the curve rows, the realization 'done' and, under an
 * adaptive rule, the point's next batch if this result finished one that calls for it. */
int store_write_result(store *s, const store_task *t, const realize_result *r, char *err,
                       size_t errlen);

/* The realization 'failed' with its error message (kept) and wall time (and, as
 * store_write_result, the next batch in the same transaction). */
int store_fail(store *s, const store_task *t, const char *message, double wall_s, char *err,
               size_t errlen);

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
    int n; /* its realizations below the rule's max are idx 0 .. n - 1 */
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
    long long exhausted; /* failed with no attempt left, or on its parameters */
} store_counts;

/* Counts over the run's realizations (after store_run_begin). */
int store_run_counts(store *s, int max_attempts, store_counts *c, char *err, size_t errlen);

/* Whether this run's claims and counts take the STORE_REPEATS_ERROR failures too, each once
 * (not those that this runner failed itself); off after store_run_begin. */
void store_run_retry_repeats(store *s, int on);

/* ---- reading summaries (store_status.c): a query's rows one at a time. */
typedef struct store_rows store_rows;

/* One point from the point_summary view: the run's (after store_run_begin) or a campaign's. */
typedef struct {
    char campaign[128];
    int W, n_sub, n, n_unstable;
    double Q, kappa, rho_m, f0;
    char motor[24]; /* the model, with "/strand" for a strand-span point */
    int has_G, has_G_se, has_G_G0, has_G_G0_se; /* 0 where the view has NULL */
    double G, G_se, G_G0, G_G0_se;
    store_point_state ad; /* under the run's adaptive rule (ad.state 0 for a fixed count) */
} store_point_row;

/* The run's points in point order. */
int store_run_summary(store *s, store_rows **out, char *err, size_t errlen);
/* Every stored point (only the named campaign's if not NULL) in point order. */
int store_summary(store *s, const char *campaign, store_rows **out, char *err, size_t errlen);
/* 1 with the next row in *r, 0 after the last one, STORE_ERROR with the message in err. */
int store_run_summary_next(store_rows *q, store_point_row *r, char *err, size_t errlen);

/* One point of a campaign with its realizations counted by status. */
typedef struct {
    long long campaign_id;
    char name[128], created[40];
    int W, n_sub;
    double Q, kappa, rho_m, f0;
    char motor[24];     /* the model, with "/strand" for a strand-span point */
    long long count[5]; /* realizations: total, done, failed, pending, running */
    int has_wall;       /* a done realization exists: wall is their mean wall time */
    double wall;
    long long unstable;   /* done realizations unstable to shear (G < 0) */
    job_rule rule;        /* the campaign's (rule.adaptive 0 for a fixed count) */
    store_point_state ad; /* under an adaptive rule (ad.state 0 for a fixed count) */
} store_status_row;

/* Every point of every campaign (only of the one named campaign if not NULL), ordered by
 * campaign and point. */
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
