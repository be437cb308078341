/* cli_summary.c - `motornet summary [--db FILE] [CAMPAIGN] [--csv]`: the closing table of run
 * for what the store holds, without running anything. Reads only; safe while a run writes. */
#include <stdio.h>
#include <unistd.h>

#include "cli.h"
#include "cli_opts.h"
#include "store.h"
#include "summary_table.h"

static const char SUMMARY_USAGE[] = "motornet summary [--db FILE] [--csv] [CAMPAIGN]";

int cmd_summary(int argc, char **argv)
{
    const char *db = CLI_DEFAULT_DB;
    int csv = 0;
    const opt o[] = {
        {"--db", OPT_TEXT, &db, "the SQLite store", "FILE", CLI_DEFAULT_DB},
        {"--csv", OPT_FLAG, &csv, "CSV (full precision, empty where NULL) instead of a table", NULL,
         "off"},
    };
    const int n_o = 2;
    const char *pos[1] = {NULL};
    int n_pos, rc = opts_parse_args("summary", o, n_o, argc, argv, pos, 1, &n_pos);
    if (rc == 1) {
        opts_print_help(stdout, SUMMARY_USAGE,
                        "Per point of every campaign (or only CAMPAIGN), ordered by the "
                        "parameters: its\npoint_id (for draw --point), parameters with "
                        "motor_span, n done, n_unstable (G < 0,\nleft out of the means), mean G "
                        "and G/G0 with standard errors ('-' where there\nis none). The "
                        "point_summary view, as run prints it at its end. Reads only.",
                        o, n_o);
        return 0;
    }
    if (rc)
        return 2;
    store *s;
    if ((rc = cli_store_open("summary", db, STORE_READ_CURRENT, &s)))
        return rc;
    char err[1024];
    store_rows *q;
    if (store_summary(s, pos[0], &q, err, sizeof err)) {
        cli_error("summary", "%s: %s", db, err);
        store_close(s);
        return 1;
    }
    int n = summary_table_print(stdout, q, TABLE_CAMPAIGN | (csv ? TABLE_CSV : 0), 0,
                                "motornet summary");
    store_rows_close(q);
    store_close(s);
    if (n == 0 && pos[0]) {
        cli_error("summary", "%s: no campaign named '%s'", db, pos[0]);
        return 1;
    }
    return n < 0 ? 1 : 0;
}
