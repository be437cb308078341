/* cli_realize.c - `motornet realize`: one realization from the command line, one JSON object
 * on stdout. The options, the run and the JSON are realize_cmd.h's (which the library shares);
 * this command adds --export-lammps and --help. */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "export.h"
#include "realize_cmd.h"
#include "relax.h"

int cmd_realize(int argc, char **argv)
{
    realize_cmd c;
    realize_cmd_init(&c);
    int help = 0;
    const char *export_path = NULL;
    opt opts[REALIZE_OPTS_MAX];
    int n_opts = realize_cmd_table(&c, opts);
    const opt own[] = {
        {"--export-lammps", OPT_TEXT, &export_path, "write FILE, FILE.in (and FILE.table)", NULL,
         NULL},
        {"--help", OPT_FLAG, &help, "this text", NULL, NULL},
    };
    for (size_t k = 0; k < sizeof own / sizeof own[0]; k++)
        opts[n_opts++] = own[k];
    if (opts_parse("realize", opts, n_opts, argc, argv) != 0)
        return 2;
    if (help) {
        printf("usage: motornet realize [OPTIONS]\n"
               "Builds one network realization, relaxes it and prints one JSON object.\n\n");
        opts_help(stdout, opts, n_opts);
        printf("\nrelaxers: %s\n", relax_method_names());
        return 0;
    }
    char err[512];
    realize_result r;
    char *json;
    int rc = realize_cmd_run(&c, &r, &json, err, sizeof err);
    if (rc) {
        cli_error("realize", "%s", err);
        return rc;
    }
    if (export_path) {
        net *n = net_build(&c.o.p.net, err, sizeof err);
        if (!n || export_lammps(n, r.pos, c.o.p.gamma, export_path, err, sizeof err) != 0) {
            cli_error("realize", "--export-lammps: %s", err);
            rc = 1;
        }
        net_free(n);
    }
    fputs(json, stdout);
    free(json);
    realize_result_free(&r);
    return rc;
}
