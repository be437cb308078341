/* chol.c - CHOLMOD behind a small interface (chol.h). The reduced matrix (pinned degrees of
 * freedom removed) is kept as the upper triangle in CSC form; `src` maps each of its entries
 * to the caller's CSR value array, so a refactorization only copies values. */
#include "chol.h"

#include <cholmod.h>
#include <stdlib.h>

struct chol {
    int n, m;         /* full and reduced sizes */
    int *map;         /* full dof -> reduced index, -1 if pinned */
    int *src;         /* per reduced entry: index into the caller's val */
    cholmod_common cc;
    cholmod_sparse *A;
    cholmod_factor *L;
    cholmod_dense *rhs;
};

void chol_free(chol *c)
{
    if (!c)
        return;
    if (c->L)
        cholmod_free_factor(&c->L, &c->cc);
    if (c->A)
        cholmod_free_sparse(&c->A, &c->cc);
    if (c->rhs)
        cholmod_free_dense(&c->rhs, &c->cc);
    cholmod_finish(&c->cc);
    free(c->map);
    free(c->src);
    free(c);
}

/* The fill-reducing orderings to try; CHOLMOD keeps the one with the least fill. CHOLMOD's
 * default tries METIS's nested dissection only where AMD's fill is extreme, which these 2D
 * lattices never reach, yet from W = 32 on it cuts the flops of a factorization 1.6-2.4x
 * (W = 32: 1.0e7 -> 6.3e6; 64: 7.2e7 -> 3.2e7; 128: 6.6e8 -> 2.7e8). Below ~5000 unknowns
 * (W <= 24) the gain is nil and the second analysis costs more than it saves. */
static void choose_orderings(cholmod_common *cc, int m)
{
    cc->nmethods = 1;
    cc->method[0].ordering = CHOLMOD_AMD;
    if (m >= 5000) {
        cc->nmethods = 2;
        cc->method[1].ordering = CHOLMOD_METIS;
    }
}

chol *chol_alloc(int n, const int *row_ptr, const int *col, const int *pinned, int n_pinned)
{
    chol *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    cholmod_start(&c->cc);
    c->cc.print = 0;
    c->cc.error_handler = NULL;
    c->cc.supernodal = CHOLMOD_SIMPLICIAL;
    /* LL', not CHOLMOD's default LDL': an LDL' factorization goes through an indefinite
     * matrix without complaint (negative D entries), so "not positive definite" would never
     * be reported; the LL' one stops at the first non-positive pivot. */
    c->cc.final_asis = 0;
    c->cc.final_ll = 1;
    c->n = n;
    c->map = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
    if (!c->map)
        goto fail;
    for (int i = 0; i < n; i++)
        c->map[i] = 0;
    for (int k = 0; k < n_pinned; k++)
        c->map[pinned[k]] = -1;
    int m = 0;
    for (int i = 0; i < n; i++)
        c->map[i] = c->map[i] < 0 ? -1 : m++;
    c->m = m;

    /* Column j of the upper triangle = row j of the symmetric CSR, entries with col <= j. */
    size_t nz = 0;
    for (int j = 0; j < n; j++)
        if (c->map[j] >= 0)
            for (int q = row_ptr[j]; q < row_ptr[j + 1]; q++)
                nz += c->map[col[q]] >= 0 && col[q] <= j;
    c->A = cholmod_allocate_sparse(m, m, nz, 1, 1, 1, CHOLMOD_REAL, &c->cc);
    c->src = malloc(sizeof(int) * (nz ? nz : 1));
    c->rhs = cholmod_allocate_dense(m, 1, m, CHOLMOD_REAL, &c->cc);
    if (!c->A || !c->src || !c->rhs)
        goto fail;
    int *Ap = c->A->p, *Ai = c->A->i;
    size_t k = 0;
    for (int j = 0; j < n; j++) {
        if (c->map[j] < 0)
            continue;
        Ap[c->map[j]] = (int)k;
        for (int q = row_ptr[j]; q < row_ptr[j + 1]; q++)
            if (c->map[col[q]] >= 0 && col[q] <= j) {
                Ai[k] = c->map[col[q]];
                c->src[k++] = q;
            }
    }
    Ap[m] = (int)k;
    choose_orderings(&c->cc, m);
    c->L = cholmod_analyze(c->A, &c->cc);
    if (!c->L)
        goto fail;
    return c;
fail:
    chol_free(c);
    return NULL;
}

int chol_factor(chol *c, const double *val, double shift)
{
    double *Ax = c->A->x;
    size_t nz = (size_t)((int *)c->A->p)[c->m];
    for (size_t k = 0; k < nz; k++)
        Ax[k] = val[c->src[k]];
    double beta[2] = {shift, 0};
    if (!cholmod_factorize_p(c->A, beta, NULL, 0, c->L, &c->cc) && c->cc.status < 0)
        return -1;
    /* L->minor < m marks the first non-positive pivot (also for an LDL' factor). */
    if (c->cc.status == CHOLMOD_NOT_POSDEF || c->L->minor < (size_t)c->m)
        return 1;
    return c->cc.status < 0 ? -1 : 0;
}

int chol_solve(chol *c, const double *b, double *x)
{
    double *r = c->rhs->x;
    for (int i = 0; i < c->n; i++)
        if (c->map[i] >= 0)
            r[c->map[i]] = b[i];
    cholmod_dense *X = cholmod_solve(CHOLMOD_A, c->L, c->rhs, &c->cc);
    if (!X)
        return -1;
    const double *xs = X->x;
    for (int i = 0; i < c->n; i++)
        x[i] = c->map[i] >= 0 ? xs[c->map[i]] : 0.0;
    cholmod_free_dense(&X, &c->cc);
    return 0;
}
