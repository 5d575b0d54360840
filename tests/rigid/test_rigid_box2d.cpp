// box2d's rigid bodies and joints through its adapter (issue 23): method
// revolute_joint (b2RevoluteJoint, float). The planar scenes only: in 2-D rotation is a scalar
// and the gyroscopic term vanishes, so the spinning (3-D) scenes are
// refused by dimension. Their contacts (issue 24): the _2d contact scenes
// against their closed forms at dt 1e-3, and the harness's stands / falls.
#include "contact_checks.h"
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

// ---- contacts (issue 24), dt 1e-3 s as above; velocity_iterations 8, position_iterations 3

using namespace sbtest::contact;

constexpr double kDt = 1e-3;

TEST(RigidBox2d, ABoxSlidesDownTheSlopeAtGTimesSinMinusMuCos)
{
    sbtest::Scene s("incline_slide_2d");
    const auto r = run(s.s, kEngine, kMethod, kDt);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    ASSERT_TRUE(r->r.has_reference);
    const double a0 = 9.81 * (std::sin(M_PI / 6) - 0.3 * std::cos(M_PI / 6));  // 2.3563 m/s^2
    // from the speeds at 0.2 s and 1 s: measured 2.356298, +4.5e-6 relative (float state; the
    // friction impulse per manifold point is mu times the normal one exactly)
    const double a = acceleration(*r, 0.2, 1.0);
    EXPECT_NEAR(a, a0, 2e-5 * a0) << a;
    // the error is symplectic Euler's a h t / 2 = 1.178e-3 m at 1 s: measured 1.2018e-3 m (2.4e-5 m
    // more, as much as the box settles in its first steps on incline_stick_2d)
    EXPECT_NEAR(r->r.max_pos, a0 * kDt * 1.0 / 2, 0.05 * a0 * kDt / 2) << r->r.max_pos;
}

TEST(RigidBox2d, ABoxFrictionHoldsOnTheSlopeDoesNotCreep)
{
    sbtest::Scene s("incline_stick_2d");
    const auto r = run(s.s, kEngine, kMethod, kDt);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    // mu 0.8 > tan 30 deg: it must stay. Measured 2.5011e-5 m along the slope, all of it before the
    // first sample (50 ms, while the contact's impulses build up from zero), the same at 10 s; the
    // speed at 10 s 9.6e-10 m/s (float noise)
    const sb_creep c = creep(*r, s.s.colliders[0].normal);
    EXPECT_LT(c.distance, 5e-5) << c.distance;
    EXPECT_LT(c.speed, 1e-7) << c.speed;
    const sb_creep early = sb_body_creep(s.s.colliders[0].normal, &body(*r, 0), &body(*r, sample_at(*r, 0.05)));
    EXPECT_NEAR(early.distance, c.distance, 1e-6);  // no creep after the first 50 ms
}

TEST(RigidBox2d, ADiscRollsDownTheSlopeAtFiveSeventhsOfGSinTheta)
{
    sbtest::Scene s("rolling_sphere_2d");
    const auto r = run(s.s, kEngine, kMethod, kDt);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    ASSERT_TRUE(r->r.has_reference);
    const double a0 = 5.0 / 7.0 * 9.81 * 0.5;  // 3.5036 m/s^2 (I = 2/5 m r^2)
    // from the speeds at 0.5 s and 2 s: measured 3.503431, -4.0e-5 relative
    const double a = acceleration(*r, 0.5, 2.0);
    EXPECT_NEAR(a, a0, 1e-4 * a0) << a;
    // it rolls: the slip stays under 5.5e-4 m/s at the samples (measured; float, at up to 7 m/s)
    for (size_t k = 0; k < r->r.sample_count; ++k)
        ASSERT_LT(slip(body(*r, k), s.s.colliders[0].normal, 0.1), 1e-3) << k;
    // the error is a h t / 2 (1 + 1/r) = 3.854e-2 m at 2 s (the centre's, and the turn's at an axis tip
    // 1 m out): measured 3.828e-2 m
    EXPECT_NEAR(r->r.max_pos, a0 * kDt * 2.0 / 2 * (1 + 1 / 0.1), 0.02 * 3.854e-2) << r->r.max_pos;
}

TEST(RigidBox2d, ASlidingDiscStopsSlippingAtTStarAndRollsAtFiveSeventhsV0)
{
    sbtest::Scene s("sliding_to_rolling_2d");
    const auto r = run(s.s, kEngine, kMethod, kDt, 1001);  // a sample every step
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    const double tstar = 2 * 2.0 / (7 * 0.2 * 9.81);  // 0.29125 s
    // the first sample with the slip under 1e-3 m/s (float): measured 0.292 s, the step the slip
    // ends in (the slip falls at 7/2 mu g = 6.87 m/s^2, so 1e-3 m/s is 0.15 ms before t*)
    const double t = slip_stop_time(*r, s.s.colliders[0].normal, 0.1, 1e-3);
    EXPECT_GE(t, tstar - 0.15e-3) << t;
    EXPECT_LT(t, tstar + kDt) << t;
    // then it rolls at 5/7 v0 = 1.428571 m/s: measured 1.428542 (-2e-5 relative)
    EXPECT_NEAR(length(body(*r, r->r.sample_count - 1).v), 5.0 / 7.0 * 2.0, 5e-5) << r->r.max_pos;
    // the error against the closed form: measured 7.12e-3 m (the axis tips), as the core's 3-D
    // ball at 7.4e-3: first order in dt
    EXPECT_NEAR(r->r.max_pos, 7.12e-3, 0.05 * 7.12e-3) << r->r.max_pos;
}

TEST(RigidBox2d, NewtonsCradleSolvesTouchingBallsTogether)
{
    sbtest::Scene s("newtons_cradle_2d");
    const auto r = run(s.s, kEngine, kMethod, kDt);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    // The closed form (binary collisions, e = 1) is (0, 0, 0, 0, 1). Box2D solves every contact of a
    // step together: at the striker's impact (t = 0.01 s) balls 2 and 3 touch (in float) and
    // 3-4 does not, so the striker meets the pair (2, 3) as one body of twice its mass and leaves at
    // (1 - 2)/3 = -1/3, the pair at 2/3; in the next step the pair meets the touching pair (4, 5)
    // and they swap. Measured (-0.33331, 0.00127, 0.00133, 0.66405, 0.66666): the 8 velocity
    // iterations in float leave 1.3e-3 m/s in the middle pair. (With Box2D's default
    // restitutionThreshold of 1 m/s the 1 m/s impact does not bounce: measured 0.196 to 0.207 m/s
    // for every ball, 0.100 J of the 0.5 J left; the adapter sets it to 0.)
    const std::vector<double> v = outgoing_velocities(*r), expected = {-1.0 / 3, 0, 0, 2.0 / 3, 2.0 / 3};
    for (size_t i = 0; i < 5; ++i)
        EXPECT_NEAR(v[i], expected[i], 5e-3) << "ball " << i;
    // momentum is kept to float (measured 1.0000); the energy, measured 0.4983 J of 0.5 J
    double p = 0, e = 0;
    for (double vi : v)
        p += vi, e += 0.5 * vi * vi;
    EXPECT_NEAR(p, 1.0, 1e-4);
    EXPECT_NEAR(e, 0.5, 0.005);
}

TEST(RigidBox2d, TheBoxStackStandsTheHarmonicStacksStandOrFallAsScaled)
{
    // the harness's judgement: every box within its smallest half extent of its start
    const struct {
        const char *scene;
        int stands;
        double drift;  // m: the measured largest displacement, with the bound below
    } cases[] = {
        {"box_stack_2d", 1, 1.05e-4},                  // measured 1.0502e-4 m (the top box, 10 s)
        {"harmonic_stack_stands_20_2d", 1, 3.65e-5},   // measured 3.647e-5 m
        {"harmonic_stack_stands_5_2d", 1, 8.82e-5},    // measured 8.824e-5 m
        {"harmonic_stack_falls_20_2d", 0, 0.2706},     // measured 0.27063 m: the top block falls off
        {"harmonic_stack_falls_5_2d", 0, 0.2560},      // measured 0.25598 m
    };
    for (const auto &c : cases) {
        sbtest::Scene s(c.scene);
        const auto r = run(s.s, kEngine, kMethod, kDt);
        ASSERT_EQ(r->r.status, SB_RUN_OK) << c.scene << ": " << r->r.detail;
        const sb_stand_judgement j = stand(*r, s.s);
        EXPECT_EQ(j.stands, c.stands) << c.scene << " drift " << j.drift;
        if (c.stands) {
            EXPECT_LT(j.drift, 2 * c.drift) << c.scene;  // the settling in the 5 mm slop: twice the measured
        } else {
            EXPECT_GT(j.drift, 0.1) << c.scene;  // the top block (half height 0.1 m) has left
            EXPECT_EQ(j.which, s.s.body_count - 1) << c.scene;
        }
    }
}

TEST(RigidBox2d, ContactsRefuseWhatBox2dCannotCollide)
{
    const sb_engine &e = sbtest::engine(kEngine);
    char err[512] = "";
    sb_instance *inst = nullptr;
    // a box no thicker than the 1 cm skin on each side cannot be shrunk by it
    sbtest::Parsed thin(R"({"name": "thin", "dim": 2, "duration": 1,
        "bodies": [{"mass": 1, "shape": {"type": "box", "half_extents": [0.5, 0.01]}, "x": [0, 0.01]}],
        "colliders": [{"type": "plane", "normal": [0, 1], "offset": 0}]})");
    ASSERT_EQ(thin.error, "");
    EXPECT_EQ(e.create(&thin.s, kMethod, nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(inst, nullptr);
    EXPECT_STREQ(err, "method revolute_joint cannot express body 0: a box 0.02 m thick (Box2D rounds polygons by "
                      "b2_polygonRadius = 0.01 m, so it must be thicker than 0.02 m)");
    // bodies collide with planes only (the host refuses the others by the method's capabilities first)
    sbtest::Parsed ball(R"({"name": "ball", "dim": 2, "duration": 1,
        "bodies": [{"mass": 1, "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 2]}],
        "colliders": [{"type": "sphere", "center": [0, 0], "radius": 1}]})");
    ASSERT_EQ(ball.error, "");
    EXPECT_EQ(e.create(&ball.s, kMethod, nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
    EXPECT_STREQ(err, "method revolute_joint cannot express colliders[0]: a sphere collider (bodies collide with "
                      "planes only)");
    sbtest::Run skipped(ball.s, kMethod, kDt, 0.0, -1, kEngine);
    EXPECT_EQ(skipped.r.status, SB_RUN_SKIPPED);
    EXPECT_STREQ(skipped.r.detail, "engine box2d, method revolute_joint cannot express: sphere_collider");
}

TEST(RigidBox2d, ACapsuleRestsOnItsRoundedEndsAsAStadium)
{
    // a capsule (r 0.1 m, half length 0.3 m) lying on its side: the box (shrunk by its skin) and the
    // two circles meet the plane at the same height, so it rests at y = r without rocking. Measured
    // y = 0.0999942 m: 5.8e-6 m into the plane (the velocity solver stops the approach; the position
    // iterations push out only beyond b2_linearSlop = 5 mm), w 0 to float
    sbtest::Parsed cap(R"({"name": "capsule", "dim": 2, "duration": 1, "samples": 11,
        "bodies": [{"mass": 1, "shape": {"type": "capsule", "radius": 0.1, "half_length": 0.3},
                    "x": [0, 0.1], "angle": 1.5707963267948966}],
        "colliders": [{"type": "plane", "normal": [0, 1], "offset": 0}],
        "contact": {"restitution": 0, "friction": 0.5}})");
    ASSERT_EQ(cap.error, "");
    const auto r = run(cap.s, kEngine, kMethod, kDt);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    const sb_body_state &end = body(*r, r->r.sample_count - 1);
    EXPECT_NEAR(end.x[1], 0.1, 2e-5) << end.x[1];
    EXPECT_NEAR(end.x[0], 0.0, 1e-5);
    EXPECT_LT(std::fabs(end.omega[2]), 1e-4);
}

}  // namespace
