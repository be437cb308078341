/* cli.h - the subcommands of the motornet program. Each takes the arguments after its name
 * (argv[0] is the subcommand) and returns the process exit status: 0 success, 1 run-time
 * failure, 2 bad input (usage, parameters, job file), CLI_EXIT_FAILED (run: finished, but
 * realizations stay failed that this run would not try again). */
#ifndef MOTORNET_CLI_H
#define MOTORNET_CLI_H

#include "store.h"

/* The store of run and status when --db is not given. */
#define CLI_DEFAULT_DB "results.db"

/* "motornet CMD: MESSAGE" on stderr, one line (the newline added): the one place a
 * subcommand's messages get their prefix. */
__attribute__((format(printf, 2, 3))) void cli_error(const char *cmd, const char *fmt, ...);

/* The exit status of a failed store call rc: 2 when the store refused its input
 * (STORE_REFUSED: not a motornet database, a newer schema, another campaign's shard), else 1. */
int cli_store_status(int rc);

/* Opens the existing database db in mode (store_open's) for the commands that read a store
 * (status, summary, drop): 0 and *out, or the message printed with cli_error and the exit
 * status (1 when db does not exist). */
int cli_store_open(const char *cmd, const char *db, int mode, store **out);

/* run's exit status when it finished with realizations that stay failed (and nothing else
 * went wrong): told apart from a run-time error (1). */
#define CLI_EXIT_FAILED 3

/* "s" unless n is 1: "1 thread", "2 threads". */
static inline const char *cli_plural(long long n)
{
    return n == 1 ? "" : "s";
}
/* The exit status of a run stopped by SIGINT/SIGTERM after finishing the realizations in
 * progress: resume with the same command. 75 is EX_TEMPFAIL of sysexits.h ("try again
 * later"), apart from the 0-3 of an ended run, so a batch script can requeue on it
 * (tools/slurm/motornet-array.sbatch; docs/RELIABILITY.md). */
#define CLI_EXIT_INTERRUPTED 75

int cmd_realize(int argc, char **argv);  /* cli_realize.c: one realization, JSON out */
int cmd_draw(int argc, char **argv);     /* cli_draw.c: SVG/XYZ picture of one realization */
int cmd_run(int argc, char **argv);      /* cli_run.c: run a job grid into the store */
int cmd_validate(int argc, char **argv); /* cli_validate.c: check a job, print size and cost */
int cmd_status(int argc, char **argv);   /* cli_status.c: progress of the store's campaigns */
int cmd_merge(int argc, char **argv);    /* cli_merge.c: shard databases into one store */
int cmd_drop(int argc, char **argv);     /* cli_drop.c: delete a campaign from the store */
int cmd_summary(int argc, char **argv);  /* cli_summary.c: the point table of a store */
int cmd_report(int argc, char **argv);   /* cli_report.c: a store as static web pages */

#endif
