// FCL 0.7 (double) as a stepbench engine: collision only.
//
// FCL has no dynamics, so the engine has no stepping methods; suites that
// step it record a skip with that reason. What it offers are the peers of
// the core's sphere tree:
//   - pair methods, one per broad-phase manager: each sphere a
//     CollisionObject with a Sphere geometry at its centre, all registered
//     at once (registerObjects) and set up: that is the build; collide()
//     with a callback is the query. The callback sees every pair whose AABBs
//     overlap; the exact sphere test (the core's arithmetic) filters them,
//     so every manager answers the same set. DynamicAABBTreeCollisionManager_Array
//     is left out: in FCL 0.7 its registerObjects leaks the leaf array it
//     hands its tree (which copies it), and its registerObject reads freed
//     memory when the node array grows (valgrind). SpatialHashing needs a cell
//     size and the scene's bounds: twice the largest radius (a sphere spans
//     at most two cells a side), the set's bounding box.
//   - a mesh method: both meshes BVHModel<OBBRSS>, fcl::collide with as
//     many contacts as there are triangle pairs, no contact geometry: the
//     contacts name the intersecting triangle pairs (FCL's own
//     triangle-triangle test). Build = the two BVHs; query = collide.
// Every entry point catches C++ exceptions at the extern "C" edge.
#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

extern "C" {
#include "adapter_common.h"
}

namespace {

using Manager = fcl::BroadPhaseCollisionManager<double>;
using Object = fcl::CollisionObject<double>;

const sb_method kPairMethods[] = {
    {"dynamic_aabb_tree", "DynamicAABBTreeCollisionManager (pointer tree, top-down on registerObjects)", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"sap", "SaPCollisionManager (sweep and prune on all three axes)", 0, SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"ssap", "SSaPCollisionManager (simple sweep and prune on the axis of largest variance)", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"interval_tree", "IntervalTreeCollisionManager (interval trees per axis)", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"spatial_hashing", "SpatialHashingCollisionManager (cells of twice the largest radius over the set's box, 2n buckets)", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"naive", "NaiveCollisionManager (every pair of boxes: the O(n^2) reference)", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
};
constexpr size_t kPairMethodCount = sizeof kPairMethods / sizeof kPairMethods[0];

const sb_method kMeshMethods[] = {
    {"bvh_obbrss", "BVHModel<OBBRSS> against BVHModel<OBBRSS> (fcl::collide; FCL's triangle test)", 0, SB_CAP_DIM3},
};

void copy_error(char *err, size_t size, const char *text) { std::snprintf(err, size, "%s", text); }

std::unique_ptr<Manager> make_manager(size_t which, size_t n, int dim, const double *c, const double *r)
{
    switch (which) {
    case 0: return std::make_unique<fcl::DynamicAABBTreeCollisionManager<double>>();
    case 1: return std::make_unique<fcl::SaPCollisionManager<double>>();
    case 2: return std::make_unique<fcl::SSaPCollisionManager<double>>();
    case 3: return std::make_unique<fcl::IntervalTreeCollisionManager<double>>();
    case 4: {
        fcl::Vector3<double> lo = fcl::Vector3<double>::Zero(), hi = fcl::Vector3<double>::Zero();
        double largest = 0.0;
        for (size_t i = 0; i < n; ++i) {
            for (int d = 0; d < 3; ++d) { /* a 2-D set's spheres still reach +-r in z */
                const double x = d < dim ? c[i * (size_t)dim + (size_t)d] : 0.0;
                lo[d] = i == 0 ? x - r[i] : std::fmin(lo[d], x - r[i]);
                hi[d] = i == 0 ? x + r[i] : std::fmax(hi[d], x + r[i]);
            }
            largest = std::fmax(largest, r[i]);
        }
        const double cell = largest > 0.0 ? 2.0 * largest : 1.0;
        // a hash table of a bucket or two per sphere: FCL's default of 1000
        // buckets makes every lookup a scan of n/1000 cells
        const unsigned buckets = (unsigned)std::min<size_t>(std::max<size_t>(1000, 2 * n), 1u << 26);
        return std::make_unique<fcl::SpatialHashingCollisionManager<double>>(cell, lo, hi, buckets);
    }
    default: return std::make_unique<fcl::NaiveCollisionManager<double>>();
    }
}

struct PairFilter {
    const double *centers, *radii;
    int dim;
    sb_pair_output *out;
    double candidates = 0;
    bool failed = false;
};

// FCL's callback: return true to stop. The objects carry their index.
bool pair_callback(Object *a, Object *b, void *data)
{
    auto *f = static_cast<PairFilter *>(data);
    const auto i = (uint32_t)(uintptr_t)a->getUserData(), j = (uint32_t)(uintptr_t)b->getUserData();
    f->candidates += 1.0;
    if (sb_adapter_spheres_overlap(f->centers, f->radii, f->dim, i, j) && sb_adapter_push_pair(f->out, i, j) != 0)
        f->failed = true;
    return f->failed;
}

sb_status pairs(const char *method, size_t n, int dim, const double *c, const double *r, sb_pair_output *out,
                char *err, size_t err_size)
{
    size_t which = kPairMethodCount;
    for (size_t m = 0; m < kPairMethodCount; ++m)
        if (std::strcmp(method, kPairMethods[m].name) == 0)
            which = m;
    if (which == kPairMethodCount) {
        std::snprintf(err, err_size,
                      "engine fcl has no pair method \"%s\" (dynamic_aabb_tree, sap, ssap, interval_tree, "
                      "spatial_hashing, naive)",
                      method);
        return SB_ERR_INVALID;
    }
    const uint64_t t0 = sb_adapter_now_ns();
    // One Sphere geometry per radius would be n allocations either way;
    // FCL shares geometries through shared_ptr, so each sphere gets its own.
    std::vector<std::unique_ptr<Object>> objects;
    std::vector<Object *> registered;
    objects.reserve(n);
    registered.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        // The geometry only proposes candidates: its radius is widened a
        // little (1e-9 relative and absolute), as in the other adapters, so
        // rounding of the boxes cannot drop a pair and a point still has one.
        auto sphere = std::make_shared<fcl::Sphere<double>>(r[i] * (1.0 + 1e-9) + 1e-9);
        const double *x = c + i * (size_t)dim;
        fcl::Transform3<double> at = fcl::Transform3<double>::Identity();
        at.translation() = fcl::Vector3<double>(x[0], x[1], dim == 3 ? x[2] : 0.0);
        objects.push_back(std::make_unique<Object>(sphere, at));
        objects.back()->setUserData(reinterpret_cast<void *>((uintptr_t)i));
        objects.back()->computeAABB();
        registered.push_back(objects.back().get());
    }
    std::unique_ptr<Manager> manager = make_manager(which, n, dim, c, r);
    manager->registerObjects(registered);
    manager->setup();
    const uint64_t t1 = sb_adapter_now_ns();
    PairFilter filter{c, r, dim, out};
    manager->collide(&filter, pair_callback);
    const uint64_t t2 = sb_adapter_now_ns();
    return sb_adapter_pairs_done(out, n, filter.failed, t0, t1, t2, filter.candidates, err, err_size);
}

std::shared_ptr<fcl::BVHModel<fcl::OBBRSS<double>>> make_bvh(const sb_mesh_view &m)
{
    std::vector<fcl::Vector3<double>> vertices(m.vertex_count);
    for (size_t v = 0; v < m.vertex_count; ++v)
        vertices[v] = fcl::Vector3<double>(m.vertices[3 * v], m.vertices[3 * v + 1], m.vertices[3 * v + 2]);
    std::vector<fcl::Triangle> triangles(m.triangle_count);
    for (size_t t = 0; t < m.triangle_count; ++t)
        triangles[t] = fcl::Triangle(m.triangles[3 * t], m.triangles[3 * t + 1], m.triangles[3 * t + 2]);
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSS<double>>>();
    model->beginModel((int)m.triangle_count, (int)m.vertex_count);
    model->addSubModel(vertices, triangles);
    model->endModel();
    return model;
}

sb_status mesh_pairs(const char *method, const sb_mesh_view *a, const sb_mesh_view *b, sb_pair_output *out,
                     char *err, size_t err_size)
{
    if (std::strcmp(method, "bvh_obbrss") != 0) {
        std::snprintf(err, err_size, "engine fcl has no mesh method \"%s\" (bvh_obbrss)", method);
        return SB_ERR_INVALID;
    }
    const uint64_t t0 = sb_adapter_now_ns();
    const fcl::Transform3<double> identity = fcl::Transform3<double>::Identity();
    Object ma(make_bvh(*a), identity), mb(make_bvh(*b), identity);
    const uint64_t t1 = sb_adapter_now_ns();
    // Without contact geometry FCL still records which triangles meet, one
    // contact per pair, up to num_max_contacts: room for every pair.
    fcl::CollisionRequest<double> request(a->triangle_count * b->triangle_count + 1, false);
    fcl::CollisionResult<double> result;
    fcl::collide(&ma, &mb, request, result);
    const uint64_t t2 = sb_adapter_now_ns();
    const size_t n = result.numContacts();
    if (n > out->capacity && out->grow(out, n) != 0) {
        copy_error(err, err_size, "out of memory for the triangle pairs");
        return SB_ERR_NOMEM;
    }
    out->count = 0;
    for (size_t k = 0; k < n; ++k) {
        const fcl::Contact<double> &contact = result.getContact(k);
        out->pairs[2 * out->count] = (uint32_t)contact.b1;
        out->pairs[2 * out->count + 1] = (uint32_t)contact.b2;
        out->count++;
    }
    out->build_ns = t1 - t0;
    out->query_ns = t2 - t1;
    out->counter_count = 1;
    out->counters[0].name = "contacts";
    out->counters[0].value = (double)n;
    return SB_OK;
}

}  // namespace

extern "C" {

static sb_status fcl_create(const sb_scene *, const char *method, const sb_option *, size_t, sb_instance **out,
                            char *err, size_t err_size)
{
    *out = nullptr;
    std::snprintf(err, err_size, "engine fcl has no method \"%s\": it is a collision library, with no dynamics",
                  method);
    return SB_ERR_UNSUPPORTED;
}

static sb_status fcl_step(sb_instance *, double, char *err, size_t err_size)
{
    copy_error(err, err_size, "engine fcl cannot step: it is a collision library");
    return SB_ERR_UNSUPPORTED;
}

static sb_status fcl_read_state(sb_instance *, double *, double *) { return SB_ERR_UNSUPPORTED; }

static void fcl_destroy(sb_instance *) {}

static sb_status fcl_pairs(const char *method, size_t n, int dim, const double *centers, const double *radii,
                           sb_pair_output *out, char *err, size_t err_size)
{
    try {
        return pairs(method, n, dim, centers, radii, out, err, err_size);
    } catch (const std::bad_alloc &) {
        copy_error(err, err_size, "out of memory in FCL's broad phase");
        return SB_ERR_NOMEM;
    } catch (...) {
        copy_error(err, err_size, "FCL raised an exception in its broad phase");
        return SB_ERR_INTERNAL;
    }
}

static sb_status fcl_mesh_pairs(const char *method, const sb_mesh_view *a, const sb_mesh_view *b,
                                sb_pair_output *out, char *err, size_t err_size)
{
    try {
        return mesh_pairs(method, a, b, out, err, err_size);
    } catch (const std::bad_alloc &) {
        copy_error(err, err_size, "out of memory in FCL's mesh query");
        return SB_ERR_NOMEM;
    } catch (...) {
        copy_error(err, err_size, "FCL raised an exception in its mesh query");
        return SB_ERR_INTERNAL;
    }
}

static sb_engine fcl_engine = {
    SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), "fcl", FCL_VERSION,
    SB_PRECISION_DOUBLE, SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY, 0, nullptr,
    fcl_create, fcl_step, fcl_read_state, fcl_destroy, nullptr,
    (uint32_t)kPairMethodCount, kPairMethods, fcl_pairs,
    (uint32_t)(sizeof kMeshMethods / sizeof kMeshMethods[0]), kMeshMethods, fcl_mesh_pairs, nullptr};

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t, uint32_t) { return &fcl_engine; }

}  // extern "C"
