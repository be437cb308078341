/* net.h - the diluted phantom triangular network (docs/MODEL.md): generation, pruning, motors.
 * A network is plain data (nodes, bonds, bending triples, motors); the energy works on any
 * such struct, so tests may also build tiny networks by hand with net_alloc. No I/O here. */
#ifndef MOTORNET_NET_H
#define MOTORNET_NET_H

#include <stddef.h>
#include <stdint.h>

typedef enum { MOTOR_DIPOLE = 0, MOTOR_RESTLENGTH = 1 } motor_model;

/* Which two crosslinks a motor joins (docs/MODEL.md "Motor span"): the two ends of one lattice
 * segment, both crosslinks (span l0), or the two ends of a strand, the run of one filament
 * between two consecutive crosslinks of it (m >= 1 segments). */
typedef enum { MOTOR_SPAN_SEGMENT = 0, MOTOR_SPAN_STRAND = 1 } motor_span;

/* Strands and motors are counted in groups by their length m in lattice segments: m = 1, 2, 3
 * and m >= 4, the last group taking every longer one (the store has a column per group). */
#define NET_LENGTH_GROUPS 4

/* The group of length m >= 1. */
static inline int net_length_group(int m)
{
    return m >= NET_LENGTH_GROUPS ? NET_LENGTH_GROUPS - 1 : (m >= 1 ? m - 1 : 0);
}

/* A motor of m segments is folded when its ends are closer than NET_FOLD_RATIO m l0
 * (docs/MODEL_CHOICES.md, "Folded"). */
#define NET_FOLD_RATIO 0.3

/* Everything that defines one network realization. */
typedef struct {
    int W;             /* lattice side, even, >= 8 */
    double Q;          /* dilution probability, 0 <= Q < 1 */
    double kappa;      /* bending rigidity (mu l0^2) */
    double rho_m;      /* motors per unit area */
    double f0;         /* force per motor (mu), 0 <= f0 <= 1 */
    motor_model motor; /* dipole (default) or restlength */
    motor_span span;   /* strand (default) or segment */
    int n_sub;         /* bonds per lattice segment, >= 1 (paper: 2) */
    double motor_eps;  /* regularization of |r_ij| for dipole motors (1e-4) */
    uint64_t seed;     /* seeds the realization's single RNG stream */
} net_params;

/* Fills p with the defaults of docs/MODEL.md (W = 16, Q = 0.25, kappa = 1e-3, no motors,
 * dipole, strand span, n_sub = 2, eps = 1e-4, seed = 1). */
void net_params_default(net_params *p);

/* Checks p against the model's limits; on failure returns -1 and writes a message naming the
 * parameter into err. */
int net_params_check(const net_params *p, char *err, size_t errlen);

/* Estimated peak memory in bytes of one realization of p (network, relaxation, linear
 * response), before building it: 8 MiB + 1.1 KiB per expected node (W^2 crosslink vertices
 * plus 3 W^2 (1 - Q) (n_sub - 1) mid-nodes) + the sparse Cholesky factor's fill per lattice
 * vertex, 2.5 KiB at Q >= 0.25 rising to 15 KiB at Q = 0 (the full lattice), growing as
 * log2(W) / 6, + 36 bytes per expected bond for the strand table. Calibrated on the peak RSS
 * of `motornet realize` (docs/RELIABILITY.md); 10-30 % above the measurements. Strand motors
 * couple crosslinks m segments apart, but add no measurable Cholesky fill (W = 32,
 * rho_M = 0.3: 11.0 MB strand, 11.2 MB segment). */
double net_memory_estimate(const net_params *p);

/* A network. Positions are interleaved (x0, y0, x1, y1, ...) in `pos0`, the built
 * (undeformed, unperturbed) state. Bond b joins node bond_a[b] -> bond_c[b] with integer image
 * shifts (bond_nx, bond_ny): d = r_c - r_a + nx (Lx, 0) + ny (gamma Ly, Ly). Bonds of one
 * filament are oriented the same way, so triple t bends bond tri_b1[t] into tri_b2[t]
 * (tri_b1's c node is tri_b2's a node).
 * Strand k (net_strands_find) is the chain of bonds strand_bonds[strand_ptr[k] ..
 * strand_ptr[k + 1]) in filament order, from node strand_i to node strand_j with summed image
 * shifts (strand_nx, strand_ny), strand_len lattice segments long; it starts and ends at a
 * crosslink or a filament end and holds no crosslink inside. Strands are numbered in the order
 * of their first bond. Motor m acts between nodes motor_i -> motor_j with summed shifts
 * (motor_nx, motor_ny) over strand motor_strand[m] (-1 on hand-built motors without one),
 * motor_len[m] segments (1 unless set). */
typedef struct {
    int W, n_sub;
    double Lx, Ly;
    double mu, kappa, s; /* stretch modulus (1), bending rigidity, bond length l0/n_sub */
    double f0, motor_eps;
    motor_model motor;
    motor_span span;

    int n_nodes;
    double *pos0;                /* 2 n_nodes */
    unsigned char *is_crosslink; /* n_nodes: 1 for crosslink vertex nodes */
    int *node_fil; /* n_nodes: filament piece id (crosslinks: of one of their filaments) */

    int n_bonds;
    int *bond_a, *bond_c, *bond_nx, *bond_ny;
    double *bond_rest; /* rest length (s; shorter on restlength motor strands) */
    int *bond_fil;     /* filament piece id of each bond */

    int n_tri;
    int *tri_b1, *tri_b2;

    int n_strands; /* 0 (arrays NULL) until net_strands_find */
    int *strand_ptr, *strand_bonds, *strand_i, *strand_j, *strand_nx, *strand_ny, *strand_len;

    int n_motors; /* dipole motors carry an energy term; restlength ones only change rests */
    int *motor_i, *motor_j, *motor_nx, *motor_ny, *motor_strand, *motor_len;

    int n_filaments; /* filament pieces after pruning */

    /* Statistics of generation, for reports and tests. */
    int n_segments_built;   /* 3 W^2 */
    int n_segments_diluted; /* segments left after dilution, before pruning */
    int n_segments;         /* after pruning */
    int n_crosslinks;
    int n_motor_candidates;     /* segment: segments between two crosslinks; strand: strands */
    int n_strands_by_len[NET_LENGTH_GROUPS]; /* strands between two crosslinks, by length */
    int phantom_count[3];       /* vertices whose phantom is direction 0, 1, 2 */
    int n_pieces_diluted;       /* filament pieces after dilution (before pruning) */
    double mean_length_diluted; /* mean piece length after dilution, in l0 (rings count W or 2W) */

    /* Seeded symmetry-breaking noise: 2 n_nodes unit Gaussians, drawn right after the network
     * (before the motors), so the same seed gives the same noise for every rho_M and f0. */
    double *noise;
} net;

/* Allocates an empty network with room for the given counts (all arrays zeroed, but
 * motor_strand = -1 and motor_len = 1); returns NULL on allocation failure. Box, moduli and
 * n_sub are set by the caller. */
net *net_alloc(int n_nodes, int n_bonds, int n_tri, int n_motors);
void net_free(net *n);

/* Finds the strands of n from its bonds, triples (consecutive bonds of a filament) and
 * crosslink flags: every bond in exactly one strand, a strand broken at every crosslink of
 * its filament. Replaces any earlier strand table. 0, or -1 on allocation failure. */
int net_strands_find(net *n);

/* Is strand k a possible motor of span `span`: both ends crosslinks (distinct nodes), and one
 * segment long for MOTOR_SPAN_SEGMENT. */
int net_strand_is_candidate(const net *n, int k, motor_span span);

/* Puts motor m on strand k: its ends, summed shift and length; restlength motors also set the
 * strand's bond rest lengths to s - f0 s / mu. */
void net_motor_place(net *n, int m, int k);

/* Builds the realization of p: lattice, phantoms, dilution, mid-nodes, pruning to a fixpoint,
 * largest cluster, noise, strands, motors. Returns NULL and a message in err on bad parameters,
 * too few motor candidates or allocation failure. */
net *net_build(const net_params *p, char *err, size_t errlen);

/* Maxwell count: degrees of freedom (2 n_nodes - 2 translations) minus constraints
 * (bonds, plus bending triples if with_bending). Positive: more freedom than constraints,
 * so the network is floppy (at kappa = 0 when with_bending is 0). */
int net_maxwell_count(const net *n, int with_bending);

/* The sheared periodic vector r_c - r_a + nx (Lx, 0) + ny (gamma Ly, Ly) of a bond, strand or
 * motor from node a to node c with image shifts (nx, ny): the one definition every module
 * uses (energy, folded fraction, export, drawing). */
static inline void net_image_vector(const net *n, const double *pos, double gamma, int a, int c,
                                    int nx, int ny, double *dx, double *dy)
{
    *dx = pos[2 * c] - pos[2 * a] + nx * n->Lx + ny * gamma * n->Ly;
    *dy = pos[2 * c + 1] - pos[2 * a + 1] + ny * n->Ly;
}

/* Area Lx * Ly. */
static inline double net_area(const net *n)
{
    return n->Lx * n->Ly;
}

/* Writes into pos the built state moved affinely to gamma (x -> x + gamma y) plus
 * amp * noise. */
void net_initial_state(const net *n, double gamma, double amp, double *pos);

/* 1 if motor m is folded at pos: its end-to-end distance |r_ij| < NET_FOLD_RATIO m l0,
 * m = motor_len[m] (the one definition of the folded fractions below and of the library's
 * per-motor flags). */
int net_motor_folded(const net *n, const double *pos, double gamma, int m);

/* Fraction of motors whose end-to-end distance |r_ij| < NET_FOLD_RATIO m l0 at pos, m = motor_len
 * (0 without motors). */
double net_folded_fraction(const net *n, const double *pos, double gamma);

/* The folded fraction among the motors of m = 1, 2, 3, >= 4 segments, in frac[0..3] (NAN
 * where no motor has that length); count[0..3] (may be NULL) receives how many motors each. */
void net_folded_by_length(const net *n, const double *pos, double gamma,
                          double frac[NET_LENGTH_GROUPS], int count[NET_LENGTH_GROUPS]);

/* Mean motor_len of the motors in l0 (NAN without motors; exactly 1 for the segment span). */
double net_motor_length_mean(const net *n);

#endif
