/* objective.c - a network at fixed shear seen by a relaxer (objective.h). */
#include "objective.h"

#include <math.h>

static double objective_fdf(void *ctx, const double *x, double *grad)
{
    objective *o = ctx;
    energy_parts e;
    /* A failed scratch allocation reads as a non-finite energy: the relaxer stops with
     * RELAX_NOT_FINITE and keeps its last finite state. */
    return energy_eval(o->n, x, o->gamma, &e, grad) == 0 ? e.total : NAN;
}

static int objective_hess(void *ctx, const double *x, relax_sparse *out)
{
    objective *o = ctx;
    if (!o->h && !(o->h = energy_hessian_alloc(o->n)))
        return -1;
    energy_hessian_eval(o->n, x, o->gamma, o->h);
    out->n = o->h->n;
    out->nnz = o->h->nnz;
    out->row_ptr = o->h->row_ptr;
    out->col = o->h->col;
    out->val = o->h->val;
    return 0;
}

relax_problem objective_init(objective *o, const net *n, double gamma)
{
    o->n = n;
    o->gamma = gamma;
    o->h = NULL;
    relax_problem p = {2 * n->n_nodes, objective_fdf, objective_hess, o};
    return p;
}

void objective_free(objective *o)
{
    energy_hessian_free(o->h);
    o->h = NULL;
}
