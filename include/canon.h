/* canon.h - the bytes that identify a point and its realizations: the one text form of a
 * double, the canonical text of a point and its FNV-1a 64 hash, the seed of a realization
 * (splitmix64 of a hash), and the settings JSON stored with a point. Same bytes on every
 * machine and thread count; stores and shards depend on them never changing. */
#ifndef MOTORNET_CANON_H
#define MOTORNET_CANON_H

#include <stddef.h>
#include <stdint.h>

#include "realize.h"

/* The seed of realization idx of a point with lattice W and dilution Q in a campaign with
 * seed campaign_seed. Only these four enter (common random numbers: every kappa, rho_M, f0,
 * motor and n_sub of a grid runs on the same networks). Stable: splitmix64 finalizer of the
 * FNV-1a 64 hash of the text "seed=S;W=W;Q=Q;idx=I" (Q in canon_format_double form), with the
 * top bit cleared so that it fits SQLite's signed INTEGER. */
uint64_t canon_seed(uint64_t campaign_seed, int W, double Q, int idx);

/* The one text form of a double in canonical texts: the shortest "%.Ng" (N = 1..17) that
 * reads back as the same double ("0.001" for both 1e-3 and 0.001). Returns buf. */
char *canon_format_double(double x, char *buf, size_t len);

/* FNV-1a 64 of n bytes. */
uint64_t canon_fnv1a64(const void *data, size_t n);

/* The canonical text of p (the parameters that define a point's results, sorted keys) into
 * buf; the hash of that text into hash (17 bytes). */
void canon_point_text(const realize_params *p, char *buf, size_t len, char hash[17]);

/* The splitmix64 finalizer (Steele, Lea, Flood 2014): the one bit mixer of seeds and shards. */
uint64_t canon_splitmix64(uint64_t x);

/* h as 16 lower-case hex digits and a NUL. */
void canon_hex64(uint64_t h, char out[17]);

/* The measurement flags as "linear+ramp+nonaffine" (those set, in that order). Returns buf. */
const char *canon_measure_text(unsigned m, char *buf, size_t len);

/* The settings of p that define its results besides the network (measurements, tolerance,
 * perturbation) as the JSON object stored with a point. */
void canon_point_settings(const realize_params *p, char *buf, size_t len);

/* The relaxer's budget: the keys of a canonical text (as stores before it was left out wrote
 * them) that decide how an equilibrium is reached, not which: "fallback", "max_iter",
 * "max_seconds", "method", NULL-terminated. */
extern const char *const canon_budget_keys[];

/* The relaxer settings of p as the JSON object stored with each attempt of a realization:
 * {"method":"trust","max_iter":0,"max_seconds":0,"fallback":"newton"}. */
void canon_point_relax(const realize_params *p, char *buf, size_t len);

/* A canonical text without its canon_budget_keys into buf: the identity of a point of an
 * older store (its migration rehashes the points with it). */
void canon_identity_text(const char *canonical, char *buf, size_t len);

#endif
