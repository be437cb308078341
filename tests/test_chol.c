/* test_chol.c - the CHOLMOD wrapper (chol.h): it stores the reduced matrix already in its
 * fill-reducing order (AMD below 5000 unknowns, the better of AMD and METIS above) and maps
 * the caller's degrees of freedom through that order, so a wrong map or a wrongly permuted
 * entry shows as a residual. For a 2D grid matrix with 2x2 blocks and uneven weights on both
 * sides of the 5000 threshold: (A + shift I) x = b on the free degrees of freedom to 1e-12
 * relative, x = 0 on the pinned ones, and an indefinite A + shift I is reported as such, also
 * by the failure probe after a first failure (and a definite one never is). */
#include "testutil.h"

#include <string.h>

#include "chol.h"

typedef struct {
    int n, *row_ptr, *col;
    double *val;
} csr;

/* A weight in [0.5, 1.5) from an integer, deterministic. */
static double weight(unsigned k)
{
    k = k * 2654435761u + 12345u;
    k ^= k >> 13;
    return 0.5 + (k % 1000) / 1000.0;
}

/* The N x N grid, node (a, b) owns dofs 2 (a N + b) + {0, 1}; each edge e couples its two
 * nodes by w_e [[2, 1], [1, 2]] (a graph Laplacian in each 2x2 block), plus 1e-3 I: symmetric
 * positive definite, full pattern, columns sorted in each row. */
static csr grid(int N)
{
    csr A = {2 * N * N, NULL, NULL, NULL};
    A.row_ptr = calloc((size_t)A.n + 1, sizeof(int));
    A.col = malloc(sizeof(int) * 10 * (size_t)A.n);
    A.val = malloc(sizeof(double) * 10 * (size_t)A.n);
    const double blk[2][2] = {{2, 1}, {1, 2}};
    int nz = 0;
    for (int p = 0; p < N * N; p++) {
        int a = p / N, b = p % N, nb[4], k = 0;
        /* neighbours in increasing node order, with p itself in its place */
        int cand[5] = {p - N, p - 1, p, p + 1, p + N};
        int ok[5] = {a > 0, b > 0, 1, b < N - 1, a < N - 1};
        for (int c = 0; c < 5; c++)
            if (ok[c] && cand[c] != p)
                nb[k++] = cand[c];
        for (int r = 0; r < 2; r++) {
            for (int c = 0; c < 5; c++) {
                if (!ok[c])
                    continue;
                int q = cand[c];
                for (int s = 0; s < 2; s++) {
                    double v;
                    if (q == p) {
                        v = r == s ? 1e-3 : 0;
                        for (int j = 0; j < k; j++)
                            v += weight((unsigned)(p < nb[j] ? p * 7 + nb[j] : nb[j] * 7 + p)) *
                                 blk[r][s];
                    } else {
                        v = -weight((unsigned)(p < q ? p * 7 + q : q * 7 + p)) * blk[r][s];
                    }
                    A.col[nz] = 2 * q + s;
                    A.val[nz++] = v;
                }
            }
            A.row_ptr[2 * p + r + 1] = nz;
        }
    }
    return A;
}

static void check_solve(int N)
{
    csr A = grid(N);
    const int n = A.n, pinned[3] = {n - 1, 0, 7};
    chol *c = chol_alloc(n, A.row_ptr, A.col, pinned, 3);
    assert_non_null(c);
    const double shift = 0.25;
    assert_int_equal(chol_factor(c, A.val, shift), 0);
    double *b = malloc(sizeof(double) * n), *x = malloc(sizeof(double) * n);
    for (int i = 0; i < n; i++)
        b[i] = weight((unsigned)i + 99) - 1;
    memcpy(x, b, sizeof(double) * n);
    assert_int_equal(chol_solve(c, x, x), 0); /* b and x may alias */
    double rmax = 0, bmax = 0;
    for (int i = 0; i < n; i++) {
        int pin = i == 0 || i == 7 || i == n - 1;
        if (pin) {
            assert_true(x[i] == 0.0);
            continue;
        }
        double r = shift * x[i] - b[i];
        for (int q = A.row_ptr[i]; q < A.row_ptr[i + 1]; q++)
            r += A.val[q] * x[A.col[q]];
        rmax = fmax(rmax, fabs(r));
        bmax = fmax(bmax, fabs(b[i]));
    }
    printf("  N = %d (%d unknowns): max residual %.2e (max |b| %.2e)\n", N, n, rmax, bmax);
    assert_true(rmax <= 1e-12 * bmax);
    /* far below the smallest eigenvalue: not positive definite, and said so */
    assert_int_equal(chol_factor(c, A.val, -1.0), 1);
    /* and the factor is usable again afterwards */
    assert_int_equal(chol_factor(c, A.val, shift), 0);
    assert_int_equal(chol_solve(c, b, x), 0);
    double r0 = shift * x[1] - b[1];
    for (int q = A.row_ptr[1]; q < A.row_ptr[2]; q++)
        r0 += A.val[q] * x[A.col[q]];
    assert_true(fabs(r0) <= 1e-12 * bmax);
    free(b);
    free(x);
    chol_free(c);
    free(A.row_ptr);
    free(A.col);
    free(A.val);
}

/* The failure probe (chol.h): dof d made locally indefinite (its diagonal lowered by 100) fails
 * at 0.25 the first time by the full factorization and then by the probe on its subtree; at a
 * shift that makes it positive definite, or once d is restored, the answer is 0 (the probe
 * never reports a positive definite matrix as indefinite: stale or misplaced values would);
 * with a second indefinite dof elsewhere and d restored, the probe passes and the full
 * factorization still says 1. Returns the probe's hits on d. */
static long check_probe(csr *A, int d, int d2)
{
    const int n = A->n;
    chol *c = chol_alloc(n, A->row_ptr, A->col, NULL, 0);
    assert_non_null(c);
    int qd = -1, qd2 = -1;
    for (int q = A->row_ptr[d]; q < A->row_ptr[d + 1]; q++)
        qd = A->col[q] == d ? q : qd;
    for (int q = A->row_ptr[d2]; q < A->row_ptr[d2 + 1]; q++)
        qd2 = A->col[q] == d2 ? q : qd2;
    A->val[qd] -= 100;
    assert_int_equal(chol_factor(c, A->val, 0.25), 1);
    assert_int_equal(chol_probe_hits(c), 0);
    assert_int_equal(chol_factor(c, A->val, 0.25), 1);
    long hits = chol_probe_hits(c);
    assert_int_equal(chol_factor(c, A->val, 200), 0);
    double *b = malloc(sizeof(double) * n), *x = malloc(sizeof(double) * n);
    for (int i = 0; i < n; i++)
        b[i] = weight((unsigned)i + 7) - 1;
    assert_int_equal(chol_solve(c, b, x), 0);
    double rmax = 0;
    for (int i = 0; i < n; i++) {
        double r = 200 * x[i] - b[i];
        for (int q = A->row_ptr[i]; q < A->row_ptr[i + 1]; q++)
            r += A->val[q] * x[A->col[q]];
        rmax = fmax(rmax, fabs(r));
    }
    assert_true(rmax <= 1e-12);
    A->val[qd] += 100;
    assert_int_equal(chol_factor(c, A->val, 0.25), 0);
    A->val[qd2] -= 100;
    long h0 = chol_probe_hits(c);
    assert_int_equal(chol_factor(c, A->val, 0.25), 1);
    assert_int_equal(chol_probe_hits(c), h0);
    A->val[qd2] += 100;
    free(b);
    free(x);
    chol_free(c);
    return hits;
}

static void test_probe(void **state)
{
    (void)state;
    const int N = 60; /* 7200 unknowns */
    csr A = grid(N);
    int caught = 0, tried = 0;
    for (int p = 37; p < N * N; p += 431, tried++)
        caught += check_probe(&A, 2 * p, 2 * ((p + N * N / 2) % (N * N)) + 1) == 1;
    printf("  probe: %d of %d locally indefinite dofs caught by the probe\n", caught, tried);
    assert_true(2 * caught >= tried);
    free(A.row_ptr);
    free(A.col);
    free(A.val);
}

static void test_amd(void **state)
{
    (void)state;
    check_solve(20); /* 800 unknowns: AMD alone */
}

static void test_metis(void **state)
{
    (void)state;
    check_solve(60); /* 7200 unknowns: AMD and METIS tried */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_amd),
        cmocka_unit_test(test_metis),
        cmocka_unit_test(test_probe),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
