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
    fprintf(f, "{\"W\": %d, ", np->W);
    json_num(f, "Q", np->Q, 1);
    json_num(f, "kappa", np->kappa, 1);
    json_num(f, "rho_m", np->rho_m, 1);
    json_num(f, "f0", np->f0, 1);
    fprintf(f, "\"motor\": \"%s\", ", motor_name(np->motor));
    fprintf(f, "\"motor_span\": \"%s\", ", span_name(np->span));
    json_num(f, "motor_eps", np->motor_eps, 1);
    fprintf(f, "\"n_sub\": %d, \"seed\": %llu, ", np->n_sub, (unsigned long long)np->seed);
    json_num(f, "gamma", p->gamma, 1);
    json_num(f, "perturb", p->perturb, 1);
    json_num(f, "area", r->area, 1);
}

/* The network's size, the final state's energies and the motors' folding. */
static void json_state(FILE *f, const realize_result *r)
{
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
    json_num(f, "motor_length_mean", r->motor_length_mean, 1);
    fputs("\"folded_by_length\": {", f);
    static const char *const m_names[4] = {"1", "2", "3", ">=4"};
    for (int g = 0; g < 4; g++) {
        fprintf(f, "\"%s\": {\"motors\": %d, ", m_names[g], r->motors_by_length[g]);
        json_num(f, "folded", r->folded_by_length[g], 0);
        fputs(g < 3 ? "}, " : "}}, ", f);
    }
    fprintf(f, "\"n_strands\": %d, ", r->n_strands);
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
    fprintf(f, "\"method\": \"%s\", ", p->relax ? p->method : "none");
    json_num(f, "ftol", p->ftol, 1);
    fprintf(f, "\"iterations\": %d, \"evaluations\": %d, ", r->iterations, r->evaluations);
    json_num(f, "max_force", r->max_force, 1);
    fprintf(f, "\"converged\": %s, \"stop_reason\": \"%s\", ", r->converged ? "true" : "false",
            r->stop_reason);
    if (r->relax_fallback > 0) /* only then: the output of every other run stays as it was */
        fprintf(f, "\"relax_fallback\": %d, ", r->relax_fallback);
}

/* The ramp's curve and the non-affine field, where there are. */
static void json_arrays(FILE *f, const realize_params *p, const realize_result *r, int field)
{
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
