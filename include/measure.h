/* measure.h - what the paper measures, each a function of a (relaxed) state: exact linear
 * response, non-affinity, and the affine reference of MODEL.md. No I/O. */
#ifndef MOTORNET_MEASURE_H
#define MOTORNET_MEASURE_H

#include "energy.h"
#include "net.h"

/* The null threshold (measure_null_threshold): an eigenvalue of H below it belongs to a zero
 * mode. Mechanisms (free hinges, floppy pieces) are zero modes of the structure, which the
 * residual forces of a relaxed state stiffen a little; the softest physical modes of a
 * network with bending are bending modes, which soften like kappa. So the threshold scales
 * with kappa: MEASURE_NULL_TAU (kappa / mu) max diag H (1e-11 max diag H at kappa = 1e-3), but
 * never below MEASURE_NULL_FLOOR max diag H (the rounding floor of the factorization, where
 * the mechanisms of a relaxed state lie). Without bending (kappa = 0) the physical modes are
 * stretching ones, above 1e-4 max diag H, and the floppy modes lie below 1e-10: the threshold
 * is MEASURE_NULL_TOL0 max diag H. docs/ACCURACY.md, "The null threshold". */
#define MEASURE_NULL_TAU 1e-8
#define MEASURE_NULL_TOL0 1e-7
#define MEASURE_NULL_FLOOR 1e-14
#define MEASURE_REFINE_TOL 1e-13 /* refinement of the response: last step / |u| */
#define MEASURE_REFINE_MAX 50

typedef struct {
    double K;          /* (1/A)(E_gg - E_ug . H^+ E_ug) */
    double threshold;  /* the null threshold t (absolute, mu/l0^2) */
    double shift;      /* diagonal shift of the factor that preconditions (t, or more at a saddle) */
    int refinements;   /* iterative refinement steps with the shifted factor */
    double residual;   /* final relative residual of H v = -E_ug */
    int null_modes;    /* eigenvalues of H below t beyond the two translations (inertia) */
    int coupled_modes; /* of those, the directions the shear reaches, projected out of v */
    long solves;       /* solves with the factor (the work, beyond the factorizations) */
} measure_linear_info;

/* The range the linear response resolves (docs/ACCURACY.md, "The smallest kappa"): with
 * bending, kappa >= MEASURE_KAPPA_MIN max(1, (W / 64)^2) (the softest bending modes soften like
 * kappa and with W, and must stay above MEASURE_NULL_FLOOR) and ftol <= MEASURE_FTOL_PER_KAPPA
 * kappa (residual forces below the bending forces); without (kappa = 0, a floppy network,
 * G = 0) ftol <= MEASURE_FTOL_FLOPPY. */
#define MEASURE_KAPPA_MIN 1e-8
#define MEASURE_FTOL_PER_KAPPA 1e-2
#define MEASURE_FTOL_FLOPPY 1e-11

/* Whether the linear response resolves kappa at size W and force tolerance ftol (the rule
 * above, the one place it is written: realize_params_check asks it). Returns 0, or -1 with a
 * message that names the setting that resolves it. */
int measure_linear_check(double kappa, int W, double ftol, char *err, size_t errlen);

/* The null threshold t of network n whose Hessian has largest diagonal dmax. */
double measure_null_threshold(const net *n, double dmax);

/* Exact linear response at (pos, gamma): the differential modulus K, and (if du_dgamma is
 * not NULL, 2 n_nodes entries) the node velocities v = -H^+ E_ug, the minimum-norm solution:
 * orthogonal to the translations (mean over all nodes zero) and to the zero modes of H
 * (eigenvalues below the null threshold; those the shear reaches are found, nullspace.h, and
 * projected out; the others are orthogonal to v already), K from that v. The work beyond the
 * factorizations is a few dozen solves, whatever the number of zero modes. Returns 0, or -1
 * with a message. */
int measure_linear(const net *n, const double *pos, double gamma, measure_linear_info *info,
                   double *du_dgamma, char *err, size_t errlen);

/* Whether (pos, gamma) is a minimum up to zero modes: H with one crosslink held fixed (which
 * removes the two translations without changing the signs of the other eigenvalues) plus
 * tol I is positive definite, i.e. no eigenvalue lies below about -tol (absolute, mu/l0^2;
 * floppy zero modes pass). A straight compressed segment beyond its buckling load, where
 * every gradient method stops, fails this. Returns 1 (minimum), 0 (saddle), -1 on
 * allocation failure. */
int measure_is_minimum(const net *n, const double *pos, double gamma, double tol);

/* Where measure_is_minimum finds a saddle: a direction of its negative curvature into v
 * (2 n_nodes, unit norm, 0 on the held crosslink), the lowest mode by inverse iteration from
 * the seeded noise (deterministic). Returns 1 if v's curvature v.H v lies below -tol, 0 if it
 * does not (no such eigenvalue, or none found), -1 on allocation or factorization failure. */
int measure_negative_mode(const net *n, const double *pos, double gamma, double tol, double *v);

/* Non-affinity Gamma = <|v_i - y_i x|^2> over crosslinks, with the mean non-affine
 * displacement removed (MODEL.md), from v = du/dgamma. If field is not NULL it receives
 * (x, y, dx, dy) per crosslink (4 n_crosslinks entries), dx, dy the non-affine part per unit
 * strain. Returns Gamma (NAN without crosslinks). */
double measure_nonaffinity(const net *n, const double *pos, const double *du_dgamma, double *field);

/* The affine reference at strain gamma for dilution Q (mu = l0 = 1): energy per area, its
 * first derivative sigma_aff and second derivative K_aff. G_aff = K_aff(0). */
void measure_affine(double Q, double gamma, double *e_per_area, double *sigma, double *K);

/* sigma_c: the first stress along a ramp at which K reaches c * G0, interpolated in log-log
 * between the two bracketing steps (log K vs log sigma); NAN if never reached or if the
 * bracketing stresses are not positive. */
double measure_sigma_c(int n, const double *sigma, const double *K, double c, double G0);

#endif
