/* main.c - the motornet program: dispatches to the subcommands of cli.h. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "version.h"
#include "yaml_check.h"


static const struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} commands[] = {
    {"realize", cmd_realize, "build, relax and measure one network realization (JSON out)"},
    {"draw", cmd_draw, "draw one realization (SVG like the paper's Fig. 1, --field: Fig. 7; XYZ)"},
    {"run", cmd_run, "run a campaign (a YAML job grid) into the SQLite store; resumable"},
    {"validate", cmd_validate, "check a job file, print its grid size and estimated cost"},
    {"status", cmd_status, "progress of the campaigns in a store"},
    {"summary", cmd_summary, "the point table of a store: n, n_unstable, G, G/G0 (--csv)"},
    {"merge", cmd_merge, "merge shard databases (run --shard I/N) into one store"},
    {"report", cmd_report, "a store as static web pages: tables, plots, pictures, failures"},
    {"drop", cmd_drop, "delete a campaign and all its results from a store"},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: motornet COMMAND [OPTIONS]   (motornet COMMAND --help for its options;\n"
               "       motornet --version prints the version)\n\n"
               "commands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V") || !strcmp(argv[1], "version")) {
        printf("motornet %s\n", MOTORNET_VERSION);
        return 0;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    const char *names[sizeof commands / sizeof commands[0] + 1];
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        names[i] = commands[i].name;
    names[sizeof commands / sizeof commands[0]] = NULL;
    const char *dym = yc_did_you_mean(argv[1], names);
    if (dym) {
        fprintf(stderr, "motornet: unknown command '%s' (did you mean '%s'?)\n", argv[1], dym);
        return 2;
    }
    fprintf(stderr, "motornet: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
