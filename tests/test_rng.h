/* The deterministic random numbers of the tests and benchmarks (no test framework needed). */
#ifndef VDS_TEST_RNG_H
#define VDS_TEST_RNG_H

#include <stdint.h>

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
