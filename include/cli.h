/* cli.h - the subcommands of the motornet program. Each takes the arguments after its name
 * (argv[0] is the subcommand) and returns the process exit status: 0 success, 1 run-time
 * failure, 2 bad input (usage, parameters, job file). */
#ifndef MOTORNET_CLI_H
#define MOTORNET_CLI_H

int cmd_realize(int argc, char **argv);

#endif
