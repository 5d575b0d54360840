/* stepbench harness — the converged reference checked by an engine nobody
 * here wrote.
 *
 * A converged reference (converged_reference.h) is the core's own rk4, so a
 * bug in the core's forces would be in the reference too. Simbody computes
 * the same scene with its own force elements (TwoPointLinearSpring, ...)
 * and its RungeKuttaMerson integrator, error-controlled to a relative
 * accuracy of 1e-12; the check runs it at the table's interval (every
 * table time a step end, so no interpolation) and reports the largest
 * position difference from the table relative to the scene size. Checks
 * are cached beside the tables, as HASH-check.json.
 */
#ifndef STEPBENCH_REFERENCE_CHECK_H
#define STEPBENCH_REFERENCE_CHECK_H

#include <stddef.h>

#include "converged_reference.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SB_REFERENCE_CHECK_ENGINE "simbody"
#define SB_REFERENCE_CHECK_METHOD "rk_merson"
#define SB_REFERENCE_CHECK_ACCURACY 1e-12
/// Scenes of more particles are not checked: Simbody's error-controlled
/// run costs tens of µs a particle-step, and a 1000-particle chain with a
/// stiff link ran past 10 minutes unfinished (the 8- and 10-particle
/// chains take seconds).
#define SB_REFERENCE_CHECK_MAX_PARTICLES 100

typedef struct sb_reference_check {
    int ok;             ///< 1: measured; 0: not (why in text)
    double max_pos;     ///< largest position difference from the table, m
    double relative;    ///< max_pos / the scene size
    char text[320];     ///< for results: "simbody rk_merson (accuracy 1e-12): within 3.1e-11 of the scene size" or why not
} sb_reference_check;

/// The check of `ref` by `checker` (the simbody engine; NULL: not loaded,
/// and text says so), read from `cache_dir` when there, else run (and
/// cached when cache_dir is not NULL).
void sb_reference_check_get(const sb_converged_reference *ref, const sb_engine *core, const sb_engine *checker,
                            const sb_scene *scene, const char *cache_dir, sb_reference_check *out);

#ifdef __cplusplus
}
#endif

#endif
