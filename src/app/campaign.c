/* campaign.c - `motornet run`, `validate` and `status`: a job grid run with OpenMP into the
 * SQLite store. Workers compute realizations in parallel (each one single-threaded); every
 * touch of the store happens inside one critical section, on one connection, so there is
 * exactly one writer and each finished realization is committed at once. */
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "job.h"
#include "mem_limit.h"
#include "realize.h"
#include "shard.h"
#include "store.h"

#ifndef MOTORNET_VERSION
#define MOTORNET_VERSION "0.1.0-dev"
#endif

#define DEFAULT_DB "results.db"
#define DEFAULT_MAX_ATTEMPTS 3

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

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---------------------------------------------------------------- options */

typedef enum { O_FLAG, O_INT, O_TEXT } opt_kind;
typedef struct {
    const char *name, *arg, *def, *help;
    opt_kind kind;
    void *target;
} opt;

static void print_help(FILE *f, const char *usage, const char *what, const opt *o, int n)
{
    fprintf(f, "usage: %s\n\n%s\n\noptions:\n", usage, what);
    for (int i = 0; i < n; i++) {
        char left[48];
        snprintf(left, sizeof left, "%s%s%s", o[i].name, o[i].arg ? " " : "", o[i].arg ? o[i].arg : "");
        fprintf(f, "  %-22s %s (default: %s)\n", left, o[i].help, o[i].def);
    }
    fprintf(f, "  %-22s %s\n", "--help", "this text");
}

/* Parses argv[1..]: options from the table, the rest into pos (at most max_pos).
 * Returns 1 for --help, 0 on success, -1 on a usage error (message printed). */
static int parse_args(int argc, char **argv, const opt *o, int n, const char **pos, int max_pos,
                      int *n_pos)
{
    *n_pos = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h"))
            return 1;
        if (a[0] == '-' && a[1]) {
            const char *eq = strchr(a, '=');
            size_t len = eq ? (size_t)(eq - a) : strlen(a);
            int k = -1;
            for (int j = 0; j < n; j++)
                if (strlen(o[j].name) == len && !strncmp(o[j].name, a, len))
                    k = j;
            if (k < 0) {
                fprintf(stderr, "motornet %s: unknown option '%.*s' (see --help)\n", argv[0],
                        (int)len, a);
                return -1;
            }
            if (o[k].kind == O_FLAG) {
                if (eq) {
                    fprintf(stderr, "motornet %s: %s takes no value\n", argv[0], o[k].name);
                    return -1;
                }
                *(int *)o[k].target = 1;
                continue;
            }
            const char *val = eq ? eq + 1 : (i + 1 < argc ? argv[++i] : NULL);
            if (!val) {
                fprintf(stderr, "motornet %s: %s needs a value\n", argv[0], o[k].name);
                return -1;
            }
            if (o[k].kind == O_TEXT) {
                *(const char **)o[k].target = val;
            } else {
                char *end;
                errno = 0;
                long v = strtol(val, &end, 10);
                if (!*val || *end || errno || v < 1 || v > 100000) {
                    fprintf(stderr, "motornet %s: %s needs a positive integer, got '%s'\n",
                            argv[0], o[k].name, val);
                    return -1;
                }
                *(int *)o[k].target = (int)v;
            }
            continue;
        }
        if (*n_pos >= max_pos) {
            fprintf(stderr, "motornet %s: unexpected argument '%s' (see --help)\n", argv[0], a);
            return -1;
        }
        pos[(*n_pos)++] = a;
    }
    return 0;
}

/* ---------------------------------------------------------------- progress */

typedef struct {
    int quiet, tty;
    long long total, done0, done, failed, exhausted;
    double t0, last;
    int drawn;
} progress;

static void fmt_duration(double s, char *buf, size_t len)
{
    if (!isfinite(s) || s < 0) {
        snprintf(buf, len, "?");
        return;
    }
    long t = (long)(s + 0.5);
    if (t >= 3600)
        snprintf(buf, len, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else
        snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

static void progress_show(progress *pg, int final)
{
    if (pg->quiet)
        return;
    double t = now_s();
    if (!final && t - pg->last < (pg->tty ? 0.2 : 10.0))
        return;
    pg->last = t;
    double el = t - pg->t0;
    long long ran = pg->done - pg->done0;
    double rate = el > 0 ? (double)ran / el : 0;
    long long left = pg->total - pg->done - pg->exhausted;
    char eta[32], elapsed[32];
    fmt_duration(rate > 0 ? (double)left / rate : NAN, eta, sizeof eta);
    fmt_duration(el, elapsed, sizeof elapsed);
    double frac = pg->total ? (double)pg->done / (double)pg->total : 1;
    if (pg->tty) {
        char bar[31];
        int w = (int)(frac * 30);
        for (int i = 0; i < 30; i++)
            bar[i] = i < w ? '#' : '.';
        bar[30] = 0;
        fprintf(stderr, "\r[%s] %lld/%lld %3.0f%%  failed %lld  %.2f/s  ETA %s \033[K%s", bar,
                pg->done, pg->total, 100 * frac, pg->failed, rate, eta, final ? "\n" : "");
    } else {
        fprintf(stderr, "progress: %lld/%lld done (%.0f%%), %lld failed, %.2f/s, elapsed %s, "
                "ETA %s\n", pg->done, pg->total, 100 * frac, pg->failed, rate, elapsed, eta);
    }
    fflush(stderr);
}

/* ---------------------------------------------------------------- run */

typedef struct {
    store *s;
    const job *j;
    int max_attempts;
    char runner[96];
    int error; /* a store error stopped the run: STORE_* code */
    char err[1024];
    progress pg;
    double store_s, compute_s; /* time in the store's transactions, in realize_run */
    long long n_ops;           /* realizations recorded */
} run_state;

/* Under the critical section: records the outcome of one realization. */
static void record(run_state *st, const store_task *t, int ok, const realize_result *r,
                   const char *rerr, double wall)
{
    char err[1024];
    int rc;
    double t0 = now_s();
    if (ok)
        rc = store_write_result(st->s, t, r, err, sizeof err);
    else
        rc = store_fail(st->s, t, rerr, wall, err, sizeof err);
    st->store_s += now_s() - t0;
    st->compute_s += wall;
    st->n_ops++;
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
    if (ok)
        st->pg.done++;
    else {
        st->pg.failed++;
        if (t->attempts >= st->max_attempts)
            st->pg.exhausted++;
    }
    progress_show(&st->pg, 0);
}

/* Whether a realization that did not converge is a failure rather than a result (docs/
 * RELIABILITY.md): a relaxation stopped by the budget (relax.max_iter, or the method's own
 * cap, or relax.max_seconds) or broken (not_finite, no_memory, bad_input) leaves a state that
 * is no equilibrium, so nothing of it is stored as 'done'; the message says why. A state that
 * stalled at the rounding floor (no_progress) or is a saddle stays a result with
 * converged = 0 and its stop_reason. */
static int budget_failure(const realize_params *p, const realize_result *r, double wall,
                          char *msg, size_t len)
{
    const char *why = r->stop_reason;
    if (!strcmp(why, "max_iter"))
        snprintf(msg, len, "over budget: relax.max_iter = %d%s reached (%d iterations in all, max "
                 "force %.3g > ftol %.3g, %.3g s): not an equilibrium, nothing stored",
                 p->max_iter, p->max_iter ? "" : " (the method's default)", r->iterations,
                 r->max_force, p->ftol, wall);
    else if (!strcmp(why, "timeout"))
        snprintf(msg, len, "over budget: relax.max_seconds = %g s used up (%.3g s, %d iterations, "
                 "max force %.3g > ftol %.3g): not an equilibrium, nothing stored",
                 p->max_seconds, wall, r->iterations, r->max_force, p->ftol);
    else if (!strcmp(why, "not_finite") || !strcmp(why, "no_memory") || !strcmp(why, "bad_input"))
        snprintf(msg, len, "relaxation failed: %s (%d iterations, %.3g s): nothing stored", why,
                 r->iterations, wall);
    else
        return 0;
    return 1;
}

static void run_loop(run_state *st, int threads)
{
    omp_set_max_active_levels(1); /* each realization single-threaded */
#pragma omp parallel num_threads(threads)
    {
        for (;;) {
            store_task t;
            int got = 0;
#pragma omp critical(motornet_store)
            {
                if (!stop_signal && !st->error) {
                    char err[1024];
                    double t0 = now_s();
                    int rc = store_claim(st->s, st->max_attempts, st->runner, &t, err, sizeof err);
                    st->store_s += now_s() - t0;
                    if (rc < 0) {
                        st->error = rc;
                        snprintf(st->err, sizeof st->err, "%s", err);
                    }
                    got = rc == 1;
                }
            }
            if (!got)
                break;
            realize_params p = st->j->points[t.point_index].p;
            p.net.seed = t.seed;
            realize_result r;
            char rerr[512] = "";
            memset(&r, 0, sizeof r);
            double t0 = now_s();
            int ok = realize_run(&p, &r, rerr, sizeof rerr) == 0;
            double wall = now_s() - t0;
            if (ok && !r.converged)
                ok = !budget_failure(&p, &r, wall, rerr, sizeof rerr);
            if (ok)
                r.wall_s = wall;
            else if (!rerr[0])
                snprintf(rerr, sizeof rerr, "realize_run failed");
#pragma omp critical(motornet_store)
            record(st, &t, ok, &r, rerr, wall);
            realize_result_free(&r);
        }
    }
}

static void print_table(store *s, FILE *f)
{
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(store_db(s),
                           "SELECT ps.W, ps.Q, ps.kappa, ps.rho_m, ps.f0, ps.motor, ps.n_sub, ps.n, "
                           "ps.G, ps.G_se, ps.G_G0, ps.G_G0_se FROM point_summary ps JOIN "
                           "temp.run_points t ON t.point_id = ps.point_id ORDER BY ps.point_id",
                           -1, &st, NULL) != SQLITE_OK) {
        fprintf(stderr, "motornet run: cannot summarize: %s\n", sqlite3_errmsg(store_db(s)));
        return;
    }
    fprintf(f, "\n%4s %5s %9s %7s %7s %-10s %5s %4s  %-23s %s\n", "W", "Q", "kappa", "rho_M", "f0",
            "motor", "n_sub", "n", "G +- stderr", "G/G0 +- stderr");
    int rows = 0, more = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        if (rows >= 40) {
            more++;
            continue;
        }
        char g[40] = "-", gr[40] = "-";
        if (sqlite3_column_type(st, 8) != SQLITE_NULL)
            snprintf(g, sizeof g, "%.4g +- %.2g", sqlite3_column_double(st, 8),
                     sqlite3_column_double(st, 9));
        if (sqlite3_column_type(st, 10) != SQLITE_NULL)
            snprintf(gr, sizeof gr, "%.4g +- %.2g", sqlite3_column_double(st, 10),
                     sqlite3_column_double(st, 11));
        fprintf(f, "%4d %5g %9.3g %7g %7g %-10s %5d %4d  %-23s %s\n", sqlite3_column_int(st, 0),
                sqlite3_column_double(st, 1), sqlite3_column_double(st, 2),
                sqlite3_column_double(st, 3), sqlite3_column_double(st, 4),
                (const char *)sqlite3_column_text(st, 5), sqlite3_column_int(st, 6),
                sqlite3_column_int(st, 7), g, gr);
        rows++;
    }
    if (more)
        fprintf(f, "... and %d more points: sqlite3 DB 'SELECT * FROM point_summary'\n", more);
    sqlite3_finalize(st);
}

/* The memory limit (docs/RELIABILITY.md): the largest point's estimate against --max-memory,
 * else the job's max_memory, else half of the machine's memory over the threads. Returns 0,
 * or -1 after printing the refusal (or a bad --max-memory). */
static int check_memory(const job *j, const char *opt_gb, int threads, const char *cmd)
{
    double gb = 0;
    char why[128];
    if (opt_gb) {
        char *end;
        gb = strtod(opt_gb, &end);
        if (end == opt_gb || *end || !(gb > 0) || !isfinite(gb)) {
            fprintf(stderr, "motornet %s: --max-memory needs a number of GB > 0, got '%s'\n", cmd,
                    opt_gb);
            return -1;
        }
        snprintf(why, sizeof why, "--max-memory");
    } else if (j->max_memory_gb > 0) {
        gb = j->max_memory_gb;
        snprintf(why, sizeof why, "max_memory in the job");
    } else
        snprintf(why, sizeof why, "half of this machine's %.3g GB over %d threads",
                 mem_available_bytes() / 1e9, threads);
    double limit = gb > 0 ? gb * 1e9 : mem_default_limit(threads);
    int worst = 0;
    for (int i = 1; i < j->n_points; i++)
        if (net_memory_estimate(&j->points[i].p.net) > net_memory_estimate(&j->points[worst].p.net))
            worst = i;
    char err[512];
    if (mem_check(&j->points[worst].p.net, limit, why,
                  "use fewer --threads, or raise the limit with --max-memory GB (max_memory: GB "
                  "in the job)", err, sizeof err)) {
        fprintf(stderr, "motornet %s: %s: %s\n", cmd, j->file, err);
        return -1;
    }
    return 0;
}

static const char RUN_USAGE[] = "motornet run JOB.yaml [--db FILE] [--threads N] [--quiet] "
                                "[--force] [--max-attempts N] [--shard I/N] [--max-memory GB]";

int cmd_run(int argc, char **argv)
{
    const char *db = DEFAULT_DB;
    const char *shard_s = NULL, *max_mem = NULL;
    int threads = 0, quiet = 0, force = 0, max_attempts = DEFAULT_MAX_ATTEMPTS;
    int shard = 0, nshards = 1;
    char thr_def[32];
    snprintf(thr_def, sizeof thr_def, "all cores, %d here", omp_get_num_procs());
    const opt o[] = {
        {"--db", "FILE", DEFAULT_DB, "the SQLite store (created if absent)", O_TEXT, &db},
        {"--threads", "N", thr_def, "realizations computed in parallel", O_INT, &threads},
        {"--quiet", NULL, "off", "no progress and no closing table", O_FLAG, &quiet},
        {"--force", NULL, "off", "run a grid larger than 100000 realizations", O_FLAG, &force},
        {"--max-attempts", "N", "3", "attempts of a failing realization before it stays failed",
         O_INT, &max_attempts},
        {"--shard", "I/N", "all", "run only shard I of N (1 <= I <= N; the store still lists "
         "the whole grid; docs/CLUSTER.md)", O_TEXT, &shard_s},
        {"--max-memory", "GB", "max_memory of the job, else half the memory over the threads",
         "refuse the job if a realization is estimated above this", O_TEXT, &max_mem},
    };
    const int n_o = (int)(sizeof o / sizeof o[0]);
    const char *pos[1];
    int n_pos, rc = parse_args(argc, argv, o, n_o, pos, 1, &n_pos);
    if (rc == 1) {
        print_help(stdout, RUN_USAGE,
                   "Runs every (point, realization) of the job grid into the store, in "
                   "parallel,\ncommitting each result as soon as it is done. Rerun the same "
                   "command to resume\nafter any interruption: done realizations never run "
                   "again.", o, n_o);
        return 0;
    }
    if (rc < 0 || n_pos != 1) {
        if (rc == 0)
            fprintf(stderr, "usage: %s\n", RUN_USAGE);
        return 2;
    }
    if (threads <= 0)
        threads = omp_get_num_procs();

    char err[1024];
    if (shard_s && shard_parse(shard_s, &shard, &nshards, err, sizeof err)) {
        fprintf(stderr, "motornet run: %s\n", err);
        return 2;
    }
    job *j = NULL;
    if (job_load(pos[0], force, &j, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (check_memory(j, max_mem, threads, "run")) {
        job_free(j);
        return 2;
    }
    store *s = NULL;
    int status = 1;
    if ((rc = store_open(db, STORE_READWRITE, &s, err, sizeof err))) {
        fprintf(stderr, "motornet run: %s\n", err);
        job_free(j);
        return rc == STORE_REFUSED ? 2 : 1;
    }
    int64_t *ids = malloc((size_t)j->n_points * sizeof *ids);
    store_added add;
    int reclaimed = 0;
    if (!ids) {
        fprintf(stderr, "motornet run: out of memory\n");
        goto out;
    }
    if ((rc = store_lock(s, err, sizeof err)) || (rc = reclaimed = store_reclaim(s, err, sizeof err)) < 0 ||
        (rc = store_add_campaign(s, j, "motornet " MOTORNET_VERSION, &add, ids, err, sizeof err)) ||
        (rc = store_run_begin(s, j, ids, err, sizeof err)) ||
        (nshards > 1 && (rc = store_run_shard(s, j, shard, nshards, err, sizeof err)))) {
        fprintf(stderr, "%s%s\n", rc == STORE_CONFLICT ? "" : "motornet run: ", err);
        status = rc == STORE_CONFLICT ? 2 : 1;
        goto out;
    }
    run_state st;
    memset(&st, 0, sizeof st);
    st.s = s;
    st.j = j;
    st.max_attempts = max_attempts;
    char host[64] = "?";
    gethostname(host, sizeof host - 1);
    snprintf(st.runner, sizeof st.runner, "%s:%ld", host, (long)getpid());
    store_counts c;
    if (store_run_counts(s, max_attempts, &c, err, sizeof err)) {
        fprintf(stderr, "motornet run: %s\n", err);
        goto out;
    }
    st.pg.quiet = quiet;
    st.pg.tty = isatty(STDERR_FILENO);
    st.pg.total = c.total;
    st.pg.done0 = st.pg.done = c.done;
    st.pg.failed = c.failed;
    st.pg.exhausted = c.exhausted;
    st.pg.t0 = st.pg.last = now_s();
    long long to_run = c.total - c.done - c.exhausted;
    if (!quiet) {
        fprintf(stderr, "campaign '%s' in %s: %d points x %d realizations = %lld (%d new points, "
                "%d new realizations)\n", j->name, db, j->n_points, j->realizations, c.total,
                add.new_points, add.new_realizations);
        if (reclaimed)
            fprintf(stderr, "took back %d realizations left running by an earlier run that did "
                    "not finish them\n", reclaimed);
        if (nshards > 1)
            fprintf(stderr, "shard %d/%d: %lld of the %lld realizations of the grid\n",
                    shard + 1, nshards, c.total, job_total(j));
        fprintf(stderr, "%lld done, %lld to run on %d threads\n", c.done, to_run, threads);
    }

    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESETHAND | SA_RESTART; /* a second signal acts as usual */
    sigemptyset(&sa.sa_mask);
    stop_signal = 0;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    if (to_run > 0)
        run_loop(&st, threads);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    if (st.pg.done > st.pg.done0 || st.pg.failed > c.failed)
        progress_show(&st.pg, 1);

    if (store_run_counts(s, max_attempts, &c, err, sizeof err) == 0 && !quiet && !st.error)
        print_table(s, stdout);
    if (st.error) {
        fprintf(stderr, "motornet run: stopped: %s\n", st.err);
        fprintf(stderr, "nothing written is lost; resume with: motornet run %s --db %s\n", pos[0], db);
        status = 1;
    } else if (stop_signal) {
        fprintf(stderr, "motornet run: interrupted with %lld of %lld done; resume with: "
                "motornet run %s --db %s\n", c.done, c.total, pos[0], db);
        status = 1;
    } else if (c.exhausted > 0 || c.done < c.total) {
        fprintf(stderr, "motornet run: %lld realizations failed %d times and stay failed; see "
                "sqlite3 %s \"SELECT id, seed, error FROM realizations WHERE status = "
                "'failed'\"\n", c.total - c.done, max_attempts, db);
        status = 1;
    } else {
        if (!quiet && nshards > 1)
            fprintf(stderr, "shard %d/%d of campaign '%s': all its %lld realizations done "
                    "(motornet merge CAMPAIGN.db SHARD.db ... puts the shards together)\n",
                    shard + 1, nshards, j->name, c.total);
        else if (!quiet)
            fprintf(stderr, "campaign '%s': all %lld realizations done\n", j->name, c.total);
        status = 0;
    }
    if (!quiet && st.n_ops > 0) {
        char el[32];
        fmt_duration(now_s() - st.pg.t0, el, sizeof el);
        fprintf(stderr, "this run: %lld realizations in %s on %d threads; the store took %.2f ms "
                "per realization (%.3f %% of the compute)\n", st.n_ops, el, threads,
                1e3 * st.store_s / (double)st.n_ops,
                st.compute_s > 0 ? 100 * st.store_s / st.compute_s : 0.0);
    }
out:
    free(ids);
    store_close(s);
    job_free(j);
    return status;
}

/* ---------------------------------------------------------------- validate */

static const char VALIDATE_USAGE[] = "motornet validate JOB.yaml [--force] [--threads N] "
                                     "[--shards N] [--max-memory GB]";

int cmd_validate(int argc, char **argv)
{
    int force = 0, threads = 0, nshards = 0;
    const char *max_mem = NULL;
    char thr_def[32];
    snprintf(thr_def, sizeof thr_def, "all cores, %d here", omp_get_num_procs());
    const opt o[] = {
        {"--force", NULL, "off", "accept a grid larger than 100000 realizations", O_FLAG, &force},
        {"--threads", "N", thr_def, "threads assumed for the wall-time estimate", O_INT, &threads},
        {"--shards", "N", "none", "also the estimated cost of each of N shards (run --shard)",
         O_INT, &nshards},
        {"--max-memory", "GB", "as run", "the memory limit per realization to check against",
         O_TEXT, &max_mem},
    };
    const int n_o = (int)(sizeof o / sizeof o[0]);
    const char *pos[1];
    int n_pos, rc = parse_args(argc, argv, o, n_o, pos, 1, &n_pos);
    if (rc == 1) {
        print_help(stdout, VALIDATE_USAGE,
                   "Checks a job file completely (every error as FILE:LINE:COL: message), then\n"
                   "prints the size of its grid and an estimate of its cost. Writes nothing.",
                   o, n_o);
        return 0;
    }
    if (rc < 0 || n_pos != 1) {
        if (rc == 0)
            fprintf(stderr, "usage: %s\n", VALIDATE_USAGE);
        return 2;
    }
    if (threads <= 0)
        threads = omp_get_num_procs();
    char err[1024];
    job *j = NULL;
    if (job_load(pos[0], force, &j, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (check_memory(j, max_mem, threads, "validate")) {
        job_free(j);
        return 2;
    }
    double cpu = 0;
    for (int i = 0; i < j->n_points; i++)
        cpu += shard_cost_estimate(&j->points[i].p) * j->realizations;
    char c1[32], c2[32];
    fmt_duration(cpu, c1, sizeof c1);
    fmt_duration(cpu / threads, c2, sizeof c2);
    printf("%s: ok\ncampaign '%s', seed %llu\n%d points x %d realizations = %lld realizations\n"
           "estimated cost: %s CPU (h:m:s), about %s on %d threads (a rough model: the first "
           "results give the real rate)\n",
           pos[0], j->name, (unsigned long long)j->seed, j->n_points, j->realizations,
           job_total(j), c1, c2, threads);
    double mem = 0;
    for (int i = 0; i < j->n_points; i++)
        mem = fmax(mem, net_memory_estimate(&j->points[i].p.net));
    printf("estimated memory: %.3g MB per realization at most, %.3g MB on %d threads\n", mem / 1e6,
           mem * threads / 1e6, threads);
    if (nshards > 0) {
        double *cost = malloc((size_t)nshards * sizeof *cost);
        if (!cost) {
            job_free(j);
            return 1;
        }
        double imb = shard_costs(j, nshards, cost), lo = cost[0], hi = cost[0];
        for (int k = 0; k < nshards; k++) {
            lo = cost[k] < lo ? cost[k] : lo;
            hi = cost[k] > hi ? cost[k] : hi;
        }
        fmt_duration(lo / threads, c1, sizeof c1);
        fmt_duration(hi / threads, c2, sizeof c2);
        printf("%d shards: estimated %s .. %s each on %d threads; imbalance (slowest / mean) "
               "%.3f\n", nshards, c1, c2, threads, imb);
        for (int k = 0; k < nshards && nshards <= 64; k++)
            printf("  shard %d/%d: %.1f CPU s\n", k + 1, nshards, cost[k]);
        free(cost);
    }
    job_free(j);
    return 0;
}

/* ---------------------------------------------------------------- status */

static const char STATUS_USAGE[] = "motornet status [--db FILE] [CAMPAIGN]";

typedef struct {
    double wall;
    char desc[160];
} slow_point;

int cmd_status(int argc, char **argv)
{
    const char *db = DEFAULT_DB;
    const opt o[] = {
        {"--db", "FILE", DEFAULT_DB, "the SQLite store", O_TEXT, &db},
    };
    const int n_o = 1;
    const char *pos[1] = {NULL};
    int n_pos, rc = parse_args(argc, argv, o, n_o, pos, 1, &n_pos);
    if (rc == 1) {
        print_help(stdout, STATUS_USAGE,
                   "Per campaign (or only CAMPAIGN): realizations total, done, failed, pending,\n"
                   "running, and the slowest points. Reads only; safe while a run writes.", o, n_o);
        return 0;
    }
    if (rc < 0)
        return 2;
    if (access(db, F_OK) != 0) {
        fprintf(stderr, "motornet status: %s: no such database\n", db);
        return 1;
    }
    char err[1024];
    store *s = NULL;
    if ((rc = store_open(db, STORE_READONLY, &s, err, sizeof err))) {
        fprintf(stderr, "motornet status: %s\n", err);
        return rc == STORE_REFUSED ? 2 : 1;
    }
    /* one query, one row per point; the per-campaign sums are taken here */
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(store_db(s),
                           "SELECT c.id, c.name, c.created, p.W, p.Q, p.kappa, p.rho_m, p.f0, "
                           "p.motor, p.n_sub, count(*), total(r.status = 'done'), "
                           "total(r.status = 'failed'), total(r.status = 'pending'), "
                           "total(r.status = 'running'), avg(CASE WHEN r.status = 'done' THEN "
                           "r.wall_s END) FROM campaigns c JOIN points p ON p.campaign_id = c.id "
                           "JOIN realizations r ON r.point_id = p.id WHERE ?1 IS NULL OR c.name = "
                           "?1 GROUP BY p.id ORDER BY c.id, p.id",
                           -1, &st, NULL) != SQLITE_OK) {
        fprintf(stderr, "motornet status: %s: %s\n", db, sqlite3_errmsg(store_db(s)));
        store_close(s);
        return 1;
    }
    if (pos[0])
        sqlite3_bind_text(st, 1, pos[0], -1, SQLITE_STATIC);
    long long cur = -1, tot[5] = {0};
    int n_campaigns = 0;
    enum { N_SLOW = 3 };
    slow_point slow[N_SLOW];
    int n_slow = 0;
    char name[128] = "", created[40] = "";
    for (;;) {
        int step = sqlite3_step(st);
        long long id = step == SQLITE_ROW ? sqlite3_column_int64(st, 0) : -2;
        if (id != cur && cur != -1) {
            printf("campaign '%s' (created %s): %lld realizations: %lld done, %lld failed, "
                   "%lld pending, %lld running\n", name, created, tot[0], tot[1], tot[2], tot[3],
                   tot[4]);
            if (n_slow)
                printf("  slowest points (mean wall time of a done realization):\n");
            for (int i = 0; i < n_slow; i++)
                printf("  %9.3f s  %s\n", slow[i].wall, slow[i].desc);
            n_campaigns++;
        }
        if (step != SQLITE_ROW) {
            if (step != SQLITE_DONE)
                fprintf(stderr, "motornet status: %s: %s\n", db, sqlite3_errmsg(store_db(s)));
            break;
        }
        if (id != cur) {
            cur = id;
            memset(tot, 0, sizeof tot);
            n_slow = 0;
            snprintf(name, sizeof name, "%s", (const char *)sqlite3_column_text(st, 1));
            snprintf(created, sizeof created, "%s", (const char *)sqlite3_column_text(st, 2));
        }
        for (int k = 0; k < 5; k++)
            tot[k] += sqlite3_column_int64(st, 10 + k);
        if (sqlite3_column_type(st, 15) != SQLITE_NULL) {
            slow_point sp;
            sp.wall = sqlite3_column_double(st, 15);
            snprintf(sp.desc, sizeof sp.desc, "W=%d Q=%g kappa=%g rho_M=%g f0=%g %s n_sub=%d",
                     sqlite3_column_int(st, 3), sqlite3_column_double(st, 4),
                     sqlite3_column_double(st, 5), sqlite3_column_double(st, 6),
                     sqlite3_column_double(st, 7), (const char *)sqlite3_column_text(st, 8),
                     sqlite3_column_int(st, 9));
            int at = n_slow;
            while (at > 0 && slow[at - 1].wall < sp.wall)
                at--;
            if (at < N_SLOW) {
                int last = n_slow < N_SLOW ? n_slow : N_SLOW - 1;
                memmove(&slow[at + 1], &slow[at], (size_t)(last - at) * sizeof slow[0]);
                slow[at] = sp;
                if (n_slow < N_SLOW)
                    n_slow++;
            }
        }
    }
    sqlite3_finalize(st);
    store_close(s);
    if (!n_campaigns) {
        if (pos[0])
            fprintf(stderr, "motornet status: %s: no campaign named '%s'\n", db, pos[0]);
        else
            printf("%s: no campaigns yet\n", db);
        return pos[0] ? 1 : 0;
    }
    long pid = store_runner_pid(db);
    if (pid)
        printf("runner: pid %ld is writing this database\n", pid);
    else
        printf("runner: none (rows left 'running' are taken back by the next run)\n");
    return 0;
}
