// jolt's rigid bodies and joints through its adapter (issue 23): methods
// gyro_off (Jolt's default: no gyroscopic term) and gyro_on
// (mApplyGyroscopicForce: an explicit step rescaled to keep |L|), hinges as
// HingeConstraints, balls as PointConstraints (maximal coordinates).
// Jolt's orientations and velocities are float: every figure below was
// measured on this machine (x86-64, AVX2 build) and its tolerance is set
// from the measured value and float's round-off, stated beside it.
#include "rigid_checks.h"
#include "contact_checks.h"

#include "stepbench/elliptic.h"

namespace {

using sbtest::BodyRun;
using sbtest::Scene;

// pendulum_large's angle from hanging straight down (-y), from the centre
// of mass about the pivot at the origin.
double pendulum_angle(const sb_body_state &b) { return std::atan2(b.x[0], -b.x[1]); }

struct PendulumRun {
    double first_pass = NAN;       // s, the first pass through the bottom (exact K / w0)
    double period = NAN;           // s, between the first and third passes through the bottom
    double early_theta_error = 0;  // rad, the worst against the closed form before `early` s
    double energy_ratio = NAN;     // E(end) / E(0)
    std::string error;
};

// pendulum_large on jolt/method at dt for `duration` s (its 10 s when < 0):
// theta(t) against 2 arcsin(k sn(K - w0 t, k)) before `early` s, and the
// passes through the bottom (theta = 0, linearly interpolated).
PendulumRun pendulum(const char *method, double dt, double early, double duration = -1,
                     std::vector<sb_option> options = {})
{
    Scene scene("pendulum_large");
    PendulumRun run;
    const sb_engine &e = sbtest::engine("jolt");
    char err[512] = "";
    sb_instance *inst = nullptr;
    if (e.create(&scene.s, method, options.data(), options.size(), &inst, err, sizeof err) != SB_OK) {
        run.error = err;
        return run;
    }
    sb_body_state b{};
    e.read_bodies(inst, &b);
    const double E0 = sb_bodies_energy(&scene.s, &b);
    const double theta0 = pendulum_angle(b), k = std::sin(theta0 / 2), m = k * k;
    const double K = sb_elliptic_k(m), w0 = std::sqrt(14.715);
    std::vector<double> passes;
    double before = theta0;
    const long steps = std::lround((duration < 0 ? scene.s.duration : duration) / dt);
    for (long i = 1; i <= steps; ++i) {
        if (e.step(inst, dt, err, sizeof err) != SB_OK) {
            run.error = err;
            break;
        }
        e.read_bodies(inst, &b);
        const double t = i * dt, theta = pendulum_angle(b);
        if (t <= early) {
            double sn, cn, dn;
            sb_jacobi(K - w0 * t, m, &sn, &cn, &dn);
            run.early_theta_error = std::fmax(run.early_theta_error, std::fabs(theta - 2 * std::asin(k * sn)));
        }
        if ((before > 0) != (theta > 0) && std::fabs(theta) < 1)  // through the bottom, not over the top
            passes.push_back(t - dt * theta / (theta - before));
        before = theta;
    }
    run.energy_ratio = sb_bodies_energy(&scene.s, &b) / E0;
    e.destroy(inst);
    if (!passes.empty())
        run.first_pass = passes[0];
    if (passes.size() >= 3)
        run.period = passes[2] - passes[0];
    return run;
}

struct ChainRun {
    double energy_change = NAN;  // (E(end) - E(0)) / (M g l): M the chain's mass, l its length
    sb_joint_drift worst{0, 0};
    std::string error;
};

// hinge_chain (8 links of 0.25 m, from horizontal at rest, so E(0) = 0 and
// no ratio exists: the change is scaled by M g l, M the chain's mass and l
// its length, twice the potential the chain has to lose) on jolt/method at
// dt for its 2 s.
ChainRun chain(const char *method, double dt, std::vector<sb_option> options = {})
{
    Scene scene("hinge_chain");
    ChainRun run;
    BodyRun r = sbtest::run_bodies(scene.s, "jolt", method, dt, -1, std::move(options));
    if (r.status != SB_OK) {
        run.error = r.error;
        return run;
    }
    double M = 0;
    for (size_t i = 0; i < scene.s.body_count; ++i)
        M += scene.s.bodies[i].mass;
    const double l = 0.25 * scene.s.body_count;
    run.energy_change = (sb_bodies_energy(&scene.s, r.end.data()) - sb_bodies_energy(&scene.s, r.start.data())) /
                        (M * 9.81 * l);
    run.worst = r.worst_drift;
    return run;
}

// The exact period 4 K(k) / w0 of pendulum_large (170 degrees).
double exact_period()
{
    const double k = std::sin(170.0 / 2 * M_PI / 180);
    return 4 * sb_elliptic_k(k * k) / std::sqrt(14.715);
}

double norm3(const double *a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

}  // namespace


// The probe's start (tumbling_box) and every jointed scene's read back as
// the scene gives it: q of the body frame (w, x, y, z), world omega, the
// centre of mass. Jolt stores rotations and velocities in float: 1e-7 is
// float's rounding of numbers of size <= 2 (6e-8 each).
TEST(RigidJolt, TheReadBackStartsAtTheScenesState)
{
    for (const char *name : {"tumbling_box", "heavy_top", "pendulum_large", "hinge_chain", "fast_spin"}) {
        Scene scene(name);
        BodyRun r = sbtest::run_bodies(scene.s, "jolt", "gyro_off", 1e-3, 0);
        ASSERT_EQ(r.status, SB_OK) << name << ": " << r.error;
        for (size_t i = 0; i < scene.s.body_count; ++i) {
            const sb_body &b = scene.s.bodies[i];
            const sb_body_state &st = r.start[i];
            const double sign = st.q[0] * b.q[0] + st.q[1] * b.q[1] + st.q[2] * b.q[2] + st.q[3] * b.q[3] < 0 ? -1 : 1;
            for (int d = 0; d < 3; ++d) {
                EXPECT_NEAR(st.x[d], b.x[d], 1e-12) << name << " body " << i;  // positions are double in Jolt
                EXPECT_NEAR(st.v[d], b.v[d], 1e-7) << name << " body " << i;
                // omega of up to 500 rad/s (fast_spin): float's relative 6e-8
                EXPECT_NEAR(st.omega[d], b.omega[d], 1e-7 * std::fmax(1.0, std::fabs(b.omega[d]))) << name << " body " << i;
            }
            for (int d = 0; d < 4; ++d)
                EXPECT_NEAR(sign * st.q[d], b.q[d], 1e-7) << name << " body " << i;
        }
    }
}

// gyro_off, Jolt's default: the world omega never changes, so E and |L|
// are kept to float's round-off (measured 1.000000000 both) while world L
// turns 2.720e-3 rad (ODE gyroscopic off and Bullet flags 0 read 2.7e-3: the
// same free-axis motion) and the body never flips.
TEST(RigidJolt, GyroOffKeepsTheInvariantsAndNeverFlips)
{
    BodyRun r = sbtest::probe_row("jolt", "gyro_off");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 1.0, 1e-9);    // measured 1.000000000
    EXPECT_NEAR(r.momentum_ratio, 1.0, 1e-9);  // measured 1.000000000
    EXPECT_NEAR(r.momentum_angle, 2.720e-3, 0.005e-3);  // measured 2.720e-3, the table's 2.7e-3
    EXPECT_LT(r.first_flip, 0);  // never within 10 s
}

// gyro_on: measured E 1.001811575, |L| 1.000921441, world L 4.003e-4 rad,
// first flip 5.791 s (closed form 5.789013). The scheme keeps |L| exactly
// in exact arithmetic (the same step in double reads |L| 1.000000000,
// E 0.999999917, flip 5.793): the 9.2e-4 is float round-off, a bias of
// ~1e-7 a step (at dt 1e-4 it is 9.6e-3: ten times the steps, ten times
// the drift). Tolerances: 2e-8 on the ratios allows a few float ulps of
// difference in the last step's rounding; 5e-3 s on the flip is two ulps
// of it against the closed form's 5.789 (measured 1.99e-3 late).
TEST(RigidJolt, GyroOnFlipsNearTheClosedFormsTime)
{
    BodyRun r = sbtest::probe_row("jolt", "gyro_on");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 1.001811575, 2e-8);
    EXPECT_NEAR(r.momentum_ratio, 1.000921441, 2e-8);
    EXPECT_NEAR(r.momentum_angle, 4.003e-4, 0.005e-4);  // the table's 4.0e-4 of every explicit gyroscopic term
    EXPECT_NEAR(r.first_flip, 5.791, 0.5e-3);             // measured 5.7910 (the step ends at whole ms)
    EXPECT_NEAR(r.first_flip, sbtest::kProbeFirstFlip, 5e-3);
}

// fast_spin (500 rad/s about the major axis, 0.5 about the minor): Jolt's
// mMaxAngularVelocity (47.1 rad/s by default) is lifted, so gyro_off keeps
// |omega| (measured 500.000250: float's 6e-8 relative of the start). gyro_on
// at 0.5 rad a step leaves the major axis: |L| kept to 2.05e-4 but E grows
// 1.500613-fold, the body ending about its intermediate axis (I = 2: E
// 3/2 of the major axis's at the same |L|, |omega| 750.15 rad/s).
TEST(RigidJolt, FastSpinIsNotCappedAndGyroOnLeavesTheMajorAxisAtLargeSteps)
{
    Scene scene("fast_spin");
    BodyRun off = sbtest::run_bodies(scene.s, "jolt", "gyro_off", 1e-3);
    ASSERT_EQ(off.status, SB_OK) << off.error;
    EXPECT_NEAR(norm3(off.end[0].omega), 500.00025, 1e-3);  // measured 500.000250; Jolt's cap would read 47.1
    BodyRun on = sbtest::run_bodies(scene.s, "jolt", "gyro_on", 1e-3);
    ASSERT_EQ(on.status, SB_OK) << on.error;
    EXPECT_NEAR(on.momentum_ratio, 1.0, 1e-3);    // measured 1.000205
    EXPECT_NEAR(on.energy_ratio, 1.5006, 2e-3);   // measured 1.500613: I3 / I2 = 1.5
    EXPECT_NEAR(norm3(on.end[0].omega), 750.15, 0.5);  // measured 750.153643
}

// pendulum_large (170 degrees, closed form 2 arcsin(k sn(K - w0 t, k))):
// over the first swing (to 1 s, the first pass through the bottom at
// K / w0 = 0.998886 s) theta's worst error is first order, measured
// 2.098e-3 rad at dt 1e-3 and 1.919e-4 (gyro_on 2.370e-4) at 1e-4; the
// first pass is 8.1e-5 s late at 1e-3, 2.5e-5 (gyro_on -1.2e-5) at 1e-4.
// Bounds: 1.5 times the measured error (the float round-off that makes
// gyro_off and gyro_on differ at 1e-4 is a quarter of it).
TEST(RigidJolt, PendulumFollowsTheClosedFormOverItsFirstSwing)
{
    const double quarter = exact_period() / 4;
    for (const char *m : {"gyro_off", "gyro_on"}) {
        PendulumRun coarse = pendulum(m, 1e-3, 1.0, 1.2);
        PendulumRun fine = pendulum(m, 1e-4, 1.0, 1.2);
        ASSERT_TRUE(coarse.error.empty() && fine.error.empty()) << coarse.error << fine.error;
        EXPECT_LT(coarse.early_theta_error, 3.2e-3) << m;  // measured 2.10e-3 / 2.11e-3
        EXPECT_LT(fine.early_theta_error, 3.6e-4) << m;    // measured 1.92e-4 / 2.37e-4
        EXPECT_GT(coarse.early_theta_error, 5 * fine.early_theta_error) << m;  // first order: ratio 10.9 / 8.9
        EXPECT_NEAR(coarse.first_pass, quarter, 1.2e-4) << m;  // measured 8.06e-5 / 7.73e-5 late
        EXPECT_NEAR(fine.first_pass, quarter, 4e-5) << m;      // measured 2.47e-5 / -1.22e-5
    }
}

// Over the whole 10 s the maximal-coordinate hinge loses energy at first
// order (the velocity solve projects out the radial velocity each step
// brings, ~(w h)^2 of the kinetic energy a step): E(10)/E(0) measured
// 0.822964 at dt 1e-3 and 0.984462 at 1e-4 (gyro_on 0.823435, 0.987796).
// Near the separatrix the period is sensitive to it: measured 3.313133 s at
// 1e-3 and 3.861258 s at 1e-4 against 4K/w0 = 3.995546 s. The bounds are
// the measured figures to 0.5 % (E) and 0.05 s (the period), the gap
// between gyro_off and gyro_on.
TEST(RigidJolt, PendulumLosesEnergyAtFirstOrderAndItsPeriodWithIt)
{
    for (const char *m : {"gyro_off", "gyro_on"}) {
        PendulumRun coarse = pendulum(m, 1e-3, 0.0);
        PendulumRun fine = pendulum(m, 1e-4, 0.0);
        ASSERT_TRUE(coarse.error.empty() && fine.error.empty()) << coarse.error << fine.error;
        EXPECT_NEAR(coarse.energy_ratio, 0.8232, 0.005) << m;
        EXPECT_NEAR(fine.energy_ratio, 0.9861, 0.005) << m;
        // first order: the loss ~ 11 times smaller at a tenth of the step (measured 11.4 / 14.5)
        EXPECT_GT(1 - coarse.energy_ratio, 8 * (1 - fine.energy_ratio)) << m;
        EXPECT_NEAR(coarse.period, 3.3135, 0.05) << m;
        EXPECT_NEAR(fine.period, 3.874, 0.05) << m;
        EXPECT_LT(fine.period, exact_period()) << m;  // energy lost: a smaller swing, a shorter period
    }
}

// hinge_chain (8 links) at dt 1e-3 over its 2 s with Jolt's solver
// defaults (10 velocity, 2 position steps, Baumgarte 0.2): the worst
// anchor gap measured 5.910e-4 m, the hinge axes stay parallel (planar
// motion about z: 0 rad), and the chain loses 3.320e-2 of M g l; at 1e-4
// the gap is 1.134e-5 m and the loss 4.970e-3 (4.941e-3 gyro_on). With 20
// position steps the gap falls to 1.375e-4 m, with none it is 9.404e-3 m.
// Bounds: the measured figures to 20 % (the two methods agree to 1 %).
TEST(RigidJolt, HingeChainDriftsAndLosesEnergyAsMeasured)
{
    for (const char *m : {"gyro_off", "gyro_on"}) {
        ChainRun c = chain(m, 1e-3);
        ASSERT_TRUE(c.error.empty()) << c.error;
        EXPECT_NEAR(c.worst.anchor_gap, 5.91e-4, 1.2e-4) << m;
        EXPECT_LT(c.worst.axis_angle, 1e-6) << m;  // float's round-off of a unit axis
        EXPECT_NEAR(c.energy_change, -3.32e-2, 0.66e-2) << m;
        ChainRun fine = chain(m, 1e-4);
        ASSERT_TRUE(fine.error.empty()) << fine.error;
        EXPECT_NEAR(fine.worst.anchor_gap, 1.134e-5, 0.23e-5) << m;
        EXPECT_NEAR(fine.energy_change, -4.96e-3, 1e-3) << m;
    }
    ChainRun stiff = chain("gyro_off", 1e-3, {{"position_steps", "20"}});
    ChainRun loose = chain("gyro_off", 1e-3, {{"position_steps", "0"}});
    ASSERT_TRUE(stiff.error.empty() && loose.error.empty()) << stiff.error << loose.error;
    EXPECT_NEAR(stiff.worst.anchor_gap, 1.375e-4, 0.28e-4);
    EXPECT_NEAR(loose.worst.anchor_gap, 9.404e-3, 1.9e-3);
}

// heavy_top (a ball joint at the origin, spin 100 rad/s: over Jolt's
// default cap of 47.1 rad/s) and double_pendulum run; the ball's anchor
// gap measured 1.19e-5 m (gyro_off) and 1.59e-5 m (gyro_on), the double
// pendulum's 2.57e-4 m. Without the gyroscopic term the top does not
// precess as a top: E(5)/E(0) 0.996366 and its |L| falls 0.997235 against
// 0.999040 and 0.998971 with it. Bounds: twice the measured gaps; E to
// 1e-3 of the measured.
TEST(RigidJolt, HeavyTopAndDoublePendulumRunWithSmallJointGaps)
{
    Scene top("heavy_top"), dp("double_pendulum");
    BodyRun off = sbtest::run_bodies(top.s, "jolt", "gyro_off", 1e-3);
    BodyRun on = sbtest::run_bodies(top.s, "jolt", "gyro_on", 1e-3);
    ASSERT_EQ(off.status, SB_OK) << off.error;
    ASSERT_EQ(on.status, SB_OK) << on.error;
    EXPECT_LT(off.worst_drift.anchor_gap, 2.4e-5);
    EXPECT_LT(on.worst_drift.anchor_gap, 3.2e-5);
    EXPECT_NEAR(off.energy_ratio, 0.996366, 1e-3);
    EXPECT_NEAR(on.energy_ratio, 0.999040, 1e-3);
    EXPECT_NEAR(norm3(on.end[0].omega), 99.81, 0.1);  // never capped at 47.1 (measured 99.814)
    for (const char *m : {"gyro_off", "gyro_on"}) {
        BodyRun r = sbtest::run_bodies(dp.s, "jolt", m, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << m << ": " << r.error;
        EXPECT_LT(r.worst_drift.anchor_gap, 5.2e-4) << m;  // measured 2.566e-4 / 2.552e-4
        EXPECT_LT(r.worst_drift.axis_angle, 1e-6) << m;
    }
}

// What the rigid-body methods cannot take is refused with
// SB_ERR_UNSUPPORTED and the reason; bad options with SB_ERR_INVALID.
TEST(RigidJolt, RefusesWhatItCannotExpressWithTheReason)
{
    const sb_engine &e = sbtest::engine("jolt");
    auto refusal = [&](const sb_scene &s, const char *method, std::vector<sb_option> options, std::string &why) {
        char err[512] = "";
        sb_instance *inst = nullptr;
        const sb_status st = e.create(&s, method, options.data(), options.size(), &inst, err, sizeof err);
        if (inst)
            e.destroy(inst);
        why = err;
        return st;
    };
    std::string why;
    for (const char *name : {"pendulum_large_2d", "hinge_chain_2d"}) {
        Scene s(name);
        EXPECT_EQ(refusal(s.s, "gyro_off", {}, why), SB_ERR_UNSUPPORTED) << name;
        EXPECT_EQ(why, "jolt: cannot express: dim2") << name;
    }
    Scene box("tumbling_box");
    EXPECT_EQ(refusal(box.s, "forces", {}, why), SB_ERR_UNSUPPORTED);
    EXPECT_NE(why.find("rigid_bodies"), std::string::npos) << why;
    EXPECT_EQ(refusal(box.s, "gyro_on", {{"velocity_steps", "0"}}, why), SB_ERR_INVALID);
    EXPECT_NE(why.find("velocity_steps"), std::string::npos) << why;
    EXPECT_EQ(refusal(box.s, "gyro_on", {{"erp", "0.2"}}, why), SB_ERR_INVALID);
    EXPECT_NE(why.find("unknown option \"erp\""), std::string::npos) << why;
    EXPECT_EQ(refusal(box.s, "gyro_sideways", {}, why), SB_ERR_INVALID);
    EXPECT_NE(why.find("gyro_off, gyro_on"), std::string::npos) << why;
    // bodies beside a particle
    sb_scene mixed = box.s;
    sb_particle p{};
    p.mass = 1;
    mixed.particle_count = 1;
    mixed.particles = &p;
    EXPECT_EQ(refusal(mixed, "gyro_off", {}, why), SB_ERR_UNSUPPORTED);
    EXPECT_NE(why.find("bodies and joints only"), std::string::npos) << why;
}

// Contact (issue 24): gyro_off and gyro_on collide (shim/jolt_bodies.cpp:
// a cone per contact point, sqrt(mu1 mu2) and max(e1, e2) combines on one
// mu and e, restitution at every speed, penetration slop and speculative
// distance 1e-3 m, Baumgarte 0.2, 10 velocity and 2 position steps, box
// convex radius 0, planes as a 2 km static slab), at dt 1e-3 as the
// tests above. Each figure measured for gyro_off / gyro_on.
namespace {

namespace contact = sbtest::contact;

const char *const kContactMethods[] = {"gyro_off", "gyro_on"};

// g (sin 30 - mu cos 30), the slide's closed form (2.356287 m/s^2 at mu 0.3).
double slide_acceleration(double mu) { return 9.81 * (std::sin(M_PI / 6) - mu * std::cos(M_PI / 6)); }

sb_status contact_create(const sb_scene &s, const char *method, std::string *why)
{
    const sb_engine &e = sbtest::engine("jolt");
    char err[512] = "";
    sb_instance *inst = nullptr;
    const sb_status st = e.create(&s, method, nullptr, 0, &inst, err, sizeof err);
    if (inst)
        e.destroy(inst);
    *why = err;
    return st;
}

}  // namespace

// The box slides down the 30 degree slope (mu 0.3) at the closed form's
// acceleration, from its speed at 0.2 s and 1 s. Measured 2.356362 /
// 2.356356 m/s^2 (+3.2e-5 / +2.9e-5 relative); the run's error against
// the closed form 1.31e-3 / 1.32e-3 m at 1 s, the path 3.7e-5 / 3.8e-5
// rad off the fall line.
TEST(RigidJolt, ABoxSlidesDownTheSlopeAtGTimesSinMinusMuCos)
{
    Scene s("incline_slide");
    const double a0 = slide_acceleration(0.3), *n = s.s.colliders[0].normal;
    for (const char *m : kContactMethods) {
        const auto run = contact::run(s.s, "jolt", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        EXPECT_NEAR(contact::acceleration(*run, 0.2, 1.0), a0, 1e-4 * a0) << m;  // 3x the worst measured, 3.2e-5
        ASSERT_TRUE(run->r.has_reference) << m;
        EXPECT_LT(run->r.max_pos, 3e-3) << m;  // measured 1.32e-3 m at most
        EXPECT_LT(contact::path_angle_from_fall_line(*run, s.s, n, run->r.sample_count - 1), 2e-4) << m;  // measured 3.8e-5 rad
    }
}

// The same slope turned 45 degrees about y: Jolt's friction is a cone per
// point, yet the box starts to spin about the plane's normal and slides
// too fast, its path bent. Measured at 1 s: a = 2.591063 / 2.570342 m/s^2
// (+10.0 % / +9.1 %), path angle 4.28e-2 / 1.31e-1 rad, omega . n = -0.144
// / -0.609 rad/s, where the straight slope keeps omega below 1e-4. The
// spin does not come from the slab's in-plane orientation (turned by 0,
// +-45 deg and 0.3 rad: a 2.56-2.60), the box's convex radius (0 to 0.05
// m: 2.54-2.60) or dt (1e-4: 2.603); more velocity steps make it larger
// (40: omega . n = -1.0 rad/s). It comes from the tangent frame: the same
// slope turned 90 degrees (n = (0, 0.866, -0.5), whose
// GetNormalizedPerpendicular is the fall line) slides at 2.356285 m/s^2
// with omega below 1e-5 (measured, PhysX 2.356292). Why (as read in
// ContactConstraintManager.cpp): each point's two tangent rows are solved
// with their own effective masses and then scaled back into the cone,
// point after point; with the rows oblique to the slide (here at about 45
// degrees) the corners' impulses no longer cancel about the normal, and a
// spinning box's corners slip sideways, so less of mu N opposes the slide.
// Recorded as the engine's behaviour.
TEST(RigidJolt, TheTurnedSlopeSpinsTheBoxAndBendsItsPath)
{
    Scene s("incline_slide_turned");
    const double a0 = slide_acceleration(0.3), *n = s.s.colliders[0].normal;
    for (const char *m : kContactMethods) {
        const auto run = contact::run(s.s, "jolt", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        const double a = contact::acceleration(*run, 0.2, 1.0);
        EXPECT_GT(a, 1.05 * a0) << m;  // measured +9.1 % to +10.0 %
        EXPECT_LT(a, 1.15 * a0) << m;
        const double angle = contact::path_angle_from_fall_line(*run, s.s, n, run->r.sample_count - 1);
        EXPECT_GT(angle, 1e-2) << m;  // measured 4.28e-2 and 1.31e-1 rad
        EXPECT_LT(angle, 0.3) << m;
        const double *w = contact::body(*run, run->r.sample_count - 1).omega;
        EXPECT_LT(w[0] * n[0] + w[1] * n[1] + w[2] * n[2], -0.05) << m;  // measured -0.144 / -0.609 rad/s
    }
    // incline_slide turned 90 degrees about y: the tangent rows along and
    // across the slide, the closed form again
    sbtest::Parsed quarter(R"({"name": "incline_slide_quarter", "dim": 3, "gravity": [0, -9.81, 0],
        "duration": 1.0, "samples": 201, "bodies": [{"mass": 1.0, "shape": {"type": "box",
        "half_extents": [0.1, 0.05, 0.1]}, "x": [0.0, 0.04330127018922194, -0.025],
        "q": [0.6830127018922193, -0.1830127018922193, 0.6830127018922193, -0.1830127018922193]}],
        "colliders": [{"type": "plane", "normal": [0.0, 0.8660254037844387, -0.5], "offset": 0.0}],
        "contact": {"restitution": 0.0, "friction": 0.3}})");
    ASSERT_EQ(quarter.error, "");
    const auto run = contact::run(quarter.s, "jolt", "gyro_off", 1e-3);
    ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
    EXPECT_NEAR(contact::acceleration(*run, 0.2, 1.0), a0, 1e-4 * a0);  // measured 2.356285 (-1e-6)
    EXPECT_LT(contact::length(contact::body(*run, run->r.sample_count - 1).omega), 1e-3);  // measured 1.2e-5 rad/s
}

// mu 0.8 holds the box on the 30 degree slope for 10 s, straight and
// turned. Measured creep 1.62e-5 m straight (the first steps' settling
// into the 1 mm slop), 9.3e-9 m turned; speed at 10 s 0 and 1.4e-10 m/s.
TEST(RigidJolt, FrictionHoldsTheBoxOnTheSlope)
{
    for (const char *name : {"incline_stick", "incline_stick_turned"}) {
        Scene s(name);
        for (const char *m : kContactMethods) {
            const auto run = contact::run(s.s, "jolt", m, 1e-3);
            ASSERT_EQ(run->r.status, SB_RUN_OK) << name << " " << m << ": " << run->r.detail;
            const sb_creep c = contact::creep(*run, s.s.colliders[0].normal);
            EXPECT_LT(c.distance, 5e-5) << name << " " << m;  // 3x the worst measured, 1.62e-5 m
            EXPECT_LT(c.speed, 1e-6) << name << " " << m;     // measured 1.4e-10 m/s at most
        }
    }
}

// A sphere rolls down the 30 degree slope (mu 0.5) at (5/7) g sin 30 =
// 3.503571 m/s^2. Measured 3.502125 / 3.502350 (-4.1e-4 / -3.5e-4
// relative); the run's error 4.10e-2 / 4.20e-2 m at 2 s.
TEST(RigidJolt, ASphereRollsAtFiveSeventhsOfGSinTheta)
{
    Scene s("rolling_sphere");
    const double a0 = 5.0 / 7.0 * 9.81 * 0.5;
    for (const char *m : kContactMethods) {
        const auto run = contact::run(s.s, "jolt", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        EXPECT_NEAR(contact::acceleration(*run, 0.2, 2.0), a0, 1e-3 * a0) << m;  // 2.4x the worst measured, 4.1e-4
        EXPECT_NEAR(run->r.max_pos, 4.15e-2, 4e-3) << m;                          // measured 4.10e-2 / 4.20e-2 m
    }
}

// A ball launched sliding at 2 m/s on flat ground (mu 0.2) stops slipping
// at t* = 2 v0 / (7 mu g) = 0.29125 s and rolls on at 5/7 v0 = 1.428571
// m/s. Sampled every 1 ms. Jolt's rolling keeps a slip of about 1e-3 m/s
// (measured 9.1e-4 at 1 s: the contact's float velocity solve), so the
// stop is read at 5e-3 m/s: 0.290 s under both methods (t* - 1.25 ms,
// a step and a quarter early: the slip passes 5e-3 m/s there); final speed 1.430585 / 1.430683
// m/s (+1.4e-3 / +1.5e-3).
TEST(RigidJolt, ASlidingBallStopsSlippingAtTStar)
{
    Scene s("sliding_to_rolling");
    const double v0 = 2.0, tstar = 2 * v0 / (7 * 0.2 * 9.81), *n = s.s.colliders[0].normal;
    for (const char *m : kContactMethods) {
        const auto run = contact::run(s.s, "jolt", m, 1e-3, 1001);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        const double t = contact::slip_stop_time(*run, n, 0.1, 5e-3);
        EXPECT_GE(t, tstar - 3e-3) << m;  // measured 0.290: 1.25 ms early
        EXPECT_LT(t, tstar + 1e-3) << m;
        EXPECT_NEAR(contact::length(contact::body(*run, run->r.sample_count - 1).v), 5.0 / 7.0 * v0, 3e-3 * v0) << m;  // measured +1.5e-3 at worst
    }
}

// Newton's cradle (e = 1, the striker at 1 m/s): the closed form sends the
// last ball off alone (0, 0, 0, 0, 1). Jolt's sequential impulses over
// the row's four contacts, 10 velocity steps, move every ball and bounce
// the striker back. Measured at 0.5 s: (-0.58846, 0.38195, 0.38804,
// 0.40923, 0.40923) under both methods; momentum 1 kept, energy 0.4888 J
// of 0.5 (e = 1 at every speed: little is lost, it is spread).
TEST(RigidJolt, NewtonsCradleMovesEveryBall)
{
    Scene s("newtons_cradle");
    const double expected[5] = {-0.58846, 0.38195, 0.38804, 0.40923, 0.40923};
    for (const char *m : kContactMethods) {
        const auto run = contact::run(s.s, "jolt", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        const std::vector<double> v = contact::outgoing_velocities(*run);
        ASSERT_EQ(v.size(), 5u);
        double momentum = 0;
        for (size_t i = 0; i < 5; ++i) {
            EXPECT_NEAR(v[i], expected[i], 1e-3) << m << " ball " << i;  // float: measured to 1e-5
            momentum += v[i];
        }
        EXPECT_NEAR(momentum, 1.0, 1e-4) << m;  // measured 1 to 1e-5
        double energy = 0;
        for (double u : v)
            energy += 0.5 * u * u;
        EXPECT_NEAR(energy, 0.4888, 1e-3) << m;  // measured 0.48884 J
    }
}

// Ten boxes stacked stand for 10 s: the top box drifts 1.34e-4 m (each
// contact settles into the 1 mm penetration slop).
TEST(RigidJolt, TenBoxesStackedStand)
{
    Scene s("box_stack");
    for (const char *m : kContactMethods) {
        const auto run = contact::run(s.s, "jolt", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        const sb_stand_judgement j = contact::stand(*run, s.s);
        EXPECT_EQ(j.stands, 1) << m;
        EXPECT_LT(j.drift, 5e-4) << m;  // measured 1.34e-4 m
    }
}

// The harmonic stacks at +20 % and +5 % fall (drift 0.268 / 0.268 m and
// 0.271 / 0.272 m in 3 s), at -20 % and -5 % stand (2.1e-5 and 2.5e-5 m):
// Jolt gets the 5 % pair right.
TEST(RigidJolt, HarmonicStacksFallAboveBalanceAndStandBelow)
{
    for (const char *m : kContactMethods) {
        for (const char *name : {"harmonic_stack_falls_20", "harmonic_stack_falls_5"}) {
            Scene s(name);
            const auto run = contact::run(s.s, "jolt", m, 1e-3);
            ASSERT_EQ(run->r.status, SB_RUN_OK) << name << " " << m << ": " << run->r.detail;
            EXPECT_EQ(contact::stand(*run, s.s).stands, 0) << name << " " << m;
        }
        for (const char *name : {"harmonic_stack_stands_20", "harmonic_stack_stands_5"}) {
            Scene s(name);
            const auto run = contact::run(s.s, "jolt", m, 1e-3);
            ASSERT_EQ(run->r.status, SB_RUN_OK) << name << " " << m << ": " << run->r.detail;
            const sb_stand_judgement j = contact::stand(*run, s.s);
            EXPECT_EQ(j.stands, 1) << name << " " << m;
            EXPECT_LT(j.drift, 2e-4) << name << " " << m;  // measured 2.5e-5 m at most
        }
    }
}

// A capsule (Jolt's, along y as the scene's) stands on the ground on its
// end: its centre stays at r + half_length = 0.3 m (lying, it would be at
// 0.1). Measured 0.3 - 3.1e-11 m after 0.5 s: the speculative contact
// holds it where it starts, touching.
TEST(RigidJolt, ACapsuleStandsAlongItsY)
{
    sbtest::Parsed p(R"({"name": "capsule_standing", "dim": 3, "gravity": [0, -9.81, 0], "duration": 0.5,
        "samples": 11, "bodies": [{"mass": 1, "shape": {"type": "capsule", "radius": 0.1, "half_length": 0.2},
        "x": [0, 0.3, 0]}], "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}],
        "contact": {"restitution": 0, "friction": 0.5}})");
    ASSERT_EQ(p.error, "");
    for (const char *m : kContactMethods) {
        const auto run = contact::run(p.s, "jolt", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        EXPECT_NEAR(contact::body(*run, run->r.sample_count - 1).x[1], 0.3, 1e-5) << m;  // measured 0.3 - 3.1e-11 m
    }
}

// What the contact scenes' methods refuse: a collider other than a plane
// (by the caps), particles beside bodies in a contact scene.
TEST(RigidJolt, RefusesColliderKindsAndParticlesBesideContactBodies)
{
    std::string why;
    Scene slope("incline_slide");
    sb_collider ball = slope.s.colliders[0];
    ball.type = SB_COLLIDER_SPHERE;
    ball.radius = 1.0;
    sb_scene with_ball = slope.s;
    with_ball.colliders = &ball;
    for (const char *m : kContactMethods) {
        EXPECT_EQ(contact_create(with_ball, m, &why), SB_ERR_UNSUPPORTED) << m;
        EXPECT_EQ(why, "jolt: cannot express: sphere_collider") << m;
        EXPECT_EQ(contact_create(slope.s, m, &why), SB_OK) << m << ": " << why;
    }
    Scene fall("free_fall");
    sb_scene mixed = slope.s;
    mixed.particle_count = fall.s.particle_count;
    mixed.particles = fall.s.particles;
    EXPECT_EQ(contact_create(mixed, "gyro_off", &why), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(why, "jolt: rigid bodies beside particles or springs: the rigid-body methods take bodies and joints only, and their contacts");
}

// threads=2 (a JobSystemThreadPool of one worker beside the caller) steps the same world: the pyramid of 55 boxes
// ends bit for bit where one thread leaves it (the solver's islands and
// their order do not depend on the threads), and threads outside 1..64 are
// refused.
TEST(RigidJolt, TwoThreadsStepThePyramidBitForBitAsOne)
{
    Scene s("pyramid_10");
    s.s.duration = 1.0;
    sbtest::Run one(s.s, "gyro_off", 1.0 / 60, 0.0, 2, "jolt", {{"threads", "1"}});
    sbtest::Run two(s.s, "gyro_off", 1.0 / 60, 0.0, 2, "jolt", {{"threads", "2"}});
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
    sbtest::Run none(s.s, "gyro_off", 1.0 / 60, 0.0, 2, "jolt", {{"threads", "0"}});
    EXPECT_EQ(none.r.status, SB_RUN_FAILED);
    EXPECT_STREQ(none.r.detail, "create failed: jolt: option threads: expected an integer in [1, 64], got \"0\"");
}
