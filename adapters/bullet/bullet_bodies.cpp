// Bullet's rigid bodies in maximal coordinates: btDiscreteDynamicsWorld
// with one btRigidBody per scene body, joints btHingeConstraint and
// btPoint2PointConstraint solved by btSequentialImpulseConstraintSolver,
// and contacts (issue 24; the mapping above RigidWorld below).
//
// The step (btDiscreteDynamicsWorld::internalSingleStepSimulation, Bullet
// 3.24): the solver integrates the velocities,
//   v1 = v0 + h g,   w1 = w0 + h I_w^-1 tau + (the gyroscopic impulse of the flags),
// applies the joint impulses (Baumgarte: each row's error times erp / h in
// its right-hand side, cfm on its diagonal, `iterations` Gauss-Seidel
// sweeps, no warm starting of joint rows), then integrateTransforms moves
//   x1 = x0 + h v1,   q1 = exp(h w1 / 2) q0   (btTransformUtil::integrateTransform, the exponential map)
// so with the gyroscopic term explicit (flag 2) the rotation is the core's
// symplectic_euler exactly, and with flag 8 its implicit_gyroscopic (one
// Newton step on I w1 + h w1 x I w1 = I w0 in the body frame).
// The gyroscopic flags (btRigidBody.h):
//   0  off: w is only turned by torques, so the body never flips, E and
//      |L| are kept exactly while the world L turns;
//   2  EXPLICIT: -h I^-1 (w x I w), its magnitude capped by the solver's
//      m_maxGyroscopicForce (100 by default; lifted here unless the option says);
//   4  IMPLICIT_WORLD: one Newton step of the implicit equation in the world frame;
//   8  IMPLICIT_BODY (the default since 2.83): the same in the body frame.
// Caps Bullet hard-codes (not liftable from outside): beyond |w| h = pi/4
// (ANGULAR_MOTION_THRESHOLD in btTransformUtil::integrateTransform) the
// angle is scaled to pi/4 / h but the axis term w sin(pi/8) / |w|_capped is
// not, so the renormalised quaternion turns by
// 2 atan(tan(pi/8) |w| h / (pi/4)) instead of |w| h (0.971 rad at |w| h = 1;
// w itself is kept): fast_spin's 500 rad/s turns right only for h <= 1.57 ms.
// btRigidBody::integrateVelocities' pi/2 clamp of |w| h is not on this path
// (the solver integrates the velocities): w is never clamped.
#include "bullet_bodies.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

extern "C" {
#include "adapter_common.h"
}

namespace sb_bullet {

namespace {

// One line each: the integrator and the setting, Bullet's defaults stated.
#define SB_BULLET_JOINTS                                                                                           \
    "; hinge btHingeConstraint, ball btPoint2PointConstraint, sequential impulse (options erp 0.2, cfm 0, "        \
    "iterations 10: Bullet's defaults); no damping, no sleeping; a step's turn |w| h saturates beyond pi/4 rad (hard-coded)"
// Contact settings (issue 24), one line too.
#define SB_BULLET_CONTACTS                                                                                         \
    "; contacts: planes (btStaticPlaneShape), static spheres and boxes (btSphereShape, btBoxShape; bodies "       \
    "outside them) and body pairs of spheres, boxes (margin inside the box) and "                                   \
    "capsules; every surface sqrt(mu), sqrt(e) (Bullet multiplies them; mu <= 10, its cap); one friction row per "   \
    "point along the slip (Bullet's default; option friction_directions=2 adds one across it); restitution "         \
    "velocity threshold 0 (Bullet's 0.2 m/s); penetration shallower than split_threshold -0.04 m by Baumgarte "     \
    "(erp2 0.2) in the velocity, deeper by split impulse; warm starting 0.85, no slop, contact processing "          \
    "threshold unlimited (Bullet's defaults); plane contacts multipoint, 3 perturbations (Bullet's: none); CCD off"

struct GyroMethod {
    const char *name;
    int flags;  // btRigidBodyFlags' gyroscopic bits
};

const GyroMethod kGyroMethods[] = {
    {"gyro_implicit_body", BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY},
    {"gyro_implicit_world", BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_WORLD},
    {"gyro_explicit", BT_ENABLE_GYROSCOPIC_FORCE_EXPLICIT},
    {"gyro_off", 0},
};

const GyroMethod *find_gyro(const char *method)
{
    for (const GyroMethod &g : kGyroMethods)
        if (std::strcmp(g.name, method) == 0)
            return &g;
    return nullptr;
}

}  // namespace

const sb_method kBodyMethods[kBodyMethodCount] = {
    {"gyro_implicit_body",
     "btRigidBody, symplectic Euler, exp-map orientation; gyroscopic term implicit in the body frame, one Newton "
     "step (flag 8, Bullet's default)" SB_BULLET_JOINTS SB_BULLET_CONTACTS,
     1, kBodyCaps | kContactCaps},
    {"gyro_implicit_world",
     "btRigidBody, symplectic Euler, exp-map orientation; gyroscopic term implicit in the world frame, one Newton "
     "step (flag 4)" SB_BULLET_JOINTS SB_BULLET_CONTACTS,
     1, kBodyCaps | kContactCaps},
    {"gyro_explicit",
     "btRigidBody, symplectic Euler, exp-map orientation; gyroscopic term explicit (flag 2), its cap "
     "m_maxGyroscopicForce (100) lifted (option max_gyroscopic_force)" SB_BULLET_JOINTS SB_BULLET_CONTACTS,
     1, kBodyCaps | kContactCaps},
    {"gyro_off",
     "btRigidBody, symplectic Euler, exp-map orientation; gyroscopic term off (flags 0): w changes only by torques, "
     "never flips" SB_BULLET_JOINTS SB_BULLET_CONTACTS,
     1, kBodyCaps | kContactCaps},
    {"multibody",
     "btMultiBody (Featherstone, reduced coordinates: exact joints), symplectic Euler, exp-map base and ball "
     "rotations; gyroscopic term explicit; damping 0 (its default 0.04), coordinate-speed cap 100 lifted, no "
     "sleeping; a step's turn saturates beyond pi/4 rad (hard-coded); contacts: btMultiBodyLinkCollider shapes "
     "and static colliders as the btRigidBody methods', sqrt(mu), sqrt(e), restitution threshold 0 (0.2 m/s), "
     "two friction rows on "
     "btPlaneSpace1's fixed tangents (Bullet's one leaves the other free) scaled into mu j_n together (implicit "
     "cone friction, Bullet's), every overlap by Baumgarte erp2 0.2 (no split impulse), warm starting 0.85, "
     "plane contacts multipoint; a tree's bodies do not collide with each other",
     1, kBodyCaps | kContactCaps},
};

#undef SB_BULLET_JOINTS
#undef SB_BULLET_CONTACTS

bool is_body_method(const char *method)
{
    for (size_t i = 0; i < kBodyMethodCount; ++i)
        if (std::strcmp(kBodyMethods[i].name, method) == 0)
            return true;
    return false;
}

uint64_t body_method_caps(const char *method)
{
    for (size_t i = 0; i < kBodyMethodCount; ++i)
        if (std::strcmp(kBodyMethods[i].name, method) == 0)
            return kBodyMethods[i].capabilities;
    return 0;
}

// ---- frames ------------------------------------------------------------------

btQuaternion to_bt(const double q[4]) { return btQuaternion(q[1], q[2], q[3], q[0]); }

btVector3 to_bt3(const double v[3]) { return btVector3(v[0], v[1], v[2]); }

btQuaternion principal_rotation(const sb_body &body) { return to_bt(body.q) * to_bt(body.inertia_frame); }

sb_body_state to_body_state(const sb_body &body, const btVector3 &x, const btQuaternion &q_principal,
                            const btVector3 &v, const btVector3 &omega)
{
    sb_body_state st;
    const btQuaternion q = q_principal * to_bt(body.inertia_frame).inverse();
    for (int d = 0; d < 3; ++d) {
        st.x[d] = x[d];
        st.v[d] = v[d];
        st.omega[d] = omega[d];
    }
    st.q[0] = q.w();
    st.q[1] = q.x();
    st.q[2] = q.y();
    st.q[3] = q.z();
    return st;
}

// ---- options -------------------------------------------------------------------

namespace {

struct RigidOptions {
    btScalar erp = 0.2;         // btContactSolverInfo::m_erp, Bullet's default
    btScalar cfm = 0.0;         // m_globalCfm, Bullet's default
    int iterations = 10;        // m_numIterations, Bullet's default
    btScalar max_gyroscopic_force = std::numeric_limits<btScalar>::infinity();  // lifted; Bullet's is 100
    int friction_directions = 1;  // contact scenes: 1 (Bullet's default) or 2 (SOLVER_USE_2_FRICTION_DIRECTIONS)
    btScalar split_threshold = -0.04;  // m_splitImpulsePenetrationThreshold, Bullet's default (m, <= 0)
};

// A finite number in [lo, hi]; 0 on success.
int option_number(const sb_option &o, double lo, double hi, const char *range, double *out, char *err,
                  size_t err_size)
{
    char *end = nullptr;
    const double value = std::strtod(o.value, &end);
    if (end == o.value || *end != '\0' || !std::isfinite(value) || value < lo || value > hi) {
        std::snprintf(err, err_size, "option %s: expected a number in %s, got \"%s\"", o.name, range, o.value);
        return -1;
    }
    *out = value;
    return 0;
}

sb_status parse_options(const char *method, const sb_option *options, size_t option_count, RigidOptions *out,
                        char *err, size_t err_size)
{
    const bool multibody = std::strcmp(method, "multibody") == 0;
    const bool explicit_gyro = std::strcmp(method, "gyro_explicit") == 0;
    for (size_t i = 0; i < option_count; ++i) {
        const sb_option &o = options[i];
        double value = 0;
        if (multibody) {
            std::snprintf(err, err_size,
                          "method multibody has no option \"%s\" (it takes none: its joints are exact, its "
                          "contact settings fixed)",
                          o.name);
            return SB_ERR_INVALID;
        }
        if (std::strcmp(o.name, "erp") == 0) {
            if (option_number(o, 0.0, 1.0, "[0, 1]", &value, err, err_size) != 0)
                return SB_ERR_INVALID;
            out->erp = value;
        } else if (std::strcmp(o.name, "cfm") == 0) {
            if (option_number(o, 0.0, 1e6, "[0, 1e6]", &value, err, err_size) != 0)
                return SB_ERR_INVALID;
            out->cfm = value;
        } else if (std::strcmp(o.name, "iterations") == 0) {
            if (sb_adapter_option_count(&o, &out->iterations, err, err_size) != 0)
                return SB_ERR_INVALID;
        } else if (std::strcmp(o.name, "friction_directions") == 0) {
            if (std::strcmp(o.value, "1") != 0 && std::strcmp(o.value, "2") != 0) {
                std::snprintf(err, err_size, "option friction_directions: expected 1 or 2, got \"%s\"", o.value);
                return SB_ERR_INVALID;
            }
            out->friction_directions = o.value[0] - '0';
        } else if (std::strcmp(o.name, "split_threshold") == 0) {
            if (option_number(o, -1e3, 0.0, "[-1e3, 0]", &value, err, err_size) != 0)
                return SB_ERR_INVALID;
            out->split_threshold = value;
        } else if (explicit_gyro && std::strcmp(o.name, "max_gyroscopic_force") == 0) {
            if (option_number(o, 0.0, 1e300, "[0, 1e300]", &value, err, err_size) != 0)
                return SB_ERR_INVALID;
            out->max_gyroscopic_force = value;
        } else {
            std::snprintf(err, err_size,
                          "method %s has no option \"%s\" (options: erp, cfm, iterations, friction_directions, "
                          "split_threshold%s)",
                          method, o.name, explicit_gyro ? ", max_gyroscopic_force" : "");
            return SB_ERR_INVALID;
        }
    }
    return SB_OK;
}

// ---- the maximal-coordinate world ------------------------------------------------

// Contacts (issue 24), only in a scene with colliders or body pairs (a
// scene without them builds the world it did before: no shapes, a simple
// broad phase nothing is ever paired in, Bullet's solver settings).
//
// Shapes, centred on the centre of mass like the scene's:
//   sphere   btSphereShape(r): a point grown by its margin r, exact;
//   box      btBoxShape(half extents): its margin, min(0.04, 0.1 x the
//            smallest half side) (setSafeMargin), lies INSIDE the box, so
//            against a plane (the support vertex with the margin) and a box
//            (btBoxBoxDetector) the box is exact; only a GJK pair (box with
//            capsule) sees its edges rounded by the margin;
//   capsule  btCapsuleShape(r, 2 half_length), along y as the scene's;
//            margin r, exact;
//   none     collides with nothing (filtered out), as the core's.
// Bullet's body frame is the principal frame (bullet_bodies.h), so a body
// whose inertia frame f is turned gets its shape as a btCompoundShape child
// turned by f^-1. Planes are static btRigidBody with btStaticPlaneShape(n,
// offset): solid where n.x < offset, as the scene's.
//
// Combine rules: Bullet multiplies the two surfaces' friction (the product
// capped at 10) and restitution, so every surface carries sqrt(mu) and
// sqrt(e): body on plane and body on body both get the scene's mu and e
// (to one rounding). mu > 10 is refused (the cap would cut it).
//
// The solver (btSequentialImpulseConstraintSolver, 3.24): each contact point
// is a non-negative normal row, its target normal velocity
//   u_n' = e max(-u_n, 0) - (d / h when d > 0: a speculative contact closes its gap d exactly)
// (restitution from the velocity before the step's gravity; no velocity
// threshold here, Bullet's m_restitutionVelocityThreshold is 0.2 m/s), and
// ONE friction row per point along the slip u_t/|u_t| of the point's
// velocity at the start of the step (or any tangent from btPlaneSpace1 when
// it is below 1.5e-8 m/s), clamped to |j_t| <= mu j_n of the current
// iterate: a cone per point, the friction direction the slip's, not the
// axes'. Option friction_directions=2 (SOLVER_USE_2_FRICTION_DIRECTIONS)
// adds a row across the slip, clamped apart: a square about the slip.
// Penetration d < 0 (Bullet's default, kept: option split_threshold, m):
// deeper than 4 cm by split impulse, a second solve of the position error
// d erp2 / h (erp2 0.2) whose velocity moves the positions only (turn erp
// 0.1); shallower in the velocity row itself, Baumgarte's -d erp2 / h,
// which adds energy: the cradle's last ball leaves at 0.82 v, not 0.75 v,
// its 0.5 mm overlap pushed at 0.1 m/s. split_threshold=0 splits every
// depth and keeps the energy, but the split's push, free of friction,
// walks a ten-box stack 7.6 cm sideways in 10 s (0.3 mm by default) and
// lets a held box creep 1e-7 m (6e-11 m by default): measured, tests.
// Warm starting on (0.85 of last step's impulse, Bullet's default),
// `iterations` sweeps (10), no slop, contact processing threshold
// unlimited (every manifold point is solved: the manifold keeps points
// within Bullet's breaking threshold, 0.02 x the shape's angular motion
// disc), CCD off. A box on a plane is multipoint: each step tests its
// support vertex and three perturbed ones (Bullet's default tests one, so
// a resting face is found a corner a step and the box rocks: the slide
// came out 3.9 % slow, measured with split_threshold=0); spheres and
// capsules are not polyhedral and keep the one point.

bool identity_frame(const double f[4]) { return f[0] == 1.0 && f[1] == 0.0 && f[2] == 0.0 && f[3] == 0.0; }

}  // namespace

btCollisionShape *collider_shape(const sb_collider &col, int dim, std::vector<std::unique_ptr<btCollisionShape>> *owned,
                                 btTransform *where)
{
    where->setIdentity();
    if (col.type == SB_COLLIDER_PLANE) {
        owned->push_back(std::make_unique<btStaticPlaneShape>(to_bt3(col.normal), col.offset));
    } else if (col.type == SB_COLLIDER_SPHERE) {
        owned->push_back(std::make_unique<btSphereShape>(col.radius));
        where->setOrigin(to_bt3(col.center));
    } else {
        const double hz = dim == 2 ? 0.5 : 0.5 * (col.max[2] - col.min[2]);
        owned->push_back(std::make_unique<btBoxShape>(
            btVector3(0.5 * (col.max[0] - col.min[0]), 0.5 * (col.max[1] - col.min[1]), hz)));
        where->setOrigin(btVector3(0.5 * (col.min[0] + col.max[0]), 0.5 * (col.min[1] + col.max[1]),
                                   dim == 2 ? 0.0 : 0.5 * (col.min[2] + col.max[2])));
    }
    return owned->back().get();
}

btCollisionShape *collision_shape(const sb_body &b, std::vector<std::unique_ptr<btCollisionShape>> *owned)
{
    const sb_shape &s = b.shape;
    switch (s.type) {
    case SB_SHAPE_SPHERE: owned->push_back(std::make_unique<btSphereShape>(s.radius)); break;
    case SB_SHAPE_BOX: owned->push_back(std::make_unique<btBoxShape>(to_bt3(s.half_extents))); break;
    case SB_SHAPE_CAPSULE: owned->push_back(std::make_unique<btCapsuleShape>(s.radius, 2 * s.half_length)); break;
    default: return nullptr;
    }
    if (identity_frame(b.inertia_frame))
        return owned->back().get();
    // x_world = q_body p_body = (q_body f) f^-1 p_body: the child turned by f^-1
    auto compound = std::make_unique<btCompoundShape>(false, 1);
    compound->addChildShape(btTransform(to_bt(b.inertia_frame).inverse()), owned->back().get());
    owned->push_back(std::move(compound));
    return owned->back().get();
}

void set_contact_solver(btContactSolverInfo &info, int friction_directions, btScalar split_threshold)
{
    info.m_restitutionVelocityThreshold = 0.0;                 // Bullet's 0.2 m/s
    info.m_splitImpulse = 1;                                   // Bullet's default
    info.m_splitImpulsePenetrationThreshold = split_threshold; // Bullet's -0.04 m
    info.m_erp2 = 0.2;                                         // Bullet's default
    info.m_splitImpulseTurnErp = 0.1;                          // Bullet's default
    info.m_linearSlop = 0.0;                                   // Bullet's default
    info.m_warmstartingFactor = 0.85;                          // Bullet's default
    info.m_solverMode =
        SOLVER_USE_WARMSTARTING | SOLVER_SIMD | (friction_directions == 2 ? SOLVER_USE_2_FRICTION_DIRECTIONS : 0);
}

namespace {

class RigidWorld final : public BodyWorld {
public:
    explicit RigidWorld(const sb_scene *scene) : scene_(scene) {}

    ~RigidWorld() override
    {
        if (!world_)
            return;
        for (auto &c : joints_)
            world_->removeConstraint(c.get());
        for (auto &b : bodies_)
            world_->removeRigidBody(b.get());
        for (auto &b : statics_)
            world_->removeRigidBody(b.get());
    }

    void build(int gyro_flags, const RigidOptions &o)
    {
        const bool contacts = scene_->collider_count > 0 || scene_->contact.pairs;
        if (contacts)
            configuration_.setPlaneConvexMultipointIterations(3, 3);
        dispatcher_ = std::make_unique<btCollisionDispatcher>(&configuration_);
        if (contacts)
            broadphase_ = std::make_unique<btDbvtBroadphase>();
        else
            broadphase_ = std::make_unique<btSimpleBroadphase>();
        world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(), &solver_,
                                                           &configuration_);
        world_->setGravity(to_bt3(scene_->gravity));
        btContactSolverInfo &info = world_->getSolverInfo();
        info.m_erp = o.erp;
        info.m_globalCfm = o.cfm;
        info.m_numIterations = o.iterations;
        info.m_maxGyroscopicForce = o.max_gyroscopic_force;
        if (contacts)
            set_contact_solver(info, o.friction_directions, o.split_threshold);
        const btScalar friction = std::sqrt(scene_->contact.friction),
                       restitution = std::sqrt(scene_->contact.restitution);
        for (size_t i = 0; i < scene_->body_count; ++i) {
            const sb_body &b = scene_->bodies[i];
            btCollisionShape *shape = contacts ? collision_shape(b, &shapes_) : nullptr;
            btRigidBody::btRigidBodyConstructionInfo ci(b.mass, nullptr, shape ? shape : &empty_,
                                                        to_bt3(b.inertia));
            ci.m_startWorldTransform = btTransform(principal_rotation(b), to_bt3(b.x));
            ci.m_linearDamping = 0.0;
            ci.m_angularDamping = 0.0;
            ci.m_additionalDamping = false;
            ci.m_friction = friction;
            ci.m_restitution = restitution;
            ci.m_rollingFriction = 0.0;
            ci.m_spinningFriction = 0.0;
            auto body = std::make_unique<btRigidBody>(ci);
            body->setFlags(gyro_flags);  // also clears BT_DISABLE_WORLD_GRAVITY: the world's gravity acts
            body->setLinearVelocity(to_bt3(b.v));
            body->setAngularVelocity(to_bt3(b.omega));  // world frame, as Bullet keeps it
            body->setActivationState(DISABLE_DEACTIVATION);
            body->setSleepingThresholds(0.0, 0.0);
            body->setCcdMotionThreshold(0.0);  // CCD off (Bullet's default)
            // Without a shape (or without contacts): group and mask 0, so the broad phase never pairs it.
            if (shape)
                world_->addRigidBody(body.get(), kGroupBody,
                                     kGroupStatic | (scene_->contact.pairs ? kGroupBody : 0));
            else
                world_->addRigidBody(body.get(), 0, 0);
            bodies_.push_back(std::move(body));
        }
        for (size_t c = 0; c < scene_->collider_count; ++c) {
            btTransform where;
            btRigidBody::btRigidBodyConstructionInfo ci(
                0.0, nullptr, collider_shape(scene_->colliders[c], scene_->dim, &shapes_, &where));
            ci.m_startWorldTransform = where;
            ci.m_friction = friction;
            ci.m_restitution = restitution;
            auto plane = std::make_unique<btRigidBody>(ci);
            world_->addRigidBody(plane.get(), kGroupStatic, kGroupBody);
            statics_.push_back(std::move(plane));
        }
        for (size_t j = 0; j < scene_->joint_count; ++j)
            add_joint(scene_->joints[j]);
    }

    sb_status step(double h, char *err, size_t err_size) override { return step_once(*world_, h, err, err_size); }

    void read(sb_body_state *out) const override
    {
        for (size_t i = 0; i < bodies_.size(); ++i) {
            const btRigidBody &b = *bodies_[i];
            const btTransform &t = b.getCenterOfMassTransform();
            out[i] = to_body_state(scene_->bodies[i], t.getOrigin(), t.getRotation(), b.getLinearVelocity(),
                                   b.getAngularVelocity());
        }
    }

private:
    // A world point and direction in body i's (principal) frame at t = 0.
    btVector3 local_point(size_t i, const btVector3 &p) const
    {
        const sb_body &b = scene_->bodies[i];
        return quatRotate(principal_rotation(b).inverse(), p - to_bt3(b.x));
    }
    btVector3 local_axis(size_t i, const btVector3 &a) const
    {
        return quatRotate(principal_rotation(scene_->bodies[i]).inverse(), a);
    }

    // Hinge: the pivot coincides and the axes align (5 rows); ball: the
    // pivot coincides (3 rows). b = SB_WORLD: Bullet's fixed body. Jointed
    // bodies do not collide with each other (addConstraint's flag).
    void add_joint(const sb_joint &jt)
    {
        const btVector3 anchor = to_bt3(jt.anchor), axis = to_bt3(jt.axis);
        btRigidBody &a = *bodies_[jt.a];
        const bool world = jt.b == SB_WORLD;
        std::unique_ptr<btTypedConstraint> c;
        if (jt.type == SB_JOINT_HINGE) {
            if (world)
                c = std::make_unique<btHingeConstraint>(a, local_point(jt.a, anchor), local_axis(jt.a, axis));
            else
                c = std::make_unique<btHingeConstraint>(a, *bodies_[jt.b], local_point(jt.a, anchor),
                                                        local_point(jt.b, anchor), local_axis(jt.a, axis),
                                                        local_axis(jt.b, axis));
        } else {
            if (world)
                c = std::make_unique<btPoint2PointConstraint>(a, local_point(jt.a, anchor));
            else
                c = std::make_unique<btPoint2PointConstraint>(a, *bodies_[jt.b], local_point(jt.a, anchor),
                                                              local_point(jt.b, anchor));
        }
        world_->addConstraint(c.get(), true);
        joints_.push_back(std::move(c));
    }

    const sb_scene *scene_;
    btDefaultCollisionConfiguration configuration_;
    std::unique_ptr<btCollisionDispatcher> dispatcher_;
    std::unique_ptr<btBroadphaseInterface> broadphase_;
    btSequentialImpulseConstraintSolver solver_;
    btEmptyShape empty_;
    std::vector<std::unique_ptr<btCollisionShape>> shapes_;
    std::unique_ptr<btDiscreteDynamicsWorld> world_;
    std::vector<std::unique_ptr<btRigidBody>> bodies_;
    std::vector<std::unique_ptr<btRigidBody>> statics_;  // the planes
    std::vector<std::unique_ptr<btTypedConstraint>> joints_;
};

}  // namespace

sb_status check_body_options(const char *method, const sb_option *options, size_t option_count, char *err,
                             size_t err_size)
{
    RigidOptions o;
    return parse_options(method, options, option_count, &o, err, err_size);
}

sb_status create_body_world(const sb_scene *scene, const char *method, const sb_option *options,
                            size_t option_count, std::unique_ptr<BodyWorld> *out, char *err, size_t err_size)
{
    RigidOptions o;
    const sb_status st = parse_options(method, options, option_count, &o, err, err_size);
    if (st != SB_OK)
        return st;
    const bool contacts = scene->collider_count > 0 || scene->contact.pairs;
    if (contacts && scene->contact.friction > 10.0) {
        std::snprintf(err, err_size,
                      "method %s cannot express friction %g: Bullet caps the combined friction at 10", method,
                      scene->contact.friction);
        return SB_ERR_UNSUPPORTED;
    }
    for (size_t c = 0; c < scene->collider_count; ++c)
        if (scene->colliders[c].type == SB_COLLIDER_SPHERE && scene->colliders[c].inside) {
            std::snprintf(err, err_size,
                          "method %s cannot express colliders[%zu]: bodies inside a sphere (Bullet's sphere is solid)",
                          method, c);
            return SB_ERR_UNSUPPORTED;
        }
    if (std::strcmp(method, "multibody") == 0)
        return create_multibody_world(scene, out, err, err_size);
    const GyroMethod *g = find_gyro(method);
    if (!g) {
        std::snprintf(err, err_size, "engine bullet has no body method \"%s\"", method);
        return SB_ERR_INVALID;
    }
    auto w = std::make_unique<RigidWorld>(scene);
    w->build(g->flags, o);
    *out = std::move(w);
    return SB_OK;
}

}  // namespace sb_bullet
