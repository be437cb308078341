/* realize_cmd.h - one realization as `motornet realize` runs it, shared by the command
 * (cli_realize.c) and the library's entry points (api.c, motornet_api.h), so that both give the
 * same bytes: its options (realize_opts.h's rows plus --field, --json and --max-memory), the
 * checks, the run and the JSON object the command prints. */
#ifndef MOTORNET_REALIZE_CMD_H
#define MOTORNET_REALIZE_CMD_H

#include <stddef.h>

#include "realize_opts.h"

/* The values of realize's options. */
typedef struct {
    realize_opts o;
    int field;            /* --field: the non-affine field in the JSON */
    int json;             /* --json: accepted, changes nothing */
    double max_memory_gb; /* --max-memory: GB per realization, 0: half of the machine's */
} realize_cmd;

/* The defaults of every option. */
void realize_cmd_init(realize_cmd *c);

/* Writes the shared rows and --field, --json, --max-memory into tab (room for
 * REALIZE_OPTS_MAX), pointing into c; returns how many. The command appends its own. */
int realize_cmd_table(realize_cmd *c, opt *tab);

/* Finishes the parsed options into c->o.p, checks them and the memory estimate, runs the
 * realization into *r and writes its JSON into *json (free both: realize_result_free, free).
 * Returns 0; 2 with one line in err on bad options (nothing run); 1 with the message in err
 * when the realization fails (nothing to free). */
int realize_cmd_run(realize_cmd *c, realize_result *r, char **json, char *err, size_t errlen);

/* The JSON object `motornet realize` prints for p and r (the non-affine field with field): a
 * malloc'd text ending in a newline, or NULL when out of memory. */
char *realize_cmd_json(const realize_params *p, const realize_result *r, int field);

/* A stored realization (job_point_find's parameters) as `draw --db` and the library rebuild
 * it: measured as its point was, but without the ramp (G, G0 and Gamma do not depend on it),
 * and with the non-affinity too when field. */
void realize_cmd_stored(realize_params *p, int field);

#endif
