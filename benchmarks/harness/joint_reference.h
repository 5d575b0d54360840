/* stepbench harness — the reference of jointed bodies without a closed form.
 *
 * The core has no joints, so the converged rk4 table (converged_reference.h)
 * cannot serve double_pendulum or hinge_chain. Their reference is Simbody:
 * reduced coordinates (a joint cannot drift), RungeKuttaMerson
 * error-controlled to a relative accuracy of 1e-12, interpolation off (every
 * step call ends on its own time, so the reference state is at the case's
 * step, whatever its dt). A second engine checks it: MuJoCo's rk4, reduced
 * coordinates too (a hinge is a scalar angle, so the method keeps its
 * fourth order), at a fixed step of at most 1e-4 s, compared at the 21
 * table times t_j = j duration / 20.
 *
 * A chaotic scene's two runs part after a while however accurate each is:
 * the reference holds up to the last table time before which the check
 * agrees within 1e-9 of the scene size (the horizon), and a case is
 * compared at its first step at or after each table time within it. The
 * agreement at the end of the scene is kept too, so the report can say how
 * far past the horizon the two engines have parted.
 *
 * Everything is cached beside the converged tables: HASH-joints.json holds
 * the check and the horizon, HASH-joints-DT.json the reference at one
 * case dt (DT the bits of dt in hexadecimal); each is valid for the
 * engine versions it names.
 */
#ifndef STEPBENCH_JOINT_REFERENCE_H
#define STEPBENCH_JOINT_REFERENCE_H

#include <stddef.h>
#include <stdint.h>

#include "stepbench/plugin.h"
#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SB_JOINT_REFERENCE_ENGINE "simbody"
#define SB_JOINT_REFERENCE_METHOD "rk_merson"
#define SB_JOINT_REFERENCE_ACCURACY 1e-12
#define SB_JOINT_CHECK_ENGINE "mujoco"
#define SB_JOINT_CHECK_METHOD "rk4"
#define SB_JOINT_CHECK_DT 1e-4            /* s: at most; the largest dividing a table interval */
#define SB_JOINT_HORIZON_TOLERANCE 1e-9   /* of the scene size */

typedef struct sb_joint_reference {
    uint64_t hash;          ///< sb_scene_content_hash of the scene
    double duration;        ///< s
    double scene_size;      ///< m: the extent of the reference's points within the horizon (sb_extent_scene_size)
    size_t horizon;         ///< table times within the horizon: t_0 .. t_{horizon-1} (>= 1)
    double horizon_time;    ///< s: t_{horizon-1}
    double check_dt;        ///< s: the check's step
    double check_max;       ///< m: the largest check difference within the horizon
    double check_end;       ///< m: the check difference at the end of the scene
    int cached;             ///< 1: the check was read from the cache
} sb_joint_reference;

/// The reference of jointed scene `scene`: `reference` is the simbody
/// engine and `checker` the mujoco one (either NULL: not loaded, and err
/// says so). Read from `cache_dir` when there, else run (and cached when
/// cache_dir is not NULL). 0, or non-zero with a one-line reason.
int sb_joint_reference_get(const sb_engine *reference, const sb_engine *checker, const sb_scene *scene,
                           const char *cache_dir, sb_joint_reference *ref, char *err, size_t err_size);

/// Runs `method` of `engine` at dt (untimed) and compares its points
/// (body_measures.h: centres and axis tips) with the reference at its first
/// step at or after each table time within the horizon: the largest and
/// the RMS point error and how many times were compared. 0, or non-zero
/// with a reason (a run failed or ended early).
int sb_joint_reference_compare(const sb_joint_reference *ref, const sb_engine *reference, const sb_engine *engine,
                               const char *method, const sb_option *options, size_t option_count,
                               const sb_scene *scene, double dt, const char *cache_dir, double *max_pos,
                               double *rms_pos, size_t *compared, char *err, size_t err_size);

/// "jointed reference: simbody rk_merson at accuracy 1e-12 (reduced coordinates), to 2 s of 2 s"
void sb_joint_reference_describe(const sb_joint_reference *ref, char *out, size_t size);

/// "mujoco rk4 at dt = 0.0001 s: within 3.1e-13 m (1.2e-13 of the scene size) to 2 s; 4.1e-06 m at 10 s"
void sb_joint_reference_check_describe(const sb_joint_reference *ref, char *out, size_t size);

#ifdef __cplusplus
}
#endif

#endif
