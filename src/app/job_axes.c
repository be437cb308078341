/* job_axes.c - the grid axes of a job file (job_axes.h): each axis as a value, a list or a
 * logspace/linspace range, every value checked by the core (net_params_check), repeats
 * refused, and the zip groups that vary axes together. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "job_axes.h"
#include "names.h"

enum { K_INT, K_REAL, K_MOTOR, K_SPAN };
static const struct {
    const char *key;
    int kind;
} axis_def[N_AX] = {{"W", K_INT},   {"Q", K_REAL},      {"kappa", K_REAL}, {"rho_M", K_REAL},
                    {"f0", K_REAL}, {"motor", K_MOTOR}, {"n_sub", K_INT},  {"motor_span", K_SPAN}};
const char *const job_axis_keys[] = {"W",     "Q",     "kappa",      "rho_M", "f0",
                                     "motor", "n_sub", "motor_span", NULL};

/* A value of axis a (or, for rel, a multiplier of a relative axis: >= 0, its product is
 * checked at the point, job_axes_value), quoted as written at at where it is a scalar. */
static int check_value_as(yaml_ctx *c, int a, double v, yaml_node_t *at, const char *t,
                          const char *how);

static int check_axis_value(yaml_ctx *c, int a, double v, yaml_node_t *at, int rel)
{
    char t[40];
    if (rel) {
        if (!(v >= 0))
            return YC_FAIL(c, at, "%s: the multiple %s is out of range (>= 0)", job_axis_keys[a],
                           canon_format_double(v, t, sizeof t));
        return 0;
    }
    if (at->type == YAML_SCALAR_NODE) /* quote the value as written */
        snprintf(t, sizeof t, "%s", yc_stext(at));
    else
        canon_format_double(v, t, sizeof t);
    return check_value_as(c, a, v, at, t, NULL);
}

/* The range check of value v of axis a, written t, reported at at: its range is the core's
 * (net_params_check, on the defaults with v set), the job file's own limits on the grid's size
 * (JOB_MAX_W, JOB_MAX_N_SUB) on top; how, where not NULL, says how v was computed (a relative
 * axis's "M x AXIS V") after the core's message. */
static int check_value_as(yaml_ctx *c, int a, double v, yaml_node_t *at, const char *t,
                          const char *how)
{
    net_params q;
    net_params_default(&q);
    switch (a) { /* the integer axes are integers within +-1e9 (axis_scalar) or a range's */
    case AX_W:
        if (v > JOB_MAX_W)
            return YC_FAIL(c, at, "W: %s is out of range (W <= %d in a job file)", t, JOB_MAX_W);
        q.W = (int)fmax(v, -1e9);
        break;
    case AX_Q:
        q.Q = v;
        break;
    case AX_KAPPA:
        q.kappa = v;
        break;
    case AX_RHO:
        q.rho_m = v;
        break;
    case AX_F0:
        q.f0 = v;
        break;
    case AX_NSUB:
        if (v > JOB_MAX_N_SUB)
            return YC_FAIL(c, at, "n_sub: %s is out of range (n_sub <= %d in a job file)", t,
                           JOB_MAX_N_SUB);
        q.n_sub = (int)fmax(v, -1e9);
        break;
    }
    char err[200];
    if (net_params_check(&q, err, sizeof err))
        return how ? YC_FAIL(c, at, "%s; %s = %s", err, axis_def[a].key, how)
                   : YC_FAIL(c, at, "%s", err);
    return 0;
}

static int axis_push(axis *ax, double v, yaml_node_t *at)
{
    if (ax->n == ax->cap) { /* doubling: a 10^6-value range is not 10^6 reallocs */
        int cap = ax->cap ? 2 * ax->cap : 8;
        double *nv = realloc(ax->v, (size_t)cap * sizeof *nv);
        if (!nv)
            return -1;
        ax->v = nv;
        yaml_node_t **na = realloc(ax->at, (size_t)cap * sizeof *na);
        if (!na)
            return -1;
        ax->at = na;
        ax->cap = cap;
    }
    ax->v[ax->n] = v;
    ax->at[ax->n] = at;
    ax->n++;
    return 0;
}

/* One written value of axis a (a scalar node). */
static int axis_scalar(yaml_ctx *c, int a, yaml_node_t *n, double *v, int rel)
{
    if (axis_def[a].kind == K_MOTOR || axis_def[a].kind == K_SPAN) {
        int i, motor = axis_def[a].kind == K_MOTOR;
        if (yc_get_choice(c, n, axis_def[a].key, motor ? motor_names : span_names, &i))
            return -1;
        *v = i;
        return 0;
    }
    if (axis_def[a].kind == K_INT) {
        long long i;
        if (yc_get_int(c, n, axis_def[a].key, &i))
            return -1;
        if (i < -1000000000LL || i > 1000000000LL)
            return YC_FAIL(c, n, "%s: the integer '%s' is out of range", axis_def[a].key,
                           yc_stext(n));
        *v = (double)i;
    } else if (yc_get_double(c, n, axis_def[a].key, v))
        return -1;
    return check_axis_value(c, a, *v, n, rel);
}

/* Rounds a generated value to 15 significant digits, so that computed grid values are the
 * short decimals a user would write (1e-4, not 1.0000000000000002e-04). */
static double round15(double x)
{
    char b[40];
    snprintf(b, sizeof b, "%.15g", x);
    return strtod(b, NULL);
}

#define MAX_RANGE_N 1000000

static int range_values(yaml_ctx *c, int a, axis *ax, yaml_node_t *map, yaml_node_t *k,
                        yaml_node_t *seq, int rel);

static int axis_range(yaml_ctx *c, int a, axis *ax, yaml_node_t *map)
{
    static const char *const range_names[] = {"logspace", "linspace", NULL};
    const char *key = axis_def[a].key;
    if (axis_def[a].kind == K_MOTOR)
        return YC_FAIL(c, map,
                       "motor: expected dipole, restlength or a list of them, got a mapping");
    if (axis_def[a].kind == K_SPAN)
        return YC_FAIL(c, map,
                       "motor_span: expected segment, strand or a list of them, got a mapping");
    if (yc_check_keys(c, map, "range key", range_names))
        return -1;
    int npairs = (int)(map->data.mapping.pairs.top - map->data.mapping.pairs.start);
    if (npairs != 1)
        return YC_FAIL(c, map, "%s: a range takes exactly one of logspace or linspace", key);
    return range_values(c, a, ax, map, yc_node(c, map->data.mapping.pairs.start->key),
                        yc_node(c, map->data.mapping.pairs.start->value), 0);
}

/* The values of the range k: seq (logspace or linspace [a, b, n]) of the mapping map. */
static int range_values(yaml_ctx *c, int a, axis *ax, yaml_node_t *map, yaml_node_t *k,
                        yaml_node_t *seq, int rel)
{
    const char *key = axis_def[a].key;
    int logsp = !strcmp(yc_stext(k), "logspace");
    const char *rn = yc_stext(k);
    if (seq->type != YAML_SEQUENCE_NODE ||
        seq->data.sequence.items.top - seq->data.sequence.items.start != 3)
        return YC_FAIL(c, seq, "%s: %s takes a list of three values [a, b, n]", key, rn);
    yaml_node_item_t *it = seq->data.sequence.items.start;
    char what[48];
    double lo, hi;
    long long n;
    snprintf(what, sizeof what, "%s: %s a", key, rn);
    if (yc_get_double(c, yc_node(c, it[0]), what, &lo))
        return -1;
    snprintf(what, sizeof what, "%s: %s b", key, rn);
    if (yc_get_double(c, yc_node(c, it[1]), what, &hi))
        return -1;
    snprintf(what, sizeof what, "%s: %s n", key, rn);
    if (yc_get_int(c, yc_node(c, it[2]), what, &n))
        return -1;
    if (n < 1)
        return YC_FAIL(c, yc_node(c, it[2]), "%s: %s n must be >= 1, got %lld", key, rn, n);
    if (n > MAX_RANGE_N)
        return YC_FAIL(c, yc_node(c, it[2]), "%s: %s n must be <= %d, got %lld", key, rn,
                       MAX_RANGE_N, n);
    if (logsp && !(lo > 0))
        return YC_FAIL(c, yc_node(c, it[0]), "%s: logspace a must be > 0, got %s", key,
                       yc_stext(yc_node(c, it[0])));
    if (logsp && !(hi > 0))
        return YC_FAIL(c, yc_node(c, it[1]), "%s: logspace b must be > 0, got %s", key,
                       yc_stext(yc_node(c, it[1])));
    for (long long i = 0; i < n; i++) {
        double t = n > 1 ? (double)i / (double)(n - 1) : 0, v;
        if (i == 0)
            v = lo;
        else if (i == n - 1)
            v = hi;
        else if (logsp)
            v = round15(pow(10, log10(lo) + t * (log10(hi) - log10(lo))));
        else
            v = round15(lo + t * (hi - lo));
        if (axis_def[a].kind == K_INT && v != floor(v)) {
            char tv[32];
            return YC_FAIL(c, map, "%s: %s gives %s, not an integer", key, rn,
                           canon_format_double(v, tv, sizeof tv));
        }
        if (check_axis_value(c, a, v, map, rel))
            return -1;
        if (axis_push(ax, v, map))
            return YC_FAIL(c, map, "out of memory");
    }
    return 0;
}

/* The first row (of n rows of w doubles) equal to an earlier one: sets *second to the
 * smallest such index and *first to the earliest row it repeats. Returns 1 if found, 0 if all
 * rows differ, -1 on allocation failure. O(n log n): a pairwise check would hang on a long
 * axis or zip group (two zipped 10^6-value ranges). */
typedef struct {
    const double *row;
    int w, idx;
} row_ref;

static int row_diff(const row_ref *x, const row_ref *y)
{
    for (int k = 0; k < x->w; k++)
        if (x->row[k] != y->row[k])
            return x->row[k] < y->row[k] ? -1 : 1;
    return 0;
}

static int row_cmp(const void *a, const void *b)
{
    const row_ref *x = a, *y = b;
    int d = row_diff(x, y);
    return d ? d : (x->idx > y->idx) - (x->idx < y->idx);
}

static int first_repeat(const double *rows, int n, int w, int *first, int *second)
{
    row_ref *r = malloc((size_t)(n > 0 ? n : 1) * sizeof *r);
    if (!r)
        return -1;
    for (int i = 0; i < n; i++)
        r[i] = (row_ref){rows + (size_t)i * (size_t)w, w, i};
    qsort(r, (size_t)n, sizeof *r, row_cmp);
    int found = 0;
    for (int i = 0; i < n;) {
        int e = i + 1;
        while (e < n && row_diff(&r[e], &r[i]) == 0)
            e++;
        if (e - i > 1 && (!found || r[i + 1].idx < *second))
            *first = r[i].idx, *second = r[i + 1].idx, found = 1;
        i = e;
    }
    free(r);
    return found;
}

static int axis_relative(yaml_ctx *c, int a, axis *ax, yaml_node_t *map);

static int axis_parse(yaml_ctx *c, int a, axis *ax, yaml_node_t *n, int rel)
{
    const char *key = axis_def[a].key;
    double v;
    if (n->type == YAML_MAPPING_NODE && !rel && yc_lookup(c, n, "times", NULL))
        return axis_relative(c, a, ax, n);
    if (n->type == YAML_MAPPING_NODE)
        return axis_range(c, a, ax, n);
    if (n->type == YAML_SCALAR_NODE) {
        if (axis_scalar(c, a, n, &v, rel))
            return -1;
        return axis_push(ax, v, n) ? YC_FAIL(c, n, "out of memory") : 0;
    }
    if (n->data.sequence.items.start == n->data.sequence.items.top)
        return YC_FAIL(c, n, "%s: empty axis (give at least one value)", key);
    /* the values in order up to the first bad one; then a repeat before it is reported
     * instead, as if each value had been checked against the earlier ones */
    int bad = 0;
    for (yaml_node_item_t *it = n->data.sequence.items.start;
         !bad && it < n->data.sequence.items.top; it++) {
        yaml_node_t *e = yc_node(c, *it);
        if (e->type != YAML_SCALAR_NODE)
            bad = YC_FAIL(c, e, "%s: a list of values cannot contain %s", key, yc_kind_name(e));
        else if (axis_scalar(c, a, e, &v, rel))
            bad = -1;
        else if (axis_push(ax, v, e))
            return YC_FAIL(c, e, "out of memory");
    }
    int j, i, rep = first_repeat(ax->v, ax->n, 1, &j, &i);
    if (rep < 0)
        return YC_FAIL(c, n, "out of memory");
    if (rep)
        return YC_FAIL(c, ax->at[i], "%s: the value %s appears twice (first at line %d)", key,
                       yc_stext(ax->at[i]), (int)ax->at[j]->start_mark.line + 1);
    return bad;
}

/* An axis in multiples of another, {times: AXIS, values: [...]} or {times: AXIS, logspace:
 * [...]} (or linspace): its value at a point is the multiple times the point's value of AXIS
 * (job_axes_value), e.g. f0 in units of kappa. */
static int axis_relative(yaml_ctx *c, int a, axis *ax, yaml_node_t *map)
{
    static const char *const rel_keys[] = {"times", "values", "logspace", "linspace", NULL};
    const char *key = axis_def[a].key;
    if (axis_def[a].kind != K_REAL)
        return YC_FAIL(c, map,
                       "%s: only Q, kappa, rho_M and f0 can be given in multiples of "
                       "another axis",
                       key);
    if (yc_check_keys(c, map, "key of a relative axis", rel_keys))
        return -1;
    if (map->data.mapping.pairs.top - map->data.mapping.pairs.start != 2)
        return YC_FAIL(
            c, map, "%s: a relative axis takes times and one of values, logspace, linspace", key);
    yaml_node_t *t = yc_lookup(c, map, "times", NULL);
    if (yc_get_choice(c, t, "times", job_axis_keys, &ax->times))
        return -1;
    if (axis_def[ax->times].kind != K_REAL || ax->times == a)
        return YC_FAIL(c, t, "%s: times %s: the axis must be another of Q, kappa, rho_M, f0", key,
                       yc_stext(t));
    for (yaml_node_pair_t *pr = map->data.mapping.pairs.start; pr < map->data.mapping.pairs.top;
         pr++) {
        yaml_node_t *k = yc_node(c, pr->key), *v = yc_node(c, pr->value);
        if (!strcmp(yc_stext(k), "values"))
            return v->type == YAML_MAPPING_NODE
                       ? YC_FAIL(c, v, "%s: values: expected a value or a list", key)
                       : axis_parse(c, a, ax, v, 1);
        if (strcmp(yc_stext(k), "times"))
            return range_values(c, a, ax, map, k, v, 1);
    }
    return 0;
}

static int parse_zip(yaml_ctx *c, yaml_node_t *n, axis *ax, int *n_groups)
{
    if (n->type != YAML_SEQUENCE_NODE)
        return YC_FAIL(c, n, "zip: expected a list of axis groups, e.g. [[kappa, f0]]");
    int g = 0;
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top;
         it++, g++) {
        yaml_node_t *grp = yc_node(c, *it);
        if (grp->type != YAML_SEQUENCE_NODE)
            return YC_FAIL(c, grp, "zip: expected a list of axis groups, e.g. [[kappa, f0]]");
        int members = 0, first = -1;
        for (yaml_node_item_t *jt = grp->data.sequence.items.start;
             jt < grp->data.sequence.items.top; jt++) {
            yaml_node_t *e = yc_node(c, *jt);
            int a;
            if (yc_get_choice(c, e, "zip axis", job_axis_keys, &a))
                return -1;
            if (!ax[a].node)
                return YC_FAIL(c, e, "zip: '%s' is not given as an axis in this job",
                               axis_def[a].key);
            if (ax[a].group >= 0)
                return YC_FAIL(c, e, "zip: '%s' is already zipped", axis_def[a].key);
            ax[a].group = g;
            if (first < 0)
                first = a;
            else if (ax[a].n != ax[first].n)
                return YC_FAIL(
                    c, e,
                    "zip: '%s' has %d values but '%s' has %d (zipped axes need equal lengths)",
                    axis_def[a].key, ax[a].n, axis_def[first].key, ax[first].n);
            members++;
        }
        if (members < 2)
            return YC_FAIL(c, grp, "zip: a group needs at least two axes");
        /* zipped tuples must be distinct, or the grid would hold a point twice */
        int nv = ax[first].n, i, j;
        double *rows = malloc((size_t)nv * (size_t)members * sizeof *rows);
        if (!rows)
            return YC_FAIL(c, grp, "out of memory");
        for (int r = 0; r < nv; r++)
            for (int a = 0, m = 0; a < N_AX; a++)
                if (ax[a].group == g)
                    rows[(size_t)r * (size_t)members + (size_t)m++] = ax[a].v[r];
        int rep = first_repeat(rows, nv, members, &j, &i);
        free(rows);
        if (rep < 0)
            return YC_FAIL(c, grp, "out of memory");
        if (rep)
            return YC_FAIL(c, grp, "zip: entries %d and %d of this group are the same point", j + 1,
                           i + 1);
    }
    *n_groups = g;
    return 0;
}

static int check_relative(yaml_ctx *c, const axis *ax);

int job_axes_read(yaml_ctx *c, yaml_node_t *root, const realize_params *base, axis *ax)
{
    memset(ax, 0, N_AX * sizeof *ax);
    for (int a = 0; a < N_AX; a++)
        ax[a].group = ax[a].times = -1;
    yaml_node_t *v, *k;
    int n_groups = 0, bad = 0;
    for (int a = 0; a < N_AX; a++) /* every axis checked, each error reported */
        if ((v = yc_lookup(c, root, axis_def[a].key, &k))) {
            ax[a].node = v;
            ax[a].keynode = k;
            if (axis_parse(c, a, &ax[a], v, 0))
                bad = -1;
        }
    if (bad)
        return -1;
    double def[N_AX] = {base->net.W,  base->net.Q,     base->net.kappa, base->net.rho_m,
                        base->net.f0, base->net.motor, base->net.n_sub, base->net.span};
    for (int a = 0; a < N_AX; a++)
        if (!ax[a].node && axis_push(&ax[a], def[a], NULL))
            return yc_fail_at(c, 1, 1, "out of memory");
    if ((v = yc_lookup(c, root, "zip", NULL)) && parse_zip(c, v, ax, &n_groups))
        return -1;
    return check_relative(c, ax);
}

/* A relative axis scales an axis that is not relative itself, and whose values are > 0 (a
 * 0 would give every multiple the same value: one point many times). */
static int check_relative(yaml_ctx *c, const axis *ax)
{
    for (int a = 0; a < N_AX; a++) {
        int b = ax[a].times;
        if (b < 0)
            continue;
        if (ax[b].times >= 0)
            return YC_FAIL(c, ax[a].node, "%s: times %s, but %s is itself given in multiples",
                           axis_def[a].key, axis_def[b].key, axis_def[b].key);
        for (int i = 0; i < ax[b].n; i++)
            if (!(ax[b].v[i] > 0)) {
                char t[32];
                canon_format_double(ax[b].v[i], t, sizeof t);
                return ax[b].at[i]
                           ? YC_FAIL(c, ax[b].at[i],
                                     "%s: %s cannot scale %s (given in multiples of %s): "
                                     "every value must be > 0",
                                     axis_def[b].key, t, axis_def[a].key, axis_def[b].key)
                           : YC_FAIL(c, ax[a].node,
                                     "%s: in multiples of %s, whose value is %s: give %s > 0",
                                     axis_def[a].key, axis_def[b].key, t, axis_def[b].key);
            }
    }
    return 0;
}

int job_axes_value(yaml_ctx *c, const axis *ax, int a, const int *val, double *out)
{
    double m = ax[a].v[val[a]];
    int b = ax[a].times;
    if (b < 0)
        return *out = m, 0;
    *out = round15(m * ax[b].v[val[b]]);
    char t[32], w[120];
    snprintf(w, sizeof w, "%.6g x %s %.6g", m, axis_def[b].key, ax[b].v[val[b]]);
    return check_value_as(c, a, *out, ax[a].at[val[a]], canon_format_double(*out, t, sizeof t), w);
}

long long job_axes_dims(const axis *ax, int *dim_len, int *dim_first, int *nd)
{
    long long n_points = 1;
    *nd = 0;
    for (int a = 0; a < N_AX; a++) {
        int is_first = ax[a].group < 0;
        if (!is_first) {
            is_first = 1;
            for (int b = 0; b < a; b++)
                if (ax[b].group == ax[a].group)
                    is_first = 0;
        }
        if (!is_first)
            continue;
        dim_first[*nd] = a;
        dim_len[(*nd)++] = ax[a].n;
        n_points *= ax[a].n;
        if (n_points > JOB_HARD_MAX_REALIZATIONS)
            break;
    }
    return n_points;
}

void job_axes_free(axis *ax)
{
    for (int a = 0; a < N_AX; a++) {
        free(ax[a].v);
        free(ax[a].at);
    }
}
