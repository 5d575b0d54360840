/* stepbench harness — the converged reference of scenes without a closed form.
 *
 * DESIGN.md §6: where no closed form exists, the reference is the core's
 * rk4 at a step small enough that halving it changes the result by less
 * than 1e-10 (here: 1e-10 of the scene size, in positions, at every table
 * time). The table holds positions and velocities at the 21 times
 * t_j = j duration / 20. It is built by doubling the step count (a
 * multiple of 20, so every t_j is a step) until two successive runs agree,
 * and the finer run is kept; a run that ends early or a change that stops
 * shrinking means there is no converged reference, and the reason says why.
 *
 * A case compares with the table at the first of its own steps at or
 * after each t_j: the reference there is the table state at t_j carried
 * forward by the same rk4 over the remaining fraction of one case step,
 * so the comparison is exact whatever the case's dt.
 *
 * Tables are cached in a directory, one JSON file per scene content hash
 * (every field the simulation reads, not the file's bytes), so a suite
 * computes each once and resumed or later runs reuse it.
 */
#ifndef STEPBENCH_CONVERGED_REFERENCE_H
#define STEPBENCH_CONVERGED_REFERENCE_H

#include <stddef.h>
#include <stdint.h>

#include "stepbench/plugin.h"
#include "stepbench/scene.h"
#include "simulate.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SB_REFERENCE_INTERVALS 20
#define SB_REFERENCE_TOLERANCE 1e-10  /* of the scene size */

typedef struct sb_converged_reference {
    uint64_t hash;         ///< sb_scene_content_hash of the scene
    size_t dof;
    double duration;       ///< s
    double dt;             ///< rk4 step of the table, s
    double change;         ///< largest position change from the last halving, m
    double tolerance;      ///< what change had to be below, m
    int64_t steps;         ///< rk4 steps of the table run
    int cached;            ///< 1: read from the cache, 0: computed now
    double *x, *v;         ///< (SB_REFERENCE_INTERVALS + 1) * dof each
} sb_converged_reference;

/// FNV-1a (64 bit) over every field of the scene the simulation reads.
uint64_t sb_scene_content_hash(const sb_scene *scene);

/// The table of `scene` made with engine `core` (method rk4): read from
/// `cache_dir`/HASH.json when present and valid, else computed (and
/// written there atomically when cache_dir is not NULL). 0, or non-zero
/// with a one-line reason (no convergence, an error) in err.
int sb_converged_reference_get(const sb_engine *core, const sb_scene *scene, const char *cache_dir,
                               sb_converged_reference *ref, char *err, size_t err_size);

/// Positions (dof-long) at t_j + delta, 0 <= delta: table state j carried
/// forward by rk4 at a step no longer than the table's. 0, or non-zero with
/// a one-line reason.
int sb_converged_reference_at(const sb_converged_reference *ref, const sb_engine *core, const sb_scene *scene,
                              size_t j, double delta, double *x, char *err, size_t err_size);

/// Where a run at dt meets the table: its first step at or after each
/// table time (times sharing a step keep the first).
typedef struct sb_reference_times {
    int64_t steps[SB_REFERENCE_INTERVALS + 1];
    size_t table_index[SB_REFERENCE_INTERVALS + 1];
    size_t count;
} sb_reference_times;

void sb_converged_reference_times(const sb_scene *scene, double dt, sb_reference_times *times);

/// Errors of a run at dt sampled at `times` (sb_run_config.sample_steps),
/// against the table: largest and RMS particle position error. 0, or
/// non-zero with a reason (the run ended early, a carry-forward failed).
int sb_converged_reference_errors(const sb_converged_reference *ref, const sb_engine *core, const sb_scene *scene,
                                  double dt, const sb_reference_times *times, const sb_run_result *run,
                                  double *max_pos, double *rms_pos, char *err, size_t err_size);

/// Runs `method` of `engine` at dt (untimed) and compares it with the
/// table at the first step at or after each table time: the largest and
/// the RMS particle position error, and how many times were compared.
/// 0; non-zero with a reason when a run fails or ends early.
int sb_converged_reference_compare(const sb_converged_reference *ref, const sb_engine *core, const sb_engine *engine,
                                   const char *method, const sb_option *options, size_t option_count,
                                   const sb_scene *scene, double dt, double *max_pos, double *rms_pos,
                                   size_t *compared, char *err, size_t err_size);

/// The scene size of DESIGN.md §6 from the table: the larger of the
/// extent of the reference positions and the longest rest length (>= 1e-3 m).
double sb_converged_reference_size(const sb_converged_reference *ref, const sb_scene *scene);

/// One phrase for results: "converged: core rk4 at dt = ... s (halving changed positions by ... m)".
void sb_converged_reference_describe(const sb_converged_reference *ref, char *out, size_t size);

void sb_converged_reference_free(sb_converged_reference *ref);

#ifdef __cplusplus
}
#endif

#endif
