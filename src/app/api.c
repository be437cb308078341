/* api.c - the entry points of build/libmotornet.so (motornet_api.h): a realization run by
 * realize_cmd.h as `motornet realize` runs it, with the network rebuilt beside it (net_build
 * is deterministic: the network realize_run relaxed) so that a binding sees its arrays. */
#include <assert.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "job.h"
#include "motornet_api.h"
#include "realize_cmd.h"
#include "version.h"

struct mn_result {
    realize_params p;
    realize_result r;
    net *n;
    char *json;
    unsigned char *folded; /* per motor */
};

/* The view hands the curve out as 5 doubles a step. */
static_assert(sizeof(curve_point) == 5 * sizeof(double), "curve_point is 5 doubles");

/* Completes res (p, r and json set) with the network and the motors' folding. MN_OK, or
 * MN_ERUN with the message (res freed). */
static int result_finish(mn_result *res, char *err, size_t errlen)
{
    res->n = net_build(&res->p.net, err, errlen);
    int n_motors = res->n ? res->n->n_motors : 0;
    res->folded = res->n ? malloc((size_t)n_motors + 1) : NULL;
    if (!res->folded) {
        if (res->n)
            err_set(err, errlen, "out of memory");
        mn_result_free(res);
        return MN_ERUN;
    }
    for (int m = 0; m < n_motors; m++)
        res->folded[m] = (unsigned char)net_motor_folded(res->n, res->r.pos, res->p.gamma, m);
    return MN_OK;
}

int mn_realize(int argc, const char *const *argv, mn_result **out, char *err, size_t errlen)
{
    *out = NULL;
    mn_result *res = calloc(1, sizeof *res);
    /* opts_parse_err reads argv[1 ..]: the command's name first */
    char **args = malloc(((size_t)(argc > 0 ? argc : 0) + 1) * sizeof *args);
    if (!res || !args) {
        free(res);
        free(args);
        err_set(err, errlen, "out of memory");
        return MN_ERUN;
    }
    args[0] = "realize";
    for (int k = 0; k < argc; k++)
        args[k + 1] = (char *)argv[k]; /* opts_parse_err only reads them */
    realize_cmd c;
    realize_cmd_init(&c);
    opt tab[REALIZE_OPTS_MAX];
    int n = realize_cmd_table(&c, tab);
    int rc = opts_parse_err(tab, n, argc + 1, args, err, errlen); /* 0 or MN_EPARAM */
    if (rc == 0)
        rc = realize_cmd_run(&c, &res->r, &res->json, err, errlen); /* the MN_* codes */
    free(args);
    if (rc != 0) {
        free(res);
        return rc;
    }
    res->p = c.o.p;
    rc = result_finish(res, err, errlen);
    *out = rc == MN_OK ? res : NULL;
    return rc;
}

int mn_realize_stored(int n_yaml, const char *const *yaml, const char *hash, uint64_t seed,
                      int field, mn_result **out, char *err, size_t errlen)
{
    *out = NULL;
    mn_result *res = calloc(1, sizeof *res);
    if (!res) {
        err_set(err, errlen, "out of memory");
        return MN_ERUN;
    }
    if (!job_point_find(yaml, n_yaml, hash, seed, &res->p)) {
        free(res);
        err_set(err, errlen,
                "point %.16s is in none of the %d job files as this motornet expands them", hash,
                n_yaml);
        return MN_EPARAM;
    }
    realize_cmd_stored(&res->p, field != 0);
    if (realize_run(&res->p, &res->r, err, errlen) != 0) {
        free(res);
        return MN_ERUN;
    }
    res->json = realize_cmd_json(&res->p, &res->r, field != 0);
    if (!res->json) {
        mn_result_free(res);
        err_set(err, errlen, "out of memory writing the JSON");
        return MN_ERUN;
    }
    int rc = result_finish(res, err, errlen);
    *out = rc == MN_OK ? res : NULL;
    return rc;
}

void mn_result_view(const mn_result *res, mn_view *v)
{
    const net *n = res->n;
    const realize_result *r = &res->r;
    *v = (mn_view){
        .json = res->json,
        .Lx = n->Lx,
        .Ly = n->Ly,
        .gamma = res->p.gamma,
        .n_nodes = n->n_nodes,
        .pos = r->pos,
        .is_crosslink = n->is_crosslink,
        .node_fil = n->node_fil,
        .n_bonds = n->n_bonds,
        .bond_a = n->bond_a,
        .bond_c = n->bond_c,
        .bond_nx = n->bond_nx,
        .bond_ny = n->bond_ny,
        .bond_fil = n->bond_fil,
        .n_motors = n->n_motors,
        .motor_i = n->motor_i,
        .motor_j = n->motor_j,
        .motor_nx = n->motor_nx,
        .motor_ny = n->motor_ny,
        .motor_len = n->motor_len,
        .motor_folded = res->folded,
        .n_na = r->na_field ? r->n_na : 0,
        .na_field = r->na_field,
        .n_curve = r->curve ? r->n_curve : 0,
        .curve = (const double *)r->curve,
    };
}

void mn_result_free(mn_result *res)
{
    if (!res)
        return;
    realize_result_free(&res->r);
    net_free(res->n);
    free(res->json);
    free(res->folded);
    free(res);
}

const char *mn_version(void)
{
    return MOTORNET_VERSION;
}
