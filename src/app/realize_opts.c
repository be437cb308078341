/* realize_opts.c - the option table of one realization (realize_opts.h) and the checks of its
 * values, shared by `motornet realize` and `motornet draw` (the parser is cli_opts.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "err.h"
#include "names.h"
#include "realize_opts.h"
#include "relax.h"

/* "linear,ramp" -> MEASURE_* flags. */
static int parse_measure(const char *text, unsigned *out)
{
    unsigned m = 0;
    char buf[128], *save;
    snprintf(buf, sizeof buf, "%s", text);
    /* strtok_r: the library runs realizations on several threads at once (api.c) */
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        int k = 0;
        while (k < MEASURE_N_SINGLE && strcmp(tok, measure_names[k]))
            k++;
        if (k < MEASURE_N_SINGLE)
            m |= measure_flags[k];
        else if (strcmp(tok, "none"))
            return -1;
    }
    *out = m;
    return 0;
}

/* GMIN:GMAX:STEPS[:log|lin], the syntax only (realize_params_check checks the values). */
static int parse_ramp(const char *text, realize_params *p)
{
    char buf[128], *parts[4] = {0}, *save;
    int k = 0;
    snprintf(buf, sizeof buf, "%s", text);
    for (char *tok = strtok_r(buf, ":", &save); tok && k < 4; tok = strtok_r(NULL, ":", &save))
        parts[k++] = tok;
    double steps;
    if (k < 3 || opts_parse_double(parts[0], &p->ramp_min) ||
        opts_parse_double(parts[1], &p->ramp_max) || opts_parse_double(parts[2], &steps) ||
        steps != floor(steps) || fabs(steps) > 1e9)
        return -1;
    p->ramp_steps = (int)steps;
    p->ramp_log = 1;
    if (k == 4) {
        if (!strcmp(parts[3], "lin"))
            p->ramp_log = 0;
        else if (strcmp(parts[3], "log"))
            return -1;
    }
    return 0; /* the values are checked by realize_params_check */
}

void realize_opts_init(realize_opts *o)
{
    memset(o, 0, sizeof *o);
    realize_params_default(&o->p);
    snprintf(o->default_method, sizeof o->default_method, "%s", o->p.method);
    o->motor = motor_name(MOTOR_DIPOLE);
    o->motor_span = span_name(MOTOR_SPAN_STRAND);
    o->method = o->default_method;
}

int realize_opts_table(realize_opts *o, opt *tab)
{
    realize_params *p = &o->p;
    const opt rows[] = {
        {"--W", OPT_INT, &p->net.W, "lattice side (even, >= 8)", NULL, NULL},
        {"--Q", OPT_DOUBLE, &p->net.Q, "dilution probability, 0 <= Q < 1", NULL, NULL},
        {"--kappa", OPT_DOUBLE, &p->net.kappa, "bending rigidity (mu l0^2)", NULL, NULL},
        {"--seed", OPT_U64, &p->net.seed, "seed of the realization's RNG stream", NULL, NULL},
        {"--rho-m", OPT_DOUBLE, &p->net.rho_m, "motors per unit area (l0^-2)", NULL, NULL},
        {"--f0", OPT_DOUBLE, &p->net.f0, "force per motor (mu), 0 <= f0 <= 1", NULL, NULL},
        {"--motor", OPT_TEXT, &o->motor, "motor model: dipole | restlength", NULL, NULL},
        {"--motor-span", OPT_TEXT, &o->motor_span,
         "motor span: segment (one lattice segment) | strand (consecutive crosslinks)", NULL, NULL},
        {"--motor-eps", OPT_DOUBLE, &p->net.motor_eps, "dipole regularization eps (l0)", NULL,
         NULL},
        {"--subdiv", OPT_INT, &p->net.n_sub, "bonds per lattice segment (n_sub)", NULL, NULL},
        {"--gamma", OPT_DOUBLE, &p->gamma, "shear strain of the state", NULL, NULL},
        {"--perturb", OPT_DOUBLE, &p->perturb, "symmetry-breaking amplitude (l0)", NULL, NULL},
        {"--no-relax", OPT_FLAG, &o->no_relax, "evaluate the perturbed affine state only", NULL,
         NULL},
        {"--measure", OPT_TEXT, &o->measure,
         "none | linear,ramp,nonaffine, comma-separated (linear; none with --no-relax)", NULL,
         NULL},
        {"--method", OPT_TEXT, &o->method, "relaxer (see motornet realize --help)", NULL, NULL},
        {"--fallback", OPT_TEXT, &o->fallback,
         "newton | none: a relaxation by another method stopped on its budget goes on with newton",
         NULL, "newton"},
        {"--ftol", OPT_DOUBLE, &p->ftol, "max force per node at convergence (mu)", NULL, NULL},
        {"--g-rtol", OPT_DOUBLE, &p->g_rtol,
         "stop relaxing where G agrees within this relative change between tolerances 1e-6, "
         "1e-7, ... ftol (0: relax to ftol)",
         NULL, NULL},
        {"--max-iter", OPT_INT, &p->max_iter, "iteration cap per relaxation (0: method default)",
         NULL, NULL},
        {"--max-seconds", OPT_DOUBLE, &p->max_seconds, "time budget of the realization (0: none)",
         NULL, NULL},
        {"--ramp", OPT_TEXT, &o->ramp, "GMIN:GMAX:STEPS[:log|lin] (default 1e-3:1:20:log)", NULL,
         NULL},
        {"--sigma-c-factor", OPT_DOUBLE, &p->sigma_c_factor, "c in K(sigma_c) = c G0", NULL, NULL},
        {"--fd-dgamma", OPT_DOUBLE, &p->fd_dgamma, "strain step of G_fd (0: skip G_fd)", NULL,
         NULL},
    };
    const int n = (int)(sizeof rows / sizeof rows[0]);
    memcpy(tab, rows, sizeof rows);
    return n;
}

int realize_opts_resolve(realize_opts *o, const char *default_measure, char *err, size_t errlen)
{
    realize_params *p = &o->p;
    if (motor_find(o->motor, &p->net.motor))
        return err_set(err, errlen, "--motor must be dipole or restlength (got '%s')", o->motor);
    if (span_find(o->motor_span, &p->net.span) != 0)
        return err_set(err, errlen, "--motor-span must be segment or strand (got '%s')",
                       o->motor_span);
    /* Measurements of an unrelaxed state mean nothing, so --no-relax measures none unless
     * asked to. */
    const char *measure = o->measure ? o->measure : o->no_relax ? "none" : default_measure;
    if (parse_measure(measure, &p->measure) != 0)
        return err_set(err, errlen, "--measure: unknown measurement in '%s'", measure);
    if (o->ramp) {
        if (parse_ramp(o->ramp, p) != 0)
            return err_set(err, errlen,
                           "--ramp: want GMIN:GMAX:STEPS[:log|lin] (numbers, STEPS a whole one), "
                           "got '%s'",
                           o->ramp);
        p->measure |= MEASURE_RAMP;
    }
    if (strlen(o->method) >= sizeof p->method || !relax_method_find(o->method))
        return err_set(err, errlen, "--method must be one of %s (got '%s')", relax_method_names(),
                       o->method);
    snprintf(p->method, sizeof p->method, "%s", o->method);
    if (o->fallback && fallback_find(o->fallback, &p->fallback) != 0)
        return err_set(err, errlen, "--fallback must be newton or none (got '%s')", o->fallback);
    p->relax = !o->no_relax;
    return realize_params_check(p, err, errlen);
}

int realize_opts_finish(realize_opts *o, const char *cmd, const char *default_measure)
{
    char err[512];
    if (realize_opts_resolve(o, default_measure, err, sizeof err) != 0) {
        cli_error(cmd, "%s", err);
        return 2;
    }
    return 0;
}
