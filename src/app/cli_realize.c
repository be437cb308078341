/* cli_realize.c - `motornet realize`: one realization from the command line, one JSON object
 * on stdout. The options are realize_opts.h's shared table plus this command's own rows. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "export.h"
#include "json_out.h"
#include "mem_limit.h"
#include "names.h"
#include "realize.h"
#include "realize_opts.h"
#include "relax.h"

static void print_json(FILE *f, const realize_params *p, const realize_result *r, int field)
{
    const net_params *np = &p->net;
    fputc('{', f);
    json_int(f, "W", np->W, 1);
    json_num(f, "Q", np->Q, 1);
    json_num(f, "kappa", np->kappa, 1);
    json_num(f, "rho_m", np->rho_m, 1);
    json_num(f, "f0", np->f0, 1);
    json_str(f, "motor", motor_name(np->motor), 1);
    json_str(f, "motor_span", span_name(np->span), 1);
    json_num(f, "motor_eps", np->motor_eps, 1);
    json_int(f, "n_sub", np->n_sub, 1);
    json_u64(f, "seed", np->seed, 1);
    json_num(f, "gamma", p->gamma, 1);
    json_num(f, "perturb", p->perturb, 1);
    json_num(f, "area", r->area, 1);
    json_int(f, "n_nodes", r->n_nodes, 1);
    json_int(f, "n_bonds", r->n_bonds, 1);
    json_int(f, "n_bend", r->n_bend, 1);
    json_int(f, "n_crosslinks", r->n_crosslinks, 1);
    json_int(f, "n_motors", r->n_motors, 1);
    json_int(f, "n_filaments", r->n_filaments, 1);
    json_int(f, "maxwell", r->maxwell, 1);
    json_num(f, "energy", r->e.total, 1);
    json_num(f, "energy_stretch", r->e.stretch, 1);
    json_num(f, "energy_bend", r->e.bend, 1);
    json_num(f, "energy_motor", r->e.motor, 1);
    json_num(f, "sigma", r->e.sigma, 1);
    json_num(f, "folded_fraction", r->folded_fraction, 1);
    json_num(f, "motor_length_mean", r->motor_length_mean, 1);
    json_key(f, "folded_by_length");
    fputc('{', f);
    static const char *const m_names[NET_LENGTH_GROUPS] = {"1", "2", "3", ">=4"};
    for (int g = 0; g < NET_LENGTH_GROUPS; g++) {
        json_key(f, m_names[g]);
        fputc('{', f);
        json_int(f, "motors", r->motors_by_length[g], 1);
        json_num(f, "folded", r->folded_by_length[g], 0);
        fputs(g < NET_LENGTH_GROUPS - 1 ? "}, " : "}}, ", f);
    }
    json_int(f, "n_strands", r->n_strands, 1);
    json_num(f, "G", r->G, 1);
    json_num(f, "G_fd", r->G_fd, 1);
    json_num(f, "G0", r->G0, 1);
    json_num(f, "G_aff", r->G_aff, 1);
    json_num(f, "Gamma", r->Gamma, 1);
    json_num(f, "Gamma0", r->Gamma0, 1);
    json_num(f, "sigma_c", r->sigma_c, 1);
    json_str(f, "method", p->relax ? p->method : "none", 1);
    json_num(f, "ftol", p->ftol, 1);
    json_int(f, "iterations", r->iterations, 1);
    json_int(f, "evaluations", r->evaluations, 1);
    json_num(f, "max_force", r->max_force, 1);
    json_bool(f, "converged", r->converged, 1);
    json_str(f, "stop_reason", r->stop_reason, 1);
    if (r->relax_fallback > 0) /* only then: the output of every other run stays as it was */
        json_int(f, "relax_fallback", r->relax_fallback, 1);
    if (p->measure & MEASURE_RAMP) {
        json_key(f, "curve");
        fputc('[', f);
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
        json_key(f, "nonaffine_field");
        fputc('[', f);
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
    realize_opts o;
    realize_opts_init(&o);
    int json = 0, field = 0, help = 0;
    double max_memory_gb = 0;
    const char *export_path = NULL;
    opt opts[REALIZE_OPTS_MAX];
    int n_opts = realize_opts_table(&o, opts);
    const opt own[] = {
        {"--export-lammps", OPT_TEXT, &export_path, "write FILE, FILE.in (and FILE.table)", NULL,
         NULL},
        {"--field", OPT_FLAG, &field, "include the non-affine field in the JSON", NULL, NULL},
        {"--json", OPT_FLAG, &json,
         "a no-op, accepted for scripts: JSON on stdout is the only output", NULL, "always JSON"},
        {"--max-memory", OPT_DOUBLE, &max_memory_gb,
         "refuse a network estimated above GB (0: half of the machine's memory)", NULL, NULL},
        {"--help", OPT_FLAG, &help, "this text", NULL, NULL},
    };
    for (size_t k = 0; k < sizeof own / sizeof own[0]; k++)
        opts[n_opts++] = own[k];
    if (opts_parse("realize", opts, n_opts, argc, argv) != 0)
        return 2;
    if (help) {
        printf("usage: motornet realize [OPTIONS]\n"
               "Builds one network realization, relaxes it and prints one JSON object.\n\n");
        opts_help(stdout, opts, n_opts);
        printf("\nrelaxers: %s\n", relax_method_names());
        return 0;
    }
    (void)json;
    if (realize_opts_finish(&o, "realize", "linear") != 0)
        return 2;
    const realize_params *pp = &o.p;
    char err[512];
    if (!(max_memory_gb >= 0)) {
        cli_error("realize", "--max-memory must be >= 0 (GB; 0: the default)");
        return 2;
    }
    if (mem_check(&pp->net, max_memory_gb > 0 ? max_memory_gb * 1e9 : mem_default_limit(1),
                  max_memory_gb > 0 ? "--max-memory" : "half of this machine's memory",
                  "raise it with --max-memory GB", err, sizeof err)) {
        cli_error("realize", "%s", err);
        return 2;
    }
    realize_result r;
    if (realize_run(pp, &r, err, sizeof err) != 0) {
        cli_error("realize", "%s", err);
        return 1;
    }
    int rc = 0;
    if (export_path) {
        net *n = net_build(&pp->net, err, sizeof err);
        if (!n || export_lammps(n, r.pos, pp->gamma, export_path, err, sizeof err) != 0) {
            cli_error("realize", "--export-lammps: %s", err);
            rc = 1;
        }
        net_free(n);
    }
    print_json(stdout, pp, &r, field);
    realize_result_free(&r);
    return rc;
}
