/* realize_check.c - the one check of a realization's parameters (realize_params_check,
 * realize.h), beside net_params_check: the job loader, `realize`, `draw`, the fuzz targets and
 * realize_run itself all ask it, so they accept exactly the same parameters. */
#include <math.h>

#include "err.h"
#include "measure.h"
#include "realize.h"
#include "relax.h"

/* The ramp's own checks (with MEASURE_RAMP). */
static int ramp_check(const realize_params *p, char *err, size_t errlen)
{
    if (p->ramp_steps < REALIZE_RAMP_MIN_STEPS || p->ramp_steps > REALIZE_RAMP_MAX_STEPS)
        err_set(err, errlen, "ramp: steps = %d is out of range (%d <= steps <= %d)", p->ramp_steps,
                REALIZE_RAMP_MIN_STEPS, REALIZE_RAMP_MAX_STEPS);
    else if (!(p->ramp_min >= 0) || !isfinite(p->ramp_min))
        err_set(err, errlen, "ramp: min must be >= 0 (got %g)", p->ramp_min);
    else if (p->ramp_log && !(p->ramp_min > 0))
        err_set(err, errlen, "ramp: min must be > 0 with log spacing");
    else if (!(p->ramp_max > p->ramp_min) || !isfinite(p->ramp_max))
        err_set(err, errlen, "ramp: max must be larger than min (got min %g, max %g)", p->ramp_min,
                p->ramp_max);
    else if (!(p->sigma_c_factor > 1) || !isfinite(p->sigma_c_factor))
        err_set(err, errlen, "sigma_c_factor: %g is out of range (> 1)", p->sigma_c_factor);
    else
        return 0;
    return -1;
}

int realize_params_check(const realize_params *p, char *err, size_t errlen)
{
    if (net_params_check(&p->net, err, errlen) != 0)
        return -1;
    if (!relax_method_find(p->method))
        err_set(err, errlen, "method must be one of %s (got '%.15s')", relax_method_names(),
                p->method);
    else if (p->fallback != 0 && p->fallback != 1)
        err_set(err, errlen, "fallback: %d is out of range (1: newton, 0: none)", p->fallback);
    else if (!isfinite(p->gamma))
        err_set(err, errlen, "gamma: %g is not a finite strain", p->gamma);
    else if (!(p->ftol > 0) || !isfinite(p->ftol))
        err_set(err, errlen, "ftol: %g is out of range (ftol > 0)", p->ftol);
    else if (!(p->g_rtol >= 0 && p->g_rtol < 1))
        err_set(err, errlen, "g_rtol: %g is out of range (0 <= g_rtol < 1; 0: off)", p->g_rtol);
    else if (!(p->perturb >= 0 && p->perturb <= REALIZE_MAX_PERTURB))
        err_set(err, errlen, "perturb: %g is out of range (0 <= perturb <= %g, in l0)", p->perturb,
                REALIZE_MAX_PERTURB);
    else if (p->max_iter < 0)
        err_set(err, errlen, "max_iter: %d is out of range (>= 0; 0 means the method's default)",
                p->max_iter);
    else if (!(p->max_seconds >= 0) || isnan(p->max_seconds))
        err_set(err, errlen, "max_seconds: %g is out of range (>= 0; 0 means none)",
                p->max_seconds);
    else if (!(p->fd_dgamma >= 0) || !isfinite(p->fd_dgamma))
        err_set(err, errlen, "fd_dgamma: %g is out of range (>= 0; 0 skips G_fd)", p->fd_dgamma);
    else if ((p->measure & (MEASURE_LINEAR | MEASURE_RAMP | MEASURE_NONAFFINE)) &&
             measure_linear_check(p->net.kappa, p->net.W, p->ftol, err, errlen) != 0)
        return -1;
    else
        return (p->measure & MEASURE_RAMP) ? ramp_check(p, err, errlen) : 0;
    return -1;
}
