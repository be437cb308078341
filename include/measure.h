/* measure.h - what the paper measures, each a function of a (relaxed) state: exact linear
 * response, non-affinity, and the affine reference of MODEL.md. No I/O. */
#ifndef MOTORNET_MEASURE_H
#define MOTORNET_MEASURE_H

#include "energy.h"
#include "net.h"

typedef struct {
    double K;          /* (1/A)(E_gg - E_ug . H^+ E_ug) */
    double shift;      /* diagonal shift the factorization needed (0 at a proper minimum) */
    int cg_iterations; /* refinement iterations of the preconditioned CG */
    double residual;   /* final relative residual of H v = -E_ug */
    int null_modes;    /* zero modes beyond the two translations projected out of v */
} measure_linear_info;

/* Exact linear response at (pos, gamma): the differential modulus K, and (if du_dgamma is
 * not NULL, 2 n_nodes entries) the node velocities v = -H^+ E_ug, the minimum-norm solution:
 * orthogonal to the translations (mean over all nodes zero) and to the other numerical zero
 * modes of H (nullspace.h; |Rayleigh quotient| < 1e-11 max diag H), K from that v. Without
 * such modes v is the pinned solution minus its mean. Returns 0, or -1 with a message. */
int measure_linear(const net *n, const double *pos, double gamma, measure_linear_info *info,
                   double *du_dgamma, char *err, size_t errlen);

/* Whether (pos, gamma) is a minimum up to zero modes: H with one crosslink held fixed (which
 * removes the two translations without changing the signs of the other eigenvalues) plus
 * tol I is positive definite, i.e. no eigenvalue lies below about -tol (absolute, mu/l0^2;
 * floppy zero modes pass). A straight compressed segment beyond its buckling load, where
 * every gradient method stops, fails this. Returns 1 (minimum), 0 (saddle), -1 on
 * allocation failure. */
int measure_is_minimum(const net *n, const double *pos, double gamma, double tol);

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
