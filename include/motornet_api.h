/* motornet_api.h - the stable C entry points of build/libmotornet.so, for bindings (the Python
 * package in src/python/motornet loads this file's declarations as its cffi cdef). Plain C
 * types only; no globals: every call owns its data, so calls from several threads run at once.
 * A realization runs exactly as `motornet realize` runs it (the same code: realize_cmd.h), so
 * its JSON text is the command's output byte for byte but for wall_s. The preprocessor lines
 * of this file are the only ones the binding skips: keep declarations free of macros. */
#ifndef MOTORNET_API_H
#define MOTORNET_API_H

#include <stddef.h>
#include <stdint.h>

/* What a call returns. */
enum {
    MN_OK = 0,
    MN_ERUN = 1,  /* the realization failed (e.g. too few motor candidates, out of memory) */
    MN_EPARAM = 2 /* bad options or parameters: nothing was run */
};

/* A realization's results (opaque; free with mn_result_free). */
typedef struct mn_result mn_result;

/* A read-only view of a result's data, valid until mn_result_free. Node pairs are node
 * indices; a shift (nx, ny) is the periodic image of the second node, as in net.h:
 * d = r_c - r_a + nx (Lx, 0) + ny (gamma Ly, Ly). */
typedef struct {
    const char *json; /* the JSON object `motornet realize` prints, newline-terminated */
    double Lx, Ly, gamma;
    int n_nodes;
    const double *pos;                 /* 2 n_nodes: x, y of the final state at gamma */
    const unsigned char *is_crosslink; /* n_nodes: 1 for crosslinks */
    const int *node_fil;               /* n_nodes: filament piece of each node */
    int n_bonds;
    const int *bond_a, *bond_c, *bond_nx, *bond_ny; /* n_bonds each */
    const int *bond_fil;                            /* n_bonds: filament piece of each bond */
    int n_motors;
    const int *motor_i, *motor_j, *motor_nx, *motor_ny; /* n_motors each */
    const int *motor_len;              /* n_motors: span m in lattice segments (l0) */
    const unsigned char *motor_folded; /* n_motors: 1 if |r_ij| < 0.3 m l0 at the final state */
    int n_na;
    const double *na_field; /* 4 n_na: x, y, dx/dgamma, dy/dgamma per crosslink (nonaffine) */
    int n_curve;
    const double *curve; /* 5 n_curve: gamma, sigma, K, energy, bend_fraction per ramp step */
} mn_view;

/* Runs one realization from the options of `motornet realize` (argv[0 .. argc-1], e.g.
 * "--W=16", "--rho-m", "0.061", "--field"; not --help or --export-lammps) into *out. Returns
 * MN_OK; MN_EPARAM or MN_ERUN with one line in err (the command's message without "motornet
 * realize: ") and *out NULL. */
int mn_realize(int argc, const char *const *argv, mn_result **out, char *err, size_t errlen);

/* Runs a stored realization again as `motornet draw --db` does: the point with this hash in
 * the first of the n_yaml job texts (its campaign's submissions, the latest first) that holds
 * it, with seed, measured as the point was but without the ramp, with the non-affinity too
 * when field is 1. Returns as mn_realize (MN_EPARAM: no job text holds the point). */
int mn_realize_stored(int n_yaml, const char *const *yaml, const char *hash, uint64_t seed,
                      int field, mn_result **out, char *err, size_t errlen);

/* Fills *v with r's data. */
void mn_result_view(const mn_result *r, mn_view *v);

void mn_result_free(mn_result *r);

/* The version of the library (that of `motornet --version`). */
const char *mn_version(void);

#endif
