/* stepbench — the engine-agnostic scene model.
 *
 * A scene is what every engine is asked to simulate: particles, springs,
 * drag, static colliders and contact parameters, rigid bodies and joints,
 * in SI units with y up.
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

typedef enum sb_shape_type {
    SB_SHAPE_NONE = 0,     ///< no shape (the body collides with nothing; joints need a shape)
    SB_SHAPE_SPHERE = 1,
    SB_SHAPE_BOX = 2,
    SB_SHAPE_CAPSULE = 3   ///< a segment along the body's y axis, swept by a sphere
} sb_shape_type;

/// A body's shape, centred on its centre of mass, in the body frame. Later
/// issues collide it; today it may supply the inertia and tells how far
/// the body reaches (a joint's anchor must lie within it).
typedef struct sb_shape {
    sb_shape_type type;
    double radius;           ///< sphere, capsule: m, > 0
    double half_extents[3];  ///< box: half sizes along the body's x, y, z (m, > 0)
    double half_length;      ///< capsule: half the length of its axis (m, > 0)
} sb_shape;

/// A rigid body. Its frame has its origin at the centre of mass; its
/// inertia is principal moments in a principal frame whose orientation in
/// the body frame is `inertia_frame` (identity unless the scene gave a full
/// tensor or a frame). A 2-D body turns about z only: q is a turn about z,
/// omega = (0, 0, w), and inertia[2] is its moment.
typedef struct sb_body {
    double mass;              ///< kg, > 0
    double inertia[3];        ///< principal moments about the centre of mass, kg m^2 (I1 + I2 >= I3, every ordering)
    double inertia_frame[4];  ///< the principal axes in the body frame, (w, x, y, z), unit
    sb_shape shape;
    double x[3];              ///< initial centre of mass, world (m)
    double q[4];              ///< initial orientation, body to world, (w, x, y, z), unit
    double v[3];              ///< initial velocity of the centre of mass, world (m/s)
    double omega[3];          ///< initial angular velocity, WORLD frame (rad/s; a body-frame input is turned by q)
} sb_body;

typedef enum sb_joint_type {
    SB_JOINT_HINGE = 1,  ///< one rotation about `axis` through `anchor`
    SB_JOINT_BALL = 2    ///< every rotation about `anchor`
} sb_joint_type;

/// The index standing for the world in sb_joint.b.
#define SB_WORLD UINT32_MAX

/// A joint between bodies a and b (b = SB_WORLD: between a and the world),
/// given as it is at t = 0: each body keeps the anchor's and the axis's
/// place in its own frame.
typedef struct sb_joint {
    sb_joint_type type;
    uint32_t a, b;      ///< body indices, a != b; b may be SB_WORLD
    double anchor[3];   ///< world position of the joint at t = 0 (m)
    double axis[3];     ///< hinge: unit axis, world frame at t = 0 (normalised on load)
} sb_joint;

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
    /* ABI 1.3: rigid bodies and joints (a host of 1.2 fills struct_size up to here) */
    size_t body_count;
    sb_body *bodies;
    size_t joint_count;
    sb_joint *joints;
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
