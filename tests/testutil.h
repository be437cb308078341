/* testutil.h - what every cmocka test file needs, plus value comparisons with a stated
 * tolerance (in the spirit of gsl_test_rel). */
#ifndef MOTORNET_TESTUTIL_H
#define MOTORNET_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

/* Fails unless |got - want| <= tol * max(|want|, floor). */
#define assert_rel(got, want, tol) assert_rel_floor((got), (want), (tol), 0.0, #got)
static inline void assert_rel_floor(double got, double want, double tol, double floor,
                                    const char *what)
{
    double scale = fabs(want) > floor ? fabs(want) : floor;
    double err = fabs(got - want);
    if (!(err <= tol * scale)) {
        print_error("%s = %.17g, want %.17g (rel err %.3g > %.3g)\n", what, got, want,
                    scale > 0 ? err / scale : err, tol);
        fail();
    }
}

/* Fails unless |got| <= tol. */
#define assert_abs_le(got, tol)                                                               \
    do {                                                                                      \
        double got_ = (got);                                                                  \
        if (!(fabs(got_) <= (tol))) {                                                         \
            print_error("|%s| = %.17g > %.3g\n", #got, got_, (double)(tol));                 \
            fail();                                                                           \
        }                                                                                     \
    } while (0)

#endif
