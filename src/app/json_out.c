/* json_out.c - the JSON the commands print (json_out.h). */
#include <math.h>

#include "json_out.h"

void json_num(FILE *f, const char *key, double v, int comma)
{
    if (isfinite(v))
        fprintf(f, "\"%s\": %.17g", key, v);
    else
        fprintf(f, "\"%s\": null", key);
    if (comma)
        fputs(", ", f);
}

void json_str(FILE *f, const char *key, const char *v)
{
    if (v)
        fprintf(f, "\"%s\": \"%s\", ", key, v);
    else
        fprintf(f, "\"%s\": null, ", key);
}
