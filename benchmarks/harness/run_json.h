/* stepbench harness — a run result as the JSON `simulate` prints. */
#ifndef STEPBENCH_RUN_JSON_H
#define STEPBENCH_RUN_JSON_H

#include <stdio.h>

#include "simulate.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Writes {"scene", "engine", "engine_version", "precision", "method", "dt",
/// "steps", "status", "status_detail", "setup_ns", "wall_ns", "samples",
/// "error", ...} followed by a newline.
void sb_write_run_json(FILE *out, const sb_scene *scene, const sb_engine *engine,
                       const char *method, const sb_run_result *r);

#ifdef __cplusplus
}
#endif

#endif
