/* cli_run.c - `motornet run JOB.yaml`: the job grid into the SQLite store with the run engine
 * (runner.h), resumable; the report before and after, and the closing table of the points. */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_opts.h"
#include "clock.h"
#include "job.h"
#include "mem_limit.h"
#include "runner.h"
#include "shard.h"
#include "store.h"
#include "summary_table.h"
#include "version.h"

#define DEFAULT_MAX_ATTEMPTS 3

static const char RUN_USAGE[] = "motornet run JOB.yaml [--db FILE] [--threads N] [--quiet] "
                                "[--force] [--max-attempts N] [--retry-failed] [--shard I/N] "
                                "[--max-memory GB]";

typedef struct {
    const char *job_path, *db, *shard_s, *max_mem;
    int threads, quiet, force, max_attempts, retry_failed;
    int shard, nshards;
} run_opts;

/* The options into o. Returns -1 to go on, else the exit status (0 after --help). */
static int parse_run_opts(int argc, char **argv, run_opts *o)
{
    memset(o, 0, sizeof *o);
    o->db = CLI_DEFAULT_DB;
    o->max_attempts = DEFAULT_MAX_ATTEMPTS;
    o->nshards = 1;
    char thr_def[32];
    snprintf(thr_def, sizeof thr_def, "all cores, %d here", omp_get_num_procs());
    const opt tab[] = {
        {"--db", OPT_TEXT, &o->db, "the SQLite store (created if absent)", "FILE", CLI_DEFAULT_DB},
        {"--threads", OPT_COUNT, &o->threads, "realizations computed in parallel", "N", thr_def},
        {"--quiet", OPT_FLAG, &o->quiet, "no progress and no closing table", NULL, "off"},
        {"--force", OPT_FLAG, &o->force, "run a grid larger than 100000 realizations", NULL, "off"},
        {"--max-attempts", OPT_COUNT, &o->max_attempts,
         "attempts of a failing realization before it stays failed (one for an iteration cap "
         "or a stall, which repeat)",
         "N", "3"},
        {"--retry-failed", OPT_FLAG, &o->retry_failed,
         "retry the iteration caps and stalls too, within --max-attempts (after a change of "
         "the relaxer's code; other relax settings in the job retry them by themselves)",
         NULL, "off"},
        {"--shard", OPT_TEXT, &o->shard_s,
         "run only shard I of N (1 <= I <= N; the store still lists the whole grid; "
         "docs/CLUSTER.md)",
         "I/N", "all"},
        {"--max-memory", OPT_TEXT, &o->max_mem,
         "refuse the job if a realization is estimated above this", "GB",
         "max_memory of the job, else half the memory over the threads"},
    };
    const int n = (int)(sizeof tab / sizeof tab[0]);
    int n_pos, rc = opts_parse_args("run", tab, n, argc, argv, &o->job_path, 1, &n_pos);
    if (rc == 1) {
        opts_print_help(stdout, RUN_USAGE,
                        "Runs every (point, realization) of the job grid into the store, in "
                        "parallel,\ncommitting each result as soon as it is done. Rerun the same "
                        "command to resume\nafter any interruption: done realizations never run "
                        "again.",
                        tab, n);
        return 0;
    }
    if (rc || n_pos != 1) {
        if (rc == 0)
            fprintf(stderr, "usage: %s\n", RUN_USAGE);
        return 2;
    }
    if (o->threads <= 0)
        o->threads = omp_get_num_procs();
    char err[256];
    if (o->shard_s && shard_parse(o->shard_s, &o->shard, &o->nshards, err, sizeof err)) {
        cli_error("run", "%s", err);
        return 2;
    }
    return -1;
}

/* The closing table: the run's points (at most 40 rows) and, under an adaptive rule, where
 * each stands (summary_table.h). */
static void print_table(store *s, FILE *f)
{
    store_rows *q;
    char err[512];
    if (store_run_summary(s, &q, err, sizeof err)) {
        cli_error("run", "cannot summarize: %s", err);
        return;
    }
    fputc('\n', f);
    summary_table_print(f, q, 0, 40, "motornet run");
    store_rows_close(q);
}

/* What the start of a run did besides submitting: rows taken back from dead runners, rows
 * added by the adaptive catch-up. */
typedef struct {
    int reclaimed, grown;
} run_start;

/* Locks the store, takes back dead runners' rows, submits the job, restricts the run to its
 * points (and shard) and adds the adaptive batches that are due. Returns 0, or the exit
 * status after printing the error. */
static int submit(store *s, const job *j, const run_opts *o, int64_t *ids, store_added *add,
                  run_start *rs)
{
    char err[1024];
    int rc;
    if ((rc = store_lock(s, err, sizeof err)) ||
        (rc = rs->reclaimed = store_reclaim(s, err, sizeof err)) < 0 ||
        (rc = store_add_campaign(s, j, "motornet " MOTORNET_VERSION, add, ids, err, sizeof err)) ||
        (rc = store_run_begin(s, j, ids, err, sizeof err)) ||
        (o->nshards > 1 && (rc = store_run_shard(s, j, o->shard, o->nshards, err, sizeof err))) ||
        (rc = rs->grown = store_run_grow(s, err, sizeof err)) < 0) {
        if (rc == STORE_CONFLICT) /* the message names the file and line of the conflict */
            fprintf(stderr, "%s\n", err);
        else
            cli_error("run", "%s", err);
        return rc == STORE_CONFLICT ? 2 : 1;
    }
    store_run_retry_repeats(s, o->retry_failed);
    return 0;
}

/* What the run is about to do. */
static void print_plan(const job *j, const run_opts *o, const store_counts *c,
                       const store_added *add, const run_start *rs)
{
    long long to_run = c->total - c->done - c->exhausted;
    char until[128];
    job_rule_until(&j->rule, until, sizeof until);
    if (j->rule.adaptive)
        fprintf(stderr,
                "campaign '%s' in %s: %d points x %d..%d realizations (adaptive: until %s, "
                "batches of %d), %lld so far (%d new points, %d new realizations); the "
                "progress total (N+) counts those so far and grows with each batch\n",
                j->name, o->db, j->n_points, j->rule.min, j->rule.max, until, j->rule.batch,
                c->total, add->new_points, add->new_realizations);
    else
        fprintf(stderr,
                "campaign '%s' in %s: %d points x %d realizations = %lld (%d new points, "
                "%d new realizations)\n",
                j->name, o->db, j->n_points, j->realizations,
                o->nshards > 1 ? job_total(j) : c->total, add->new_points,
                add->new_realizations);
    store_added_warn(stderr, add, j->name);
    if (c->other_relax)
        fprintf(stderr,
                "%lld failed realizations ran with other relaxer settings than this job's: "
                "they are retried with these first\n",
                c->other_relax);
    if (rs->reclaimed)
        fprintf(stderr,
                "took back %d realizations left running by an earlier run that did "
                "not finish them\n",
                rs->reclaimed);
    if (rs->grown)
        fprintf(stderr,
                "added %d realizations: the next batches of points whose results call for "
                "them\n",
                rs->grown);
    if (o->nshards > 1)
        fprintf(stderr, "shard %d/%d: its share is %lld of the %s%lld realizations of the grid\n",
                o->shard + 1, o->nshards, c->total, j->rule.adaptive ? "at most " : "",
                job_total(j));
    fprintf(stderr, "%lld done, %lld to run on %d thread%s\n", c->done, to_run, o->threads,
            cli_plural(o->threads));
}

/* The command that resumes this run, as it works when printed: the job, the store and the
 * shard. A batch script whose store is a scratch copy names its own resume command in
 * MOTORNET_RESUME and the copy users can read in MOTORNET_HINT_DB (docs/CLUSTER.md). */
static void resume_hint(const run_opts *o, char *buf, size_t len)
{
    const char *cmd = getenv("MOTORNET_RESUME");
    if (cmd && *cmd)
        snprintf(buf, len, "%s", cmd);
    else if (o->nshards > 1)
        snprintf(buf, len, "motornet run %s --db %s --shard %d/%d", o->job_path, o->db,
                 o->shard + 1, o->nshards);
    else
        snprintf(buf, len, "motornet run %s --db %s", o->job_path, o->db);
}

static const char *hint_db(const run_opts *o)
{
    const char *db = getenv("MOTORNET_HINT_DB");
    return db && *db ? db : o->db;
}

/* What stays failed after a run, by kind (store.h, STORE_FAILED_*), and what can rescue it. */
static void print_failed(const run_opts *o, const store_counts *c)
{
    fprintf(stderr, "motornet run: %lld realizations stay failed:", c->total - c->done);
    const long long *k = c->exhausted_kind;
    if (k[STORE_FAILED_REPEATS])
        fprintf(stderr,
                " %lld failed the same way at every attempt with these relaxer settings (an "
                "iteration cap, a stall): a larger relax.max_iter or another relax.method in "
                "the job retries them on the same points, as does --retry-failed;",
                k[STORE_FAILED_REPEATS]);
    if (k[STORE_FAILED_RETRY])
        fprintf(stderr,
                " %lld after %d attempts (a larger relax.max_seconds or --max-attempts "
                "retries them);",
                k[STORE_FAILED_RETRY], o->max_attempts);
    if (k[STORE_FAILED_PARAMETER])
        fprintf(stderr, " %lld on their parameters (never retried);", k[STORE_FAILED_PARAMETER]);
    if (c->total - c->done > c->exhausted)
        fprintf(stderr, " %lld not finished by this run;", c->total - c->done - c->exhausted);
    fprintf(stderr,
            " see sqlite3 %s \"SELECT id, seed, failure, error FROM realizations WHERE status "
            "= 'failed'\"\n",
            hint_db(o));
}

/* The outcome after the run and its exit status. */
static int print_outcome(const job *j, const run_opts *o, const run_state *st,
                         const store_counts *c, int stopped)
{
    char resume[1024];
    resume_hint(o, resume, sizeof resume);
    if (st->error) {
        cli_error("run", "stopped: %s", st->err);
        fprintf(stderr, "nothing written is lost; resume with: %s\n", resume);
        return 1;
    }
    if (stopped) {
        cli_error("run", "interrupted with %lld of %lld done (exit status %d); resume with: %s",
                  c->done, c->total, CLI_EXIT_INTERRUPTED, resume);
        return CLI_EXIT_INTERRUPTED;
    }
    if (c->exhausted > 0 || c->done < c->total) {
        print_failed(o, c);
        return CLI_EXIT_FAILED;
    }
    if (!o->quiet && o->nshards > 1)
        fprintf(stderr,
                "shard %d/%d of campaign '%s': all its %lld realizations done "
                "(motornet merge CAMPAIGN.db SHARD.db ... puts the shards together%s)\n",
                o->shard + 1, o->nshards, j->name, c->total,
                j->rule.adaptive ? "; an adaptive campaign grows in rounds: docs/CLUSTER.md" : "");
    else if (!o->quiet)
        fprintf(stderr, "campaign '%s': all %lld realizations done\n", j->name, c->total);
    return 0;
}

/* The run itself on a submitted store: counts, plan, the engine, table and outcome. */
static int run_submitted(store *s, const job *j, const run_opts *o, const store_added *add,
                         const run_start *rs)
{
    char err[1024];
    run_state st;
    memset(&st, 0, sizeof st);
    st.s = s;
    st.j = j;
    st.max_attempts = o->max_attempts;
    char host[64] = "?";
    gethostname(host, sizeof host - 1);
    snprintf(st.runner, sizeof st.runner, "%s:%ld", host, (long)getpid());
    store_counts c;
    if (store_run_counts(s, o->max_attempts, &c, err, sizeof err)) {
        cli_error("run", "%s", err);
        return 1;
    }
    st.pg.quiet = o->quiet;
    st.pg.tty = isatty(STDERR_FILENO);
    st.pg.total = c.total;
    st.pg.done0 = st.pg.done = c.done;
    st.pg.failed = c.failed;
    st.pg.exhausted = c.exhausted;
    st.pg.t0 = st.pg.last = clock_now_s();
    st.pg.provisional = j->rule.adaptive;
    long long to_run = c.total - c.done - c.exhausted, failed0 = c.failed;
    if (!o->quiet)
        print_plan(j, o, &c, add, rs);
    int stopped = to_run > 0 ? runner_run(&st, o->threads) : 0;
    if (st.pg.done > st.pg.done0 || st.pg.failed > failed0)
        progress_show(&st.pg, 1);
    if (store_run_counts(s, o->max_attempts, &c, err, sizeof err) == 0 && !o->quiet && !st.error)
        print_table(s, stdout);
    int status = print_outcome(j, o, &st, &c, stopped);
    if (!o->quiet && st.n_ops > 0) {
        char el[32];
        progress_duration(clock_now_s() - st.pg.t0, el, sizeof el);
        fprintf(stderr,
                "this run: %lld realizations (%lld attempts) in %s on %d thread%s; the store "
                "took %.2f ms per attempt (%.3f %% of the compute)\n",
                st.n_real, st.n_ops, el, o->threads, cli_plural(o->threads),
                1e3 * st.store_s / (double)st.n_ops,
                st.compute_s > 0 ? 100 * st.store_s / st.compute_s : 0.0);
    }
    return status;
}

int cmd_run(int argc, char **argv)
{
    run_opts o;
    int rc = parse_run_opts(argc, argv, &o);
    if (rc >= 0)
        return rc;
    char err[1024];
    job *j = NULL;
    if (job_load(o.job_path, o.force, &j, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (mem_check_job(j, o.max_mem, o.threads, "run")) {
        job_free(j);
        return 2;
    }
    store *s = NULL;
    if ((rc = store_open(o.db, STORE_READWRITE, &s, err, sizeof err))) {
        cli_error("run", "%s", err);
        job_free(j);
        return cli_store_status(rc);
    }
    int status = 1;
    run_start rs = {0, 0};
    store_added add;
    int64_t *ids = malloc((size_t)j->n_points * sizeof *ids);
    if (!ids)
        cli_error("run", "out of memory");
    else if (!(status = submit(s, j, &o, ids, &add, &rs)))
        status = run_submitted(s, j, &o, &add, &rs);
    free(ids);
    store_close(s);
    job_free(j);
    return status;
}
