// chipmunk's rigid bodies and joints through its adapter (issue 23): method
// pivot_joint (cpPivotJoint, double). The planar scenes only: in 2-D rotation is a scalar
// and the gyroscopic term vanishes, so the spinning (3-D) scenes are
// refused by dimension. Their contacts (issue 24): the _2d contact scenes
// against their closed forms at dt 1e-3, and the harness's stands / falls.
#include "cli_support.h"
#include "contact_checks.h"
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

// ---- contacts (issue 24), dt 1e-3 s as above; iterations 10, collisionSlop 1e-4 m

using namespace sbtest::contact;

constexpr double kDt = 1e-3;

TEST(RigidChipmunk, ABoxSlidesDownTheSlopeAtGTimesSinMinusMuCos)
{
    sbtest::Scene s("incline_slide_2d");
    const auto r = run(s.s, kEngine, kMethod, kDt);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    ASSERT_TRUE(r->r.has_reference);
    const double a0 = 9.81 * (std::sin(M_PI / 6) - 0.3 * std::cos(M_PI / 6));  // 2.3563 m/s^2
    // from the speeds at 0.2 s and 1 s: measured 2.356287, 1.9e-14 relative (every step's friction
    // impulse is mu times the normal one exactly; double)
    const double a = acceleration(*r, 0.2, 1.0);
    EXPECT_NEAR(a, a0, 1e-12 * a0) << a;
    // the error is positions-first symplectic Euler's a h t / 2 = 1.178e-3 m at 1 s (behind the closed
    // form): measured 1.1756e-3 m
    EXPECT_NEAR(r->r.max_pos, a0 * kDt * 1.0 / 2, 0.01 * a0 * kDt / 2) << r->r.max_pos;
}

TEST(RigidChipmunk, ABoxFrictionHoldsOnTheSlopeDoesNotCreep)
{
    sbtest::Scene s("incline_stick_2d");
    const auto r = run(s.s, kEngine, kMethod, kDt);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    // mu 0.8 > tan 30 deg: it must stay. Measured 4.9257e-6 m along the slope, all of it before the
    // first sample (50 ms, while the contact's impulses build up from zero), the same at 10 s; the
    // speed at 10 s 3.9e-19 m/s
    const sb_creep c = creep(*r, s.s.colliders[0].normal);
    EXPECT_LT(c.distance, 1e-5) << c.distance;
    EXPECT_LT(c.speed, 1e-15) << c.speed;
    const sb_creep early = sb_body_creep(s.s.colliders[0].normal, &body(*r, 0), &body(*r, sample_at(*r, 0.05)));
    EXPECT_NEAR(early.distance, c.distance, 1e-12);  // no creep after the first 50 ms
}

TEST(RigidChipmunk, ADiscRollsDownTheSlopeAtFiveSeventhsOfGSinTheta)
{
    sbtest::Scene s("rolling_sphere_2d");
    const auto r = run(s.s, kEngine, kMethod, kDt);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    ASSERT_TRUE(r->r.has_reference);
    const double a0 = 5.0 / 7.0 * 9.81 * 0.5;  // 3.5036 m/s^2 (I = 2/5 m r^2)
    // from the speeds at 0.5 s and 2 s: measured 3.503571, -1.7e-11 relative
    const double a = acceleration(*r, 0.5, 2.0);
    EXPECT_NEAR(a, a0, 1e-9 * a0) << a;
    // it rolls: the slip stays under 2.5e-10 m/s at the samples (measured)
    for (size_t k = 0; k < r->r.sample_count; ++k)
        ASSERT_LT(slip(body(*r, k), s.s.colliders[0].normal, 0.1), 1e-8) << k;
    // the error is a h t / 2 (1 + 1/r) = 3.854e-2 m at 2 s (the centre's, and the turn's at an axis tip
    // 1 m out): measured 3.8296e-2 m
    EXPECT_NEAR(r->r.max_pos, a0 * kDt * 2.0 / 2 * (1 + 1 / 0.1), 0.02 * 3.854e-2) << r->r.max_pos;
}

TEST(RigidChipmunk, ASlidingDiscStopsSlippingAtTStarAndRollsAtFiveSeventhsV0)
{
    sbtest::Scene s("sliding_to_rolling_2d");
    const auto r = run(s.s, kEngine, kMethod, kDt, 1001);  // a sample every step
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    const double tstar = 2 * 2.0 / (7 * 0.2 * 9.81);  // 0.29125 s
    // the first sample with the slip under 1e-9 m/s: measured 0.292 s, the step the slip ends in
    const double t = slip_stop_time(*r, s.s.colliders[0].normal, 0.1, 1e-9);
    EXPECT_GE(t, tstar) << t;
    EXPECT_LT(t, tstar + kDt) << t;
    // then it rolls at 5/7 v0 = 1.428571 m/s: measured to 1e-15
    EXPECT_NEAR(length(body(*r, r->r.sample_count - 1).v), 5.0 / 7.0 * 2.0, 1e-12);
    // the error against the closed form, sampled every step: measured 7.48e-3 m (the axis tips), as the core's 3-D
    // ball at 7.4e-3: first order in dt
    EXPECT_NEAR(r->r.max_pos, 7.48e-3, 0.02 * 7.48e-3);
}

TEST(RigidChipmunk, NewtonsCradleSolvesTouchingBallsTogether)
{
    sbtest::Scene s("newtons_cradle_2d");
    const auto r = run(s.s, kEngine, kMethod, kDt);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    // The closed form (binary collisions, e = 1) is (0, 0, 0, 0, 1). Chipmunk solves every contact of
    // a step together, and a contact exists only where the circles overlap: of the scene's row (x =
    // 0.1, 0.2, 0.30000000000000004, 0.4, r = 0.05) only balls 4 and 5 overlap (by 2e-17 m). So the
    // striker's 1 m/s passes ball to ball (1 -> 2 -> 3, one step each), ball 3 meets the pair (4, 5)
    // as one body of twice its mass and leaves at (1 - 2)/3 = -1/3, the pair at 2/3, and the -1/3
    // passes back (3 -> 2 -> 1). Measured (-0.3333321, 0, 0, 0.6666641, 0.6666679): the 10 iterations
    // leave 1.3e-6 m/s of the three-body solve.
    const std::vector<double> v = outgoing_velocities(*r), expected = {-1.0 / 3, 0, 0, 2.0 / 3, 2.0 / 3};
    for (size_t i = 0; i < 5; ++i)
        EXPECT_NEAR(v[i], expected[i], 5e-6) << "ball " << i;
    // momentum kept to round-off; the energy ((1/9 + 4/9 + 4/9) / 2 = 0.5 J) measured 1.27e-6 J short
    double p = 0, e = 0;
    for (double vi : v)
        p += vi, e += 0.5 * vi * vi;
    EXPECT_NEAR(p, 1.0, 1e-12);
    EXPECT_NEAR(e, 0.5, 5e-6);
}

TEST(RigidChipmunk, TheBoxStackStandsTheHarmonicStacksStandOrFallAsScaled)
{
    // the harness's judgement: every box within its smallest half extent of its start
    const struct {
        const char *scene;
        int stands;
        double drift;  // m: the measured largest displacement, with the bound below
    } cases[] = {
        {"box_stack_2d", 1, 4.17e-4},                  // measured 4.1709e-4 m (the top box, 10 s)
        {"harmonic_stack_stands_20_2d", 1, 8.28e-5},   // measured 8.2815e-5 m
        {"harmonic_stack_stands_5_2d", 1, 8.08e-5},    // measured 8.0798e-5 m
        {"harmonic_stack_falls_20_2d", 0, 0.2685},     // measured 0.26846 m: the top block falls off
        {"harmonic_stack_falls_5_2d", 0, 0.2718},      // measured 0.27177 m
    };
    for (const auto &c : cases) {
        sbtest::Scene s(c.scene);
        const auto r = run(s.s, kEngine, kMethod, kDt);
        ASSERT_EQ(r->r.status, SB_RUN_OK) << c.scene << ": " << r->r.detail;
        const sb_stand_judgement j = stand(*r, s.s);
        EXPECT_EQ(j.stands, c.stands) << c.scene << " drift " << j.drift;
        if (c.stands) {
            EXPECT_LT(j.drift, 2 * c.drift) << c.scene;  // the settling into the slop and bias: twice the measured
        } else {
            EXPECT_GT(j.drift, 0.1) << c.scene;  // the top block (half height 0.1 m) has left
            EXPECT_EQ(j.which, s.s.body_count - 1) << c.scene;
        }
    }
}

TEST(RigidChipmunk, ContactsRefuseWhatTheBodiesCannotCollideWith)
{
    const sb_engine &e = sbtest::engine(kEngine);
    char err[512] = "";
    sb_instance *inst = nullptr;
    // bodies collide with planes only (the host refuses the others by the method's capabilities first)
    sbtest::Parsed ball(R"({"name": "ball", "dim": 2, "duration": 1,
        "bodies": [{"mass": 1, "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 2]}],
        "colliders": [{"type": "box", "min": [-1, -1], "max": [1, 0]}]})");
    ASSERT_EQ(ball.error, "");
    EXPECT_EQ(e.create(&ball.s, kMethod, nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(inst, nullptr);
    EXPECT_STREQ(err, "method pivot_joint cannot express colliders[0]: a box collider (bodies collide with planes only)");
    sbtest::Run skipped(ball.s, kMethod, kDt, 0.0, -1, kEngine);
    EXPECT_EQ(skipped.r.status, SB_RUN_SKIPPED);
    EXPECT_STREQ(skipped.r.detail, "engine chipmunk, method pivot_joint cannot express: box_collider");
}

TEST(RigidChipmunk, ACapsuleRestsOnItsRoundedSideAsAStadium)
{
    // a capsule (r 0.1 m, half length 0.3 m) lying on its side, a segment of radius r: it rests at y = r
    // without rocking. Measured y = 0.0999942 m (5.8e-6 m into the plane, within the 1e-4 m slop the
    // bias leaves alone), x -1.9e-6 m, w -2.9e-9 rad/s at 1 s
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
    EXPECT_NEAR(end.x[0], 0.0, 1e-5) << end.x[0];
    EXPECT_LT(std::fabs(end.omega[2]), 1e-7) << end.omega[2];
}

}  // namespace

// The stand_limit kind on the ten-box stack: halved from dt_max, then
// bisected to 1 %. What it reports must hold when run again: the stack
// stands at the limit and falls at the step just above it (measured:
// stands at 9.03e-3 s with 0.086 m of drift, falls at 9.08e-3 s).
using ChipmunkCli = clitest::Cli;

TEST_F(ChipmunkCli, TheStandLimitIsTheLargestStepAtWhichTheStackStillStands)
{
    const std::string suite = write_scene("limit.json", R"({"groups": [{"kind": "stand_limit",
        "scenes": ["box_stack_2d"], "engines": {"chipmunk": ["pivot_joint"]}, "dt_max": 0.05}]})");
    const std::filesystem::path results = dir / "limit.jsonl";
    const clitest::Result r = run({"run", suite, "--out", results.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto records = clitest::records_by_id(results);
    ASSERT_EQ(records.size(), 1u);
    json_t *c = records.begin()->second;
    ASSERT_STREQ(json_string_value(json_object_get(c, "status")), "ok");
    const double limit = json_number_value(json_object_get(c, "limit_dt"));
    const double falls = json_number_value(json_object_get(c, "falls_dt"));
    EXPECT_GT(falls, limit);
    EXPECT_LE(falls - limit, 0.01 * limit);
    EXPECT_NEAR(limit, 9.03e-3, 0.05 * 9.03e-3);
    sbtest::Scene s("box_stack_2d");
    for (const double dt : {limit, falls}) {
        auto run_at = sbtest::contact::run(s.s, "chipmunk", "pivot_joint", dt, 2);
        ASSERT_EQ(run_at->r.status, SB_RUN_OK) << dt;
        EXPECT_EQ(run_at->r.contact.stand.stands, dt == limit) << dt;
    }
    json_decref(c);
}
