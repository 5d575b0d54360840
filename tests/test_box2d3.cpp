// Box2D v3 (a Rust plugin around Box2D 3.2's C source, adapters/box2d3)
// through the C ABI: with forces and one substep it is the core's
// symplectic Euler to float precision, its distance-joint spring — given to
// Box2D as hertz and damping ratio through the pair's effective mass —
// converges to the scene's spring, and what the rewrite changed against
// Box2D 2.4's joint, measured; a bouncing ball; reasoned skips.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine_checks.h"
#include "support.h"

extern "C" {
#include "convergence.h"
}

TEST(Box2d3, ReportsItsVersionAndFloatPrecision)
{
    const sb_engine &e = sbtest::engine("box2d3");
    EXPECT_STREQ(e.version, "3.2.0");  // b2GetVersion() of the Box2D boxdd-sys 0.6.0 builds
    EXPECT_EQ(e.precision, SB_PRECISION_FLOAT);
    EXPECT_EQ(e.capabilities & (SB_CAP_DIM2 | SB_CAP_DIM3), SB_CAP_DIM2);
}

TEST(Box2d3, WithForcesAndOneSubstepItIsSymplecticEulerInFloat)
{
    // Its float state rounds at 2^-24 a step: after n steps within n 2^-24
    // of the trajectory's size of the core's double run.
    sbtest::expect_forces_is_symplectic_euler("box2d3", {"projectile_2d", "spring_oscillator_2d", "damped_oscillator_2d"},
                                              sbtest::float_rounding);
}

TEST(Box2d3, TheDistanceJointSpringIsTheScenesSpring)
{
    // hertz = sqrt(k / m_eff) / 2 pi and dampingRatio = c / (2 sqrt(k m_eff)):
    // a wrong stiffness or damping would converge to another oscillation;
    // this one converges to the scene's closed form at first order, the
    // undamped (k) and the damped (c) oscillator alike.
    for (const char *name : {"spring_oscillator_2d", "damped_oscillator_2d"}) {
        sbtest::Scene scene(name);
        sb_sweep sweep;
        char err[512];
        ASSERT_EQ(sb_convergence_sweep(&sbtest::engine("box2d3"), "distance_joint", &scene.s, 50, 14, &sweep, err,
                                       sizeof err),
                  0)
            << err;
        ASSERT_TRUE(sweep.fit.ok) << name;
        EXPECT_NEAR(sweep.fit.order, 1.0, 0.15) << name;
        // to within 1 % of the scene at the end of its fitted range (measured
        // 0.23 %; a stiffness off by 1 % leaves a phase error of about 5 % of
        // it after the 16 periods of the 10 s)
        EXPECT_LT(sweep.max_pos[sweep.fit.first + sweep.fit.count - 1], 1e-2 * sweep.scene_size) << name;
    }
}

TEST(Box2d3, ItsSoftStepSpringLosesMoreThanBox2d24sAtOneSubstep)
{
    // The oscillator for 10 s at h = 1e-3 (exact x(10) = 1.0862318872):
    // Box2D 2.4's joint is backward Euler on the spring (-3.40e-2, as the
    // core's implicit Euler); v3's soft step loses more with one substep
    // (measured -5.47e-2) and less with four (-1.91e-2).
    sbtest::Scene scene("spring_oscillator_2d");
    const double exact = 1.0862318872;
    auto final_error = [&](const sbtest::Run &run) {
        return run.r.x[(run.r.sample_count - 1) * run.r.dof + 2] - exact;
    };
    const sb_option four = {"substeps", "4"};
    sbtest::Run v24(scene.s, "distance_joint", 1e-3, 0, 2, "box2d");
    sbtest::Run v3(scene.s, "distance_joint", 1e-3, 0, 2, "box2d3");
    sbtest::Run v3four(scene.s, "distance_joint", 1e-3, 0, 2, "box2d3", {four});
    EXPECT_NEAR(final_error(v24), -3.40e-2, 1e-3);
    EXPECT_LT(final_error(v3), final_error(v24) - 1e-2);
    EXPECT_GT(final_error(v3four), final_error(v24) + 1e-2);
    EXPECT_LT(final_error(v3four), 0.0);
}

TEST(Box2d3, BouncingBallApexHeights)
{
    // Restitution 0.8 from 1 m: apex n at 0.8^(2n) m. Box2D v3's soft
    // contacts lose a little at each bounce, in proportion to dt: measured
    // -0.9 %, -2.1 %, -3.0 % at dt = 1e-3 and -0.08 %, -0.17 %, -0.27 % at
    // 1e-4 (Rapier's to 1e-4; Box2D 2.4 gains: +0.26 %, +0.75 %, +1.4 %).
    sbtest::Scene scene("bouncing_ball_2d");
    for (double dt : {1e-3, 1e-4}) {
        sbtest::Run run(scene.s, "forces", dt, 0, 3001, "box2d3");
        ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
        const std::vector<double> apex = sbtest::apex_heights(run.r, 0.1);
        ASSERT_GE(apex.size(), 3u);
        for (int n = 1; n <= 3; ++n) {
            const double expected = std::pow(0.8, 2 * n);
            EXPECT_NEAR(apex[(size_t)n - 1], expected, 1.5e-2 * n * (dt / 1e-3) * expected) << "apex " << n << " dt " << dt;
            EXPECT_LT(apex[(size_t)n - 1], expected);  // never gains
        }
    }
}

TEST(Box2d3, SkipsWhatItCannotExpressWithTheReason)
{
    sbtest::Parsed point(R"({"name": "point", "dim": 2, "duration": 1, "particles": [{"x": [0, 1], "v": [0, 0],
        "mass": 1}], "colliders": [{"type": "plane", "normal": [0, 1], "offset": 0}]})");
    ASSERT_EQ(point.error, "");
    sbtest::Run contact(point.s, "forces", 1e-3, 0, -1, "box2d3");
    EXPECT_EQ(contact.r.status, SB_RUN_SKIPPED);
    EXPECT_NE(std::string(contact.r.detail).find("box2d3: particle 0 is a point (radius 0)"), std::string::npos)
        << contact.r.detail;
    sbtest::Scene three("projectile");
    sbtest::Run flat(three.s, "forces", 1e-3, 0, -1, "box2d3");
    EXPECT_EQ(flat.r.status, SB_RUN_SKIPPED);
    EXPECT_NE(std::string(flat.r.detail).find("cannot express: dim3"), std::string::npos) << flat.r.detail;
}

TEST(Box2d3, ADivergingRunEndsAsAFailedStepNotATrap)
{
    // Box2D's own checks trap (SIGILL) by default; the plugin ends the run
    // instead: a force that would push the float state past 1e30 before the
    // step, or Box2D's check failing inside it (its handler notes it). The
    // harness checks its bound only at the end here (it would otherwise
    // call the run unstable first), so the plugin's checks are what is tested.
    sbtest::Scene chain("chain_2d");
    sbtest::Run forces(chain.s, "forces", 2.0, 4000.0, 2, "box2d3", {}, 2000);
    EXPECT_EQ(forces.r.status, SB_RUN_FAILED);
    EXPECT_NE(std::string(forces.r.detail).find("velocity would leave float's range"), std::string::npos)
        << forces.r.detail;
    sbtest::Run joint(chain.s, "distance_joint", 2.0, 4000.0, 2, "box2d3", {}, 2000);
    EXPECT_EQ(joint.r.status, SB_RUN_FAILED);
    EXPECT_NE(std::string(joint.r.detail).find("box2d3: Box2D's check b2IsValidVec2( v ) failed in a step of 2 s"),
              std::string::npos)
        << joint.r.detail;
}
