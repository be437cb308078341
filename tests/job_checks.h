/* job_checks.h - what the tests of job files share (test_job.c, test_store.c, test_shard.c):
 * a job loaded from YAML text, or the test failed with the loader's message. Static inline,
 * as in testutil.h. */
#ifndef MOTORNET_JOB_CHECKS_H
#define MOTORNET_JOB_CHECKS_H

#include "testutil.h"

#include <string.h>

#include "job.h"

static inline job *load(const char *text)
{
    job *j = NULL;
    char err[512];
    if (job_load_text(text, strlen(text), "t.yaml", 0, &j, err, sizeof err)) {
        print_error("unexpected error: %s\n", err);
        fail();
    }
    return j;
}

#endif
