/* realize_opts.h - the command-line options of one realization, shared by the subcommands that
 * build and relax one network (`motornet realize`, `motornet draw`): rows of cli_opts.h's
 * table, to which each subcommand appends its own. */
#ifndef MOTORNET_REALIZE_OPTS_H
#define MOTORNET_REALIZE_OPTS_H

#include "cli_opts.h"
#include "realize.h"

/* The values the shared options write into; realize_opts_finish turns the texts into p. */
typedef struct {
    realize_params p;
    int no_relax;
    char default_method[sizeof((realize_params *)0)->method];
    const char *motor, *motor_span, *measure, *method, *ramp, *fallback;
} realize_opts;

/* The most rows a subcommand's table has (shared ones plus its own). */
#define REALIZE_OPTS_MAX 40

/* Sets the defaults (realize_params_default, dipole, the default relaxer). */
void realize_opts_init(realize_opts *o);

/* Writes the shared rows (--W ... --fd-dgamma) into tab, pointing into o; returns how many. */
int realize_opts_table(realize_opts *o, opt *tab);

/* Finishes o->p from the texts (motor, measure, ramp, method, fallback, relax) and checks every
 * value (realize_params_check). default_measure is used when --measure was not given and the
 * state is relaxed. Returns 0, or -1 with one line in err. */
int realize_opts_resolve(realize_opts *o, const char *default_measure, char *err, size_t errlen);

/* realize_opts_resolve for a subcommand: 0, or 2 after printing "motornet CMD: ..." on
 * stderr. */
int realize_opts_finish(realize_opts *o, const char *cmd, const char *default_measure);

#endif
