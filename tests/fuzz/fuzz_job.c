/* fuzz_job.c - libFuzzer target: the YAML job loader and the grid expansion (job_load_text,
 * the in-memory entry point of job_load), on arbitrary bytes. Every input must end in either
 * a job or one "FILE:LINE:COL: message" error, never a crash, a leak or a hang (libFuzzer's
 * -timeout). A loaded job is checked for the invariants the runner relies on.
 * Build and run: make fuzz (docs/RELIABILITY.md). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "job.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[1024];
    job *j = NULL;
    /* job_load refuses NUL bytes before parsing; here libyaml sees them too */
    int rc = job_load_text((const char *)data, size, "fuzz.yaml", size > 0 && data[0] == '#', &j,
                           err, sizeof err);
    if (rc != 0) {
        if (j || !err[0] || !memchr(err, 0, sizeof err))
            abort(); /* an error must leave no job and a message */
        return 0;
    }
    if (!j || j->n_points < 1 || j->realizations < 1 || job_total(j) > JOB_HARD_MAX_REALIZATIONS ||
        j->yaml_len != size || memcmp(j->yaml, data, size) != 0)
        abort();
    /* the first points and the last (re-checking all of a 100000-point grid would double
     * the time of an input that is legitimately slow: ~10 s under the sanitizers) */
    for (int i = 0; i < j->n_points; i = i < 63 ? i + 1 : i < j->n_points - 1 ? j->n_points - 1 : i + 1) {
        const job_point *pt = &j->points[i];
        char canon[512], hash[17];
        canon_point_text(&pt->p, canon, sizeof canon, hash);
        if (strcmp(canon, pt->canon) || strcmp(hash, pt->hash) || strlen(pt->hash) != 16)
            abort(); /* the canonical text is a pure function of the parameters */
        char perr[256];
        if (pt->p.net.W < 8 || pt->p.net.W > JOB_MAX_W || pt->p.net.n_sub < 1 ||
            pt->p.net.n_sub > JOB_MAX_N_SUB || realize_params_check(&pt->p, perr, sizeof perr))
            abort(); /* what the runner gets passes the one check of realize_run */
        (void)canon_seed(j->seed, pt->p.net.W, pt->p.net.Q, j->realizations - 1);
    }
    job_free(j);
    return 0;
}
