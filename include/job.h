/* job.h - campaign job files: a YAML grid of parameter points (docs/CAMPAIGNS.md), checked
 * completely before anything runs and expanded into points with a canonical text and hash.
 * Every error names FILE:LINE:COL. The canonical texts, hashes and seeds are in canon.h. No
 * globals; the only I/O is reading the job file. */
#ifndef MOTORNET_JOB_H
#define MOTORNET_JOB_H

#include <stddef.h>
#include <stdint.h>

#include "canon.h"
#include "realize.h"

/* A grid larger than this many realizations is refused unless forced. */
#define JOB_MAX_REALIZATIONS 100000
/* The absolute cap, even when forced (keeps the expansion's memory bounded). */
#define JOB_HARD_MAX_REALIZATIONS 100000000LL

/* Sanity caps beyond MODEL.md's limits (a larger network does not fit an int index). */
#define JOB_MAX_W 4096
#define JOB_MAX_N_SUB 64

/* One expanded grid point: the full parameters of its realizations (p.net.seed is left 0:
 * the seed of a realization comes from canon_seed), the canonical text of everything that
 * defines its results and the hash of that text. */
typedef struct {
    realize_params p;
    char canon[512];       /* sorted "key=value;" text, floats in canon_format_double form */
    char hash[17];         /* FNV-1a 64 of canon, 16 lower-case hex digits */
    char settings[384];    /* measurement settings and tolerance as a JSON object */
    char relax[160];       /* the relaxer's budget as a JSON object (canon_point_relax) */
    int rho_line, rho_col; /* where its rho_M value is in the file (0 when defaulted) */
    int group; /* the first point of the job that differs from it only in the axes of the
                  rule's group (itself without a group): they get the same batches */
} job_point;

/* The quantity an adaptive rule watches (key realizations.of): G, G/G0, Gamma, sigma_c. */
enum { JOB_OF_G, JOB_OF_G_G0, JOB_OF_GAMMA, JOB_OF_SIGMA_C, JOB_N_OF };
/* "G", "G_G0", "Gamma", "sigma_c": indexed by JOB_OF_*, NULL-terminated. */
extern const char *const job_of_names[];

/* How many realizations a point gets (key realizations, docs/CAMPAIGNS.md; a rule:
 * docs/ADAPTIVE.md). Fixed (an integer N): min = max = batch = N. Adaptive (a mapping): min rows
 * per point at submission, then batches of batch more, up to max, while fewer than min of them
 * are done (failures are replaced) or the relative standard error of the mean of `of` over the
 * point's stable (G >= 0), done realizations exceeds target (or fewer than 2 values are
 * usable); a rule without target (INFINITY) only tops points up to min done (store_adapt.c
 * decides). */
typedef struct {
    int adaptive;
    int min, max, batch;
    double target;  /* adaptive only; INFINITY: none */
    int of;         /* JOB_OF_*, adaptive only */
    unsigned group; /* adaptive only (key group): bit a set for axis AX_a (job_axes.h); the
                       points that differ only in those axes grow together (job_point.group) */
} job_rule;

/* What an adaptive rule samples until, as a clause: "the relative standard error of the mean
 * of G_G0 <= 0.2", or "8 are done (...)" without a target; with a group, "; grown together
 * across motor_span". */
void job_rule_until(const job_rule *r, char *buf, size_t n);

typedef struct {
    char file[256];          /* the name used in messages */
    char name[64];           /* campaign name (key `name`, default: the file's base name) */
    uint64_t seed;           /* campaign seed (< 2^63) */
    int seed_line, seed_col; /* where `seed` was given (0 when defaulted) */
    int realizations;        /* per point: the count, or the adaptive rule's max */
    job_rule rule;
    double max_memory_gb; /* key `max_memory`: memory limit per realization in GB, 0: default */
    int n_points;
    job_point *points;
    char *yaml; /* the file's text, NUL-terminated */
    size_t yaml_len;
    char yaml_hash[17]; /* FNV-1a 64 of the text */
    int span_named;     /* the file names motor_span (else its points take the default span) */
} job;

/* Reads, checks and expands the job file at path. force lifts the JOB_MAX_REALIZATIONS limit.
 * On success returns 0 and a job in *out (free with job_free). On any error returns -1, *out
 * is NULL and err holds one line "FILE:LINE:COL: message" per error found (or "FILE:
 * message" when there is no position, e.g. an unreadable file): the keys are checked each on
 * its own, so one pass reports the independent mistakes of a file. */
int job_load(const char *path, int force, job **out, char *err, size_t errlen);

/* As job_load, from text in memory (len bytes); fname is the name used in messages. */
int job_load_text(const char *text, size_t len, const char *fname, int force, job **out, char *err,
                  size_t errlen);

void job_free(job *j);

/* 1 when the job has motors and names no motor_span, so that its points take the default
 * span, strand (docs/CAMPAIGNS.md, "The default motor span"); a job without motors keeps
 * segment. run refuses such a job on a campaign with segment points, validate says it. */
int job_span_defaulted(const job *j);

/* The parameters of a stored realization: those of the point with this hash in the first of
 * the n_yaml job texts (a campaign's submissions, the latest first) whose expansion holds it,
 * with its seed, into *p. 1 if found; 0 if none holds it (a text this build no longer reads
 * holds none; a text naming no motor_span is read with the default span and with segment, the
 * default its older points were made with). `motornet draw --db` and the library (api.c)
 * rebuild stored realizations so. */
int job_point_find(const char *const *yaml, int n_yaml, const char *hash, uint64_t seed,
                   realize_params *p);

/* Total realizations of the grid (at most, for an adaptive rule). */
static inline long long job_total(const job *j)
{
    return (long long)j->n_points * j->realizations;
}

/* Realizations of the grid at submission (at least, for an adaptive rule). */
static inline long long job_total_min(const job *j)
{
    return (long long)j->n_points * j->rule.min;
}

#endif
