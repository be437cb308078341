/* cli_realize.c - `motornet realize`: one realization from the command line, one JSON object
 * on stdout. Options are a table (name, kind, target, default text, help) so that parsing,
 * --help and error messages come from one place. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "export.h"
#include "realize.h"
#include "relax.h"

typedef enum { OPT_INT, OPT_DOUBLE, OPT_FLAG, OPT_TEXT, OPT_U64 } opt_kind;

typedef struct {
    const char *name;
    opt_kind kind;
    void *target;
    const char *help;
} opt;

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

static void json_num(FILE *f, const char *key, double v, int comma)
{
    if (isfinite(v))
        fprintf(f, "\"%s\": %.17g", key, v);
    else
        fprintf(f, "\"%s\": null", key);
    if (comma)
        fputs(", ", f);
}

static void print_json(FILE *f, const realize_params *p, const realize_result *r, int field)
{
    const net_params *np = &p->net;
    fprintf(f, "{\"W\": %d, ", np->W);
    json_num(f, "Q", np->Q, 1);
    json_num(f, "kappa", np->kappa, 1);
    json_num(f, "rho_m", np->rho_m, 1);
    json_num(f, "f0", np->f0, 1);
    fprintf(f, "\"motor\": \"%s\", ", np->motor == MOTOR_DIPOLE ? "dipole" : "restlength");
    json_num(f, "motor_eps", np->motor_eps, 1);
    fprintf(f, "\"n_sub\": %d, \"seed\": %llu, ", np->n_sub, (unsigned long long)np->seed);
    json_num(f, "gamma", p->gamma, 1);
    json_num(f, "perturb", p->perturb, 1);
    json_num(f, "area", r->area, 1);
    fprintf(f,
            "\"n_nodes\": %d, \"n_bonds\": %d, \"n_bend\": %d, \"n_crosslinks\": %d, "
            "\"n_motors\": %d, \"n_filaments\": %d, \"maxwell\": %d, ",
            r->n_nodes, r->n_bonds, r->n_bend, r->n_crosslinks, r->n_motors, r->n_filaments,
            r->maxwell);
    json_num(f, "energy", r->e.total, 1);
    json_num(f, "energy_stretch", r->e.stretch, 1);
    json_num(f, "energy_bend", r->e.bend, 1);
    json_num(f, "energy_motor", r->e.motor, 1);
    json_num(f, "sigma", r->e.sigma, 1);
    json_num(f, "folded_fraction", r->folded_fraction, 1);
    json_num(f, "G", r->G, 1);
    json_num(f, "G_fd", r->G_fd, 1);
    json_num(f, "G0", r->G0, 1);
    json_num(f, "G_aff", r->G_aff, 1);
    json_num(f, "Gamma", r->Gamma, 1);
    json_num(f, "sigma_c", r->sigma_c, 1);
    fprintf(f, "\"method\": \"%s\", ", p->relax ? p->method : "none");
    json_num(f, "ftol", p->ftol, 1);
    fprintf(f, "\"iterations\": %d, \"evaluations\": %d, ", r->iterations, r->evaluations);
    json_num(f, "max_force", r->max_force, 1);
    fprintf(f, "\"converged\": %s, \"stop_reason\": \"%s\", ",
            r->converged ? "true" : "false", r->stop_reason);
    if (p->measure & MEASURE_RAMP) {
        fputs("\"curve\": [", f);
        for (int k = 0; k < r->n_curve; k++) {
            const curve_point *c = &r->curve[k];
            fputs(k ? ", {" : "{", f);
            json_num(f, "gamma", c->gamma, 1);
            json_num(f, "sigma", c->sigma, 1);
            json_num(f, "K", c->K, 1);
            json_num(f, "energy", c->energy, 1);
            json_num(f, "bend_fraction", c->bend_fraction, 0);
            fputc('}', f);
        }
        fputs("], ", f);
    }
    if (field && r->na_field) {
        fputs("\"nonaffine_field\": [", f);
        for (int k = 0; k < r->n_na; k++)
            fprintf(f, "%s[%.9g, %.9g, %.9g, %.9g]", k ? ", " : "", r->na_field[4 * k],
                    r->na_field[4 * k + 1], r->na_field[4 * k + 2], r->na_field[4 * k + 3]);
        fputs("], ", f);
    }
    json_num(f, "wall_s", r->wall_s, 0);
    fputs("}\n", f);
}

int cmd_realize(int argc, char **argv)
{
    realize_params p;
    realize_params_default(&p);
    int no_relax = 0, json = 0, field = 0, help = 0;
    char default_method[sizeof p.method];
    snprintf(default_method, sizeof default_method, "%s", p.method);
    const char *motor = "dipole", *measure = NULL, *method = default_method, *ramp = NULL;
    const char *export_path = NULL;
    const opt opts[] = {
        {"--W", OPT_INT, &p.net.W, "lattice side (even, >= 8)"},
        {"--Q", OPT_DOUBLE, &p.net.Q, "dilution probability, 0 <= Q < 1"},
        {"--kappa", OPT_DOUBLE, &p.net.kappa, "bending rigidity (mu l0^2)"},
        {"--seed", OPT_U64, &p.net.seed, "seed of the realization's RNG stream"},
        {"--rho-m", OPT_DOUBLE, &p.net.rho_m, "motors per unit area (l0^-2)"},
        {"--f0", OPT_DOUBLE, &p.net.f0, "force per motor (mu), 0 <= f0 <= 1"},
        {"--motor", OPT_TEXT, &motor, "motor model: dipole | restlength"},
        {"--motor-eps", OPT_DOUBLE, &p.net.motor_eps, "dipole regularization eps (l0)"},
        {"--subdiv", OPT_INT, &p.net.n_sub, "bonds per lattice segment (n_sub)"},
        {"--gamma", OPT_DOUBLE, &p.gamma, "shear strain of the state"},
        {"--perturb", OPT_DOUBLE, &p.perturb, "symmetry-breaking amplitude (l0)"},
        {"--no-relax", OPT_FLAG, &no_relax, "evaluate the perturbed affine state only"},
        {"--measure", OPT_TEXT, &measure,
         "none | linear,ramp,nonaffine, comma-separated (linear; none with --no-relax)"},
        {"--method", OPT_TEXT, &method, "relaxer (see motornet realize --help)"},
        {"--ftol", OPT_DOUBLE, &p.ftol, "max force per node at convergence (mu)"},
        {"--max-iter", OPT_INT, &p.max_iter, "iteration cap per relaxation (0: method default)"},
        {"--max-seconds", OPT_DOUBLE, &p.max_seconds, "time budget of the realization (0: none)"},
        {"--ramp", OPT_TEXT, &ramp, "GMIN:GMAX:STEPS[:log|lin] (default 1e-3:1:20:log)"},
        {"--sigma-c-factor", OPT_DOUBLE, &p.sigma_c_factor, "c in K(sigma_c) = c G0"},
        {"--fd-dgamma", OPT_DOUBLE, &p.fd_dgamma, "strain step of G_fd (0: skip G_fd)"},
        {"--export-lammps", OPT_TEXT, &export_path, "write FILE, FILE.in (and FILE.table)"},
        {"--field", OPT_FLAG, &field, "include the non-affine field in the JSON"},
        {"--json", OPT_FLAG, &json, "JSON on stdout (the only output format)"},
        {"--help", OPT_FLAG, &help, "this text"},
    };
    const int n_opts = (int)(sizeof opts / sizeof opts[0]);
    for (int i = 1; i < argc; i++) {
        const opt *o = NULL;
        for (int k = 0; k < n_opts; k++)
            if (!strcmp(argv[i], opts[k].name))
                o = &opts[k];
        if (!o) {
            fprintf(stderr, "motornet realize: unknown option '%s' (see --help)\n", argv[i]);
            return 2;
        }
        if (o->kind != OPT_FLAG && i + 1 >= argc) {
            fprintf(stderr, "motornet realize: %s needs a value\n", o->name);
            return 2;
        }
        const char *val = o->kind == OPT_FLAG ? "" : argv[++i];
        if (parse_opt(o, val) != 0) {
            fprintf(stderr, "motornet realize: %s: not a valid value: '%s'\n", o->name, val);
            return 2;
        }
    }
    if (help) {
        printf("usage: motornet realize [OPTIONS]\n"
               "Builds one network realization, relaxes it and prints one JSON object.\n\n");
        for (int k = 0; k < n_opts; k++) {
            printf("  %-17s %s (default: ", opts[k].name, opts[k].help);
            print_default(stdout, &opts[k]);
            printf(")\n");
        }
        printf("\nrelaxers: %s\n", relax_method_names());
        return 0;
    }
    (void)json;
    if (!strcmp(motor, "dipole"))
        p.net.motor = MOTOR_DIPOLE;
    else if (!strcmp(motor, "restlength"))
        p.net.motor = MOTOR_RESTLENGTH;
    else {
        fprintf(stderr, "motornet realize: --motor must be dipole or restlength (got '%s')\n",
                motor);
        return 2;
    }
    /* Measurements of an unrelaxed state mean nothing, so --no-relax measures none unless
     * asked to. */
    if (!measure)
        measure = no_relax ? "none" : "linear";
    if (parse_measure(measure, &p.measure) != 0) {
        fprintf(stderr, "motornet realize: --measure: unknown measurement in '%s'\n", measure);
        return 2;
    }
    if (ramp) {
        if (parse_ramp(ramp, &p) != 0) {
            fprintf(stderr, "motornet realize: --ramp: want GMIN:GMAX:STEPS[:log|lin] with "
                            "GMAX >= GMIN (> 0 for log), got '%s'\n", ramp);
            return 2;
        }
        p.measure |= MEASURE_RAMP;
    }
    if (strlen(method) >= sizeof p.method || !relax_method_find(method)) {
        fprintf(stderr, "motornet realize: --method must be one of %s (got '%s')\n",
                relax_method_names(), method);
        return 2;
    }
    snprintf(p.method, sizeof p.method, "%s", method);
    p.relax = !no_relax;
    char err[256];
    if (net_params_check(&p.net, err, sizeof err) != 0) {
        fprintf(stderr, "motornet realize: %s\n", err);
        return 2;
    }
    if (!(p.ftol > 0) || p.perturb < 0 || p.max_iter < 0 || p.fd_dgamma < 0) {
        fprintf(stderr, "motornet realize: %s\n",
                !(p.ftol > 0) ? "--ftol must be > 0"
                : p.perturb < 0 ? "--perturb must be >= 0"
                : p.max_iter < 0 ? "--max-iter must be >= 0" : "--fd-dgamma must be >= 0");
        return 2;
    }
    realize_result r;
    if (realize_run(&p, &r, err, sizeof err) != 0) {
        fprintf(stderr, "motornet realize: %s\n", err);
        return 1;
    }
    int rc = 0;
    if (export_path) {
        net *n = net_build(&p.net, err, sizeof err);
        if (!n || export_lammps(n, r.pos, p.gamma, export_path, err, sizeof err) != 0) {
            fprintf(stderr, "motornet realize: --export-lammps: %s\n", err);
            rc = 1;
        }
        net_free(n);
    }
    print_json(stdout, &p, &r, field);
    realize_result_free(&r);
    return rc;
}
