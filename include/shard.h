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

/* A rough cost model of one realization in CPU seconds (measured with the default relaxer:
 * 0.084 s for a passive W = 16, n_sub = 2 network, growing as nodes^1.5, x5.7 with motors
 * above the buckling load of a segment, x1.5 with strand motors; a ramp adds 0.65 of the
 * passive cost per step, 3x that with those motors; x1.2 with the non-affinity). The first
 * two were measured side by side on the 2-core EPYC (loaded): 16 realizations each of W = 16,
 * kappa = 1e-3, rho_M = 0.061 at f0 = 0 and f0 = 0.02, `/usr/bin/time motornet run JOB
 * --threads 1`: 1.34 and 7.67 CPU s (user + sys). The strand factor likewise: 4 realizations
 * each of W = 24, rho_M = 0.061, kappa = 1e-3 and 1e-2, f0 = 20 kappa (preset fast), segment
 * 4.36 and strand 6.70 CPU s (1.54x). The ramp's, as the CPU s of 8 seeds of `motornet
 * realize --W 16 --measure linear[,ramp --ramp 1e-3:1:20:log]`: passive 0.45 -> 6.28, f0 =
 * 0.02 5.37 -> 23.6, i.e. 0.65 and 2.0 passive realizations per step, not a whole relaxation
 * each. */
double shard_cost_estimate(const realize_params *p);

/* Estimated CPU seconds of each of nshards shards of j into cost[0 .. nshards - 1]; returns
 * max / mean (1 is perfect balance; 0 for an empty grid). */
double shard_costs(const job *j, int nshards, double *cost);

#endif
