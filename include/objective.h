/* objective.h - a network at fixed shear as a relaxer's objective (relax.h): energy and
 * gradient from energy_eval, the sparse Hessian from energy_hessian_eval. One adaptor for
 * the pipeline, the benchmarks and the tests. No I/O. */
#ifndef MOTORNET_OBJECTIVE_H
#define MOTORNET_OBJECTIVE_H

#include "energy.h"
#include "relax.h"

typedef struct {
    const net *n;
    double gamma;
    energy_hessian *h; /* allocated on the first Hessian request */
    int *two_bond;     /* the nodes with two bonds, for the retraction (objective.c) */
    unsigned char *role; /* the bond-length retraction's scratch (objective.c): a role per */
    int *bond_list;      /* node, the bonds it corrects and their target lengths */
    double *bond_len;
} objective;

/* The relax_problem of n at strain gamma, backed by o (which must outlive it). */
relax_problem objective_init(objective *o, const net *n, double gamma);

/* Frees what the objective allocated (the Hessian). */
void objective_free(objective *o);

#endif
