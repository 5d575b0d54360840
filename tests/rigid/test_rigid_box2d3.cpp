// box2d3's rigid bodies and joints through its adapter (issue 23): method
// revolute_joint (soft b2RevoluteJoint, 4 substeps, float). The planar scenes only: in 2-D rotation is a scalar
// and the gyroscopic term vanishes, so the spinning (3-D) scenes are
// refused by dimension. And its contacts (issue 24): the 2-D contact
// scenes against the closed forms of contact_reference.c and the
// harness's stands / falls, at dt 1e-3 s.
#include "contact_checks.h"
#include "planar_checks.h"

namespace {

constexpr const char *kEngine = "box2d3";
constexpr const char *kMethod = "revolute_joint";

using namespace sbtest::planar;

TEST(RigidBox2d3, ReadBackStartIsTheScenes)
{
    for (const char *name : {"pendulum_large_2d", "double_pendulum_2d", "hinge_chain_2d"}) {
        sbtest::Scene scene(name);
        const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3, 0);
        ASSERT_EQ(run.status, SB_OK) << name << ": " << run.error;
        for (size_t i = 0; i < scene.s.body_count; ++i) {
            const sb_body &b = scene.s.bodies[i];
            const sb_body_state &st = run.start[i];
            for (int d = 0; d < 3; ++d) {  // float: 1 m values round to 6e-8, cos and sin of the angle to 6e-8
                EXPECT_NEAR(st.x[d], b.x[d], 1e-6) << name << " body " << i;
                EXPECT_NEAR(st.v[d], b.v[d], 1e-6) << name << " body " << i;
                EXPECT_NEAR(st.omega[d], b.omega[d], 1e-6) << name << " body " << i;
            }
            EXPECT_LE(quaternion_gap(st.q, b.q), 1e-6) << name << " body " << i;
        }
    }
}

TEST(RigidBox2d3, PendulumLarge2dFollowsTheClosedForm)
{
    const PendulumRun fine = run_pendulum(kEngine, kMethod, 1e-4), coarse = run_pendulum(kEngine, kMethod, 1e-3);
    ASSERT_EQ(fine.status, SB_OK) << fine.error;
    ASSERT_EQ(coarse.status, SB_OK) << coarse.error;
    // the closed form's period at 170 degrees, 4 K(k) / w0 = 3.9955458 s
    EXPECT_NEAR(fine.closed_period, 3.9955458, 1e-6);
    // never over the top: |theta| stays within its start (the energy only falls)
    EXPECT_LE(fine.max_abs_theta, 2.9670597283903604 + 1e-5);
    // measured -0.0475 s at dt 1e-4 and -0.0561 s at 1e-3: the soft joints (60 Hz, damping ratio 2) take energy out
    // at a rate that does not vanish with dt
    EXPECT_LT(fine.period, fine.closed_period);
    EXPECT_NEAR(fine.period, fine.closed_period, 0.06);
    // measured 0.0721 rad at dt 1e-4 over the first period
    EXPECT_LE(fine.max_theta_error, 0.09);
    // measured -0.0561 s at dt 1e-3
    EXPECT_NEAR(coarse.period, coarse.closed_period, 0.07);
    
}

TEST(RigidBox2d3, HingeChain2dDriftAndEnergyAreBounded)
{
    sbtest::Scene scene("hinge_chain_2d");
    const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // measured 2.952e-3 m at dt 1e-3: a soft joint gives way by design
    EXPECT_LE(run.worst_drift.anchor_gap, 3.6e-3);
    EXPECT_GT(run.worst_drift.anchor_gap, 0.0);  // maximal coordinates: the joints do part
    // a 2-D hinge is about z in every body: the axes never part
    EXPECT_LE(run.worst_drift.axis_angle, 1e-12);
    // E(0) = 0 (at rest on y = 0), so the drift is against the 7.848 J the chain releases hanging down.
    // measured 0.7494 J lost = 9.55 % of it over the 2 s
    const double de = max_energy_change(kEngine, kMethod, scene.s, 1e-3) / hanging_energy(scene.s);
    EXPECT_LE(de, 0.115);
    EXPECT_LT(sb_bodies_energy(&scene.s, run.end.data()), 0.0);  // lost, not gained
}

TEST(RigidBox2d3, DoublePendulum2dKeepsItsJoints)
{
    sbtest::Scene scene("double_pendulum_2d");
    const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // measured 1.18e-3 m and 0.634 J = 3.23 % of 19.62 J lost over 10 s at dt 1e-3
    EXPECT_LE(run.worst_drift.anchor_gap, 1.5e-3);
    const double de = max_energy_change(kEngine, kMethod, scene.s, 1e-3) / hanging_energy(scene.s);
    EXPECT_LE(de, 0.04);
}

TEST(RigidBox2d3, StiffJointsFollowTheClosedForm)
{
    // joint_hertz=1000: the stiffest Box2D allows at dt 1e-3 with 4 substeps (it takes min(hertz, substep rate / 4))
    const std::vector<sb_option> stiff{{"joint_hertz", "1000"}};
    const PendulumRun p = run_pendulum(kEngine, kMethod, 1e-3, stiff);
    ASSERT_EQ(p.status, SB_OK) << p.error;
    // measured -1.241e-4 s and 1.446e-3 rad (against -0.0561 s and 0.0888 rad at the default 60 Hz): the soft
    // joints' give was the error
    EXPECT_NEAR(p.period, p.closed_period, 2e-4);
    EXPECT_LE(p.max_theta_error, 2e-3);
    sbtest::Scene scene("hinge_chain_2d");
    const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3, -1, stiff);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // measured 6.481e-5 m; the energy at the end 8.0e-5 J = 1.0e-5 of the 7.848 J (against 9.5 % lost at 60 Hz)
    EXPECT_LE(run.worst_drift.anchor_gap, 1e-4);
    EXPECT_LE(std::fabs(sb_bodies_energy(&scene.s, run.end.data())) / hanging_energy(scene.s), 5e-5);
}

TEST(RigidBox2d3, RefusesWhatItCannotExpress)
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

TEST(RigidBox2d3, AngularSpeedCap)
{
    // a free body spinning at 2000 rad/s, no gravity, 10 steps of 1e-3 s
    sbtest::Parsed spin(R"({"name": "spin_2d", "dim": 2, "gravity": [0, 0], "duration": 0.01,
        "bodies": [{"mass": 1, "inertia": 0.1, "x": [0, 0], "omega": 2000}]})");
    ASSERT_EQ(spin.error, "");
    const sbtest::BodyRun run = sbtest::run_bodies(spin.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // the cap (pi/4) / dt = 785 rad/s is lifted (allowFastRotation): 2000 kept, to float
    EXPECT_NEAR(run.end[0].omega[2], 2000.0, 1e-3);
}

// ---- contacts (issue 24) ---------------------------------------------------

namespace contact = sbtest::contact;

constexpr double kG = 9.81;

// The scene's run on box2d3 at 1 ms (4 substeps), or a failure.
std::unique_ptr<sbtest::Run> contact_run(const sb_scene &s, long long samples = -1, const std::vector<sb_option> &options = {})
{
    auto r = contact::run(s, kEngine, kMethod, 1e-3, samples, options);
    EXPECT_EQ(r->r.status, SB_RUN_OK) << s.name << ": " << r->r.detail;
    return r;
}

TEST(RigidBox2d3, ItsRigidMethodClaimsPlanesBodyContactsFrictionAndRestitutionButNoOtherCollider)
{
    const sb_engine &e = sbtest::engine(kEngine);
    const uint64_t contacts = SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION;
    for (uint32_t i = 0; i < e.method_count; ++i)
        if (std::string(e.methods[i].name) == kMethod) {
            EXPECT_EQ(e.methods[i].capabilities & contacts, contacts);
            EXPECT_EQ(e.methods[i].capabilities & (SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER), 0u);
        }
}

TEST(RigidBox2d3, ABoxSlidesDownTheSlopeAtGTimesSinMinusMuCos)
{
    // a = g (sin 30 - 0.3 cos 30) = 2.3562872 m/s^2 from the speed between
    // 0.5 s and 1 s: measured 2.3563039 (+7.1e-6: float), the path 1.22e-4
    // rad off the fall line, the position error 4.0e-4 m.
    const double a = kG * (0.5 - 0.3 * std::sqrt(3.0) / 2);
    sbtest::Scene s("incline_slide_2d");
    auto r = contact_run(s.s);
    EXPECT_NEAR(contact::acceleration(*r, 0.5, 1.0), a, 1e-4 * a);  // +7.1e-6 measured (float speeds)
    EXPECT_LT(contact::path_angle_from_fall_line(*r, s.s, s.s.colliders[0].normal, r->r.sample_count - 1), 3e-4);  // 1.22e-4
    EXPECT_LT(r->r.max_pos, 5e-4);  // 4.0e-4 m measured
}

TEST(RigidBox2d3, FrictionHoldsTheBoxOnTheSlopeForTenSeconds)
{
    // mu 0.8 > tan 30: measured after 10 s a creep of 3.59e-5 m, the box's
    // speed 1.9e-7 m/s.
    sbtest::Scene s("incline_stick_2d");
    auto r = contact_run(s.s);
    const sb_creep c = contact::creep(*r, s.s.colliders[0].normal);
    EXPECT_LT(c.distance, 1e-4);  // 3.59e-5 m measured
    EXPECT_LT(c.speed, 1e-6);     // 1.9e-7 m/s measured
}

TEST(RigidBox2d3, ADiscRollsDownTheSlopeAtFiveSeventhsGSinThetaBetterWithoutContactRecycling)
{
    // I = (2/5) m r^2: a = (5/7) g sin 30 = 3.5035714 m/s^2 from the speed
    // between 1 s and 2 s. With Box2D's contact recycling (anchors kept
    // until the pair has moved 0.05 m: the disc's contact point turns away
    // from under it, half a radian at most) measured 3.4957493 (-2.2e-3),
    // the contact point slipping at up to 6.0e-2 m/s, the position error
    // 5.27e-2 m; recomputed every step (contact_recycling=0) 3.5011860
    // (-6.8e-4), 7.7e-3 m/s, 2.03e-2 m.
    const double a = 5.0 / 7.0 * kG * 0.5;
    sbtest::Scene s("rolling_sphere_2d");
    struct Row {
        const char *recycling;
        double a, slip, error;
    } rows[] = {{"1", 3.4957493, 6.5e-2, 5.5e-2}, {"0", 3.5011860, 1e-2, 2.5e-2}};
    for (const Row &row : rows) {
        auto r = contact_run(s.s, -1, {{"contact_recycling", row.recycling}});
        EXPECT_NEAR(contact::acceleration(*r, 1.0, 2.0), row.a, 1e-5 * a) << row.recycling;  // float: the 6 digits measured
        double worst = 0;
        for (size_t k = 0; k < r->r.sample_count; ++k)
            worst = std::fmax(worst, contact::slip(contact::body(*r, k), s.s.colliders[0].normal, 0.1));
        EXPECT_LT(worst, row.slip) << row.recycling;        // 6.0e-2 / 7.7e-3 m/s measured
        EXPECT_LT(r->r.max_pos, row.error) << row.recycling;  // 5.27e-2 / 2.03e-2 m measured
    }
}

TEST(RigidBox2d3, ASlidingDiscStopsSlippingAtTStarAndRollsOnAtFiveSeventhsV0)
{
    // v0 = 2 m/s, mu 0.2: t* = 2 v0 / (7 mu g) = 0.29125 s, then 5/7 v0 =
    // 1.4285714 m/s. Measured (1001 samples): the slip first below 1e-3 m/s
    // at 0.292 s either way, never below 1e-4; at 1 s, with contact
    // recycling, the disc slips again at 2.1e-2 m/s and moves at 1.4253583
    // (-3.2e-3), without it 5.5e-4 m/s and 1.4281315 (-4.4e-4). (The
    // harness's 2-D reference turns the disc with inertia[0], half its
    // moment, while it slides: its 2.0 m error is not asserted.)
    const double v0 = 2.0, tstar = 2 * v0 / (7 * 0.2 * kG);
    sbtest::Scene s("sliding_to_rolling_2d");
    const double *n = s.s.colliders[0].normal;
    struct Row {
        const char *recycling;
        double speed, slip;
    } rows[] = {{"1", 1.4253583, 2.136e-2}, {"0", 1.4281315, 5.54e-4}};
    for (const Row &row : rows) {
        auto r = contact_run(s.s, 1001, {{"contact_recycling", row.recycling}});
        const sb_body_state &end = contact::body(*r, r->r.sample_count - 1);
        EXPECT_NEAR(contact::slip_stop_time(*r, n, 0.1, 1e-3), tstar, 1.5e-3) << row.recycling;  // 0.292: +0.75 ms
        EXPECT_TRUE(std::isnan(contact::slip_stop_time(*r, n, 0.1, 1e-4))) << row.recycling;
        EXPECT_NEAR(contact::length(end.v), row.speed, 1e-5) << row.recycling;           // float: the 6 digits measured
        EXPECT_NEAR(contact::slip(end, n, 0.1), row.slip, 0.05 * row.slip) << row.recycling;  // the 2 digits measured
        EXPECT_NEAR(contact::length(end.v), 5.0 / 7.0 * v0, 4e-3) << row.recycling;      // the closed form to 3.2e-3
    }
}

TEST(RigidBox2d3, NewtonsCradleMovesTheRowInPairsAndKeepsTwoFifthsOfTheEnergy)
{
    // e = 1 (restitutionThreshold 0), the striker at 1 m/s: the binary
    // sequence gives (0, 0, 0, 0, 1). Box2D solves the row's contacts at
    // once (soft, 4 substeps, then its restitution pass on every point that
    // bore an impulse): measured at 0.5 s (-0.125000, 0.157600, 0.157600,
    // 0.404900, 0.404900) m/s, balls 2 and 3, 4 and 5 leaving together;
    // momentum kept (1 kg m/s), kinetic energy 0.197 J of 0.5.
    sbtest::Scene s("newtons_cradle_2d");
    auto r = contact_run(s.s);
    const std::vector<double> v = contact::outgoing_velocities(*r);
    const double expected[5] = {-0.125000, 0.157600, 0.157600, 0.404900, 0.404900};
    double p = 0, e = 0;
    for (size_t i = 0; i < 5; ++i) {
        EXPECT_NEAR(v[i], expected[i], 2e-6) << "ball " << i;  // the 6 digits measured (float: 1e-7)
        p += v[i];
        e += 0.5 * v[i] * v[i];
    }
    EXPECT_NEAR(p, 1.0, 1e-5);
    EXPECT_NEAR(e, 0.1966, 1e-3);
}

TEST(RigidBox2d3, TheTenBoxStackStandsAndFallsWithoutContactRecycling)
{
    // box_stack_2d, 10 s at 1 ms: with Box2D's contact recycling it stands,
    // the top box 3.19e-2 m down; recomputed every step
    // (contact_recycling=0) the soft contacts (contactHertz 30 between the
    // boxes) let it topple, the top box 2.64 m away (so too at dt 5e-3 and
    // 2.5e-3 and with 8 substeps; it stands again with contact_hertz=60,
    // 7.98e-3 m).
    sbtest::Scene s("box_stack_2d");
    auto kept = contact_run(s.s);
    const sb_stand_judgement stands = contact::stand(*kept, s.s);
    EXPECT_EQ(stands.stands, 1);
    EXPECT_NEAR(stands.drift, 3.19e-2, 5e-4);  // the 3 digits measured
    auto fresh = contact_run(s.s, -1, {{"contact_recycling", "0"}});
    const sb_stand_judgement falls = contact::stand(*fresh, s.s);
    EXPECT_EQ(falls.stands, 0);
    EXPECT_GT(falls.drift, 1.0);  // 2.64 m measured: toppled
}

TEST(RigidBox2d3, TheHarmonicStacksStandScaledDownAndFallScaledUpByTwentyAndFivePercent)
{
    // Measured drifts (m): stands_20 1.19e-2, stands_5 1.44e-2 (under the
    // 0.1 m half height: they stand), falls_20 0.269, falls_5 0.263 (the top
    // block gone). The 5 % pair is right on both sides (with contact
    // recycling off too).
    for (const char *sc : {"harmonic_stack_stands_20_2d", "harmonic_stack_stands_5_2d", "harmonic_stack_falls_20_2d",
                           "harmonic_stack_falls_5_2d"}) {
        sbtest::Scene s(sc);
        auto r = contact_run(s.s);
        const sb_stand_judgement j = contact::stand(*r, s.s);
        const bool should_stand = std::string(sc).find("stands") != std::string::npos;
        EXPECT_EQ(j.stands, should_stand ? 1 : 0) << sc << ": drift " << j.drift;
        if (should_stand)
            EXPECT_LT(j.drift, 2e-2) << sc;  // 1.44e-2 m at most measured
        else
            EXPECT_GT(j.drift, 0.25) << sc;  // 0.263 m at least measured
    }
}

TEST(RigidBox2d3, AHingedRodStopsOnAFloor)
{
    // pendulum_large_2d (a 1 m capsule rod, radius 0.05 m, from 170 degrees
    // about a hinge at the origin) over a floor at y = -0.8 (e = 0): the
    // capsule's lowest point, its far end-cap centre (0.95 m out: 1.9 times
    // the centre of mass) less the radius, would swing down to y = -1; the
    // floor stops it. Measured lowest point over 2 s: -0.80021 m (float,
    // 4 substeps, soft contact).
    sbtest::Scene scene("pendulum_large_2d");
    sb_collider floor{};
    floor.type = SB_COLLIDER_PLANE;
    floor.normal[1] = 1.0;
    floor.offset = -0.8;
    scene.s.colliders = &floor;
    scene.s.collider_count = 1;
    {
        sbtest::Run r(scene.s, kMethod, 1e-3, 2.0, 2001, kEngine);
        EXPECT_EQ(r.r.status, SB_RUN_OK) << r.r.detail;
        double lowest = 0;
        for (size_t k = 0; k < r.r.sample_count; ++k)
            lowest = std::fmin(lowest, 1.9 * contact::body(r, k).x[1] - 0.05);
        EXPECT_GT(lowest, -0.801);   // the floor holds it to 0.2 mm (free it would reach -1)
        EXPECT_LT(lowest, -0.7999);  // and it got there
    }
    scene.s.colliders = nullptr;
    scene.s.collider_count = 0;
}

TEST(RigidBox2d3, RefusesSphereAndBoxCollidersBesideBodies)
{
    const sb_engine &e = sbtest::engine(kEngine);
    char err[512] = "";
    sb_instance *inst = nullptr;
    sbtest::Scene scene("rolling_sphere_2d");
    sb_collider ball{};
    ball.type = SB_COLLIDER_SPHERE;
    ball.radius = 1.0;
    sb_collider *saved = scene.s.colliders;
    scene.s.colliders = &ball;
    EXPECT_EQ(e.create(&scene.s, kMethod, nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(inst, nullptr);
    EXPECT_STREQ(err, "method revolute_joint cannot express colliders[0]: a sphere collider (box2d3's rigid bodies meet planes only)");
    ball.type = SB_COLLIDER_BOX;
    EXPECT_EQ(e.create(&scene.s, kMethod, nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
    EXPECT_STREQ(err, "method revolute_joint cannot express colliders[0]: a box collider (box2d3's rigid bodies meet planes only)");
    ball.type = SB_COLLIDER_SPHERE;
    {  // the host refuses it by the method's capabilities before create
        sbtest::Run r(scene.s, kMethod, 1e-3, 0, -1, kEngine);
        EXPECT_EQ(r.r.status, SB_RUN_SKIPPED);
        EXPECT_STREQ(r.r.detail, "engine box2d3, method revolute_joint cannot express: sphere_collider");
    }
    scene.s.colliders = saved;
}

}  // namespace

// threads=2 (Box2D's own scheduler, two workers) steps the same world: the
// 55-box pyramid ends bit for bit where one thread leaves it (Box2D v3's
// solver is deterministic across worker counts by design), and threads
// outside 1..64 are refused.
TEST(RigidBox2d3, TwoThreadsStepThePyramidBitForBitAsOne)
{
    sbtest::Scene s("pyramid_10_2d");
    s.s.duration = 1.0;
    sbtest::Run one(s.s, "revolute_joint", 1.0 / 60, 0.0, 2, "box2d3", {{"threads", "1"}});
    sbtest::Run two(s.s, "revolute_joint", 1.0 / 60, 0.0, 2, "box2d3", {{"threads", "2"}});
    ASSERT_EQ(one.r.status, SB_RUN_OK) << one.r.detail;
    ASSERT_EQ(two.r.status, SB_RUN_OK) << two.r.detail;
    ASSERT_EQ(one.r.body_count, 55u);
    for (size_t i = 0; i < one.r.body_count; ++i) {
        const sb_body_state &a = one.r.bodies[one.r.body_count + i], &b = two.r.bodies[two.r.body_count + i];
        for (int d = 0; d < 3; ++d) {
            EXPECT_EQ(a.x[d], b.x[d]) << i;
            EXPECT_EQ(a.v[d], b.v[d]) << i;
        }
    }
    sbtest::Run none(s.s, "revolute_joint", 1.0 / 60, 0.0, 2, "box2d3", {{"threads", "65"}});
    EXPECT_EQ(none.r.status, SB_RUN_FAILED);
    EXPECT_STREQ(none.r.detail, "create failed: option threads: expected an integer in [1, 64], got \"65\"");
}
