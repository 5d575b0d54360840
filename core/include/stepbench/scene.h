/* stepbench — the engine-agnostic scene model.
 *
 * A scene is what every engine is asked to simulate: particles, springs,
 * drag, static colliders and contact parameters, in SI units with y up.
 * This struct crosses the plugin ABI (plugin.h), so it is plain data:
 * fields are only ever added at the end and `struct_size` tells a plugin
 * how much of it the host filled in.
 *
 * Scenes are read from JSON by sb_scene_load() (scene_load.h); a scene may
 * also be built by hand with sb_scene_default() and the array fields.
 */
#ifndef STEPBENCH_SCENE_H
#define STEPBENCH_SCENE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// One point mass. In a 2-D scene the z components are zero.
typedef struct sb_particle {
    double x[3];    ///< initial position, m
    double v[3];    ///< initial velocity, m/s
    double mass;    ///< kg, > 0 (ignored for pinned particles but still validated)
    double radius;  ///< m, >= 0; 0 is a point particle
    int fixed;      ///< non-zero: pinned, never moves (velocity forced to zero)
} sb_particle;

/// A Hookean spring between particles a and b:
/// F_a = -(k (|d| - rest) + damping (v_rel . d^)) d^,  d = x_a - x_b, v_rel = v_a - v_b,
/// F_b = -F_a. With rest = 0 the elastic part is -k d, defined everywhere.
typedef struct sb_spring {
    uint32_t a, b;   ///< particle indices, a != b
    double k;        ///< stiffness, N/m, >= 0
    double rest;     ///< rest length, m, >= 0
    double damping;  ///< damping along the spring, N s/m, >= 0
} sb_spring;

typedef enum sb_collider_type {
    SB_COLLIDER_PLANE = 1,  ///< H(x) = normal . x - offset
    SB_COLLIDER_SPHERE = 2, ///< H(x) = |x - center| - radius (negated when inside)
    SB_COLLIDER_BOX = 3     ///< axis-aligned box [min, max]
} sb_collider_type;

/// A static implicit surface H(x) = 0, solid where H < 0.
typedef struct sb_collider {
    sb_collider_type type;
    double normal[3];  ///< plane: unit normal (normalised on load)
    double offset;     ///< plane: H(x) = normal . x - offset, m
    double center[3];  ///< sphere: centre, m
    double radius;     ///< sphere: radius, m, > 0
    int inside;        ///< sphere: particles live inside the sphere
    double min[3];     ///< box: lower corner, m
    double max[3];     ///< box: upper corner, m
} sb_collider;

typedef enum sb_contact_mode {
    SB_CONTACT_BACKUP = 0,  ///< default: find the crossing fraction, respond there
    SB_CONTACT_PROJECT = 1  ///< move to the closest surface point, respond
} sb_contact_mode;

/// Contact response parameters, shared by every contact in the scene.
typedef struct sb_contact_params {
    double restitution;    ///< epsilon in [0, 1]; default 0
    double friction;       ///< Coulomb mu, >= 0; default 0
    sb_contact_mode mode;  ///< overshoot handling; default backup
    int pairs;             ///< non-zero: dynamic sphere-sphere contacts
} sb_contact_params;

typedef enum sb_reference_kind {
    SB_REFERENCE_AUTO = 0,  ///< closed form when the content has one (default)
    SB_REFERENCE_NONE = 1   ///< no reference: errors are not computed
} sb_reference_kind;

typedef struct sb_scene {
    uint32_t struct_size;       ///< sizeof(sb_scene) as the host compiled it
    const char *name;           ///< scene name (owned by the scene)
    int dim;                    ///< 2 or 3
    double gravity[3];          ///< m/s^2; default (0, -9.81, 0)
    double duration;            ///< simulated time, s, > 0
    int64_t samples;            ///< output samples in [0, duration], both ends; 0: none
    size_t particle_count;
    sb_particle *particles;
    size_t spring_count;
    sb_spring *springs;
    double drag;                ///< global linear drag c: force -c v on every particle, N s/m
    size_t collider_count;
    sb_collider *colliders;
    sb_contact_params contact;
    sb_reference_kind reference;
} sb_scene;

/// A scene with the documented defaults and no particles.
sb_scene sb_scene_default(void);

/// Frees what sb_scene_load() or the generators allocated; safe on a default scene.
void sb_scene_free(sb_scene *scene);

/// What a scene needs of an engine, derived from its content (SB_CAP_* bits of plugin.h).
uint64_t sb_scene_needs(const sb_scene *scene);

#ifdef __cplusplus
}
#endif

#endif
