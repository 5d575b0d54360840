// rapier's rigid bodies and joints through its adapter (issue 23): the
// probe's rows of its methods (measured here: the table has no
// Rapier row), the gyroscopic setting judged by the flip, the read-back's
// frames, the large pendulum against its closed form, the hinge chain's
// drift and energy, the lifted angular-speed cap, and the refusals.
#include "rigid_checks.h"

#include <cstring>

extern "C" {
#include "stepbench/elliptic.h"
}

namespace {

constexpr const char *kImpulse = "impulse_joints_gyro_explicit";
constexpr const char *kImpulseOff = "impulse_joints_gyro_off";
constexpr const char *kMultibody = "multibody";

// The largest difference between the bodies read back and the scene's
// (x, q up to its sign, v, world omega).
double start_gap(const sb_scene &s, const std::vector<sb_body_state> &st)
{
    double worst = 0;
    for (size_t i = 0; i < s.body_count; ++i) {
        const sb_body &b = s.bodies[i];
        for (int d = 0; d < 3; ++d) {
            worst = std::fmax(worst, std::fabs(st[i].x[d] - b.x[d]));
            worst = std::fmax(worst, std::fabs(st[i].v[d] - b.v[d]));
            worst = std::fmax(worst, std::fabs(st[i].omega[d] - b.omega[d]));
        }
        const double dot = st[i].q[0] * b.q[0] + st[i].q[1] * b.q[1] + st[i].q[2] * b.q[2] + st[i].q[3] * b.q[3];
        for (int d = 0; d < 4; ++d)
            worst = std::fmax(worst, std::fabs((dot < 0 ? -1 : 1) * st[i].q[d] - b.q[d]));
    }
    return worst;
}

double norm(const double w[3]) { return std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]); }

// theta of pendulum_large(_2d): the rod's centre of mass seen from the
// pivot at the origin, from the downward vertical (-y), rad.
double pendulum_angle(const sb_body_state &b) { return std::atan2(b.x[0], -b.x[1]); }

// The closed form theta(t) = 2 arcsin(k sn(K - w0 t, k)), k = sin(theta0/2),
// w0^2 = m g d / I_pivot = 1 * 9.81 * 0.5 / (1/3) = 14.715 s^-2.
constexpr double kW0Squared = 14.715;
double pendulum_closed_form(double theta0, double t)
{
    const double k = std::sin(theta0 / 2), m = k * k;
    double sn, cn, dn;
    sb_jacobi(sb_elliptic_k(m) - std::sqrt(kW0Squared) * t, m, &sn, &cn, &dn);
    return 2 * std::asin(k * sn);
}

// Its period 4 K(k) / w0 from 170 degrees (3.9955458 s).
double pendulum_period()
{
    const double k = std::sin(170.0 * M_PI / 360.0);
    return 4 * sb_elliptic_k(k * k) / std::sqrt(kW0Squared);
}

struct PendulumRun {
    double worst = NAN;   // max |theta - closed form| over the run (rad)
    double period = NAN;  // from the 1st to the 3rd zero crossing (linearly interpolated) (s)
};

// pendulum_large(_2d) on rapier/method at dt for 5 s (1.25 periods).
PendulumRun pendulum(const char *scene_name, const char *method, double dt)
{
    sbtest::Scene scene(scene_name);
    const sb_engine &e = sbtest::engine("rapier");
    char err[512] = "";
    sb_instance *inst = nullptr;
    PendulumRun r;
    if (e.create(&scene.s, method, nullptr, 0, &inst, err, sizeof err) != SB_OK) {
        ADD_FAILURE() << err;
        return r;
    }
    sb_body_state b{};
    e.read_bodies(inst, &b);
    const double theta0 = pendulum_angle(b);
    double before = theta0, worst = 0;
    std::vector<double> crossings;
    const long steps = std::lround(5.0 / dt);
    for (long k = 1; k <= steps; ++k) {
        if (e.step(inst, dt, err, sizeof err) != SB_OK) {
            ADD_FAILURE() << err;
            break;
        }
        e.read_bodies(inst, &b);
        const double th = pendulum_angle(b), t = double(k) * dt;
        worst = std::fmax(worst, std::fabs(th - pendulum_closed_form(theta0, t)));
        if ((before > 0) != (th > 0))
            crossings.push_back(t - dt * th / (th - before));
        before = th;
    }
    e.destroy(inst);
    r.worst = worst;
    if (crossings.size() >= 3)
        r.period = crossings[2] - crossings[0];
    return r;
}

// E(end) - E(start) of a run, J (the chains start at rest and level: E0 = 0).
double energy_change(const sb_scene &s, const sbtest::BodyRun &r)
{
    return sb_bodies_energy(&s, r.end.data()) - sb_bodies_energy(&s, r.start.data());
}

sb_status create_status(const sb_scene &s, const char *method, std::vector<sb_option> options, std::string *error)
{
    const sb_engine &e = sbtest::engine("rapier");
    char err[512] = "";
    sb_instance *inst = nullptr;
    const sb_status st = e.create(&s, method, options.data(), options.size(), &inst, err, sizeof err);
    if (inst)
        e.destroy(inst);
    *error = err;
    return st;
}

TEST(RigidRapier, ItsRigidMethodsClaimBodiesAndJointsAndItsParticleMethodsDoNot)
{
    const sb_engine &e = sbtest::engine("rapier");
    ASSERT_NE(e.read_bodies, nullptr);
    const uint64_t rigid = SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS;
    for (uint32_t i = 0; i < e.method_count; ++i) {
        const sb_method &m = e.methods[i];
        const std::string name = m.name;
        const bool is_rigid = name == kImpulse || name == kImpulseOff || name == kMultibody;
        EXPECT_EQ(m.capabilities & rigid, is_rigid ? rigid : 0) << name;
        if (is_rigid) {  // 2-D has no gyroscopic term: the "off" method would repeat the explicit one
            const uint64_t dim2 = name == kImpulseOff ? 0 : uint64_t(SB_CAP_DIM2);
            EXPECT_EQ(m.capabilities & SB_CAP_DIM2, dim2) << name;
        }
    }
}

TEST(RigidRapier, ProbeRowOfTheExplicitGyroscopicTermWithMomentumRescaled)
{
    // Rapier's default: w x I w explicitly once a substep (4 of 0.25 ms),
    // the body-frame momentum then rescaled to its old length. Measured:
    // E(10)/E0 = 0.999999979203, |L| ratio 1 + 7.3e-13, L's angle 1.0172e-4,
    // first flip 5.790 s (the closed form's 5.789013 to one step).
    const sbtest::BodyRun r = sbtest::probe_row("rapier", kImpulse);
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 0.999999979203, 1e-11);  // the 12 digits measured (round-off ~1e-13 over 1e4 steps)
    EXPECT_NEAR(r.momentum_ratio, 1.0, 1e-11);           // kept by the rescale: 7.3e-13 measured
    EXPECT_NEAR(r.momentum_angle, 1.0172e-4, 1e-8);      // the world L turns: 1.0172e-4 rad measured
    // on flips within its measured error of the closed form: +0.001 s (one step)
    EXPECT_NEAR(r.first_flip, sbtest::kProbeFirstFlip, 1.5e-3);
}

TEST(RigidRapier, GyroscopicTermOffKeepsEnergyAndMomentumExactlyAndNeverFlips)
{
    // Off, w is constant in the world and the body turns about it: E and
    // |L| exact (measured to all 12 digits printed), the world L turns by
    // 2.72059e-3 rad (the 2.7e-3 of ODE and Bullet with it off), and
    // body 0's w_y never changes sign in 10 s.
    const sbtest::BodyRun r = sbtest::probe_row("rapier", kImpulseOff);
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 1.0, 1e-12);           // exact but for round-off
    EXPECT_NEAR(r.momentum_ratio, 1.0, 1e-12);         // exact but for round-off
    EXPECT_NEAR(r.momentum_angle, 2.72059e-3, 1e-8);   // the 6 digits measured
    EXPECT_LT(r.first_flip, 0) << "flipped at " << r.first_flip << " s";
}

TEST(RigidRapier, MultibodyMethodsFreeBodyIsTheImpulseMethodsFreeBody)
{
    // A body without a joint is no multibody: the same solver body, the
    // same 12-digit row.
    const sbtest::BodyRun a = sbtest::probe_row("rapier", kImpulse), b = sbtest::probe_row("rapier", kMultibody);
    ASSERT_EQ(b.status, SB_OK) << b.error;
    EXPECT_DOUBLE_EQ(a.energy_ratio, b.energy_ratio);
    EXPECT_DOUBLE_EQ(a.momentum_angle, b.momentum_angle);
    EXPECT_EQ(a.first_flip, b.first_flip);
}

TEST(RigidRapier, ReadBackStartsAtTheScene)
{
    // Poses, world omega and COM velocity go in and come back in the
    // scene's frames; the multibody's start is its joint rates' forward
    // kinematics (heavy_top's spin on its ball joint among them). Measured:
    // 0 for the impulse method, <= 6.7e-16 for the multibody (a few ulps).
    for (const char *sc : {"tumbling_box", "symmetric_top_free", "heavy_top", "fast_spin", "pendulum_large",
                           "pendulum_large_2d", "double_pendulum", "hinge_chain_2d"})
        for (const char *m : {kImpulse, kMultibody}) {
            sbtest::Scene scene(sc);
            const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "rapier", m, 1e-3, 1);
            ASSERT_EQ(r.status, SB_OK) << sc << " " << m << ": " << r.error;
            EXPECT_LT(start_gap(scene.s, r.start), 1e-14) << sc << " " << m;  // ~50 ulps of the largest number, 100 rad/s
        }
}

TEST(RigidRapier, ThePrincipalFrameInTheBodyIsHonoured)
{
    // The same tensor diag(1, 2, 3) given as moments (2, 1, 3) in a
    // principal frame turned 90 degrees about z: the same motion. Measured:
    // q and w agree to 5.5e-11 after 10 s (Rapier composes the frame into
    // its principal axes: round-off, grown by the tumbling).
    sbtest::Scene a("tumbling_box"), b("tumbling_box");
    b.s.bodies[0].inertia[0] = 2;
    b.s.bodies[0].inertia[1] = 1;
    b.s.bodies[0].inertia_frame[0] = std::sqrt(0.5);
    b.s.bodies[0].inertia_frame[3] = std::sqrt(0.5);
    const sbtest::BodyRun ra = sbtest::run_bodies(a.s, "rapier", kImpulse, 1e-3, 10000);
    const sbtest::BodyRun rb = sbtest::run_bodies(b.s, "rapier", kImpulse, 1e-3, 10000);
    ASSERT_EQ(rb.status, SB_OK) << rb.error;
    for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(ra.end[0].omega[d], rb.end[0].omega[d], 1e-9) << d;  // 20x the measured 5.5e-11
    for (int d = 0; d < 4; ++d)
        EXPECT_NEAR(ra.end[0].q[d], rb.end[0].q[d], 1e-9) << d;
}

TEST(RigidRapier, MultibodyPendulumFollowsTheClosedForm)
{
    // Reduced coordinates at 1 ms (3-D and 2-D alike): measured a theta
    // error of 9.55e-4 rad over 5 s and a period 1.51e-7 s long of
    // 4K(k)/w0 = 3.9955458 s (9.55e-5 and 1.51e-9 at 0.1 ms: theta first
    // order, the period second).
    for (const char *sc : {"pendulum_large", "pendulum_large_2d"}) {
        const PendulumRun p = pendulum(sc, kMultibody, 1e-3);
        EXPECT_LT(p.worst, 1.2e-3) << sc;                               // measured 9.55e-4
        EXPECT_NEAR(p.period, pendulum_period(), 3e-7) << sc;           // measured +1.51e-7
    }
}

TEST(RigidRapier, ImpulseJointPendulumLosesAmplitudeAndRunsFast)
{
    // Maximal coordinates: each substep's joint impulse takes the velocity
    // off the constraint's normal, which loses energy at O(h); from 170
    // degrees, close to the top, a little lost amplitude shortens the period
    // a lot. Measured at 0.1 ms (4 substeps): theta off by up to 0.282 rad,
    // the period 0.0369 s short (at 1 ms: 2.04 rad and 0.28 s short).
    for (const char *sc : {"pendulum_large", "pendulum_large_2d"}) {
        const PendulumRun p = pendulum(sc, kImpulse, 1e-4);
        EXPECT_NEAR(p.worst, 0.282, 0.01) << sc;                        // the 3 digits measured
        EXPECT_NEAR(p.period - pendulum_period(), -0.0369, 1e-3) << sc;  // the 3 digits measured
    }
}

TEST(RigidRapier, ImpulseJointEnergyLossShrinksWithSubsteps)
{
    // pendulum_large for 10 s at 1 ms: E(10)/E0 measured 0.823015 with 1
    // substep, 0.957275 with Rapier's 4, 0.990457 with 16 (the loss ~ 1/substeps);
    // the anchor gap 1.45e-5, 9.1e-7, 5.7e-8 m.
    const struct {
        const char *substeps;
        double energy, gap;
    } rows[] = {{"1", 0.823015, 1.45e-5}, {"4", 0.957275, 9.12e-7}, {"16", 0.990457, 5.73e-8}};
    for (const auto &row : rows) {
        sbtest::Scene scene("pendulum_large");
        const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "rapier", kImpulse, 1e-3, -1, {{"substeps", row.substeps}});
        ASSERT_EQ(r.status, SB_OK) << r.error;
        EXPECT_NEAR(r.energy_ratio, row.energy, 1e-6) << row.substeps;            // the 6 digits measured
        EXPECT_NEAR(r.worst_drift.anchor_gap, row.gap, 0.02 * row.gap) << row.substeps;  // the 3 digits measured
    }
}

TEST(RigidRapier, HingeChainDriftAndEnergy)
{
    // hinge_chain(_2d): 8 links of 0.1 kg, 0.25 m, released level; 2 s at
    // 1 ms. Its potential released hanging is M g L / 2 = 7.85 J. Measured:
    // impulse joints: the worst anchor gap 7.56e-5 m, the axes parallel to
    // 1e-15 rad (a planar chain), E(2) - E0 = -0.0699 J; multibody: gaps of
    // round-off (1.4e-15 m) and -0.0984 J.
    const struct {
        const char *method;
        double gap_max, energy;
    } rows[] = {{kImpulse, 8e-5, -0.0699}, {kMultibody, 1e-14, -0.0984}};
    for (const char *sc : {"hinge_chain", "hinge_chain_2d"})
        for (const auto &row : rows) {
            sbtest::Scene scene(sc);
            const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "rapier", row.method, 1e-3);
            ASSERT_EQ(r.status, SB_OK) << r.error;
            EXPECT_LT(r.worst_drift.anchor_gap, row.gap_max) << sc << " " << row.method;  // 7.56e-5 / 1.4e-15 measured
            EXPECT_LT(r.worst_drift.axis_angle, 1e-14) << sc << " " << row.method;        // 1.03e-15 measured
            EXPECT_NEAR(energy_change(scene.s, r), row.energy, 5e-4) << sc << " " << row.method;  // the 3 digits measured
        }
}

TEST(RigidRapier, DoublePendulumDriftAndEnergy)
{
    // double_pendulum, 10 s at 1 ms, two 1 kg 1 m rods from level: the
    // impulse joints' worst gap 1.38e-5 m and E - E0 = -0.354 J; the
    // multibody's gap round-off and -0.111 J.
    sbtest::Scene scene("double_pendulum");
    const sbtest::BodyRun a = sbtest::run_bodies(scene.s, "rapier", kImpulse, 1e-3);
    const sbtest::BodyRun b = sbtest::run_bodies(scene.s, "rapier", kMultibody, 1e-3);
    ASSERT_EQ(a.status, SB_OK) << a.error;
    ASSERT_EQ(b.status, SB_OK) << b.error;
    EXPECT_NEAR(a.worst_drift.anchor_gap, 1.38e-5, 1e-6);   // the 3 digits measured
    EXPECT_NEAR(energy_change(scene.s, a), -0.354, 2e-3);   // the 3 digits measured (chaotic: not more)
    EXPECT_LT(b.worst_drift.anchor_gap, 1e-14);             // 1.34e-15 measured
    EXPECT_NEAR(energy_change(scene.s, b), -0.111, 2e-3);   // the 3 digits measured (chaotic: not more)
}

TEST(RigidRapier, HeavyTopOnItsBallJointKeepsItsSpin)
{
    // heavy_top, 5 s at 1 ms: E(5)/E0 measured 0.998180 (impulse) and
    // 0.991032 (multibody: the gyroscopic term linearised in the augmented
    // mass damps), |w| ends at 99.87 and 100.02 rad/s of the 100 it starts with.
    sbtest::Scene scene("heavy_top");
    const struct {
        const char *method;
        double energy, spin;
    } rows[] = {{kImpulse, 0.998180, 99.8697}, {kMultibody, 0.991032, 100.0194}};
    for (const auto &row : rows) {
        const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "rapier", row.method, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << r.error;
        EXPECT_NEAR(r.energy_ratio, row.energy, 1e-5) << row.method;        // the 6 digits measured
        EXPECT_NEAR(norm(r.end[0].omega), row.spin, 1e-3) << row.method;    // the 6 digits measured
    }
}

TEST(RigidRapier, AngularSpeedCapIsLiftedAndTheExplicitTermGrowsTheWobble)
{
    // fast_spin (500 rad/s about the major axis, a 0.5 rad/s wobble). Rapier
    // caps w at (pi/4)/h for a body without allow_fast_rotation: 78.5 rad/s
    // at h = 10 ms. Lifted, one such step keeps |w| = 500.009.
    sbtest::Scene scene("fast_spin");
    const sbtest::BodyRun big = sbtest::run_bodies(scene.s, "rapier", kImpulse, 1e-2, 1);
    ASSERT_EQ(big.status, SB_OK) << big.error;
    EXPECT_NEAR(norm(big.end[0].omega), 500.009, 1e-3);  // measured 500.00895; capped it would be 78.54
    // The explicit gyroscopic step grows the wobble (mode frequency 500
    // rad/s: sqrt(1 + (W h/4)^2) a substep) while the rescale keeps |L|: at 1
    // ms the body ends on its intermediate axis, |w| = 750 = 500 * 3/2 and
    // E x 1.5 (measured 750.000042, 1.4999997). The engine's behaviour.
    const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "rapier", kImpulse, 1e-3);
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.momentum_ratio, 1.0, 1e-9);          // the rescale: |L| kept
    EXPECT_NEAR(norm(r.end[0].omega), 750.0, 1e-3);    // measured 750.000042
}

TEST(RigidRapier, RefusesWhatItDoesNotMap)
{
    std::string why;
    {
        // a loop: body 1 hinged to body 0 and to the world
        sbtest::Scene scene("double_pendulum");
        std::vector<sb_joint> loop(scene.s.joints, scene.s.joints + scene.s.joint_count);
        sb_joint extra = loop[1];
        extra.b = SB_WORLD;
        loop.push_back(extra);
        sb_joint *saved = scene.s.joints;
        const size_t count = scene.s.joint_count;
        scene.s.joints = loop.data();
        scene.s.joint_count = loop.size();
        EXPECT_EQ(create_status(scene.s, kMultibody, {}, &why), SB_ERR_UNSUPPORTED);
        EXPECT_NE(why.find("closes a loop"), std::string::npos) << why;
        EXPECT_EQ(create_status(scene.s, kImpulse, {}, &why), SB_OK) << why;  // maximal coordinates take loops
        scene.s.joints = saved;
        scene.s.joint_count = count;
    }
    {
        sbtest::Scene scene("pendulum_large_2d");
        EXPECT_EQ(create_status(scene.s, kImpulseOff, {}, &why), SB_ERR_UNSUPPORTED);
        EXPECT_NE(why.find("3-D only"), std::string::npos) << why;
        EXPECT_EQ(create_status(scene.s, kImpulse, {{"joint_erp", "0.2"}}, &why), SB_ERR_INVALID);
        EXPECT_NE(why.find("joint_erp"), std::string::npos) << why;
        EXPECT_EQ(create_status(scene.s, kMultibody, {{"joint_frequency", "100"}}, &why), SB_ERR_INVALID);  // no soft joints
        EXPECT_EQ(create_status(scene.s, kImpulse, {{"joint_frequency", "-1"}}, &why), SB_ERR_INVALID);
        EXPECT_NE(why.find("joint_frequency"), std::string::npos) << why;
    }
    {
        // a particle beside the bodies
        sbtest::Scene scene("tumbling_box");
        sb_particle p{};
        p.mass = 1;
        sb_particle *saved = scene.s.particles;
        const size_t count = scene.s.particle_count;
        scene.s.particles = &p;
        scene.s.particle_count = 1;
        EXPECT_EQ(create_status(scene.s, kImpulse, {}, &why), SB_ERR_UNSUPPORTED);
        EXPECT_NE(why.find("beside particles"), std::string::npos) << why;
        scene.s.particles = saved;
        scene.s.particle_count = count;
    }
    {
        // a rigid scene on a particle method
        sbtest::Scene scene("tumbling_box");
        EXPECT_EQ(create_status(scene.s, "forces", {}, &why), SB_ERR_UNSUPPORTED);
        EXPECT_NE(why.find("rigid_bodies"), std::string::npos) << why;
    }
}

}  // namespace
