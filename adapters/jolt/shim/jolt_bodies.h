/* The C interface of the Jolt shim's rigid bodies and joints
 * (jolt_bodies.cpp): what JoltC 0.3.1 lacks for them (a body's mass and
 * inertia, the gyroscopic flag, velocity caps, hinge and point
 * constraints), made against Jolt's own headers. The Rust side
 * (src/bodies.rs) declares the same functions. Frames are the scene's:
 * q (w, x, y, z) turns the body frame into the world, omega is WORLD-frame,
 * x is the centre of mass (the body's origin). */
#ifndef SB_JOLT_BODIES_H
#define SB_JOLT_BODIES_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sbj_rigid sbj_rigid;

/* A world of rigid bodies and joints, and Jolt's solver settings for it. */
typedef struct sbj_rigid_settings {
    double gravity[3];         /* m/s^2, world */
    unsigned max_bodies;
    unsigned collision_steps;  /* Update(h, collision_steps): Jolt's substeps, 1 */
    unsigned velocity_steps;   /* PhysicsSettings::mNumVelocitySteps, Jolt's default 10 */
    unsigned position_steps;   /* PhysicsSettings::mNumPositionSteps, Jolt's default 2 */
    double baumgarte;          /* PhysicsSettings::mBaumgarte, Jolt's default 0.2 */
    /* Contacts (issue 24): 0 for a scene without planes or pairs (every body
     * a ghost, as before). friction and restitution go on every body and
     * plane (Jolt combines them as sqrt(f1 f2) and max(e1, e2)). */
    int contacts;
    int pairs;                 /* bodies touch each other (contact.pairs) */
    double friction;           /* mu */
    double restitution;        /* e */
    /* Threads that step the world: 1, JobSystemSingleThreaded (the
     * caller's); n > 1, a JobSystemThreadPool of n - 1 workers beside the
     * caller, which runs jobs too. */
    unsigned threads;
} sbj_rigid_settings;

/* A rigid body as the scene gives it. */
typedef struct sbj_body_def {
    double mass;              /* kg */
    double inertia[3];        /* principal moments, kg m^2 */
    double inertia_frame[4];  /* principal frame in the body frame, (w, x, y, z) */
    double x[3], q[4], v[3], omega[3];
    int gyroscopic;           /* BodyCreationSettings::mApplyGyroscopicForce */
    /* The scene's shape (sb_shape_type: 0 none, 1 sphere, 2 box, 3 capsule
     * along the body's y) and its sizes, m. */
    int shape;
    double radius, half_extents[3], half_length;
} sbj_body_def;

/* NULL when Jolt could not make the world. */
sbj_rigid *sbj_rigid_new(const sbj_rigid_settings *settings);
void sbj_rigid_free(sbj_rigid *w);
/* Returns the body's index, or -1 (Jolt made no body). */
int sbj_rigid_add_body(sbj_rigid *w, const sbj_body_def *def);
/* A HingeConstraint (hinge) or PointConstraint (ball) between body `parent`
 * (-1: the world, Body::sFixedToWorld) and body `child`, at the world
 * anchor (and unit world axis) of t = 0. 0, or -1 (Jolt made none). */
int sbj_rigid_add_hinge(sbj_rigid *w, int parent, int child, const double anchor[3], const double axis[3]);
int sbj_rigid_add_ball(sbj_rigid *w, int parent, int child, const double anchor[3]);
/* A static plane n.x = offset (solid below): Jolt 5.0 has no plane shape,
 * a box 2 km wide and 2 m thick whose top face is the plane. 0, or -1. */
int sbj_rigid_add_plane(sbj_rigid *w, const double normal[3], double offset);
/* One PhysicsSystem::Update(h); 0, or -1 with Jolt's error code written. */
int sbj_rigid_step(sbj_rigid *w, double h, int *error);
void sbj_rigid_read(const sbj_rigid *w, int body, double x[3], double q[4], double v[3], double omega[3]);

#ifdef __cplusplus
}
#endif

#endif
