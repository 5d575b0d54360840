// Cross-engine validation: the same scene in every engine, compared with
// the core's steppers and with the closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support.h"

extern "C" {
#include "convergence.h"
}

namespace {

bool have(const char *engine) { return sb_host_find(&sbtest::host(), engine) != nullptr; }

struct Mapping {
    const char *engine, *method;
    bool native;  // the engine's own spring mechanism rather than forces
};

const std::vector<Mapping> kMappings = {
    {"ode", "forces", false},      {"ode", "dball", true},          {"bullet", "forces", false},
    {"bullet", "spring6dof", true}, {"box2d", "forces", false},     {"box2d", "distance_joint", true},
};

bool is_float(const char *engine) { return std::string(engine) == "box2d"; }

}  // namespace

TEST(Engines, AllThreeAdaptersAreBuiltAndReportTheirPrecision)
{
    // Debian 12 has all three libraries, and setup.sh installs them.
    ASSERT_TRUE(have("ode") && have("bullet") && have("box2d"));
    EXPECT_EQ(sbtest::engine("ode").precision, SB_PRECISION_DOUBLE);
    EXPECT_EQ(sbtest::engine("bullet").precision, SB_PRECISION_DOUBLE);
    EXPECT_EQ(sbtest::engine("box2d").precision, SB_PRECISION_FLOAT);
    EXPECT_STREQ(sbtest::engine("ode").version, "0.16.2");
    EXPECT_STREQ(sbtest::engine("bullet").version, "3.24");
    // Debian's libbox2d 2.4.1 reports b2_version 2.4.0 (upstream did not bump it).
    EXPECT_STREQ(sbtest::engine("box2d").version, "2.4.0");
}

TEST(Engines, FreeFallAndProjectileEqualSymplecticEuler)
{
    // Bullet, ODE and Box2D all integrate v += h (g + F/m), x += h v.
    for (const char *name : {"free_fall", "projectile", "projectile_2d"}) {
        sbtest::Scene scene(name);
        sbtest::Run core(scene.s, "symplectic_euler", 1e-3);
        for (const Mapping &m : kMappings) {
            if (is_float(m.engine))
                continue;
            sbtest::Run run(scene.s, m.method, 1e-3, 0, -1, m.engine);
            ASSERT_EQ(run.r.status, SB_RUN_OK) << m.engine << "/" << m.method << ": " << run.r.detail;
            // 1e-9 relative: the same arithmetic in double; the differences
            // seen are 0 to 1e-16.
            EXPECT_LE(sbtest::relative_difference(core.r, run.r, scene.s), 1e-9) << name << " " << m.engine << "/" << m.method;
        }
    }
    // DESIGN.md §8: from y = 2 at dt = 1/240 every engine gives y = 1.688328 at 0.25 s.
    const char *fall2d = R"({"dim": 2, "duration": 1, "particles": [{"x": [0, 2]}]})";
    sbtest::Parsed flat(fall2d);
    ASSERT_EQ(flat.error, "");
    for (const Mapping &m : kMappings) {
        sbtest::Run run(flat.s, m.method, 1.0 / 240.0, 0.25, 2, m.engine);
        ASSERT_EQ(run.r.status, SB_RUN_OK) << m.engine;
        // 5e-7: the figure has 7 digits
        EXPECT_NEAR(run.r.x[run.r.dof + 1], 1.688328, 5e-7) << m.engine << "/" << m.method;
    }
}

TEST(Engines, Box2DFollowsSymplecticEulerToFloatPrecision)
{
    sbtest::Scene scene("projectile_2d");
    // 60 steps (dt = 1/240 for 0.25 s): the issue's 1e-5 holds.
    sbtest::Run core_short(scene.s, "symplectic_euler", 1.0 / 240.0, 0.25, 61);
    sbtest::Run box_short(scene.s, "forces", 1.0 / 240.0, 0.25, 61, "box2d");
    ASSERT_EQ(box_short.r.status, SB_RUN_OK);
    EXPECT_LE(sbtest::relative_difference(core_short.r, box_short.r, scene.s), 1e-5);
    // 2000 steps: Box2D keeps its state in float, and each step rounds the
    // position by up to half an ulp, 2^-24 relative; the drift stays within
    // steps x 2^-24 = 1.2e-4 of the trajectory's size (measured 1.9e-5) —
    // what Box2D does differently is only its precision.
    sbtest::Run core_long(scene.s, "symplectic_euler", 1e-3);
    sbtest::Run box_long(scene.s, "forces", 1e-3, 0, -1, "box2d");
    ASSERT_EQ(box_long.r.status, SB_RUN_OK);
    const double drift = sbtest::relative_difference(core_long.r, box_long.r, scene.s);
    EXPECT_LE(drift, 2000.0 * std::ldexp(1.0, -24));
    EXPECT_GT(drift, 1e-9);  // float shows: it is not double
}

TEST(Engines, OscillatorsWithEverySpringMapping)
{
    for (const char *base : {"spring_oscillator", "damped_oscillator"}) {
        for (const Mapping &m : kMappings) {
            const std::string name = std::string(base) + (is_float(m.engine) ? "_2d" : "");
            sbtest::Scene scene(name);
            sbtest::Run run(scene.s, m.method, 1e-3, 0, -1, m.engine);
            ASSERT_EQ(run.r.status, SB_RUN_OK) << m.engine << "/" << m.method << ": " << run.r.detail;
            ASSERT_TRUE(run.r.has_reference);
            EXPECT_TRUE(std::isfinite(run.r.max_pos));
            sb_sweep sweep;
            char err[512];
            // dt = 10 s / (100 2^k), k < 13: 0.1 s down to 2.4e-5 s
            ASSERT_EQ(sb_convergence_sweep(&sbtest::engine(m.engine), m.method, &scene.s, 100, 13, &sweep, err,
                                           sizeof err),
                      0)
                << err;
            ASSERT_TRUE(sweep.fit.ok) << name << " " << m.engine << "/" << m.method;
            // Every mapping is first order: forces are integrated by symplectic
            // Euler; ODE's ERP/CFM springs and Box2D's soft distance joints are
            // backward Euler on the spring; Bullet's Spring2 spring is explicit.
            // +-0.15 as for the core; +-0.25 in float, whose round-off bends the
            // finest dt values.
            EXPECT_NEAR(sweep.fit.order, 1.0, is_float(m.engine) ? 0.25 : 0.15)
                << name << " " << m.engine << "/" << m.method;
            std::printf("%-22s %-7s %-15s max error at dt 1e-3 %.3e, order %.3f\n", name.c_str(), m.engine,
                        m.method, run.r.max_pos, sweep.fit.order);
        }
    }
}

TEST(Engines, WhatEachNativeSpringReallyIs)
{
    // identify-style: which core stepper each mapping reproduces on the
    // damped oscillator at dt = 1e-3.
    for (const char *name : {"damped_oscillator", "damped_oscillator_2d"}) {
        sbtest::Scene scene(name);
        sbtest::Run se(scene.s, "symplectic_euler", 1e-3);
        sbtest::Run ie(scene.s, "implicit_euler", 1e-3);
        const bool flat = scene.s.dim == 2;
        // ODE's soft DBall joint with ERP = hk/(hk+c), CFM = 1/(hk+c) is
        // exactly backward Euler on the spring (1e-12: double round-off).
        sbtest::Run dball(scene.s, "dball", 1e-3, 0, -1, "ode");
        EXPECT_LE(sbtest::relative_difference(ie.r, dball.r, scene.s), 1e-12);
        // Bullet's btGeneric6DofSpring2Constraint spring is an explicit force.
        sbtest::Run six(scene.s, "spring6dof", 1e-3, 0, -1, "bullet");
        EXPECT_LE(sbtest::relative_difference(se.r, six.r, scene.s), 1e-12);
        if (flat) {
            // Box2D's soft distance joint is backward Euler too, to float
            // precision (1e-5: 10^4 float steps, measured 2.4e-6).
            sbtest::Run joint(scene.s, "distance_joint", 1e-3, 0, -1, "box2d");
            EXPECT_LE(sbtest::relative_difference(ie.r, joint.r, scene.s), 1e-5);
        }
    }
}

TEST(Engines, TwoDimensionalChainOnAllFourEngines)
{
    // 8 particles, k = 2000 N/m, swinging under gravity from a pinned end.
    sbtest::Scene scene("chain_2d");
    sbtest::Run core(scene.s, "symplectic_euler", 1e-3);
    sbtest::Run ode_joint(scene.s, "dball", 1e-3, 0, -1, "ode");
    for (const Mapping &m : kMappings) {
        sbtest::Run run(scene.s, m.method, 1e-3, 0, -1, m.engine);
        ASSERT_EQ(run.r.status, SB_RUN_OK) << m.engine << "/" << m.method << ": " << run.r.detail;
        const double d = sbtest::relative_difference(core.r, run.r, scene.s);
        if (!m.native) {
            // Forces: the same symplectic Euler; 1e-12 in double (measured
            // 1e-14), 1e-5 in float (measured 3.4e-6).
            EXPECT_LE(d, is_float(m.engine) ? 1e-5 : 1e-12) << m.engine;
        } else if (std::string(m.engine) == "box2d") {
            // Box2D's distance joint and ODE's DBall joint are both soft
            // constraints solved as backward Euler: they agree to float
            // precision, and both differ from symplectic Euler by ~2 %.
            EXPECT_LE(sbtest::relative_difference(ode_joint.r, run.r, scene.s), 1e-4);
            EXPECT_GT(d, 1e-3);
        } else if (std::string(m.engine) == "bullet") {
            // Bullet's 6-DOF spring acts on the three world axes with a fixed
            // rest offset: a swinging chain is not a chain of such springs.
            // The test documents it: the trajectory is O(1) different.
            EXPECT_GT(d, 0.5) << "spring6dof now reproduces a rotating spring; update the docs";
        }
    }
}


TEST(Engines, BouncingBallApexHeights)
{
    // A 0.1 m sphere dropped from 1 m (contact point) onto a plane with
    // restitution 0.8: apex n of the contact point is 0.8^(2n) x 1 m.
    const double h0 = 1.0, radius = 0.1, e = 0.8;
    struct Case { const char *engine, *scene; double tolerance; };
    // Relative tolerance at dt = 1e-3; every engine's error shrinks with dt
    // (the bound is scaled by dt / 1e-3):
    //  - ODE bounces in the step in which the sphere first penetrates, up to
    //    v dt (4.4 mm) deep, and its soft contact (ERP 0.2) pushes it out
    //    over later steps: measured 0.19 %, 0.12 %, 0.19 %; bound 0.5 %;
    //  - Bullet, with the adapter's contact settings (no threshold, split
    //    impulse for every penetration): measured 0.05 %, 0.09 %, 0.10 %;
    //    bound 0.5 %;
    //  - Box2D's position iterations push the ball out of the edge after
    //    the bounce, adding up to v dt of height, and it computes in float:
    //    measured +0.26 %, +0.75 %, +1.4 %; bound 2.5 %.
    for (const Case &c : {Case{"ode", "bouncing_ball", 5e-3}, Case{"bullet", "bouncing_ball", 5e-3},
                          Case{"box2d", "bouncing_ball_2d", 2.5e-2}}) {
        sbtest::Scene scene(c.scene);
        for (double dt : {1e-3, 1e-4}) {
            sbtest::Run run(scene.s, "forces", dt, 0, 3001, c.engine);
            ASSERT_EQ(run.r.status, SB_RUN_OK) << c.engine << ": " << run.r.detail;
            const std::vector<double> apex = sbtest::apex_heights(run.r, radius);
            ASSERT_GE(apex.size(), 3u) << c.engine;
            for (int n = 1; n <= 3; ++n) {
                const double expected = std::pow(e, 2 * n) * h0;
                EXPECT_NEAR(apex[(size_t)n - 1], expected, c.tolerance * (dt / 1e-3) * expected)
                    << c.engine << " apex " << n << " at dt " << dt;
            }
        }
    }
}

TEST(Engines, Box2DRecordsItsTranslationCap)
{
    // 3000 m/s at dt = 1e-3 is 3 m a step; Box2D moves a body at most
    // b2_maxTranslation = 2 m per step, and the run records each such step.
    sbtest::Parsed p(R"({"dim": 2, "duration": 1, "gravity": [0, 0], "samples": 2,
                         "particles": [{"x": [0, 0], "v": [3000, 0]}]})");
    ASSERT_EQ(p.error, "");
    sbtest::Run run(p.s, "forces", 1e-3, 0, -1, "box2d");
    ASSERT_EQ(run.r.status, SB_RUN_OK);
    EXPECT_EQ(run.counter("translation_capped_steps"), 1000.0);
    EXPECT_NEAR(run.r.x[run.r.dof], 2000.0, 1e-2);  // 1000 steps x 2 m (float)
    EXPECT_NEAR(run.r.max_pos, 1000.0, 1e-2);       // against the closed form's 3000 m
}

TEST(Engines, EveryShippedSceneRunsOrIsSkippedWithAReason)
{
    const char *scenes[] = {"free_fall", "projectile", "spring_oscillator", "damped_oscillator", "drag_decay",
                            "stiff_chain", "cloth", "projectile_2d", "spring_oscillator_2d", "damped_oscillator_2d",
                            "chain_2d", "bouncing_ball", "bouncing_ball_2d"};
    for (const char *name : scenes) {
        sbtest::Scene scene(name);
        for (const char *engine : {"core", "ode", "bullet", "box2d"}) {
            const sb_engine &e = sbtest::engine(engine);
            for (uint32_t m = 0; m < e.method_count; ++m) {
                // ten steps: enough to exercise every mapping, short enough for
                // ODE's dense dWorldStep on the 930 cloth joints
                sbtest::Run run(scene.s, e.methods[m].name, 1e-3, 0.01, 2, engine);
                const std::string what = std::string(name) + " " + engine + "/" + e.methods[m].name;
                if (run.r.status == SB_RUN_SKIPPED) {
                    EXPECT_NE(std::string(run.r.detail), "") << what;  // always with its reason
                    continue;
                }
                // dt = 1e-3 is 22 times stiff_chain's explicit limit (4.5e-5 s):
                // those runs leave 10 x its free-flight size within the ten
                // steps (it has no closed form) and must say where
                if (std::string(name) == "stiff_chain" && run.r.status == SB_RUN_UNSTABLE) {
                    EXPECT_NE(std::string(run.r.detail).find("from its start, beyond 10 x the scene's free-flight size"),
                              std::string::npos)
                        << what << ": " << run.r.detail;
                    continue;
                }
                EXPECT_EQ(run.r.status, SB_RUN_OK) << what << ": " << run.r.detail;
                EXPECT_EQ(run.r.steps_taken, 10) << what;
                EXPECT_EQ(run.r.sample_count, 2u) << what;
            }
        }
        // A 3-D scene is skipped by Box2D with the dimension as the reason.
        if (scene.s.dim == 3) {
            sbtest::Run box(scene.s, "forces", 1e-3, 0.01, 2, "box2d");
            EXPECT_EQ(box.r.status, SB_RUN_SKIPPED);
            EXPECT_NE(std::string(box.r.detail).find("cannot express: dim3"), std::string::npos) << box.r.detail;
        }
    }
}
