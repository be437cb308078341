/* json_out.h - the JSON the commands print (realize, draw): every value goes through one of
 * these writers, each as "key": value followed by ", " when comma is set. A number is written
 * in full precision (%.17g, null when not finite); a string is escaped (quote, backslash and
 * control characters), null when NULL. */
#ifndef MOTORNET_JSON_OUT_H
#define MOTORNET_JSON_OUT_H

#include <stdint.h>
#include <stdio.h>

void json_num(FILE *f, const char *key, double v, int comma);
void json_int(FILE *f, const char *key, long long v, int comma);
void json_u64(FILE *f, const char *key, uint64_t v, int comma);
void json_bool(FILE *f, const char *key, int v, int comma);
void json_str(FILE *f, const char *key, const char *v, int comma);

/* "key": without its value (an array or object follows). */
void json_key(FILE *f, const char *key);

#endif
