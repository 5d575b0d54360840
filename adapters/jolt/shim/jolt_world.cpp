// A stepbench scene as a Jolt PhysicsSystem, through Jolt's C++ API: the
// calls JoltC 0.3.1 lacks (a body's mass, gravity, physics settings,
// constraints). Compiled with exactly the Jolt target's compile definitions
// and options (shim/CMakeLists.txt), so its view of Jolt's classes is the
// library's; sbj_verify_build() checks the version and feature flags.
//
// A particle is a dynamic body whose mass is set directly (mass and inertia
// provided; rotations locked by its allowed DOFs, and z too in 2-D), no
// damping (Jolt's default is 0.05), no speed cap (500 m/s), never asleep.
// Jolt bodies need a shape: a sphere of the particle's radius (1 cm for a
// point), in a layer that touches nothing unless the scene has contacts.
// A pinned particle is a static body.
//
// One Update(h, collision_steps) per step. Each collision step of h/N
// integrates v += (h/N)(g + F/m), solves the constraints, then
// x += (h/N) v: symplectic Euler, positions in double, velocities, masses
// and the step in float. The force given before the step acts in all N.
#include "jolt_world.h"

#include <Jolt/Jolt.h>

#include <Jolt/Core/Factory.h>
#include <Jolt/Core/JobSystemSingleThreaded.h>
#include <Jolt/Core/TempAllocator.h>
#include <Jolt/Physics/Body/BodyCreationSettings.h>
#include <Jolt/Physics/Collision/Shape/BoxShape.h>
#include <Jolt/Physics/Collision/Shape/SphereShape.h>
#include <Jolt/Physics/Constraints/DistanceConstraint.h>
#include <Jolt/Physics/PhysicsSystem.h>
#include <Jolt/RegisterTypes.h>

#include "jolt_common.h"

#include <algorithm>
#include <cfloat>
#include <vector>

using namespace JPH;

namespace {

using namespace sbj;

// Jolt's scratch memory for a step: a stack in one block allocated once
// (as Jolt's TempAllocatorImpl), falling back to the heap for what does not
// fit, where TempAllocatorImpl aborts. TempAllocatorMalloc's malloc/free of
// large blocks every step cost syscalls (mmap/munmap) each step.
class StackTempAllocator final : public TempAllocator {
public:
    explicit StackTempAllocator(uint size)
        : base_(static_cast<uint8 *>(AlignedAllocate(size, JPH_RVECTOR_ALIGNMENT))), size_(size)
    {
    }
    ~StackTempAllocator() override { AlignedFree(base_); }
    void *Allocate(uint size) override
    {
        if (size == 0)
            return nullptr;
        const uint rounded = AlignUp(size, JPH_RVECTOR_ALIGNMENT);
        if (top_ + rounded > size_)
            return AlignedAllocate(size, JPH_RVECTOR_ALIGNMENT);
        void *address = base_ + top_;
        top_ += rounded;
        return address;
    }
    void Free(void *address, uint size) override
    {
        if (address == nullptr)
            return;
        const uint8 *p = static_cast<const uint8 *>(address);
        if (p < base_ || p >= base_ + size_) {
            AlignedFree(address);
            return;
        }
        top_ -= AlignUp(size, JPH_RVECTOR_ALIGNMENT);  // Jolt frees in reverse order
    }

private:
    uint8 *base_;
    uint size_, top_ = 0;
};

Vec3 vec3(const double a[3]) { return Vec3((float)a[0], (float)a[1], (float)a[2]); }
RVec3 rvec3(const double a[3]) { return RVec3(a[0], a[1], a[2]); }

}  // namespace

struct sbj_world {
    explicit sbj_world(uint max_bodies)
        : temp_allocator(contact_limit(max_bodies) * 1024u + (1u << 20))  // a contact constraint takes < 1 KiB
    {
    }
    BroadPhaseLayers broad_phase_layers;
    ObjectVsBroadPhase object_vs_broad_phase;
    LayerPairs layer_pairs;
    StackTempAllocator temp_allocator;
    JobSystemSingleThreaded jobs{cMaxPhysicsJobs};
    PhysicsSystem system;
    std::vector<BodyID> particles, statics;
    std::vector<Ref<Constraint>> springs;
    float restitution = 0, friction = 0;
    bool pairs = false;
    EAllowedDOFs translation = EAllowedDOFs::TranslationX | EAllowedDOFs::TranslationY | EAllowedDOFs::TranslationZ;
    int collision_steps = 1;

    BodyInterface &bodies() { return system.GetBodyInterfaceNoLock(); }
    const BodyInterface &bodies() const { return system.GetBodyInterfaceNoLock(); }

    BodyID add_static(const Shape *shape, RVec3 at, Quat rotation)
    {
        BodyCreationSettings s(shape, at, rotation, EMotionType::Static, kStatic);
        s.mRestitution = restitution;
        s.mFriction = friction;
        const BodyID id = bodies().CreateAndAddBody(s, EActivation::DontActivate);
        if (!id.IsInvalid())
            statics.push_back(id);
        return id;
    }
};

extern "C" {

int sbj_verify_build(void) { return VerifyJoltVersionID() ? 0 : -1; }

sbj_world *sbj_world_new(const sbj_world_settings *settings)
{
    ensure_runtime();
    auto *w = new sbj_world(settings->max_bodies);
    const uint contacts = contact_limit(settings->max_bodies);
    w->system.Init(settings->max_bodies, 0, contacts, contacts, w->broad_phase_layers, w->object_vs_broad_phase,
                   w->layer_pairs);
    w->system.SetGravity(vec3(settings->gravity));
    PhysicsSettings physics = w->system.GetPhysicsSettings();
    physics.mAllowSleeping = false;
    physics.mMinVelocityForRestitution = 0.0f;  // Jolt's default bounces only above 1 m/s
    w->system.SetPhysicsSettings(physics);
    w->restitution = settings->restitution;
    w->friction = settings->friction;
    w->pairs = settings->particle_pairs != 0;
    if (settings->dim == 2)
        w->translation = EAllowedDOFs::TranslationX | EAllowedDOFs::TranslationY;
    w->collision_steps = (int)settings->collision_steps;
    return w;
}

void sbj_world_free(sbj_world *w)
{
    if (!w)
        return;
    for (const Ref<Constraint> &c : w->springs)
        w->system.RemoveConstraint(c);
    for (const std::vector<BodyID> *ids : {&w->particles, &w->statics})
        for (BodyID id : *ids) {
            w->bodies().RemoveBody(id);
            w->bodies().DestroyBody(id);
        }
    delete w;
}

int sbj_add_particle(sbj_world *w, const double x[3], const double v[3], double mass, double radius, int collides,
                     int fixed)
{
    // A sphere shape is reference-counted: the body keeps it alive.
    const Ref<Shape> sphere = new SphereShape(radius > 0 ? (float)radius : 0.01f);
    const ObjectLayer layer =
        !collides ? kGhost : fixed ? (w->pairs ? kPinned : kGhost) : (w->pairs ? kMovingPairs : kMoving);
    BodyCreationSettings s(sphere.GetPtr(), rvec3(x), Quat::sIdentity(), fixed ? EMotionType::Static : EMotionType::Dynamic,
                           layer);
    s.mRestitution = w->restitution;  // Jolt takes max(e1, e2) and sqrt(f1 f2): both sides equal, the scene's
    s.mFriction = w->friction;
    if (!fixed) {
        s.mLinearVelocity = vec3(v);
        s.mAllowedDOFs = w->translation;
        s.mLinearDamping = 0.0f;
        s.mAngularDamping = 0.0f;
        s.mMaxLinearVelocity = FLT_MAX;
        s.mAllowSleeping = false;
        s.mOverrideMassProperties = EOverrideMassProperties::MassAndInertiaProvided;
        s.mMassPropertiesOverride.mMass = (float)mass;
        s.mMassPropertiesOverride.mInertia = Mat44::sScale((float)mass);
    }
    const BodyID id = w->bodies().CreateAndAddBody(s, fixed ? EActivation::DontActivate : EActivation::Activate);
    if (id.IsInvalid())
        return -1;
    w->particles.push_back(id);
    return (int)w->particles.size() - 1;
}

int sbj_add_plane(sbj_world *w, const double normal[3], double offset)
{
    // Jolt 5.0 has no plane shape: a static box 2 km wide and 2 m thick whose
    // top face is the plane (corners exact: convex radius 0). Thin so that
    // its local coordinates near a particle stay small in float.
    const Vec3 n = vec3(normal).Normalized();
    const Ref<Shape> slab = new BoxShape(Vec3(1000.0f, 1.0f, 1000.0f), 0.0f);
    const RVec3 centre = RVec3(normal[0], normal[1], normal[2]) * (offset - 1.0);
    return w->add_static(slab.GetPtr(), centre, Quat::sFromTo(Vec3::sAxisY(), n)).IsInvalid() ? -1 : 0;
}

int sbj_add_sphere(sbj_world *w, const double center[3], double radius)
{
    const Ref<Shape> sphere = new SphereShape((float)radius);
    return w->add_static(sphere.GetPtr(), rvec3(center), Quat::sIdentity()).IsInvalid() ? -1 : 0;
}

int sbj_add_box(sbj_world *w, const double min[3], const double max[3])
{
    const double half[3] = {0.5 * (max[0] - min[0]), 0.5 * (max[1] - min[1]), 0.5 * (max[2] - min[2])};
    const double centre[3] = {0.5 * (max[0] + min[0]), 0.5 * (max[1] + min[1]), 0.5 * (max[2] + min[2])};
    const Ref<Shape> box = new BoxShape(vec3(half), 0.0f);
    return w->add_static(box.GetPtr(), rvec3(centre), Quat::sIdentity()).IsInvalid() ? -1 : 0;
}

int sbj_add_spring(sbj_world *w, int a, int b, double rest, double k, double c)
{
    DistanceConstraintSettings s;
    s.mSpace = EConstraintSpace::WorldSpace;
    s.mPoint1 = w->bodies().GetCenterOfMassPosition(w->particles[(size_t)a]);
    s.mPoint2 = w->bodies().GetCenterOfMassPosition(w->particles[(size_t)b]);
    s.mMinDistance = s.mMaxDistance = (float)rest;
    s.mLimitsSpringSettings = SpringSettings(ESpringMode::StiffnessAndDamping, (float)k, (float)c);
    Ref<Constraint> constraint = w->bodies().CreateConstraint(&s, w->particles[(size_t)a], w->particles[(size_t)b]);
    if (constraint == nullptr)
        return -1;
    w->system.AddConstraint(constraint);
    w->springs.push_back(constraint);
    return 0;
}

void sbj_add_force(sbj_world *w, int particle, const double f[3])
{
    w->bodies().AddForce(w->particles[(size_t)particle], vec3(f));
}

int sbj_step(sbj_world *w, double h, int *error)
{
    const EPhysicsUpdateError e = w->system.Update((float)h, w->collision_steps, &w->temp_allocator, &w->jobs);
    *error = (int)e;
    return e == EPhysicsUpdateError::None ? 0 : -1;
}

void sbj_read(const sbj_world *w, int particle, double x[3], double v[3])
{
    const BodyID id = w->particles[(size_t)particle];
    const RVec3 p = w->bodies().GetCenterOfMassPosition(id);
    const Vec3 u = w->bodies().GetLinearVelocity(id);
    for (int d = 0; d < 3; ++d) {
        x[d] = (double)p[d];
        v[d] = (double)u[d];
    }
}

}  // extern "C"
