/* shard.c - the partition of a campaign into shards and the cost model (shard.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canon.h"
#include "err.h"
#include "shard.h"

int shard_offset(const char *hash, int nshards)
{
    uint64_t h = 0;
    for (int i = 0; i < 16 && hash[i]; i++) {
        char c = hash[i];
        int v = c >= '0' && c <= '9'   ? c - '0'
                : c >= 'a' && c <= 'f' ? c - 'a' + 10
                : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                       : 0;
        h = h << 4 | (uint64_t)v;
    }
    return nshards > 1 ? (int)(canon_splitmix64(h) % (uint64_t)nshards) : 0;
}

int shard_parse(const char *text, int *shard, int *nshards, char *err, size_t errlen)
{
    const char *slash = strchr(text, '/');
    char *end1 = NULL, *end2 = NULL;
    long i = -1, n = -1;
    if (slash && text[0] >= '0' && text[0] <= '9' && slash[1] >= '0' && slash[1] <= '9') {
        errno = 0;
        i = strtol(text, &end1, 10);
        n = strtol(slash + 1, &end2, 10);
        if (errno || end1 != slash || *end2)
            i = n = -1;
    }
    if (i < 0 || n < 0) {
        err_set(err, errlen,
                "--shard needs I/N (shard I of N, counted from 1: 1/4 .. 4/4), "
                "got '%s'",
                text);
        return -1;
    }
    if (n < 1 || n > SHARD_MAX) {
        err_set(err, errlen, "--shard %s: N must be 1 .. %d", text, SHARD_MAX);
        return -1;
    }
    if (i < 1 || i > n) {
        err_set(err, errlen, "--shard %s: I must be 1 .. %ld (shards are counted from 1)", text, n);
        return -1;
    }
    *shard = (int)i - 1;
    *nshards = (int)n;
    return 0;
}

double shard_cost_estimate(const realize_params *p)
{
    const double pi = 3.14159265358979323846;
    double nodes = (double)p->net.W * p->net.W * (0.5 + 0.75 * p->net.n_sub);
    double ref = 16.0 * 16 * (0.5 + 0.75 * 2);
    double base = 0.0375 * pow(nodes / ref, 1.5), t = base;
    double ns = p->net.n_sub, sn = sin(pi / (2 * ns));
    double f_buckle = 4 * p->net.kappa * ns * ns * sn * sn;
    int active = p->net.rho_m > 0 && p->net.f0 > f_buckle;
    if (active)
        t *= 7;
    if (p->net.span == MOTOR_SPAN_STRAND && p->net.rho_m > 0)
        t *= 2.5;
    /* a ramp step relaxes from the previous step's state, at the cost of about one passive
     * relaxation, a little more with motors */
    if (p->measure & MEASURE_RAMP)
        t += p->ramp_steps * 1.15 * base * (active ? 1.2 : 1);
    if (p->measure & MEASURE_NONAFFINE)
        t *= 1.1;
    return t;
}

double shard_costs(const job *j, int nshards, double *cost)
{
    for (int s = 0; s < nshards; s++)
        cost[s] = 0;
    double total = 0;
    for (int i = 0; i < j->n_points; i++) {
        double c = shard_cost_estimate(&j->points[i].p);
        int off = shard_offset(j->points[i].hash, nshards);
        /* realizations q*N .. q*N + N-1 cover every shard once; the rest a window from off */
        int full = j->realizations / nshards, rest = j->realizations % nshards;
        for (int s = 0; s < nshards; s++)
            cost[s] += c * full;
        for (int k = 0; k < rest; k++)
            cost[(off + full * nshards + k) % nshards] += c;
        total += c * j->realizations;
    }
    double max = 0;
    for (int s = 0; s < nshards; s++)
        max = cost[s] > max ? cost[s] : max;
    return total > 0 ? max / (total / nshards) : 0;
}
