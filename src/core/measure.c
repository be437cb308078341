/* measure.c - exact linear response, non-affinity, affine reference and sigma_c.
 *
 * Linear response solves H v = -E_ug for the minimum-norm v. H is singular: the two
 * translations, removed by holding one crosslink fixed, and the zero modes (mechanisms: free
 * hinges, floppy pieces), the eigenvalues below the null threshold (measure.h). The reduced
 * system is factored by CHOLMOD shifted by that threshold, and the factor serves three ends:
 * the zero modes the shear reaches (nullspace.h: Krylov spaces of the factor from E_ug and
 * from the solution), the solve, and its refinement on the unshifted H orthogonal to those
 * modes. An inertia count (chol_count_below) gives how many zero modes there are. The work
 * beyond the two factorizations is a bounded number of solves (docs/PERFORMANCE.md, "The
 * linear response"); the range of kappa and ftol this resolves is measure_linear_check's. */
#include "measure.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chol.h"
#include "err.h"
#include "nullspace.h"
#include "vec.h"

static void full_mul(void *ctx, double *x, double *y)
{
    energy_hessian_mul(ctx, x, y);
}

/* The crosslink held fixed to remove the translations (any node of a connected network
 * would do). */
static int pinned_node(const net *n)
{
    for (int i = 0; i < n->n_nodes; i++)
        if (n->is_crosslink[i])
            return i;
    return 0;
}

/* The Hessian at pos into *h and its factorization object into *c, with the pinned node's
 * rows held fixed (measure_is_minimum, measure_negative_mode): 0, or -1 out of memory (both
 * NULL or freeable either way). */
static int pinned_hessian(const net *n, const double *pos, double gamma, energy_hessian **h,
                          chol **c)
{
    const int p0 = pinned_node(n);
    int pin[2] = {2 * p0, 2 * p0 + 1};
    *h = energy_hessian_alloc(n);
    *c = *h ? chol_alloc((*h)->n, (*h)->row_ptr, (*h)->col, pin, 2) : NULL;
    if (!*c)
        return -1;
    energy_hessian_eval(n, pos, gamma, *h);
    return 0;
}

int measure_is_minimum(const net *n, const double *pos, double gamma, double tol)
{
    energy_hessian *h;
    chol *c;
    int rc = -1;
    if (pinned_hessian(n, pos, gamma, &h, &c) == 0) {
        int st = chol_factor(c, h->val, tol);
        rc = st == 0 ? 1 : st == 1 ? 0 : -1;
    }
    chol_free(c);
    energy_hessian_free(h);
    return rc;
}

/* The shift window of measure_negative_mode: the least s with H + s I positive definite is
 * bracketed by doubling from tol and narrowed by bisection to MODE_BISECT halvings, so that
 * inverse iteration on H + s I damps the other modes by at least 2^-MODE_BISECT against the
 * eigenvalue gap to the next mode per solve. */
#define MODE_BISECT 6
#define MODE_DOUBLINGS 80 /* 2^80 tol: beyond any curvature of a network */
#define MODE_SOLVES 12    /* inverse iterations */

/* The least shift s_hi (within a 2^-MODE_BISECT window) with the factor of H + s_hi I
 * positive definite, left factored in c; 0 if H + tol I already is, -1 on failure. */
static double mode_shift(chol *c, const double *val, double tol)
{
    int st = chol_factor(c, val, tol);
    if (st != 1)
        return st == 0 ? 0 : -1;
    double lo = tol, hi = 2 * tol;
    for (int k = 0; (st = chol_factor(c, val, hi)) == 1; k++) {
        if (k == MODE_DOUBLINGS)
            return -1;
        lo = hi;
        hi *= 2;
    }
    for (int k = 0; k < MODE_BISECT && st >= 0; k++) {
        double mid = 0.5 * (lo + hi);
        st = chol_factor(c, val, mid);
        *(st == 1 ? &lo : &hi) = mid;
    }
    if (st == 1) /* the factor is that of lo: factor hi again */
        st = chol_factor(c, val, hi);
    return st == 0 ? hi : -1;
}

/* Inverse iteration on the factor of H + shift I from the seeded noise: v -> the lowest
 * mode, unit norm, 0 on the pinned node. Returns its Rayleigh quotient v.H v. */
static double mode_iterate(const net *n, const energy_hessian *h, chol *c, double *v, double *hv)
{
    memcpy(v, n->noise, sizeof(double) * h->n);
    for (int k = 0; k < MODE_SOLVES; k++) {
        if (chol_solve(c, v, v) != 0)
            return NAN;
        double norm = sqrt(vec_dot(h->n, v, v));
        if (!(norm > 0))
            return NAN;
        for (int i = 0; i < h->n; i++)
            v[i] /= norm;
    }
    energy_hessian_mul(h, v, hv);
    return vec_dot(h->n, v, hv);
}

int measure_negative_mode(const net *n, const double *pos, double gamma, double tol, double *v)
{
    energy_hessian *h;
    chol *c;
    int rc = -1;
    double *hv = pinned_hessian(n, pos, gamma, &h, &c) == 0 ? malloc(sizeof(double) * h->n) : NULL;
    if (hv) {
        double shift = mode_shift(c, h->val, tol);
        rc = shift == 0 ? 0 : shift < 0 ? -1 : mode_iterate(n, h, c, v, hv) < -tol;
    }
    free(hv);
    chol_free(c);
    energy_hessian_free(h);
    return rc;
}

/* x <- P x, P the projector orthogonal to the translations (the mean over all nodes) and
 * to the modes z (m of them, orthonormal, orthogonal to the translations). */
static void project(int N, const double *z, int m, double *x)
{
    const int n2 = 2 * N;
    double mx = 0, my = 0;
    for (int i = 0; i < N; i++) {
        mx += x[2 * i];
        my += x[2 * i + 1];
    }
    for (int i = 0; i < N; i++) {
        x[2 * i] -= mx / N;
        x[2 * i + 1] -= my / N;
    }
    for (int k = 0; k < m; k++) {
        const double *q = z + (size_t)k * n2;
        double d = vec_dot(n2, x, q);
        for (int i = 0; i < n2; i++)
            x[i] -= d * q[i];
    }
}

/* The space the refinement works in: the range of P (orthogonal to the translations and the
 * m null modes z). M is the pinned factor of H + shift I. */
typedef struct {
    const energy_hessian *h;
    chol *M;
    const double *z;
    int m;
    long *solves;
} refine_space;

/* r = P (b - H u). */
static void residual(const refine_space *s, const double *b, const double *u, double *r)
{
    energy_hessian_mul(s->h, u, r);
    for (int i = 0; i < s->h->n; i++)
        r[i] = b[i] - r[i];
    project(s->h->n / 2, s->z, s->m, r);
}

/* Iterative refinement of H u = b in the range of P (b in it), from u (in it): u += P M^-1 r,
 * r = P (b - H u), until the step is below tol |u|, the residual stops falling (by half a
 * step: what is left is rounding and the share of b along zero modes no search found) or
 * max_it steps. A mode of eigenvalue lambda converges as (shift / (lambda + shift))^k: for
 * the physical ones, far above the shift, a factor 1e2-1e4 a step. Unlike a CG on H, a zero
 * mode that no search found grows only by its share of b over the shift a step, never by
 * 1/eigenvalue. Returns the steps, or -1 on failure. */
static int refine_solve(const refine_space *s, const double *b, double *u, double tol,
                        int max_it, double *rel_res)
{
    const int n2 = s->h->n;
    double *r = malloc(sizeof(double) * 2 * (size_t)n2);
    if (!r)
        return -1;
    double *w = r + n2;
    int it = 0;
    residual(s, b, u, r);
    double rr = vec_dot(n2, r, r);
    while (it < max_it) {
        ++*s->solves;
        if (chol_solve(s->M, r, w) != 0) {
            it = -1;
            break;
        }
        project(n2 / 2, s->z, s->m, w);
        for (int i = 0; i < n2; i++)
            u[i] += w[i];
        residual(s, b, u, r);
        it++;
        double rr1 = vec_dot(n2, r, r);
        int stalled = !(rr1 < 0.25 * rr);
        rr = rr1;
        if (stalled || !(vec_dot(n2, w, w) > tol * tol * vec_dot(n2, u, u)))
            break;
    }
    double bb = vec_dot(n2, b, b);
    *rel_res = bb > 0 ? sqrt(rr / bb) : 0;
    free(r);
    return it;
}

double measure_null_threshold(const net *n, double dmax)
{
    double r = n->kappa > 0 ? MEASURE_NULL_TAU * (n->kappa / n->mu) : MEASURE_NULL_TOL0;
    return fmax(r, MEASURE_NULL_FLOOR) * dmax;
}

int measure_linear_check(double kappa, int W, double ftol, char *err, size_t errlen)
{
    const double kmin = MEASURE_KAPPA_MIN * fmax(1, (W / 64.0) * (W / 64.0));
    if (kappa == 0 && ftol > MEASURE_FTOL_FLOPPY)
        return err_set(err, errlen,
                       "kappa 0 needs ftol <= %g for the linear response (got ftol %g: the "
                       "residual forces of a floppy network then set G)",
                       MEASURE_FTOL_FLOPPY, ftol);
    if (kappa > 0 && kappa < kmin)
        return err_set(err, errlen,
                       "kappa %g: the linear response resolves kappa >= %g at W = %d (below it "
                       "the softest bending modes reach the rounding floor of H; G / kappa is "
                       "constant there)",
                       kappa, kmin, W);
    if (kappa > 0 && ftol > MEASURE_FTOL_PER_KAPPA * kappa * (1 + 1e-9))
        return err_set(err, errlen,
                       "kappa %g needs ftol <= %g for the linear response (got ftol %g: the "
                       "residual forces then compete with the bending forces)",
                       kappa, MEASURE_FTOL_PER_KAPPA * kappa, ftol);
    return 0;
}

/* Factors H + shift I (pinned) with the shift at the null threshold t, or larger where H has
 * negative curvature beyond it (a state that is no minimum). Returns chol_factor's status. */
static int factor_shifted(chol *c, const energy_hessian *h, double t, double dmax, double *shift)
{
    int st = 1;
    for (*shift = t; st == 1 && *shift < dmax; *shift *= 10)
        if ((st = chol_factor(c, h->val, *shift)) != 1)
            break;
    return st;
}

/* The null directions known so far: the two translations, then m zero modes (n2 entries
 * each, orthonormal), in one array that grows. */
typedef struct {
    double *q;
    int m;
} null_basis;

static int null_basis_init(null_basis *nb, int n2)
{
    nb->m = 0;
    nb->q = calloc(2 * (size_t)n2, sizeof(double));
    if (!nb->q)
        return -1;
    for (int i = 0; i < n2 / 2; i++)
        nb->q[2 * i] = nb->q[n2 + 2 * i + 1] = 1 / sqrt(n2 / 2.0);
    return 0;
}

/* Adds the zero modes that x reaches beyond those known (nullspace.h with the pinned factor
 * c of H + shift I: for a vector orthogonal to the translations its solve is (H + shift)^-1
 * of it plus a translation, so the modes are those of the full H, as the pseudo-inverse
 * needs). Returns how many it added, or -1 on failure. */
static int null_basis_grow(null_basis *nb, const energy_hessian *h, chol *c, const double *x,
                           double t, long *solves)
{
    const int n2 = h->n;
    double *z = NULL;
    int m = 0;
    if (nullspace_find(n2, full_mul, (void *)h, c, x, nb->q, 2 + nb->m, t, &z, &m, solves) != 0)
        return -1;
    if (m == 0)
        return 0;
    double *q = realloc(nb->q, sizeof(double) * (size_t)(2 + nb->m + m) * n2);
    if (!q) {
        free(z);
        return -1;
    }
    memcpy(q + (size_t)(2 + nb->m) * n2, z, sizeof(double) * (size_t)m * n2);
    free(z);
    nb->q = q;
    nb->m += m;
    return m;
}

/* The minimum-norm response u = -H^+ E_ug (orthogonal to the translations and the zero
 * modes) with c factored at the null threshold t, and K from it. A zero mode matters where
 * it is in E_ug (K, u) or in u: the modes are searched from E_ug, which is then projected,
 * solved and refined, and from that u, which is then projected. u: 2 n_nodes entries. */
static int linear_solve(const net *n, const energy_hessian *h, chol *c, double t, double *u,
                        measure_linear_info *info)
{
    const int N = n->n_nodes, n2 = h->n;
    null_basis nb;
    double *b = malloc(sizeof(double) * n2);
    if (!b || null_basis_init(&nb, n2) != 0) {
        free(b);
        return -1;
    }
    for (int i = 0; i < n2; i++)
        b[i] = -h->e_ug[i];
    project(N, NULL, 0, b);
    int rc = null_basis_grow(&nb, h, c, b, t, &info->solves) < 0 ? -1 : 0;
    if (rc == 0) {
        project(N, nb.q + 2 * (size_t)n2, nb.m, b);
        rc = chol_solve(c, b, u);
        info->solves++;
    }
    if (rc == 0) {
        project(N, nb.q + 2 * (size_t)n2, nb.m, u);
        const refine_space s = {h, c, nb.q + 2 * (size_t)n2, nb.m, &info->solves};
        info->refinements = refine_solve(&s, b, u, MEASURE_REFINE_TOL, MEASURE_REFINE_MAX,
                                         &info->residual);
        rc = info->refinements < 0 ? -1 : 0;
    }
    if (rc == 0 && (rc = null_basis_grow(&nb, h, c, u, t, &info->solves) < 0 ? -1 : 0) == 0)
        project(N, nb.q + 2 * (size_t)n2, nb.m, u);
    info->coupled_modes = nb.m;
    info->K = (h->e_gg + vec_dot(n2, h->e_ug, u)) / net_area(n);
    free(nb.q);
    free(b);
    return rc;
}

int measure_linear(const net *n, const double *pos, double gamma, measure_linear_info *info,
                   double *du_dgamma, char *err, size_t errlen)
{
    const int N = n->n_nodes, n2 = 2 * N;
    memset(info, 0, sizeof *info);
    const int p0 = pinned_node(n);
    int pin[2] = {2 * p0, 2 * p0 + 1};
    energy_hessian *h = energy_hessian_alloc(n);
    double *u = malloc(sizeof(double) * (size_t)n2);
    chol *c = h ? chol_alloc(h->n, h->row_ptr, h->col, pin, 2) : NULL;
    int rc = -1;
    if (!h || !u || !c) {
        err_set(err, errlen, "linear response: out of memory (%d nodes)", N);
        goto done;
    }
    energy_hessian_eval(n, pos, gamma, h);
    const double dmax = csr_max_diagonal(h->n, h->row_ptr, h->col, h->val);
    const double t = measure_null_threshold(n, dmax);
    info->threshold = t;
    info->null_modes = chol_count_below(c, h->val, t);
    if (info->null_modes < 0) {
        err_set(err, errlen, "linear response: counting the zero modes failed");
        goto done;
    }
    int st = factor_shifted(c, h, t, dmax, &info->shift);
    if (st != 0) {
        err_set(err, errlen, "linear response: factorization failed (status %d)", st);
        goto done;
    }
    if (linear_solve(n, h, c, t, u, info) != 0) {
        err_set(err, errlen, "linear response: out of memory");
        goto done;
    }
    if (du_dgamma)
        memcpy(du_dgamma, u, sizeof(double) * n2);
    rc = 0;
done:
    chol_free(c);
    energy_hessian_free(h);
    free(u);
    return rc;
}

double measure_nonaffinity(const net *n, const double *pos, const double *v, double *field)
{
    double mx = 0, my = 0;
    int nc = 0;
    for (int i = 0; i < n->n_nodes; i++)
        if (n->is_crosslink[i]) {
            mx += v[2 * i] - pos[2 * i + 1];
            my += v[2 * i + 1];
            nc++;
        }
    if (nc == 0)
        return NAN;
    mx /= nc;
    my /= nc;
    double s = 0;
    int k = 0;
    for (int i = 0; i < n->n_nodes; i++)
        if (n->is_crosslink[i]) {
            double dx = v[2 * i] - pos[2 * i + 1] - mx, dy = v[2 * i + 1] - my;
            s += dx * dx + dy * dy;
            if (field) {
                field[4 * k] = pos[2 * i];
                field[4 * k + 1] = pos[2 * i + 1];
                field[4 * k + 2] = dx;
                field[4 * k + 3] = dy;
            }
            k++;
        }
    return s / nc;
}

void measure_affine(double Q, double gamma, double *e_per_area, double *sigma, double *K)
{
    /* Per direction theta: lambda = sqrt(1 + 2 g s c + g^2 s^2), lambda' = (s c + g s^2)/
     * lambda, lambda'' = (s^2 - lambda'^2)/lambda; E/A = C sum (lambda - 1)^2. */
    const double C = 0.5 * (2 / sqrt(3.0)) * (1 - Q);
    double e = 0, d1 = 0, d2 = 0;
    for (int k = 0; k < 3; k++) {
        double th = k * M_PI / 3, s = sin(th), c = cos(th);
        double lam = sqrt(1 + 2 * gamma * s * c + gamma * gamma * s * s);
        double l1 = (s * c + gamma * s * s) / lam, l2 = (s * s - l1 * l1) / lam;
        e += (lam - 1) * (lam - 1);
        d1 += 2 * (lam - 1) * l1;
        d2 += 2 * (l1 * l1 + (lam - 1) * l2);
    }
    if (e_per_area)
        *e_per_area = C * e;
    if (sigma)
        *sigma = C * d1;
    if (K)
        *K = C * d2;
}

double measure_sigma_c(int n, const double *sigma, const double *K, double c, double G0)
{
    const double target = c * G0;
    if (!(target > 0))
        return NAN;
    for (int i = 0; i < n; i++) {
        if (!(K[i] >= target))
            continue;
        if (i == 0)
            return sigma[0] > 0 ? sigma[0] : NAN;
        double s0 = sigma[i - 1], s1 = sigma[i], k0 = K[i - 1], k1 = K[i];
        if (!(s0 > 0 && s1 > 0 && k0 > 0 && k1 > 0) || k1 == k0)
            return s1 > 0 ? s1 : NAN;
        double t = (log(target) - log(k0)) / (log(k1) - log(k0));
        return exp(log(s0) + t * (log(s1) - log(s0)));
    }
    return NAN;
}
