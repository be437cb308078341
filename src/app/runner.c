/* runner.c - the run engine of a campaign (runner.h). */
#include <omp.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "clock.h"
#include "motor_check.h"
#include "realize.h"
#include "runner.h"

/* Set by the signal thread (stop_wait) at the first SIGINT/SIGTERM, read by the workers. */
static _Atomic int stop_signal;

/* Signals during a run. METIS (inside CHOLMOD's analysis) installs GKlib's own SIGTERM and
 * SIGABRT handler, gk_sigthrow, for each call (gk_sigtrap, with signal()) and puts back what
 * it found when the call returns (gk_siguntrap). gk_sigthrow longjmps to the jump buffer of
 * the calling thread's METIS call: entered from any other thread or after the call, it
 * jumps through a dead buffer and crashes. Two threads in METIS at once also interleave the
 * save and the restore, so gk_sigthrow stays installed after both calls (chol.c keeps METIS
 * to one thread at a time, so that each call puts back what it found). No handler can
 * therefore be trusted while realizations run, so none is used: SIGINT and SIGTERM are
 * blocked in every thread of the run (the main thread before the OpenMP team starts, each
 * worker again as it enters the team), and one thread that runs no library code takes them
 * with sigwait, whatever handler is installed. GKlib raises SIGTERM itself only on an
 * internal error of METIS; its memory errors raise SIGABRT, which stays unblocked. */
#define STOP_QUIT_AFTER_S 2.0 /* a second SIGINT this long after the first quits at once */

static const char STOP_MSG[] = "\nmotornet: stopping: finishing the realizations in progress "
                               "(Ctrl-C again after 2 s to quit at once; they will rerun)\n";
static const char QUIT_MSG[] = "\nmotornet: quitting at once: the realizations in progress "
                               "will rerun\n";

static void stop_set(sigset_t *set)
{
    sigemptyset(set);
    sigaddset(set, SIGINT);
    sigaddset(set, SIGTERM);
}

static void stop_write(const char *msg, size_t len)
{
    ssize_t n = write(STDERR_FILENO, msg, len);
    (void)n;
}

/* The signal thread: the first SIGINT or SIGTERM stops the claims; more of them are the same
 * request (SLURM signals every process of a job, and the batch script forwards its own
 * SIGTERM), except a SIGINT STOP_QUIT_AFTER_S or more after the first signal: a user's second
 * Ctrl-C, which ends the process by SIGINT at once (rows left running are taken back by the
 * next run). Ends by pthread_cancel (sigwait is a cancellation point). */
static void *stop_wait(void *arg)
{
    (void)arg;
    sigset_t set;
    stop_set(&set);
    double first = 0;
    for (;;) {
        int sig = 0;
        if (sigwait(&set, &sig))
            continue;
        if (!stop_signal) {
            first = clock_now_s();
            stop_signal = sig;
            stop_write(STOP_MSG, sizeof STOP_MSG - 1);
        } else if (sig == SIGINT && clock_now_s() - first >= STOP_QUIT_AFTER_S) {
            stop_write(QUIT_MSG, sizeof QUIT_MSG - 1);
            signal(SIGINT, SIG_DFL);
            sigset_t one;
            sigemptyset(&one);
            sigaddset(&one, SIGINT);
            pthread_sigmask(SIG_UNBLOCK, &one, NULL);
            raise(SIGINT);
        }
    }
    return NULL;
}

/* Counts t in st->n_real unless it is a retry of a realization that failed earlier in this
 * run (st->failed_ids: those, few). */
static void count_realization(run_state *st, const store_task *t, int ok)
{
    int seen = 0;
    for (long long i = 0; i < st->n_failed_ids && !seen; i++)
        seen = st->failed_ids[i] == t->realization_id;
    st->n_real += !seen;
    if (ok || seen)
        return;
    if (st->n_failed_ids == st->cap_failed_ids) {
        long long cap = st->cap_failed_ids ? 2 * st->cap_failed_ids : 16;
        int64_t *m = realloc(st->failed_ids, (size_t)cap * sizeof *m);
        if (!m)
            return; /* a retry of it may be counted twice */
        st->failed_ids = m;
        st->cap_failed_ids = cap;
    }
    st->failed_ids[st->n_failed_ids++] = t->realization_id;
}

/* Under the critical section: records the outcome of one realization. */
static void record(run_state *st, const store_task *t, int kind, const realize_result *r,
                   const char *rerr, double wall)
{
    char err[1024];
    int rc;
    double t0 = clock_now_s();
    int ok = kind == REALIZE_RESULT;
    if (ok)
        rc = store_write_result(st->s, t, r, err, sizeof err);
    else
        rc = store_fail(st->s, t, kind, rerr, wall, err, sizeof err);
    st->store_s += clock_now_s() - t0;
    st->compute_s += wall;
    st->n_ops++;
    count_realization(st, t, ok);
    st->in_flight--;
    st->pg.total += store_run_take_grown(st->s); /* an adaptive batch added */
    if (rc < 0) {
        if (!st->error) {
            st->error = rc;
            snprintf(st->err, sizeof st->err, "%s", err);
        }
        /* gives it back if it can; if not, the next runner reclaims it */
        char e2[256];
        store_release(st->s, t, e2, sizeof e2);
        return;
    }
    /* progress counts realizations: a retry that fails again is the same failed one */
    if (ok) {
        st->pg.done++;
        if (t->was_failed)
            st->pg.failed--;
    } else {
        if (!t->was_failed)
            st->pg.failed++;
        if (t->attempts >= st->max_attempts || kind != STORE_FAILED_RETRY)
            st->pg.exhausted++;
    }
    progress_show(&st->pg, 0);
}

/* Whether a realization that did not converge is a failure rather than a result (docs/
 * RELIABILITY.md; realize_outcome decides): a relaxation stopped by the budget (relax.max_iter,
 * or the method's own cap, or relax.max_seconds) or broken (not_finite, no_memory, bad_input)
 * leaves a state that is no equilibrium, so nothing of it is stored as 'done'; the message
 * says why. So is a state that stalled (no_progress) above REALIZE_STALL_FACTOR ftol. Returns
 * the outcome: REALIZE_RESULT, or REALIZE_FAILED_* with the message in msg. */
static int budget_failure(const realize_params *p, const realize_result *r, double wall, char *msg,
                          size_t len)
{
    int kind = realize_outcome(p, r);
    if (kind == REALIZE_RESULT)
        return kind;
    char fb[64] = "";
    if (r->relax_fallback > 0)
        snprintf(fb, sizeof fb, ", %d relaxation%s continued by newton", r->relax_fallback,
                 r->relax_fallback > 1 ? "s" : "");
    if (r->stop == RELAX_MAX_ITER)
        snprintf(msg, len,
                 "over budget: relax.max_iter = %d%s reached (%d iterations in all%s, max "
                 "force %.3g > ftol %.3g, %.3g s): not an equilibrium, nothing stored",
                 p->max_iter, p->max_iter ? "" : " (the method's default)", r->iterations, fb,
                 r->max_force, p->ftol, wall);
    else if (r->stop == RELAX_TIMEOUT)
        snprintf(msg, len,
                 "over budget: relax.max_seconds = %g s used up (%.3g s, %d iterations%s, "
                 "max force %.3g > ftol %.3g): not an equilibrium, nothing stored",
                 p->max_seconds, wall, r->iterations, fb, r->max_force, p->ftol);
    else if (realize_stalled(p, r))
        snprintf(msg, len,
                 "stalled above the rounding floor: no step lowers the energy (no_progress) at "
                 "max force %.3g > %g ftol = %.3g (%d iterations%s, %.3g s): not the "
                 "equilibrium asked for, nothing stored",
                 r->max_force, REALIZE_STALL_FACTOR, REALIZE_STALL_FACTOR * p->ftol, r->iterations,
                 fb, wall);
    else
        snprintf(msg, len, "relaxation failed: %s (%d iterations%s, %.3g s): nothing stored",
                 realize_stop_name(r->stop), r->iterations, fb, wall);
    return kind;
}

/* The outcome of a realization: REALIZE_RESULT or a STORE_FAILED_* kind, its message in
 * rerr. A run that fails (realize_run's -1) on parameters that fail the same way every time
 * (the motors do not fit these networks: motor_check_deterministic) is a parameter error;
 * any other failure may pass another time. */
static int outcome(const realize_params *p, uint64_t seed, int run_rc, realize_result *r,
                   double wall, char *rerr, size_t len)
{
    if (run_rc == 0 && !r->converged) {
        int kind = budget_failure(p, r, wall, rerr, len);
        if (kind != REALIZE_RESULT)
            return kind;
    }
    if (run_rc == 0) {
        r->wall_s = wall;
        return REALIZE_RESULT;
    }
    if (!rerr[0]) {
        snprintf(rerr, len, "realize_run failed");
        return STORE_FAILED_RETRY;
    }
    return !r->converged || !motor_check_deterministic(p, seed) ? STORE_FAILED_RETRY
                                                                : STORE_FAILED_PARAMETER;
}

/* How long an idle worker of an adaptive run waits before it looks for new rows again. */
#define WAIT_NS 20000000L

static void run_loop(run_state *st, int threads)
{
    omp_set_max_active_levels(1); /* each realization single-threaded */
#pragma omp parallel num_threads(threads)
    {
        sigset_t set; /* a pool thread started before this run has its own mask */
        stop_set(&set);
        pthread_sigmask(SIG_BLOCK, &set, NULL);
        for (;;) {
            store_task t;
            int got = 0, wait = 0;
#pragma omp critical(motornet_store)
            {
                if (!stop_signal && !st->error) {
                    char err[1024];
                    double t0 = clock_now_s();
                    int rc = store_claim(st->s, st->max_attempts, st->runner, &t, err, sizeof err);
                    st->store_s += clock_now_s() - t0;
                    if (rc < 0) {
                        st->error = rc;
                        snprintf(st->err, sizeof st->err, "%s", err);
                    }
                    got = rc == 1;
                    st->in_flight += got;
                    /* nothing to claim now, but a realization in progress may finish a batch
                     * that calls for the next one */
                    wait = rc == 0 && st->in_flight > 0 && st->j->rule.adaptive;
                }
            }
            if (wait) {
                struct timespec ts = {0, WAIT_NS};
                nanosleep(&ts, NULL);
                continue;
            }
            if (!got)
                break;
            realize_params p = st->j->points[t.point_index].p;
            p.net.seed = t.seed;
            realize_result r;
            char rerr[512] = "";
            memset(&r, 0, sizeof r);
            double t0 = clock_now_s();
            int run_rc = realize_run(&p, &r, rerr, sizeof rerr);
            double wall = clock_now_s() - t0;
            int kind = outcome(&p, t.seed, run_rc, &r, wall, rerr, sizeof rerr);
#pragma omp critical(motornet_store)
            record(st, &t, kind, &r, rerr, wall);
            realize_result_free(&r);
        }
    }
}

int runner_run(run_state *st, int threads)
{
    sigset_t set, old_mask;
    struct sigaction old_int, old_term, old_abrt;
    stop_set(&set);
    sigaction(SIGINT, NULL, &old_int);
    sigaction(SIGTERM, NULL, &old_term);
    sigaction(SIGABRT, NULL, &old_abrt);
    stop_signal = 0;
    pthread_sigmask(SIG_BLOCK, &set, &old_mask);
    pthread_t waiter;
    int waiting = pthread_create(&waiter, NULL, stop_wait, NULL) == 0;
    run_loop(st, threads);
    if (waiting) {
        pthread_cancel(waiter);
        pthread_join(waiter, NULL);
    }
    /* a signal that came after the last realization: the run is over, but say it stopped */
    struct timespec now = {0, 0};
    int sig = sigtimedwait(&set, NULL, &now);
    if (sig > 0 && !stop_signal) {
        stop_signal = sig;
        stop_write(STOP_MSG, sizeof STOP_MSG - 1);
    }
    while (sigtimedwait(&set, NULL, &now) > 0)
        ;
    /* whatever a library left installed goes: the dispositions found before the run */
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    sigaction(SIGABRT, &old_abrt, NULL);
    pthread_sigmask(SIG_SETMASK, &old_mask, NULL);
    free(st->failed_ids);
    st->failed_ids = NULL;
    st->n_failed_ids = st->cap_failed_ids = 0;
    return stop_signal;
}
