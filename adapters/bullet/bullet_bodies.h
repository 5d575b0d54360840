// Bullet's rigid bodies and joints for stepbench (issue 23): the adapter's
// internal interface between bullet_adapter.cpp (the descriptor, the
// particle methods) and the body methods of bullet_bodies.cpp
// (btDiscreteDynamicsWorld, btRigidBody, maximal coordinates) and
// bullet_multibody.cpp (btMultiBodyDynamicsWorld, reduced coordinates).
//
// Frames, as plugin.h's sb_body_state has them: a Bullet body's frame is the
// scene body's PRINCIPAL frame (Bullet takes a diagonal local inertia), so
//   q_bullet = q_body f,   q_body = q_bullet f^-1,   f = sb_body.inertia_frame,
// with the centre of mass at the origin of both; omega and v are world-frame
// on both sides.
#pragma once

#include <btBulletDynamicsCommon.h>

#include <cstddef>
#include <cstdio>
#include <memory>
#include <vector>

extern "C" {
#include "stepbench/plugin.h"
}

namespace sb_bullet {

/// What every body method can express: 3-D rigid bodies with hinge and
/// ball joints (the 2-D scenes are skipped by these caps).
constexpr uint64_t kBodyCaps = SB_CAP_DIM3 | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS;

/// What every body method adds (issue 24): the bodies' shapes collide with
/// the scene's planes and, when the scene asks, with each other, with
/// Coulomb friction and restitution (btMultiBody through
/// btMultiBodyLinkCollider and its own contact rows).
constexpr uint64_t kContactCaps = SB_CAP_PLANE | SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER | SB_CAP_SPHERE_CONTACTS |
                                   SB_CAP_FRICTION | SB_CAP_RESTITUTION;

/// The body methods, in descriptor order (appended after the particle methods).
constexpr size_t kBodyMethodCount = 5;
extern const sb_method kBodyMethods[kBodyMethodCount];

/// True when `method` is one of kBodyMethods.
bool is_body_method(const char *method);

/// The capabilities of body method `method` (0 when it is not one).
uint64_t body_method_caps(const char *method);

/// A scene of rigid bodies (and joints) stepped by Bullet.
class BodyWorld {
public:
    virtual ~BodyWorld() = default;
    /// One stepSimulation(h, 1, h).
    virtual sb_status step(double h, char *err, size_t err_size) = 0;
    /// Every body in scene order, in plugin.h's frames.
    virtual void read(sb_body_state *out) const = 0;
};

/// Checks `options` against body method `method` (unknown option or bad
/// value: SB_ERR_INVALID with a one-line message). Used alone when a body
/// method runs a particle scene.
sb_status check_body_options(const char *method, const sb_option *options, size_t option_count, char *err,
                             size_t err_size);

/// Builds the world of body method `method` for a scene that has bodies
/// and, beside them, nothing but planes and contact parameters (the caller
/// checked the capabilities and the mix); what a scene's shapes or
/// parameters ask beyond Bullet is refused here (SB_ERR_UNSUPPORTED).
/// SB_OK and *out, or a status and a one-line message.
sb_status create_body_world(const sb_scene *scene, const char *method, const sb_option *options,
                            size_t option_count, std::unique_ptr<BodyWorld> *out, char *err, size_t err_size);

// ---- shared by the two worlds ---------------------------------------------

/// One stepSimulation(h, 1, h) of any Bullet world (the particle methods'
/// too): exactly one internal step of the caller's h, or SB_ERR_INTERNAL
/// saying how many Bullet took.
inline sb_status step_once(btDynamicsWorld &world, double h, char *err, size_t err_size)
{
    const int steps = world.stepSimulation(h, 1, h);
    if (steps != 1) {
        std::snprintf(err, err_size, "stepSimulation(%g, 1, %g) took %d internal steps, not 1", h, h, steps);
        return SB_ERR_INTERNAL;
    }
    return SB_OK;
}

/// sb_body's (w, x, y, z) as a btQuaternion (x, y, z, w).
btQuaternion to_bt(const double q[4]);
btVector3 to_bt3(const double v[3]);

/// The body's principal frame at t = 0 turned into the world, q_body f.
btQuaternion principal_rotation(const sb_body &body);

/// plugin.h's state of `body` from its principal frame's pose and world velocities.
sb_body_state to_body_state(const sb_body &body, const btVector3 &x, const btQuaternion &q_principal,
                            const btVector3 &v, const btVector3 &omega);

/// Contact scenes: the collision groups of bodies and of the static colliders.
constexpr int kGroupBody = 1, kGroupStatic = 2;

/// Body b's collision shape in Bullet's (principal) frame, owned by
/// `owned`, or nullptr when it has none (bullet_bodies.cpp has the mapping).
btCollisionShape *collision_shape(const sb_body &b, std::vector<std::unique_ptr<btCollisionShape>> *owned);

/// A scene collider's static shape, owned by `owned`, and where it stands
/// (`where`): a plane btStaticPlaneShape(n, offset), a sphere btSphereShape
/// at its centre (solid: bodies and particles meet it from outside), a box
/// btBoxShape of its half sides at its centre (2-D: 0.5 m deep in z). The
/// particle and both body worlds build their colliders with it.
btCollisionShape *collider_shape(const sb_collider &collider, int dim,
                                 std::vector<std::unique_ptr<btCollisionShape>> *owned, btTransform *where);

/// The contact settings both worlds share (bullet_bodies.cpp): restitution
/// threshold 0, split impulse below `split_threshold` (m, <= 0), Bullet's
/// erp2, turn erp, slop and warm starting, 1 or 2 friction directions.
void set_contact_solver(btContactSolverInfo &info, int friction_directions, btScalar split_threshold);

/// The reduced-coordinate world (bullet_multibody.cpp); options were checked.
sb_status create_multibody_world(const sb_scene *scene, std::unique_ptr<BodyWorld> *out, char *err,
                                 size_t err_size);

}  // namespace sb_bullet
