/* hard_cases.h - the hard cases of the default relaxer, shared by test_relax_trust.c (trust
 * alone, to ftol) and test_realize_default.c (realize's default: trust, the stopping rule on G,
 * the newton fallback): folding dipoles at W = 16 and 24 on both spans, restlength at f0 = 0.3,
 * kappa = 1e-7 and 10, Q = 0.5, a passive network, and the new user's W = 24 seed 14 at
 * kappa = 1e-2, f0 = 0.2, strand. Each is checked against newton's relaxation of the same
 * network: at its energy within 1e-8 relative or lower, or, where the case lands in another
 * minimum (g_tol > 0, measured), with G/G0 within g_tol of newton's. */
#ifndef MOTORNET_HARD_CASES_H
#define MOTORNET_HARD_CASES_H

#include "net.h"

typedef struct {
    const char *name;
    int W;
    double Q, kappa, rho_m, f0;
    motor_model motor;
    /* 0: the relaxation ends at newton's energy or lower; else it lands in another minimum
     * (measured) and its G/G0 is newton's within g_tol */
    double g_tol;
    motor_span span;
    unsigned seed;
} hard_case;

/* The tolerance of G/G0 where a case lands in another minimum: the combined standard error of
 * mean G/G0 between trust and newton over the ensemble of the same span and f0 (W = 32,
 * 8 seeds; docs/PERFORMANCE.md, "Physics check with the default": strand, f0 = 0.01). */
#define G_TOL_STRAND 0.90

static const hard_case HARD_CASES[] = {
    {"dipole W=16", 16, 0.25, 1e-3, 0.061, 0.01, MOTOR_DIPOLE, 0, MOTOR_SPAN_SEGMENT, 1},
    {"dipole W=24", 24, 0.25, 1e-3, 0.061, 0.01, MOTOR_DIPOLE, 0, MOTOR_SPAN_SEGMENT, 1},
    {"dipole W=16 f0=0.02", 16, 0.25, 1e-3, 0.061, 0.02, MOTOR_DIPOLE, 0, MOTOR_SPAN_SEGMENT, 1},
    {"restlength f0=0.3", 16, 0.25, 1e-3, 0.061, 0.3, MOTOR_RESTLENGTH, 0, MOTOR_SPAN_SEGMENT, 1},
    {"dipole kappa=1e-7", 16, 0.25, 1e-7, 0.061, 0.01, MOTOR_DIPOLE, 0, MOTOR_SPAN_SEGMENT, 1},
    {"dipole kappa=10", 16, 0.25, 10, 0.061, 0.01, MOTOR_DIPOLE, 0, MOTOR_SPAN_SEGMENT, 1},
    {"dipole Q=0.5", 24, 0.5, 1e-3, 0.03, 0.01, MOTOR_DIPOLE, 0, MOTOR_SPAN_SEGMENT, 1},
    {"passive", 16, 0.25, 1e-3, 0, 0, MOTOR_DIPOLE, 0, MOTOR_SPAN_SEGMENT, 1},
    {"strand dipole W=16", 16, 0.25, 1e-3, 0.061, 0.01, MOTOR_DIPOLE, G_TOL_STRAND,
     MOTOR_SPAN_STRAND, 1},
    {"strand dipole W=24", 24, 0.25, 1e-3, 0.061, 0.01, MOTOR_DIPOLE, G_TOL_STRAND,
     MOTOR_SPAN_STRAND, 1},
    /* the new user's case: a crosslink's closed V whose tip is a folded motor's end, where a
     * curved trial point lowers the max force far less than the model predicts (without
     * trust_force_gain: max_iter at 1.4e-7; docs/PERFORMANCE.md,
     * "Curved trial points at the tolerance") */
    {"new user seed 14", 24, 0.25, 1e-2, 0.061, 0.2, MOTOR_DIPOLE, 0, MOTOR_SPAN_STRAND, 14},
};

#define N_HARD_CASES (sizeof HARD_CASES / sizeof HARD_CASES[0])

#endif
