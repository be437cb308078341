/* measure.c - exact linear response, non-affinity, affine reference and sigma_c.
 *
 * Linear response solves H v = -E_ug. H is singular (the two translations, and possibly
 * floppy modes): one crosslink node is held fixed, which removes the translations, and the
 * reduced system is factored by CHOLMOD. If that matrix is not positive definite (floppy
 * modes, or a state that is not a minimum) a small diagonal shift makes it so, and the shifted
 * factor then only preconditions a CG on the unshifted system. The pinned solution differs
 * from the minimum-norm one by a translation, and by whatever the solve put along the other
 * zero modes (mechanisms: a factor of a singular matrix has a tiny pivot, and v a huge
 * component along the mode); both are projected out at the end (null_modes_remove). */
#include "measure.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chol.h"
#include "nullspace.h"
#include "vec.h"

/* y = H x with the pinned rows and columns removed (x and y zero there). */
static void reduced_mul(const energy_hessian *h, const int *pin, double *x, double *y)
{
    x[pin[0]] = x[pin[1]] = 0;
    energy_hessian_mul(h, x, y);
    y[pin[0]] = y[pin[1]] = 0;
}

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

int measure_is_minimum(const net *n, const double *pos, double gamma, double tol)
{
    const int p0 = pinned_node(n);
    int pin[2] = {2 * p0, 2 * p0 + 1};
    energy_hessian *h = energy_hessian_alloc(n);
    chol *c = h ? chol_alloc(h->n, h->row_ptr, h->col, pin, 2) : NULL;
    int rc = -1;
    if (h && c) {
        energy_hessian_eval(n, pos, gamma, h);
        int st = chol_factor(c, h->val, tol);
        rc = st == 0 ? 1 : st == 1 ? 0 : -1;
    }
    chol_free(c);
    energy_hessian_free(h);
    return rc;
}

/* The numerical null space of H beyond the translations: Ritz vectors with |Rayleigh quotient|
 * below MEASURE_NULL_TOL * (max diagonal of H, 6.0 at n_sub = 2). The number comes from the low end
 * of the spectrum (64 Ritz values, block inverse iteration) at W = 64, Q = 1/4, trust,
 * ftol 1e-8, relative to that diagonal: the zero modes (free hinges, mechanisms, some a
 * little stiffened by the residual forces) lie below 2e-13 to 3e-11 (below 2e-16 for most
 * of them at ftol 1e-12), the softest physical modes above 1.4e-8 at kappa = 1e-3 and
 * 1.4e-10 at kappa = 1e-5 (they soften as kappa, and with W). Two modes of seed
 * 8491439254375995328 at 3e-13, which stay there at ftol 1e-12 and couple to the shear
 * (z . E_ug ~ 1e-7), are such mechanisms: along them v was 2e4 to 7e4 per unit strain. */
#define MEASURE_NULL_TOL 1e-11

/* The zero modes beyond the translations (nullspace.h with the pinned factor c: for a
 * vector orthogonal to the translations its solve is H^+ of it plus a translation, so the
 * modes are those of the full H, as the pseudo-inverse needs). z (m of them, malloc'd): they
 * are orthonormal and orthogonal to the translations. Returns 0, or -1 out of memory. */
static int null_modes_find(const energy_hessian *h, chol *c, const double *v, double tol,
                           double **z, int *m)
{
    const int n2 = h->n;
    double *t = calloc(2 * (size_t)n2, sizeof(double));
    if (!t)
        return -1;
    for (int i = 0; i < n2 / 2; i++)
        t[2 * i] = t[n2 + 2 * i + 1] = 1 / sqrt(n2 / 2.0);
    int rc = nullspace_find(n2, full_mul, (void *)h, c, v, t, 2, tol, n2 / 4, z, m);
    free(t);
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

/* The space a CG of the linear response works in: the pinned one (pin: the two fixed dofs,
 * zero there) or, with pin NULL, the range of P (orthogonal to the translations and the m
 * null modes z). M is the pinned, perhaps shifted, factor. */
typedef struct {
    const energy_hessian *h;
    chol *M;
    const int *pin;
    const double *z;
    int m;
} cg_space;

static void cg_restrict(const cg_space *s, double *x)
{
    if (s->pin)
        x[s->pin[0]] = x[s->pin[1]] = 0;
    else
        project(s->h->n / 2, s->z, s->m, x);
}

static void cg_mul(const cg_space *s, double *x, double *y)
{
    if (s->pin)
        reduced_mul(s->h, s->pin, x, y);
    else
        energy_hessian_mul(s->h, x, y);
}

static void cg_precondition(const cg_space *s, const double *r, double *w)
{
    chol_solve(s->M, r, w);
    cg_restrict(s, w);
}

/* Preconditioned CG on H u = b in the space s (b in it), from u (in it). Pinned, with M the
 * unshifted factor and u = M^-1 b, u is already the solution and CG only confirms it; with
 * a shifted factor M preconditions the unshifted system. On the range of P, H is positive
 * definite and M^-1 is H^+ up to the shift, so the deflated CG converges in a few iterations
 * even where the pinned one had to stop (p . H p <= 0 along a null direction of a shifted
 * factor). Returns the iterations, or -1 out of memory. */
static int cg_solve(const cg_space *s, const double *b, double *u, double tol, int max_it,
                    double *rel_res)
{
    const int n2 = s->h->n;
    double *r = malloc(sizeof(double) * 4 * (size_t)n2);
    if (!r)
        return -1;
    double *w = r + n2, *p = r + 2 * n2, *q = r + 3 * n2;
    cg_mul(s, u, q);
    for (int i = 0; i < n2; i++)
        r[i] = b[i] - q[i];
    cg_restrict(s, r);
    cg_precondition(s, r, w);
    memcpy(p, w, sizeof(double) * n2);
    double bn = sqrt(vec_dot(n2, b, b)), rw = vec_dot(n2, r, w), rn = sqrt(vec_dot(n2, r, r));
    int it = 0;
    while (rn > tol * bn && it < max_it) {
        cg_mul(s, p, q);
        cg_restrict(s, q);
        double pq = vec_dot(n2, p, q);
        if (!(pq > 0))
            break; /* not positive on p: the state is not a minimum; keep what we have */
        double a = rw / pq;
        for (int i = 0; i < n2; i++) {
            u[i] += a * p[i];
            r[i] -= a * q[i];
        }
        cg_precondition(s, r, w);
        double rw1 = vec_dot(n2, r, w);
        for (int i = 0; i < n2; i++)
            p[i] = w[i] + (rw1 / rw) * p[i];
        rw = rw1;
        rn = sqrt(vec_dot(n2, r, r));
        it++;
    }
    *rel_res = bn > 0 ? rn / bn : 0;
    free(r);
    return it;
}

int measure_linear(const net *n, const double *pos, double gamma, measure_linear_info *info,
                   double *du_dgamma, char *err, size_t errlen)
{
    const int N = n->n_nodes, n2 = 2 * N;
    memset(info, 0, sizeof *info);
    const int p0 = pinned_node(n);
    int pin[2] = {2 * p0, 2 * p0 + 1};
    energy_hessian *h = energy_hessian_alloc(n);
    double *b = malloc(sizeof(double) * 2 * (size_t)n2);
    chol *c = h ? chol_alloc(h->n, h->row_ptr, h->col, pin, 2) : NULL;
    if (!h || !b || !c) {
        snprintf(err, errlen, "linear response: out of memory (%d nodes)", N);
        goto fail;
    }
    double *v = b + n2;
    energy_hessian_eval(n, pos, gamma, h);
    const double dmax = csr_max_diagonal(h->n, h->row_ptr, h->col, h->val);
    int st = chol_factor(c, h->val, 0.0);
    for (double shift = 1e-13 * dmax; st == 1 && shift < dmax; shift *= 10) {
        st = chol_factor(c, h->val, shift);
        info->shift = shift;
    }
    if (st != 0) {
        snprintf(err, errlen, "linear response: factorization failed (status %d)", st);
        goto fail;
    }
    for (int i = 0; i < n2; i++)
        b[i] = -h->e_ug[i];
    b[pin[0]] = b[pin[1]] = 0;
    chol_solve(c, b, v);
    const cg_space pinned = {h, c, pin, NULL, 0};
    int it = cg_solve(&pinned, b, v, 1e-12, 2000, &info->residual);
    if (it < 0) {
        snprintf(err, errlen, "linear response: out of memory");
        goto fail;
    }
    info->cg_iterations = it;
    double *z = NULL;
    if (null_modes_find(h, c, v, MEASURE_NULL_TOL * dmax, &z, &info->null_modes) != 0) {
        snprintf(err, errlen, "linear response: out of memory for the null space");
        goto fail;
    }
    if (info->null_modes > 0) {
        /* v's null components cost no energy but are no response: the minimum-norm solution
         * is P v, refined on the range of P; K from it. (b holds 2 n2 entries, v the second
         * half; the first is free now.) */
        double *u = b, *rhs = v; /* u = P v; v is not needed after, so it holds P b */
        memcpy(u, v, sizeof(double) * n2);
        project(N, z, info->null_modes, u);
        for (int i = 0; i < n2; i++)
            rhs[i] = -h->e_ug[i];
        project(N, z, info->null_modes, rhs);
        const cg_space deflated = {h, c, NULL, z, info->null_modes};
        it = cg_solve(&deflated, rhs, u, 1e-12, 2000, &info->residual);
        free(z);
        if (it < 0) {
            snprintf(err, errlen, "linear response: out of memory");
            goto fail;
        }
        info->cg_iterations += it;
        info->K = (h->e_gg + vec_dot(n2, h->e_ug, b)) / net_area(n);
        if (du_dgamma)
            memcpy(du_dgamma, b, sizeof(double) * n2);
    } else {
        info->K = (h->e_gg + vec_dot(n2, h->e_ug, v)) / net_area(n);
    }
    if (du_dgamma && info->null_modes == 0) {
        memcpy(du_dgamma, v, sizeof(double) * n2);
        project(N, NULL, 0, du_dgamma); /* the translation of the pinned solution */
    }
    chol_free(c);
    energy_hessian_free(h);
    free(b);
    return 0;
fail:
    chol_free(c);
    energy_hessian_free(h);
    free(b);
    return -1;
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
