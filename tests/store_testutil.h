/* store_testutil.h - what the store's test files share: a scratch directory per run (define
 * STORE_TEST_DIR, the mkdtemp template, before including), the first column of a query's
 * first row, and job_checks.h's load() of a job from YAML text. */
#ifndef MOTORNET_STORE_TESTUTIL_H
#define MOTORNET_STORE_TESTUTIL_H

#include "job_checks.h"

#include <string.h>
#include <unistd.h>

#include "store.h"

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "%s", STORE_TEST_DIR);
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static long long q1(store *s, const char *sql)
{
    sqlite3_stmt *st;
    long long v = -1;
    assert_int_equal(sqlite3_prepare_v2(store_db(s), sql, -1, &st, NULL), SQLITE_OK);
    if (sqlite3_step(st) == SQLITE_ROW)
        v = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return v;
}

#endif
