/* main.c - the motornet program: dispatches to the subcommands of cli.h. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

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
    {"merge", cmd_merge, "merge shard databases (run --shard I/N) into one store"},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: motornet COMMAND [OPTIONS]   (motornet COMMAND --help for its options)\n\n"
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
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    fprintf(stderr, "motornet: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
