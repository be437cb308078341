/* cli_validate.c - `motornet validate JOB.yaml`: checks a job file completely and prints the
 * size of its grid and the estimates of its cost and memory (and per shard). Writes nothing. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "cli_opts.h"
#include "job.h"
#include "mem_limit.h"
#include "progress.h"
#include "shard.h"

static const char VALIDATE_USAGE[] = "motornet validate JOB.yaml [--force] [--threads N] "
                                     "[--shards N] [--max-memory GB]";

/* The estimated cost of each of nshards shards. Returns 0, or -1 out of memory. */
static int print_shards(const job *j, int nshards, int threads)
{
    char c1[32], c2[32];
    double *cost = malloc((size_t)nshards * sizeof *cost);
    if (!cost)
        return -1;
    double imb = shard_costs(j, nshards, cost), lo = cost[0], hi = cost[0];
    for (int k = 0; k < nshards; k++) {
        lo = cost[k] < lo ? cost[k] : lo;
        hi = cost[k] > hi ? cost[k] : hi;
    }
    progress_duration(lo / threads, c1, sizeof c1);
    progress_duration(hi / threads, c2, sizeof c2);
    printf("%d shards: estimated %s .. %s each on %d threads; imbalance (slowest / mean) "
           "%.3f\n",
           nshards, c1, c2, threads, imb);
    for (int k = 0; k < nshards && nshards <= 64; k++)
        printf("  shard %d/%d: %.1f CPU s\n", k + 1, nshards, cost[k]);
    free(cost);
    return 0;
}

int cmd_validate(int argc, char **argv)
{
    int force = 0, threads = 0, nshards = 0;
    const char *max_mem = NULL;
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
    };
    const int n_o = (int)(sizeof o / sizeof o[0]);
    const char *pos[1];
    int n_pos, rc = opts_parse_args("validate", o, n_o, argc, argv, pos, 1, &n_pos);
    if (rc == 1) {
        opts_print_help(
            stdout, VALIDATE_USAGE,
            "Checks a job file completely (every error as FILE:LINE:COL: message), then\n"
            "prints the size of its grid and an estimate of its cost. Writes nothing.",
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
    if (mem_check_job(j, max_mem, threads, "validate")) {
        job_free(j);
        return 2;
    }
    double cpu = 0;
    for (int i = 0; i < j->n_points; i++)
        cpu += shard_cost_estimate(&j->points[i].p) * j->realizations;
    char c1[32], c2[32];
    progress_duration(cpu, c1, sizeof c1);
    progress_duration(cpu / threads, c2, sizeof c2);
    printf("%s: ok\ncampaign '%s', seed %llu\n", pos[0], j->name, (unsigned long long)j->seed);
    if (j->rule.adaptive) {
        char c0[32], c3[32];
        double lo = cpu * j->rule.min / j->rule.max;
        progress_duration(lo, c0, sizeof c0);
        progress_duration(lo / threads, c3, sizeof c3);
        printf("%d points x %d..%d realizations (adaptive: batches of %d until the relative "
               "standard error of %s <= %g) = %lld..%lld realizations\n"
               "estimated cost: %s .. %s CPU (h:m:s), about %s .. %s on %d threads (a rough "
               "model: the first results give the real rate)\n",
               j->n_points, j->rule.min, j->rule.max, j->rule.batch, job_of_names[j->rule.of],
               j->rule.target, job_total_min(j), job_total(j), c0, c1, c3, c2, threads);
    } else
        printf("%d points x %d realizations = %lld realizations\n"
               "estimated cost: %s CPU (h:m:s), about %s on %d threads (a rough model: the "
               "first results give the real rate)\n",
               j->n_points, j->realizations, job_total(j), c1, c2, threads);
    double mem = 0;
    for (int i = 0; i < j->n_points; i++)
        mem = fmax(mem, net_memory_estimate(&j->points[i].p.net));
    printf("estimated memory: %.3g MB per realization at most, %.3g MB on %d threads\n", mem / 1e6,
           mem * threads / 1e6, threads);
    if (nshards > 0 && print_shards(j, nshards, threads)) {
        job_free(j);
        return 1;
    }
    job_free(j);
    return 0;
}
