/* progress.c - the progress display of a campaign run (progress.h). */
#include <math.h>
#include <stdio.h>

#include "clock.h"
#include "progress.h"

void progress_duration(double s, char *buf, size_t len)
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

void progress_show(progress *pg, int final)
{
    if (pg->quiet)
        return;
    double t = clock_now_s();
    if (!final && t - pg->last < (pg->tty ? 0.2 : 10.0))
        return;
    pg->last = t;
    double el = t - pg->t0;
    long long ran = pg->done - pg->done0;
    double rate = el > 0 ? (double)ran / el : 0;
    long long left = pg->total - pg->done - pg->exhausted;
    char eta[32], elapsed[32];
    progress_duration(rate > 0 ? (double)left / rate : NAN, eta, sizeof eta);
    progress_duration(el, elapsed, sizeof elapsed);
    double frac = pg->total ? (double)pg->done / (double)pg->total : 1;
    /* an adaptive total so far, the ETA of that total: both grow as batches are added */
    const char *more = pg->provisional && !final ? "+" : "";
    if (pg->tty) {
        char bar[31];
        int w = (int)(frac * 30);
        for (int i = 0; i < 30; i++)
            bar[i] = i < w ? '#' : '.';
        bar[30] = 0;
        fprintf(stderr, "\r[%s] %lld/%lld%s %3.0f%%  failed %lld  %.2f/s  ETA %s \033[K%s", bar,
                pg->done, pg->total, more, 100 * frac, pg->failed, rate, eta, final ? "\n" : "");
    } else {
        fprintf(stderr,
                "progress: %lld/%lld%s done (%.0f%%), %lld failed, %.2f/s, elapsed %s, "
                "ETA %s\n",
                pg->done, pg->total, more, 100 * frac, pg->failed, rate, elapsed, eta);
    }
    fflush(stderr);
}
