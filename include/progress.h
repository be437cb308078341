/* progress.h - the progress display of a campaign run on stderr: a redrawn bar on a terminal
 * (at most every 0.2 s), a plain line every 10 s otherwise (a log file, a SLURM job). */
#ifndef MOTORNET_PROGRESS_H
#define MOTORNET_PROGRESS_H

#include <stddef.h>

typedef struct {
    int quiet, tty;
    long long total, done0, done, failed, exhausted; /* done0: done when the run began */
    double t0, last;                                 /* clock_now_s() at the start, last shown */
    int drawn;
    int provisional; /* the total grows (an adaptive rule adds batches): shown as "80+" */
} progress;

/* Shows the progress if due (always when final; a bar ends its line then). */
void progress_show(progress *pg, int final);

/* s seconds as "m:ss" or "h:mm:ss" ("?" if not finite or negative). */
void progress_duration(double s, char *buf, size_t len);

#endif
