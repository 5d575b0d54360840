// The sphere tree's queries against brute force on many random sets, and
// its structure.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

extern "C" {
#include "stepbench/sphere_tree.h"
}

namespace {

struct Set {
    int dim;
    std::vector<double> c, r;
    size_t n() const { return r.size(); }
};

// Random sets covering the awkward cases: clusters, zero radii, huge
// radii, coincident centres and exactly touching pairs.
Set make_set(unsigned seed, int dim, size_t n, int kind)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 10.0), unit(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 0.3);
    Set s{dim, std::vector<double>(n * (size_t)dim), std::vector<double>(n)};
    for (size_t i = 0; i < n; ++i) {
        for (int k = 0; k < dim; ++k)
            s.c[i * (size_t)dim + (size_t)k] = kind == 1 ? 3.0 * (i % 3) + g(rng) : u(rng);
        s.r[i] = kind == 2 ? (i % 5 == 0 ? 0.0 : 0.5 * unit(rng)) : 0.3 * unit(rng) + 0.05;
        if (kind == 3 && i % 50 == 0)
            s.r[i] = 4.0;  // a few huge spheres
    }
    if (kind == 4) {  // coincident centres and exactly touching pairs
        for (size_t i = 0; i + 1 < n; i += 4) {
            for (int k = 0; k < dim; ++k)
                s.c[(i + 1) * (size_t)dim + (size_t)k] = s.c[i * (size_t)dim + (size_t)k];
            // touching along x: distance exactly r_i + r_j in binary
            s.r[i] = 0.25;
            s.r[i + 1] = 0.5;
            if (i + 2 < n) {
                for (int k = 0; k < dim; ++k)
                    s.c[(i + 2) * (size_t)dim + (size_t)k] = s.c[i * (size_t)dim + (size_t)k];
                s.c[(i + 2) * (size_t)dim] += 1.0;  // 0.25 + 0.75 = 1.0: touching, not overlapping
                s.r[i + 2] = 0.75;
            }
        }
    }
    return s;
}

std::vector<std::pair<uint32_t, uint32_t>> as_vector(sb_pair_list &l)
{
    sb_pair_list_sort(&l);
    std::vector<std::pair<uint32_t, uint32_t>> v;
    for (size_t k = 0; k < l.count; ++k)
        v.emplace_back(l.pairs[2 * k], l.pairs[2 * k + 1]);
    return v;
}

}  // namespace

TEST(SphereTree, SelfPairsEqualBruteForceOnManyRandomSets)
{
    int checked = 0;
    for (int dim : {2, 3})
        for (int kind = 0; kind < 5; ++kind)
            for (size_t n : {0u, 1u, 2u, 7u, 64u, 500u, 2000u})
                for (unsigned seed = 1; seed <= 3; ++seed) {
                    const Set s = make_set(seed * 7919u + (unsigned)kind * 31u + (unsigned)n, dim, n, kind);
                    const sb_tree_strategy strategy = (sb_tree_strategy)(seed % 3);  // each strategy, in turn
                    sb_sphere_tree t;
                    ASSERT_EQ(sb_sphere_tree_build_with(&t, strategy, dim, n, s.c.data(), s.r.data()), 0);
                    sb_pair_list tree{}, brute{};
                    ASSERT_EQ(sb_sphere_tree_self_pairs(&t, &tree, nullptr), 0);
                    ASSERT_EQ(sb_brute_force_pairs(dim, n, s.c.data(), s.r.data(), &brute, nullptr), 0);
                    EXPECT_EQ(as_vector(tree), as_vector(brute))
                        << "dim " << dim << " kind " << kind << " n " << n << " strategy " << strategy;
                    // i < j and no duplicates
                    std::set<std::pair<uint32_t, uint32_t>> unique;
                    for (size_t k = 0; k < tree.count; ++k) {
                        EXPECT_LT(tree.pairs[2 * k], tree.pairs[2 * k + 1]);
                        unique.insert({tree.pairs[2 * k], tree.pairs[2 * k + 1]});
                    }
                    EXPECT_EQ(unique.size(), tree.count);
                    sb_pair_list_free(&tree);
                    sb_pair_list_free(&brute);
                    sb_sphere_tree_free(&t);
                    ++checked;
                }
    EXPECT_EQ(checked, 2 * 5 * 7 * 3);
}

TEST(SphereTree, TouchingIsNotOverlapping)
{
    // Three spheres on a line touching exactly (distances exactly the sums
    // of radii in binary) and one coincident pair.
    const double c[] = {0, 0, 0, 1.0, 0, 0, 2.5, 0, 0, 2.5, 0, 0};
    const double r[] = {0.5, 0.5, 1.0, 0.25};
    sb_sphere_tree t;
    ASSERT_EQ(sb_sphere_tree_build(&t, 3, 4, c, r), 0);
    sb_pair_list l{};
    ASSERT_EQ(sb_sphere_tree_self_pairs(&t, &l, nullptr), 0);
    const auto v = as_vector(l);
    // 0-1 touch (1.0 = 0.5 + 0.5), 1-2 touch (1.5 = 0.5 + 1.0): only 2-3
    ASSERT_EQ(v.size(), 1u);
    EXPECT_EQ(v[0], std::make_pair(2u, 3u));
    sb_pair_list_free(&l);
    sb_sphere_tree_free(&t);
}

TEST(SphereTree, CrossAndSphereQueriesEqualBruteForce)
{
    for (int dim : {2, 3}) {
        const Set a = make_set(11, dim, 700, 0), b = make_set(12, dim, 400, 1);
        sb_sphere_tree ta, tb;
        ASSERT_EQ(sb_sphere_tree_build(&ta, dim, a.n(), a.c.data(), a.r.data()), 0);
        ASSERT_EQ(sb_sphere_tree_build(&tb, dim, b.n(), b.c.data(), b.r.data()), 0);
        sb_pair_list cross{};
        ASSERT_EQ(sb_sphere_tree_cross_pairs(&ta, &tb, &cross, nullptr), 0);
        std::vector<std::pair<uint32_t, uint32_t>> expect;
        for (uint32_t i = 0; i < a.n(); ++i)
            for (uint32_t j = 0; j < b.n(); ++j) {
                double d2 = 0;
                for (int k = 0; k < dim; ++k)
                    d2 += (a.c[i * (size_t)dim + (size_t)k] - b.c[j * (size_t)dim + (size_t)k]) *
                          (a.c[i * (size_t)dim + (size_t)k] - b.c[j * (size_t)dim + (size_t)k]);
                if (d2 < (a.r[i] + b.r[j]) * (a.r[i] + b.r[j]))
                    expect.emplace_back(i, j);
            }
        EXPECT_EQ(as_vector(cross), expect) << "dim " << dim;
        // sphere and point queries
        for (double radius : {0.0, 0.7, 3.0}) {
            const double q[3] = {5.0, 5.0, dim == 3 ? 5.0 : 0.0};
            sb_pair_list hits{};
            ASSERT_EQ(sb_sphere_tree_query_sphere(&ta, q, radius, &hits, nullptr), 0);
            std::vector<std::pair<uint32_t, uint32_t>> want;
            for (uint32_t i = 0; i < a.n(); ++i) {
                double d2 = 0;
                for (int k = 0; k < dim; ++k)
                    d2 += (a.c[i * (size_t)dim + (size_t)k] - q[k]) * (a.c[i * (size_t)dim + (size_t)k] - q[k]);
                if (d2 < (a.r[i] + radius) * (a.r[i] + radius))
                    want.emplace_back(i, 0u);
            }
            EXPECT_EQ(as_vector(hits), want) << "radius " << radius;
            sb_pair_list_free(&hits);
        }
        sb_pair_list_free(&cross);
        sb_sphere_tree_free(&ta);
        sb_sphere_tree_free(&tb);
    }
}

TEST(SphereTree, RefitKeepsQueriesExactAndMeasuresDegradation)
{
    Set s = make_set(5, 3, 1000, 0);
    sb_sphere_tree t;
    ASSERT_EQ(sb_sphere_tree_build(&t, 3, s.n(), s.c.data(), s.r.data()), 0);
    EXPECT_NEAR(sb_sphere_tree_refit(&t), 1.0, 1e-9);  // nothing moved: the same spheres
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g(0.0, 2.0);
    for (double &x : s.c)
        x += g(rng);  // everything moves a lot
    const double ratio = sb_sphere_tree_refit(&t);
    EXPECT_GT(ratio, 1.0);  // the stale topology now needs larger spheres
    sb_pair_list tree{}, brute{};
    ASSERT_EQ(sb_sphere_tree_self_pairs(&t, &tree, nullptr), 0);
    ASSERT_EQ(sb_brute_force_pairs(3, s.n(), s.c.data(), s.r.data(), &brute, nullptr), 0);
    EXPECT_EQ(as_vector(tree), as_vector(brute));  // still exact, only slower
    sb_pair_list_free(&tree);
    sb_pair_list_free(&brute);
    sb_sphere_tree_free(&t);
}

TEST(SphereTree, StructureIsAFlatBinaryTreeWithSmallLeaves)
{
    const Set s = make_set(9, 3, 1000, 0);
    sb_sphere_tree t;
    ASSERT_EQ(sb_sphere_tree_build(&t, 3, s.n(), s.c.data(), s.r.data()), 0);
    size_t primitives = 0;
    for (size_t k = 0; k < t.node_count; ++k) {
        const sb_tree_node &n = t.nodes[k];
        if (n.count > 0) {
            EXPECT_LE(n.count, (uint32_t)SB_TREE_LEAF);
            primitives += n.count;
            for (uint32_t p = 0; p < n.count; ++p) {  // the leaf sphere contains its primitives
                const uint32_t i = t.order[n.first + p];
                double d2 = 0;
                for (int d = 0; d < 3; ++d)
                    d2 += (s.c[3 * i + d] - n.center[d]) * (s.c[3 * i + d] - n.center[d]);
                EXPECT_LE(std::sqrt(d2) + s.r[i], n.radius);
            }
        } else {
            EXPECT_GT(n.left, k);  // children after their parent
            EXPECT_GT(n.right, k);
        }
    }
    EXPECT_EQ(primitives, 1000u);
    EXPECT_LE(t.node_count, 2000u);
    sb_sphere_tree_free(&t);
}

TEST(SphereTree, EveryStrategyAnswersTheSamePairsAndRefits)
{
    const Set s = make_set(21, 3, 3000, 1);
    sb_pair_list brute{};
    ASSERT_EQ(sb_brute_force_pairs(3, s.n(), s.c.data(), s.r.data(), &brute, nullptr), 0);
    for (sb_tree_strategy strategy : {SB_TREE_TOP_DOWN, SB_TREE_BOTTOM_UP, SB_TREE_INCREMENTAL}) {
        sb_sphere_tree t;
        ASSERT_EQ(sb_sphere_tree_build_with(&t, strategy, 3, s.n(), s.c.data(), s.r.data()), 0);
        EXPECT_NEAR(sb_sphere_tree_refit(&t), 1.0, 1e-12) << strategy;  // built tight: a refit changes nothing
        sb_pair_list l{};
        ASSERT_EQ(sb_sphere_tree_self_pairs(&t, &l, nullptr), 0);
        EXPECT_EQ(as_vector(l), as_vector(brute)) << strategy;
        sb_pair_list_free(&l);
        sb_sphere_tree_free(&t);
    }
    sb_pair_list_free(&brute);
}
