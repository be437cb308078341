/* cli_opts.c - the one option parser of the subcommands (cli_opts.h), and cli_error (cli.h),
 * the prefix of their messages. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_opts.h"
#include "err.h"
#include "yaml_check.h"

void cli_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "motornet %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int opts_parse_double(const char *text, double *out)
{
    char *end;
    double v = strtod(text, &end);
    if (end == text || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

static int parse_value(const opt *o, const char *text)
{
    double v;
    switch (o->kind) {
    case OPT_DOUBLE:
        return opts_parse_double(text, o->target);
    case OPT_INT:
        if (opts_parse_double(text, &v) || v != floor(v) || fabs(v) > 1e9)
            return -1;
        *(int *)o->target = (int)v;
        return 0;
    case OPT_COUNT: {
        char *end;
        errno = 0;
        long c = strtol(text, &end, 10);
        if (*text < '0' || *text > '9' || *end || errno || c < 1 || c > 100000)
            return -1;
        *(int *)o->target = (int)c;
        return 0;
    }
    case OPT_U64: {
        /* strtoull skips blanks, takes a sign (negating "-1" to 2^64 - 1) and saturates on
         * overflow with errno: only digits, and no ERANGE */
        char *end;
        if (*text < '0' || *text > '9')
            return -1;
        errno = 0;
        unsigned long long u = strtoull(text, &end, 10);
        if (*end || errno)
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

static const opt *find(const opt *tab, int n, const char *name, size_t len)
{
    for (int k = 0; k < n; k++)
        if (strlen(tab[k].name) == len && !strncmp(tab[k].name, name, len))
            return &tab[k];
    return NULL;
}

/* "unknown option '--x' (did you mean '--y'?)" over the table's names and --help, into err. */
static void unknown_option(const opt *tab, int n, const char *a, size_t len, char *err,
                           size_t errlen)
{
    char name[64];
    snprintf(name, sizeof name, "%.*s", (int)(len < 63 ? len : 63), a);
    const char *names[66];
    int k = 0;
    for (; k < n && k < 64; k++)
        names[k] = tab[k].name;
    names[k++] = "--help";
    names[k] = NULL;
    const char *dym = yc_did_you_mean(name, names);
    if (dym)
        err_set(err, errlen, "unknown option '%s' (did you mean '%s'?)", name, dym);
    else
        err_set(err, errlen, "unknown option '%s' (see --help)", name);
}

/* One option at argv[*i] (advancing *i past its value). Returns 0, or 2 with the message in
 * err. */
static int parse_one(const opt *o, const char *eq, int argc, char **argv, int *i, char *err,
                     size_t errlen)
{
    if (o->kind == OPT_FLAG) {
        if (eq) {
            err_set(err, errlen, "%s takes no value", o->name);
            return 2;
        }
        *(int *)o->target = 1;
        return 0;
    }
    const char *val = eq ? eq + 1 : (*i + 1 < argc ? argv[++*i] : NULL);
    if (!val) {
        err_set(err, errlen, "%s needs a value", o->name);
        return 2;
    }
    if (parse_value(o, val) == 0)
        return 0;
    if (o->kind == OPT_COUNT)
        err_set(err, errlen, "%s needs a positive integer, got '%s'", o->name, val);
    else
        err_set(err, errlen, "%s: not a valid value: '%s'", o->name, val);
    return 2;
}

/* opts_parse_args with the message in err instead of on stderr. */
static int parse_args(const opt *tab, int n, int argc, char **argv, const char **pos, int max_pos,
                      int *n_pos, char *err, size_t errlen)
{
    if (n_pos)
        *n_pos = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *eq = a[0] == '-' ? strchr(a, '=') : NULL;
        size_t len = eq ? (size_t)(eq - a) : strlen(a);
        const opt *o = find(tab, n, a, len);
        if (o) {
            if (parse_one(o, eq, argc, argv, &i, err, errlen))
                return 2;
            continue;
        }
        if (pos && (!strcmp(a, "--help") || !strcmp(a, "-h")))
            return 1;
        if (!pos || (a[0] == '-' && a[1])) {
            unknown_option(tab, n, a, len, err, errlen);
            return 2;
        }
        if (*n_pos >= max_pos) {
            err_set(err, errlen, "unexpected argument '%s' (see --help)", a);
            return 2;
        }
        pos[(*n_pos)++] = a;
    }
    return 0;
}

int opts_parse_args(const char *cmd, const opt *tab, int n, int argc, char **argv, const char **pos,
                    int max_pos, int *n_pos)
{
    char err[256];
    int rc = parse_args(tab, n, argc, argv, pos, max_pos, n_pos, err, sizeof err);
    if (rc == 2)
        cli_error(cmd, "%s", err);
    return rc;
}

int opts_parse_err(const opt *tab, int n, int argc, char **argv, char *err, size_t errlen)
{
    return parse_args(tab, n, argc, argv, NULL, 0, NULL, err, errlen);
}

int opts_parse(const char *cmd, const opt *tab, int n, int argc, char **argv)
{
    return opts_parse_args(cmd, tab, n, argc, argv, NULL, 0, NULL);
}

static void print_default(FILE *f, const opt *o)
{
    switch (o->kind) {
    case OPT_DOUBLE:
        fprintf(f, "%g", *(double *)o->target);
        break;
    case OPT_INT:
    case OPT_COUNT:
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

void opts_help(FILE *f, const opt *tab, int n)
{
    for (int k = 0; k < n; k++) {
        fprintf(f, "  %-17s %s (default: ", tab[k].name, tab[k].help);
        if (tab[k].def)
            fputs(tab[k].def, f);
        else
            print_default(f, &tab[k]);
        fprintf(f, ")\n");
    }
}

void opts_print_help(FILE *f, const char *usage, const char *what, const opt *tab, int n)
{
    fprintf(f, "usage: %s\n\n%s\n\noptions:\n", usage, what);
    for (int i = 0; i < n; i++) {
        char left[48];
        snprintf(left, sizeof left, "%s%s%s", tab[i].name, tab[i].arg ? " " : "",
                 tab[i].arg ? tab[i].arg : "");
        if (tab[i].def)
            fprintf(f, "  %-22s %s (default: %s)\n", left, tab[i].help, tab[i].def);
        else
            fprintf(f, "  %-22s %s\n", left, tab[i].help);
    }
    fprintf(f, "  %-22s %s\n", "--help", "this text");
}
