/* mem_limit.c - the memory limit of realizations (mem_limit.h). */
#include "mem_limit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "cli.h"
#include "err.h"

double mem_available_bytes(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    double phys = pages > 0 && size > 0 ? (double)pages * (double)size : 0;
    FILE *f = fopen("/sys/fs/cgroup/memory.max", "r"); /* "max" when unlimited */
    if (f) {
        char buf[64] = "";
        if (fgets(buf, sizeof buf, f)) {
            char *end;
            double v = strtod(buf, &end);
            if (end != buf && v > 0 && (phys == 0 || v < phys))
                phys = v;
        }
        fclose(f);
    }
    return phys;
}

double mem_default_limit(int threads)
{
    return mem_available_bytes() / 2 / (threads > 0 ? threads : 1);
}

int mem_check(const net_params *p, double limit_bytes, const char *why, const char *override,
              char *err, size_t errlen)
{
    double est = net_memory_estimate(p);
    if (!(limit_bytes > 0) || est <= limit_bytes)
        return 0;
    err_set(err, errlen,
            "W=%d n_sub=%d Q=%g needs an estimated %.3g GB per realization, over "
            "the limit of %.3g GB (%s): %s",
            p->W, p->n_sub, p->Q, est / 1e9, limit_bytes / 1e9, why, override);
    return -1;
}

/* The memory limit (docs/RELIABILITY.md): the largest point's estimate against --max-memory,
 * else the job's max_memory, else half of the machine's memory over the threads. Returns 0,
 * or -1 after printing the refusal (or a bad --max-memory). */
int mem_check_job(const job *j, const char *opt_gb, int threads, const char *cmd)
{
    double gb = 0;
    char why[128];
    if (opt_gb) {
        char *end;
        gb = strtod(opt_gb, &end);
        if (end == opt_gb || *end || !(gb > 0) || !isfinite(gb)) {
            cli_error(cmd, "--max-memory needs a number of GB > 0, got '%s'", opt_gb);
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
                  "in the job)",
                  err, sizeof err)) {
        cli_error(cmd, "%s: %s", j->file, err);
        return -1;
    }
    return 0;
}
