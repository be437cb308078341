/* job.c - the YAML job grammar (job.h): a strict walk of the libyaml document tree that checks
 * every key and value before anything runs (with the helpers of yaml_check.h), and the grid
 * expansion into points (their canonical texts and hashes come from canon.h). The format is
 * documented in docs/CAMPAIGNS.md and jobs/example.yaml. */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "job.h"
#include "job_axes.h"
#include "names.h"
#include "relax.h"
#include "yaml_check.h"

/* ---------------------------------------------------------------- settings */

static const char *const top_names[] = {
    "W",     "Q",      "kappa",        "rho_M",      "f0",   "motor",   "motor_span",
    "n_sub", "zip",    "realizations", "seed",       "name", "measure", "ramp",
    "relax", "preset", "perturb",      "max_memory", NULL};

static int parse_measure(yaml_ctx *c, yaml_node_t *n, unsigned *out)
{
    *out = 0;
    int i;
    if (n->type == YAML_SCALAR_NODE) {
        if (yc_get_choice(c, n, "measurement", measure_names, &i))
            return -1;
        *out = measure_flags[i];
        return 0;
    }
    if (n->type != YAML_SEQUENCE_NODE)
        return YC_FAIL(c, n, "measure: expected a list of measurements, got a mapping");
    if (n->data.sequence.items.start == n->data.sequence.items.top)
        return YC_FAIL(
            c, n, "measure: empty list (give at least one of linear, ramp, nonaffine, sigma_c)");
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top;
         it++) {
        if (yc_get_choice(c, yc_node(c, *it), "measurement", measure_names, &i))
            return -1;
        *out |= measure_flags[i];
    }
    return 0;
}

/* Keeps q, the parameters with the value at node v changed, when the core's check
 * (realize_params_check, the one owner of every range) accepts it: else the core's message at
 * v's FILE:LINE:COL, and *p as it was (so that one error does not hide or cause another). The
 * ramp is checked whatever the measurements: its values were written to be used. */
static int settle(yaml_ctx *c, yaml_node_t *v, const realize_params *q, realize_params *p)
{
    realize_params t = *q;
    t.measure |= MEASURE_RAMP;
    char err[200];
    if (realize_params_check(&t, err, sizeof err))
        return YC_FAIL(c, v, "%s", err);
    *p = *q;
    return 0;
}

/* An integer read from YAML as an int parameter: beyond int, the nearest int (which the
 * core's check refuses as out of range). */
static int clamp_int(long long i)
{
    return i < INT_MIN ? INT_MIN : i > INT_MAX ? INT_MAX : (int)i;
}

static int parse_ramp(yaml_ctx *c, yaml_node_t *n, realize_params *p)
{
    static const char *const names[] = {"min", "max", "steps", "spacing", "sigma_c_factor", NULL};
    static const char *const spacings[] = {"log", "lin", NULL};
    if (yc_need_mapping(c, n, "ramp") || yc_check_keys(c, n, "ramp key", names))
        return -1;
    yaml_node_t *v;
    long long steps;
    int sp;
    if ((v = yc_lookup(c, n, "steps", NULL))) {
        realize_params q = *p;
        if (yc_get_int(c, v, "ramp.steps", &steps))
            return -1;
        q.ramp_steps = clamp_int(steps);
        if (settle(c, v, &q, p))
            return -1;
    }
    if ((v = yc_lookup(c, n, "sigma_c_factor", NULL))) {
        realize_params q = *p;
        if (yc_get_double(c, v, "ramp.sigma_c_factor", &q.sigma_c_factor) || settle(c, v, &q, p))
            return -1;
    }
    /* min, max and spacing only make sense together: checked at once, at max if given */
    realize_params q = *p;
    yaml_node_t *at = n;
    if ((v = yc_lookup(c, n, "min", NULL)) && yc_get_double(c, v, "ramp.min", &q.ramp_min))
        return -1;
    if ((v = yc_lookup(c, n, "max", NULL))) {
        if (yc_get_double(c, v, "ramp.max", &q.ramp_max))
            return -1;
        at = v;
    }
    if ((v = yc_lookup(c, n, "spacing", NULL))) {
        if (yc_get_choice(c, v, "spacing", spacings, &sp))
            return -1;
        q.ramp_log = sp == 0;
    }
    return settle(c, at, &q, p);
}

static int apply_preset(yaml_ctx *c, yaml_node_t *n, realize_params *p)
{
    static const char *const presets[] = {"fast", "accurate", NULL};
    int i;
    if (yc_get_choice(c, n, "preset", presets, &i))
        return -1;
    realize_params_preset(p, presets[i]); /* the values live with the pipeline */
    return 0;
}

static int parse_relax(yaml_ctx *c, yaml_node_t *n, realize_params *p)
{
    static const char *const names[] = {"method",   "ftol",   "max_iter", "max_seconds",
                                        "fallback", "g_rtol", NULL};
    if (yc_need_mapping(c, n, "relax") || yc_check_keys(c, n, "relax key", names))
        return -1;
    yaml_node_t *v;
    if ((v = yc_lookup(c, n, "method", NULL))) {
        const char *s = NULL;
        if (yc_get_string(c, v, "relax.method", &s))
            return -1;
        if (!relax_method_find(s)) {
            const char *names_m[16];
            char buf[256], *save = NULL;
            int k = 0;
            snprintf(buf, sizeof buf, "%s", relax_method_names());
            for (char *t = strtok_r(buf, ", ", &save); t && k < 15; t = strtok_r(NULL, ", ", &save))
                names_m[k++] = t;
            names_m[k] = NULL;
            return yc_fail_unknown(c, v, "relax.method", s, names_m);
        }
        if (strlen(s) >= sizeof p->method)
            return YC_FAIL(c, v, "relax.method: name too long");
        snprintf(p->method, sizeof p->method, "%s", s);
    }
    if ((v = yc_lookup(c, n, "ftol", NULL))) {
        realize_params q = *p;
        if (yc_get_double(c, v, "relax.ftol", &q.ftol) || settle(c, v, &q, p))
            return -1;
    }
    if ((v = yc_lookup(c, n, "g_rtol", NULL))) {
        realize_params q = *p;
        if (yc_get_double(c, v, "relax.g_rtol", &q.g_rtol) || settle(c, v, &q, p))
            return -1;
    }
    if ((v = yc_lookup(c, n, "max_iter", NULL))) {
        realize_params q = *p;
        long long it;
        if (yc_get_int(c, v, "relax.max_iter", &it))
            return -1;
        q.max_iter = clamp_int(it);
        if (settle(c, v, &q, p))
            return -1;
    }
    if ((v = yc_lookup(c, n, "max_seconds", NULL))) {
        realize_params q = *p;
        if (yc_get_double(c, v, "relax.max_seconds", &q.max_seconds) || settle(c, v, &q, p))
            return -1;
    }
    if ((v = yc_lookup(c, n, "fallback", NULL)) &&
        yc_get_choice(c, v, "relax.fallback", fallback_names, &p->fallback))
        return -1;
    return 0;
}

/* ---------------------------------------------------------------- syntax and loading */
static void basename_noext(const char *path, char *out, size_t len)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    snprintf(out, len, "%s", b);
    char *dot = strrchr(out, '.');
    if (dot && dot != out)
        *dot = 0;
}

/* The campaign's name from node v into j->name. */
static int check_name(yaml_ctx *c, yaml_node_t *v, job *j)
{
    const char *s = NULL;
    if (yc_get_string(c, v, "name", &s))
        return -1;
    if (!*s || strlen(s) >= sizeof j->name)
        return YC_FAIL(c, v, "name: must be 1 to %d characters", (int)sizeof j->name - 1);
    for (const char *q = s; *q; q++)
        if (iscntrl((unsigned char)*q))
            return YC_FAIL(c, v, "name: control characters are not allowed");
    snprintf(j->name, sizeof j->name, "%s", s);
    return 0;
}

const char *const job_of_names[] = {"G", "G_G0", "Gamma", "sigma_c", NULL};

#define MAX_REALIZATIONS 1000000

/* One count of an adaptive rule: realizations.KEY, an integer >= lo (and <= the cap). */
static int rule_count(yaml_ctx *c, yaml_node_t *n, const char *key, long long lo, int *out)
{
    char what[32];
    long long v;
    snprintf(what, sizeof what, "realizations.%s", key);
    if (yc_get_int(c, n, what, &v))
        return -1;
    if (v < lo || v > MAX_REALIZATIONS)
        return YC_FAIL(c, n, "%s: %lld is out of range (%lld <= %s <= %d)", what, v, lo, key,
                       MAX_REALIZATIONS);
    *out = (int)v;
    return 0;
}

/* realizations.group: an axis key or a list of them (job_rule.group). */
static int parse_group(yaml_ctx *c, yaml_node_t *n, job_rule *r)
{
    int a;
    if (n->type == YAML_SCALAR_NODE) {
        if (yc_get_choice(c, n, "realizations.group", job_axis_keys, &a))
            return -1;
        r->group |= 1u << a;
        return 0;
    }
    if (n->type != YAML_SEQUENCE_NODE)
        return YC_FAIL(c, n,
                       "realizations.group: expected an axis or a list of axes, e.g. "
                       "[motor_span]");
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++)
        if (parse_group(c, yc_node(c, *it), r))
            return -1;
    return 0;
}

/* realizations as a mapping {min, max, target, of, batch, group}: an adaptive rule (job.h). Without
 * target and of the rule only tops every point up to min done realizations. */
static int parse_rule(yaml_ctx *c, yaml_node_t *n, job_rule *r)
{
    static const char *const names[] = {"min", "max", "target", "of", "batch", "group", NULL};
    if (yc_check_keys(c, n, "realizations key", names))
        return -1;
    for (int i = 0; i < 2; i++)
        if (!yc_lookup(c, n, names[i], NULL))
            return YC_FAIL(c, n,
                           "realizations: an adaptive rule needs '%s' (min and max; target and "
                           "of together, or neither; batch is optional)",
                           names[i]);
    yaml_node_t *v, *t = yc_lookup(c, n, "target", NULL), *of = yc_lookup(c, n, "of", NULL);
    if (!t != !of)
        return YC_FAIL(c, t ? t : of,
                       "realizations: '%s' needs '%s' (the relative standard "
                       "error of the mean to reach, and of which quantity)",
                       t ? "target" : "of", t ? "of" : "target");
    r->adaptive = 1;
    if (rule_count(c, yc_lookup(c, n, "min", NULL), "min", 1, &r->min) ||
        rule_count(c, v = yc_lookup(c, n, "max", NULL), "max", 1, &r->max))
        return -1;
    if (r->max < r->min)
        return YC_FAIL(c, v, "realizations.max: %d is less than min (%d)", r->max, r->min);
    r->target = INFINITY; /* no precision target: min done realizations suffice */
    r->of = JOB_OF_G;
    if (t && yc_get_double(c, t, "realizations.target", &r->target))
        return -1;
    if (t && (!(r->target > 0) || !isfinite(r->target)))
        return YC_FAIL(c, t,
                       "realizations.target: %s is out of range (> 0: the relative standard "
                       "error of the mean to reach)",
                       yc_stext(t));
    if (of && yc_get_choice(c, of, "realizations.of", job_of_names, &r->of))
        return -1;
    r->batch = t ? r->min : 1; /* a top-up replaces failures one at a time */
    if ((v = yc_lookup(c, n, "batch", NULL)) && rule_count(c, v, "batch", 1, &r->batch))
        return -1;
    return (v = yc_lookup(c, n, "group", NULL)) ? parse_group(c, v, r) : 0;
}

void job_rule_until(const job_rule *r, char *buf, size_t n)
{
    if (isfinite(r->target))
        snprintf(buf, n, "the relative standard error of the mean of %s <= %g", job_of_names[r->of],
                 r->target);
    else
        snprintf(buf, n, "%d are done (a failed realization is replaced by the next seed)", r->min);
    for (int a = 0, k = 0; a < N_AX; a++) /* the group, as "; grown together across motor_span" */
        if (r->group >> a & 1u) {
            size_t l = strlen(buf);
            snprintf(buf + l, n - l, "%s%s", k++ ? ", " : "; grown together across ",
                     job_axis_keys[a]);
        }
}

/* realizations: an integer (a fixed count) or a mapping (an adaptive rule). */
static int parse_realizations(yaml_ctx *c, yaml_node_t *v, job *j)
{
    job_rule *r = &j->rule;
    if (v->type == YAML_MAPPING_NODE) {
        if (parse_rule(c, v, r))
            return -1;
    } else if (v->type == YAML_SEQUENCE_NODE) {
        return YC_FAIL(c, v,
                       "realizations: expected an integer or a mapping {min, max, target, of, "
                       "batch}, got a list");
    } else {
        long long n;
        if (yc_get_int(c, v, "realizations", &n))
            return -1;
        if (n < 1 || n > MAX_REALIZATIONS)
            return YC_FAIL(c, v, "realizations: %lld is out of range (1 <= realizations <= %d)", n,
                           MAX_REALIZATIONS);
        r->min = r->max = r->batch = (int)n;
    }
    j->realizations = r->max;
    return 0;
}

/* An adaptive rule's quantity must be measured, and G with it (stable means G >= 0). */
static int check_rule_measured(yaml_ctx *c, yaml_node_t *root, const realize_params *base,
                               const job *j)
{
    static const unsigned need[JOB_N_OF] = {MEASURE_LINEAR, MEASURE_LINEAR,
                                            MEASURE_LINEAR | MEASURE_NONAFFINE,
                                            MEASURE_LINEAR | MEASURE_RAMP};
    static const char *const what[JOB_N_OF] = {"linear", "linear", "[linear, nonaffine]",
                                               "[linear, ramp]"};
    if (!j->rule.adaptive || !isfinite(j->rule.target) || /* no target: counts rows only */
        (base->measure & need[j->rule.of]) == need[j->rule.of])
        return 0;
    yaml_node_t *v = yc_lookup(c, yc_lookup(c, root, "realizations", NULL), "of", NULL);
    return YC_FAIL(c, v,
                   "realizations.of: %s is not measured: give measure: %s (the rule counts "
                   "only stable realizations, G >= 0, so it needs G too)",
                   job_of_names[j->rule.of], what[j->rule.of]);
}

/* The campaign's own keys: realizations, seed (and where it was given) and name. */
static int walk_campaign(yaml_ctx *c, yaml_node_t *root, job *j)
{
    yaml_node_t *v, *k;
    long long sd;
    int bad = 0; /* each key checked on its own, every error reported */
    j->realizations = 1;
    j->rule = (job_rule){0, 1, 1, 1, 0, 0, 0};
    if ((v = yc_lookup(c, root, "realizations", NULL)) && parse_realizations(c, v, j))
        bad = -1;
    j->seed = 1;
    if ((v = yc_lookup(c, root, "seed", &k))) {
        if (yc_get_int(c, v, "seed", &sd))
            bad = -1;
        else if (sd < 0)
            bad = YC_FAIL(c, v, "seed: %lld is out of range (seed >= 0)", sd);
        else {
            j->seed = (uint64_t)sd;
            j->seed_line = (int)k->start_mark.line + 1;
            j->seed_col = (int)k->start_mark.column + 1;
        }
    }
    basename_noext(c->file, j->name, sizeof j->name);
    if ((v = yc_lookup(c, root, "name", NULL)) && check_name(c, v, j))
        bad = -1;
    return bad;
}

/* The settings every point shares: measure, ramp, preset, relax, max_memory, perturb. */
static int walk_settings(yaml_ctx *c, yaml_node_t *root, realize_params *base, job *j)
{
    yaml_node_t *v;
    int bad = 0; /* each key checked on its own, every error reported */
    base->measure = MEASURE_LINEAR;
    if ((v = yc_lookup(c, root, "measure", NULL)) && parse_measure(c, v, &base->measure))
        bad = -1;
    if ((v = yc_lookup(c, root, "ramp", NULL)) && parse_ramp(c, v, base))
        bad = -1;
    /* the preset first, then explicit relax settings on top, whatever the key order */
    if ((v = yc_lookup(c, root, "preset", NULL)) && apply_preset(c, v, base))
        bad = -1;
    if ((v = yc_lookup(c, root, "relax", NULL)) && parse_relax(c, v, base))
        bad = -1;
    if ((v = yc_lookup(c, root, "max_memory", NULL))) { /* not part of any point's canonical text */
        if (yc_get_double(c, v, "max_memory", &j->max_memory_gb))
            bad = -1;
        else if (!(j->max_memory_gb > 0))
            bad = YC_FAIL(c, v, "max_memory: %s is out of range (> 0, in GB)", yc_stext(v));
    }
    if ((v = yc_lookup(c, root, "perturb", NULL))) {
        realize_params q = *base;
        if (yc_get_double(c, v, "perturb", &q.perturb) || settle(c, v, &q, base))
            bad = -1;
    }
    return bad;
}

/* The mixed-radix number of a point's indices on the dimensions outside the group (a zip
 * group is outside unless one of its axes is in the group): equal for the points that differ
 * only in the group's axes, < n_points. */
static long long group_key(const axis *ax, unsigned group, const int *idx, const int *dim_len,
                           const int *dim_first, int nd)
{
    long long key = 0;
    for (int d = 0; d < nd; d++) {
        int a0 = dim_first[d], in = 0;
        for (int a = 0; a < N_AX; a++)
            if (a == a0 || (ax[a0].group >= 0 && ax[a].group == ax[a0].group))
                in |= (group >> a) & 1u;
        if (!in)
            key = key * dim_len[d] + idx[d];
    }
    return key;
}

/* The points of expand, each checked. */
static int expand_points(yaml_ctx *c, yaml_node_t *root, const axis *ax, const realize_params *base,
                         job *j, int *first, const int *dim_len, const int *dim_first, int nd)
{
    int idx[N_AX] = {0};
    for (long long pi = 0; pi < j->n_points; pi++) {
        int val[N_AX];
        for (int d = 0; d < nd; d++) {
            int a0 = dim_first[d];
            for (int a = 0; a < N_AX; a++)
                if (a == a0 || (ax[a0].group >= 0 && ax[a].group == ax[a0].group))
                    val[a] = idx[d];
        }
        job_point *pt = &j->points[pi];
        pt->p = *base;
        pt->p.net.W = (int)ax[AX_W].v[val[AX_W]];
        if (job_axes_value(c, ax, AX_Q, val, &pt->p.net.Q) ||
            job_axes_value(c, ax, AX_KAPPA, val, &pt->p.net.kappa) ||
            job_axes_value(c, ax, AX_RHO, val, &pt->p.net.rho_m) ||
            job_axes_value(c, ax, AX_F0, val, &pt->p.net.f0))
            return -1;
        pt->p.net.motor = ax[AX_MOTOR].v[val[AX_MOTOR]] ? MOTOR_RESTLENGTH : MOTOR_DIPOLE;
        pt->p.net.n_sub = (int)ax[AX_NSUB].v[val[AX_NSUB]];
        const yaml_node_t *rho_at = ax[AX_RHO].at ? ax[AX_RHO].at[val[AX_RHO]] : NULL;
        if (rho_at) {
            pt->rho_line = (int)rho_at->start_mark.line + 1;
            pt->rho_col = (int)rho_at->start_mark.column + 1;
        }
        pt->p.net.span = ax[AX_SPAN].v[val[AX_SPAN]] ? MOTOR_SPAN_STRAND : MOTOR_SPAN_SEGMENT;
        char perr[200];
        if (realize_params_check(&pt->p, perr, sizeof perr))
            return YC_FAIL(c, root, "%s", perr);
        canon_point_text(&pt->p, pt->canon, sizeof pt->canon, pt->hash);
        canon_point_settings(&pt->p, pt->settings, sizeof pt->settings);
        canon_point_relax(&pt->p, pt->relax, sizeof pt->relax);
        long long key = group_key(ax, j->rule.group, idx, dim_len, dim_first, nd);
        if (first[key] < 0)
            first[key] = (int)pi;
        pt->group = first[key];
        for (int d = nd - 1; d >= 0; d--) {
            if (++idx[d] < dim_len[d])
                break;
            idx[d] = 0;
        }
    }
    return 0;
}

/* The grid's points in odometer order (the last dimension varies fastest), each checked. */
static int expand(yaml_ctx *c, yaml_node_t *root, const axis *ax, const realize_params *base,
                  int force, job *j)
{
    int dim_len[N_AX], dim_first[N_AX], nd;
    long long n_points = job_axes_dims(ax, dim_len, dim_first, &nd);
    long long total = n_points * j->realizations;
    if (n_points > JOB_HARD_MAX_REALIZATIONS || total > JOB_HARD_MAX_REALIZATIONS)
        return YC_FAIL(c, root,
                       "the grid has more than %lld realizations, beyond what motornet can run",
                       JOB_HARD_MAX_REALIZATIONS);
    if (total > JOB_MAX_REALIZATIONS && !force)
        return YC_FAIL(c, root,
                       "the grid has %lld realizations (%lld points x %d%s), more than %d: "
                       "use --force to run it anyway",
                       total, n_points, j->realizations, j->rule.adaptive ? " at most" : "",
                       JOB_MAX_REALIZATIONS);
    j->points = calloc((size_t)n_points, sizeof *j->points);
    if (!j->points)
        return yc_fail_at(c, 1, 1, "out of memory for %lld points", n_points);
    j->n_points = (int)n_points;
    int *first = malloc((size_t)n_points * sizeof *first); /* of each group key, -1: none */
    for (long long i = 0; first && i < n_points; i++)
        first[i] = -1;
    if (!first)
        return yc_fail_at(c, 1, 1, "out of memory for %lld points", n_points);
    int rc = expand_points(c, root, ax, base, j, first, dim_len, dim_first, nd);
    free(first);
    return rc;
}

/* The span of a job that names no motor_span (docs/CAMPAIGNS.md, "The default motor span"):
 * the default (strand) for a job with motors; segment for a job without (the span does
 * nothing there, and passive points keep the hashes they always had) and, with old_default,
 * for every job: the default of the stores made before strand was (job_point_find). */
static void span_default(axis *ax, int old_default, job *j)
{
    j->span_named = ax[AX_SPAN].node != NULL;
    if (j->span_named)
        return;
    int motors = 0;
    for (int i = 0; i < ax[AX_RHO].n; i++)
        motors |= ax[AX_RHO].v[i] != 0;
    if (old_default || !motors)
        ax[AX_SPAN].v[0] = MOTOR_SPAN_SEGMENT;
}

/* The whole document: top-level keys, axes, campaign keys, shared settings, the grid. */
static int walk(yaml_ctx *c, yaml_node_t *root, int force, int old_default, job *j)
{
    if (!root)
        return yc_fail_at(c, 1, 1, "the job file is empty");
    if (root->type != YAML_MAPPING_NODE)
        return YC_FAIL(c, root, "a job file is a mapping of keys (e.g. 'kappa: 1e-3'), not %s",
                       root->type == YAML_SEQUENCE_NODE ? "a list" : "a single value");
    int rc = yc_check_keys(c, root, "key", top_names);
    if (rc == -2)
        return -1;
    axis ax[N_AX];
    realize_params base;
    realize_params_default(&base);
    base.gamma = 0;
    base.relax = 1;
    base.net.seed = 0;
    /* every part checked, so that one pass reports the errors of all of them */
    rc |= job_axes_read(c, root, &base, ax);
    if (!rc)
        span_default(ax, old_default, j);
    rc |= walk_campaign(c, root, j);
    rc |= walk_settings(c, root, &base, j);
    if (!rc)
        rc = check_rule_measured(c, root, &base, j);
    if (!rc)
        rc = expand(c, root, ax, &base, force, j);
    job_axes_free(ax);
    return rc;
}

static int load_text(const char *text, size_t len, const char *fname, int force, int old_default,
                     job **out, char *err, size_t errlen)
{
    yaml_ctx c = {NULL, fname, err, errlen, 0};
    yaml_parser_t ps;
    yaml_document_t doc;
    *out = NULL;
    job *j = calloc(1, sizeof *j);
    if (!j) {
        err_set(err, errlen, "%s: out of memory", fname);
        return -1;
    }
    snprintf(j->file, sizeof j->file, "%s", fname);
    if (yc_prescan(&c, text, len)) {
        job_free(j);
        return -1;
    }
    if (!yaml_parser_initialize(&ps)) {
        job_free(j);
        err_set(err, errlen, "%s: out of memory", fname);
        return -1;
    }
    yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
    if (!yaml_parser_load(&ps, &doc)) {
        yc_syntax_error(&c, &ps, text, len);
        yaml_parser_delete(&ps);
        job_free(j);
        return -1;
    }
    c.doc = &doc;
    int rc = walk(&c, yaml_document_get_root_node(&doc), force, old_default, j);
    yaml_document_delete(&doc);
    yaml_parser_delete(&ps);
    if (rc == 0) {
        j->yaml = malloc(len + 1);
        if (!j->yaml) {
            err_set(err, errlen, "%s: out of memory", fname);
            rc = -1;
        } else {
            memcpy(j->yaml, text, len);
            j->yaml[len] = 0;
            j->yaml_len = len;
            canon_hex64(canon_fnv1a64(text, len), j->yaml_hash);
        }
    }
    if (rc) {
        job_free(j);
        return -1;
    }
    *out = j;
    return 0;
}

int job_load_text(const char *text, size_t len, const char *fname, int force, job **out, char *err,
                  size_t errlen)
{
    return load_text(text, len, fname, force, 0, out, err, errlen);
}

int job_span_defaulted(const job *j)
{
    for (int i = 0; !j->span_named && i < j->n_points; i++)
        if (j->points[i].p.net.rho_m > 0)
            return 1;
    return 0;
}

int job_load(const char *path, int force, job **out, char *err, size_t errlen)
{
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) {
        err_set(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (!buf) {
            fclose(f);
            err_set(err, errlen, "%s: out of memory", path);
            return -1;
        }
        len += fread(buf + len, 1, cap - len, f);
        if (len < cap)
            break;
        if (cap >= (size_t)16 << 20) {
            free(buf);
            fclose(f);
            err_set(err, errlen, "%s: larger than 16 MiB: not a job file", path);
            return -1;
        }
        char *nb = realloc(buf, cap * 2);
        if (!nb)
            free(buf);
        buf = nb;
        cap *= 2;
    }
    int bad = ferror(f), e = errno; /* e.g. EISDIR: fopen accepts a directory */
    fclose(f);
    if (bad) {
        free(buf);
        err_set(err, errlen, "%s: cannot read: %s", path, strerror(e));
        return -1;
    }
    if (memchr(buf, 0, len)) {
        free(buf);
        err_set(err, errlen, "%s: contains NUL bytes: not a YAML job file", path);
        return -1;
    }
    int rc = job_load_text(buf, len, path, force, out, err, errlen);
    free(buf);
    return rc;
}

int job_point_find(const char *const *yaml, int n_yaml, const char *hash, uint64_t seed,
                   realize_params *p)
{
    int found = 0;
    /* a text without motor_span made segment points before strand was the default: a point's
     * hash names its span, so trying both defaults finds the one it was made with */
    for (int k = 0; k < 2 * n_yaml && !found; k++) {
        job *j = NULL;
        char err[1024];
        const char *t = yaml[k / 2];
        if (load_text(t, strlen(t), "stored job", 1, k % 2, &j, err, sizeof err))
            continue; /* a job file this build no longer reads: try the older ones */
        for (int i = 0; i < j->n_points && !found; i++)
            if (!strcmp(j->points[i].hash, hash)) {
                *p = j->points[i].p;
                p->net.seed = seed;
                found = 1;
            }
        job_free(j);
    }
    return found;
}

void job_free(job *j)
{
    if (!j)
        return;
    free(j->points);
    free(j->yaml);
    free(j);
}