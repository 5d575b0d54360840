// chipmunk's rigid bodies and joints through its adapter (issue 23): method
// pivot_joint (cpPivotJoint, double). The planar scenes only: in 2-D rotation is a scalar
// and the gyroscopic term vanishes, so the spinning (3-D) scenes are
// refused by dimension.
#include "planar_checks.h"

namespace {

constexpr const char *kEngine = "chipmunk";
constexpr const char *kMethod = "pivot_joint";

using namespace sbtest::planar;

TEST(RigidChipmunk, ReadBackStartIsTheScenes)
{
    for (const char *name : {"pendulum_large_2d", "double_pendulum_2d", "hinge_chain_2d"}) {
        sbtest::Scene scene(name);
        const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3, 0);
        ASSERT_EQ(run.status, SB_OK) << name << ": " << run.error;
        for (size_t i = 0; i < scene.s.body_count; ++i) {
            const sb_body &b = scene.s.bodies[i];
            const sb_body_state &st = run.start[i];
            for (int d = 0; d < 3; ++d) {  // double: the angle through atan2, cos and sin loses a few ulps
                EXPECT_NEAR(st.x[d], b.x[d], 1e-12) << name << " body " << i;
                EXPECT_NEAR(st.v[d], b.v[d], 1e-12) << name << " body " << i;
                EXPECT_NEAR(st.omega[d], b.omega[d], 1e-12) << name << " body " << i;
            }
            EXPECT_LE(quaternion_gap(st.q, b.q), 1e-12) << name << " body " << i;
        }
    }
}

TEST(RigidChipmunk, PendulumLarge2dFollowsTheClosedForm)
{
    const PendulumRun fine = run_pendulum(kEngine, kMethod, 1e-4), coarse = run_pendulum(kEngine, kMethod, 1e-3);
    ASSERT_EQ(fine.status, SB_OK) << fine.error;
    ASSERT_EQ(coarse.status, SB_OK) << coarse.error;
    // the closed form's period at 170 degrees, 4 K(k) / w0 = 3.9955458 s
    EXPECT_NEAR(fine.closed_period, 3.9955458, 1e-6);
    // never over the top: |theta| stays within its start (the energy only falls)
    EXPECT_LE(fine.max_abs_theta, 2.9670597283903604 + 1e-9);
    // measured -0.1239 s at dt 1e-4 (3 %): the impulse solver and the bias velocity take energy out each step, and
    // near the top a little less energy is a much shorter period
    EXPECT_LT(fine.period, fine.closed_period);
    EXPECT_NEAR(fine.period, fine.closed_period, 0.15);
    // measured 0.2065 rad at dt 1e-4 over the first period
    EXPECT_LE(fine.max_theta_error, 0.25);
    // measured -0.6424 s at dt 1e-3
    EXPECT_NEAR(coarse.period, coarse.closed_period, 0.75);
    // the error is the step's: 5.2 times smaller at dt 1e-4 than at 1e-3 (measured)
    EXPECT_GT(std::fabs(coarse.period - coarse.closed_period), 4 * std::fabs(fine.period - fine.closed_period));
}

TEST(RigidChipmunk, HingeChain2dDriftAndEnergyAreBounded)
{
    sbtest::Scene scene("hinge_chain_2d");
    const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // measured 4.439e-3 m at dt 1e-3 (errorBias (1 - 0.1)^60, 10 iterations)
    EXPECT_LE(run.worst_drift.anchor_gap, 5.5e-3);
    EXPECT_GT(run.worst_drift.anchor_gap, 0.0);  // maximal coordinates: the joints do part
    // a 2-D hinge is about z in every body: the axes never part
    EXPECT_LE(run.worst_drift.axis_angle, 1e-12);
    // E(0) = 0 (at rest on y = 0), so the drift is against the 7.848 J the chain releases hanging down.
    // measured 0.4829 J lost = 6.15 % of it over the 2 s
    const double de = max_energy_change(kEngine, kMethod, scene.s, 1e-3) / hanging_energy(scene.s);
    EXPECT_LE(de, 0.075);
    EXPECT_LT(sb_bodies_energy(&scene.s, run.end.data()), 0.0);  // lost, not gained
}

TEST(RigidChipmunk, DoublePendulum2dKeepsItsJoints)
{
    sbtest::Scene scene("double_pendulum_2d");
    const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // measured 3.60e-3 m and 1.885 J = 9.61 % of 19.62 J at most over 10 s at dt 1e-3
    EXPECT_LE(run.worst_drift.anchor_gap, 4.5e-3);
    const double de = max_energy_change(kEngine, kMethod, scene.s, 1e-3) / hanging_energy(scene.s);
    EXPECT_LE(de, 0.12);
}

TEST(RigidChipmunk, ErrorBiasSetsTheDrift)
{
    sbtest::Scene scene("hinge_chain_2d");
    const sbtest::BodyRun by_default = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    const sbtest::BodyRun slack = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3, -1, {{"error_bias", "0.5"}});
    ASSERT_EQ(slack.status, SB_OK) << slack.error;
    // measured 6.228e-3 m with half the error left after 1 s, against 4.439e-3 m with the default
    // (1 - 0.1)^60 = 1.8e-3 (iterations=50 changes it by 0.2 %: one chain's impulses converge in 10)
    EXPECT_GT(slack.worst_drift.anchor_gap, 1.3 * by_default.worst_drift.anchor_gap);
    sb_instance *inst = nullptr;
    char err[256] = "";
    const sb_option bad{"error_bias", "2"};
    EXPECT_EQ(sbtest::engine(kEngine).create(&scene.s, kMethod, &bad, 1, &inst, err, sizeof err), SB_ERR_INVALID);
    EXPECT_NE(std::string(err).find("error_bias"), std::string::npos) << err;
}

TEST(RigidChipmunk, RefusesWhatItCannotExpress)
{
    const sb_engine &e = sbtest::engine(kEngine);
    char err[512] = "";
    sb_instance *inst = nullptr;
    {  // the spinning scenes are 3-D: a 2-D engine refuses them by dimension
        sbtest::Scene scene("tumbling_box");
        EXPECT_EQ(e.create(&scene.s, kMethod, nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
        EXPECT_EQ(inst, nullptr);
        EXPECT_NE(std::string(err).find("2-D"), std::string::npos) << err;
    }
    sbtest::Scene scene("pendulum_large_2d");
    const sb_option bogus{"no_such_option", "1"};
    EXPECT_EQ(e.create(&scene.s, kMethod, &bogus, 1, &inst, err, sizeof err), SB_ERR_INVALID);
    EXPECT_NE(std::string(err).find("no_such_option"), std::string::npos) << err;
    // the particle methods do not take bodies
    EXPECT_EQ(e.create(&scene.s, "forces", nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
    EXPECT_NE(std::string(err).find(kMethod), std::string::npos) << err;
    // bodies beside particles are refused with the reason
    sbtest::Parsed mix(R"({"name": "mix", "dim": 2, "duration": 1,
        "particles": [{"x": [0, 1], "mass": 1}],
        "bodies": [{"mass": 1, "inertia": 0.1, "x": [0, 0]}]})");
    ASSERT_EQ(mix.error, "");
    EXPECT_EQ(e.create(&mix.s, kMethod, nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
    EXPECT_NE(std::string(err).find("particles"), std::string::npos) << err;
}

TEST(RigidChipmunk, AngularSpeedCap)
{
    // a free body spinning at 2000 rad/s, no gravity, 10 steps of 1e-3 s
    sbtest::Parsed spin(R"({"name": "spin_2d", "dim": 2, "gravity": [0, 0], "duration": 0.01,
        "bodies": [{"mass": 1, "inertia": 0.1, "x": [0, 0], "omega": 2000}]})");
    ASSERT_EQ(spin.error, "");
    const sbtest::BodyRun run = sbtest::run_bodies(spin.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // Chipmunk has no angular-speed cap
    EXPECT_NEAR(run.end[0].omega[2], 2000.0, 1e-12);
}

}  // namespace
