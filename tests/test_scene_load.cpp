// Scene loading: defaults and what the shipped scenes contain. The error
// messages for bad input are checked through the CLI (test_cli.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "support.h"

extern "C" {
#include "stepbench/quaternion.h"
}

TEST(SceneLoad, Defaults)
{
    sbtest::Parsed p(R"({"duration": 2, "particles": [{"x": [1, 2, 3]}, {"x": [1, 2, 7]}],
                 "springs": [{"a": 0, "b": 1, "k": 5}]})", "t.json");
    ASSERT_EQ(p.error, "");
    EXPECT_STREQ(p.s.name, "t");  // from the file name
    EXPECT_EQ(p.s.dim, 3);
    EXPECT_EQ(p.s.gravity[1], -9.81);
    EXPECT_EQ(p.s.samples, 100);
    EXPECT_EQ(p.s.particles[0].mass, 1.0);
    EXPECT_EQ(p.s.particles[0].radius, 0.0);
    EXPECT_EQ(p.s.springs[0].rest, 4.0);  // the initial distance
    EXPECT_EQ(p.s.springs[0].damping, 0.0);
    EXPECT_EQ(p.s.reference, SB_REFERENCE_AUTO);
}

TEST(SceneLoad, TwoDimensionalScenesTakeTwoOrThreeComponents)
{
    sbtest::Parsed p(R"({"dim": 2, "duration": 1, "gravity": [0, -1],
                 "particles": [{"x": [1, 2]}, {"x": [3, 4, 0], "v": [1, 1]}]})");
    ASSERT_EQ(p.error, "");
    EXPECT_EQ(p.s.gravity[1], -1.0);
    EXPECT_EQ(p.s.gravity[2], 0.0);
    EXPECT_EQ(p.s.particles[1].x[0], 3.0);
}

TEST(SceneLoad, ShippedScenesLoadAndHaveTheirReferences)
{
    struct Expect { const char *name; sb_reference_form form; };
    for (const Expect &e : {Expect{"free_fall", SB_FORM_BALLISTIC}, Expect{"projectile", SB_FORM_BALLISTIC},
                            Expect{"drag_decay", SB_FORM_BALLISTIC},
                            Expect{"spring_oscillator", SB_FORM_OSCILLATOR_LINE},
                            Expect{"damped_oscillator", SB_FORM_OSCILLATOR_LINE},
                            Expect{"stiff_chain", SB_FORM_NONE}, Expect{"cloth", SB_FORM_NONE}}) {
        sbtest::Scene scene(e.name);
        sb_reference ref;
        EXPECT_EQ(sb_reference_detect(&scene.s, &ref, nullptr, 0), e.form) << e.name;
        EXPECT_STREQ(scene.s.name, e.name);
    }
    sbtest::Scene chain("stiff_chain");
    double soft = 0, stiff = 0;
    for (size_t k = 0; k < chain.s.spring_count; ++k) {
        if (chain.s.springs[k].k > 1e7)
            stiff = chain.s.springs[k].k;
        else
            soft = chain.s.springs[k].k;
    }
    EXPECT_EQ(stiff / soft, 1e4);  // one spring 10^4 times stiffer
}

TEST(SceneLoad, ReferenceNoneTurnsTheClosedFormOff)
{
    sbtest::Parsed p(R"({"duration": 1, "particles": [{"x": [0, 0, 0]}], "reference": {"kind": "none"}})");
    ASSERT_EQ(p.error, "");
    sb_reference ref;
    EXPECT_EQ(sb_reference_detect(&p.s, &ref, nullptr, 0), SB_FORM_NONE);
}

TEST(SceneLoad, RigidBodiesTakeTheirInertiaFromTheFileOrTheirShape)
{
    sbtest::Parsed p(R"({"duration": 1, "bodies": [
        {"mass": 2, "x": [0, 1, 0], "inertia": [1, 2, 3], "omega": [0.01, 2, 0], "omega_frame": "body",
         "q": [0.7071067811865476, 0, 0, 0.7071067811865476]},
        {"mass": 3, "x": [0, 0, 0], "shape": {"type": "box", "half_extents": [0.5, 1, 1.5]}},
        {"mass": 5, "x": [0, 0, 0], "shape": {"type": "sphere", "radius": 2}},
        {"mass": 1, "x": [0, 0, 0], "shape": {"type": "capsule", "radius": 1, "half_length": 1}}]})");
    ASSERT_EQ(p.error, "");
    ASSERT_EQ(p.s.body_count, 4u);
    EXPECT_EQ(p.s.particle_count, 0u);
    const sb_body *b = p.s.bodies;
    // a body-frame omega is turned into the world frame: 90 degrees about z takes x to y
    EXPECT_NEAR(b[0].omega[0], -2.0, 1e-15);
    EXPECT_NEAR(b[0].omega[1], 0.01, 1e-15);
    EXPECT_EQ(b[0].inertia_frame[0], 1.0);
    // box m (b^2 + c^2) / 3 with half extents: 3 (1 + 2.25) / 3 = 3.25, 3 (0.25 + 2.25) / 3 = 2.5, 3 (0.25 + 1) / 3 = 1.25
    EXPECT_DOUBLE_EQ(b[1].inertia[0], 3.25);
    EXPECT_DOUBLE_EQ(b[1].inertia[1], 2.5);
    EXPECT_DOUBLE_EQ(b[1].inertia[2], 1.25);
    EXPECT_DOUBLE_EQ(b[2].inertia[0], 0.4 * 5 * 4);  // 2/5 m r^2
    // capsule r = h = 1: volumes (over pi) cylinder 2, balls 4/3, so m_c = 0.6, m_s = 0.4;
    // about its axis 0.6/2 + 0.4 * 2/5 = 0.46; across 0.6 (1/4 + 1/3) + 0.4 (2/5 + 1 + 3/4) = 1.21
    EXPECT_NEAR(b[3].inertia[1], 0.46, 1e-15);
    EXPECT_NEAR(b[3].inertia[0], 1.21, 1e-15);
    EXPECT_EQ(sb_scene_needs(&p.s), SB_CAP_DIM3 | SB_CAP_RIGID_BODIES);
}

TEST(SceneLoad, AFullInertiaTensorBecomesPrincipalMomentsAndTheirFrame)
{
    // diag(1, 2, 3) turned by 30 degrees about x: [[1, 0, 0], [0, c^2 2 + s^2 3, c s (2 - 3)], ...]
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    const double yy = 2 * c * c + 3 * s * s, zz = 2 * s * s + 3 * c * c, yz = c * s * (2 - 3);
    char json[512];
    std::snprintf(json, sizeof json, R"({"duration": 1, "bodies": [{"mass": 1, "x": [0, 0, 0],
        "inertia": {"tensor": [[1, 0, 0], [0, %.17g, %.17g], [0, %.17g, %.17g]]}}]})", yy, yz, yz, zz);
    sbtest::Parsed p(json);
    ASSERT_EQ(p.error, "");
    const sb_body &b = p.s.bodies[0];
    // R diag(I) R^T rebuilds the tensor, R from the frame quaternion
    double R[3][3];
    for (int k = 0; k < 3; ++k) {
        double e[3] = {0, 0, 0}, col[3];
        e[k] = 1;
        sb_quat_rotate(b.inertia_frame, e, col);
        for (int r = 0; r < 3; ++r)
            R[r][k] = col[r];
    }
    const double A[3][3] = {{1, 0, 0}, {0, yy, yz}, {0, yz, zz}};
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) {
            double sum = 0;
            for (int m = 0; m < 3; ++m)
                sum += R[r][m] * b.inertia[m] * R[k][m];
            EXPECT_NEAR(sum, A[r][k], 1e-14) << r << k;  // Jacobi to round-off of entries ~3
        }
    double sorted[3] = {b.inertia[0], b.inertia[1], b.inertia[2]};
    std::sort(sorted, sorted + 3);
    EXPECT_NEAR(sorted[0], 1, 1e-14);
    EXPECT_NEAR(sorted[1], 2, 1e-14);
    EXPECT_NEAR(sorted[2], 3, 1e-14);
}

TEST(SceneLoad, JointsAndTwoDimensionalBodies)
{
    sbtest::Parsed p(R"({"duration": 1, "bodies": [
        {"mass": 1, "x": [0, -0.5, 0], "shape": {"type": "box", "half_extents": [0.05, 0.5, 0.05]}},
        {"mass": 1, "x": [0, -1.5, 0], "shape": {"type": "box", "half_extents": [0.05, 0.5, 0.05]}}],
        "joints": [{"type": "hinge", "a": 0, "anchor": [0, 0, 0], "axis": [0, 0, 2]},
                   {"type": "ball", "a": 1, "b": 0, "anchor": [0, -1, 0]}]})");
    ASSERT_EQ(p.error, "");
    ASSERT_EQ(p.s.joint_count, 2u);
    EXPECT_EQ(p.s.joints[0].b, SB_WORLD);  // no b: the world
    EXPECT_EQ(p.s.joints[0].axis[2], 1.0);  // normalised
    EXPECT_EQ(p.s.joints[1].b, 0u);
    EXPECT_EQ(sb_scene_needs(&p.s), SB_CAP_DIM3 | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS);

    sbtest::Parsed flat(R"({"duration": 1, "dim": 2, "bodies": [
        {"mass": 2, "x": [0, -0.5], "angle": 3.141592653589793, "omega": 1.5, "inertia": 0.2,
         "shape": {"type": "box", "half_extents": [0.05, 0.5]}}],
        "joints": [{"type": "hinge", "a": 0, "anchor": [0, 0]}]})");
    ASSERT_EQ(flat.error, "");
    const sb_body &b = flat.s.bodies[0];
    EXPECT_NEAR(b.q[0], 0.0, 1e-16);  // half a turn about z
    EXPECT_NEAR(b.q[3], 1.0, 1e-16);
    EXPECT_EQ(b.omega[2], 1.5);
    EXPECT_EQ(b.inertia[2], 0.2);
    EXPECT_EQ(flat.s.joints[0].axis[2], 1.0);  // 2-D hinges turn about z
}
