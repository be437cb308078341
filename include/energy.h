/* energy.h - the discretized extensible wormlike chain with motors under Lees-Edwards shear
 * (docs/MODEL.md "Energy"): energy, gradient, xy virial stress and the second derivatives that
 * exact linear response needs. Works on any net; no I/O, no globals. */
#ifndef MOTORNET_ENERGY_H
#define MOTORNET_ENERGY_H

#include "net.h"

typedef struct {
    double total, stretch, bend, motor;
    double sigma; /* xy virial stress (1/A) sum (dE/dd)_x d_y */
} energy_parts;

/* Energy of state pos (2 n_nodes) at shear gamma. grad (2 n_nodes) may be NULL.
 * Fills e (including sigma). Returns 0, or -1 if its scratch space cannot be allocated. */
int energy_eval(const net *n, const double *pos, double gamma, energy_parts *e, double *grad);

/* Sparse symmetric Hessian d2E/du2 in compressed sparse row form (full pattern, both
 * triangles), plus E_ug = d2E/du dgamma and E_gg = d2E/dgamma2 (partials at fixed nodes). */
typedef struct {
    int n;            /* 2 n_nodes */
    int nnz;
    int *row_ptr;     /* n + 1 */
    int *col;         /* nnz, sorted within a row */
    double *val;      /* nnz */
    double *e_ug;     /* n */
    double e_gg;
    /* Private: for every term, where its 2x2 node blocks live in val (see energy.c). */
    int *off_bond, *off_tri, *off_motor;
} energy_hessian;

/* Allocates the pattern of n's Hessian (fixed by the topology). NULL on allocation failure. */
energy_hessian *energy_hessian_alloc(const net *n);
void energy_hessian_free(energy_hessian *h);

/* Fills h's values, e_ug and e_gg at (pos, gamma). */
void energy_hessian_eval(const net *n, const double *pos, double gamma, energy_hessian *h);

/* y = H x. */
void energy_hessian_mul(const energy_hessian *h, const double *x, double *y);

/* Max over nodes of |force| = |grad| per node. */
double energy_max_force(int n_nodes, const double *grad);

#endif
