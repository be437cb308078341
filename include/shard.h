/* shard.h - the partition of a campaign's (point, realization) list into N shards, for running
 * one campaign as N independent processes (a SLURM job array: docs/CLUSTER.md), and the cost
 * model of one realization that `validate` uses to estimate a campaign and its shards.
 *
 * The partition is a stripe with a hashed offset: realization idx of the point with hash H is
 * in shard (offset(H, N) + idx) mod N, offset(H, N) = splitmix64(H) mod N (H the point's
 * 64-bit hash, as parsed from its 16 hex digits). It depends on nothing but the point's
 * canonical hash, the index and N, so adding an axis value, a point or realizations never
 * moves a realization already assigned; and the realizations of every point are dealt round
 * the shards, so each shard gets floor(R/N) or ceil(R/N) realizations of every point: the same
 * mix of cheap and expensive points whatever the cost model says. Shards are 0-based here;
 * the command line counts them from 1. No globals, no I/O. */
#ifndef MOTORNET_SHARD_H
#define MOTORNET_SHARD_H

#include "job.h"
#include "realize.h"

#define SHARD_MAX 100000 /* the largest N accepted */

/* The shard offset of a point (0 .. nshards - 1) from its hash (16 hex digits). */
int shard_offset(const char *hash, int nshards);

/* The shard (0 .. nshards - 1) of realization idx of the point with that hash. */
static inline int shard_of(const char *hash, int idx, int nshards)
{
    return (int)(((long long)shard_offset(hash, nshards) + idx) % nshards);
}

/* The one other form of the partition, for a query over a point's realizations: shard_of(hash,
 * idx, nshards) == shard exactly when idx % nshards == shard_residue(hash, shard, nshards). */
static inline int shard_residue(const char *hash, int shard, int nshards)
{
    return ((shard - shard_offset(hash, nshards)) % nshards + nshards) % nshards;
}

/* Parses "I/N" (1 <= I <= N <= SHARD_MAX, 1-based) into *shard (0-based) and *nshards.
 * Returns 0, or -1 with a message in err. */
int shard_parse(const char *text, int *shard, int *nshards, char *err, size_t errlen);

/* A rough cost model of one realization in CPU seconds with the default relaxer (trust):
 * 0.0375 s for a passive W = 16, n_sub = 2 network, growing as nodes^1.5, x7 with motors above
 * the buckling load of a segment, x2.5 with strand motors; a ramp adds 1.15 of the passive
 * cost per step, 1.2 times that with those motors; x1.1 with the non-affinity. Measured by
 * `nice -n 19 sh tools/cost_calibrate.sh` (CPU s of `motornet run JOB --threads 1`, Q = 0.25,
 * kappa = 1e-3, rho_M = 0.061, f0 = 0.02, the span named, trust and newton side by side, the
 * 2-core EPYC at load 10-14; build/bench/cost.tsv): passive 0.0375, 0.095, 0.299, 1.09 s per
 * realization at W = 16, 24, 32, 48 (nodes^1.5 within 1.35x); dipole motors 15.0x, 5.5x,
 * 5.4x of those (7x pooled: the W = 16 mean carries a seed that takes 5000 iterations);
 * strand over segment 0.94x, 2.4x, 3.6x (2.5x pooled); 20 ramp steps add 0.86 s passive,
 * 1.01 s with dipoles at W = 16; the non-affinity 1.1x. newton costs as much passive and
 * 1.06-3.3x more with motors (the accurate preset's estimate is low by that). */
double shard_cost_estimate(const realize_params *p);

/* Estimated CPU seconds of each of nshards shards of j into cost[0 .. nshards - 1]; returns
 * max / mean (1 is perfect balance; 0 for an empty grid). */
double shard_costs(const job *j, int nshards, double *cost);

#endif
