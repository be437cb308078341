/* cli_drop.c - `motornet drop [--db FILE] CAMPAIGN`: deletes a campaign and everything stored
 * for it. Takes the runner lock, so it is refused while a run (or a merge) writes the store. */
#include <stdio.h>
#include <unistd.h>

#include "cli.h"
#include "cli_opts.h"
#include "store.h"

static const char DROP_USAGE[] = "motornet drop [--db FILE] CAMPAIGN";

int cmd_drop(int argc, char **argv)
{
    const char *db = CLI_DEFAULT_DB;
    const opt o[] = {
        {"--db", OPT_TEXT, &db, "the SQLite store", "FILE", CLI_DEFAULT_DB},
    };
    const char *pos[1] = {NULL};
    int n_pos, rc = opts_parse_args("drop", o, 1, argc, argv, pos, 1, &n_pos);
    if (rc == 1) {
        opts_print_help(stdout, DROP_USAGE,
                        "Deletes the campaign CAMPAIGN: its points, realizations, results, "
                        "curves and\nsubmitted job files. Refused while a runner holds the "
                        "store.",
                        o, 1);
        return 0;
    }
    if (rc || n_pos != 1) {
        if (rc == 0)
            fprintf(stderr, "usage: %s\n", DROP_USAGE);
        return 2;
    }
    store *s;
    if ((rc = cli_store_open("drop", db, STORE_READWRITE, &s)))
        return rc;
    char err[1024];
    store_dropped d;
    if ((rc = store_lock(s, err, sizeof err)) ||
        (rc = store_drop_campaign(s, pos[0], &d, err, sizeof err))) {
        cli_error("drop", "%s%s", err, rc == STORE_LOCKED ? " (nothing dropped)" : "");
        store_close(s);
        return 1;
    }
    store_close(s);
    if (!d.found) {
        cli_error("drop", "%s: no campaign named '%s'", db, pos[0]);
        return 1;
    }
    printf("dropped campaign '%s' from %s: %lld points, %lld realizations, %lld results, %lld "
           "curve rows\n",
           pos[0], db, d.points, d.realizations, d.results, d.curves);
    return 0;
}
