/* yaml_check.c - the checking helpers of the job loader over libyaml (yaml_check.h): messages
 * at FILE:LINE:COL, known-key checks with a "did you mean", strict numbers, names and choices,
 * and the event-API prescan that refuses aliases, second documents and absurd nesting. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "err.h"
#include "yaml_check.h"

int yc_fail_at(yaml_ctx *c, int line, int col, const char *fmt, ...)
{
    int n = snprintf(c->err, c->errlen, "%s:%d:%d: ", c->file, line, col);
    if (n >= 0 && (size_t)n < c->errlen) {
        va_list ap;
        va_start(ap, fmt);
        err_vset(c->err + n, c->errlen - (size_t)n, fmt, ap);
        va_end(ap);
    }
    return -1;
}

yaml_node_t *yc_node(yaml_ctx *c, yaml_node_item_t id)
{
    return yaml_document_get_node(c->doc, id);
}

const char *yc_stext(const yaml_node_t *n)
{
    return (const char *)n->data.scalar.value;
}

const char *yc_kind_name(const yaml_node_t *n)
{
    return n->type == YAML_SEQUENCE_NODE  ? "a list"
           : n->type == YAML_MAPPING_NODE ? "a mapping"
                                          : "a value";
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
int yc_fail_unknown(yaml_ctx *c, yaml_node_t *at, const char *what, const char *s,
                    const char *const *names)
{
    const char *dym = did_you_mean(s, names);
    if (dym)
        return YC_FAIL(c, at, "unknown %s '%s' (did you mean '%s'?)", what, s, dym);
    char list[400];
    join_names(names, list, sizeof list);
    return YC_FAIL(c, at, "unknown %s '%s' (known: %s)", what, s, list);
}

/* A mapping's pairs, checked for scalar keys, duplicates and known names. */
int yc_check_keys(yaml_ctx *c, yaml_node_t *map, const char *what, const char *const *names)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top;
         p++) {
        yaml_node_t *k = yc_node(c, p->key);
        if (k->type != YAML_SCALAR_NODE)
            return YC_FAIL(c, k, "a key must be a plain name, not %s", yc_kind_name(k));
        int known = 0;
        for (int i = 0; names[i]; i++)
            known |= !strcmp(yc_stext(k), names[i]);
        if (!known)
            return yc_fail_unknown(c, k, what, yc_stext(k), names);
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++) {
            yaml_node_t *k0 = yc_node(c, q->key);
            if (!strcmp(yc_stext(k0), yc_stext(k)))
                return YC_FAIL(c, k, "duplicate key '%s' (first given at line %d)", yc_stext(k),
                               (int)k0->start_mark.line + 1);
        }
    }
    return 0;
}

yaml_node_t *yc_lookup(yaml_ctx *c, yaml_node_t *map, const char *key, yaml_node_t **keynode)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top;
         p++) {
        yaml_node_t *k = yc_node(c, p->key);
        if (!strcmp(yc_stext(k), key)) {
            if (keynode)
                *keynode = k;
            return yc_node(c, p->value);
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
static int scalar_numeric(yaml_ctx *c, yaml_node_t *n, const char *what, const char *kind)
{
    if (n->type != YAML_SCALAR_NODE)
        return YC_FAIL(c, n, "%s: expected %s, got %s", what, kind, yc_kind_name(n));
    const char *s = yc_stext(n);
    if (n->data.scalar.style == YAML_SINGLE_QUOTED_SCALAR_STYLE ||
        n->data.scalar.style == YAML_DOUBLE_QUOTED_SCALAR_STYLE)
        return YC_FAIL(c, n, "%s: expected %s, got the quoted string \"%s\"", what, kind, s);
    if (n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return YC_FAIL(c, n, "%s: expected %s, got a block of text", what, kind);
    if (!*s || !strcmp(s, "~") || !strcasecmp(s, "null"))
        return YC_FAIL(c, n, "%s: expected %s, got nothing (null)", what, kind);
    if (is_yaml11_bool(s))
        return YC_FAIL(c, n, "%s: expected %s, got the YAML boolean '%s'", what, kind, s);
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

int yc_get_double(yaml_ctx *c, yaml_node_t *n, const char *what, double *out)
{
    if (scalar_numeric(c, n, what, "a number"))
        return -1;
    const char *s = yc_stext(n);
    if (!is_decimal(s, 0))
        return YC_FAIL(c, n, "%s: expected a number, got '%s'", what, s);
    errno = 0;
    double v = strtod(s, NULL);
    if (!isfinite(v) || (errno == ERANGE && fabs(v) > 1))
        return YC_FAIL(c, n, "%s: the number '%s' is out of range", what, s);
    *out = v == 0 ? 0 : v;
    return 0;
}

int yc_get_int(yaml_ctx *c, yaml_node_t *n, const char *what, long long *out)
{
    if (scalar_numeric(c, n, what, "an integer"))
        return -1;
    const char *s = yc_stext(n);
    if (!is_decimal(s, 1))
        return YC_FAIL(c, n, "%s: expected an integer, got '%s'", what, s);
    errno = 0;
    long long v = strtoll(s, NULL, 10);
    if (errno == ERANGE)
        return YC_FAIL(c, n, "%s: the integer '%s' is out of range", what, s);
    *out = v;
    return 0;
}

int yc_get_string(yaml_ctx *c, yaml_node_t *n, const char *what, const char **out)
{
    if (n->type != YAML_SCALAR_NODE)
        return YC_FAIL(c, n, "%s: expected a name, got %s", what, yc_kind_name(n));
    *out = yc_stext(n);
    return 0;
}

/* A string that must be one of names; returns its index. */
int yc_get_choice(yaml_ctx *c, yaml_node_t *n, const char *what, const char *const *names, int *idx)
{
    const char *s = NULL;
    if (yc_get_string(c, n, what, &s))
        return -1;
    for (int i = 0; names[i]; i++)
        if (!strcmp(s, names[i])) {
            *idx = i;
            return 0;
        }
    char label[64];
    snprintf(label, sizeof label, "%s", what);
    return yc_fail_unknown(c, n, label, s, names);
}

int yc_need_mapping(yaml_ctx *c, yaml_node_t *n, const char *what)
{
    if (n->type != YAML_MAPPING_NODE)
        return YC_FAIL(c, n, "%s: expected a mapping of settings, got %s", what, yc_kind_name(n));
    return 0;
}

void yc_syntax_error(yaml_ctx *c, yaml_parser_t *ps, const char *text, size_t len)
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
        yc_fail_at(c, line, col, "YAML syntax error: %s", ps->problem ? ps->problem : "unreadable");
        return;
    }
    if (ps->context)
        yc_fail_at(c, line, col, "YAML syntax error: %s (%s at line %d)", ps->problem, ps->context,
                   (int)ps->context_mark.line + 1);
    else
        yc_fail_at(c, line, col, "YAML syntax error: %s", ps->problem ? ps->problem : "unknown");
}

/* A pass with the event API before loading: refuses aliases outright (simple, and immune to
 * alias bombs: a document API load would share the aliased nodes but our walk would not),
 * more than one document and absurd nesting, and reports syntax errors. */
int yc_prescan(yaml_ctx *c, const char *text, size_t len)
{
    yaml_parser_t ps;
    yaml_event_t ev;
    int rc = 0, docs = 0, done = 0, depth = 0;
    if (!yaml_parser_initialize(&ps))
        return yc_fail_at(c, 1, 1, "out of memory");
    yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
    while (!done && rc == 0) {
        if (!yaml_parser_parse(&ps, &ev)) {
            yc_syntax_error(c, &ps, text, len);
            rc = -1;
            break;
        }
        if (ev.type == YAML_ALIAS_EVENT)
            rc = yc_fail_at(c, (int)ev.start_mark.line + 1, (int)ev.start_mark.column + 1,
                            "aliases are not allowed (*%s): write the value out",
                            (const char *)ev.data.alias.anchor);
        else if (ev.type == YAML_DOCUMENT_START_EVENT && ++docs > 1)
            rc = yc_fail_at(c, (int)ev.start_mark.line + 1, (int)ev.start_mark.column + 1,
                            "a job file holds one YAML document, found a second one");
        else if ((ev.type == YAML_SEQUENCE_START_EVENT || ev.type == YAML_MAPPING_START_EVENT) &&
                 ++depth > YC_MAX_DEPTH)
            /* libyaml's scanner costs O(depth) per token in flow context: 10^5 nested [ take
             * minutes; stopping here leaves it at most ~1024 characters of look-ahead */
            rc = yc_fail_at(c, (int)ev.start_mark.line + 1, (int)ev.start_mark.column + 1,
                            "lists and mappings nested more than %d deep: not a job file",
                            YC_MAX_DEPTH);
        else if (ev.type == YAML_SEQUENCE_END_EVENT || ev.type == YAML_MAPPING_END_EVENT)
            depth--;
        done = ev.type == YAML_STREAM_END_EVENT;
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&ps);
    return rc;
}
