/* stepbench adapters — what every engine adapter shares: the scene's
 * non-gravity forces computed exactly as the core computes them (for the
 * `forces` mapping), and option parsing. Adapters know nothing of each
 * other; this is scene semantics, not engine code. */
#ifndef STEPBENCH_ADAPTER_COMMON_H
#define STEPBENCH_ADAPTER_COMMON_H

#include <stddef.h>

#include "stepbench/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Spring and drag forces on every particle (dof-long, dim numbers each)
/// at positions x and velocities v; gravity is left to the engine.
/// Pinned particles get none.
void sb_adapter_scene_forces(const sb_scene *scene, const double *x, const double *v, double *force);

/// Parses "a number > 0" / "an integer in [1, 1e6]"; 0 on success, else a
/// message "option NAME: expected ..., got \"VALUE\"" in err.
int sb_adapter_option_positive(const sb_option *o, double *out, char *err, size_t err_size);
int sb_adapter_option_count(const sb_option *o, int *out, char *err, size_t err_size);
/// "on" (1) or "off" (0); else "option NAME: expected on or off, got \"VALUE\"".
int sb_adapter_option_on_off(const sb_option *o, int *out, char *err, size_t err_size);

/// The exact test every pair method filters its candidates with, the same
/// arithmetic as the core's: |c_i - c_j|^2 < (r_i + r_j)^2.
int sb_adapter_spheres_overlap(const double *centers, const double *radii, int dim, uint32_t i, uint32_t j);

/// Appends (min(i, j), max(i, j)) to out, growing it; 0 on success.
int sb_adapter_push_pair(sb_pair_output *out, uint32_t i, uint32_t j);

/// How every broad-phase pair query ends: SB_ERR_NOMEM with the message
/// when pushing a pair failed, else SB_OK with the build (t1 - t0) and
/// query (t2 - t1) times and one counter, the candidate pairs the broad
/// phase proposed.
sb_status sb_adapter_pairs_done(sb_pair_output *out, size_t n, int failed, uint64_t t0, uint64_t t1, uint64_t t2,
                                double candidates, char *err, size_t err_size);

/// Monotonic clock, ns.
uint64_t sb_adapter_now_ns(void);

#ifdef __cplusplus
}
#endif

#endif
