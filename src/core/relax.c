/* relax.c - the relaxer interface: the method table (one line per method), lookup by name,
 * the shared input checks and the max-force norm used by every stop rule. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "relax.h"
#include "relax_impl.h"

/* The methods, one line each: name, run function, default iteration cap (the cap a caller
 * uses when it has none of its own: a Newton-type iteration costs a factorization, a
 * gradient one an evaluation, so their caps differ by 100x). */
#define RELAX_METHODS(X)                                                                           \
    X("cg", relax_cg_run, 500000)                                                                  \
    X("fire", relax_fire_run, 500000)                                                              \
    X("gsl-cg", relax_gsl_cg_run, 500000)                                                          \
    X("gsl-bfgs2", relax_gsl_bfgs2_run, 500000)                                                    \
    X("newton", relax_newton_run, 5000)                                                            \
    X("trust", relax_trust_run, 5000)

#define AS_ENTRY(name, run, cap) {name, run, cap},
#define AS_NAME(name, run, cap) ", " name
static const relax_method methods[] = {RELAX_METHODS(AS_ENTRY)};
static const char method_names[] = RELAX_METHODS(AS_NAME); /* ", cg, fire, ..." */
#define N_METHODS (sizeof methods / sizeof methods[0])

const relax_method *relax_method_find(const char *name)
{
    if (!name)
        return NULL;
    for (size_t i = 0; i < N_METHODS; i++)
        if (strcmp(methods[i].name, name) == 0)
            return &methods[i];
    return NULL;
}

const char *relax_method_names(void)
{
    return method_names + 2; /* past the leading ", " */
}

relax_status relax_begin(const relax_problem *p, const relax_settings *s, const double *x,
                         relax_report *r)
{
    r->status = RELAX_BAD_INPUT;
    r->iterations = r->evaluations = 0;
    r->energy = r->max_force = NAN;
    if (!p || !s || !x || !p->fdf || p->n <= 0 || s->max_iter <= 0 || !(s->ftol >= 0) ||
        isnan(s->max_seconds))
        return RELAX_BAD_INPUT;
    for (int i = 0; i < p->n; i++)
        if (!isfinite(x[i]))
            return RELAX_BAD_INPUT;
    return RELAX_CONTINUE;
}

relax_status relax_run(const char *method, const relax_problem *p, const relax_settings *s,
                       double *x, relax_report *r)
{
    const relax_method *m = relax_method_find(method);
    if (!m) {
        r->status = RELAX_BAD_INPUT;
        r->iterations = r->evaluations = 0;
        r->energy = r->max_force = NAN;
        return RELAX_BAD_INPUT;
    }
    return m->run(p, s, x, r);
}

double relax_max_force(int n, const double *g)
{
    double m = 0;
    for (int i = 0; i + 1 < n; i += 2) {
        double f = sqrt(g[i] * g[i] + g[i + 1] * g[i + 1]);
        if (isnan(f)) /* a NaN must show, not be skipped by the comparison */
            return f;
        if (f > m)
            m = f;
    }
    if (n % 2) /* a trailing odd component is its own block */
        m = isnan(g[n - 1]) || fabs(g[n - 1]) > m ? fabs(g[n - 1]) : m;
    return m;
}

const char *relax_status_name(relax_status s)
{
    switch (s) {
    case RELAX_CONVERGED:
        return "converged";
    case RELAX_CONTINUE:
        return "continue";
    case RELAX_MAX_ITER:
        return "max_iter";
    case RELAX_TIMEOUT:
        return "timeout";
    case RELAX_NO_PROGRESS:
        return "no_progress";
    case RELAX_NOT_FINITE:
        return "not_finite";
    case RELAX_NO_MEMORY:
        return "no_memory";
    case RELAX_BAD_INPUT:
        return "bad_input";
    }
    return "unknown";
}
