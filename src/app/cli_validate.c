/* cli_validate.c - `motornet validate JOB.yaml`: checks a job file completely and prints the
 * size of its grid and the estimates of its cost and memory (and per shard). Writes nothing. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>

#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_opts.h"
#include "job.h"
#include "mem_limit.h"
#include "motor_check.h"
#include "names.h"
#include "progress.h"
#include "shard.h"
#include "store.h"

static const char VALIDATE_USAGE[] = "motornet validate JOB.yaml [--force] [--threads N] "
                                     "[--shards N] [--max-memory GB] [--db FILE]";

/* The estimated cost of each of nshards shards: the slowest and the fastest, over the same
 * range of realizations a point as the total (min .. max of an adaptive rule), and the
 * shards that get no realization at all. Returns 0, or -1 out of memory. */
static int print_shards(const job *j, int nshards, int threads)
{
    double *cost = malloc((size_t)nshards * sizeof *cost);
    if (!cost)
        return -1;
    double imb = shard_costs(j, nshards, cost), lo = cost[0], hi = cost[0];
    int empty = 0;
    for (int k = 0; k < nshards; k++) {
        lo = cost[k] < lo ? cost[k] : lo;
        hi = cost[k] > hi ? cost[k] : hi;
        empty += cost[k] <= 0;
    }
    /* shard_costs counts the adaptive rule's max realizations a point; its min scales down */
    double at_min = j->rule.adaptive ? (double)j->rule.min / j->rule.max : 1;
    char s1[32], s2[32], f1[32], f2[32];
    progress_duration(hi * at_min / threads, s1, sizeof s1);
    progress_duration(hi / threads, s2, sizeof s2);
    progress_duration(lo * at_min / threads, f1, sizeof f1);
    progress_duration(lo / threads, f2, sizeof f2);
    if (j->rule.adaptive)
        printf("%d shards on %d thread%s each: the slowest estimated %s .. %s, the fastest %s .. "
               "%s (%d..%d realizations a point); imbalance (slowest / mean) %.3f\n",
               nshards, threads, cli_plural(threads), s1, s2, f1, f2, j->rule.min,
               j->rule.max, imb);
    else
        printf("%d shards on %d thread%s each: the slowest estimated %s, the fastest %s; "
               "imbalance (slowest / mean) %.3f\n",
               nshards, threads, cli_plural(threads), s2, f2, imb);
    if (empty)
        printf("warning: %d of the %d shards get no realization (more shards than "
               "realizations a point spread over the points): --shards %d or fewer\n",
               empty, nshards, j->realizations);
    for (int k = 0; k < nshards && nshards <= 64; k++)
        printf("  shard %d/%d: %.1f CPU s\n", k + 1, nshards, cost[k]);
    free(cost);
    return 0;
}

/* s seconds as h:mm:ss, the form the estimate's label names. */
static void hms(double s, char *buf, size_t len)
{
    if (!isfinite(s) || s < 0) {
        snprintf(buf, len, "?");
        return;
    }
    long t = (long)(s + 0.5);
    snprintf(buf, len, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
}

/* The value of axis k of point i (the motor as 0/1). */
static double axis_value(const job *j, int i, int k)
{
    const net_params *n = &j->points[i].p.net;
    const double v[] = {n->W, n->Q, n->kappa, n->rho_m, n->f0, n->motor, n->n_sub, n->span};
    return v[k];
}

/* The expanded values of every axis, in grid order (at most 12 each). */
static void print_axes(const job *j)
{
    static const char *const names[] = {"W",  "Q",     "kappa", "rho_M",
                                        "f0", "motor", "n_sub", "motor_span"};
    enum { MAX_SHOWN = 12 };
    for (int k = 0; k < 8; k++) {
        double seen[MAX_SHOWN];
        int n = 0, more = 0;
        for (int i = 0; i < j->n_points; i++) {
            double x = axis_value(j, i, k);
            int dup = 0;
            for (int m = 0; m < n && !dup; m++)
                dup = seen[m] == x;
            if (dup)
                continue;
            if (n < MAX_SHOWN)
                seen[n++] = x;
            else
                more = 1; /* values past the 12th may repeat: "..." only */
        }
        printf("  %-10s", names[k]);
        for (int m = 0; m < n; m++) {
            char b[32];
            if (k == 5)
                snprintf(b, sizeof b, "%s", motor_name((motor_model)(int)seen[m]));
            else if (k == 7)
                snprintf(b, sizeof b, "%s", seen[m] ? "strand" : "segment");
            else
                canon_format_double(seen[m], b, sizeof b);
            printf("%s%s", m ? ", " : " ", b);
        }
        printf("%s\n", more ? ", ..." : "");
    }
}

/* With --db: what a run of the job would add to that store. Returns 0, or 1 after the message. */
static int print_new(const job *j, const char *db)
{
    if (access(db, F_OK) != 0) {
        printf("%s does not exist: run would create it with all %d points and %lld "
               "realizations\n",
               db, j->n_points, job_total(j));
        return 0;
    }
    char err[1024];
    store *s = NULL;
    store_added a;
    if (store_open(db, STORE_READ_CURRENT, &s, err, sizeof err) ||
        store_preview(s, j, &a, err, sizeof err)) {
        cli_error("validate", "%s", err);
        store_close(s);
        return 1;
    }
    store_close(s);
    printf("in %s: %d of the %d points and %s%d of the %lld realizations would be new\n", db,
           a.new_points, j->n_points, j->rule.adaptive ? "at most " : "", a.new_realizations,
           job_total(j));
    store_added_warn(stdout, &a, j->name);
    return 0;
}

/* The linear response of one realization of p: CPU seconds and memory beside the relaxation's
 * (a fit to tools/bench_linear_cost.sh, docs/PERFORMANCE.md "The linear response": 0.49 CPU s
 * and 12 MB at W = 64 growing like nodes^1.25 and nodes; n: the nodes before pruning, as in
 * net_memory_estimate). Each G is one; an active point adds G0's, a ramp one per step. */
static void linear_estimate(const realize_params *p, double *cpu, double *mem)
{
    *cpu = *mem = 0;
    if (!(p->measure & (MEASURE_LINEAR | MEASURE_RAMP | MEASURE_NONAFFINE)))
        return;
    double w2 = (double)p->net.W * p->net.W, q = p->net.Q > 0 ? p->net.Q : 0;
    double n = w2 * (1 + 3 * (1 - q) * (p->net.n_sub > 1 ? p->net.n_sub - 1 : 0));
    double solves = (p->net.rho_m > 0 ? 2 : 1) + ((p->measure & MEASURE_RAMP) ? p->ramp_steps : 0);
    *cpu = solves * 0.49 * pow(n / 13312.0, 1.25);
    *mem = 1.1 * 1024 * n;
}

/* The report of a valid job: size, axes, cost and memory estimates, shards, --db. */
static int report(const job *j, const char *path, int threads, int nshards, const char *db)
{
    double cpu = 0;
    for (int i = 0; i < j->n_points; i++)
        cpu += shard_cost_estimate(&j->points[i].p) * j->realizations;
    char c1[32], c2[32];
    hms(cpu, c1, sizeof c1);
    hms(cpu / threads, c2, sizeof c2);
    printf("%s: ok\ncampaign '%s', seed %llu\n", path, j->name, (unsigned long long)j->seed);
    if (job_span_defaulted(j)) /* docs/CAMPAIGNS.md, "The default motor span" */
        printf("notice: %s names no motor_span, so its motors span strands (motor_span: strand, "
               "the default); 'motor_span: segment' chooses the segment span, and keeps a "
               "campaign made with it before\n",
               path);
    if (j->rule.adaptive) {
        char c0[32], c3[32];
        double lo = cpu * j->rule.min / j->rule.max;
        hms(lo, c0, sizeof c0);
        hms(lo / threads, c3, sizeof c3);
        char until[128];
        job_rule_until(&j->rule, until, sizeof until);
        printf("%d points x %d..%d realizations (adaptive: batches of %d until %s) = "
               "%lld..%lld realizations\n"
               "axes (the expanded values):\n",
               j->n_points, j->rule.min, j->rule.max, j->rule.batch, until, job_total_min(j),
               job_total(j));
        print_axes(j);
        printf("estimated cost: %s .. %s CPU (h:mm:ss), about %s .. %s on %d thread%s (a rough "
               "model: the first results give the real rate)\n",
               c0, c1, c3, c2, threads, cli_plural(threads));
    } else {
        printf("%d points x %d realizations = %lld realizations\naxes (the expanded values):\n",
               j->n_points, j->realizations, job_total(j));
        print_axes(j);
        printf("estimated cost: %s CPU (h:mm:ss), about %s on %d thread%s (a rough model: the "
               "first results give the real rate)\n",
               c1, c2, threads, cli_plural(threads));
    }
    double mem = 0;
    for (int i = 0; i < j->n_points; i++)
        mem = fmax(mem, net_memory_estimate(&j->points[i].p.net));
    printf("estimated memory: %.3g MB per realization at most, %.3g MB on %d thread%s\n", mem / 1e6,
           mem * threads / 1e6, threads, cli_plural(threads));
    double lin_cpu = 0, lin_mem = 0;
    for (int i = 0; i < j->n_points; i++) {
        double c, m;
        linear_estimate(&j->points[i].p, &c, &m);
        lin_cpu = fmax(lin_cpu, c);
        lin_mem = fmax(lin_mem, m);
    }
    if (lin_cpu > 0)
        printf("the linear response (G, G0, a ramp's K) adds about %.2g CPU s and %.3g MB to a "
               "realization at most\n",
               lin_cpu, lin_mem / 1e6);
    if (nshards > 0 && print_shards(j, nshards, threads))
        return 1;
    return db ? print_new(j, db) : 0;
}

int cmd_validate(int argc, char **argv)
{
    int force = 0, threads = 0, nshards = 0;
    const char *max_mem = NULL, *db = NULL;
    char thr_def[32];
    snprintf(thr_def, sizeof thr_def, "all cores, %d here", omp_get_num_procs());
    const opt o[] = {
        {"--force", OPT_FLAG, &force, "accept a grid larger than 100000 realizations", NULL, "off"},
        {"--threads", OPT_COUNT, &threads, "threads assumed for the wall-time estimate", "N",
         thr_def},
        {"--shards", OPT_COUNT, &nshards,
         "also the estimated cost of each of N shards (run --shard)", "N", "none"},
        {"--max-memory", OPT_TEXT, &max_mem, "the memory limit per realization to check against",
         "GB", "as run"},
        {"--db", OPT_TEXT, &db, "also say which points and realizations would be new in FILE",
         "FILE", "none"},
    };
    const int n_o = (int)(sizeof o / sizeof o[0]);
    const char *pos[1];
    int n_pos, rc = opts_parse_args("validate", o, n_o, argc, argv, pos, 1, &n_pos);
    if (rc == 1) {
        opts_print_help(
            stdout, VALIDATE_USAGE,
            "Checks a job file completely (every error as FILE:LINE:COL: message; a rho_M\n"
            "whose motors do not fit a realization's network is found by building the\n"
            "networks, unrelaxed), then prints the size of its grid, the expanded axis values\n"
            "and an estimate of its cost. Writes nothing.",
            o, n_o);
        return 0;
    }
    if (rc || n_pos != 1) {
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
    int status = 0;
    if (mem_check_job(j, max_mem, threads, "validate"))
        status = 2;
    else if ((rc = motor_check_job(j)))
        status = rc < 0 ? 1 : 2;
    else
        status = report(j, pos[0], threads, nshards, db);
    job_free(j);
    return status;
}
