/* stepbench harness — a case's error on a scene without a closed form,
 * against the converged rk4 reference (converged_reference.h) checked by
 * Simbody (reference_check.h), or for jointed bodies against Simbody
 * checked by MuJoCo (joint_reference.h): what the accuracy and extreme kinds record,
 * and the bound of DESIGN.md §6 judged against it. */
#ifndef STEPBENCH_CASE_CONVERGED_H
#define STEPBENCH_CASE_CONVERGED_H

#include <stddef.h>

#include "json_writer.h"
#include "plugin_host.h"
#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_case_converged {
    int ok;                ///< 1: measured; 0: no reference, and `reference` says why
    char reference[384];   ///< "converged: core rk4 at dt = ..." or "none: WHY"
    char check[320];       ///< the reference checked by Simbody, or why not
    double max_pos, rms_pos, scene_size; ///< m
    size_t times;          ///< table times compared
} sb_case_converged;

/// Runs `method` of `e` at dt once more (untimed), sampled at the table's
/// times, and measures it against the converged table of `s` (made, or
/// read from the case's reference cache).
sb_case_converged sb_case_converged_errors(const sb_host *host, const sb_engine *e, const char *method,
                                           const sb_option *options, size_t option_count, const sb_scene *s,
                                           double dt);

/// 1 when a measured error breaks the bound (10 x the table's scene size),
/// with the status detail written into `detail`.
int sb_case_converged_unstable(const sb_case_converged *ce, char *detail, size_t size);

/// The record's "reference", and when measured "max_pos", "rms_pos",
/// "scene_size", "reference_times" and "reference_check".
void sb_case_converged_write(sb_json *j, const sb_case_converged *ce);

#ifdef __cplusplus
}
#endif

#endif
