/* job.c - the YAML job loader: libyaml's document API for positions, a strict walk of the
 * tree that checks every key and value before anything runs, and the grid expansion into
 * points with canonical texts, hashes and seeds. The format is documented in
 * docs/CAMPAIGNS.md and jobs/example.yaml. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <yaml.h>

#include "job.h"
#include "relax.h"

/* ---------------------------------------------------------------- hashing and seeds */

uint64_t job_fnv1a64(const void *data, size_t n)
{
    const unsigned char *p = data;
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

static uint64_t splitmix64(uint64_t x)
{
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

char *job_format_double(double x, char *buf, size_t len)
{
    if (x == 0) { /* one form for +0 and -0 */
        snprintf(buf, len, "0");
        return buf;
    }
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, len, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    return buf;
}

uint64_t job_seed(uint64_t campaign_seed, int W, double Q, int idx)
{
    char q[32], text[128];
    job_format_double(Q, q, sizeof q);
    int n = snprintf(text, sizeof text, "seed=%llu;W=%d;Q=%s;idx=%d",
                     (unsigned long long)campaign_seed, W, q, idx);
    return splitmix64(job_fnv1a64(text, (size_t)n)) & 0x7fffffffffffffffULL;
}

static void hex64(uint64_t h, char out[17]) { snprintf(out, 17, "%016llx", (unsigned long long)h); }

const char *job_motor_name(motor_model m) { return m == MOTOR_RESTLENGTH ? "restlength" : "dipole"; }

static const char *measure_text(unsigned m, char *buf, size_t len)
{
    static const char *const names[] = {"linear", "ramp", "nonaffine"};
    buf[0] = 0;
    for (int i = 0; i < 3; i++)
        if (m & (1u << i)) {
            size_t l = strlen(buf);
            snprintf(buf + l, len - l, "%s%s", l ? "+" : "", names[i]);
        }
    return buf;
}

typedef struct {
    const char *key;
    char val[40];
} kv;

static int kv_cmp(const void *a, const void *b) { return strcmp(((const kv *)a)->key, ((const kv *)b)->key); }

void job_point_canonical(const realize_params *p, char *buf, size_t len, char hash[17])
{
    kv f[24];
    int n = 0;
#define KV_D(k, x) (f[n].key = (k), job_format_double((x), f[n].val, sizeof f[n].val), n++)
#define KV_I(k, x) (f[n].key = (k), snprintf(f[n].val, sizeof f[n].val, "%d", (x)), n++)
#define KV_S(k, x) (f[n].key = (k), snprintf(f[n].val, sizeof f[n].val, "%s", (x)), n++)
    KV_I("W", p->net.W);
    KV_D("Q", p->net.Q);
    KV_D("kappa", p->net.kappa);
    KV_D("rho_m", p->net.rho_m);
    KV_D("f0", p->net.f0);
    KV_S("motor", job_motor_name(p->net.motor));
    KV_I("n_sub", p->net.n_sub);
    KV_D("motor_eps", p->net.motor_eps);
    KV_D("perturb", p->perturb);
    KV_S("method", p->method);
    KV_D("ftol", p->ftol);
    KV_I("max_iter", p->max_iter);
    KV_D("max_seconds", p->max_seconds > 0 ? p->max_seconds : 0);
    f[n].key = "measure";
    measure_text(p->measure, f[n].val, sizeof f[n].val);
    n++;
    if (p->measure & MEASURE_LINEAR)
        KV_D("fd_dgamma", p->fd_dgamma);
    if (p->measure & MEASURE_RAMP) {
        KV_D("ramp_min", p->ramp_min);
        KV_D("ramp_max", p->ramp_max);
        KV_I("ramp_steps", p->ramp_steps);
        KV_S("ramp_spacing", p->ramp_log ? "log" : "lin");
        KV_D("sigma_c_factor", p->sigma_c_factor);
    }
#undef KV_D
#undef KV_I
#undef KV_S
    qsort(f, (size_t)n, sizeof f[0], kv_cmp);
    size_t used = 0;
    buf[0] = 0;
    for (int i = 0; i < n && used < len; i++)
        used += (size_t)snprintf(buf + used, len - used, "%s=%s;", f[i].key, f[i].val);
    hex64(job_fnv1a64(buf, strlen(buf)), hash);
}

static void point_settings(const realize_params *p, char *buf, size_t len)
{
    char a[32], b[32], c[32], d[32], e[32], m[40];
    int n = snprintf(buf, len, "{\"measure\":\"%s\",\"perturb\":%s,\"relax\":{\"method\":\"%s\","
                               "\"ftol\":%s,\"max_iter\":%d,\"max_seconds\":%s}",
                     measure_text(p->measure, m, sizeof m),
                     job_format_double(p->perturb, a, sizeof a), p->method,
                     job_format_double(p->ftol, b, sizeof b), p->max_iter,
                     job_format_double(p->max_seconds > 0 ? p->max_seconds : 0, c, sizeof c));
    if (n < 0 || (size_t)n >= len)
        return;
    if (p->measure & MEASURE_RAMP)
        n += snprintf(buf + n, len - (size_t)n,
                      ",\"ramp\":{\"min\":%s,\"max\":%s,\"steps\":%d,\"spacing\":\"%s\","
                      "\"sigma_c_factor\":%s}",
                      job_format_double(p->ramp_min, a, sizeof a),
                      job_format_double(p->ramp_max, b, sizeof b), p->ramp_steps,
                      p->ramp_log ? "log" : "lin", job_format_double(p->sigma_c_factor, d, sizeof d));
    if ((size_t)n < len)
        snprintf(buf + n, len - (size_t)n, ",\"motor_eps\":%s}",
                 job_format_double(p->net.motor_eps, e, sizeof e));
}

/* ---------------------------------------------------------------- the checking walk */

typedef struct {
    yaml_document_t *doc;
    const char *file;
    char *err;
    size_t errlen;
} ctx;

__attribute__((format(printf, 4, 5))) static int fail_at(ctx *c, int line, int col,
                                                         const char *fmt, ...)
{
    int n = snprintf(c->err, c->errlen, "%s:%d:%d: ", c->file, line, col);
    if (n >= 0 && (size_t)n < c->errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(c->err + n, c->errlen - (size_t)n, fmt, ap);
        va_end(ap);
    }
    return -1;
}

#define NODE_POS(nd) (int)(nd)->start_mark.line + 1, (int)(nd)->start_mark.column + 1
#define FAIL(c, nd, ...) fail_at((c), NODE_POS(nd), __VA_ARGS__)

static yaml_node_t *node(ctx *c, yaml_node_item_t id) { return yaml_document_get_node(c->doc, id); }

static const char *stext(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }

static const char *kind_name(const yaml_node_t *n)
{
    return n->type == YAML_SEQUENCE_NODE ? "a list" : n->type == YAML_MAPPING_NODE ? "a mapping" : "a value";
}

/* Case-insensitive Levenshtein distance of two short strings. */
static int edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63)
        return 99;
    int row[64];
    for (size_t j = 0; j <= lb; j++)
        row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int up = row[j];
            int cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int best = diag + cost;
            if (row[j] + 1 < best)
                best = row[j] + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

/* The closest of the NULL-terminated names to s, or NULL if none is close. */
static const char *did_you_mean(const char *s, const char *const *names)
{
    const char *best = NULL;
    int bd = 99;
    for (int i = 0; names[i]; i++) {
        int d = edit_distance(s, names[i]);
        if (d < bd) {
            bd = d;
            best = names[i];
        }
    }
    int limit = strlen(s) >= 5 ? 2 : 1;
    return bd <= limit ? best : NULL;
}

static void join_names(const char *const *names, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = 0;
    for (int i = 0; names[i] && used < len; i++)
        used += (size_t)snprintf(buf + used, len - used, "%s%s", i ? ", " : "", names[i]);
}

/* "unknown WHAT 'x' (did you mean 'y'?)" or with the list of known names. */
static int fail_unknown(ctx *c, yaml_node_t *at, const char *what, const char *s,
                        const char *const *names)
{
    const char *dym = did_you_mean(s, names);
    if (dym)
        return FAIL(c, at, "unknown %s '%s' (did you mean '%s'?)", what, s, dym);
    char list[400];
    join_names(names, list, sizeof list);
    return FAIL(c, at, "unknown %s '%s' (known: %s)", what, s, list);
}

/* A mapping's pairs, checked for scalar keys, duplicates and known names. */
static int check_keys(ctx *c, yaml_node_t *map, const char *what, const char *const *names)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = node(c, p->key);
        if (k->type != YAML_SCALAR_NODE)
            return FAIL(c, k, "a key must be a plain name, not %s", kind_name(k));
        int known = 0;
        for (int i = 0; names[i]; i++)
            known |= !strcmp(stext(k), names[i]);
        if (!known)
            return fail_unknown(c, k, what, stext(k), names);
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++) {
            yaml_node_t *k0 = node(c, q->key);
            if (!strcmp(stext(k0), stext(k)))
                return FAIL(c, k, "duplicate key '%s' (first given at line %d)", stext(k),
                            (int)k0->start_mark.line + 1);
        }
    }
    return 0;
}

static yaml_node_t *lookup(ctx *c, yaml_node_t *map, const char *key, yaml_node_t **keynode)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = node(c, p->key);
        if (!strcmp(stext(k), key)) {
            if (keynode)
                *keynode = k;
            return node(c, p->value);
        }
    }
    return NULL;
}

static int is_yaml11_bool(const char *s)
{
    static const char *const b[] = {"y", "yes", "n", "no", "true", "false", "on", "off", NULL};
    for (int i = 0; b[i]; i++)
        if (!strcasecmp(s, b[i]))
            return 1;
    return 0;
}

/* A scalar that should be a number: reject quoted strings, booleans, nulls and anything that
 * is not a plain decimal literal, with a message naming what was found instead. */
static int scalar_numeric(ctx *c, yaml_node_t *n, const char *what, const char *kind)
{
    if (n->type != YAML_SCALAR_NODE)
        return FAIL(c, n, "%s: expected %s, got %s", what, kind, kind_name(n));
    const char *s = stext(n);
    if (n->data.scalar.style == YAML_SINGLE_QUOTED_SCALAR_STYLE ||
        n->data.scalar.style == YAML_DOUBLE_QUOTED_SCALAR_STYLE)
        return FAIL(c, n, "%s: expected %s, got the quoted string \"%s\"", what, kind, s);
    if (n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return FAIL(c, n, "%s: expected %s, got a block of text", what, kind);
    if (!*s || !strcmp(s, "~") || !strcasecmp(s, "null"))
        return FAIL(c, n, "%s: expected %s, got nothing (null)", what, kind);
    if (is_yaml11_bool(s))
        return FAIL(c, n, "%s: expected %s, got the YAML boolean '%s'", what, kind, s);
    return 0;
}

static int is_decimal(const char *s, int integer)
{
    const char *p = s;
    if (*p == '+' || *p == '-')
        p++;
    int digits = 0;
    while (isdigit((unsigned char)*p))
        p++, digits++;
    if (integer)
        return digits > 0 && !*p;
    if (*p == '.') {
        p++;
        while (isdigit((unsigned char)*p))
            p++, digits++;
    }
    if (!digits)
        return 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-')
            p++;
        if (!isdigit((unsigned char)*p))
            return 0;
        while (isdigit((unsigned char)*p))
            p++;
    }
    return !*p;
}

static int get_double(ctx *c, yaml_node_t *n, const char *what, double *out)
{
    if (scalar_numeric(c, n, what, "a number"))
        return -1;
    const char *s = stext(n);
    if (!is_decimal(s, 0))
        return FAIL(c, n, "%s: expected a number, got '%s'", what, s);
    errno = 0;
    double v = strtod(s, NULL);
    if (!isfinite(v) || (errno == ERANGE && fabs(v) > 1))
        return FAIL(c, n, "%s: the number '%s' is out of range", what, s);
    *out = v == 0 ? 0 : v;
    return 0;
}

static int get_int(ctx *c, yaml_node_t *n, const char *what, long long *out)
{
    if (scalar_numeric(c, n, what, "an integer"))
        return -1;
    const char *s = stext(n);
    if (!is_decimal(s, 1))
        return FAIL(c, n, "%s: expected an integer, got '%s'", what, s);
    errno = 0;
    long long v = strtoll(s, NULL, 10);
    if (errno == ERANGE)
        return FAIL(c, n, "%s: the integer '%s' is out of range", what, s);
    *out = v;
    return 0;
}

static int get_string(ctx *c, yaml_node_t *n, const char *what, const char **out)
{
    if (n->type != YAML_SCALAR_NODE)
        return FAIL(c, n, "%s: expected a name, got %s", what, kind_name(n));
    *out = stext(n);
    return 0;
}

/* A string that must be one of names; returns its index. */
static int get_choice(ctx *c, yaml_node_t *n, const char *what, const char *const *names, int *idx)
{
    const char *s = NULL;
    if (get_string(c, n, what, &s))
        return -1;
    for (int i = 0; names[i]; i++)
        if (!strcmp(s, names[i])) {
            *idx = i;
            return 0;
        }
    char label[64];
    snprintf(label, sizeof label, "%s", what);
    return fail_unknown(c, n, label, s, names);
}

/* ---------------------------------------------------------------- axes */

enum { AX_W, AX_Q, AX_KAPPA, AX_RHO, AX_F0, AX_MOTOR, AX_NSUB, N_AX };
enum { K_INT, K_REAL, K_MOTOR };
static const struct {
    const char *key;
    int kind;
} axis_def[N_AX] = {{"W", K_INT},    {"Q", K_REAL},     {"kappa", K_REAL}, {"rho_M", K_REAL},
                    {"f0", K_REAL},  {"motor", K_MOTOR}, {"n_sub", K_INT}};
static const char *const axis_names[] = {"W", "Q", "kappa", "rho_M", "f0", "motor", "n_sub", NULL};
static const char *const motor_names[] = {"dipole", "restlength", NULL};

typedef struct {
    int n, cap;
    double *v;
    yaml_node_t **at; /* the node each value came from (a range's node for generated values) */
    yaml_node_t *node, *keynode; /* NULL when the axis is defaulted */
    int group;        /* zip group, -1 if none */
} axis;

static int check_axis_value(ctx *c, int a, double v, yaml_node_t *at)
{
    char t[40];
    if (at->type == YAML_SCALAR_NODE) /* quote the value as written */
        snprintf(t, sizeof t, "%s", stext(at));
    else
        job_format_double(v, t, sizeof t);
    switch (a) {
    case AX_W:
        if (v < 8 || v > JOB_MAX_W || fmod(v, 2) != 0)
            return FAIL(c, at, "W: %s is out of range (W must be even, 8 <= W <= %d)", t, JOB_MAX_W);
        break;
    case AX_Q:
        if (!(v >= 0 && v < 1))
            return FAIL(c, at, "Q: %s is out of range (0 <= Q < 1)", t);
        break;
    case AX_KAPPA:
        if (!(v >= 0))
            return FAIL(c, at, "kappa: %s is out of range (kappa >= 0)", t);
        break;
    case AX_RHO:
        if (!(v >= 0))
            return FAIL(c, at, "rho_M: %s is out of range (rho_M >= 0)", t);
        break;
    case AX_F0:
        if (!(v >= 0 && v <= 1))
            return FAIL(c, at, "f0: %s is out of range (0 <= f0 <= 1, in units of mu)", t);
        break;
    case AX_NSUB:
        if (v < 1 || v > JOB_MAX_N_SUB)
            return FAIL(c, at, "n_sub: %s is out of range (1 <= n_sub <= %d)", t, JOB_MAX_N_SUB);
        break;
    }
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
static int axis_scalar(ctx *c, int a, yaml_node_t *n, double *v)
{
    if (axis_def[a].kind == K_MOTOR) {
        int i;
        if (get_choice(c, n, "motor", motor_names, &i))
            return -1;
        *v = i;
        return 0;
    }
    if (axis_def[a].kind == K_INT) {
        long long i;
        if (get_int(c, n, axis_def[a].key, &i))
            return -1;
        if (i < -1000000000LL || i > 1000000000LL)
            return FAIL(c, n, "%s: the integer '%s' is out of range", axis_def[a].key, stext(n));
        *v = (double)i;
    } else if (get_double(c, n, axis_def[a].key, v))
        return -1;
    return check_axis_value(c, a, *v, n);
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

static int axis_range(ctx *c, int a, axis *ax, yaml_node_t *map)
{
    static const char *const range_names[] = {"logspace", "linspace", NULL};
    const char *key = axis_def[a].key;
    if (axis_def[a].kind == K_MOTOR)
        return FAIL(c, map, "motor: expected dipole, restlength or a list of them, got a mapping");
    if (check_keys(c, map, "range key", range_names))
        return -1;
    int npairs = (int)(map->data.mapping.pairs.top - map->data.mapping.pairs.start);
    if (npairs != 1)
        return FAIL(c, map, "%s: a range takes exactly one of logspace or linspace", key);
    yaml_node_t *k = node(c, map->data.mapping.pairs.start->key);
    yaml_node_t *seq = node(c, map->data.mapping.pairs.start->value);
    int logsp = !strcmp(stext(k), "logspace");
    const char *rn = stext(k);
    if (seq->type != YAML_SEQUENCE_NODE ||
        seq->data.sequence.items.top - seq->data.sequence.items.start != 3)
        return FAIL(c, seq, "%s: %s takes a list of three values [a, b, n]", key, rn);
    yaml_node_item_t *it = seq->data.sequence.items.start;
    char what[48];
    double lo, hi;
    long long n;
    snprintf(what, sizeof what, "%s: %s a", key, rn);
    if (get_double(c, node(c, it[0]), what, &lo))
        return -1;
    snprintf(what, sizeof what, "%s: %s b", key, rn);
    if (get_double(c, node(c, it[1]), what, &hi))
        return -1;
    snprintf(what, sizeof what, "%s: %s n", key, rn);
    if (get_int(c, node(c, it[2]), what, &n))
        return -1;
    if (n < 1)
        return FAIL(c, node(c, it[2]), "%s: %s n must be >= 1, got %lld", key, rn, n);
    if (n > MAX_RANGE_N)
        return FAIL(c, node(c, it[2]), "%s: %s n must be <= %d, got %lld", key, rn, MAX_RANGE_N, n);
    if (logsp && !(lo > 0))
        return FAIL(c, node(c, it[0]), "%s: logspace a must be > 0, got %s", key, stext(node(c, it[0])));
    if (logsp && !(hi > 0))
        return FAIL(c, node(c, it[1]), "%s: logspace b must be > 0, got %s", key, stext(node(c, it[1])));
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
            return FAIL(c, map, "%s: %s gives %s, not an integer", key, rn,
                        job_format_double(v, tv, sizeof tv));
        }
        if (check_axis_value(c, a, v, map))
            return -1;
        if (axis_push(ax, v, map))
            return FAIL(c, map, "out of memory");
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

static int axis_parse(ctx *c, int a, axis *ax, yaml_node_t *n)
{
    const char *key = axis_def[a].key;
    double v;
    if (n->type == YAML_MAPPING_NODE)
        return axis_range(c, a, ax, n);
    if (n->type == YAML_SCALAR_NODE) {
        if (axis_scalar(c, a, n, &v))
            return -1;
        return axis_push(ax, v, n) ? FAIL(c, n, "out of memory") : 0;
    }
    if (n->data.sequence.items.start == n->data.sequence.items.top)
        return FAIL(c, n, "%s: empty axis (give at least one value)", key);
    /* the values in order up to the first bad one; then a repeat before it is reported
     * instead, as if each value had been checked against the earlier ones */
    int bad = 0;
    for (yaml_node_item_t *it = n->data.sequence.items.start;
         !bad && it < n->data.sequence.items.top; it++) {
        yaml_node_t *e = node(c, *it);
        if (e->type != YAML_SCALAR_NODE)
            bad = FAIL(c, e, "%s: a list of values cannot contain %s", key, kind_name(e));
        else if (axis_scalar(c, a, e, &v))
            bad = -1;
        else if (axis_push(ax, v, e))
            return FAIL(c, e, "out of memory");
    }
    int j, i, rep = first_repeat(ax->v, ax->n, 1, &j, &i);
    if (rep < 0)
        return FAIL(c, n, "out of memory");
    if (rep)
        return FAIL(c, ax->at[i], "%s: the value %s appears twice (first at line %d)", key,
                    stext(ax->at[i]), (int)ax->at[j]->start_mark.line + 1);
    return bad;
}

/* ---------------------------------------------------------------- settings */

static const char *const top_names[] = {"W",       "Q",       "kappa", "rho_M",   "f0",
                                        "motor",   "n_sub",   "zip",   "realizations",
                                        "seed",    "name",    "measure", "ramp",  "relax",
                                        "preset",  "perturb", "max_memory", NULL};

static int parse_measure(ctx *c, yaml_node_t *n, unsigned *out)
{
    static const char *const names[] = {"linear", "ramp", "nonaffine", "sigma_c", NULL};
    static const unsigned flags[] = {MEASURE_LINEAR, MEASURE_RAMP, MEASURE_NONAFFINE,
                                     MEASURE_RAMP | MEASURE_LINEAR};
    *out = 0;
    int i;
    if (n->type == YAML_SCALAR_NODE) {
        if (get_choice(c, n, "measurement", names, &i))
            return -1;
        *out = flags[i];
        return 0;
    }
    if (n->type != YAML_SEQUENCE_NODE)
        return FAIL(c, n, "measure: expected a list of measurements, got a mapping");
    if (n->data.sequence.items.start == n->data.sequence.items.top)
        return FAIL(c, n, "measure: empty list (give at least one of linear, ramp, nonaffine, sigma_c)");
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++) {
        if (get_choice(c, node(c, *it), "measurement", names, &i))
            return -1;
        *out |= flags[i];
    }
    return 0;
}

static int need_mapping(ctx *c, yaml_node_t *n, const char *what)
{
    if (n->type != YAML_MAPPING_NODE)
        return FAIL(c, n, "%s: expected a mapping of settings, got %s", what, kind_name(n));
    return 0;
}

static int parse_ramp(ctx *c, yaml_node_t *n, realize_params *p)
{
    static const char *const names[] = {"min", "max", "steps", "spacing", "sigma_c_factor", NULL};
    static const char *const spacings[] = {"log", "lin", NULL};
    if (need_mapping(c, n, "ramp") || check_keys(c, n, "ramp key", names))
        return -1;
    yaml_node_t *v;
    long long steps;
    int sp;
    if ((v = lookup(c, n, "min", NULL)) && get_double(c, v, "ramp.min", &p->ramp_min))
        return -1;
    if ((v = lookup(c, n, "max", NULL)) && get_double(c, v, "ramp.max", &p->ramp_max))
        return -1;
    if ((v = lookup(c, n, "steps", NULL))) {
        if (get_int(c, v, "ramp.steps", &steps))
            return -1;
        if (steps < 2 || steps > 100000)
            return FAIL(c, v, "ramp.steps: %lld is out of range (2 <= steps <= 100000)", steps);
        p->ramp_steps = (int)steps;
    }
    if ((v = lookup(c, n, "spacing", NULL))) {
        if (get_choice(c, v, "spacing", spacings, &sp))
            return -1;
        p->ramp_log = sp == 0;
    }
    if ((v = lookup(c, n, "sigma_c_factor", NULL))) {
        if (get_double(c, v, "ramp.sigma_c_factor", &p->sigma_c_factor))
            return -1;
        if (!(p->sigma_c_factor > 1))
            return FAIL(c, v, "ramp.sigma_c_factor: %s is out of range (> 1)", stext(v));
    }
    if (!(p->ramp_min >= 0))
        return FAIL(c, n, "ramp: min must be >= 0");
    if (p->ramp_log && !(p->ramp_min > 0))
        return FAIL(c, n, "ramp: min must be > 0 with log spacing");
    if (!(p->ramp_max > p->ramp_min)) {
        yaml_node_t *at = lookup(c, n, "max", NULL);
        return FAIL(c, at ? at : n, "ramp: max must be larger than min");
    }
    return 0;
}

static int apply_preset(ctx *c, yaml_node_t *n, realize_params *p)
{
    static const char *const presets[] = {"fast", "accurate", NULL};
    int i;
    if (get_choice(c, n, "preset", presets, &i))
        return -1;
    realize_params_preset(p, presets[i]); /* the values live with the pipeline */
    return 0;
}

static int parse_relax(ctx *c, yaml_node_t *n, realize_params *p)
{
    static const char *const names[] = {"method", "ftol", "max_iter", "max_seconds", NULL};
    if (need_mapping(c, n, "relax") || check_keys(c, n, "relax key", names))
        return -1;
    yaml_node_t *v;
    if ((v = lookup(c, n, "method", NULL))) {
        const char *s = NULL;
        if (get_string(c, v, "relax.method", &s))
            return -1;
        if (!relax_method_find(s)) {
            const char *names_m[16];
            char buf[256], *save = NULL;
            int k = 0;
            snprintf(buf, sizeof buf, "%s", relax_method_names());
            for (char *t = strtok_r(buf, ", ", &save); t && k < 15; t = strtok_r(NULL, ", ", &save))
                names_m[k++] = t;
            names_m[k] = NULL;
            return fail_unknown(c, v, "relax.method", s, names_m);
        }
        if (strlen(s) >= sizeof p->method)
            return FAIL(c, v, "relax.method: name too long");
        snprintf(p->method, sizeof p->method, "%s", s);
    }
    if ((v = lookup(c, n, "ftol", NULL))) {
        if (get_double(c, v, "relax.ftol", &p->ftol))
            return -1;
        if (!(p->ftol > 0))
            return FAIL(c, v, "relax.ftol: %s is out of range (ftol > 0)", stext(v));
    }
    if ((v = lookup(c, n, "max_iter", NULL))) {
        long long it;
        if (get_int(c, v, "relax.max_iter", &it))
            return -1;
        if (it < 0 || it > 2000000000LL)
            return FAIL(c, v, "relax.max_iter: %lld is out of range (>= 0; 0 means the method's "
                              "default)", it);
        p->max_iter = (int)it;
    }
    if ((v = lookup(c, n, "max_seconds", NULL))) {
        if (get_double(c, v, "relax.max_seconds", &p->max_seconds))
            return -1;
        if (!(p->max_seconds >= 0))
            return FAIL(c, v, "relax.max_seconds: %s is out of range (>= 0; 0 means none)", stext(v));
    }
    return 0;
}

static int parse_zip(ctx *c, yaml_node_t *n, axis *ax, int *n_groups)
{
    if (n->type != YAML_SEQUENCE_NODE)
        return FAIL(c, n, "zip: expected a list of axis groups, e.g. [[kappa, f0]]");
    int g = 0;
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++, g++) {
        yaml_node_t *grp = node(c, *it);
        if (grp->type != YAML_SEQUENCE_NODE)
            return FAIL(c, grp, "zip: expected a list of axis groups, e.g. [[kappa, f0]]");
        int members = 0, first = -1;
        for (yaml_node_item_t *jt = grp->data.sequence.items.start; jt < grp->data.sequence.items.top; jt++) {
            yaml_node_t *e = node(c, *jt);
            int a;
            if (get_choice(c, e, "zip axis", axis_names, &a))
                return -1;
            if (!ax[a].node)
                return FAIL(c, e, "zip: '%s' is not given as an axis in this job", axis_def[a].key);
            if (ax[a].group >= 0)
                return FAIL(c, e, "zip: '%s' is already zipped", axis_def[a].key);
            ax[a].group = g;
            if (first < 0)
                first = a;
            else if (ax[a].n != ax[first].n)
                return FAIL(c, e, "zip: '%s' has %d values but '%s' has %d (zipped axes need equal lengths)",
                            axis_def[a].key, ax[a].n, axis_def[first].key, ax[first].n);
            members++;
        }
        if (members < 2)
            return FAIL(c, grp, "zip: a group needs at least two axes");
        /* zipped tuples must be distinct, or the grid would hold a point twice */
        int nv = ax[first].n, i, j;
        double *rows = malloc((size_t)nv * (size_t)members * sizeof *rows);
        if (!rows)
            return FAIL(c, grp, "out of memory");
        for (int r = 0; r < nv; r++)
            for (int a = 0, m = 0; a < N_AX; a++)
                if (ax[a].group == g)
                    rows[(size_t)r * (size_t)members + (size_t)m++] = ax[a].v[r];
        int rep = first_repeat(rows, nv, members, &j, &i);
        free(rows);
        if (rep < 0)
            return FAIL(c, grp, "out of memory");
        if (rep)
            return FAIL(c, grp, "zip: entries %d and %d of this group are the same point", j + 1, i + 1);
    }
    *n_groups = g;
    return 0;
}

/* ---------------------------------------------------------------- syntax and loading */

static void syntax_error(ctx *c, yaml_parser_t *ps, const char *text, size_t len)
{
    int line = (int)ps->problem_mark.line + 1, col = (int)ps->problem_mark.column + 1;
    if (ps->error == YAML_READER_ERROR) { /* the reader reports a byte offset only */
        line = 1, col = 1;
        for (size_t i = 0; i < ps->problem_offset && i < len; i++) {
            if (text[i] == '\n')
                line++, col = 1;
            else
                col++;
        }
        fail_at(c, line, col, "YAML syntax error: %s", ps->problem ? ps->problem : "unreadable");
        return;
    }
    if (ps->context)
        fail_at(c, line, col, "YAML syntax error: %s (%s at line %d)", ps->problem, ps->context,
                (int)ps->context_mark.line + 1);
    else
        fail_at(c, line, col, "YAML syntax error: %s", ps->problem ? ps->problem : "unknown");
}

/* A job nests at most 3 deep (zip: [[kappa, f0]]); anything far deeper is not a job file. */
#define JOB_MAX_DEPTH 64

/* A pass with the event API before loading: refuses aliases outright (simple, and immune to
 * alias bombs: a document API load would share the aliased nodes but our walk would not),
 * more than one document and absurd nesting, and reports syntax errors. */
static int prescan(ctx *c, const char *text, size_t len)
{
    yaml_parser_t ps;
    yaml_event_t ev;
    int rc = 0, docs = 0, done = 0, depth = 0;
    if (!yaml_parser_initialize(&ps))
        return fail_at(c, 1, 1, "out of memory");
    yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
    while (!done && rc == 0) {
        if (!yaml_parser_parse(&ps, &ev)) {
            syntax_error(c, &ps, text, len);
            rc = -1;
            break;
        }
        if (ev.type == YAML_ALIAS_EVENT)
            rc = fail_at(c, (int)ev.start_mark.line + 1, (int)ev.start_mark.column + 1,
                         "aliases are not allowed (*%s): write the value out",
                         (const char *)ev.data.alias.anchor);
        else if (ev.type == YAML_DOCUMENT_START_EVENT && ++docs > 1)
            rc = fail_at(c, (int)ev.start_mark.line + 1, (int)ev.start_mark.column + 1,
                         "a job file holds one YAML document, found a second one");
        else if ((ev.type == YAML_SEQUENCE_START_EVENT || ev.type == YAML_MAPPING_START_EVENT) &&
                 ++depth > JOB_MAX_DEPTH)
            /* libyaml's scanner costs O(depth) per token in flow context: 10^5 nested [ take
             * minutes; stopping here leaves it at most ~1024 characters of look-ahead */
            rc = fail_at(c, (int)ev.start_mark.line + 1, (int)ev.start_mark.column + 1,
                         "lists and mappings nested more than %d deep: not a job file",
                         JOB_MAX_DEPTH);
        else if (ev.type == YAML_SEQUENCE_END_EVENT || ev.type == YAML_MAPPING_END_EVENT)
            depth--;
        done = ev.type == YAML_STREAM_END_EVENT;
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&ps);
    return rc;
}

static void basename_noext(const char *path, char *out, size_t len)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    snprintf(out, len, "%s", b);
    char *dot = strrchr(out, '.');
    if (dot && dot != out)
        *dot = 0;
}

static int walk(ctx *c, yaml_node_t *root, int force, job *j)
{
    axis ax[N_AX];
    realize_params base;
    int rc = -1, n_groups = 0;
    memset(ax, 0, sizeof ax);
    for (int a = 0; a < N_AX; a++)
        ax[a].group = -1;
    realize_params_default(&base);
    base.gamma = 0;
    base.relax = 1;
    base.net.seed = 0;

    if (!root)
        return fail_at(c, 1, 1, "the job file is empty");
    if (root->type != YAML_MAPPING_NODE)
        return FAIL(c, root, "a job file is a mapping of keys (e.g. 'kappa: 1e-3'), not %s",
                    root->type == YAML_SEQUENCE_NODE ? "a list" : "a single value");
    if (check_keys(c, root, "key", top_names))
        return -1;

    yaml_node_t *v, *k;
    for (int a = 0; a < N_AX; a++)
        if ((v = lookup(c, root, axis_def[a].key, &k))) {
            ax[a].node = v;
            ax[a].keynode = k;
            if (axis_parse(c, a, &ax[a], v))
                goto out;
        }
    {
        double def[N_AX] = {base.net.W,  base.net.Q,  base.net.kappa, base.net.rho_m,
                            base.net.f0, base.net.motor, base.net.n_sub};
        for (int a = 0; a < N_AX; a++)
            if (!ax[a].node && axis_push(&ax[a], def[a], NULL)) {
                fail_at(c, 1, 1, "out of memory");
                goto out;
            }
    }
    if ((v = lookup(c, root, "zip", NULL)) && parse_zip(c, v, ax, &n_groups))
        goto out;

    j->realizations = 1;
    if ((v = lookup(c, root, "realizations", NULL))) {
        long long r;
        if (get_int(c, v, "realizations", &r))
            goto out;
        if (r < 1 || r > 1000000) {
            FAIL(c, v, "realizations: %lld is out of range (1 <= realizations <= 1000000)", r);
            goto out;
        }
        j->realizations = (int)r;
    }
    j->seed = 1;
    if ((v = lookup(c, root, "seed", &k))) {
        long long s;
        if (get_int(c, v, "seed", &s))
            goto out;
        if (s < 0) {
            FAIL(c, v, "seed: %lld is out of range (seed >= 0)", s);
            goto out;
        }
        j->seed = (uint64_t)s;
        j->seed_line = (int)k->start_mark.line + 1;
        j->seed_col = (int)k->start_mark.column + 1;
    }
    basename_noext(c->file, j->name, sizeof j->name);
    if ((v = lookup(c, root, "name", NULL))) {
        const char *s = NULL;
        if (get_string(c, v, "name", &s))
            goto out;
        if (!*s || strlen(s) >= sizeof j->name) {
            FAIL(c, v, "name: must be 1 to %d characters", (int)sizeof j->name - 1);
            goto out;
        }
        for (const char *q = s; *q; q++)
            if (iscntrl((unsigned char)*q)) {
                FAIL(c, v, "name: control characters are not allowed");
                goto out;
            }
        snprintf(j->name, sizeof j->name, "%s", s);
    }
    base.measure = MEASURE_LINEAR;
    if ((v = lookup(c, root, "measure", NULL)) && parse_measure(c, v, &base.measure))
        goto out;
    if ((v = lookup(c, root, "ramp", NULL)) && parse_ramp(c, v, &base))
        goto out;
    /* the preset first, then explicit relax settings on top, whatever the key order */
    if ((v = lookup(c, root, "preset", NULL)) && apply_preset(c, v, &base))
        goto out;
    if ((v = lookup(c, root, "relax", NULL)) && parse_relax(c, v, &base))
        goto out;
    if ((v = lookup(c, root, "max_memory", NULL))) { /* not part of any point's canonical text */
        if (get_double(c, v, "max_memory", &j->max_memory_gb))
            goto out;
        if (!(j->max_memory_gb > 0)) {
            FAIL(c, v, "max_memory: %s is out of range (> 0, in GB)", stext(v));
            goto out;
        }
    }
    if ((v = lookup(c, root, "perturb", NULL))) {
        if (get_double(c, v, "perturb", &base.perturb))
            goto out;
        if (!(base.perturb >= 0 && base.perturb <= 0.1)) {
            FAIL(c, v, "perturb: %s is out of range (0 <= perturb <= 0.1, in l0)", stext(v));
            goto out;
        }
    }

    /* dimensions of the product: each free axis, and each zip group as one */
    int dim_len[N_AX], dim_first[N_AX], nd = 0;
    long long n_points = 1;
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
        dim_first[nd] = a;
        dim_len[nd++] = ax[a].n;
        n_points *= ax[a].n;
        if (n_points > JOB_HARD_MAX_REALIZATIONS)
            break;
    }
    long long total = n_points * j->realizations;
    if (n_points > JOB_HARD_MAX_REALIZATIONS || total > JOB_HARD_MAX_REALIZATIONS) {
        FAIL(c, root, "the grid has more than %lld realizations, beyond what motornet can run",
             JOB_HARD_MAX_REALIZATIONS);
        goto out;
    }
    if (total > JOB_MAX_REALIZATIONS && !force) {
        FAIL(c, root, "the grid has %lld realizations (%lld points x %d), more than %d: "
                      "use --force to run it anyway", total, n_points, j->realizations,
             JOB_MAX_REALIZATIONS);
        goto out;
    }
    j->points = calloc((size_t)n_points, sizeof *j->points);
    if (!j->points) {
        fail_at(c, 1, 1, "out of memory for %lld points", n_points);
        goto out;
    }
    j->n_points = (int)n_points;
    int idx[N_AX] = {0};
    for (long long pi = 0; pi < n_points; pi++) {
        int val[N_AX];
        for (int d = 0; d < nd; d++) {
            int a0 = dim_first[d];
            for (int a = 0; a < N_AX; a++)
                if (a == a0 || (ax[a0].group >= 0 && ax[a].group == ax[a0].group))
                    val[a] = idx[d];
        }
        job_point *pt = &j->points[pi];
        pt->p = base;
        pt->p.net.W = (int)ax[AX_W].v[val[AX_W]];
        pt->p.net.Q = ax[AX_Q].v[val[AX_Q]];
        pt->p.net.kappa = ax[AX_KAPPA].v[val[AX_KAPPA]];
        pt->p.net.rho_m = ax[AX_RHO].v[val[AX_RHO]];
        pt->p.net.f0 = ax[AX_F0].v[val[AX_F0]];
        pt->p.net.motor = ax[AX_MOTOR].v[val[AX_MOTOR]] ? MOTOR_RESTLENGTH : MOTOR_DIPOLE;
        pt->p.net.n_sub = (int)ax[AX_NSUB].v[val[AX_NSUB]];
        char perr[200];
        if (net_params_check(&pt->p.net, perr, sizeof perr)) {
            FAIL(c, root, "%s", perr);
            goto out;
        }
        job_point_canonical(&pt->p, pt->canon, sizeof pt->canon, pt->hash);
        point_settings(&pt->p, pt->settings, sizeof pt->settings);
        /* odometer: the last dimension varies fastest */
        for (int d = nd - 1; d >= 0; d--) {
            if (++idx[d] < dim_len[d])
                break;
            idx[d] = 0;
        }
    }
    rc = 0;
out:
    for (int a = 0; a < N_AX; a++) {
        free(ax[a].v);
        free(ax[a].at);
    }
    return rc;
}

int job_load_text(const char *text, size_t len, const char *fname, int force, job **out,
                  char *err, size_t errlen)
{
    ctx c = {NULL, fname, err, errlen};
    yaml_parser_t ps;
    yaml_document_t doc;
    *out = NULL;
    job *j = calloc(1, sizeof *j);
    if (!j) {
        snprintf(err, errlen, "%s: out of memory", fname);
        return -1;
    }
    snprintf(j->file, sizeof j->file, "%s", fname);
    if (prescan(&c, text, len)) {
        job_free(j);
        return -1;
    }
    if (!yaml_parser_initialize(&ps)) {
        job_free(j);
        snprintf(err, errlen, "%s: out of memory", fname);
        return -1;
    }
    yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
    if (!yaml_parser_load(&ps, &doc)) {
        syntax_error(&c, &ps, text, len);
        yaml_parser_delete(&ps);
        job_free(j);
        return -1;
    }
    c.doc = &doc;
    int rc = walk(&c, yaml_document_get_root_node(&doc), force, j);
    yaml_document_delete(&doc);
    yaml_parser_delete(&ps);
    if (rc == 0) {
        j->yaml = malloc(len + 1);
        if (!j->yaml) {
            snprintf(err, errlen, "%s: out of memory", fname);
            rc = -1;
        } else {
            memcpy(j->yaml, text, len);
            j->yaml[len] = 0;
            j->yaml_len = len;
            hex64(job_fnv1a64(text, len), j->yaml_hash);
        }
    }
    if (rc) {
        job_free(j);
        return -1;
    }
    *out = j;
    return 0;
}

int job_load(const char *path, int force, job **out, char *err, size_t errlen)
{
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (!buf) {
            fclose(f);
            snprintf(err, errlen, "%s: out of memory", path);
            return -1;
        }
        len += fread(buf + len, 1, cap - len, f);
        if (len < cap)
            break;
        if (cap >= (size_t)16 << 20) {
            free(buf);
            fclose(f);
            snprintf(err, errlen, "%s: larger than 16 MiB: not a job file", path);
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
        snprintf(err, errlen, "%s: cannot read: %s", path, strerror(e));
        return -1;
    }
    if (memchr(buf, 0, len)) {
        free(buf);
        snprintf(err, errlen, "%s: contains NUL bytes: not a YAML job file", path);
        return -1;
    }
    int rc = job_load_text(buf, len, path, force, out, err, errlen);
    free(buf);
    return rc;
}

void job_free(job *j)
{
    if (!j)
        return;
    free(j->points);
    free(j->yaml);
    free(j);
}
