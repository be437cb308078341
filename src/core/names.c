/* names.c - the names of the model's choices (names.h). */
#include <string.h>

#include "names.h"
#include "realize.h"

const char *const motor_names[] = {"dipole", "restlength", NULL};

const char *motor_name(motor_model m)
{
    return m == MOTOR_RESTLENGTH ? "restlength" : "dipole";
}

int motor_find(const char *s, motor_model *m)
{
    for (int i = 0; motor_names[i]; i++)
        if (!strcmp(s, motor_names[i])) {
            *m = (motor_model)i;
            return 0;
        }
    return -1;
}

const char *const span_names[] = {"segment", "strand", NULL};

const char *span_name(motor_span s)
{
    return s == MOTOR_SPAN_STRAND ? "strand" : "segment";
}

int span_find(const char *s, motor_span *span)
{
    for (int i = 0; span_names[i]; i++)
        if (!strcmp(s, span_names[i])) {
            *span = (motor_span)i;
            return 0;
        }
    return -1;
}

const char *const fallback_names[] = {"none", "newton", NULL};

int fallback_find(const char *s, int *fallback)
{
    for (int i = 0; fallback_names[i]; i++)
        if (!strcmp(s, fallback_names[i])) {
            *fallback = i;
            return 0;
        }
    return -1;
}

const char *const measure_names[] = {"linear", "ramp", "nonaffine", "sigma_c", NULL};
const unsigned measure_flags[] = {MEASURE_LINEAR, MEASURE_RAMP, MEASURE_NONAFFINE,
                                  MEASURE_RAMP | MEASURE_LINEAR};
