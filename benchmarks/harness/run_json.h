/* stepbench harness — a run result as the JSON `simulate` prints. */
#ifndef STEPBENCH_RUN_JSON_H
#define STEPBENCH_RUN_JSON_H

#include <stdio.h>

#include "json_writer.h"
#include "simulate.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Writes {"scene", "engine", "engine_version", "precision", "method", "dt",
/// "steps", "status", "status_detail", "setup_ns", "wall_ns", "samples",
/// "error", ...} followed by a newline.
void sb_write_run_json(FILE *out, const sb_scene *scene, const sb_engine *engine,
                       const char *method, const sb_run_result *r);

/// "bodies": [{"x", "q", "v", "omega"}, ...]: one sample's read-back.
void sb_write_body_states(sb_json *j, const sb_body_state *states, size_t count);

/// "rigid": {"orientation_error", "energy_drift", "momentum_drift",
/// "momentum_angle", "joint_gap", "joint_axis_angle", "first_flip",
/// "reference_flip"}: a body scene's measures (null where they do not apply).
void sb_write_rigid_measures(sb_json *j, const sb_scene *scene, const sb_run_result *r);

#ifdef __cplusplus
}
#endif

#endif
