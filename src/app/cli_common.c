/* cli_common.c - what the subcommands share about a store (cli.h): the exit status of a store
 * error, and opening an existing store. (cli_error, the message prefix, is in cli_opts.c, which
 * build/libmotornet.so links without the store.) */
#include <unistd.h>

#include "cli.h"

int cli_store_status(int rc)
{
    return rc == STORE_REFUSED ? 2 : 1;
}

int cli_store_open(const char *cmd, const char *db, int mode, store **out)
{
    *out = NULL;
    if (access(db, F_OK) != 0) {
        cli_error(cmd, "%s: no such database", db);
        return 1;
    }
    char err[1024];
    int rc = store_open(db, mode, out, err, sizeof err);
    if (rc) {
        cli_error(cmd, "%s", err);
        return cli_store_status(rc);
    }
    return 0;
}
