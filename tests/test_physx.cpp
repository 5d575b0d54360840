// PhysX (a Rust plugin around PhysX 5.1's C++ source, adapters/physx)
// through the C ABI: with forces it is the core's symplectic Euler to float
// precision in 2-D and 3-D, its distance joint under PGS is backward Euler
// on the spring, TGS's position iterations are substeps of the joint but
// not of the forces, the contact offset's effect on a bouncing ball, one
// SDK shared by every instance, reasoned skips and bad options.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine_checks.h"
#include "support.h"

namespace {

// The oscillator's moving particle at the end, minus the exact x(10).
double final_error(const sbtest::Run &run)
{
    return run.r.x[(run.r.sample_count - 1) * run.r.dof + run.r.dof / 2] - 1.0862318872;
}

}  // namespace

TEST(Physx, ReportsItsVersionAndFloatPrecisionInTwoAndThreeDimensions)
{
    const sb_engine &e = sbtest::engine("physx");
    EXPECT_STREQ(e.version, "5.1.3");  // checked by PxCreateFoundation against the library physx-sys 0.11.5 builds
    EXPECT_EQ(e.precision, SB_PRECISION_FLOAT);
    EXPECT_EQ(e.capabilities & (SB_CAP_DIM2 | SB_CAP_DIM3), SB_CAP_DIM2 | SB_CAP_DIM3);
}

TEST(Physx, WithForcesItIsSymplecticEulerInFloat)
{
    // v += h (g + F/m), x += h v in float: within n 2^-24 of the core's
    // double run after n steps (measured on the oscillator: +2.727e-4 at
    // x(10) against the core's +2.740e-4). 2-D scenes lock z.
    sbtest::expect_forces_is_symplectic_euler("physx", {"projectile", "projectile_2d", "spring_oscillator", "damped_oscillator_2d", "chain"},
                                              sbtest::float_rounding);
}

TEST(Physx, ItsDistanceJointUnderPgsIsBackwardEulerOnTheSpring)
{
    // Backward Euler multiplies the undamped oscillator's energy by
    // 1 / (1 + h^2 w^2) a step: over 1e4 steps of 1e-3 s with w = 10,
    // e^-1 (measured 0.36787, -3.40e-2 m at x(10)). Tolerance 0 matters:
    // PhysX's default 0.025 m is a band in which the spring does not act.
    // PGS's position iterations are iterations of the same step: one joint
    // converges in the first, so substeps=4 changes nothing.
    sbtest::Scene scene("spring_oscillator");
    const double h = 1e-3, expected = std::pow(1.0 + h * h * 100.0, -1e4);
    const sb_option four = {"substeps", "4"};
    sbtest::Run pgs(scene.s, "distance_joint", h, 0, 201, "physx");
    sbtest::Run pgs_four(scene.s, "distance_joint", h, 0, 201, "physx", {four});
    ASSERT_EQ(pgs.r.status, SB_RUN_OK) << pgs.r.detail;
    EXPECT_NEAR(sbtest::energy_ratio(pgs, scene.s), expected, 1e-3 * expected);
    EXPECT_NEAR(final_error(pgs), final_error(pgs_four), 1e-6);
}

TEST(Physx, TgsPositionIterationsAreSubstepsOfTheJointButNotOfTheForces)
{
    // TGS solves the joint in substeps of h/N (position iterations): one
    // loses more than PGS's backward Euler (measured -5.47e-2 m at x(10),
    // as Box2D v3's soft step), four less (-1.25e-2). External forces enter
    // the velocity once per step, so with forces TGS's substeps change
    // nothing, where Rapier's and Box2D v3's reuse them and gain energy.
    sbtest::Scene scene("spring_oscillator");
    const sb_option tgs = {"solver", "tgs"}, four = {"substeps", "4"};
    sbtest::Run pgs(scene.s, "distance_joint", 1e-3, 0, 2, "physx");
    sbtest::Run tgs_one(scene.s, "distance_joint", 1e-3, 0, 2, "physx", {tgs});
    sbtest::Run tgs_four(scene.s, "distance_joint", 1e-3, 0, 2, "physx", {tgs, four});
    EXPECT_NEAR(final_error(pgs), -3.40e-2, 1e-3);
    EXPECT_LT(final_error(tgs_one), final_error(pgs) - 1e-2);
    EXPECT_GT(final_error(tgs_four), final_error(pgs) + 1e-2);
    EXPECT_LT(final_error(tgs_four), 0.0);
    sbtest::Run forces(scene.s, "forces", 1e-3, 0, 201, "physx");
    sbtest::Run forces_tgs_four(scene.s, "forces", 1e-3, 0, 201, "physx", {tgs, four});
    EXPECT_EQ(sbtest::relative_difference(forces.r, forces_tgs_four.r, scene.s), 0.0);
}

TEST(Physx, BouncingBallApexHeightsAndTheContactOffset)
{
    // Restitution 0.8 from 1 m: apex n at 0.8^(2n) m. With the adapter's
    // contact offset of 1 mm, PGS gains a little (measured +0.5, +1.2,
    // +2.1 % at dt 1e-3) and TGS loses almost nothing (-0.05, -0.1,
    // -0.04 %), 2-D and 3-D alike. With PhysX's default offset of 0.02 m,
    // PGS's speculative contact slows the ball the step before impact:
    // first apex 0.434 m of 0.64.
    const sb_option tgs = {"solver", "tgs"}, wide = {"contact_offset", "0.02"};
    for (const char *name : {"bouncing_ball", "bouncing_ball_2d"}) {
        sbtest::Scene scene(name);
        sbtest::Run pgs(scene.s, "forces", 1e-3, 0, 3001, "physx");
        sbtest::Run tgs_run(scene.s, "forces", 1e-3, 0, 3001, "physx", {tgs});
        sbtest::Run pgs_wide(scene.s, "forces", 1e-3, 0, 3001, "physx", {wide});
        ASSERT_EQ(pgs.r.status, SB_RUN_OK) << pgs.r.detail;
        const std::vector<double> a = sbtest::apex_heights(pgs.r, 0.1), b = sbtest::apex_heights(tgs_run.r, 0.1),
                                  c = sbtest::apex_heights(pgs_wide.r, 0.1);
        ASSERT_GE(a.size(), 3u);
        ASSERT_GE(b.size(), 3u);
        ASSERT_GE(c.size(), 1u);
        for (int n = 1; n <= 3; ++n) {
            const double expected = std::pow(0.8, 2 * n);
            EXPECT_NEAR(a[(size_t)n - 1], expected, 1e-2 * n * expected) << name << " pgs apex " << n;
            EXPECT_NEAR(b[(size_t)n - 1], expected, 2e-3 * expected) << name << " tgs apex " << n;
        }
        EXPECT_NEAR(c[0], 0.434, 5e-3) << name;
    }
}

TEST(Physx, InstancesShareOneSdkAndOutliveEachOther)
{
    // PhysX allows one foundation a process: every instance uses the one
    // the first created, and destroying an instance leaves it to the rest.
    const sb_engine &e = sbtest::engine("physx");
    sbtest::Scene scene("spring_oscillator");
    char err[256] = "";
    sb_instance *a = nullptr, *b = nullptr, *c = nullptr;
    ASSERT_EQ(e.create(&scene.s, "forces", nullptr, 0, &a, err, sizeof err), SB_OK) << err;
    ASSERT_EQ(e.create(&scene.s, "distance_joint", nullptr, 0, &b, err, sizeof err), SB_OK) << err;
    e.destroy(a);
    for (int i = 0; i < 100; ++i)
        ASSERT_EQ(e.step(b, 1e-3, err, sizeof err), SB_OK) << err;
    ASSERT_EQ(e.create(&scene.s, "forces", nullptr, 0, &c, err, sizeof err), SB_OK) << err;
    double x[6], v[6];
    ASSERT_EQ(e.read_state(b, x, v), SB_OK);
    EXPECT_LT(x[3], 1.1);  // the joint has pulled the particle in from its start at 1.1 m
    e.destroy(b);
    e.destroy(c);
}

TEST(Physx, SkipsWhatItCannotExpressAndRefusesBadOptions)
{
    sbtest::Parsed point(R"({"name": "point", "dim": 3, "duration": 1, "particles": [{"x": [0, 1, 0], "v": [0, 0, 0],
        "mass": 1}], "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}]})");
    ASSERT_EQ(point.error, "");
    sbtest::Run run(point.s, "forces", 1e-3, 0, -1, "physx");
    EXPECT_EQ(run.r.status, SB_RUN_SKIPPED);
    EXPECT_NE(std::string(run.r.detail).find("physx: particle 0 is a point (radius 0)"), std::string::npos)
        << run.r.detail;
    sbtest::Scene scene("projectile");
    const std::pair<sb_option, const char *> bad[] = {
        {{"solver", "newton"}, "option solver: expected pgs or tgs, got \"newton\""},
        {{"contact_offset", "0"}, "option contact_offset: expected a number in [0.000001, 1], got \"0\""},
        {{"iterations", "4"}, "physx: unknown option \"iterations\" (solver, substeps, contact_offset)"},
    };
    for (const auto &[option, message] : bad) {
        sbtest::Run refused(scene.s, "forces", 1e-3, 0, -1, "physx", {option});
        EXPECT_EQ(refused.r.status, SB_RUN_FAILED) << option.name;
        EXPECT_NE(std::string(refused.r.detail).find(message), std::string::npos) << refused.r.detail;
    }
}

TEST(Physx, ADivergingRunEndsAsAFailedStep)
{
    // Far past its stable step the float state overflows: the run ends at
    // that step with the reason, never with a crash. (The harness's bound,
    // checked every 256 steps, would call it unstable first: it checks
    // only at the end here, so the plugin's own check is what is tested.)
    sbtest::Scene chain("chain");
    for (const char *method : {"forces", "distance_joint"}) {
        sbtest::Run run(chain.s, method, 2.0, 4000.0, 2, "physx", {}, 2000);
        EXPECT_EQ(run.r.status, SB_RUN_FAILED) << method;
        EXPECT_NE(std::string(run.r.detail).find("physx: the state left float's range after a step of 2 s"),
                  std::string::npos)
            << run.r.detail;
    }
}
