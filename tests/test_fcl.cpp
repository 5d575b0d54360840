// FCL through its adapter: a collision-only engine. Every broad-phase
// manager's pair set equals brute force (random and clustered sets are in
// test_pair_engines.cpp; here the shipped 1e4 cloud in 3-D and 2-D), its
// BVH mesh query equals the core's exact triangle pairs, and stepping is
// refused with the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "support.h"

extern "C" {
#include "case_kind.h"
#include "case_run.h"
#include "mesh_io.h"
}

namespace {

using Pairs = std::vector<std::pair<uint32_t, uint32_t>>;

Pairs sorted_pairs(const sb_pair_output &out)
{
    Pairs v;
    for (size_t k = 0; k < out.count; ++k)
        v.emplace_back(std::min(out.pairs[2 * k], out.pairs[2 * k + 1]), std::max(out.pairs[2 * k], out.pairs[2 * k + 1]));
    std::sort(v.begin(), v.end());
    return v;
}

Pairs sphere_pairs(const char *engine, const char *method, const sb_scene &s)
{
    std::vector<double> c, r;
    for (size_t i = 0; i < s.particle_count; ++i) {
        c.insert(c.end(), s.particles[i].x, s.particles[i].x + s.dim);
        r.push_back(s.particles[i].radius);
    }
    sb_pair_output out = sb_host_pair_output();
    char err[512];
    const sb_status st = sbtest::engine(engine).pairs(method, s.particle_count, s.dim, c.data(), r.data(), &out, err,
                                                      sizeof err);
    EXPECT_EQ(st, SB_OK) << engine << "/" << method << ": " << err;
    Pairs v = sorted_pairs(out);
    std::free(out.pairs);
    return v;
}

// Triangle pairs of uv_sphere and a torus moved by `translate`.
Pairs mesh_pairs(const char *engine, const char *translate_spec)
{
    sb_mesh a, b;
    char err[512];
    if (sb_mesh_from_spec("uv_sphere:radius=1", &a, err, sizeof err) != 0 ||
        sb_mesh_from_spec("torus:major=1,minor=0.3", &b, err, sizeof err) != 0)
        throw std::runtime_error(err);
    double t[3];
    std::sscanf(translate_spec, "%lf,%lf,%lf", &t[0], &t[1], &t[2]);
    sb_mesh_transform(&b, 0.25, t);
    const sb_mesh_view va = {a.vertex_count, a.triangle_count, a.vertices, a.triangles};
    const sb_mesh_view vb = {b.vertex_count, b.triangle_count, b.vertices, b.triangles};
    const sb_engine &e = sbtest::engine(engine);
    sb_pair_output out = sb_host_pair_output();
    const sb_status st = e.mesh_pairs(e.mesh_methods[0].name, &va, &vb, &out, err, sizeof err);
    EXPECT_EQ(st, SB_OK) << engine << ": " << err;
    Pairs v;
    for (size_t k = 0; k < out.count; ++k)
        v.emplace_back(out.pairs[2 * k], out.pairs[2 * k + 1]);
    std::sort(v.begin(), v.end());
    std::free(out.pairs);
    sb_mesh_free(&a), sb_mesh_free(&b);
    return v;
}

}  // namespace

TEST(Fcl, IsACollisionOnlyEngine)
{
    const sb_engine &e = sbtest::engine("fcl");
    EXPECT_STREQ(e.version, "0.7.0");  // FCL_VERSION of Debian 12's libfcl
    EXPECT_EQ(e.precision, SB_PRECISION_DOUBLE);
    EXPECT_EQ(e.method_count, 0u);
    EXPECT_EQ(e.pair_method_count, 6u);  // DynamicAABBTreeCollisionManager_Array is left out (adapter)
    // A stepping request is answered with the reason, as a skip.
    sbtest::Scene scene("free_fall");
    sbtest::Run run(scene.s, "forces", 1e-3, 0.01, 2, "fcl");
    EXPECT_EQ(run.r.status, SB_RUN_SKIPPED);
    EXPECT_NE(std::string(run.r.detail).find("fcl"), std::string::npos) << run.r.detail;
}

TEST(Fcl, EveryManagerFindsTheBruteForcePairsOfThe1e4Cloud)
{
    sbtest::Scene cloud3("sphere_cloud_1e4");
    sbtest::Parsed cloud2(R"({"dim": 2, "duration": 1, "generator": "sphere_cloud", "params": {"n": 10000, "seed": 5}})");
    ASSERT_EQ(cloud2.error, "");
    for (const sb_scene *s : {&cloud3.s, &cloud2.s}) {
        const Pairs reference = sphere_pairs("core", "brute", *s);
        EXPECT_GT(reference.size(), 10000u * 3 / 2);  // about 4 partners a sphere, fewer at the faces
        const sb_engine &e = sbtest::engine("fcl");
        for (uint32_t m = 0; m < e.pair_method_count; ++m)
            EXPECT_EQ(sphere_pairs("fcl", e.pair_methods[m].name, *s), reference)
                << e.pair_methods[m].name << " in " << s->dim << "-D";
    }
}

TEST(Fcl, MeshQueryFindsTheCoresExactTrianglePairs)
{
    // FCL's own triangle test on OBBRSS candidates agrees with the core's
    // exact predicates on these placements (crossing, grazing, deep, apart).
    for (const char *translate : {"1.5,0,0", "2.05,0.2,0", "0.9,0.3,0.1", "3,0,0"}) {
        const Pairs core = mesh_pairs("core", translate);
        EXPECT_EQ(mesh_pairs("fcl", translate), core) << translate;
        EXPECT_EQ(core.empty(), std::string(translate) == "3,0,0") << translate;
    }
}

TEST(Fcl, SuitesRecordItsSteppingCasesAsSkippedWithTheReason)
{
    // ["*"] names every method; FCL has no stepping methods, so a stepping
    // group gives one case per scene and dt whose record says why.
    const std::string text = R"({"groups": [
        {"kind": "accuracy", "scenes": ["free_fall"], "engines": {"fcl": ["*"]}, "dt": [0.01, 0.001]}]})";
    sb_suite suite;
    char err[512];
    ASSERT_EQ(sb_suite_parse(text.data(), text.size(), "fcl.json", &sbtest::host(),
                             STEPBENCH_SOURCE_DIR "/benchmarks/scenes", &suite, err, sizeof err),
              0)
        << err;
    ASSERT_EQ(suite.count, 2u);
    EXPECT_STREQ(suite.cases[0].id, "accuracy|free_fall|fcl|none|dt=0.01");
    char *line = nullptr;
    size_t length = 0;
    FILE *out = open_memstream(&line, &length);
    sb_run_case(&suite.cases[0], &sbtest::host(), out);
    std::fclose(out);
    EXPECT_NE(std::string(line).find(R"("status":"skipped","status_detail":"engine fcl has no stepping methods: )"
                                     R"(it answers collision queries only")"),
              std::string::npos)
        << line;
    std::free(line);
    sb_suite_free(&suite);
}
