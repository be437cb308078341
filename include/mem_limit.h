/* mem_limit.h - the memory limit of realizations (docs/RELIABILITY.md): before a network is
 * built its peak memory is estimated (net_memory_estimate) and a realization that would not
 * fit is refused with the estimate, the limit and how to raise it. Application code: it
 * reads /proc-like files (sysconf, the cgroup's memory.max). */
#ifndef MOTORNET_MEM_LIMIT_H
#define MOTORNET_MEM_LIMIT_H

#include <stddef.h>

#include "job.h"
#include "net.h"

/* The memory this process may use in bytes: physical memory, or the cgroup v2 limit
 * (/sys/fs/cgroup/memory.max) when that is lower. 0 if unknown. */
double mem_available_bytes(void);

/* The default limit per realization: half of mem_available_bytes() over the realizations run
 * at once (threads >= 1). 0 (no limit) if the machine's memory is unknown. */
double mem_default_limit(int threads);

/* 0 if the estimate of p fits limit_bytes (<= 0: no limit); otherwise -1 and one line in err:
 * "W=... n_sub=... Q=... needs an estimated X GB per realization, over the limit of Y GB
 * (WHY); OVERRIDE". why says where the limit comes from; override how to raise it. */
int mem_check(const net_params *p, double limit_bytes, const char *why, const char *override,
              char *err, size_t errlen);

/* The limit of a campaign command (run, validate: cmd names it in messages): the largest
 * point's estimate against opt_gb (--max-memory, NULL if not given), else the job's
 * max_memory, else mem_default_limit(threads). Returns 0, or -1 after printing the refusal
 * (or a bad --max-memory) on stderr. */
int mem_check_job(const job *j, const char *opt_gb, int threads, const char *cmd);

#endif
