/* motor_check.h - whether a point's networks can hold its motors, known before relaxing
 * anything: rho_M asks for round(rho_M W^2 sqrt(3)/2) motors, and only the segments between two
 * crosslinks of a realization's network can carry one. validate checks every realization of a
 * job this way; run uses it to tell a parameter error (the same every attempt) from a failure
 * worth retrying. */
#ifndef MOTORNET_MOTOR_CHECK_H
#define MOTORNET_MOTOR_CHECK_H

#include <stddef.h>
#include <stdint.h>

#include "job.h"
#include "realize.h"

/* Builds the network of p with seed, without motors and without relaxing it, and counts its
 * motor candidates (*have) against the motors p asks for (*want). Returns 1 when they do not
 * fit, 0 when they do, -1 with the message in err when the network cannot be built. */
int motor_check(const realize_params *p, uint64_t seed, int *want, int *have, char *err,
                size_t errlen);

/* Checks every realization of every point of j, one network per (W, Q, n_sub, realization),
 * while the budget of 2e6 lattice vertices (about 4 CPU s) lasts (a note on stdout says when
 * it ran out), and prints one line "FILE:LINE:COL: ..." per point whose rho_M does not fit (at the
 * rho_M value) to stderr. Returns the number of such points, or -1 after printing a build error. */
int motor_check_job(const job *j);

/* Whether a failed realization of p with seed failed on its parameters, the same at every
 * attempt: its parameters are refused, or its motors do not fit. */
int motor_check_deterministic(const realize_params *p, uint64_t seed);

#endif
