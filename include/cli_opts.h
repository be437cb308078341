/* cli_opts.h - the one command-line option parser of every subcommand. An option is a table
 * row (name, kind, target, help, and for the help text its argument and default) so that
 * parsing, --help and the error messages come from one place. Every message is one line
 * "motornet CMD: ..." on stderr. */
#ifndef MOTORNET_CLI_OPTS_H
#define MOTORNET_CLI_OPTS_H

#include <stdio.h>

typedef enum {
    OPT_INT,    /* an integer (written as a number: "8", "8.0", "1e3"), |v| <= 1e9 */
    OPT_DOUBLE, /* a finite number */
    OPT_FLAG,   /* no value; sets the int target to 1 */
    OPT_TEXT,   /* the argument itself (const char *) */
    OPT_U64,    /* an unsigned 64-bit integer */
    OPT_COUNT   /* a positive integer 1 .. 100000 */
} opt_kind;

typedef struct {
    const char *name; /* "--db" */
    opt_kind kind;
    void *target;
    const char *help;
    const char *arg; /* the value's name in the help ("FILE"), NULL: none */
    const char *def; /* the default in the help; NULL: printed from the target (opts_help) or
                        none (opts_print_help) */
} opt;

/* Parses argv[1..argc-1] against tab: "--name value" or "--name=value". Arguments that are
 * not options go into pos (at most max_pos; pos NULL: every argument must be an option, and
 * --help must be a row of tab). Returns 0; 1 for --help or -h when that is not a row of tab;
 * 2 after printing the message for an unknown option, a missing, superfluous or invalid
 * value, or an unexpected argument. */
int opts_parse_args(const char *cmd, const opt *tab, int n, int argc, char **argv, const char **pos,
                    int max_pos, int *n_pos);

/* opts_parse_args with no positional arguments (realize, draw). Returns 0 or 2. */
int opts_parse(const char *cmd, const opt *tab, int n, int argc, char **argv);

/* opts_parse for a library caller (api.c): 0, or 2 with the message (without "motornet CMD: ")
 * in err and nothing printed. */
int opts_parse_err(const opt *tab, int n, int argc, char **argv, char *err, size_t errlen);

/* One line per row: name, help and default (from the target unless def is set). */
void opts_help(FILE *f, const opt *tab, int n);

/* "usage: USAGE", WHAT, then "options:" with one line per row (name ARG, help, "(default:
 * DEF)" when def is set) and --help. */
void opts_print_help(FILE *f, const char *usage, const char *what, const opt *tab, int n);

/* A finite double that fills the whole text into *out: 0, or -1. */
int opts_parse_double(const char *text, double *out);

#endif
