// Rapier (a Rust plugin, adapters/rapier) through the C ABI: with forces
// and one substep it is the core's symplectic Euler, its SpringJoint is
// backward Euler on the spring in each substep, forces held over substeps
// gain energy, its orders, a bouncing ball, and reasoned skips.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine_checks.h"
#include "support.h"

extern "C" {
#include "convergence.h"
}

TEST(Rapier, ReportsItsVersionAndDoublePrecisionInTwoAndThreeDimensions)
{
    const sb_engine &e = sbtest::engine("rapier");
    EXPECT_STREQ(e.version, "0.36.1");  // rapier3d_f64::VERSION, the version Cargo.lock pins
    EXPECT_EQ(e.precision, SB_PRECISION_DOUBLE);
    EXPECT_EQ(e.capabilities & (SB_CAP_DIM2 | SB_CAP_DIM3), SB_CAP_DIM2 | SB_CAP_DIM3);
}

TEST(Rapier, WithForcesAndOneSubstepItIsTheCoresSymplecticEuler)
{
    // One substep: v += h (g + F/m), then x += h v, with the adapter's
    // forces (the core's formula): the core's step in the same double
    // arithmetic. 1e-12 of the scene size (the oscillator ends on the same
    // 17 digits, x = 1.0865059848577194).
    sbtest::expect_forces_is_symplectic_euler("rapier", {"projectile", "spring_oscillator", "damped_oscillator_2d", "chain"},
                                              [](double) { return 1e-12; });
}

TEST(Rapier, ItsSpringJointIsBackwardEulerOnTheSpringPerSubstep)
{
    // Backward Euler on an undamped oscillator multiplies the energy by
    // 1 / (1 + h^2 w^2) a step: over n steps of h split into s substeps,
    // (1 + (h/s)^2 w^2)^(-s n). The oscillator (k = 100, m = 1, w = 10) for
    // 10 s at h = 1e-3: e^-1 with one substep, e^-1/4 with four; measured
    // 0.3678978 and 0.7788014, both within 1e-5 of the closed form.
    sbtest::expect_backward_euler_per_substep("rapier", "spring_joint", 1e-4);
}

TEST(Rapier, ForcesHeldOverSubstepsGainEnergy)
{
    // External forces are the adapter's, computed once a step: with four
    // substeps the force of the step's start acts through all of them and
    // the oscillator gains energy (measured x 1.459 in 10 s, +1.8e-2 m at
    // the end), where one substep, symplectic Euler, stays within h w = 1 %
    // (measured x 1.0044).
    sbtest::expect_forces_held_over_substeps_gain_energy("rapier");
}

TEST(Rapier, EveryMethodIsFirstOrder)
{
    for (const char *name : {"spring_oscillator", "damped_oscillator_2d", "drag_decay"})
        for (const char *method : {"forces", "spring_joint"}) {
            sbtest::Scene scene(name);
            sb_sweep sweep;
            char err[512];
            ASSERT_EQ(sb_convergence_sweep(&sbtest::engine("rapier"), method, &scene.s, 50, 14, &sweep, err, sizeof err),
                      0)
                << err;
            ASSERT_TRUE(sweep.fit.ok) << name << " " << method;
            EXPECT_NEAR(sweep.fit.order, 1.0, 0.15) << name << " " << method;
        }
}

TEST(Rapier, BouncingBallApexHeights)
{
    // Restitution 0.8 from 1 m: apex n at 0.8^(2n) m. Rapier's soft
    // contacts lose a little at each bounce, in proportion to dt: measured
    // -0.9 %, -2.1 %, -3.2 % at dt = 1e-3 and -0.08 %, -0.17 %, -0.27 % at
    // 1e-4, in 3-D and 2-D alike; bound 1.5 % per bounce scaled by dt.
    for (const char *name : {"bouncing_ball", "bouncing_ball_2d"}) {
        sbtest::Scene scene(name);
        for (double dt : {1e-3, 1e-4}) {
            sbtest::Run run(scene.s, "forces", dt, 0, 3001, "rapier");
            ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
            const std::vector<double> apex = sbtest::apex_heights(run.r, 0.1);
            ASSERT_GE(apex.size(), 3u) << name;
            for (int n = 1; n <= 3; ++n) {
                const double expected = std::pow(0.8, 2 * n);
                EXPECT_NEAR(apex[(size_t)n - 1], expected, 1.5e-2 * n * (dt / 1e-3) * expected)
                    << name << " apex " << n << " dt " << dt;
                EXPECT_LT(apex[(size_t)n - 1], expected) << name;  // never gains
            }
        }
    }
}

TEST(Rapier, SkipsWhatItCannotExpressWithTheReasonAndRefusesBadOptions)
{
    // A contact scene of point particles: Rapier's contacts need a ball.
    sbtest::Parsed point(R"({"name": "point", "dim": 3, "duration": 1, "particles": [{"x": [0, 1, 0], "v": [0, 0, 0],
        "mass": 1}], "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}]})");
    ASSERT_EQ(point.error, "");
    sbtest::Run run(point.s, "forces", 1e-3, 0, -1, "rapier");
    EXPECT_EQ(run.r.status, SB_RUN_SKIPPED);
    EXPECT_NE(std::string(run.r.detail).find("rapier: particle 0 is a point (radius 0)"), std::string::npos)
        << run.r.detail;
    sbtest::Scene scene("projectile");
    const sb_option zero = {"substeps", "0"};
    sbtest::Run bad(scene.s, "forces", 1e-3, 0, -1, "rapier", {zero});
    EXPECT_EQ(bad.r.status, SB_RUN_FAILED);
    EXPECT_NE(std::string(bad.r.detail).find("option substeps: expected an integer in [1, 1000], got \"0\""),
              std::string::npos)
        << bad.r.detail;
}
