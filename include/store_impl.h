/* store_impl.h - what the store's files (store*.c) share and nobody else sees: the connection
 * with the run's state and prepared statements, and the helpers that turn a SQLite failure
 * into a STORE_* code and one message. */
#ifndef MOTORNET_STORE_IMPL_H
#define MOTORNET_STORE_IMPL_H

#include "store.h"

struct store {
    sqlite3 *db;
    char path[1024];
    int readonly, version, lock_fd;
    /* the run: job point ids sorted, with their job indices */
    int n_run;
    int64_t *run_ids;
    int *run_index;
    int *run_next; /* the next run position of the same adaptive group (job_point.group), in a
                      cycle: itself for a point without a group */
    sqlite3_stmt *claim_pending, *claim_failed, *ins_result, *ins_curve, *set_done, *set_failed,
        *set_released, *ins_attempt;
    double last_sync;      /* monotonic time of the last commit synced to disk */
    int retry_repeats;     /* claims and counts take 'repeats' failures too */
    char claim_runner[96]; /* the runner of the claims (host:pid), '' before the first */
    int claim_floor;       /* idx of the last pending claim: no pending row of the run lies below */
    const job *run_job;    /* the run's job (store_run_begin): its rule and seeds */
    int n_grown;           /* rows added by adaptive growth since store_run_take_grown */
};

/* The state of a point under rule r (store_adapt.c), read on db: a SQLite code. relax: the
 * run's relaxer settings for the point (its failures of other settings are still to be
 * retried), NULL outside a run. */
int store_point_eval(sqlite3 *db, int64_t point_id, const job_rule *r, const char *relax,
                     store_point_state *ps);

/* Inside a write transaction that just finished a realization of point_id: adds the point's
 * next batch if it is due under the run's adaptive rule. Rows added, or -(SQLite code). */
int store_grow_after(store *s, int64_t point_id);

/* Results commit with synchronous = NORMAL (durable against any crash of the process, no
 * fsync); every SYNC_INTERVAL seconds one commit is made with FULL, which fsyncs the WAL and
 * so everything before it: a power cut loses at most that much work, which then reruns. */
#define SYNC_INTERVAL 5.0

#define NOW "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"

/* The message "PATH: WHAT: sqlite's message" (or the disk-full advice) into err, after
 * resetting the prepared statements and rolling back an open transaction; returns
 * STORE_FULL or STORE_ERROR. */
int store_sql_fail(store *s, int rc, const char *what, char *err, size_t errlen);

/* sqlite3_exec of sql; 0 or store_sql_fail's code. */
int store_exec(store *s, const char *sql, const char *what, char *err, size_t errlen);

/* Prepares *st once (persistent), or resets it and clears its bindings. */
int store_prep(store *s, sqlite3_stmt **st, const char *sql, char *err, size_t errlen);

void store_bind_text(sqlite3_stmt *st, int i, const char *t);
/* x, or NULL when it is not finite. */
void store_bind_real(sqlite3_stmt *st, int i, double x);

#endif
