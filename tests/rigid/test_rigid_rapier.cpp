// rapier's rigid bodies and joints through its adapter (issue 23): the
// probe's rows of its methods (measured here: the table has no
// Rapier row), the gyroscopic setting judged by the flip, the read-back's
// frames, the large pendulum against its closed form, the hinge chain's
// drift and energy, the lifted angular-speed cap, and the refusals; and
// its contacts (issue 24) against the closed forms of contact_reference.c
// and the harness's stands / falls, in 3-D and 2-D, at dt 1e-3 s.
#include "contact_checks.h"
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

// ---- contacts (issue 24) ---------------------------------------------------

namespace contact = sbtest::contact;

constexpr double kG = 9.81;
const double kSin30 = 0.5, kCos30 = std::sqrt(3.0) / 2;

// The scene's run on rapier at 1 ms, or a failure.
std::unique_ptr<sbtest::Run> contact_run(const sb_scene &s, const char *method = kImpulse, long long samples = -1,
                                          const std::vector<sb_option> &options = {})
{
    auto r = contact::run(s, "rapier", method, 1e-3, samples, options);
    EXPECT_EQ(r->r.status, SB_RUN_OK) << s.name << ": " << r->r.detail;
    return r;
}

// Kinetic energy of the bodies at sample k (translation and rotation), J.
double kinetic(const sbtest::Run &run, const sb_scene &s, size_t k)
{
    double e = 0;
    for (size_t i = 0; i < s.body_count; ++i) {
        const sb_body_state &b = contact::body(run, k, i);
        e += 0.5 * s.bodies[i].mass * std::pow(contact::length(b.v), 2);
    }
    return e;
}

TEST(RigidRapier, ItsRigidMethodsClaimPlanesBodyContactsFrictionAndRestitutionButNoOtherCollider)
{
    const sb_engine &e = sbtest::engine("rapier");
    const uint64_t contacts = SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION;
    for (uint32_t i = 0; i < e.method_count; ++i) {
        const std::string name = e.methods[i].name;
        if (name != kImpulse && name != kImpulseOff && name != kMultibody)
            continue;
        EXPECT_EQ(e.methods[i].capabilities & contacts, contacts) << name;
        EXPECT_EQ(e.methods[i].capabilities & (SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER), 0u) << name;
    }
}

TEST(RigidRapier, ABoxSlidesDownTheSlopeTenPercentFastWithCoulombConesAndAtTheClosedFormWithTheSimplifiedModel)
{
    // a = g (sin 30 - 0.3 cos 30) = 2.3562872 m/s^2, from the speed between
    // 0.5 s and 1 s. 2-D (one tangent a point): measured 2.3562872, the
    // closed form to 1e-8, the path 8.6e-5 rad off the fall line and the
    // position error 4.8e-4 m. 3-D with the method's FrictionModel::Coulomb
    // (a cone at each of the face's 4 points): measured 2.6071854, 10.6 %
    // fast (as if mu were 0.270), the box yawing off the fall line by
    // 0.0694 rad and 0.154 m off at 1 s; neither more substeps (16: 2.600)
    // nor PGS iterations (4: 2.606) nor friction in the biased pass
    // (stabilization_iterations=0: 2.6109, the path then straight, 6.6e-5
    // rad) bring it back: the per-point cones hold 10 % short. The likely
    // cause, read in contact_with_coulomb_friction.rs: each point's friction
    // is the exact 2x2 tangent solve (its K coupled by the lever arm, so not
    // isotropic) cut back to mu lambda_n radially (`simd_cap_magnitude`),
    // not along the slip: every corner's full-magnitude impulse leans off
    // the slip direction, the sideways parts cancel between corners (and
    // turn the box) and the part against the slip is short. In 2-D (one
    // tangent) and in the Simplified model (one cone at the manifold's
    // centre and a twist row: Rapier's default) that cannot happen; the
    // latter gives the closed form: measured 2.3562747 (-5.3e-6), path
    // 7.4e-5 rad, error 4.4e-4 m.
    const double a = kG * (kSin30 - 0.3 * kCos30);
    {
        sbtest::Scene s("incline_slide_2d");
        auto r = contact_run(s.s);
        EXPECT_NEAR(contact::acceleration(*r, 0.5, 1.0), a, 1e-6 * a);  // 1e-8 measured: the error is the sampling's round-off
        EXPECT_LT(contact::path_angle_from_fall_line(*r, s.s, s.s.colliders[0].normal, r->r.sample_count - 1), 2e-4);  // 8.6e-5 measured
        EXPECT_NEAR(r->r.max_pos, 4.817e-4, 1e-5);  // the 3 digits measured
    }
    sbtest::Scene s("incline_slide");
    auto coulomb = contact_run(s.s);
    EXPECT_NEAR(contact::acceleration(*coulomb, 0.5, 1.0), 2.6071854, 1e-6);  // the 8 digits measured (deterministic)
    EXPECT_NEAR(contact::acceleration(*coulomb, 0.5, 1.0) / a - 1, 0.1065, 1e-3);
    EXPECT_NEAR(contact::path_angle_from_fall_line(*coulomb, s.s, s.s.colliders[0].normal, coulomb->r.sample_count - 1), 0.0694, 1e-3);
    auto simplified = contact_run(s.s, kImpulse, -1, {{"friction_model", "simplified"}});
    EXPECT_NEAR(contact::acceleration(*simplified, 0.5, 1.0), a, 1e-5 * a);  // -5.3e-6 measured
    EXPECT_LT(contact::path_angle_from_fall_line(*simplified, s.s, s.s.colliders[0].normal, simplified->r.sample_count - 1), 2e-4);
    EXPECT_LT(simplified->r.max_pos, 5e-4);  // 4.41e-4 measured
}

TEST(RigidRapier, TheSlopeTurnedFortyFiveDegreesSlidesLikeTheStraightOne)
{
    // No pyramid: turning the slope 45 degrees about y changes neither
    // model's slide. Coulomb cones: measured 2.6088058 (the straight slope's
    // 2.6071854 to 6e-4; the yaw now 0.0272 rad off the fall line);
    // Simplified: 2.3562736 and 7.35e-5 rad, the straight slope's figures to
    // 1e-6 (a pyramid clamped along world axes would slow this slide and bend
    // it towards an axis).
    const double a = kG * (kSin30 - 0.3 * kCos30);
    sbtest::Scene s("incline_slide_turned");
    auto coulomb = contact_run(s.s);
    EXPECT_NEAR(contact::acceleration(*coulomb, 0.5, 1.0), 2.6088058, 1e-6);  // the 8 digits measured
    EXPECT_NEAR(contact::path_angle_from_fall_line(*coulomb, s.s, s.s.colliders[0].normal, coulomb->r.sample_count - 1), 0.0272, 1e-3);
    auto simplified = contact_run(s.s, kImpulse, -1, {{"friction_model", "simplified"}});
    EXPECT_NEAR(contact::acceleration(*simplified, 0.5, 1.0), a, 1e-5 * a);  // -5.7e-6 measured
    EXPECT_LT(contact::path_angle_from_fall_line(*simplified, s.s, s.s.colliders[0].normal, simplified->r.sample_count - 1), 2e-4);  // 7.35e-5
}

TEST(RigidRapier, FrictionHoldsTheBoxOnTheSlopeForTenSeconds)
{
    // mu 0.8 > tan 30: the box must stay. Measured after 10 s: 3-D creep
    // 1.35e-5 m at 1.1e-15 m/s (it settles in its first steps, then holds);
    // 2-D 6.89e-4 m at 1.04e-6 m/s (a slow creep of the soft contact).
    struct Row {
        const char *scene;
        double distance, speed;
    } rows[] = {{"incline_stick", 2e-5, 1e-12}, {"incline_stick_2d", 1e-3, 2e-6}};
    for (const Row &row : rows) {
        sbtest::Scene s(row.scene);
        auto r = contact_run(s.s);
        const sb_creep c = contact::creep(*r, s.s.colliders[0].normal);
        EXPECT_LT(c.distance, row.distance) << row.scene;  // 1.35e-5 / 6.89e-4 m measured
        EXPECT_LT(c.speed, row.speed) << row.scene;        // 1.1e-15 / 1.04e-6 m/s measured
    }
}

TEST(RigidRapier, ASphereRollsDownTheSlopeAtFiveSeventhsGSinTheta)
{
    // a = (5/7) g sin 30 = 3.5035714 m/s^2 from the speed between 1 s and
    // 2 s: measured 3.5023920 (3-D) and 3.5023923 (2-D), -3.4e-4: the
    // contact point slips at up to 5.0e-3 m/s (the friction row sits in the
    // relax pass, after the soft normal push). Position error 2.35e-2 m
    // (3-D) and 2.08e-2 m (2-D), mostly the axis tips' turn.
    const double a = 5.0 / 7.0 * kG * kSin30;
    for (const char *sc : {"rolling_sphere", "rolling_sphere_2d"}) {
        sbtest::Scene s(sc);
        auto r = contact_run(s.s);
        EXPECT_NEAR(contact::acceleration(*r, 1.0, 2.0), a, 5e-4 * a) << sc;  // -3.4e-4 measured
        double worst = 0;
        for (size_t k = 0; k < r->r.sample_count; ++k)
            worst = std::fmax(worst, contact::slip(contact::body(*r, k), s.s.colliders[0].normal, 0.1));
        EXPECT_LT(worst, 6e-3) << sc;             // 4.97e-3 m/s measured
        EXPECT_LT(r->r.max_pos, 2.5e-2) << sc;   // 2.35e-2 / 2.08e-2 m measured
    }
}

TEST(RigidRapier, ASlidingBallStopsSlippingAtTStarAndRollsOnAtFiveSeventhsV0)
{
    // v0 = 2 m/s, mu 0.2: t* = 2 v0 / (7 mu g) = 0.29125 s, then 5/7 v0 =
    // 1.4285714 m/s. Measured (1001 samples, 3-D and 2-D alike): the slip
    // first below 1e-3 m/s at 0.292 s (the closed form's step), never below
    // 1e-4 (it ends at 5.1e-4 m/s: the rolling ball creeps), the speed at
    // 1 s 1.4283227 (-1.7e-4). 3-D error against the closed form 3.17e-3 m.
    // (2-D: the harness's reference turns the disc with inertia[0], half
    // its moment, in the sliding phase, so its 2.0 m error is not asserted.)
    const double v0 = 2.0, tstar = 2 * v0 / (7 * 0.2 * kG);
    for (const char *sc : {"sliding_to_rolling", "sliding_to_rolling_2d"}) {
        sbtest::Scene s(sc);
        auto r = contact_run(s.s, kImpulse, 1001);
        const double *n = s.s.colliders[0].normal;
        EXPECT_NEAR(contact::slip_stop_time(*r, n, 0.1, 1e-3), tstar, 1.5e-3) << sc;  // 0.292 measured: +0.75 ms
        EXPECT_TRUE(std::isnan(contact::slip_stop_time(*r, n, 0.1, 1e-4))) << sc;   // the residual slip 5.1e-4 m/s
        EXPECT_NEAR(contact::length(contact::body(*r, r->r.sample_count - 1).v), 5.0 / 7.0 * v0, 5e-4) << sc;  // -2.5e-4 m/s measured
    }
    sbtest::Scene s("sliding_to_rolling");
    auto r = contact_run(s.s, kImpulse, 1001);
    EXPECT_LT(r->r.max_pos, 3.5e-3);  // 3.17e-3 m measured
}

TEST(RigidRapier, NewtonsCradleMovesEveryBallOfTheRowAndLosesNearlyHalfItsEnergy)
{
    // e = 1, the striker at 1 m/s: the binary sequence gives (0, 0, 0, 0, 1).
    // Rapier solves the row's four contacts at once (soft contacts, 4
    // substeps, then one restitution pass driving each point that bore an
    // impulse to minus its approach speed): every ball moves, the striker
    // bounces back. Measured at 0.5 s: 3-D (-0.125000, -0.091082, 0.308914,
    // 0.405417, 0.501751), 2-D (-0.125000, -0.086991, 0.341692, 0.365890,
    // 0.504409) m/s; momentum kept (1 kg m/s to 1e-6), kinetic energy 0.268
    // J of 0.5 (2-D 0.264).
    struct Row {
        const char *scene;
        double v[5], energy;
    } rows[] = {{"newtons_cradle", {-0.125000, -0.091082, 0.308914, 0.405417, 0.501751}, 0.2677},
                {"newtons_cradle_2d", {-0.125000, -0.086991, 0.341692, 0.365890, 0.504409}, 0.2641}};
    for (const Row &row : rows) {
        sbtest::Scene s(row.scene);
        auto r = contact_run(s.s);
        const std::vector<double> v = contact::outgoing_velocities(*r);
        double p = 0;
        for (size_t i = 0; i < 5; ++i) {
            EXPECT_NEAR(v[i], row.v[i], 2e-6) << row.scene << " ball " << i;  // the 6 digits measured
            p += v[i];
        }
        EXPECT_NEAR(p, 1.0, 1e-5) << row.scene;
        EXPECT_NEAR(kinetic(*r, s.s, r->r.sample_count - 1), row.energy, 1e-3) << row.scene;
    }
}

TEST(RigidRapier, TheTenBoxStackStandsIn2D)
{
    // box_stack_2d, 10 s at 1 ms: it stands, the top box 3.19e-2 m down
    // (ten soft contacts settling under the load above them).
    sbtest::Scene s("box_stack_2d");
    auto r = contact_run(s.s);
    const sb_stand_judgement j = contact::stand(*r, s.s);
    EXPECT_EQ(j.stands, 1);
    EXPECT_NEAR(j.drift, 3.19e-2, 1e-3);  // the 3 digits measured
}

TEST(RigidRapier, TheTenBoxStackStandsIn3DAndFallsWithoutContactRecycling)
{
    // box_stack, 10 s at 1 ms: with Rapier's contact recycling (a pair that
    // moved less than 0.05 m keeps its points and lever arms) it stands,
    // the top box 2.55e-2 m down; recomputed every step
    // (contact_recycling=0) the soft 30 Hz contacts between the boxes let
    // it topple (the top box 2.63 m away; so too at dt 4e-3 and 5e-4 and
    // with the Simplified model; it stands again with contact_frequency=100,
    // 2.93e-3 m, or 4 stabilization iterations, 4.6e-2 m).
    sbtest::Scene s("box_stack");
    auto kept = contact_run(s.s);
    const sb_stand_judgement stands = contact::stand(*kept, s.s);
    EXPECT_EQ(stands.stands, 1);
    EXPECT_NEAR(stands.drift, 2.55e-2, 5e-4);  // the 3 digits measured
    auto fresh = contact_run(s.s, kImpulse, -1, {{"contact_recycling", "0"}});
    const sb_stand_judgement falls = contact::stand(*fresh, s.s);
    EXPECT_EQ(falls.stands, 0);
    EXPECT_GT(falls.drift, 1.0);  // 2.63 m measured: toppled
}

TEST(RigidRapier, TheHarmonicStacksStandScaledDownAndFallScaledUpByTwentyAndFivePercent)
{
    // Measured drifts (m), 3-D / 2-D: stands_20 1.08e-2 / 1.28e-2, stands_5
    // 1.34e-2 / 1.55e-2 (under the 0.1 m half height: they stand), falls_20
    // 0.271 / 0.268, falls_5 0.267 / 0.263 (the top block gone). The 5 %
    // pair is right on both sides in both dimensions (with contact
    // recycling off too).
    for (const char *dim : {"", "_2d"})
        for (const char *sc : {"harmonic_stack_stands_20", "harmonic_stack_stands_5", "harmonic_stack_falls_20",
                               "harmonic_stack_falls_5"}) {
            const std::string name = std::string(sc) + dim;
            sbtest::Scene s(name);
            auto r = contact_run(s.s);
            const sb_stand_judgement j = contact::stand(*r, s.s);
            const bool should_stand = std::string(sc).find("stands") != std::string::npos;
            EXPECT_EQ(j.stands, should_stand ? 1 : 0) << name << ": drift " << j.drift;
            if (should_stand)
                EXPECT_LT(j.drift, 2e-2) << name;  // 1.55e-2 m at most measured
            else
                EXPECT_GT(j.drift, 0.25) << name;  // 0.263 m at least measured
        }
}

TEST(RigidRapier, MultibodyMethodsFreeBodiesCollideAsTheImpulseMethods)
{
    // A contact scene has no joints: the multibody method's bodies are the
    // impulse method's, every figure the same.
    for (const char *sc : {"incline_slide", "newtons_cradle", "rolling_sphere_2d"}) {
        sbtest::Scene s(sc);
        auto a = contact_run(s.s), b = contact_run(s.s, kMultibody);
        const size_t last = a->r.sample_count - 1;
        for (size_t i = 0; i < s.s.body_count; ++i)
            for (int d = 0; d < 3; ++d) {
                EXPECT_EQ(contact::body(*a, last, i).x[d], contact::body(*b, last, i).x[d]) << sc;
                EXPECT_EQ(contact::body(*a, last, i).v[d], contact::body(*b, last, i).v[d]) << sc;
            }
    }
}

TEST(RigidRapier, AJointedRodStopsOnAFloorInBothJointMethods)
{
    // pendulum_large (a 1 m capsule rod, radius 0.05 m, from 170 degrees
    // about a hinge at the origin) over a floor at y = -0.8 (e = 0): the
    // capsule's lowest point, its far end-cap centre (0.95 m out: 1.9 times
    // the centre of mass) less the radius, would swing down to y = -1; the
    // floor stops it. Measured lowest point over 2 s: -0.80007 m (impulse
    // joints), -0.80036 (multibody: a link's contact, Rapier's generic
    // constraint).
    sbtest::Scene scene("pendulum_large");
    sb_collider floor{};
    floor.type = SB_COLLIDER_PLANE;
    floor.normal[1] = 1.0;
    floor.offset = -0.8;
    scene.s.colliders = &floor;
    scene.s.collider_count = 1;
    for (const char *m : {kImpulse, kMultibody}) {
        sbtest::Run r(scene.s, m, 1e-3, 2.0, 2001, "rapier");
        ASSERT_EQ(r.r.status, SB_RUN_OK) << m << ": " << r.r.detail;
        double lowest = 0;
        for (size_t k = 0; k < r.r.sample_count; ++k)
            lowest = std::fmin(lowest, 1.9 * contact::body(r, k).x[1] - 0.05);
        EXPECT_GT(lowest, -0.801) << m;  // the floor holds it to 0.4 mm (free it would reach -1)
        EXPECT_LT(lowest, -0.7999) << m; // and it got there
    }
    scene.s.colliders = nullptr;
    scene.s.collider_count = 0;
}

TEST(RigidRapier, RefusesSphereAndBoxCollidersBesideBodiesAndTheFrictionModelIn2D)
{
    std::string why;
    sbtest::Scene scene("rolling_sphere");
    sb_collider ball{};
    ball.type = SB_COLLIDER_SPHERE;
    ball.radius = 1.0;
    sb_collider *saved = scene.s.colliders;
    scene.s.colliders = &ball;
    EXPECT_EQ(create_status(scene.s, kImpulse, {}, &why), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(why, "method impulse_joints_gyro_explicit cannot express colliders[0]: a sphere collider (rapier's rigid bodies meet planes only)");
    ball.type = SB_COLLIDER_BOX;
    EXPECT_EQ(create_status(scene.s, kMultibody, {}, &why), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(why, "method multibody cannot express colliders[0]: a box collider (rapier's rigid bodies meet planes only)");
    scene.s.colliders = saved;
    // the host refuses it by the methods' capabilities before create
    ball.type = SB_COLLIDER_SPHERE;
    scene.s.colliders = &ball;
    {
        sbtest::Run r(scene.s, kImpulse, 1e-3, 0, -1, "rapier");
        EXPECT_EQ(r.r.status, SB_RUN_SKIPPED);
        EXPECT_STREQ(r.r.detail, "engine rapier, method impulse_joints_gyro_explicit cannot express: sphere_collider");
    }
    scene.s.colliders = saved;
    // the friction model is a 3-D choice
    sbtest::Scene flat("rolling_sphere_2d");
    EXPECT_EQ(create_status(flat.s, kImpulse, {{"friction_model", "coulomb"}}, &why), SB_ERR_INVALID);
    EXPECT_NE(why.find("unknown option \"friction_model\""), std::string::npos) << why;
    EXPECT_EQ(create_status(scene.s, kImpulse, {{"friction_model", "pyramid"}}, &why), SB_ERR_INVALID);
    EXPECT_NE(why.find("coulomb or simplified"), std::string::npos) << why;
}

}  // namespace
