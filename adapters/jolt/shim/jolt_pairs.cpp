// Pair queries on Jolt's broad phase (its BroadPhaseQuadTree, through
// PhysicsSystem::GetBroadPhaseQuery): each sphere a static body, added in
// one batch (AddBodiesPrepare/Finalize, as Jolt recommends for many
// bodies), optionally OptimizeBroadPhase, then one CollideAABox per sphere.
// Jolt keeps float boxes: each sphere's shape and query box are widened by
// a relative 1e-6 of its extent so rounding loses no overlapping pair; the
// caller's exact test keeps the pairs.
#include "jolt_world.h"

#include <Jolt/Jolt.h>

#include <Jolt/Physics/Body/BodyCreationSettings.h>
#include <Jolt/Physics/Collision/CollisionCollectorImpl.h>
#include <Jolt/Physics/Collision/Shape/SphereShape.h>
#include <Jolt/Physics/PhysicsSystem.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "jolt_common.h"

using namespace JPH;

namespace {

uint64_t now_ns()
{
    return (uint64_t)std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

// The widening float_safe_box applies on the Rust side, here for Jolt's
// shapes and query boxes.
double padded_radius(const double *c, const double *r, int dim, size_t i)
{
    double extent = r[i];
    for (int d = 0; d < dim; ++d)
        extent += std::fabs(c[i * (size_t)dim + (size_t)d]);
    return r[i] + 1e-6 * extent + 1e-30;
}

}  // namespace

extern "C" int sbj_pairs(const double *centers, const double *radii, size_t n, int dim, int optimize,
                         sbj_pair_visit visit, void *context, uint64_t *build_ns, uint64_t *query_ns)
{
    sbj::ensure_runtime();
    const uint64_t t0 = now_ns();
    sbj::BroadPhaseLayers layers;
    sbj::ObjectVsBroadPhase object_vs_broad_phase;
    sbj::LayerPairs layer_pairs;
    PhysicsSystem system;
    system.Init((uint)n + 1, 0, 1024, 1024, layers, object_vs_broad_phase, layer_pairs);
    BodyInterface &bodies = system.GetBodyInterfaceNoLock();
    std::vector<BodyID> ids;
    ids.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        const double *c = centers + i * (size_t)dim;
        const RVec3 at(c[0], c[1], dim == 3 ? c[2] : 0.0);
        BodyCreationSettings s(new SphereShape((float)padded_radius(centers, radii, dim, i)), at, Quat::sIdentity(),
                               EMotionType::Static, sbj::kStatic);
        s.mUserData = i;
        Body *body = bodies.CreateBody(s);
        if (body == nullptr)
            return -1;
        ids.push_back(body->GetID());
    }
    if (n > 0) {
        BodyInterface::AddState state = bodies.AddBodiesPrepare(ids.data(), (int)n);
        bodies.AddBodiesFinalize(ids.data(), (int)n, state, EActivation::DontActivate);
    }
    if (optimize)
        system.OptimizeBroadPhase();
    const uint64_t t1 = now_ns();
    AllHitCollisionCollector<CollideShapeBodyCollector> hits;
    int stopped = 0;
    for (size_t i = 0; i < n && !stopped; ++i) {
        const double *c = centers + i * (size_t)dim, pad = padded_radius(centers, radii, dim, i);
        const Vec3 lo((float)(c[0] - pad), (float)(c[1] - pad), dim == 3 ? (float)(c[2] - pad) : (float)-pad);
        const Vec3 hi((float)(c[0] + pad), (float)(c[1] + pad), dim == 3 ? (float)(c[2] + pad) : (float)pad);
        hits.Reset();
        system.GetBroadPhaseQuery().CollideAABox(AABox(lo, hi), hits);
        for (const BodyID &hit : hits.mHits) {
            const size_t other = (size_t)bodies.GetUserData(hit);
            if (other > i && !visit(context, (uint32_t)i, (uint32_t)other)) {
                stopped = 1;
                break;
            }
        }
    }
    const uint64_t t2 = now_ns();
    if (n > 0)
        bodies.RemoveBodies(ids.data(), (int)n);
    bodies.DestroyBodies(ids.data(), (int)n);
    *build_ns = t1 - t0;
    *query_ns = t2 - t1;
    return 0;
}
