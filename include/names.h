/* names.h - the names of the model's choices, one table each, for every text form (job files,
 * options, JSON, the store, canonical texts): motor models, motor spans, the relaxer's fallback
 * and measurements. (The relaxers' and their stop reasons' names are relax.c's tables:
 * relax_method_names, relax_status_name; a realization's extra stop reasons are realize.h's.)
 * Further choices get their table here. No I/O. */
#ifndef MOTORNET_NAMES_H
#define MOTORNET_NAMES_H

#include "net.h"

/* "dipole", "restlength": indexed by motor_model, NULL-terminated. */
extern const char *const motor_names[];

/* The name of m. */
const char *motor_name(motor_model m);

/* The motor model named s into *m: 0, or -1 if s names none. */
int motor_find(const char *s, motor_model *m);

/* "segment", "strand": indexed by motor_span, NULL-terminated. */
extern const char *const span_names[];

/* The name of span s. */
const char *span_name(motor_span s);

/* The span named s into *span: 0, or -1 if s names none. */
int span_find(const char *s, motor_span *span);

/* "none", "newton": the relaxer a relaxation stopped on its budget goes on with
 * (realize_params.fallback, 0 or 1), indexed by that value, NULL-terminated. */
extern const char *const fallback_names[];

/* The fallback named s into *fallback (0 or 1): 0, or -1 if s names none. */
int fallback_find(const char *s, int *fallback);

/* The measurements a job or an option names: "linear", "ramp", "nonaffine" (the single
 * MEASURE_* flags, in bit order), then "sigma_c" (ramp and linear: sigma_c needs G0), NULL. */
extern const char *const measure_names[];
/* The MEASURE_* flags of measure_names[i]. */
extern const unsigned measure_flags[];
/* How many of measure_names are single flags (the first ones). */
#define MEASURE_N_SINGLE 3

#endif
