/* Helpers shared by the tests. */
#ifndef VDS_TEST_UTIL_H
#define VDS_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

/* |a - b| <= tol, with both values in the failure message. */
#define assert_close(a, b, tol)                                                              \
    do {                                                                                     \
        const double a_ = (a), b_ = (b), t_ = (tol);                                         \
        if (!(fabs(a_ - b_) <= t_))                                                          \
            fail_msg("%s = %.17g, %s = %.17g: |diff| = %.3g > %.3g", #a, a_, #b, b_,        \
                     fabs(a_ - b_), t_);                                                     \
    } while (0)

/* Deterministic uniform numbers in [lo, hi) for "high entropy" test inputs (xorshift64*). */
static inline double test_uniform(uint64_t *state, double lo, double hi)
{
    uint64_t x = *state;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *state = x;
    const uint64_t r = x * 2685821657736338717ULL;
    return lo + (hi - lo) * ((double)(r >> 11) * (1.0 / 9007199254740992.0));
}

#endif
