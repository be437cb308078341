/* runner.c - the run engine of a campaign (runner.h). */
#include <omp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "clock.h"
#include "motor_check.h"
#include "realize.h"
#include "runner.h"

/* The one global of the program: set by SIGINT/SIGTERM, read by the workers. */
static volatile sig_atomic_t stop_signal;

static void on_signal(int sig)
{
    static const char msg[] = "\nmotornet: stopping: finishing the realizations in progress "
                              "(interrupt again to quit at once; they will rerun)\n";
    stop_signal = sig;
    ssize_t n = write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)n;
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
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESETHAND | SA_RESTART; /* a second signal acts as usual */
    sigemptyset(&sa.sa_mask);
    stop_signal = 0;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    run_loop(st, threads);
    free(st->failed_ids);
    st->failed_ids = NULL;
    st->n_failed_ids = st->cap_failed_ids = 0;
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    return stop_signal;
}
