/* job.h - campaign job files: a YAML grid of parameter points (docs/CAMPAIGNS.md), checked
 * completely before anything runs and expanded into points with a canonical text and hash.
 * Every error names FILE:LINE:COL. The one function that maps a point and a realization index
 * to a seed lives here too. No globals; the only I/O is reading the job file. */
#ifndef MOTORNET_JOB_H
#define MOTORNET_JOB_H

#include <stddef.h>
#include <stdint.h>

#include "realize.h"

/* A grid larger than this many realizations is refused unless forced. */
#define JOB_MAX_REALIZATIONS 100000
/* The absolute cap, even when forced (keeps the expansion's memory bounded). */
#define JOB_HARD_MAX_REALIZATIONS 100000000LL

/* Sanity caps beyond MODEL.md's limits (a larger network does not fit an int index). */
#define JOB_MAX_W 4096
#define JOB_MAX_N_SUB 64

/* One expanded grid point: the full parameters of its realizations (p.net.seed is left 0:
 * the seed of a realization comes from job_seed), the canonical text of everything that
 * defines its results and the hash of that text. */
typedef struct {
    realize_params p;
    char canon[512];    /* sorted "key=value;" text, floats in job_format_double form */
    char hash[17];      /* FNV-1a 64 of canon, 16 lower-case hex digits */
    char settings[384]; /* measurement and relaxer settings as a JSON object */
} job_point;

typedef struct {
    char file[256];      /* the name used in messages */
    char name[64];       /* campaign name (key `name`, default: the file's base name) */
    uint64_t seed;       /* campaign seed (< 2^63) */
    int seed_line, seed_col; /* where `seed` was given (0 when defaulted) */
    int realizations;    /* per point */
    double max_memory_gb; /* key `max_memory`: memory limit per realization in GB, 0: default */
    int n_points;
    job_point *points;
    char *yaml;          /* the file's text, NUL-terminated */
    size_t yaml_len;
    char yaml_hash[17];  /* FNV-1a 64 of the text */
} job;

/* Reads, checks and expands the job file at path. force lifts the JOB_MAX_REALIZATIONS limit.
 * On success returns 0 and a job in *out (free with job_free). On any error returns -1, *out
 * is NULL and err holds one line "FILE:LINE:COL: message" (or "FILE: message" when there is
 * no position, e.g. an unreadable file). */
int job_load(const char *path, int force, job **out, char *err, size_t errlen);

/* As job_load, from text in memory (len bytes); fname is the name used in messages. */
int job_load_text(const char *text, size_t len, const char *fname, int force, job **out,
                  char *err, size_t errlen);

void job_free(job *j);

/* Total realizations of the grid. */
static inline long long job_total(const job *j) { return (long long)j->n_points * j->realizations; }

/* The seed of realization idx of a point with lattice W and dilution Q in a campaign with
 * seed campaign_seed. Only these four enter (common random numbers: every kappa, rho_M, f0,
 * motor and n_sub of a grid runs on the same networks). Stable: splitmix64 finalizer of the
 * FNV-1a 64 hash of the text "seed=S;W=W;Q=Q;idx=I" (Q in job_format_double form), with the
 * top bit cleared so that it fits SQLite's signed INTEGER. */
uint64_t job_seed(uint64_t campaign_seed, int W, double Q, int idx);

/* The one text form of a double in canonical texts: the shortest "%.Ng" (N = 1..17) that
 * reads back as the same double ("0.001" for both 1e-3 and 0.001). Returns buf. */
char *job_format_double(double x, char *buf, size_t len);

/* FNV-1a 64 of n bytes. */
uint64_t job_fnv1a64(const void *data, size_t n);

/* The canonical text of p (the parameters that define a point's results, sorted keys) into
 * buf; the hash of that text into hash (17 bytes). */
void job_point_canonical(const realize_params *p, char *buf, size_t len, char hash[17]);

/* Name of a motor model ("dipole", "restlength"). */
const char *job_motor_name(motor_model m);

#endif
