/* net.h - the diluted phantom triangular network (MODEL.md): generation, pruning, motors.
 * A network is plain data (nodes, bonds, bending triples, motors); the energy works on any
 * such struct, so tests may also build tiny networks by hand with net_alloc. No I/O here. */
#ifndef MOTORNET_NET_H
#define MOTORNET_NET_H

#include <stddef.h>
#include <stdint.h>

typedef enum { MOTOR_DIPOLE = 0, MOTOR_RESTLENGTH = 1 } motor_model;

/* Everything that defines one network realization. */
typedef struct {
    int W;             /* lattice side, even, >= 8 */
    double Q;          /* dilution probability, 0 <= Q < 1 */
    double kappa;      /* bending rigidity (mu l0^2) */
    double rho_m;      /* motors per unit area */
    double f0;         /* force per motor (mu), 0 <= f0 <= 1 */
    motor_model motor; /* dipole (default) or restlength */
    int n_sub;         /* bonds per lattice segment, >= 1 (paper: 2) */
    double motor_eps;  /* regularization of |r_ij| for dipole motors (1e-4) */
    uint64_t seed;     /* seeds the realization's single RNG stream */
} net_params;

/* Fills p with the defaults of MODEL.md (W = 16, Q = 0.25, kappa = 1e-3, no motors,
 * dipole, n_sub = 2, eps = 1e-4, seed = 1). */
void net_params_default(net_params *p);

/* Checks p against the model's limits; on failure returns -1 and writes a message naming the
 * parameter into err. */
int net_params_check(const net_params *p, char *err, size_t errlen);

/* Estimated peak memory in bytes of one realization of p (network, relaxation, linear
 * response), before building it: 8 MiB + 1.1 KiB per expected node (W^2 crosslink vertices
 * plus 3 W^2 (1 - Q) (n_sub - 1) mid-nodes) + the sparse Cholesky factor's fill per lattice
 * vertex, 2.5 KiB at Q >= 0.25 rising to 15 KiB at Q = 0 (the full lattice), growing as
 * log2(W) / 6. Calibrated on the peak RSS of `motornet realize` (docs/RELIABILITY.md);
 * 10-30 % above the measurements. */
double net_memory_estimate(const net_params *p);

/* A network. Positions are interleaved (x0, y0, x1, y1, ...) in `pos0`, the built
 * (undeformed, unperturbed) state. Bond b joins node bond_a[b] -> bond_c[b] with integer image
 * shifts (bond_nx, bond_ny): d = r_c - r_a + nx (Lx, 0) + ny (gamma Ly, Ly). Bonds of one
 * filament are oriented the same way, so triple t bends bond tri_b1[t] into tri_b2[t]
 * (tri_b1's c node is tri_b2's a node). Motor m acts between crosslink nodes motor_i -> motor_j
 * over the bonds motor_bond0[m] .. motor_bond0[m] + n_sub - 1 (one lattice segment), with
 * summed image shifts (motor_nx, motor_ny). */
typedef struct {
    int W, n_sub;
    double Lx, Ly;
    double mu, kappa, s; /* stretch modulus (1), bending rigidity, bond length l0/n_sub */
    double f0, motor_eps;
    motor_model motor;

    int n_nodes;
    double *pos0;       /* 2 n_nodes */
    unsigned char *is_crosslink; /* n_nodes: 1 for crosslink vertex nodes */
    int *node_fil;      /* n_nodes: filament piece id (crosslinks: of one of their filaments) */

    int n_bonds;
    int *bond_a, *bond_c, *bond_nx, *bond_ny;
    double *bond_rest;  /* rest length (s; shorter on restlength motor segments) */
    int *bond_fil;      /* filament piece id of each bond */

    int n_tri;
    int *tri_b1, *tri_b2;

    int n_motors;       /* dipole motors carry an energy term; restlength ones only change rests */
    int *motor_i, *motor_j, *motor_nx, *motor_ny, *motor_bond0;

    int n_filaments;    /* filament pieces after pruning */

    /* Statistics of generation, for reports and tests. */
    int n_segments_built;  /* 3 W^2 */
    int n_segments_diluted; /* segments left after dilution, before pruning */
    int n_segments;        /* after pruning */
    int n_crosslinks;
    int n_motor_candidates; /* segments between two crosslinks */
    int phantom_count[3];  /* vertices whose phantom is direction 0, 1, 2 */
    int n_pieces_diluted;  /* filament pieces after dilution (before pruning) */
    double mean_length_diluted; /* mean piece length after dilution, in l0 (rings count W or 2W) */

    /* Seeded symmetry-breaking noise: 2 n_nodes unit Gaussians, drawn right after the network
     * (before the motors), so the same seed gives the same noise for every rho_M and f0. */
    double *noise;
} net;

/* Allocates an empty network with room for the given counts (all arrays zeroed);
 * returns NULL on allocation failure. Box and moduli are set by the caller. */
net *net_alloc(int n_nodes, int n_bonds, int n_tri, int n_motors);
void net_free(net *n);

/* Builds the realization of p: lattice, phantoms, dilution, mid-nodes, pruning to a fixpoint,
 * largest cluster, noise, motors. Returns NULL and a message in err on bad parameters,
 * too few motor candidates or allocation failure. */
net *net_build(const net_params *p, char *err, size_t errlen);

/* Maxwell count: degrees of freedom (2 n_nodes - 2 translations) minus constraints
 * (bonds, plus bending triples if with_bending). Positive: more freedom than constraints,
 * so the network is floppy (at kappa = 0 when with_bending is 0). */
int net_maxwell_count(const net *n, int with_bending);

/* Area Lx * Ly. */
static inline double net_area(const net *n) { return n->Lx * n->Ly; }

/* Writes into pos the built state moved affinely to gamma (x -> x + gamma y) plus
 * amp * noise. */
void net_initial_state(const net *n, double gamma, double amp, double *pos);

/* Fraction of motor segments whose end-to-end distance |r_ij| < 0.3 l0 at pos (0 without
 * motors). */
double net_folded_fraction(const net *n, const double *pos, double gamma);

#endif
