/* json_out.c - the JSON the commands print (json_out.h). */
#include <math.h>

#include "json_out.h"

/* s as a JSON string literal: '"', '\\' and the control characters escaped, every other byte
 * as it is (the text is UTF-8). */
static void put_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\')
            fprintf(f, "\\%c", *c);
        else if (*c == '\n')
            fputs("\\n", f);
        else if (*c == '\t')
            fputs("\\t", f);
        else if (*c < 0x20 || *c == 0x7f)
            fprintf(f, "\\u%04x", *c);
        else
            fputc(*c, f);
    }
    fputc('"', f);
}

void json_key(FILE *f, const char *key)
{
    put_string(f, key);
    fputs(": ", f);
}

static void end(FILE *f, int comma)
{
    if (comma)
        fputs(", ", f);
}

void json_num(FILE *f, const char *key, double v, int comma)
{
    json_key(f, key);
    if (isfinite(v))
        fprintf(f, "%.17g", v);
    else
        fputs("null", f);
    end(f, comma);
}

void json_int(FILE *f, const char *key, long long v, int comma)
{
    json_key(f, key);
    fprintf(f, "%lld", v);
    end(f, comma);
}

void json_u64(FILE *f, const char *key, uint64_t v, int comma)
{
    json_key(f, key);
    fprintf(f, "%llu", (unsigned long long)v);
    end(f, comma);
}

void json_bool(FILE *f, const char *key, int v, int comma)
{
    json_key(f, key);
    fputs(v ? "true" : "false", f);
    end(f, comma);
}

void json_str(FILE *f, const char *key, const char *v, int comma)
{
    json_key(f, key);
    if (v)
        put_string(f, v);
    else
        fputs("null", f);
    end(f, comma);
}
