/* realize_cmd.c - one realization as `motornet realize` runs it (realize_cmd.h): the command
 * and the library call these, so that the library's results are the command's bytes. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "json_out.h"
#include "mem_limit.h"
#include "names.h"
#include "realize_cmd.h"

static void json_params(FILE *f, const realize_params *p, const realize_result *r)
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
}

/* The network's size, the final state's energies and the motors' folding. */
static void json_state(FILE *f, const realize_result *r)
{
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
}

/* The moduli and how the relaxer did. */
static void json_measures(FILE *f, const realize_params *p, const realize_result *r)
{
    json_num(f, "G", r->G, 1);
    json_num(f, "G_fd", r->G_fd, 1);
    json_num(f, "G0", r->G0, 1);
    json_num(f, "G_aff", r->G_aff, 1);
    json_num(f, "Gamma", r->Gamma, 1);
    json_num(f, "Gamma0", r->Gamma0, 1);
    json_num(f, "sigma_c", r->sigma_c, 1);
    json_str(f, "method", p->relax ? p->method : "none", 1);
    json_num(f, "ftol", p->ftol, 1);
    json_num(f, "g_rtol", p->g_rtol, 1);
    json_int(f, "iterations", r->iterations, 1);
    json_int(f, "evaluations", r->evaluations, 1);
    json_num(f, "max_force", r->max_force, 1);
    json_bool(f, "converged", r->converged, 1);
    json_str(f, "stop_reason", r->stop_reason, 1);
    if (r->stop_rule[0]) {
        json_str(f, "stop_rule", r->stop_rule, 1);
        json_num(f, "stop_ftol", r->stop_ftol, 1);
    }
    if (r->relax_fallback > 0) /* only then: the output of every other run stays as it was */
        json_int(f, "relax_fallback", r->relax_fallback, 1);
}

/* The ramp's curve and the non-affine field, where there are. */
static void json_arrays(FILE *f, const realize_params *p, const realize_result *r, int field)
{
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
}

char *realize_cmd_json(const realize_params *p, const realize_result *r, int field)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return NULL;
    json_params(f, p, r);
    json_state(f, r);
    json_measures(f, p, r);
    json_arrays(f, p, r, field);
    json_num(f, "wall_s", r->wall_s, 0);
    fputs("}\n", f);
    if (fclose(f) != 0) {
        free(text);
        return NULL;
    }
    return text;
}

void realize_cmd_init(realize_cmd *c)
{
    memset(c, 0, sizeof *c);
    realize_opts_init(&c->o);
}

int realize_cmd_table(realize_cmd *c, opt *tab)
{
    int n = realize_opts_table(&c->o, tab);
    const opt own[] = {
        {"--field", OPT_FLAG, &c->field, "include the non-affine field in the JSON", NULL, NULL},
        {"--json", OPT_FLAG, &c->json,
         "a no-op, accepted for scripts: JSON on stdout is the only output", NULL, "always JSON"},
        {"--max-memory", OPT_DOUBLE, &c->max_memory_gb,
         "refuse a network estimated above GB (0: half of the machine's memory)", NULL, NULL},
    };
    for (size_t k = 0; k < sizeof own / sizeof own[0]; k++)
        tab[n++] = own[k];
    return n;
}

int realize_cmd_run(realize_cmd *c, realize_result *r, char **json, char *err, size_t errlen)
{
    *json = NULL;
    if (realize_opts_resolve(&c->o, "linear", err, errlen) != 0)
        return 2;
    const realize_params *p = &c->o.p;
    if (!(c->max_memory_gb >= 0)) {
        err_set(err, errlen, "--max-memory must be >= 0 (GB; 0: the default)");
        return 2;
    }
    double gb = c->max_memory_gb;
    if (mem_check(&p->net, gb > 0 ? gb * 1e9 : mem_default_limit(1),
                  gb > 0 ? "--max-memory" : "half of this machine's memory",
                  "raise it with --max-memory GB", err, errlen))
        return 2;
    if (realize_run(p, r, err, errlen) != 0)
        return 1;
    *json = realize_cmd_json(p, r, c->field);
    if (!*json) {
        realize_result_free(r);
        err_set(err, errlen, "out of memory writing the JSON");
        return 1;
    }
    return 0;
}

void realize_cmd_stored(realize_params *p, int field)
{
    p->measure &= ~(unsigned)MEASURE_RAMP;
    if (field)
        p->measure |= MEASURE_LINEAR | MEASURE_NONAFFINE;
}
