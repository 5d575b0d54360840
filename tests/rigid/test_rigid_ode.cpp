// ode's rigid bodies and joints through its adapter (issue 23), and their
// contacts (issue 24).
#include "contact_checks.h"
#include "rigid_checks.h"

extern "C" {
#include "stepbench/elliptic.h"
#include "stepbench/quaternion.h"
}

#include <cstdio>

namespace {

const char *const kMethods[] = {"gyro_implicit", "gyro_off", "quick_gyro_implicit"};

// One instance of `scene` on ode's `method`, stepped by hand with the
// bodies read back after every step.
struct Stepped {
    const sb_engine &e = sbtest::engine("ode");
    const sb_scene &scene;
    sb_instance *inst = nullptr;
    sb_status status = SB_ERR_INTERNAL;
    std::string error;
    std::vector<sb_body_state> now;
    Stepped(const sb_scene &s, const char *method, std::vector<sb_option> options = {}) : scene(s), now(s.body_count)
    {
        char err[512] = "";
        status = e.create(&scene, method, options.data(), options.size(), &inst, err, sizeof err);
        error = err;
        if (status == SB_OK)
            e.read_bodies(inst, now.data());
    }
    bool step(double h)
    {
        char err[512] = "";
        status = e.step(inst, h, err, sizeof err);
        error = err;
        e.read_bodies(inst, now.data());
        return status == SB_OK;
    }
    ~Stepped()
    {
        if (inst)
            e.destroy(inst);
    }
};

std::string refusal(const sb_scene &scene, const char *method, sb_status *status, std::vector<sb_option> options = {})
{
    const sb_engine &e = sbtest::engine("ode");
    sb_instance *inst = nullptr;
    char err[512] = "";
    *status = e.create(&scene, method, options.data(), options.size(), &inst, err, sizeof err);
    if (inst)
        e.destroy(inst);
    return err;
}

TEST(RigidOde, MethodsNameTheirGyroscopicSettingAndClaimBodiesAndJoints)
{
    const sb_engine &e = sbtest::engine("ode");
    ASSERT_NE(e.read_bodies, nullptr);
    // issue 24 added the contacts: planes, body pairs, friction, restitution
    const uint64_t caps = SB_CAP_DIM3 | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS | SB_CAP_PLANE |
                          SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION |
                          SB_CAP_RESTITUTION;
    int found = 0;
    for (uint32_t i = 0; i < e.method_count; ++i) {
        const sb_method &m = e.methods[i];
        const std::string name = m.name, description = m.description;
        const bool rigid = (m.capabilities & SB_CAP_RIGID_BODIES) != 0;
        if (name == "forces" || name == "dball") {
            EXPECT_FALSE(rigid) << name;  // particle methods stay as they were
            continue;
        }
        ++found;
        EXPECT_EQ(m.capabilities, caps) << name;  // 3-D only: ODE's bodies are 3-D here
        EXPECT_EQ(m.order, 1) << name;            // symplectic Euler
        // every default that changes the answer is in the one line
        for (const char *said : {"gyroscopic term", "erp=0.2", "cfm=1e-10", "sleeping off", "damping 0", "no speed cap"})
            EXPECT_NE(description.find(said), std::string::npos) << name << ": " << said;
        EXPECT_NE(description.find(name == "gyro_off" ? "off" : "implicit"), std::string::npos) << name;
        if (name == "quick_gyro_implicit") {
            EXPECT_NE(description.find("iterations=20"), std::string::npos);
        }
    }
    EXPECT_EQ(found, 3);
    EXPECT_EQ(e.capabilities & caps, caps);
}

TEST(RigidOde, GyroImplicitIsOdesDefaultProbeRow)
{
    // The issue's "ODE default" row, 0.997646 / 1.001166 / 2.7e-4 rad /
    // 5.794 s, to the digits the table gives (measured 0.997646162,
    // 1.001166199, 2.712e-4, 5.794). Lacoursiere's implicit term loses E
    // and gains |L| like MuJoCo implicit and Bullet's body-implicit step,
    // but not to their digits (0.997695 / 0.998847): another linearisation.
    sbtest::BodyRun r = sbtest::probe_row("ode", "gyro_implicit");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 0.997646, 5e-7);
    EXPECT_NEAR(r.momentum_ratio, 1.001166, 5e-7);
    EXPECT_NEAR(r.momentum_angle, 2.7e-4, 0.05e-4);
    EXPECT_NEAR(r.first_flip, 5.794, 5e-4);
    // the gyroscopic term on: the body flips within its measured error of
    // the closed form's 5.789013 s (measured +4.99 ms; 6 ms allows the step)
    EXPECT_NEAR(r.first_flip, sbtest::kProbeFirstFlip, 6e-3);
    EXPECT_GT(std::fabs(r.energy_ratio - 0.997694718), 4e-5);  // not MuJoCo implicit's figure
}

TEST(RigidOde, GyroOffKeepsEAndLExactlyAndNeverFlips)
{
    // The issue's "ODE gyroscopic off" row: 1.000000 / 1.000000 / 2.7e-3 rad
    // / never. Without w x I w the world omega stays what it was, so E and |L|
    // are kept to round-off (measured |1 - ratio| ~1e-15; 1e-12 leaves room)
    // while the world L turns with the body and it never flips in 10 s.
    sbtest::BodyRun r = sbtest::probe_row("ode", "gyro_off");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 1.0, 1e-12);
    EXPECT_NEAR(r.momentum_ratio, 1.0, 1e-12);
    EXPECT_NEAR(r.momentum_angle, 2.7e-3, 0.05e-3);  // measured 2.721e-3
    EXPECT_EQ(r.first_flip, -1.0);                   // never flips
    // the world omega is constant to round-off: the start's, 10 s later
    for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(r.end[0].omega[d], r.start[0].omega[d], 1e-12) << d;
}

TEST(RigidOde, QuickStepOnAFreeBodyIsTheStep)
{
    // a free body has no constraint rows, so dWorldQuickStep's SOR has
    // nothing to iterate and both steps integrate alike: the same row
    // (measured bit-identical; 1e-14 allows another order of sums)
    sbtest::BodyRun q = sbtest::probe_row("ode", "quick_gyro_implicit");
    sbtest::BodyRun s = sbtest::probe_row("ode", "gyro_implicit");
    ASSERT_EQ(q.status, SB_OK) << q.error;
    EXPECT_NEAR(q.energy_ratio, s.energy_ratio, 1e-14);
    EXPECT_NEAR(q.momentum_ratio, s.momentum_ratio, 1e-14);
    EXPECT_EQ(q.first_flip, s.first_flip);
}

TEST(RigidOde, ReadBackStartsAtTheSceneInItsFrames)
{
    // q of the scene's body frame, world omega, the centre of mass and its
    // velocity: what dBodyGet* hold. ODE normalises q on the way in, so
    // the start agrees to a few ulp (1e-15; measured <= 2.2e-16).
    for (const char *name : {"tumbling_box", "heavy_top", "hinge_chain", "double_pendulum", "pendulum_large",
                             "symmetric_top_free", "fast_spin"}) {
        sbtest::Scene scene(name);
        for (const char *m : kMethods) {
            Stepped run(scene.s, m);
            ASSERT_EQ(run.status, SB_OK) << name << " " << m << ": " << run.error;
            for (size_t i = 0; i < scene.s.body_count; ++i) {
                const sb_body &b = scene.s.bodies[i];
                const sb_body_state &st = run.now[i];
                for (int d = 0; d < 3; ++d) {
                    EXPECT_NEAR(st.x[d], b.x[d], 1e-15) << name << " " << i;
                    EXPECT_NEAR(st.v[d], b.v[d], 1e-15) << name << " " << i;
                    EXPECT_NEAR(st.omega[d], b.omega[d], 1e-15 * std::fmax(1.0, std::fabs(b.omega[d]))) << name;
                }
                for (int d = 0; d < 4; ++d)
                    EXPECT_NEAR(st.q[d], b.q[d], 1e-15) << name << " " << i;
            }
        }
    }
}

TEST(RigidOde, ATurnedInertiaFrameGivesTheSameMotion)
{
    // The probe's box given by its tensor in a body frame turned 30 degrees
    // about x from the principal one, and q turning it back: the principal
    // axes are where they were, so the adapter's I_body = R diag(I) R^T must
    // give the same motion. Measured: E, |L| ratios equal to 3e-15, the flip
    // on the same step; 1e-12 is round-off of the frame changes over 1e4 steps.
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    const double yy = 2 * c * c + 3 * s * s, zz = 2 * s * s + 3 * c * c, yz = c * s * (2 - 3);
    char turned[640];
    std::snprintf(turned, sizeof turned,
                  R"({"duration": 10, "gravity": [0, 0, 0], "bodies": [{"mass": 1,
                      "inertia": {"tensor": [[1, 0, 0], [0, %.17g, %.17g], [0, %.17g, %.17g]]},
                      "q": [%.17g, %.17g, 0, 0], "x": [0, 0, 0], "omega": [0.01, 2, 0]}]})",
                  yy, yz, yz, zz, std::cos(-M_PI / 12), std::sin(-M_PI / 12));
    sbtest::Parsed p(turned);
    ASSERT_EQ(p.error, "");
    for (const char *m : {"gyro_implicit", "gyro_off"}) {
        sbtest::BodyRun plain = sbtest::probe_row("ode", m);
        sbtest::BodyRun other = sbtest::run_bodies(p.s, "ode", m, 1e-3, 10000);
        ASSERT_EQ(other.status, SB_OK) << other.error;
        EXPECT_NEAR(other.energy_ratio, plain.energy_ratio, 1e-12) << m;
        EXPECT_NEAR(other.momentum_ratio, plain.momentum_ratio, 1e-12) << m;
        EXPECT_NEAR(other.momentum_angle, plain.momentum_angle, 1e-9) << m;
        EXPECT_EQ(other.first_flip, plain.first_flip) << m;
        for (int d = 0; d < 4; ++d)
            EXPECT_NEAR(other.start[0].q[d], p.s.bodies[0].q[d], 1e-15) << m;  // the scene's body frame
    }
}

TEST(RigidOde, FastSpinIsNotCapped)
{
    // 500 rad/s about the major axis for 2 s: ODE's angular-speed cap is
    // lifted (dInfinity), so |omega| stays 500 (measured 500.000045 with the
    // implicit term, 500.00025 without: the 0.5 rad/s wobble about x is
    // kept); a cap would pull it far below. 1e-3 relative covers both.
    sbtest::Scene scene("fast_spin");
    for (const char *m : kMethods) {
        sbtest::BodyRun r = sbtest::run_bodies(scene.s, "ode", m, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << m << ": " << r.error;
        const double *w = r.end[0].omega;
        EXPECT_NEAR(std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), 500.00025, 0.5) << m;
        EXPECT_NEAR(r.energy_ratio, 1.0, 1e-6) << m;  // measured 1 - 1.5e-7 (implicit), 1 (off)
    }
}

// theta of the pendulum's centre of mass from straight down, about +z.
double pendulum_angle(const sb_body_state &s) { return std::atan2(s.x[0], -s.x[1]); }

struct PendulumError {
    double theta = 0;   // max |theta - theta_closed| over the run (rad)
    double period = 0;  // measured period - 4 K / w0 (s)
};

// pendulum_large (a 1 m rod hinged at its end about z, from 170 degrees)
// against theta(t) = 2 arcsin(k sn(K - w0 t, k)), k = sin(theta0 / 2),
// w0^2 = m g d / I_pivot; the period from the second turning point
// (omega_z from + to -, interpolated).
PendulumError pendulum_error(const char *method, double dt)
{
    sbtest::Scene scene("pendulum_large");
    const sb_body &b = scene.s.bodies[0];
    const double d = std::hypot(b.x[0], b.x[1]), g = 9.81;
    const double w0 = std::sqrt(b.mass * g * d / (b.inertia[2] + b.mass * d * d));
    const double theta0 = pendulum_angle({{b.x[0], b.x[1], b.x[2]}, {1, 0, 0, 0}, {0, 0, 0}, {0, 0, 0}});
    const double k = std::sin(theta0 / 2), m = k * k, K = sb_elliptic_k(m), period = 4 * K / w0;
    Stepped run(scene.s, method);
    PendulumError out;
    const long steps = std::lround(scene.s.duration / dt);
    double before = run.now[0].omega[2];
    int turns = 0;
    for (long n = 1; n <= steps && run.step(dt); ++n) {
        const double t = n * dt;
        double sn, cn, dn;
        sb_jacobi(K - w0 * t, m, &sn, &cn, &dn);
        const double closed = 2 * std::asin(k * sn);
        double diff = std::fabs(pendulum_angle(run.now[0]) - closed);
        diff = std::fmin(diff, 2 * M_PI - diff);
        out.theta = std::fmax(out.theta, diff);
        const double w = run.now[0].omega[2];
        if (before != 0 && (before < 0) != (w < 0) && ++turns == 2)
            out.period = t - dt * w / (w - before) - period;
        before = w;
    }
    EXPECT_EQ(run.status, SB_OK) << run.error;
    EXPECT_EQ(turns >= 2, true) << method;
    return out;
}

TEST(RigidOde, PendulumLargeFollowsTheClosedForm)
{
    // Maximal coordinates: the hinge is held by the LCP with ERP 0.2, and
    // the angle converges to the closed form at first order (symplectic
    // Euler) once the step is small. Measured over 10 s (2.5 periods of
    // 3.99 s), max |theta error| and the period's error:
    //   dt 2e-3: 0.489 rad, -1.26e-2 s     dt 1e-3: 6.57e-2 rad, -1.55e-3 s
    //   dt 5e-4: 9.40e-3 rad, -1.77e-4 s   dt 2.5e-4: 1.82e-3 rad, -1.78e-5 s
    //   dt 1e-4: 4.23e-4 rad, -3.0e-7 s    dt 5e-5: 1.93e-4 rad, +1.4e-7 s
    // (from 170 degrees the pendulum lingers near the top, where a small
    // error in energy moves the phase a lot: the error falls faster than h
    // until dt ~1e-4). The same figures for every method to 4 digits: one
    // body on one hinge, the gyroscopic term acts about the hinge's axis
    // alone where w x I w = 0.
    const PendulumError fine = pendulum_error("gyro_implicit", 1e-4), finer = pendulum_error("gyro_implicit", 5e-5);
    EXPECT_LT(fine.theta, 1.5 * 4.23e-4);             // 1.5x the measured
    EXPECT_LT(std::fabs(fine.period), 1e-6);          // measured -3.0e-7 s of 3.99 s
    EXPECT_NEAR(fine.theta / finer.theta, 2.0, 0.4);  // first order: measured 2.19
    for (const char *m : {"gyro_off", "quick_gyro_implicit"}) {
        const PendulumError e = pendulum_error(m, 1e-4);
        EXPECT_NEAR(e.theta, fine.theta, 1e-3 * fine.theta) << m;  // measured equal to 4 digits
        EXPECT_LT(std::fabs(e.period), 1e-6) << m;
    }
    const PendulumError coarse = pendulum_error("gyro_implicit", 1e-3);
    EXPECT_LT(coarse.theta, 1.5 * 6.57e-2);  // the dt of the probes: 1.5x the measured
}

struct TopRun {
    double tilt = 0;           // max |angle of the symmetry axis from +z - 30 degrees| (rad)
    double lz = NAN, e = NAN;  // L_z about the pivot and E, end over start
    double gap = 0;            // worst anchor gap (m)
};

// heavy_top for its 5 s at dt: in steady precession the symmetry axis
// (body z) keeps its 30-degree tilt from the vertical, and L_z about the
// pivot and E are constants of the motion.
TopRun top_run(const char *method, double dt)
{
    sbtest::Scene scene("heavy_top");
    Stepped run(scene.s, method);
    TopRun out;
    EXPECT_EQ(run.status, SB_OK) << run.error;
    const std::vector<sb_body_state> start = run.now;
    const double ez[3] = {0, 0, 1};
    for (long n = 0; n < std::lround(scene.s.duration / dt) && run.step(dt); ++n) {
        double axis[3];
        sb_quat_rotate(run.now[0].q, ez, axis);
        out.tilt = std::fmax(out.tilt, std::fabs(std::acos(axis[2]) - M_PI / 6));
        out.gap = std::fmax(out.gap, sb_bodies_joint_drift(&scene.s, run.now.data()).anchor_gap);
    }
    double L0[3], L1[3];
    sb_bodies_angular_momentum(&scene.s, start.data(), L0);
    sb_bodies_angular_momentum(&scene.s, run.now.data(), L1);
    out.lz = L1[2] / L0[2];
    out.e = sb_bodies_energy(&scene.s, run.now.data()) / sb_bodies_energy(&scene.s, start.data());
    return out;
}

TEST(RigidOde, HeavyTopPrecessesOnlyWithTheGyroscopicTerm)
{
    // Measured over 5 s (tilt error rad, L_z ratio, E ratio, anchor gap m):
    //   gyro_implicit dt 1e-3: 0.398, 1.0947, 1.00213, 1.5e-4 (the top rises)
    //   gyro_implicit dt 1e-4: 0.0257, 1.0114, 1.00012, 3.4e-7 (converging)
    //   gyro_off      dt 1e-3: 0.0206, 0.99734, 0.99999, 3.3e-5
    //   gyro_off      dt 1e-4: 0.0206, 0.99784, 1.00000, 3.4e-7 (not converging:
    //     without w x I w the equations are not the top's)
    // quick_gyro_implicit equals gyro_implicit to the digits printed.
    const TopRun fine = top_run("gyro_implicit", 1e-4), coarse = top_run("gyro_implicit", 1e-3);
    EXPECT_LT(fine.tilt, 1.5 * 0.0257);              // 1.5x the measured
    EXPECT_NEAR(fine.lz, 1.0, 1.5 * 0.0114);
    EXPECT_NEAR(fine.e, 1.0, 1.5 * 1.2e-4);
    EXPECT_LT(fine.gap, 1.5 * 3.4e-7);
    EXPECT_NEAR((coarse.lz - 1) / (fine.lz - 1), 8.3, 2.0);  // first order: measured 8.3
    EXPECT_LT(coarse.tilt, 1.5 * 0.398);
    const TopRun off = top_run("gyro_off", 1e-4), off_coarse = top_run("gyro_off", 1e-3);
    EXPECT_NEAR(off.tilt, 0.0206, 0.002);                    // the model's error, not the step's
    EXPECT_NEAR(off.tilt, off_coarse.tilt, 0.002);
    EXPECT_GT(1 - off.lz, 0.5 * (1 - off_coarse.lz));        // measured 2.2e-3 and 2.7e-3
    const TopRun quick = top_run("quick_gyro_implicit", 1e-3);
    EXPECT_NEAR(quick.lz, coarse.lz, 1e-6);
    EXPECT_NEAR(quick.tilt, coarse.tilt, 1e-6);
}

// A jointed scene at dt for its duration: the worst joint drift, and the
// energy's largest change over the run relative to `scale` (J).
struct JointedRun {
    sb_joint_drift drift{0, 0};
    double energy_change = 0;  // max |E(t) - E(0)| / scale
    double end_change = 0;     // (E(end) - E(0)) / scale
};

JointedRun jointed(const char *scene_name, const char *method, double dt, double scale,
                   std::vector<sb_option> options = {})
{
    sbtest::Scene scene(scene_name);
    Stepped run(scene.s, method, options);
    JointedRun out;
    EXPECT_EQ(run.status, SB_OK) << run.error;
    if (run.status != SB_OK)
        return out;
    const double e0 = sb_bodies_energy(&scene.s, run.now.data());
    const long steps = std::lround(scene.s.duration / dt);
    for (long n = 1; n <= steps && run.step(dt); ++n) {
        const sb_joint_drift d = sb_bodies_joint_drift(&scene.s, run.now.data());
        out.drift.anchor_gap = std::fmax(out.drift.anchor_gap, d.anchor_gap);
        out.drift.axis_angle = std::fmax(out.drift.axis_angle, d.axis_angle);
        out.end_change = (sb_bodies_energy(&scene.s, run.now.data()) - e0) / scale;
        out.energy_change = std::fmax(out.energy_change, std::fabs(out.end_change));
    }
    EXPECT_EQ(run.status, SB_OK) << run.error;
    return out;
}

TEST(RigidOde, HingeChainDriftAndEnergyAreMeasured)
{
    // 8 links of 0.25 m and 0.1 kg released horizontal at rest (E0 = 0), 2 s
    // at dt 1e-3. The energy change is given relative to the potential the
    // chain would give up hanging straight down, m g sum(y) = 7.848 J.
    // Measured (max anchor gap m, max |dE|, dE at 2 s):
    //   gyro_implicit, gyro_off: 1.343e-3, 6.665e-3, -4.30e-3 (identical: the
    //     links turn about z alone, where the gyroscopic term is zero)
    //   quick_gyro_implicit:     1.330e-3, 7.474e-3, -4.74e-3
    //   erp=0.8: 3.85e-4, 1.27e-3;  erp=0.05: 3.13e-3, 2.34e-2
    //   quickstep iterations=5: 1.360e-3, 1.60e-2; iterations=100: 1.343e-3, 6.668e-3
    // The hinge axes stay along z exactly (planar motion): measured 0.
    // Bounds 1.5x the measured.
    const double scale = 0.1 * 9.81 * (0.125 + 0.375 + 0.625 + 0.875 + 1.125 + 1.375 + 1.625 + 1.875);
    struct Expect { const char *method; double gap, de; };
    for (const Expect &x : {Expect{"gyro_implicit", 1.343e-3, 6.665e-3}, Expect{"gyro_off", 1.343e-3, 6.665e-3},
                            Expect{"quick_gyro_implicit", 1.330e-3, 7.474e-3}}) {
        const JointedRun r = jointed("hinge_chain", x.method, 1e-3, scale);
        EXPECT_LT(r.drift.anchor_gap, 1.5 * x.gap) << x.method;
        EXPECT_GT(r.drift.anchor_gap, x.gap / 1.5) << x.method;  // maximal coordinates: a drift that is there
        EXPECT_LT(r.drift.axis_angle, 1e-12) << x.method;
        EXPECT_LT(r.energy_change, 1.5 * x.de) << x.method;
    }
    // ERP pulls the anchors back harder: the gap shrinks as it grows
    const JointedRun stiff = jointed("hinge_chain", "gyro_implicit", 1e-3, scale, {{"erp", "0.8"}});
    const JointedRun loose = jointed("hinge_chain", "gyro_implicit", 1e-3, scale, {{"erp", "0.05"}});
    EXPECT_LT(stiff.drift.anchor_gap, 1.5 * 3.85e-4);
    EXPECT_GT(loose.drift.anchor_gap, 3.13e-3 / 1.5);
    EXPECT_LT(stiff.energy_change, 1.5 * 1.27e-3);
    // quickstep's iterations: with 100 it is the direct solve to 1 % (gap)
    const JointedRun many = jointed("hinge_chain", "quick_gyro_implicit", 1e-3, scale, {{"iterations", "100"}});
    const JointedRun few = jointed("hinge_chain", "quick_gyro_implicit", 1e-3, scale, {{"iterations", "5"}});
    EXPECT_NEAR(many.drift.anchor_gap, 1.343e-3, 0.01 * 1.343e-3);
    EXPECT_GT(few.energy_change, 1.5 * 7.474e-3);  // measured 1.60e-2: fewer sweeps, worse energy
}

TEST(RigidOde, DoublePendulumDriftIsMeasured)
{
    // Two links on hinges about z, 1e-3 for the scene's duration. Measured:
    // max anchor gap 3.565e-4 m, max |dE| 0.04345 J (0.22 % of the 19.62 J
    // the hanging pendulum gives up) for every method (one plane, no
    // gyroscopic term; quickstep to 4 digits). Bounds 1.5x.
    for (const char *m : kMethods) {
        const JointedRun r = jointed("double_pendulum", m, 1e-3, 1.0);
        EXPECT_LT(r.drift.anchor_gap, 1.5 * 3.565e-4) << m;
        EXPECT_LT(r.drift.axis_angle, 1e-12) << m;
        EXPECT_LT(r.energy_change, 1.5 * 0.04345) << m;
    }
}

TEST(RigidOde, RefusesWhatItCannotExpressWithTheReason)
{
    sb_status st;
    // 2-D scenes: ODE's bodies are 3-D here (the caps say so too)
    sbtest::Scene flat("pendulum_large_2d");
    EXPECT_EQ(refusal(flat.s, "gyro_implicit", &st), "method gyro_implicit is 3-D (ODE's bodies turn in 3-D here): a 2-D scene is skipped");
    EXPECT_EQ(st, SB_ERR_UNSUPPORTED);
    // the particle methods have no bodies
    sbtest::Scene box("tumbling_box");
    EXPECT_EQ(refusal(box.s, "forces", &st),
              "method forces has no rigid bodies (gyro_implicit, gyro_off and quick_gyro_implicit step them)");
    EXPECT_EQ(st, SB_ERR_UNSUPPORTED);
    // bodies beside particles
    sbtest::Parsed mixed(R"({"duration": 1, "particles": [{"x": [0, 1, 0], "mass": 1}],
                            "bodies": [{"mass": 1, "inertia": [1, 1, 1], "x": [0, 0, 0]}]})");
    ASSERT_EQ(mixed.error, "");
    EXPECT_EQ(refusal(mixed.s, "gyro_off", &st),
              "method gyro_off steps rigid bodies alone: the scene also has 1 particles, 0 springs, 0 colliders");
    EXPECT_EQ(st, SB_ERR_UNSUPPORTED);
    // springs on particles: not these methods' (forces and dball have them)
    sbtest::Scene springs("spring_oscillator");
    EXPECT_EQ(refusal(springs.s, "gyro_implicit", &st),
              "method gyro_implicit cannot express springs (it steps rigid bodies and joints; forces and dball step "
              "particle scenes)");
    EXPECT_EQ(st, SB_ERR_UNSUPPORTED);
    // options: bad values and names, one line each
    EXPECT_EQ(refusal(box.s, "gyro_implicit", &st, {{"erp", "1.5"}}), "option erp: expected a number in (0, 1], got \"1.5\"");
    EXPECT_EQ(st, SB_ERR_INVALID);
    EXPECT_EQ(refusal(box.s, "gyro_implicit", &st, {{"cfm", "-1"}}), "option cfm: expected a finite number > 0, got \"-1\"");
    EXPECT_EQ(st, SB_ERR_INVALID);
    EXPECT_EQ(refusal(box.s, "gyro_off", &st, {{"iterations", "5"}}),
              "method gyro_off has no option \"iterations\" (options: erp, cfm)");
    EXPECT_EQ(st, SB_ERR_INVALID);
    EXPECT_EQ(refusal(box.s, "quick_gyro_implicit", &st, {{"iterations", "0"}}),
              "option iterations: expected an integer in [1, 1000000], got \"0\"");
    EXPECT_EQ(st, SB_ERR_INVALID);
    // the options taken
    EXPECT_EQ(refusal(box.s, "quick_gyro_implicit", &st, {{"iterations", "7"}, {"erp", "1"}, {"cfm", "1e-5"}}), "");
    EXPECT_EQ(st, SB_OK);
}

// ---- contacts (issue 24) ----------------------------------------------------
// Every contact scene at dt 1e-3 s (the probes' step), on all three methods:
// gyro_implicit and gyro_off step with dWorldStep (Dantzig LCP), quick_gyro_implicit
// with dWorldQuickStep (projected SOR, 20 iterations).

using sbtest::contact::acceleration;
using sbtest::contact::body;

const double kG = 9.81, kDt = 1e-3;

TEST(RigidOde, ContactMethodsStateTheirContactSettings)
{
    const sb_engine &e = sbtest::engine("ode");
    for (const char *m : kMethods) {
        const sb_method *method = nullptr;
        for (uint32_t i = 0; i < e.method_count; ++i)
            if (std::string(e.methods[i].name) == m)
                method = &e.methods[i];
        ASSERT_NE(method, nullptr) << m;
        const std::string d = method->description;
        for (const char *said : {"pyramid friction", "dContactApprox1", "dPlaneSpace", "bounce_vel=0",
                                 "world's erp/cfm", "max correcting vel inf", "surface layer 0", "no CCD"})
            EXPECT_NE(d.find(said), std::string::npos) << m << ": " << said;
    }
}

TEST(RigidOde, BoxSlidesDownTheSlopeAtTheCoulombAcceleration)
{
    // incline_slide: a box on a 30 degree slope, mu 0.3. The slope's normal
    // (0.5, 0.866, 0) has z = 0, so ODE's first friction direction
    // dPlaneSpace(n) = (-0.866, 0.5, 0) is the fall line itself: the pyramid
    // acts as the cone and the box slides at a = g (sin 30 - mu cos 30) =
    // 2.356287 m/s^2. Measured from 0.25 s to 1 s: the closed form to
    // 3.6e-15 (relative) on dWorldStep, 1.4e-10 on dWorldQuickStep (its SOR
    // stops short of the exact friction); 1e-9 bounds both. The position
    // error against the closed form is symplectic Euler's a h t / 2 =
    // 1.178e-3 m at 1 s (measured 1.1781e-3): within 2 % of that term. The
    // path keeps to the fall line (measured 0 rad; 1e-6 allows round-off).
    sbtest::Scene scene("incline_slide");
    const double a_closed = kG * (0.5 - 0.3 * std::sqrt(3.0) / 2);
    for (const char *m : kMethods) {
        auto r = sbtest::contact::run(scene.s, "ode", m, kDt);
        const double a = acceleration(*r, 0.25, 1.0);
        EXPECT_NEAR(a / a_closed, 1.0, 1e-9) << m;
        ASSERT_TRUE(r->r.has_reference) << m;
        EXPECT_NEAR(r->r.max_pos, a_closed * kDt * 1.0 / 2, 0.02 * a_closed * kDt / 2) << m;
        const double *n = scene.s.colliders[0].normal;
        EXPECT_LT(sbtest::contact::path_angle_from_fall_line(*r, scene.s, n, r->r.sample_count - 1), 1e-6) << m;
    }
}

// ODE's friction pyramid on a plane of normal n: two rows along
// p = dPlaneSpace(n) and q = n x p (for |n_z| <= 1/sqrt 2, p = (-n_y, n_x, 0)
// / |(n_x, n_y)|), each bounded by mu N on its own. Sliding with the slip
// u having u.p and u.q of fixed signs, both rows are at their bounds, so
// the friction is -mu N (sgn(u.p) p + sgn(u.q) q), constant, and the box
// accelerates at the constant a = g_t - mu g_n (sgn p + sgn q) from rest
// (u along g_t at the start): a straight path at a fixed angle to the fall
// line, with |friction| = sqrt 2 mu N.
void pyramid_slide(const double n[3], double mu, double a_out[3])
{
    const double g[3] = {0, -kG, 0};
    const double gn = g[0] * n[0] + g[1] * n[1] + g[2] * n[2];
    const double l = std::hypot(n[0], n[1]);
    const double p[3] = {-n[1] / l, n[0] / l, 0};
    const double q[3] = {n[1] * p[2] - n[2] * p[1], n[2] * p[0] - n[0] * p[2], n[0] * p[1] - n[1] * p[0]};
    double gt[3];
    for (int c = 0; c < 3; ++c)
        gt[c] = g[c] - gn * n[c];
    const double sp = gt[0] * p[0] + gt[1] * p[1] + gt[2] * p[2] > 0 ? 1 : -1;
    const double sq = gt[0] * q[0] + gt[1] * q[1] + gt[2] * q[2] > 0 ? 1 : -1;
    for (int c = 0; c < 3; ++c)
        a_out[c] = gt[c] + mu * gn * (sp * p[c] + sq * q[c]);  // gn < 0: against the slip
}

TEST(RigidOde, OnTheTurnedSlopeThePyramidSlowsTheSlideAndBendsItsPath)
{
    // incline_slide_turned: the same slope turned 45 degrees about y, normal
    // (0.354, 0.866, -0.354). dPlaneSpace's directions are now 40.9 and 49.1
    // degrees from the fall line, both rows saturate, and the friction is
    // sqrt 2 mu N at 45 degrees between them instead of mu N up the slope:
    // the box slides at |a| = 1.33502 m/s^2, not the cone's 2.35629 (43 %
    // slower), 11.148 degrees off the fall line (pyramid_slide). Measured
    // 1.3350199 m/s^2 on dWorldStep, 1.3350205 on dWorldQuickStep (relative
    // to the pyramid's: -9.6e-7, -5.4e-7; 1e-5 bounds it), and the path from
    // the start at 11.069 / 11.068 degrees: the first step's settling turns
    // it 0.08 degree less than the constant acceleration's; 0.2 degree
    // bounds that.
    sbtest::Scene scene("incline_slide_turned");
    const double *n = scene.s.colliders[0].normal;
    double a_pyramid[3];
    pyramid_slide(n, 0.3, a_pyramid);
    const double a_closed = kG * (0.5 - 0.3 * std::sqrt(3.0) / 2);
    const double g_t[3] = {kG * n[1] * n[0], -kG + kG * n[1] * n[1], kG * n[1] * n[2]};
    const double pyramid_angle = std::acos((a_pyramid[0] * g_t[0] + a_pyramid[1] * g_t[1] + a_pyramid[2] * g_t[2]) /
                                           (sbtest::contact::length(a_pyramid) * sbtest::contact::length(g_t)));
    EXPECT_NEAR(sbtest::contact::length(a_pyramid), 1.33502, 1e-5);  // the derivation's figures
    EXPECT_NEAR(pyramid_angle * 180 / M_PI, 11.148, 1e-3);
    for (const char *m : kMethods) {
        auto r = sbtest::contact::run(scene.s, "ode", m, kDt);
        const double a = acceleration(*r, 0.25, 1.0);
        const double angle = sbtest::contact::path_angle_from_fall_line(*r, scene.s, n, r->r.sample_count - 1);
        EXPECT_NEAR(a / sbtest::contact::length(a_pyramid), 1.0, 1e-5) << m;
        EXPECT_LT(a / a_closed - 1, -0.4) << m;  // measured -0.433: the cone's closed form is not met
        EXPECT_NEAR(angle, pyramid_angle, 0.2 * M_PI / 180) << m;
    }
}

TEST(RigidOde, FrictionHoldsTheBoxOnTheSteepSlopeAndQuickStepLetsItCreep)
{
    // incline_stick: mu 0.8 > tan 30 on the same slope, 10 s. dWorldStep's
    // LCP holds the box (measured creep 1.23e-9 m and speed 1.2e-10 m/s at
    // 10 s); bounds 1e-8 m, 1e-9 m/s. dWorldQuickStep's 20 SOR sweeps leave the friction rows short
    // of converged and the box creeps down the slope in stick-slip: measured
    // 6.38e-5 m at 1 s and 5.80e-4 m at 10 s (5.8e-5 m/s on average), the
    // speed at a sample anywhere from 1e-10 to 4.5e-4 m/s (1.19e-10 at 10 s).
    // Bounds: the distance 1.5x the measured and at least a tenth of it (a
    // creep that is there), the speed under 1e-3 m/s (the slips' peaks).
    sbtest::Scene scene("incline_stick");
    const double *n = scene.s.colliders[0].normal;
    for (const char *m : kMethods) {
        auto r = sbtest::contact::run(scene.s, "ode", m, kDt);
        const sb_creep c = sbtest::contact::creep(*r, n);
        if (std::string(m) != "quick_gyro_implicit") {
            EXPECT_LT(c.distance, 1e-8) << m;
            EXPECT_LT(c.speed, 1e-9) << m;
        } else {
            EXPECT_LT(c.distance, 1.5 * 5.80e-4);
            EXPECT_GT(c.distance, 5.80e-4 / 10);
            EXPECT_LT(c.speed, 1e-3);
        }
    }
}

TEST(RigidOde, SphereRollsDownTheSlopeAtFiveSeventhsOfGSinTheta)
{
    // rolling_sphere: r 0.1, I = 2/5 m r^2, mu 0.5 >= (2/7) tan 30. The
    // fall line is dPlaneSpace's first direction again, so the rolling
    // friction stays inside one row's bound and a = (5/7) g sin 30 =
    // 3.503571 m/s^2. Measured from 0.5 s to 2 s: the closed form to 1.5e-14
    // (relative) on every method; 1e-12 bounds it.
    sbtest::Scene scene("rolling_sphere");
    const double a_closed = 5.0 / 7 * kG * 0.5;
    for (const char *m : kMethods) {
        auto r = sbtest::contact::run(scene.s, "ode", m, kDt);
        const double a = acceleration(*r, 0.5, 2.0);
        EXPECT_NEAR(a / a_closed, 1.0, 1e-12) << m;
    }
}

TEST(RigidOde, SlidingBallStopsSlippingAtTheClosedFormTime)
{
    // sliding_to_rolling: v0 = 2 m/s, w0 = 0, mu 0.2 on flat ground: the
    // slip falls at (7/2) mu g and stops at t* = 2 v0 / (7 mu g) = 0.29125 s,
    // then the ball rolls at 5/7 v0 = 1.428571 m/s. The samples are 5 ms
    // apart (201 over 1 s): the first with slip < 1e-3 m/s is 0.295 s on
    // every method, the first after t*; within one sample. The final speed:
    // measured 1.42857143 m/s on every method (relative error 2e-14); 1e-12
    // bounds it.
    sbtest::Scene scene("sliding_to_rolling");
    const double v0 = 2.0, t_star = 2 * v0 / (7 * 0.2 * kG), n[3] = {0, 1, 0};
    for (const char *m : kMethods) {
        auto r = sbtest::contact::run(scene.s, "ode", m, kDt);
        const double t = sbtest::contact::slip_stop_time(*r, n, 0.1, 1e-3);
        const double v = sbtest::contact::length(body(*r, r->r.sample_count - 1).v);
        EXPECT_GE(t, t_star) << m;
        EXPECT_LE(t, t_star + 0.005) << m;
        EXPECT_NEAR(v / (5.0 / 7 * v0), 1.0, 1e-12) << m;
    }
}

TEST(RigidOde, CradleQuickStepMovesSeveralBallsAndTheLcpStepLetsTheStrikerThrough)
{
    // newtons_cradle: five touching balls, the first striking at 1 m/s,
    // e = 1, mu 0; the closed form (binary collisions) is 0, 0, 0, 0, 1.
    // ODE solves every contact of a step at once. dWorldQuickStep: the
    // striker's contact bounces (target +1 m/s apart) while the resting
    // contacts only keep from closing, so the least impulse moves balls 2-4
    // together: (-0.5, 0.5, 0.5, 0.5, 0); next step the 4-5 contact bounces
    // in turn and leaves (-0.5, 0.25, 0.25, 0.25, 0.75), momentum 1 and
    // energy 1/2 kept, but every ball moving. Measured -0.49999983,
    // 0.24999995, 0.25000002, 0.25000003, 0.74999983 (SOR's residue); 1e-6
    // bounds it.
    // dWorldStep: ODE's Dantzig LCP prints "LCP internal error, s <= 0
    // (s=0)" on stderr at every step of the contact and drops the rest of
    // the solve (x and w of the rows left set to 0). Our reading of its
    // ratio test: a resting contact has w = 0 exactly (no gravity; balls 2
    // and 3 are 0.2 - 0.1 = 0.1 = r1 + r2 apart exactly in doubles), so the
    // striker's push gives a zero-length pivot, which it takes for failure:
    // no contact impulse,
    // the striker passes through the row at 1 m/s and the others never move
    // (measured 1, 0, 0, 0, 0 to round-off). A world cfm of 1e-8 happens to
    // avoid the zero pivot and gives quickstep's figures; 1e-5 does not: not
    // a fix, so the method keeps ODE's cfm and shows the failure.
    sbtest::Scene scene("newtons_cradle");
    const std::vector<double> quick = {-0.5, 0.25, 0.25, 0.25, 0.75}, through = {1, 0, 0, 0, 0};
    for (const char *m : kMethods) {
        auto r = sbtest::contact::run(scene.s, "ode", m, kDt);
        const std::vector<double> v = sbtest::contact::outgoing_velocities(*r);
        const std::vector<double> &expect = std::string(m) == "quick_gyro_implicit" ? quick : through;
        ASSERT_EQ(v.size(), 5u);
        for (size_t i = 0; i < 5; ++i)
            EXPECT_NEAR(v[i], expect[i], 1e-6) << m << " ball " << i;
    }
}

sb_stand_judgement stack_judgement(const char *name, const char *method, double duration = 0.0)
{
    sbtest::Scene scene(name);
    sbtest::Run r(scene.s, method, kDt, duration, -1, "ode");
    const sb_stand_judgement j = sbtest::contact::stand(r, scene.s);
    return j;
}

TEST(RigidOde, BoxStackStandsTenSecondsOnQuickStep)
{
    // box_stack: ten 0.2 m boxes on the ground for its 10 s: it stands (the
    // harness's judgement: every box within 0.1 m of its start). Measured
    // drift 9.308e-4 m (box 2: 20 SOR sweeps leave the stack springier than
    // the LCP's, and it settles unevenly); bound 1.5x.
    const sb_stand_judgement j = stack_judgement("box_stack", "quick_gyro_implicit");
    EXPECT_EQ(j.stands, 1);
    EXPECT_LT(j.drift, 1.5 * 9.308e-4);
}

TEST(RigidOde, BoxStackStandsOnTheLcpStep)
{
    // The same stack on dWorldStep (Dantzig LCP), 2 s of its 10 (10 s take
    // 10 s here, 40 contact points and 120 rows a step): it settles into its
    // contacts by erp in the first steps and then does not move. Measured
    // drift 2.4434e-4 m (the top box) at 2 s and at 10 s alike, on
    // gyro_implicit and gyro_off alike (the boxes do not turn); bound 1.5x.
    const sb_stand_judgement j = stack_judgement("box_stack", "gyro_implicit", 2.0);
    EXPECT_EQ(j.stands, 1);
    EXPECT_LT(j.drift, 1.5 * 2.4434e-4);
    EXPECT_EQ(j.which, 9u);
}

TEST(RigidOde, HarmonicStackTwentyPercentOutFallsAndInStands)
{
    // Four blocks with overhangs 1/(2i), scaled by 1 + 20 % (must fall) and
    // 1 - 20 % (must stand), 3 s: every method judges both right. Measured
    // drift (m): falls 0.2680 / 0.2682 / 0.2692 (gyro_implicit / gyro_off /
    // quick; the top block gone), stands 2.5e-6 / 2.5e-6 / 3.7e-4.
    for (const char *m : kMethods) {
        EXPECT_EQ(stack_judgement("harmonic_stack_falls_20", m).stands, 0) << m;
        EXPECT_EQ(stack_judgement("harmonic_stack_stands_20", m).stands, 1) << m;
    }
}

TEST(RigidOde, HarmonicStackFivePercentOutFallsAndInStands)
{
    // The same at 1 -+ 5 %: ODE gets this pair right too, on every method.
    // Measured drift (m): falls 0.2700 / 0.2700 / 0.2734, stands 2.2e-5 /
    // 2.2e-5 / 1.9e-4.
    for (const char *m : kMethods) {
        EXPECT_EQ(stack_judgement("harmonic_stack_falls_5", m).stands, 0) << m;
        EXPECT_EQ(stack_judgement("harmonic_stack_stands_5", m).stands, 1) << m;
    }
}

TEST(RigidOde, CapsuleStandsOnItsEndAlongTheBodysY)
{
    // A capsule (r 0.05, half_length 0.2) upright on the ground, its centre
    // at r + half_length = 0.25 m: ODE's capsule lies along the geom's z, and
    // the offset rotation puts it along the body's y, so the end cap carries
    // it where it is (measured drift -4.9e-12 m in 0.2 s). Left along z it
    // would lie flat at 0.05 m, a drop of 0.2 m.
    sbtest::Parsed p(R"({"duration": 0.2, "samples": 21, "gravity": [0, -9.81, 0],
        "bodies": [{"mass": 1, "shape": {"type": "capsule", "radius": 0.05, "half_length": 0.2}, "x": [0, 0.25, 0]}],
        "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}],
        "contact": {"restitution": 0, "friction": 0.5}})");
    ASSERT_EQ(p.error, "");
    for (const char *m : kMethods) {
        auto r = sbtest::contact::run(p.s, "ode", m, kDt);
        const double y = body(*r, r->r.sample_count - 1).x[1];
        EXPECT_NEAR(y, 0.25, 1e-3) << m;
    }
}

TEST(RigidOde, ABallRestsOnAStaticBoxOrSphereAndInsideASphereIsRefused)
{
    sb_status st;
    // static colliders are geoms without a body: a ball dropped onto the top of a box (y = 0) or of a
    // sphere (radius 1 at the origin) rests there, r above it
    for (const char *collider : {R"({"type": "box", "min": [-1, -1, -1], "max": [1, 0, 1]})",
                                 R"({"type": "sphere", "center": [0, -1, 0], "radius": 1})"}) {
        sbtest::Parsed p(std::string(R"({"duration": 1, "samples": 11, "bodies": [{"mass": 1,
            "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 0.2, 0]}], "colliders": [)") + collider +
                         R"(], "contact": {"restitution": 0, "friction": 0.5}})");
        ASSERT_EQ(p.error, "");
        for (const char *m : kMethods) {
            auto r = sbtest::contact::run(p.s, "ode", m, kDt);
            ASSERT_EQ(r->r.status, SB_RUN_OK) << m << ": " << r->r.detail;
            EXPECT_NEAR(body(*r, r->r.sample_count - 1).x[1], 0.1, 1e-3) << m << " on " << collider;
        }
    }
    // inside a sphere: ODE's dSphere is solid
    sbtest::Parsed bowl(R"({"duration": 1, "bodies": [{"mass": 1, "shape": {"type": "sphere", "radius": 0.1},
        "x": [0, 0, 0]}], "colliders": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "inside": true}]})");
    ASSERT_EQ(bowl.error, "");
    EXPECT_EQ(refusal(bowl.s, "gyro_implicit", &st),
              "method gyro_implicit cannot express colliders[0]: bodies inside a sphere (ODE's dSphere is solid)");
    EXPECT_EQ(st, SB_ERR_UNSUPPORTED);
    // a particle scene with contacts: the body methods' contact caps are the
    // bodies' (forces and dball collide particles, with mu a force limit)
    sbtest::Scene ball("bouncing_ball");
    EXPECT_EQ(refusal(ball.s, "quick_gyro_implicit", &st),
              "method quick_gyro_implicit collides rigid bodies: a particle scene's contacts are stepped by forces "
              "and dball");
    EXPECT_EQ(st, SB_ERR_UNSUPPORTED);
}

}  // namespace
