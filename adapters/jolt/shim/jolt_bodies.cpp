// Rigid bodies and joints as a Jolt PhysicsSystem of their own, through
// Jolt's C++ API (JoltC 0.3.1 has no mass-properties override and no
// constraints). Compiled with the Jolt target's definitions, as
// jolt_world.cpp.
//
// A body: BodyCreationSettings of a dynamic body whose mass and inertia are
// provided (mOverrideMassProperties = MassAndInertiaProvided; the inertia
// matrix R diag(I) R^T in the body frame, R the scene's inertia_frame), then
// its inverse inertia set to exactly 1/I in that principal frame (Jolt
// would otherwise recover them by a float eigen-decomposition). Jolt needs
// a shape: a sphere of 1 cm at the centre of mass, its mass overridden, in
// the object layer that touches nothing (kGhost). Every default that
// changes the answer made explicit: damping 0 (Jolt's 0.05), no speed caps
// (Jolt's 500 m/s and 0.25 pi * 60 = 47.1 rad/s lifted to FLT_MAX), never
// asleep, gravity factor 1 with the scene's gravity, the gyroscopic flag as
// the method says (Jolt's default false).
//
// Contacts (a scene with planes or contact.pairs): each body gets the
// scene's shape instead of the ghost sphere, in layer kMoving (touching the
// planes) or kMovingPairs (and each other): SphereShape, BoxShape with
// convex radius 0 (Jolt's default 0.05 m would round the corners; 0 makes
// the box the scene's, its penetration found by EPA), CapsuleShape (Jolt's
// is along y, as the scene's); its mass and inertia still the provided
// ones. Every body and plane has mFriction = mu and mRestitution = e, so
// Jolt's combines (sqrt(mu1 mu2), max(e1, e2)) give the scene's. Friction
// is a circular cone per contact point (ContactConstraintManager: the two
// tangent impulses clamped together to mu lambda_n). Settings that change
// a contact's answer, made explicit [Jolt's default]:
// mMinVelocityForRestitution 0 [1 m/s], mPenetrationSlop 1e-3 m [0.02 m],
// mSpeculativeContactDistance 1e-3 m [0.02 m], mBaumgarte as the option
// [0.2], mAllowSleeping false [true], no CCD (EMotionQuality::Discrete, the
// default), one thread (JobSystemSingleThreaded; option threads=N: a
// JobSystemThreadPool of N - 1 workers beside the caller).
//
// One step, Update(h, N): each of the N collision steps of h/N does
//   v += (h/N) g;  w_b' = rescale(w_b - (h/N) I^-1 (w_b x I w_b))  [gyroscopic on]
//   velocity solve of the constraints (velocity_steps iterations, warm started)
//   x += (h/N) v;  q = exp((h/N) w) q  (axis-angle in world, renormalised)
//   position solve (position_steps iterations, Baumgarte factor)
// where rescale keeps |I w_b| (MotionProperties::ApplyGyroscopicForceInternal):
// semi-implicit Euler with an explicit gyroscopic term whose |L| is
// restored. Positions are double (JPH_DOUBLE_PRECISION); orientations,
// velocities, inertias and the step are float.
#include "jolt_bodies.h"

#include <Jolt/Jolt.h>

#include <Jolt/Core/JobSystemSingleThreaded.h>
#include <Jolt/Core/JobSystemThreadPool.h>
#include <Jolt/Core/TempAllocator.h>
#include <Jolt/Physics/Body/BodyCreationSettings.h>
#include <Jolt/Physics/Body/BodyLock.h>
#include <Jolt/Physics/Collision/Shape/BoxShape.h>
#include <Jolt/Physics/Collision/Shape/CapsuleShape.h>
#include <Jolt/Physics/Collision/Shape/SphereShape.h>
#include <Jolt/Physics/Constraints/HingeConstraint.h>
#include <Jolt/Physics/Constraints/PointConstraint.h>
#include <Jolt/Physics/PhysicsSystem.h>

#include "jolt_common.h"

#include <cfloat>
#include <cmath>
#include <new>
#include <memory>
#include <vector>

using namespace JPH;

namespace {

using namespace sbj;

Vec3 vec3(const double a[3]) { return Vec3((float)a[0], (float)a[1], (float)a[2]); }
RVec3 rvec3(const double a[3]) { return RVec3(a[0], a[1], a[2]); }
// The scene's (w, x, y, z) as Jolt's Quat(x, y, z, w), renormalised in float.
Quat quat(const double q[4]) { return Quat((float)q[1], (float)q[2], (float)q[3], (float)q[0]).Normalized(); }

// A unit vector perpendicular to the unit `axis` (the hinge's normal axis:
// any one does, both bodies get the same).
Vec3 normal_to(Vec3 axis) { return axis.GetNormalizedPerpendicular(); }

}  // namespace

struct sbj_rigid {
    explicit sbj_rigid(uint max_bodies) : temp_allocator(contact_limit(max_bodies) * 1024u + (1u << 20) + max_bodies * 4096u) {}
    BroadPhaseLayers broad_phase_layers;
    ObjectVsBroadPhase object_vs_broad_phase;
    LayerPairs layer_pairs;
    TempAllocatorImpl temp_allocator;  // constraints, islands and (contact scenes) pairs and manifolds
    std::unique_ptr<JobSystem> jobs;  // single-threaded, or a pool (settings' threads)
    PhysicsSystem system;
    std::vector<BodyID> bodies, statics;
    std::vector<Ref<Constraint>> joints;
    int collision_steps = 1;
    bool contacts = false, pairs = false;
    float friction = 0, restitution = 0;

    BodyInterface &body_interface() { return system.GetBodyInterfaceNoLock(); }
    const BodyInterface &body_interface() const { return system.GetBodyInterfaceNoLock(); }

    // The body of index i, or the world (an invalid ID: CreateConstraint
    // takes Body::sFixedToWorld for it) for -1.
    BodyID id(int i) const { return i < 0 ? BodyID() : bodies[(size_t)i]; }

    int add_joint(const TwoBodyConstraintSettings &s, int parent, int child)
    {
        // Jolt's body 1 is the parent (the world or the previous link), body 2 the child.
        Ref<Constraint> c = body_interface().CreateConstraint(&s, id(parent), id(child));
        if (c == nullptr)
            return -1;
        system.AddConstraint(c);
        joints.push_back(c);
        return 0;
    }
};

extern "C" {

sbj_rigid *sbj_rigid_new(const sbj_rigid_settings *settings)
{
    try {
        ensure_runtime();
        auto *w = new sbj_rigid(settings->max_bodies);
        if (settings->threads > 1)
            w->jobs = std::make_unique<JobSystemThreadPool>(cMaxPhysicsJobs, cMaxPhysicsBarriers,
                                                            (int)settings->threads - 1);
        else
            w->jobs = std::make_unique<JobSystemSingleThreaded>(cMaxPhysicsJobs);
        const uint contacts = contact_limit(settings->max_bodies);
        w->system.Init(settings->max_bodies, 0, contacts, contacts, w->broad_phase_layers, w->object_vs_broad_phase,
                       w->layer_pairs);
        w->system.SetGravity(vec3(settings->gravity));
        PhysicsSettings physics = w->system.GetPhysicsSettings();
        physics.mAllowSleeping = false;
        physics.mNumVelocitySteps = settings->velocity_steps;
        physics.mNumPositionSteps = settings->position_steps;
        physics.mBaumgarte = (float)settings->baumgarte;
        if (settings->contacts) {
            physics.mMinVelocityForRestitution = 0.0f;     // Jolt's 1 m/s: bounces at every speed
            physics.mPenetrationSlop = 1e-3f;              // Jolt's 0.02 m sunk in before it pushes out
            physics.mSpeculativeContactDistance = 1e-3f;   // Jolt's 0.02 m
        }
        w->system.SetPhysicsSettings(physics);
        w->collision_steps = (int)settings->collision_steps;
        w->contacts = settings->contacts != 0;
        w->pairs = settings->pairs != 0;
        w->friction = (float)settings->friction;
        w->restitution = (float)settings->restitution;
        return w;
    } catch (...) {
        return nullptr;
    }
}

void sbj_rigid_free(sbj_rigid *w)
{
    if (!w)
        return;
    for (const Ref<Constraint> &c : w->joints)
        w->system.RemoveConstraint(c);
    w->joints.clear();
    for (const std::vector<BodyID> *ids : {&w->bodies, &w->statics})
        for (BodyID id : *ids) {
            w->body_interface().RemoveBody(id);
            w->body_interface().DestroyBody(id);
        }
    delete w;
}

int sbj_rigid_add_body(sbj_rigid *w, const sbj_body_def *d)
{
    try {
        Ref<Shape> shape = new SphereShape(0.01f);  // a shape Jolt needs; its mass is overridden
        ObjectLayer layer = kGhost;
        if (w->contacts && d->shape != 0) {
            layer = w->pairs ? kMovingPairs : kMoving;
            if (d->shape == 1)
                shape = new SphereShape((float)d->radius);
            else if (d->shape == 2)
                shape = new BoxShape(vec3(d->half_extents), 0.0f);
            else
                shape = new CapsuleShape((float)d->half_length, (float)d->radius);
        }
        BodyCreationSettings s(shape.GetPtr(), rvec3(d->x), quat(d->q), EMotionType::Dynamic, layer);
        s.mFriction = w->friction;
        s.mRestitution = w->restitution;
        s.mLinearVelocity = vec3(d->v);
        s.mAngularVelocity = vec3(d->omega);  // world frame, as Jolt's
        s.mLinearDamping = 0.0f;
        s.mAngularDamping = 0.0f;
        s.mMaxLinearVelocity = FLT_MAX;
        s.mMaxAngularVelocity = FLT_MAX;
        s.mAllowSleeping = false;
        s.mGravityFactor = 1.0f;
        s.mApplyGyroscopicForce = d->gyroscopic != 0;
        s.mOverrideMassProperties = EOverrideMassProperties::MassAndInertiaProvided;
        s.mMassPropertiesOverride.mMass = (float)d->mass;
        // I_body = R diag(I) R^T, R the principal frame in the body frame.
        const Quat frame = quat(d->inertia_frame);
        const Mat44 r = Mat44::sRotation(frame);
        s.mMassPropertiesOverride.mInertia = r * Mat44::sScale(vec3(d->inertia)) * r.Transposed3x3();
        const BodyID id = w->body_interface().CreateAndAddBody(s, EActivation::Activate);
        if (id.IsInvalid())
            return -1;
        {
            // The moments exactly (1/I in float) in the scene's principal
            // frame, not Jolt's eigen-decomposition of the matrix above.
            BodyLockWrite lock(w->system.GetBodyLockInterfaceNoLock(), id);
            if (lock.Succeeded()) {
                const Vec3 inverse((float)(1.0 / d->inertia[0]), (float)(1.0 / d->inertia[1]),
                                   (float)(1.0 / d->inertia[2]));
                lock.GetBody().GetMotionProperties()->SetInverseInertia(inverse, frame);
            }
        }
        w->bodies.push_back(id);
        return (int)w->bodies.size() - 1;
    } catch (...) {
        return -1;
    }
}

// Hinge (HingeConstraintSettings, world space): the two bodies' copies of
// the anchor coincide (3 rows: C = p2 - p1) and their copies of the axis
// stay parallel (2 rows: C = (a1 . b2, a1 . c2) with b2, c2 normal to the
// axis in body 2); no limits (mLimitsMin/Max = -pi/pi), no motor, no
// friction.
int sbj_rigid_add_hinge(sbj_rigid *w, int parent, int child, const double anchor[3], const double axis[3])
{
    try {
        HingeConstraintSettings s;
        s.mSpace = EConstraintSpace::WorldSpace;
        s.mPoint1 = s.mPoint2 = rvec3(anchor);
        const Vec3 a = vec3(axis).Normalized();
        s.mHingeAxis1 = s.mHingeAxis2 = a;
        s.mNormalAxis1 = s.mNormalAxis2 = normal_to(a);
        return w->add_joint(s, parent, child);
    } catch (...) {
        return -1;
    }
}

// Ball (PointConstraintSettings, world space): C = p2 - p1, 3 rows.
int sbj_rigid_add_ball(sbj_rigid *w, int parent, int child, const double anchor[3])
{
    try {
        PointConstraintSettings s;
        s.mSpace = EConstraintSpace::WorldSpace;
        s.mPoint1 = s.mPoint2 = rvec3(anchor);
        return w->add_joint(s, parent, child);
    } catch (...) {
        return -1;
    }
}

int sbj_rigid_add_plane(sbj_rigid *w, const double normal[3], double offset)
{
    try {
        // Thin (2 m) so that its local coordinates near a body stay small in
        // float; corners exact (convex radius 0). As jolt_world.cpp's plane.
        const Vec3 n = vec3(normal).Normalized();
        const Ref<Shape> slab = new BoxShape(Vec3(1000.0f, 1.0f, 1000.0f), 0.0f);
        const RVec3 centre = RVec3(normal[0], normal[1], normal[2]) * (offset - 1.0);
        BodyCreationSettings s(slab.GetPtr(), centre, Quat::sFromTo(Vec3::sAxisY(), n), EMotionType::Static, kStatic);
        s.mFriction = w->friction;
        s.mRestitution = w->restitution;
        const BodyID id = w->body_interface().CreateAndAddBody(s, EActivation::DontActivate);
        if (id.IsInvalid())
            return -1;
        w->statics.push_back(id);
        return 0;
    } catch (...) {
        return -1;
    }
}

int sbj_rigid_step(sbj_rigid *w, double h, int *error)
{
    const EPhysicsUpdateError e = w->system.Update((float)h, w->collision_steps, &w->temp_allocator, w->jobs.get());
    *error = (int)e;
    return e == EPhysicsUpdateError::None ? 0 : -1;
}

void sbj_rigid_read(const sbj_rigid *w, int body, double x[3], double q[4], double v[3], double omega[3])
{
    const BodyID id = w->bodies[(size_t)body];
    const BodyInterface &b = w->body_interface();
    const RVec3 p = b.GetCenterOfMassPosition(id);
    const Quat r = b.GetRotation(id);
    const Vec3 u = b.GetLinearVelocity(id), o = b.GetAngularVelocity(id);
    for (int k = 0; k < 3; ++k) {
        x[k] = (double)p[k];
        v[k] = (double)u[k];
        omega[k] = (double)o[k];
    }
    q[0] = r.GetW();
    q[1] = r.GetX();
    q[2] = r.GetY();
    q[3] = r.GetZ();
}

}  // extern "C"
