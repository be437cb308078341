/* clock.h - the one clock of motornet: seconds on the monotonic clock, for budgets and
 * timings (it must not jump with the wall clock). Not I/O: the core uses it too. */
#ifndef MOTORNET_CLOCK_H
#define MOTORNET_CLOCK_H

#include <time.h>

static inline double clock_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif
