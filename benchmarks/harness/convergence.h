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

/// The sweep's record fields: measured_order (null without a fit), exact,
/// fit_first, fit_count, and the dt and max_pos arrays.
void sb_sweep_write_json(sb_json *j, const sb_sweep *sweep);

#ifdef __cplusplus
}
#endif

#endif
