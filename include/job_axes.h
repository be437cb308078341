/* job_axes.h - the eight grid axes of a job file (W, Q, kappa, rho_M, f0, motor, n_sub,
 * motor_span):
 * read and checked from the document, defaulted when absent, grouped by zip, and the
 * dimensions of their product. Used by the job grammar (job.c). */
#ifndef MOTORNET_JOB_AXES_H
#define MOTORNET_JOB_AXES_H

#include "job.h"
#include "yaml_check.h"

enum { AX_W, AX_Q, AX_KAPPA, AX_RHO, AX_F0, AX_MOTOR, AX_NSUB, AX_SPAN, N_AX };

/* The axes' keys in the job file, indexed by AX_*, NULL-terminated. */
extern const char *const job_axis_keys[];

typedef struct {
    int n, cap;
    double *v;        /* the values in order (a motor as its motor_model, a span as motor_span) */
    yaml_node_t **at; /* the node each value came from (a range's node for generated values) */
    yaml_node_t *node, *keynode; /* NULL when the axis is defaulted */
    int group;                   /* zip group, -1 if none */
    int times;                   /* given in multiples of this axis (AX_*), -1 if not */
} axis;

/* Reads the N_AX axes of the job mapping root into ax: those given (each value checked),
 * base's values for the others, then the zip groups. Returns 0, or -1 with the message in c.
 * Free with job_axes_free whatever it returns. */
int job_axes_read(yaml_ctx *c, yaml_node_t *root, const realize_params *base, axis *ax);

/* The dimensions of the product: each free axis, and each zip group as one (its length into
 * dim_len, its first axis into dim_first, their number into *nd). Returns the number of
 * points (stops counting past JOB_HARD_MAX_REALIZATIONS). */
long long job_axes_dims(const axis *ax, int *dim_len, int *dim_first, int *nd);

/* The value of axis a at the point whose value indices are val into *out: the axis's own
 * value, or for an axis given in multiples of another (times) the multiple times the point's
 * value of that axis, range-checked there: -1 with the message at the multiple. */
int job_axes_value(yaml_ctx *c, const axis *ax, int a, const int *val, double *out);

void job_axes_free(axis *ax);

#endif
