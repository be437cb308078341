/* linesearch.c - Hager & Zhang's line search (SIAM J. Optim. 16 (2005) 170; ACM TOMS 32
 * (2006) 113, "CG_DESCENT"): bracket, then secant^2 steps with a bisection safeguard. Its
 * decisions use the sign of phi' and a slackened energy test, so it keeps working when
 * energy differences are at rounding level. Points with NaN/inf count as "too far". */
#include <float.h>
#include <math.h>

#include "linesearch.h"

#define THETA 0.5  /* bisection point in the U3 step */
#define GAMMA 0.66 /* secant^2 must shrink the bracket by this, else bisect */
#define RHO 5.0    /* largest expansion factor while bracketing */

typedef struct {
    double a, f, d; /* alpha, phi(alpha), phi'(alpha) */
} point;

typedef struct {
    linesearch_fn fn;
    void *ctx;
    const linesearch_params *prm;
    double phi0, dphi0, fbound; /* fbound: the approximate-decrease ceiling */
    int evals, finite;
    int done, have_best;
    point hit, best;
    double last;
} search;

/* Evaluates phi at c. Returns 1 when the search must stop: a Wolfe point was found or the
 * budget is spent. */
static int probe(search *L, double c, point *p)
{
    double d = NAN;
    double f = L->fn(L->ctx, c, &d);
    L->evals++;
    L->last = c;
    if (!isfinite(f) || !isfinite(d)) {
        f = INFINITY; /* fails every "f <=" test below, so the step shrinks */
        d = NAN;      /* fails every "d >=" test */
    } else {
        L->finite++;
    }
    p->a = c;
    p->f = f;
    p->d = d;
    double ad0 = fabs(L->dphi0);
    int curv = fabs(d) <= L->prm->c2 * ad0;
    int exact = f - L->phi0 <= L->prm->c1 * c * L->dphi0;
    /* HZ's approximate Wolfe: the decrease implied by phi' (valid for a locally quadratic
     * phi) and an energy no higher than phi(0) + eps |phi(0)|. */
    int approx = d <= (1 - 2 * L->prm->c1) * ad0 && f <= L->fbound;
    if (curv && (exact || approx)) {
        L->hit = *p;
        L->done = 1;
        return 1;
    }
    if (f <= L->fbound && (!L->have_best || f < L->best.f)) {
        L->best = *p;
        L->have_best = 1;
    }
    return L->evals >= L->prm->max_eval;
}

/* HZ's U3: [a, bh] with phi'(a) < 0 and bh too high; bisect until the right end has
 * phi' >= 0. */
static int shrink(search *L, point *a, point *b, point bh)
{
    point ah = *a;
    for (;;) {
        if (bh.a - ah.a <= DBL_EPSILON * bh.a)
            return 1; /* nothing left between them */
        point d;
        if (probe(L, ah.a + THETA * (bh.a - ah.a), &d))
            return 1;
        if (d.d >= 0) {
            *a = ah;
            *b = d;
            return 0;
        }
        if (d.f <= L->fbound)
            ah = d;
        else
            bh = d;
    }
}

/* HZ's update: narrows [a, b] with an evaluated point c. */
static int update(search *L, point *a, point *b, point c)
{
    if (!(c.a > a->a && c.a < b->a))
        return 0;
    if (c.d >= 0) {
        *b = c;
        return 0;
    }
    if (c.f <= L->fbound) {
        *a = c;
        return 0;
    }
    return shrink(L, a, b, c);
}

/* HZ's bracket: from c, expand until phi' >= 0 or the energy is too high. */
static int bracket(search *L, double c, point *a, point *b)
{
    point lo = {0, L->phi0, L->dphi0};
    for (;;) {
        point p;
        if (probe(L, c, &p))
            return 1;
        if (p.d >= 0) {
            *a = lo;
            *b = p;
            return 0;
        }
        if (!(p.f <= L->fbound)) {
            *a = lo;
            return shrink(L, a, b, p);
        }
        /* Still going down: extrapolate by the secant of phi' (exact on a quadratic),
         * kept between 1.1 c and RHO c so a bad secant neither stalls nor flies off. */
        double next = RHO * c;
        if (p.d > lo.d) {
            double s = p.a - p.d * (p.a - lo.a) / (p.d - lo.d);
            next = fmin(fmax(s, 1.1 * c), RHO * c);
        }
        lo = p;
        c = next;
    }
}

/* The zero of the linear interpolant of phi' through a and b. */
static double secant(point a, point b)
{
    return (a.a * b.d - b.a * a.d) / (b.d - a.d);
}

/* HZ's secant^2: a secant step, and a second one from the side it replaced. */
static int secant2(search *L, point *a, point *b)
{
    point A = *a, B = *b, c;
    double s = secant(*a, *b);
    if (!(s > a->a && s < b->a))
        return 0; /* rounding: the caller bisects instead */
    if (probe(L, s, &c) || update(L, &A, &B, c))
        return 1;
    double t = NAN;
    if (c.a == B.a)
        t = secant(*b, B);
    else if (c.a == A.a)
        t = secant(*a, A);
    if (t > A.a && t < B.a) {
        point cb;
        if (probe(L, t, &cb) || update(L, &A, &B, cb))
            return 1;
    }
    *a = A;
    *b = B;
    return 0;
}

linesearch_status linesearch_hz(linesearch_fn fn, void *ctx, double phi0, double dphi0,
                                double alpha0, const linesearch_params *prm, linesearch_result *out)
{
    out->alpha = 0;
    out->phi = phi0;
    out->dphi = dphi0;
    out->evaluations = 0;
    out->is_last = 0;
    if (!isfinite(phi0) || !(dphi0 < 0) || !isfinite(dphi0) || !(alpha0 > 0) || !isfinite(alpha0))
        return LINESEARCH_BAD_INPUT;

    search L = {fn, ctx, prm,       phi0,      dphi0, phi0 + prm->eps * fabs(phi0), 0, 0,
                0,  0,   {0, 0, 0}, {0, 0, 0}, 0};
    point a, b;
    int stop = bracket(&L, alpha0, &a, &b);
    while (!stop) {
        double w = b.a - a.a;
        if (w <= DBL_EPSILON * b.a)
            break;
        if ((stop = secant2(&L, &a, &b)))
            break;
        if (b.a - a.a > GAMMA * w) { /* secant^2 did not shrink enough: bisect */
            point c;
            stop = probe(&L, 0.5 * (a.a + b.a), &c) || update(&L, &a, &b, c);
        }
    }

    out->evaluations = L.evals;
    linesearch_status st;
    point p;
    if (L.done) {
        st = LINESEARCH_OK;
        p = L.hit;
    } else if (L.have_best) {
        st = LINESEARCH_NO_WOLFE;
        p = L.best;
    } else {
        return L.finite ? LINESEARCH_FAILED : LINESEARCH_NOT_FINITE;
    }
    out->alpha = p.a;
    out->phi = p.f;
    out->dphi = p.d;
    out->is_last = p.a == L.last;
    return st;
}
