/* Internal: the seeded generator of the scene generators. splitmix64
 * (Steele, Lea, Flood 2014) is a full-period 64-bit generator whose output
 * is the same on every machine, so a generated scene is bit-identical for
 * a seed everywhere. */
#ifndef STEPBENCH_SPLITMIX_H
#define STEPBENCH_SPLITMIX_H

#include <stdint.h>

static inline uint64_t sb_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in [0, 1): the top 53 bits, exactly representable. */
static inline double sb_uniform01(uint64_t *state) { return (double)(sb_splitmix64(state) >> 11) * 0x1.0p-53; }

#endif
