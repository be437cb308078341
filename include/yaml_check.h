/* yaml_check.h - checking a libyaml document tree: every message is one line
 * "FILE:LINE:COL: message" in the context's buffer; every getter refuses what is not exactly
 * the kind asked for (a quoted "1", a YAML boolean, a null) and names what it found instead.
 * Used by the job loader (job.c); knows nothing of jobs. */
#ifndef MOTORNET_YAML_CHECK_H
#define MOTORNET_YAML_CHECK_H

#include <stddef.h>
#include <yaml.h>

typedef struct {
    yaml_document_t *doc; /* NULL until loaded (the prescan needs none) */
    const char *file;     /* the name used in messages */
    char *err;
    size_t errlen;
} yaml_ctx;

/* Writes "FILE:LINE:COL: message" into c->err; returns -1. */
__attribute__((format(printf, 4, 5))) int yc_fail_at(yaml_ctx *c, int line, int col,
                                                     const char *fmt, ...);

#define YC_NODE_POS(nd) (int)(nd)->start_mark.line + 1, (int)(nd)->start_mark.column + 1
/* yc_fail_at at the position of node nd. */
#define YC_FAIL(c, nd, ...) yc_fail_at((c), YC_NODE_POS(nd), __VA_ARGS__)

yaml_node_t *yc_node(yaml_ctx *c, yaml_node_item_t id);
/* The text of a scalar node. */
const char *yc_stext(const yaml_node_t *n);
/* "a list", "a mapping" or "a value". */
const char *yc_kind_name(const yaml_node_t *n);

/* "unknown WHAT 's' (did you mean 'y'?)", or with the list of the NULL-terminated names. */
int yc_fail_unknown(yaml_ctx *c, yaml_node_t *at, const char *what, const char *s,
                    const char *const *names);
/* A mapping's keys: plain scalars, no duplicates, each one of names. */
int yc_check_keys(yaml_ctx *c, yaml_node_t *map, const char *what, const char *const *names);
/* The value of key in map (and its key node into *keynode if not NULL), or NULL. */
yaml_node_t *yc_lookup(yaml_ctx *c, yaml_node_t *map, const char *key, yaml_node_t **keynode);

/* A plain decimal number / integer / any scalar / one of names (its index into *idx). */
int yc_get_double(yaml_ctx *c, yaml_node_t *n, const char *what, double *out);
int yc_get_int(yaml_ctx *c, yaml_node_t *n, const char *what, long long *out);
int yc_get_string(yaml_ctx *c, yaml_node_t *n, const char *what, const char **out);
int yc_get_choice(yaml_ctx *c, yaml_node_t *n, const char *what, const char *const *names,
                  int *idx);
/* n must be a mapping ("WHAT: expected a mapping of settings, got ..."). */
int yc_need_mapping(yaml_ctx *c, yaml_node_t *n, const char *what);

/* The parser's error as "FILE:LINE:COL: YAML syntax error: ...". */
void yc_syntax_error(yaml_ctx *c, yaml_parser_t *ps, const char *text, size_t len);

/* A job nests at most 3 deep (zip: [[kappa, f0]]); anything far deeper is not a job file. */
#define YC_MAX_DEPTH 64

/* A pass with the event API before loading: refuses aliases outright (simple, and immune to
 * alias bombs), more than one document and nesting deeper than YC_MAX_DEPTH, and reports
 * syntax errors. Returns 0 or -1 with the message in c->err. */
int yc_prescan(yaml_ctx *c, const char *text, size_t len);

#endif
