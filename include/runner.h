/* runner.h - the run engine of a campaign: OpenMP workers claim realizations from the store,
 * compute each one single-threaded (realize_run) and record the outcome. Every touch of the
 * store happens inside one critical section, on one connection, so there is exactly one
 * writer and each finished realization is committed at once. SIGINT/SIGTERM stop the claims;
 * the realizations in progress finish and are recorded. Under an adaptive rule a worker
 * with nothing to claim waits while others compute: their results may add a batch. */
#ifndef MOTORNET_RUNNER_H
#define MOTORNET_RUNNER_H

#include <stddef.h>
#include <stdint.h>

#include "job.h"
#include "progress.h"
#include "store.h"

typedef struct {
    store *s;
    const job *j;
    int max_attempts;
    char runner[96]; /* host:pid, stored with each claim */
    int error;       /* a store error stopped the run: STORE_* code */
    char err[1024];
    progress pg;
    double store_s, compute_s; /* time in the store's transactions, in realize_run */
    long long n_ops;           /* attempts recorded */
    long long n_real;          /* distinct realizations recorded */
    int64_t *failed_ids;       /* realizations that failed in this run (internal) */
    long long n_failed_ids, cap_failed_ids;
    int in_flight;             /* realizations claimed and not yet recorded */
} run_state;

/* Runs on threads workers until nothing is left to claim, a store error (st->error) or a
 * signal. SIGINT and SIGTERM are blocked in every thread of the run and taken by one thread
 * of their own (runner.c says why); a second SIGINT 2 s or more after the first ends the
 * process at once. Returns the signal that stopped the claims, 0 if none. */
int runner_run(run_state *st, int threads);

#endif
