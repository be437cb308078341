/* realize_opts.c - the option table of one realization (realize_opts.h): parsing, --help and
 * the checks, shared by `motornet realize` and `motornet draw`. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "realize_opts.h"
#include "relax.h"

/* Parses a finite double that fills the whole text. */
static int parse_double(const char *text, double *out)
{
    char *end;
    double v = strtod(text, &end);
    if (end == text || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

static int parse_opt(const opt *o, const char *text)
{
    double v;
    switch (o->kind) {
    case OPT_DOUBLE:
        return parse_double(text, o->target);
    case OPT_INT:
        if (parse_double(text, &v) || v != floor(v) || fabs(v) > 1e9)
            return -1;
        *(int *)o->target = (int)v;
        return 0;
    case OPT_U64: {
        char *end;
        if (!*text || *text == '-')
            return -1;
        unsigned long long u = strtoull(text, &end, 10);
        if (*end)
            return -1;
        *(uint64_t *)o->target = u;
        return 0;
    }
    case OPT_TEXT:
        *(const char **)o->target = text;
        return 0;
    case OPT_FLAG:
        *(int *)o->target = 1;
        return 0;
    }
    return -1;
}

static void print_default(FILE *f, const opt *o)
{
    switch (o->kind) {
    case OPT_DOUBLE:
        fprintf(f, "%g", *(double *)o->target);
        break;
    case OPT_INT:
        fprintf(f, "%d", *(int *)o->target);
        break;
    case OPT_U64:
        fprintf(f, "%llu", (unsigned long long)*(uint64_t *)o->target);
        break;
    case OPT_TEXT:
        fprintf(f, "%s", *(const char **)o->target ? *(const char **)o->target : "(none)");
        break;
    case OPT_FLAG:
        fprintf(f, "off");
        break;
    }
}

/* "linear,ramp" -> MEASURE_* flags. */
static int parse_measure(const char *text, unsigned *out)
{
    unsigned m = 0;
    char buf[128];
    snprintf(buf, sizeof buf, "%s", text);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        if (!strcmp(tok, "none"))
            continue;
        else if (!strcmp(tok, "linear"))
            m |= MEASURE_LINEAR;
        else if (!strcmp(tok, "ramp"))
            m |= MEASURE_RAMP;
        else if (!strcmp(tok, "nonaffine"))
            m |= MEASURE_NONAFFINE;
        else
            return -1;
    }
    *out = m;
    return 0;
}

/* GMIN:GMAX:STEPS[:log|lin] */
static int parse_ramp(const char *text, realize_params *p)
{
    char buf[128], *parts[4] = {0};
    int k = 0;
    snprintf(buf, sizeof buf, "%s", text);
    for (char *tok = strtok(buf, ":"); tok && k < 4; tok = strtok(NULL, ":"))
        parts[k++] = tok;
    double steps;
    if (k < 3 || parse_double(parts[0], &p->ramp_min) || parse_double(parts[1], &p->ramp_max) ||
        parse_double(parts[2], &steps) || steps < 1 || steps != floor(steps) || steps > 1e6)
        return -1;
    p->ramp_steps = (int)steps;
    p->ramp_log = 1;
    if (k == 4) {
        if (!strcmp(parts[3], "lin"))
            p->ramp_log = 0;
        else if (strcmp(parts[3], "log"))
            return -1;
    }
    if (p->ramp_max < p->ramp_min || (p->ramp_log && p->ramp_min <= 0))
        return -1;
    return 0;
}

void realize_opts_init(realize_opts *o)
{
    memset(o, 0, sizeof *o);
    realize_params_default(&o->p);
    snprintf(o->default_method, sizeof o->default_method, "%s", o->p.method);
    o->motor = "dipole";
    o->motor_span = "segment";
    o->method = o->default_method;
}

int realize_opts_table(realize_opts *o, opt *tab)
{
    realize_params *p = &o->p;
    const opt rows[] = {
        {"--W", OPT_INT, &p->net.W, "lattice side (even, >= 8)"},
        {"--Q", OPT_DOUBLE, &p->net.Q, "dilution probability, 0 <= Q < 1"},
        {"--kappa", OPT_DOUBLE, &p->net.kappa, "bending rigidity (mu l0^2)"},
        {"--seed", OPT_U64, &p->net.seed, "seed of the realization's RNG stream"},
        {"--rho-m", OPT_DOUBLE, &p->net.rho_m, "motors per unit area (l0^-2)"},
        {"--f0", OPT_DOUBLE, &p->net.f0, "force per motor (mu), 0 <= f0 <= 1"},
        {"--motor", OPT_TEXT, &o->motor, "motor model: dipole | restlength"},
        {"--motor-span", OPT_TEXT, &o->motor_span,
         "motor span: segment (one lattice segment) | strand (consecutive crosslinks)"},
        {"--motor-eps", OPT_DOUBLE, &p->net.motor_eps, "dipole regularization eps (l0)"},
        {"--subdiv", OPT_INT, &p->net.n_sub, "bonds per lattice segment (n_sub)"},
        {"--gamma", OPT_DOUBLE, &p->gamma, "shear strain of the state"},
        {"--perturb", OPT_DOUBLE, &p->perturb, "symmetry-breaking amplitude (l0)"},
        {"--no-relax", OPT_FLAG, &o->no_relax, "evaluate the perturbed affine state only"},
        {"--measure", OPT_TEXT, &o->measure,
         "none | linear,ramp,nonaffine, comma-separated (linear; none with --no-relax)"},
        {"--method", OPT_TEXT, &o->method, "relaxer (see motornet realize --help)"},
        {"--ftol", OPT_DOUBLE, &p->ftol, "max force per node at convergence (mu)"},
        {"--max-iter", OPT_INT, &p->max_iter, "iteration cap per relaxation (0: method default)"},
        {"--max-seconds", OPT_DOUBLE, &p->max_seconds, "time budget of the realization (0: none)"},
        {"--ramp", OPT_TEXT, &o->ramp, "GMIN:GMAX:STEPS[:log|lin] (default 1e-3:1:20:log)"},
        {"--sigma-c-factor", OPT_DOUBLE, &p->sigma_c_factor, "c in K(sigma_c) = c G0"},
        {"--fd-dgamma", OPT_DOUBLE, &p->fd_dgamma, "strain step of G_fd (0: skip G_fd)"},
    };
    const int n = (int)(sizeof rows / sizeof rows[0]);
    memcpy(tab, rows, sizeof rows);
    return n;
}

int opts_parse(const char *cmd, const opt *tab, int n, int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        const opt *o = NULL;
        for (int k = 0; k < n; k++)
            if (!strcmp(argv[i], tab[k].name))
                o = &tab[k];
        if (!o) {
            fprintf(stderr, "motornet %s: unknown option '%s' (see --help)\n", cmd, argv[i]);
            return 2;
        }
        if (o->kind != OPT_FLAG && i + 1 >= argc) {
            fprintf(stderr, "motornet %s: %s needs a value\n", cmd, o->name);
            return 2;
        }
        const char *val = o->kind == OPT_FLAG ? "" : argv[++i];
        if (parse_opt(o, val) != 0) {
            fprintf(stderr, "motornet %s: %s: not a valid value: '%s'\n", cmd, o->name, val);
            return 2;
        }
    }
    return 0;
}

void opts_help(FILE *f, const opt *tab, int n)
{
    for (int k = 0; k < n; k++) {
        fprintf(f, "  %-17s %s (default: ", tab[k].name, tab[k].help);
        print_default(f, &tab[k]);
        fprintf(f, ")\n");
    }
}

int realize_opts_finish(realize_opts *o, const char *cmd, const char *default_measure)
{
    realize_params *p = &o->p;
    if (!strcmp(o->motor, "dipole"))
        p->net.motor = MOTOR_DIPOLE;
    else if (!strcmp(o->motor, "restlength"))
        p->net.motor = MOTOR_RESTLENGTH;
    else {
        fprintf(stderr, "motornet %s: --motor must be dipole or restlength (got '%s')\n", cmd,
                o->motor);
        return 2;
    }
    if (net_span_parse(o->motor_span, &p->net.span) != 0) {
        fprintf(stderr, "motornet %s: --motor-span must be segment or strand (got '%s')\n", cmd,
                o->motor_span);
        return 2;
    }
    /* Measurements of an unrelaxed state mean nothing, so --no-relax measures none unless
     * asked to. */
    const char *measure = o->measure ? o->measure : o->no_relax ? "none" : default_measure;
    if (parse_measure(measure, &p->measure) != 0) {
        fprintf(stderr, "motornet %s: --measure: unknown measurement in '%s'\n", cmd, measure);
        return 2;
    }
    if (o->ramp) {
        if (parse_ramp(o->ramp, p) != 0) {
            fprintf(stderr,
                    "motornet %s: --ramp: want GMIN:GMAX:STEPS[:log|lin] with "
                    "GMAX >= GMIN (> 0 for log), got '%s'\n",
                    cmd, o->ramp);
            return 2;
        }
        p->measure |= MEASURE_RAMP;
    }
    if (strlen(o->method) >= sizeof p->method || !relax_method_find(o->method)) {
        fprintf(stderr, "motornet %s: --method must be one of %s (got '%s')\n", cmd,
                relax_method_names(), o->method);
        return 2;
    }
    snprintf(p->method, sizeof p->method, "%s", o->method);
    p->relax = !o->no_relax;
    char err[256];
    if (net_params_check(&p->net, err, sizeof err) != 0) {
        fprintf(stderr, "motornet %s: %s\n", cmd, err);
        return 2;
    }
    if (!(p->ftol > 0) || p->perturb < 0 || p->max_iter < 0 || p->fd_dgamma < 0) {
        fprintf(stderr, "motornet %s: %s\n", cmd,
                !(p->ftol > 0)    ? "--ftol must be > 0"
                : p->perturb < 0  ? "--perturb must be >= 0"
                : p->max_iter < 0 ? "--max-iter must be >= 0"
                                  : "--fd-dgamma must be >= 0");
        return 2;
    }
    return 0;
}
