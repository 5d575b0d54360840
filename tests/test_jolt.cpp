// Jolt (a Rust plugin and a C++ shim around Jolt 5.0, adapters/jolt)
// through the C ABI: with forces and one collision step it is the core's
// symplectic Euler to float precision, its DistanceConstraint spring is
// backward Euler on the spring per collision step, forces held over
// collision steps gain energy, a bouncing ball, reasoned skips.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine_checks.h"
#include "support.h"

TEST(Jolt, ReportsItsVersionAndFloatPrecisionInTwoAndThreeDimensions)
{
    const sb_engine &e = sbtest::engine("jolt");
    EXPECT_STREQ(e.version, "5.0.0");  // joltc-sys 0.3.1+Jolt-5.0.0; the shim verifies JPH_VERSION_ID against the library
    EXPECT_EQ(e.precision, SB_PRECISION_FLOAT);  // velocities, masses and the step; positions are double
    EXPECT_EQ(e.capabilities & (SB_CAP_DIM2 | SB_CAP_DIM3), SB_CAP_DIM2 | SB_CAP_DIM3);
}

TEST(Jolt, WithForcesAndOneCollisionStepItIsSymplecticEulerInFloat)
{
    // v += h (g + F/m) in float, x += h v in double: within n 2^-24 of the
    // core's run after n steps (measured on the oscillator: +2.744e-4 at
    // x(10), the core's +2.740e-4).
    sbtest::expect_forces_is_symplectic_euler("jolt", {"projectile", "projectile_2d", "spring_oscillator", "damped_oscillator_2d", "chain"},
                                              sbtest::float_rounding);
}

TEST(Jolt, ItsDistanceConstraintSpringIsBackwardEulerPerCollisionStep)
{
    // (1 + (h/s)^2 w^2)^(-s n) of the energy over n steps of s collision
    // steps: the oscillator (w = 10) for 10 s at h = 1e-3, e^-1 with one
    // (measured 0.36789, -3.40e-2 m at x(10)), e^-1/4 with four (0.77880,
    // -1.01e-2 m).
    sbtest::expect_backward_euler_per_substep("jolt", "distance_constraint", 1e-3);
}

TEST(Jolt, ForcesHeldOverCollisionStepsGainEnergy)
{
    // The force given before Update acts in every collision step: with four
    // the oscillator gains (measured +1.79e-2 m at x(10), as Rapier with
    // four substeps), where one stays within h w = 1 %.
    sbtest::expect_forces_held_over_substeps_gain_energy("jolt");
}

TEST(Jolt, BouncingBallApexHeights)
{
    // Restitution 0.8 from 1 m: apex n at 0.8^(2n) m; the restitution
    // threshold set to 0 (Jolt's default bounces only above 1 m/s).
    // Measured +0.5, +1.2, +2.0 % at dt 1e-3, +0.06, +0.15, +0.27 % at 1e-4,
    // 2-D and 3-D alike: the error scales with dt.
    for (const char *name : {"bouncing_ball", "bouncing_ball_2d"}) {
        sbtest::Scene scene(name);
        for (double dt : {1e-3, 1e-4}) {
            sbtest::Run run(scene.s, "forces", dt, 0, 3001, "jolt");
            ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
            const std::vector<double> apex = sbtest::apex_heights(run.r, 0.1);
            ASSERT_GE(apex.size(), 3u) << name;
            for (int n = 1; n <= 3; ++n) {
                const double expected = std::pow(0.8, 2 * n);
                EXPECT_NEAR(apex[(size_t)n - 1], expected, 1e-2 * n * (dt / 1e-3) * expected)
                    << name << " apex " << n << " dt " << dt;
            }
        }
    }
}

TEST(Jolt, SkipsWhatItCannotExpressAndEndsADivergingRun)
{
    sbtest::Parsed point(R"({"name": "point", "dim": 3, "duration": 1, "particles": [{"x": [0, 1, 0], "v": [0, 0, 0],
        "mass": 1}], "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}]})");
    ASSERT_EQ(point.error, "");
    sbtest::Run run(point.s, "forces", 1e-3, 0, -1, "jolt");
    EXPECT_EQ(run.r.status, SB_RUN_SKIPPED);
    EXPECT_NE(std::string(run.r.detail).find("jolt: particle 0 is a point (radius 0)"), std::string::npos)
        << run.r.detail;
    // Far past its stable step the float velocity would overflow: the run
    // ends there with the reason, never inside Jolt.
    sbtest::Scene chain("chain");
    sbtest::Run diverging(chain.s, "forces", 2.0, 4000.0, 2, "jolt");
    EXPECT_EQ(diverging.r.status, SB_RUN_FAILED);
    EXPECT_NE(std::string(diverging.r.detail).find("velocity would leave float's range"), std::string::npos)
        << diverging.r.detail;
}
