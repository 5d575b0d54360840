/* stepbench — closed-form reference trajectories and scene energy.
 *
 * A reference is recognised from the scene's content, no field needed:
 *   - ballistic: no springs and no colliders; every particle independently
 *     under gravity and linear drag (free fall, projectile, drag decay);
 *   - oscillator: one free particle on one spring to a pinned anchor, whose
 *     motion stays on the line of the spring (initial velocity and gravity
 *     along it, and the particle never reaches the anchor), undamped,
 *     under-, critically or over-damped by spring damping and drag;
 *   - isotropic oscillator: the same with zero rest length and no spring
 *     damping, any initial velocity (the force -k d is linear everywhere);
 *   - bouncing: particles falling onto one plane with restitution e and no
 *     friction, drag, springs or sphere contacts: parabolas between
 *     impacts, the normal velocity reversed and scaled by e at each, so
 *     apex n is e^(2n) times the first drop height.
 */
#ifndef STEPBENCH_REFERENCE_H
#define STEPBENCH_REFERENCE_H

#include <stddef.h>

#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sb_reference_form {
    SB_FORM_NONE = 0,
    SB_FORM_BALLISTIC = 1,
    SB_FORM_OSCILLATOR_LINE = 2,
    SB_FORM_OSCILLATOR_ISOTROPIC = 3,
    SB_FORM_BOUNCING = 4
} sb_reference_form;

typedef struct sb_reference {
    sb_reference_form form;
    const sb_scene *scene;  ///< borrowed
    /* oscillator: the free particle, its anchor and the 1-D parameters */
    size_t particle, anchor;
    double axis[3];      ///< unit vector anchor -> particle (line form)
    double equilibrium;  ///< line form: equilibrium distance from the anchor, m
    double decay;        ///< a = total damping / (2 m), 1/s
    double omega2;       ///< k / m, 1/s^2
} sb_reference;

/// Recognises a closed form; returns its form (SB_FORM_NONE when the scene
/// has none or turns it off, or has rigid bodies: body_reference.h
/// recognises theirs). `why` (may be NULL) gets a short reason.
sb_reference_form sb_reference_detect(const sb_scene *scene, sb_reference *ref, char *why,
                                      size_t why_size);

/// Positions and velocities of every particle at time t (dof-long each).
void sb_reference_eval(const sb_reference *ref, double t, double *x, double *v);

/// One phrase naming the closed form, e.g. "closed form: ballistic with drag".
const char *sb_reference_describe(const sb_reference *ref);

/// Total mechanical energy: kinetic + gravitational (-m g . x) + elastic.
double sb_scene_energy(const sb_scene *scene, const double *x, const double *v);

/// Non-zero when the scene conserves energy exactly (no drag, no spring
/// damping, no colliders).
int sb_scene_conserves_energy(const sb_scene *scene);

#ifdef __cplusplus
}
#endif

#endif
