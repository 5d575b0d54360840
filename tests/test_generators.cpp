// Scene generators: counts, pinning, rest lengths, determinism and the
// sphere cloud's mean number of neighbours.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support.h"

namespace {


double distance(const sb_particle &a, const sb_particle &b)
{
    double s = 0;
    for (int d = 0; d < 3; ++d)
        s += (a.x[d] - b.x[d]) * (a.x[d] - b.x[d]);
    return std::sqrt(s);
}

}  // namespace

TEST(Generators, ChainWithOneStiffLink)
{
    sbtest::Parsed p(R"({"duration": 1, "generator": "chain",
                 "params": {"n": 6, "spacing": 0.5, "k": 10, "stiff_link": 2, "stiff_k": 1e6}})");
    ASSERT_EQ(p.error, "");
    ASSERT_EQ(p.s.particle_count, 6u);
    ASSERT_EQ(p.s.spring_count, 5u);
    EXPECT_TRUE(p.s.particles[0].fixed);
    for (size_t i = 1; i < 6; ++i)
        EXPECT_FALSE(p.s.particles[i].fixed);
    for (size_t k = 0; k < 5; ++k) {
        EXPECT_EQ(p.s.springs[k].a, k);
        EXPECT_EQ(p.s.springs[k].b, k + 1);
        EXPECT_EQ(p.s.springs[k].k, k == 2 ? 1e6 : 10.0);
        EXPECT_EQ(p.s.springs[k].rest, 0.5);
        EXPECT_DOUBLE_EQ(distance(p.s.particles[k], p.s.particles[k + 1]), 0.5);
    }
}

TEST(Generators, ClothHasStructuralAndShearSpringsAtRest)
{
    for (int dim : {2, 3}) {
        sbtest::Parsed p("{\"dim\": " + std::to_string(dim) +
                 ", \"duration\": 1, \"generator\": \"cloth\", \"params\": {\"n\": 7}}");
        ASSERT_EQ(p.error, "");
        const size_t n = 7;
        ASSERT_EQ(p.s.particle_count, n * n);
        // structural 2 n (n-1), shear 2 (n-1)^2
        EXPECT_EQ(p.s.spring_count, 2 * n * (n - 1) + 2 * (n - 1) * (n - 1));
        size_t pinned = 0;
        for (size_t i = 0; i < n * n; ++i)
            pinned += p.s.particles[i].fixed ? 1 : 0;
        EXPECT_EQ(pinned, 2u);
        EXPECT_TRUE(p.s.particles[0].fixed);
        EXPECT_TRUE(p.s.particles[n - 1].fixed);
        for (size_t k = 0; k < p.s.spring_count; ++k) {
            const sb_spring &sp = p.s.springs[k];
            // every spring starts at its rest length: the cloth starts unstressed
            EXPECT_DOUBLE_EQ(sp.rest, distance(p.s.particles[sp.a], p.s.particles[sp.b]));
            EXPECT_NEAR(sp.rest, 0.1 * (sp.rest > 0.11 ? std::sqrt(2.0) : 1.0), 1e-12);
        }
        for (size_t i = 0; i < n * n && dim == 2; ++i)
            EXPECT_EQ(p.s.particles[i].x[2], 0.0);
    }
}

TEST(Generators, SphereCloudIsDeterministicAndHasTheRequestedNeighbours)
{
    const std::string base = R"({"duration": 1, "generator": "sphere_cloud", "params": {"n": 4000, "neighbours": 4, "seed": )";
    sbtest::Parsed a(base + "11}}"), b(base + "11}}"), c(base + "12}}");
    ASSERT_EQ(a.error, "");
    ASSERT_EQ(c.error, "");
    bool all_equal = true, any_different = false;
    for (size_t i = 0; i < 4000; ++i) {
        for (int d = 0; d < 3; ++d) {
            all_equal &= a.s.particles[i].x[d] == b.s.particles[i].x[d];
            any_different |= a.s.particles[i].x[d] != c.s.particles[i].x[d];
        }
    }
    EXPECT_TRUE(all_equal) << "same seed, different cloud";
    EXPECT_TRUE(any_different) << "different seeds, same cloud";

    // The cube side: (n - 1) V(2r) / L^3 = neighbours.
    const double pi = 3.14159265358979323846;
    const double side = std::cbrt(3999.0 * 4.0 / 3.0 * pi / 4.0);
    size_t pairs = 0;
    for (size_t i = 0; i < 4000; ++i) {
        for (int d = 0; d < 3; ++d) {
            EXPECT_GE(a.s.particles[i].x[d], 0.0);
            EXPECT_LT(a.s.particles[i].x[d], side * (1 + 1e-12));
        }
        for (size_t j = i + 1; j < 4000; ++j)
            pairs += distance(a.s.particles[i], a.s.particles[j]) < 1.0 ? 1 : 0;
    }
    const double mean = 2.0 * (double)pairs / 4000.0;
    // Spheres near the cube's faces lose partners: about 3 (3/8)(2r/L) ~ 7 %
    // here; the Poisson spread of 8000 partner counts is ~1 %.
    EXPECT_GT(mean, 4.0 * 0.85);
    EXPECT_LT(mean, 4.0 * 1.02);
}

TEST(Generators, ClusteredCloudDiffersFromUniform)
{
    sbtest::Parsed u(R"({"duration": 1, "dim": 2, "generator": "sphere_cloud", "params": {"n": 2000, "seed": 3}})");
    sbtest::Parsed c(R"({"duration": 1, "dim": 2, "generator": "sphere_cloud", "params": {"n": 2000, "seed": 3, "distribution": "clustered", "clusters": 5}})");
    ASSERT_EQ(u.error, "");
    ASSERT_EQ(c.error, "");
    auto count_pairs = [](const sb_scene &s) {
        size_t pairs = 0;
        for (size_t i = 0; i < s.particle_count; ++i)
            for (size_t j = i + 1; j < s.particle_count; ++j)
                pairs += distance(s.particles[i], s.particles[j]) < 1.0 ? 1 : 0;
        return pairs;
    };
    // Five tight clusters put far more spheres in contact than a uniform cloud.
    EXPECT_GT(count_pairs(c.s), 5 * count_pairs(u.s));
    for (size_t i = 0; i < 2000; ++i)
        EXPECT_EQ(c.s.particles[i].x[2], 0.0);
}

TEST(Generators, APyramidStandsEachBoxOnTheRowBelowCentredOnTheAxis)
{
    for (int dim : {2, 3}) {
        sbtest::Parsed p("{\"dim\": " + std::to_string(dim) + R"(, "duration": 1, "generator": "pyramid",
            "params": {"base": 4, "side": 0.5, "gap": 0.1}})");
        ASSERT_EQ(p.error, "");
        ASSERT_EQ(p.s.body_count, 10u);  // 4 + 3 + 2 + 1
        const double m = 1.0, e = 0.25, I = m * (e * e + e * e) / 3.0;  // a cube's moment, 2-D the square's
        size_t i = 0;
        for (int row = 0; row < 4; ++row)
            for (int k = 0; k < 4 - row; ++k, ++i) {
                const sb_body &b = p.s.bodies[i];
                EXPECT_EQ(b.shape.type, SB_SHAPE_BOX);
                EXPECT_DOUBLE_EQ(b.x[0], (k - 0.5 * (3 - row)) * 0.6) << i;  // pitch side + gap
                EXPECT_DOUBLE_EQ(b.x[1], 0.25 + 0.5 * row) << i;             // on the row below
                EXPECT_EQ(b.x[2], 0.0);
                EXPECT_DOUBLE_EQ(b.inertia[2], I) << dim;
                EXPECT_EQ(b.q[0], 1.0);
            }
    }
    sbtest::Parsed big(R"({"duration": 1, "generator": "pyramid", "params": {"base": 1001}})");
    EXPECT_EQ(big.error, "test.json: params.base: expected an integer in [1, 1000], got 1001");
    sbtest::Parsed with_bodies(R"({"duration": 1, "generator": "pyramid", "bodies": []})");
    EXPECT_EQ(with_bodies.error, "test.json: bodies: not allowed with a generator (the generator makes them)");
}

TEST(Generators, ABoxRainIsSeededAndNoTwoBoxesTouch)
{
    const std::string base = R"({"duration": 1, "generator": "box_rain", "params": {"n": 300, "side": 0.2, "seed": )";
    sbtest::Parsed a(base + "5}}"), b(base + "5}}"), c(base + "6}}");
    ASSERT_EQ(a.error, "");
    ASSERT_EQ(a.s.body_count, 300u);
    int same = 1, differs = 0;
    double closest = 1e300, lowest = 1e300, widest = 0;
    for (size_t i = 0; i < 300; ++i) {
        for (int k = 0; k < 4; ++k) {
            same &= a.s.bodies[i].q[k] == b.s.bodies[i].q[k];
            differs |= a.s.bodies[i].q[k] != c.s.bodies[i].q[k];
        }
        const double *q = a.s.bodies[i].q;
        EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-15);
        lowest = std::fmin(lowest, a.s.bodies[i].x[1]);
        widest = std::fmax(widest, std::fmax(std::fabs(a.s.bodies[i].x[0]), std::fabs(a.s.bodies[i].x[2])));
        for (size_t j = 0; j < i; ++j) {
            double d2 = 0;
            for (int k = 0; k < 3; ++k)
                d2 += std::pow(a.s.bodies[i].x[k] - a.s.bodies[j].x[k], 2);
            closest = std::fmin(closest, std::sqrt(d2));
        }
    }
    EXPECT_TRUE(same);
    EXPECT_TRUE(differs);
    // 1.8 side apart: more than two half diagonals (sqrt(3) side), however turned
    EXPECT_NEAR(closest, 0.36, 1e-12);
    EXPECT_GT(closest, std::sqrt(3.0) * 0.2);
    EXPECT_EQ(lowest, 1.0);
    EXPECT_NEAR(widest, 2 * 0.36, 1e-12);  // width 2: five across, centred
    sbtest::Parsed narrow(R"({"duration": 1, "generator": "box_rain", "params": {"width": 0.3}})");
    EXPECT_EQ(narrow.error, "test.json: params: width: expected at least 1.8 side = 0.36 m, got 0.3 m");
}
