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

/* A state from a small seed k (1, 2, ...): splitmix64's mixing, so that neighbouring seeds give
 * unrelated streams (raw small states give correlated first draws in xorshift64*). */
static inline uint64_t test_seed(uint64_t k)
{
    uint64_t z = k + 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return z ? z : 0x9E3779B97F4A7C15ULL;
}

#endif
