/* cli_opts.c - the one option parser of the subcommands (cli_opts.h). */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_opts.h"
#include "yaml_check.h"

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

/* "unknown option '--x' (did you mean '--y'?)" over the table's names and --help. */
static void unknown_option(const char *cmd, const opt *tab, int n, const char *a, size_t len)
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
        cli_error(cmd, "unknown option '%s' (did you mean '%s'?)", name, dym);
    else
        cli_error(cmd, "unknown option '%s' (see --help)", name);
}

/* One option at argv[*i] (advancing *i past its value). Returns 0 or 2. */
static int parse_one(const char *cmd, const opt *o, const char *eq, int argc, char **argv, int *i)
{
    if (o->kind == OPT_FLAG) {
        if (eq) {
            cli_error(cmd, "%s takes no value", o->name);
            return 2;
        }
        *(int *)o->target = 1;
        return 0;
    }
    const char *val = eq ? eq + 1 : (*i + 1 < argc ? argv[++*i] : NULL);
    if (!val) {
        cli_error(cmd, "%s needs a value", o->name);
        return 2;
    }
    if (parse_value(o, val) == 0)
        return 0;
    if (o->kind == OPT_COUNT)
        cli_error(cmd, "%s needs a positive integer, got '%s'", o->name, val);
    else
        cli_error(cmd, "%s: not a valid value: '%s'", o->name, val);
    return 2;
}

int opts_parse_args(const char *cmd, const opt *tab, int n, int argc, char **argv, const char **pos,
                    int max_pos, int *n_pos)
{
    if (n_pos)
        *n_pos = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *eq = a[0] == '-' ? strchr(a, '=') : NULL;
        size_t len = eq ? (size_t)(eq - a) : strlen(a);
        const opt *o = find(tab, n, a, len);
        if (o) {
            if (parse_one(cmd, o, eq, argc, argv, &i))
                return 2;
            continue;
        }
        if (pos && (!strcmp(a, "--help") || !strcmp(a, "-h")))
            return 1;
        if (!pos || (a[0] == '-' && a[1])) {
            unknown_option(cmd, tab, n, a, len);
            return 2;
        }
        if (*n_pos >= max_pos) {
            cli_error(cmd, "unexpected argument '%s' (see --help)", a);
            return 2;
        }
        pos[(*n_pos)++] = a;
    }
    return 0;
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
