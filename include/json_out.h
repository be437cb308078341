/* json_out.h - the JSON the commands print (realize, draw): a number in full precision
 * (%.17g, null when not finite) and a string, each as "key": value. */
#ifndef MOTORNET_JSON_OUT_H
#define MOTORNET_JSON_OUT_H

#include <stdio.h>

/* "key": v, followed by ", " when comma is set. */
void json_num(FILE *f, const char *key, double v, int comma);

/* "key": "v", (null when v is NULL), always followed by ", ". */
void json_str(FILE *f, const char *key, const char *v);

#endif
