// The harness on rigid bodies: sb_simulate follows a body's centre and axis
// tips, measures them against the closed forms (body_reference.h), bounds
// a runaway rotation by its energy, and a suite's ["*"] takes the methods
// that step what a scene holds.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "cli_support.h"
#include "support.h"

using namespace clitest;

TEST(RigidHarness, SimulateMeasuresTheTumblingBoxAgainstItsClosedForm)
{
    sbtest::Scene s("tumbling_box");
    {
        // RK4 at 1e-3: the probe's 1.15e-13 rad of world L; orientation
        // error against the closed form measured 1.07e-12 rad (the same as
        // its axis tips' error in m, the arm being 1 m); the flip, read every
        // 16 steps and interpolated, 1.5e-7 s from the closed form's 5.789013 s
        sbtest::Run rk4(s.s, "rk4", 1e-3, 0, 3);
        ASSERT_EQ(rk4.r.status, SB_RUN_OK) << rk4.r.detail;
        ASSERT_TRUE(rk4.r.has_reference);
        EXPECT_LT(rk4.r.max_angle, 1e-11);
        EXPECT_NEAR(rk4.r.max_pos, rk4.r.max_angle, 1e-12);
        EXPECT_LT(rk4.r.momentum_angle, 1e-12);
        EXPECT_LT(rk4.r.momentum_drift, 1e-13);
        EXPECT_NEAR(rk4.r.reference_flip, 5.789013, 1e-6);
        EXPECT_NEAR(rk4.r.first_flip, rk4.r.reference_flip, 1e-5);
    }
    {
        // symplectic Euler: the probe's row (E 1.002313284 at 10 s, the
        // largest drift over the samples; |L| 1.001156015); it flips 2.6 ms late
        sbtest::Run se(s.s, "symplectic_euler", 1e-3, 0, 201);
        ASSERT_EQ(se.r.status, SB_RUN_OK) << se.r.detail;
        EXPECT_NEAR(se.r.energy_drift, 0.002313284, 1e-9);
        EXPECT_NEAR(se.r.momentum_drift, 0.001156015, 1e-9);
        EXPECT_NEAR(se.r.first_flip - se.r.reference_flip, 0.0026, 2e-4);
        ASSERT_EQ(se.r.body_count, 1u);
        ASSERT_EQ(se.r.sample_count, 201u);
        // the samples hold the read-back: the first is the scene's start
        EXPECT_EQ(se.r.bodies[0].omega[1], s.s.bodies[0].omega[1]);
    }
}

TEST(RigidHarness, ForwardEulersRunawaySpinIsUnstableByItsEnergy)
{
    // q stays unit, so a rotation that runs away keeps its axis tips within
    // 2 m: forward Euler at dt = 1 s multiplies the energy by 21 in 10 steps
    // (4.00005 J to 85.5 J), beyond 10 x the scene's energy scale (E0 here)
    sbtest::Scene s("tumbling_box");
    sbtest::Run e(s.s, "euler", 1.0, 0, 3);
    EXPECT_EQ(e.r.status, SB_RUN_UNSTABLE);
    EXPECT_STREQ(e.r.detail, "the bodies' energy grew from 4.00005 J to 85.5 J, beyond 10 x the scene's energy scale "
                             "(4 J), at step 10 (t = 10 s)");
    // at 0.5 s it grows less than that: bounded, with its error measured
    sbtest::Run half(s.s, "euler", 0.5, 0, 3);
    EXPECT_EQ(half.r.status, SB_RUN_OK) << half.r.detail;
}

TEST(RigidHarness, TheImplicitGyroscopicStepIsARigidBodyMethodOfTheCore)
{
    // Bullet's default and MuJoCo implicit (issue 23's probe): E 0.997694718 at 10 s
    sbtest::Scene s("tumbling_box");
    sbtest::Run ig(s.s, "implicit_gyroscopic", 1e-3, 0, 3);
    ASSERT_EQ(ig.r.status, SB_RUN_OK) << ig.r.detail;
    EXPECT_NEAR(ig.r.energy_drift, 1.0 - 0.997694718, 1e-9);
    // a particle scene is not its business: skipped with the reason
    sbtest::Scene p("projectile");
    sbtest::Run skip(p.s, "implicit_gyroscopic", 1e-3);
    EXPECT_EQ(skip.r.status, SB_RUN_SKIPPED);
    EXPECT_STREQ(skip.r.detail, "method implicit_gyroscopic steps rigid bodies only: the scene has none");
}

TEST_F(Cli, EveryMethodOfASuiteTakesWhatStepsTheScene)
{
    // "*" on a body scene: the core's seven methods that step bodies (with
    // sequential_impulses, a shape-less body's symplectic Euler); on a
    // particle scene: its eleven particle steppers, not implicit_gyroscopic
    const std::string suite = write_scene("every.json", R"({"groups": [
        {"kind": "accuracy", "scenes": ["tumbling_box", "projectile"], "engines": {"core": ["*"]}, "dt": [0.05]}]})");
    const fs::path results = dir / "results.jsonl";
    const Result r = run({"run", suite, "--out", results.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    std::set<std::string> body_methods, particle_methods;
    const auto records = records_by_id(results);
    for (const auto &[id, record] : records) {
        const std::string scene = json_string_value(json_object_get(record, "scene"));
        const std::string method = json_string_value(json_object_get(record, "method"));
        (scene == "tumbling_box" ? body_methods : particle_methods).insert(method);
        if (scene == "tumbling_box") {
            EXPECT_STREQ(json_string_value(json_object_get(record, "status")), "ok") << id;
            json_t *rigid = json_object_get(record, "rigid");
            ASSERT_TRUE(json_is_object(rigid)) << id;
            EXPECT_TRUE(json_is_number(json_object_get(rigid, "orientation_error"))) << id;
            EXPECT_TRUE(json_is_number(json_object_get(rigid, "reference_flip"))) << id;
        }
    }
    EXPECT_EQ(body_methods, (std::set<std::string>{"euler", "midpoint", "rk4", "symplectic_euler", "implicit_midpoint",
                                                   "implicit_gyroscopic", "sequential_impulses"}));
    EXPECT_EQ(particle_methods.size(), 11u);
    EXPECT_EQ(particle_methods.count("implicit_gyroscopic"), 0u);
    for (const auto &[id, record] : records)
        json_decref(record);
}
