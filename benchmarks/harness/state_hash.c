/* FNV-1a over a state's bytes (state_hash.h). */
#include "state_hash.h"

#include <stdio.h>
#include <string.h>

uint64_t sb_fnv1a(uint64_t h, const void *data, size_t size)
{
    const unsigned char *p = data;
    for (size_t k = 0; k < size; ++k) {
        h ^= p[k];
        h *= 0x100000001b3ull; /* the 64-bit FNV prime */
    }
    return h;
}

uint64_t sb_state_hash(const double *x, const double *v, size_t dof)
{
    return sb_fnv1a(sb_fnv1a(SB_FNV1A_OFFSET, x, sizeof *x * dof), v, sizeof *v * dof);
}

void sb_state_hash_text(uint64_t hash, char out[17])
{
    snprintf(out, 17, "%016llx", (unsigned long long)hash);
}
