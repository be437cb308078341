/* chol.c - CHOLMOD behind a small interface (chol.h). The reduced matrix (pinned degrees of
 * freedom removed) is kept as the upper triangle in CSC form; `src` maps each of its entries
 * to the caller's CSR value array, so a refactorization only copies values. */
#include "chol.h"

#include <cholmod.h>
#include <stdlib.h>
#include <string.h>

struct chol {
    int n, m; /* full and reduced sizes */
    int *map; /* full dof -> reduced index, -1 if pinned */
    int *src; /* per reduced entry: index into the caller's val */
    cholmod_common cc;
    cholmod_sparse *A;
    cholmod_factor *L;
    cholmod_dense *rhs;
    /* The failure probe: first[k] is the first descendant of column k in the elimination
     * tree (its subtree is the columns first[k] .. k), -1 where that subtree is not
     * contiguous. probe_k: the column where the last factorization failed, -1 if none; B, LB:
     * the principal submatrix on its subtree, A(r:k, r:k), and its factor. */
    int *first, probe_k;
    long probe_hits; /* failures the probe reported (chol_probe_hits) */
    cholmod_sparse *B;
    cholmod_factor *LB;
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
    if (c->LB)
        cholmod_free_factor(&c->LB, &c->cc);
    if (c->B)
        cholmod_free_sparse(&c->B, &c->cc);
    free(c->first);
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

/* The upper triangle (CSC) of the reduced matrix with its rows and columns renumbered by
 * pos (reduced index -> new index): entry (i, j) goes to (min, max) of (pos[i], pos[j]), rows
 * sorted in each column (what cholmod_rowfac reads, as cholmod_transpose would give); src
 * follows. NULL on allocation failure. */
static cholmod_sparse *permuted_upper(cholmod_sparse *A, const int *pos, int *src,
                                      cholmod_common *cc)
{
    const int m = (int)A->ncol, *Ap = A->p, *Ai = A->i;
    const size_t nz = (size_t)Ap[m];
    cholmod_sparse *B = cholmod_allocate_sparse(m, m, nz, 1, 1, 1, CHOLMOD_REAL, cc);
    int *tmp = malloc(sizeof(int) * (nz ? nz : 1));
    if (!B || !tmp) {
        cholmod_free_sparse(&B, cc);
        free(tmp);
        return NULL;
    }
    int *Bp = B->p, *Bi = B->i;
    memset(Bp, 0, sizeof(int) * (size_t)(m + 1));
    for (int j = 0; j < m; j++)
        for (int q = Ap[j]; q < Ap[j + 1]; q++) {
            int a = pos[Ai[q]], b = pos[j];
            Bp[(a > b ? a : b) + 1]++;
        }
    for (int j = 0; j < m; j++)
        Bp[j + 1] += Bp[j];
    int *next = malloc(sizeof(int) * (size_t)(m ? m : 1));
    if (!next) {
        cholmod_free_sparse(&B, cc);
        free(tmp);
        return NULL;
    }
    memcpy(next, Bp, sizeof(int) * (size_t)m);
    for (int j = 0; j < m; j++)
        for (int q = Ap[j]; q < Ap[j + 1]; q++) {
            int a = pos[Ai[q]], b = pos[j], k = next[a > b ? a : b]++;
            Bi[k] = a < b ? a : b;
            tmp[k] = src[q];
        }
    free(next);
    for (int j = 0; j < m; j++) /* insertion sort: a column has a few dozen entries */
        for (int k = Bp[j] + 1; k < Bp[j + 1]; k++)
            for (int q = k; q > Bp[j] && Bi[q - 1] > Bi[q]; q--) {
                int r = Bi[q], t = tmp[q];
                Bi[q] = Bi[q - 1], tmp[q] = tmp[q - 1];
                Bi[q - 1] = r, tmp[q - 1] = t;
            }
    memcpy(src, tmp, sizeof(int) * nz);
    free(tmp);
    return B;
}

/* first[k] for every column (struct chol): the stored matrix is in a postorder of its
 * elimination tree (order_and_permute), where a subtree is a contiguous range of columns;
 * each is checked (a column with a non-contiguous subtree gets -1, and is never probed). */
static int subtrees(chol *c)
{
    const int m = c->m;
    int *parent = malloc(sizeof(int) * (size_t)(m ? m : 1)),
        *size = malloc(sizeof(int) * (size_t)(m ? m : 1));
    c->first = malloc(sizeof(int) * (size_t)(m ? m : 1));
    int ok = parent && size && c->first && cholmod_etree(c->A, parent, &c->cc);
    for (int k = 0; ok && k < m; k++)
        c->first[k] = k, size[k] = 1;
    for (int k = 0; ok && k < m; k++) /* children before parents: parent[k] > k */
        if (parent[k] >= 0) {
            size[parent[k]] += size[k];
            if (c->first[k] < c->first[parent[k]])
                c->first[parent[k]] = c->first[k];
        }
    for (int k = 0; ok && k < m; k++)
        if (c->first[k] != k - size[k] + 1)
            c->first[k] = -1;
    free(parent);
    free(size);
    c->probe_k = -1;
    return ok ? 0 : -1;
}

/* Orders the reduced matrix (AMD, or the better of AMD and METIS), then stores it already
 * permuted and analyzes that with the natural ordering: cholmod_factorize_p then factors the
 * stored matrix as it is, where with a fill-reducing ordering it builds A(p,p) by two
 * transposes at every factorization (7 % of an active W = 64 relaxation). The same pivots in
 * the same order: the factor is the same to the bit. map absorbs the permutation. */
static int order_and_permute(chol *c)
{
    choose_orderings(&c->cc, c->m);
    cholmod_factor *L0;
    /* METIS (GKlib) installs its signal handlers for each call and puts back what it found;
     * two threads in it at once interleave that save and restore and leave its handler
     * installed (runner.c explains the crash). One METIS call at a time: the analysis is a
     * small part of a relaxation's factorizations. */
    if (c->cc.nmethods > 1) {
#pragma omp critical(motornet_metis)
        L0 = cholmod_analyze(c->A, &c->cc);
    } else
        L0 = cholmod_analyze(c->A, &c->cc);
    int *pos = malloc(sizeof(int) * (size_t)(c->m ? c->m : 1));
    if (!L0 || !pos) {
        cholmod_free_factor(&L0, &c->cc);
        free(pos);
        return -1;
    }
    const int *perm = L0->Perm;
    for (int k = 0; k < c->m; k++)
        pos[perm[k]] = k;
    cholmod_free_factor(&L0, &c->cc);
    cholmod_sparse *B = permuted_upper(c->A, pos, c->src, &c->cc);
    for (int i = 0; i < c->n; i++)
        if (c->map[i] >= 0)
            c->map[i] = pos[c->map[i]];
    free(pos);
    if (!B)
        return -1;
    cholmod_free_sparse(&c->A, &c->cc);
    c->A = B;
    c->cc.nmethods = 1;
    c->cc.method[0].ordering = CHOLMOD_NATURAL;
    c->cc.postorder = 0;
    c->L = cholmod_analyze(c->A, &c->cc);
    return c->L ? subtrees(c) : -1;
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
    if (order_and_permute(c) != 0)
        goto fail;
    return c;
fail:
    chol_free(c);
    return NULL;
}

/* Makes column k (where a factorization just failed) the probe: B = A(r:k, r:k), r =
 * first[k], is columns r .. k of the stored upper triangle (a subtree's columns have their
 * rows in the subtree) with the rows shifted by -r, analyzed with the natural ordering. No
 * probe if the subtree is not contiguous or on allocation failure. */
static void set_probe(chol *c, int k)
{
    if (c->probe_k == k)
        return;
    if (c->LB)
        cholmod_free_factor(&c->LB, &c->cc);
    if (c->B)
        cholmod_free_sparse(&c->B, &c->cc);
    c->probe_k = -1;
    const int r = c->first[k], mb = k - r + 1, *Ap = c->A->p, *Ai = c->A->i;
    if (r < 0 || mb > c->m / 8) /* a large subtree costs nearly a factorization */
        return;
    const size_t nz = (size_t)(Ap[k + 1] - Ap[r]);
    c->B = cholmod_allocate_sparse(mb, mb, nz, 1, 1, 1, CHOLMOD_REAL, &c->cc);
    if (!c->B)
        return;
    int *Bp = c->B->p, *Bi = c->B->i;
    for (int j = 0; j <= mb; j++)
        Bp[j] = Ap[r + j] - Ap[r];
    for (size_t q = 0; q < nz; q++)
        Bi[q] = Ai[Ap[r] + q] - r;
    c->LB = cholmod_analyze(c->B, &c->cc);
    if (c->LB)
        c->probe_k = k;
}

/* 1 if the principal submatrix on the probe's subtree, shifted, is not positive definite:
 * then neither is the matrix, and its factorization (which would compute the same rows the
 * same way, and fail at or before k) is skipped. 0 if it is, or there is no probe. */
static int probe_fails(chol *c, const double *beta)
{
    if (c->probe_k < 0)
        return 0;
    const int r = c->first[c->probe_k];
    const int *Ap = c->A->p;
    memcpy(c->B->x, (double *)c->A->x + Ap[r],
           sizeof(double) * (size_t)(Ap[c->probe_k + 1] - Ap[r]));
    if (!cholmod_factorize_p(c->B, (double *)beta, NULL, 0, c->LB, &c->cc) && c->cc.status < 0)
        return 0;
    return c->cc.status == CHOLMOD_NOT_POSDEF || c->LB->minor < c->B->ncol;
}

int chol_factor(chol *c, const double *val, double shift)
{
    double *Ax = c->A->x;
    size_t nz = (size_t)((int *)c->A->p)[c->m];
    for (size_t k = 0; k < nz; k++)
        Ax[k] = val[c->src[k]];
    double beta[2] = {shift, 0};
    if (probe_fails(c, beta)) {
        c->probe_hits++;
        return 1;
    }
    c->cc.status = CHOLMOD_OK;
    if (!cholmod_factorize_p(c->A, beta, NULL, 0, c->L, &c->cc) && c->cc.status < 0)
        return -1;
    /* L->minor < m marks the first non-positive pivot (also for an LDL' factor). */
    if (c->cc.status == CHOLMOD_NOT_POSDEF || c->L->minor < (size_t)c->m) {
        set_probe(c, (int)c->L->minor);
        return 1;
    }
    return c->cc.status < 0 ? -1 : 0;
}

long chol_probe_hits(const chol *c)
{
    return c->probe_hits;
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
