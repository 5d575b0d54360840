/* stepbench harness — a dt sweep and its fitted convergence order. */
#ifndef STEPBENCH_CONVERGENCE_H
#define STEPBENCH_CONVERGENCE_H

#include <stddef.h>

#include "fit.h"
#include "json_writer.h"
#include "stepbench/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SB_SWEEP_MAX 32

typedef struct sb_sweep {
    size_t count;
    double dt[SB_SWEEP_MAX];
    double max_pos[SB_SWEEP_MAX];   ///< m; NaN when the run diverged
    double floor[SB_SWEEP_MAX];     ///< round-off floor of that run, m
    double wall_ns[SB_SWEEP_MAX];
    double scene_size;              ///< m
    sb_order_fit fit;
} sb_sweep;

/// Runs `levels` dt values duration / (base_steps 2^k), k = 0 .. levels-1,
/// and fits the order (at least 4 points). Returns 0, or non-zero with a
/// message (no reference, bad arguments, a run that could not start).
int sb_convergence_sweep(const sb_engine *engine, const char *method, const sb_scene *scene,
                         long long base_steps, size_t levels, sb_sweep *out, char *err,
                         size_t err_size);

/// The same, stopping at the first level where the fit is exact or ends
/// there with at least min_fit_points asymptotic points, or where the three
/// newest errors are all below 1e-6 of the scene size (at most max_levels):
/// the order without the smallest steps when they are not needed. The fit
/// may then rest on fewer points than a full sweep's.
int sb_convergence_sweep_until_fitted(const sb_engine *engine, const char *method, const sb_scene *scene,
                                      long long base_steps, size_t max_levels, size_t min_fit_points,
                                      sb_sweep *out, char *err, size_t err_size);

/// Self-consistency, for a scene without a reference (a stack, a pile):
/// runs `levels` + 1 dt values duration / (base_steps 2^k) over `horizon`
/// seconds (0: the scene's duration) and takes, for each dt but the
/// finest, the largest distance between its final state and the final
/// state at dt/2 over the points the harness follows (centres and axis
/// tips, body_measures.h; particles for a particle scene) as max_pos[k].
/// If the runs converge at order p, that distance is C dt^p (1 - 2^-p):
/// the order fitted to it is p, the engine's convergence to its own
/// limit, which says nothing about whether the limit is right (the
/// closed-form scenes say that). Returns 0; 1 with the reason in err when
/// the engine or the host refuses the scene (skipped); -1 with a message
/// on any other failure.
int sb_self_convergence_sweep(const sb_engine *engine, const char *method, const sb_scene *scene,
                              long long base_steps, size_t levels, double horizon, sb_sweep *out, char *err,
                              size_t err_size);

/// The sweep's record fields: measured_order (null without a fit), exact,
/// fit_first, fit_count, and the dt and max_pos arrays.
void sb_sweep_write_json(sb_json *j, const sb_sweep *sweep);

/// The sweep's "wall_ns" array: each level's stepping time (suite records).
void sb_sweep_write_wall_ns(sb_json *j, const sb_sweep *sweep);

#ifdef __cplusplus
}
#endif

#endif
