/* stepbench harness — running one scene on one engine.
 *
 * sb_simulate() steps an engine through the plugin ABI for round(duration/dt)
 * steps, times the stepping loop alone, keeps the samples, and measures the
 * error against the scene's closed-form reference when it has one. It ends
 * a run early and cleanly when the state becomes non-finite ("diverged") or
 * when the position error breaks the stability criterion of DESIGN.md §6
 * ("unstable": error above 10 x the scene size; for a scene without a
 * closed form, a particle farther than 10 x the scene's free-flight size
 * from where it started; for rigid bodies also an energy grown by more than
 * 10 x the scene's energy scale); a deterministic replay then finds the exact first
 * step and the particle, so the timed loop never pays for per-step checks.
 */
#ifndef STEPBENCH_SIMULATE_H
#define STEPBENCH_SIMULATE_H

#include <stddef.h>
#include <stdint.h>

#include "stepbench/body_reference.h"
#include "stepbench/plugin.h"
#include "stepbench/reference.h"

#include "contact_measures.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A body scene's closed form and its size, made once for many runs of
/// one duration (a timed case repeats its run thousands of times; building
/// the orientation table each time would cost more than the run).
typedef struct sb_body_truth {
    int has;                  ///< the scene has a closed form
    sb_body_reference ref;
    double scene_size;        ///< m: the extent of the closed form's points over the run
} sb_body_truth;

/// Prepares `truth` for runs of `duration` s (0 when it has no closed form:
/// has = 0). Free it with sb_body_truth_free.
void sb_body_truth_prepare(const sb_scene *scene, double duration, sb_body_truth *truth);
void sb_body_truth_free(sb_body_truth *truth);

typedef struct sb_run_config {
    double dt;                 ///< step, s, > 0
    double duration;           ///< s; <= 0: the scene's
    int64_t samples;           ///< < 0: the scene's; 0: none
    const sb_option *options;
    size_t option_count;
    int64_t check_interval;    ///< steps between finiteness/bound checks; default 256
    /* Explicit sample steps (strictly increasing, each in [0, steps]);
     * when set they replace the uniform `samples`. */
    const int64_t *sample_steps;
    size_t sample_step_count;
    /* A body scene's closed form prepared for this duration (NULL: made
     * by the run). */
    const sb_body_truth *body_truth;
} sb_run_config;

sb_run_config sb_run_config_default(void);

typedef enum sb_run_status {
    SB_RUN_OK = 0,
    SB_RUN_DIVERGED = 1,   ///< state became NaN/Inf
    SB_RUN_UNSTABLE = 2,   ///< error exceeded the stability bound
    SB_RUN_SKIPPED = 3,    ///< the engine/method cannot express the scene
    SB_RUN_FAILED = 4      ///< create or step returned an error
} sb_run_status;

const char *sb_run_status_name(sb_run_status status);

typedef struct sb_run_result {
    sb_run_status status;
    char detail[512];          ///< reason or where it happened; "" when ok
    int64_t steps;             ///< round(duration / dt)
    int64_t steps_taken;
    double duration, dt;
    uint64_t setup_ns, wall_ns;
    /* samples: count, times, positions and velocities (count * dof each) */
    size_t dof;
    size_t sample_count;
    double *t, *x, *v;
    /* reference */
    int has_reference;
    char reference[96];
    double scene_size;         ///< m: sb_scene_size (the closed form's extent, else the start's)
    double bound_size;         ///< m: what the bound is 10 x: scene_size, or sb_free_flight_size without a closed form
    double max_pos, rms_pos;   ///< m, over samples (and the final state)
    int has_energy;
    double energy_drift;       ///< max |E - E0| / |E0| over samples
    /* rigid bodies (a scene with bodies; the points above are their
     * centres and axis tips, body_measures.h) */
    size_t body_count;
    sb_body_state *bodies;     ///< sample_count * body_count, as read back
    double max_angle;          ///< rad: the largest orientation error against the closed form (has_reference)
    double joint_gap;          ///< m: the largest anchor separation of a joint over the samples
    double joint_axis_angle;   ///< rad: the largest hinge-axis misalignment over the samples
    int has_momentum;          ///< free bodies: their spin angular momentum is conserved
    double momentum_drift;     ///< max ||L|/|L0| - 1| over samples
    double momentum_angle;     ///< rad: the largest turn of L from L0
    int has_axial_momentum;    ///< one ball joint to the world: L about it along gravity is conserved (body_measures.h)
    double axial_momentum_drift; ///< max |L_g - L_g0| / |L0| over samples (L about the anchor)
    double first_flip;         ///< s: body 0's first flip about its intermediate axis (interpolated); < 0 none
    double reference_flip;     ///< s: the closed form's; < 0 when it has none
    double energy_scale;       ///< J: the start's kinetic energy and gravity's work over bound_size; the energy may grow 10 x it
    /* bodies in contact (sb_scene_has_body_contacts): the harness's figures
     * of the last step's read-back, contact_measures.h (a run that ends
     * before its last step has none) */
    int has_contact;
    sb_contact_outcome contact;
    /* counters the engine reports */
    size_t counter_count;
    sb_counter counters[16];
} sb_run_result;

/// Runs; returns 0 when a result (any status) was produced, non-zero with a
/// one-line message in err for invalid requests (bad dt, duration not a
/// whole number of steps, out of memory).
int sb_simulate(const sb_engine *engine, const char *method, const sb_scene *scene,
                const sb_run_config *config, sb_run_result *result, char *err, size_t err_size);

void sb_run_result_free(sb_run_result *result);

/// The total energy of sample k: the particles' (reference.h) and the bodies' (body_measures.h).
double sb_run_sample_energy(const sb_scene *scene, const sb_run_result *result, size_t k);

/// The larger of the reference trajectory's extent over [0, duration] and
/// the longest spring rest length (at least 1e-3 m, so a resting scene
/// still has a bound).
double sb_scene_size(const sb_scene *scene, const sb_reference *ref, double duration);

/// A bounding box of positions, and the scene size of DESIGN.md §6 from it:
/// its diagonal or the longest spring rest length, whichever is larger,
/// and at least 1e-3 m.
typedef struct sb_extent {
    double lo[3], hi[3];
} sb_extent;
void sb_extent_init(sb_extent *extent);
void sb_extent_add(sb_extent *extent, const double *x, size_t particles, int dim);
double sb_extent_scene_size(const sb_extent *extent, const sb_scene *scene);

/// Largest particle position error |x_i - xref_i| (dof-long arrays).
double sb_max_particle_error(const double *x, const double *xref, size_t particles, int dim);
/// The same, and in *which (when not NULL) the particle it is largest for.
double sb_worst_particle_error(const double *x, const double *xref, size_t particles, int dim, size_t *which);

/// The size a scene without a closed form is bounded by: the extent of its
/// particles' free flight, x0 + v0 t + g t^2 / 2 over [0, duration] (where
/// they would go if nothing but gravity acted), or the longest spring rest
/// length, at least 1e-3 m. A thrown or falling particle then stays inside
/// 10 x it; one an integrator throws away (to 1e25 m) does not.
double sb_free_flight_size(const sb_scene *scene, double duration);

#ifdef __cplusplus
}
#endif

#endif
