/* err.h - the one way a message is written into a caller's buffer (char *err, size_t errlen):
 * one line, printf-style, truncated to fit; nothing if err is NULL or errlen is 0. Returns -1
 * so that `return err_set(err, errlen, ...);` reports and fails at once. Every module writes
 * its errors so (a prefix such as "FILE:LINE:COL: " first where it has one). No I/O. */
#ifndef MOTORNET_ERR_H
#define MOTORNET_ERR_H

#include <stdarg.h>
#include <stddef.h>

__attribute__((format(printf, 3, 4))) int err_set(char *err, size_t errlen, const char *fmt, ...);

/* As err_set, with a va_list. */
int err_vset(char *err, size_t errlen, const char *fmt, va_list ap);

#endif
