// Chipmunk2D through its adapter: what it integrates with (the core's
// positions-first symplectic Euler, to round-off), its orders, contacts,
// reasoned skips, and a diverging run reported, not aborted.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support.h"

extern "C" {
#include "convergence.h"
}

TEST(Chipmunk, ReportsItsVersionAndDoublePrecision)
{
    const sb_engine &e = sbtest::engine("chipmunk");
    EXPECT_STREQ(e.version, "7.0.3");  // cpVersionString of Debian 12's libchipmunk
    EXPECT_EQ(e.precision, SB_PRECISION_DOUBLE);
}

TEST(Chipmunk, IntegratesWithPositionsFirstSymplecticEuler)
{
    // cpSpaceStep moves bodies before it updates their velocities; with the
    // forces evaluated in the velocity update that is the core's
    // symplectic_euler_x_first step for step. 1e-12 relative: the same
    // double arithmetic in another order (measured 0 to 7.5e-15).
    for (const char *name : {"projectile_2d", "spring_oscillator_2d", "damped_oscillator_2d", "chain_2d"}) {
        sbtest::Scene scene(name);
        sbtest::Run core(scene.s, "symplectic_euler_x_first", 1e-3);
        sbtest::Run velocity_first(scene.s, "symplectic_euler", 1e-3);
        sbtest::Run chipmunk(scene.s, "forces", 1e-3, 0, -1, "chipmunk");
        ASSERT_EQ(chipmunk.r.status, SB_RUN_OK) << name << ": " << chipmunk.r.detail;
        EXPECT_LE(sbtest::relative_difference(core.r, chipmunk.r, scene.s), 1e-12) << name;
        // ... and not the velocity-first scheme Bullet, ODE and Box2D use:
        // the two differ by O(h) (measured 9e-4 of the scene size).
        EXPECT_GT(sbtest::relative_difference(velocity_first.r, chipmunk.r, scene.s), 1e-5) << name;
    }
}

TEST(Chipmunk, DampedSpringIsTheSameStepWithDampingDecayedExactly)
{
    // Without damping a cpDampedSpring applies k (|d| - rest) as an impulse
    // at the moved positions: the same step (1e-12 as above; measured 1.7e-15).
    sbtest::Scene undamped("spring_oscillator_2d");
    sbtest::Run core(undamped.s, "symplectic_euler_x_first", 1e-3);
    sbtest::Run spring(undamped.s, "damped_spring", 1e-3, 0, -1, "chipmunk");
    ASSERT_EQ(spring.r.status, SB_RUN_OK) << spring.r.detail;
    EXPECT_LE(sbtest::relative_difference(core.r, spring.r, undamped.s), 1e-12);
    // With damping it decays the relative velocity by exp(-c h / m) instead
    // of 1 - c h / m: an O(h) difference (measured 1.2e-3 of the scene size
    // on damped_oscillator_2d at 1e-3), and still first order (below).
    sbtest::Scene damped("damped_oscillator_2d");
    sbtest::Run core_damped(damped.s, "symplectic_euler_x_first", 1e-3);
    sbtest::Run spring_damped(damped.s, "damped_spring", 1e-3, 0, -1, "chipmunk");
    const double d = sbtest::relative_difference(core_damped.r, spring_damped.r, damped.s);
    EXPECT_GT(d, 1e-5);
    EXPECT_LT(d, 1e-2);
}

TEST(Chipmunk, EveryMethodIsFirstOrder)
{
    sbtest::Scene scene("damped_oscillator_2d");
    for (const char *method : {"forces", "damped_spring"}) {
        sb_sweep sweep;
        char err[512];
        // dt = 10 s / (100 2^k), k < 13, as for the other engines
        ASSERT_EQ(sb_convergence_sweep(&sbtest::engine("chipmunk"), method, &scene.s, 100, 13, &sweep, err, sizeof err),
                  0)
            << err;
        ASSERT_TRUE(sweep.fit.ok) << method;
        EXPECT_NEAR(sweep.fit.order, 1.0, 0.15) << method;  // +-0.15 as for the core's steppers
    }
}

TEST(Chipmunk, BouncingBallApexHeights)
{
    // Restitution 0.8 from 1 m: apex n at 0.8^(2n) m. Chipmunk resolves the
    // bounce in the step the ball first overlaps the ground, up to v dt deep:
    // measured -0.18 %, -0.12 %, -0.17 % at dt = 1e-3 and -0.004 % at 1e-4;
    // bound 0.5 % scaled by dt, as for ODE and Bullet.
    sbtest::Scene scene("bouncing_ball_2d");
    for (double dt : {1e-3, 1e-4}) {
        sbtest::Run run(scene.s, "forces", dt, 0, 3001, "chipmunk");
        ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
        const std::vector<double> apex = sbtest::apex_heights(run.r, 0.1);
        ASSERT_GE(apex.size(), 3u);
        for (int n = 1; n <= 3; ++n) {
            const double expected = std::pow(0.8, 2 * n);
            EXPECT_NEAR(apex[(size_t)n - 1], expected, 5e-3 * (dt / 1e-3) * expected) << "apex " << n << " dt " << dt;
        }
    }
}

TEST(Chipmunk, SkipsWhatItCannotExpressWithTheReason)
{
    sbtest::Scene three_d("spring_oscillator");
    sbtest::Run run(three_d.s, "forces", 1e-3, 0.01, 2, "chipmunk");
    EXPECT_EQ(run.r.status, SB_RUN_SKIPPED);
    EXPECT_STREQ(run.r.detail, "engine chipmunk, method forces cannot express: dim3 (a 2-D engine)");
    sbtest::Parsed inside(R"({"dim": 2, "duration": 1, "particles": [{"x": [0, 0], "radius": 0.1}],
        "colliders": [{"type": "sphere", "center": [0, 0], "radius": 2, "inside": true}]})");
    ASSERT_EQ(inside.error, "");
    sbtest::Run in(inside.s, "forces", 1e-3, 0.01, 2, "chipmunk");
    EXPECT_EQ(in.r.status, SB_RUN_SKIPPED);
    EXPECT_STREQ(in.r.detail, "engine chipmunk cannot express colliders[0]: particles inside a sphere");
}

TEST(Chipmunk, ADivergingRunIsReportedNotAborted)
{
    // Debian's debug build aborts on a non-finite body; the adapter stops
    // the run first and the harness records it as diverged. dt = 0.5 s on
    // w = 10 rad/s is far past the limit 2/w = 0.2 s.
    sbtest::Scene scene("spring_oscillator_2d");
    sbtest::Run run(scene.s, "forces", 0.5, 2000.0, 0, "chipmunk");
    EXPECT_EQ(run.r.status, SB_RUN_DIVERGED) << run.r.detail;
}
