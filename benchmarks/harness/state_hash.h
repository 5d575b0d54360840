/* stepbench harness — a state's fingerprint: FNV-1a (64 bit) over the
 * IEEE-754 bytes of its positions then velocities, so two states hash
 * alike exactly when they are bit-identical (up to hash collisions). */
#ifndef STEPBENCH_STATE_HASH_H
#define STEPBENCH_STATE_HASH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// FNV-1a: h, from SB_FNV1A_OFFSET, folded with `size` bytes of data.
#define SB_FNV1A_OFFSET 0xcbf29ce484222325ull
uint64_t sb_fnv1a(uint64_t h, const void *data, size_t size);

uint64_t sb_state_hash(const double *x, const double *v, size_t dof);
/// The hash as 16 lower-case hex digits (out holds 17 bytes).
void sb_state_hash_text(uint64_t hash, char out[17]);

#ifdef __cplusplus
}
#endif

#endif
