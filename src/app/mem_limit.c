/* mem_limit.c - the memory limit of realizations (mem_limit.h). */
#include "mem_limit.h"

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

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
    snprintf(err, errlen, "W=%d n_sub=%d Q=%g needs an estimated %.3g GB per realization, over "
             "the limit of %.3g GB (%s): %s", p->W, p->n_sub, p->Q, est / 1e9, limit_bytes / 1e9,
             why, override);
    return -1;
}
