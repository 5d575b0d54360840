// Triangle meshes: the exact triangle-triangle test on known cases, mesh
// queries through the sphere tree against brute force, generators and OBJ.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

extern "C" {
#include "mesh_io.h"
#include "stepbench/mesh.h"
}

namespace {

std::vector<std::pair<uint32_t, uint32_t>> sorted(sb_pair_list &l)
{
    sb_pair_list_sort(&l);
    std::vector<std::pair<uint32_t, uint32_t>> v;
    for (size_t k = 0; k < l.count; ++k)
        v.emplace_back(l.pairs[2 * k], l.pairs[2 * k + 1]);
    return v;
}

bool intersect(std::vector<double> a, std::vector<double> b)
{
    return sb_triangles_intersect(&a[0], &a[3], &a[6], &b[0], &b[3], &b[6]) != 0;
}

}  // namespace

TEST(Triangles, KnownCases)
{
    const std::vector<double> base = {0, 0, 0, 1, 0, 0, 0, 1, 0};  // in z = 0
    EXPECT_TRUE(intersect(base, {0.2, 0.2, -1, 0.2, 0.2, 1, 0.3, 0.3, 1}));   // pierces it
    EXPECT_FALSE(intersect(base, {0.2, 0.2, 0.1, 0.2, 0.2, 1, 0.3, 0.3, 1})); // above it
    EXPECT_FALSE(intersect(base, {2, 2, -1, 2, 2, 1, 3, 3, 1}));              // beside its plane crossing
    EXPECT_TRUE(intersect(base, {0.5, 0.5, 0, 2, 2, 1, 2, 2, -1}));           // touches at the hypotenuse
    EXPECT_TRUE(intersect(base, {1, 0, 0, 2, 0, 0, 1, 1, 0}));                // coplanar, sharing a vertex
    EXPECT_TRUE(intersect(base, {0.1, 0.1, 0, 0.2, 0.1, 0, 0.1, 0.2, 0}));    // coplanar, inside
    EXPECT_FALSE(intersect(base, {1.1, 1.1, 0, 2, 1.1, 0, 1.1, 2, 0}));       // coplanar, apart
    EXPECT_TRUE(intersect(base, {0.5, -0.5, 0, 0.5, 0.5, 0, 1.5, 0, 0}));     // coplanar, edges crossing
    EXPECT_TRUE(intersect(base, {0, 0, 0, 1, 0, 0, 0, 0, 1}));                // sharing an edge
}

TEST(Meshes, GeneratorsAreClosedAndOnTheirSurfaces)
{
    sb_mesh s, t;
    ASSERT_EQ(sb_mesh_uv_sphere(&s, 2.0, 16, 8), 0);
    EXPECT_EQ(s.vertex_count, 16u * 7 + 2);
    EXPECT_EQ(s.triangle_count, 2u * 16 * 7);  // a closed sphere: 2V - 4 faces
    EXPECT_EQ(s.triangle_count, 2 * s.vertex_count - 4);
    for (size_t i = 0; i < s.vertex_count; ++i)
        EXPECT_NEAR(std::sqrt(s.vertices[3 * i] * s.vertices[3 * i] + s.vertices[3 * i + 1] * s.vertices[3 * i + 1] +
                              s.vertices[3 * i + 2] * s.vertices[3 * i + 2]),
                    2.0, 1e-12);
    ASSERT_EQ(sb_mesh_torus(&t, 1.0, 0.25, 12, 8), 0);
    EXPECT_EQ(t.triangle_count, 2u * t.vertex_count);  // a closed torus: F = 2V
    sb_mesh b1, b2;
    ASSERT_EQ(sb_mesh_blob(&b1, 1.0, 0.2, 7, 16, 8), 0);
    ASSERT_EQ(sb_mesh_blob(&b2, 1.0, 0.2, 7, 16, 8), 0);
    for (size_t i = 0; i < 3 * b1.vertex_count; ++i)
        EXPECT_EQ(b1.vertices[i], b2.vertices[i]);  // deterministic for a seed
    sb_mesh_free(&s), sb_mesh_free(&t), sb_mesh_free(&b1), sb_mesh_free(&b2);
}

TEST(Meshes, TreeQueriesEqualBruteForceAtEverySeparation)
{
    struct Case { const char *a, *b; double x, angle; bool expect_hit; };
    const Case cases[] = {
        {"uv_sphere:radius=1,slices=24,stacks=12", "uv_sphere:radius=1,slices=20,stacks=10", 1.5, 0.0, true},
        // the meshes lie inside their spheres: 2.1 apart they cannot meet
        {"uv_sphere:radius=1,slices=24,stacks=12", "uv_sphere:radius=1,slices=20,stacks=10", 2.1, 0.0, false},
        {"uv_sphere:radius=1", "torus:major=1,minor=0.3", 2.05, 0.3, true},
        {"uv_sphere:radius=1", "torus:major=1,minor=0.3", 3.0, 0.0, false},
        {"blob:radius=1,noise=0.3,seed=4", "blob:radius=0.8,noise=0.2,seed=9", 1.6, 1.0, true},
        {"torus:major=1,minor=0.25", "torus:major=1,minor=0.25", 1.0, 1.5707963267948966, true},
    };
    for (const Case &c : cases) {
        sb_mesh a, b;
        char err[256];
        ASSERT_EQ(sb_mesh_from_spec(c.a, &a, err, sizeof err), 0) << err;
        ASSERT_EQ(sb_mesh_from_spec(c.b, &b, err, sizeof err), 0) << err;
        const double move[3] = {c.x, 0.0, 0.0};
        sb_mesh_transform(&b, c.angle, move);
        sb_mesh_tree ta, tb;
        ASSERT_EQ(sb_mesh_tree_build(&ta, &a), 0);
        ASSERT_EQ(sb_mesh_tree_build(&tb, &b), 0);
        sb_pair_list tree{}, brute{};
        double candidates = 0;
        ASSERT_EQ(sb_mesh_intersections(&ta, &tb, &tree, &candidates), 0);
        ASSERT_EQ(sb_mesh_intersections_brute(&a, &b, &brute), 0);
        const auto t = sorted(tree), r = sorted(brute);
        EXPECT_EQ(t, r) << c.a << " vs " << c.b << " at " << c.x;
        EXPECT_EQ(!r.empty(), c.expect_hit) << c.a << " vs " << c.b << " at " << c.x;
        EXPECT_LT(candidates, 0.05 * (double)a.triangle_count * (double)b.triangle_count);  // the tree prunes
        sb_pair_list_free(&tree), sb_pair_list_free(&brute);
        sb_mesh_tree_free(&ta), sb_mesh_tree_free(&tb);
        sb_mesh_free(&a), sb_mesh_free(&b);
    }
}

TEST(Meshes, ObjFilesLoadAndBadOnesAreRefused)
{
    const std::string dir = ::testing::TempDir();
    const std::string good = dir + "/tetra.obj", bad = dir + "/bad.obj";
    std::FILE *f = std::fopen(good.c_str(), "w");
    std::fputs("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n", f);
    std::fclose(f);
    f = std::fopen(bad.c_str(), "w");
    std::fputs("v 0 0 0\nv 1 0 0\nf 1 2 7\n", f);
    std::fclose(f);
    sb_mesh m;
    char err[512];
    ASSERT_EQ(sb_mesh_from_spec(good.c_str(), &m, err, sizeof err), 0) << err;
    EXPECT_EQ(m.vertex_count, 4u);
    EXPECT_EQ(m.triangle_count, 4u);
    EXPECT_EQ(m.triangles[3], 0u);  // "f 1 2 4": 1-based in the file
    EXPECT_EQ(m.triangles[5], 3u);
    sb_mesh_free(&m);
    EXPECT_NE(sb_mesh_from_spec(bad.c_str(), &m, err, sizeof err), 0);
    EXPECT_EQ(std::string(err).rfind(bad + ": ", 0), 0u) << err;
    EXPECT_NE(sb_mesh_from_spec("cube:side=1", &m, err, sizeof err), 0);
    EXPECT_STREQ(err, "mesh \"cube:side=1\": expected FILE.obj, uv_sphere:..., torus:... or blob:...");
    EXPECT_NE(sb_mesh_from_spec("torus:major=1,width=2", &m, err, sizeof err), 0);
    EXPECT_STREQ(err, "mesh \"torus:major=1,width=2\": unknown parameter \"width=2\" (expected m, major, minor, n)");
}
