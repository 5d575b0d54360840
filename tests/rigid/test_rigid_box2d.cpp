// box2d's rigid bodies and joints through its adapter (issue 23): method
// revolute_joint (b2RevoluteJoint, float). The planar scenes only: in 2-D rotation is a scalar
// and the gyroscopic term vanishes, so the spinning (3-D) scenes are
// refused by dimension.
#include "planar_checks.h"

namespace {

constexpr const char *kEngine = "box2d";
constexpr const char *kMethod = "revolute_joint";

using namespace sbtest::planar;

TEST(RigidBox2d, ReadBackStartIsTheScenes)
{
    for (const char *name : {"pendulum_large_2d", "double_pendulum_2d", "hinge_chain_2d"}) {
        sbtest::Scene scene(name);
        const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3, 0);
        ASSERT_EQ(run.status, SB_OK) << name << ": " << run.error;
        for (size_t i = 0; i < scene.s.body_count; ++i) {
            const sb_body &b = scene.s.bodies[i];
            const sb_body_state &st = run.start[i];
            for (int d = 0; d < 3; ++d) {  // float: 1 m values round to 6e-8, the angle to 1.2e-7 rad
                EXPECT_NEAR(st.x[d], b.x[d], 1e-6) << name << " body " << i;
                EXPECT_NEAR(st.v[d], b.v[d], 1e-6) << name << " body " << i;
                EXPECT_NEAR(st.omega[d], b.omega[d], 1e-6) << name << " body " << i;
            }
            EXPECT_LE(quaternion_gap(st.q, b.q), 1e-6) << name << " body " << i;
        }
    }
}

TEST(RigidBox2d, PendulumLarge2dFollowsTheClosedForm)
{
    const PendulumRun fine = run_pendulum(kEngine, kMethod, 1e-4), coarse = run_pendulum(kEngine, kMethod, 1e-3);
    ASSERT_EQ(fine.status, SB_OK) << fine.error;
    ASSERT_EQ(coarse.status, SB_OK) << coarse.error;
    // the closed form's period at 170 degrees, 4 K(k) / w0 = 3.9955458 s
    EXPECT_NEAR(fine.closed_period, 3.9955458, 1e-6);
    // never over the top: |theta| stays within its start (the energy only falls)
    EXPECT_LE(fine.max_abs_theta, 2.9670597283903604 + 1e-5);
    // measured -0.2012 s at dt 1e-4 (5 %): the position iterations take energy out each step, and near the top (170
    // degrees) a little less energy is a much shorter period
    EXPECT_LT(fine.period, fine.closed_period);
    EXPECT_NEAR(fine.period, fine.closed_period, 0.25);
    // measured 0.356 rad at dt 1e-4 over the first period
    EXPECT_LE(fine.max_theta_error, 0.45);
    // measured -0.8555 s at dt 1e-3
    EXPECT_NEAR(coarse.period, coarse.closed_period, 1.0);
    // the error is the step's: 4.25 times smaller at dt 1e-4 than at 1e-3 (measured)
    EXPECT_GT(std::fabs(coarse.period - coarse.closed_period), 3 * std::fabs(fine.period - fine.closed_period));
}

TEST(RigidBox2d, HingeChain2dDriftAndEnergyAreBounded)
{
    sbtest::Scene scene("hinge_chain_2d");
    const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // measured 2.328e-4 m at dt 1e-3 (position iterations 3; b2_linearSlop is 5 mm)
    EXPECT_LE(run.worst_drift.anchor_gap, 3e-4);
    EXPECT_GT(run.worst_drift.anchor_gap, 0.0);  // maximal coordinates: the joints do part
    // a 2-D hinge is about z in every body: the axes never part
    EXPECT_LE(run.worst_drift.axis_angle, 1e-12);
    // E(0) = 0 (at rest on y = 0), so the drift is against the 7.848 J the chain releases hanging down.
    // measured 0.5166 J lost = 6.58 % of it over the 2 s
    const double de = max_energy_change(kEngine, kMethod, scene.s, 1e-3) / hanging_energy(scene.s);
    EXPECT_LE(de, 0.08);
    EXPECT_LT(sb_bodies_energy(&scene.s, run.end.data()), 0.0);  // lost, not gained
}

TEST(RigidBox2d, DoublePendulum2dKeepsItsJoints)
{
    sbtest::Scene scene("double_pendulum_2d");
    const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // measured 8.06e-5 m and 3.274 J = 16.7 % of 19.62 J lost over 10 s at dt 1e-3
    EXPECT_LE(run.worst_drift.anchor_gap, 1.2e-4);
    const double de = max_energy_change(kEngine, kMethod, scene.s, 1e-3) / hanging_energy(scene.s);
    EXPECT_LE(de, 0.2);
}

TEST(RigidBox2d, VelocityIterationsTightenTheJoints)
{
    sbtest::Scene scene("hinge_chain_2d");
    const sbtest::BodyRun by_default = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    const sbtest::BodyRun more = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3, -1, {{"velocity_iterations", "30"}});
    ASSERT_EQ(more.status, SB_OK) << more.error;
    // measured 2.125e-4 m against 2.328e-4 m with the default 8 (position_iterations=10 changes nothing:
    // the position pass stops once every joint is within b2_linearSlop = 5 mm)
    EXPECT_LT(more.worst_drift.anchor_gap, 0.95 * by_default.worst_drift.anchor_gap);
}

TEST(RigidBox2d, RefusesWhatItCannotExpress)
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

TEST(RigidBox2d, AngularSpeedCap)
{
    // a free body spinning at 2000 rad/s, no gravity, 10 steps of 1e-3 s
    sbtest::Parsed spin(R"({"name": "spin_2d", "dim": 2, "gravity": [0, 0], "duration": 0.01,
        "bodies": [{"mass": 1, "inertia": 0.1, "x": [0, 0], "omega": 2000}]})");
    ASSERT_EQ(spin.error, "");
    const sbtest::BodyRun run = sbtest::run_bodies(spin.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // Box2D 2.4 hard-codes b2_maxRotation = pi/2 rad a step: |w| <= (pi/2) / dt = 1570.8 rad/s, to float
    EXPECT_NEAR(run.end[0].omega[2], 1570.796, 0.01);
}

}  // namespace
