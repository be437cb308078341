/* realize.h - one realization from parameters to measurements: build the network, relax it,
 * measure. The pipeline the CLI's `realize` and the campaign runner both call. No I/O. */
#ifndef MOTORNET_REALIZE_H
#define MOTORNET_REALIZE_H

#include <math.h>

#include "energy.h"
#include "net.h"
#include "relax.h"

enum {
    MEASURE_LINEAR = 1u << 0,    /* G by linear response, G_fd, G0, G_aff */
    MEASURE_RAMP = 1u << 1,      /* strain ramp: curve and sigma_c */
    MEASURE_NONAFFINE = 1u << 2, /* Gamma and the non-affine field */
};

typedef struct {
    net_params net;
    double gamma;       /* strain of the relaxed state (realize --gamma), 0 for campaigns */
    double perturb;     /* symmetry-breaking amplitude (1e-3 l0) */
    int relax;          /* 0: evaluate the perturbed affine state only (--no-relax) */
    char method[16];    /* relaxer name (relax.h: "newton", "cg", ...) */
    int fallback;       /* 1 (default): a relaxation by another method than newton that stops
                           on its budget (max_iter, no_progress) goes on with newton from the
                           state it reached; 0: none (relax.fallback: none) */
    double ftol;        /* max force tolerance (mu) */
    double g_rtol;      /* the stopping rule on G (realize_run): the main relaxation of a
                           network with motors (f0 > 0) stops at the first rung of the ladder
                           (REALIZE_G_LADDER_TOP) where G agrees with the previous rung's
                           within g_rtol relative; 0: off (relax to ftol) */
    int max_iter;       /* per relaxation */
    double max_seconds; /* per realization, 0: none */
    unsigned measure;   /* MEASURE_* flags */
    double ramp_min, ramp_max;
    int ramp_steps, ramp_log;
    double sigma_c_factor; /* c in K = c G0 (2) */
    double fd_dgamma;      /* strain step of G_fd (1e-4) */
} realize_params;

void realize_params_default(realize_params *p);

/* The limits every caller shares (job files, realize, draw). */
#define REALIZE_MAX_PERTURB 0.1  /* l0: a symmetry breaking, not a disorder */
#define REALIZE_RAMP_MIN_STEPS 2 /* a ramp has a start and an end */
#define REALIZE_RAMP_MAX_STEPS 100000
/* A relaxation that stalls (no_progress) within this factor of ftol stopped at the rounding
 * floor and its state is a result (converged = 0); beyond it the state is no equilibrium
 * (a W = 32 network with f0 = 1 stalled at max force 9.3e3: docs/RELIABILITY.md). */
#define REALIZE_STALL_FACTOR 1e3
/* The ladder of the stopping rule on G: tolerances from REALIZE_G_LADDER_TOP down by factors
 * of 10 to ftol, each one the linear response resolves (measure_linear_check: ftol <= kappa /
 * 100). */
#define REALIZE_G_LADDER_TOP 1e-6
/* The stopping rule's g_rtol of realize_params_default and the fast preset (the accurate one
 * relaxes to ftol). By docs/PERFORMANCE.md, "Active relaxation", it changes G by at most
 * 6.4e-5 relative where it stops early on the benchmark ensemble (1.6e-4 where a network
 * reaches another minimum; the sampling error of a point is ~10 %) and takes
 * 0.91x its total CPU (W = 32: 1.08x, W = 64: 0.84x), so it is the default. */
#define REALIZE_DEFAULT_G_RTOL 1e-4
/* The relaxer of realize_params_default and the presets: the method with the lowest total
 * CPU over docs/PERFORMANCE.md's benchmark ensemble with no more failures and the same
 * physics. The method is a budget, not part of a point's identity (canon.c), so stores made
 * under another default keep their points. */
#define REALIZE_DEFAULT_METHOD "trust"

/* The one check of p (realize_check.c): net_params_check, then the relaxer (a known method,
 * fallback 0 or 1, ftol > 0, 0 <= g_rtol < 1, max_iter >= 0, max_seconds >= 0), 0 <= perturb <=
 * REALIZE_MAX_PERTURB, a finite gamma, fd_dgamma >= 0 and, with MEASURE_RAMP,
 * REALIZE_RAMP_MIN_STEPS <= steps <= REALIZE_RAMP_MAX_STEPS, 0 <= min < max (min > 0 with log
 * spacing) and sigma_c_factor > 1. Returns 0, or -1 with one line naming the parameter in err. */
int realize_params_check(const realize_params *p, char *err, size_t errlen);

/* Applies a named speed/accuracy preset (docs/ACCURACY.md) on top of p: "fast" (trust,
 * ftol 1e-8, the stopping rule on G, no G_fd) or "accurate" (newton, ftol 1e-10 without the
 * rule, G_fd at dgamma 1e-4), both with the method's own iteration cap. Returns 0, or -1 for
 * an unknown name. */
int realize_params_preset(realize_params *p, const char *name);

/* The bending share of the elastic energy, e_bend / (e_stretch + e_bend); NAN when there is
 * no elastic energy. The one definition, for the results and the curves alike: not over
 * e_total, which holds the motors' potential (negative where they do work), so that with
 * motors e_bend / e_total is no fraction at all (it can exceed 1 or change sign). Without
 * motors the two agree to the bit (e_total = e_stretch + e_bend + 0). */
static inline double realize_bend_fraction(const energy_parts *e)
{
    double elastic = e->stretch + e->bend;
    return elastic > 0 ? e->bend / elastic : NAN;
}

typedef struct {
    double gamma, sigma, K, energy, bend_fraction;
} curve_point;

typedef struct {
    /* network */
    int n_nodes, n_bonds, n_bend, n_crosslinks, n_motors, n_filaments, maxwell;
    double area;
    /* final state (at gamma, after relaxation) */
    energy_parts e;
    double folded_fraction;     /* motors with r_ij < NET_FOLD_RATIO m l0 */
    double motor_length_mean;   /* mean span m of the motors in l0 (NAN without motors) */
    double folded_by_length[NET_LENGTH_GROUPS]; /* folded fraction per length group (NAN: none) */
    int motors_by_length[NET_LENGTH_GROUPS];    /* how many motors in each length group */
    int n_strands;              /* strands between two crosslinks (motor candidates of `strand`) */
    /* relaxation (summed over every relaxation of the realization) */
    int iterations, evaluations, converged;
    double max_force, wall_s;
    int stop;             /* why it stopped: a relax_status (RELAX_CONVERGED, or the first
                             failure) or REALIZE_SADDLE, REALIZE_NOT_RELAXED */
    char stop_reason[24]; /* realize_stop_name(stop) */
    int saddle_escapes;   /* relaxed states that were saddles, left by a new perturbation */
    int relax_fallback;   /* relaxations that fell back to newton (realize_params.fallback) */
    char stop_rule[8];    /* what ended the main relaxation: "ftol" (max force <= ftol), "G"
                             (the stopping rule on G, g_rtol), "" (not relaxed) */
    double stop_ftol;     /* the tolerance it reached: ftol, or the ladder's rung (NAN: none) */
    /* measurements, NAN where not measured */
    double G, G_fd, G0, G_aff, Gamma, sigma_c;
    double Gamma0; /* Gamma of the motor-free twin (G0's network) */
    int n_curve;
    curve_point *curve;
    /* the final state at gamma (2 n_nodes), e.g. to export or draw it */
    double *pos;
    /* non-affine field per crosslink (x, y, dx, dy), n_na entries, with MEASURE_NONAFFINE */
    int n_na;
    double *na_field;
} realize_result;

/* The stop reasons of a realization beyond relax_status's (relax.h). */
enum {
    REALIZE_SADDLE = 64, /* every relaxation ended on a saddle: no minimum found */
    REALIZE_NOT_RELAXED  /* --no-relax: the perturbed affine state as it is */
};

/* The stable name of a stop reason: relax_status_name, "saddle" or "not_relaxed". */
const char *realize_stop_name(int stop);

/* 1 if r stopped on a stall (no_progress) above REALIZE_STALL_FACTOR p->ftol: no equilibrium,
 * so realize_run measures nothing on it and a campaign stores it as a failure. */
int realize_stalled(const realize_params *p, const realize_result *r);

/* What a finished realization_run leaves (realize_outcome): a result (converged, or a saddle
 * or a stall at the rounding floor, with converged = 0), or no equilibrium at all: a failure
 * another attempt may pass (relax.max_seconds used up, a broken run: not finite, out of
 * memory, bad input), or one that repeats at every attempt with the same relaxer settings
 * (the iteration cap, a stall above the rounding floor: the relaxers give the same bytes each
 * time), which a larger budget or another method may pass. */
enum { REALIZE_RESULT = 0, REALIZE_FAILED_RETRY, REALIZE_FAILED_REPEATS };
int realize_outcome(const realize_params *p, const realize_result *r);

/* Runs the realization. 0 on success (also when a relaxation did not converge: see
 * r->converged and r->stop_reason); -1 with a message in err on bad parameters or allocation
 * failure. */
int realize_run(const realize_params *p, realize_result *r, char *err, size_t errlen);

/* realize_run from the state start (2 start_nodes positions at p->gamma, e.g. the relaxed
 * state of the same network at a smaller f0: the continuation protocol) instead of the
 * perturbed affine state; start NULL is realize_run. -1 with a message in err where
 * start_nodes is not the network's node count. The motor-free twin (G0) starts as in
 * realize_run. */
int realize_run_from(const realize_params *p, const double *start, int start_nodes,
                     realize_result *r, char *err, size_t errlen);
void realize_result_free(realize_result *r);

#endif
