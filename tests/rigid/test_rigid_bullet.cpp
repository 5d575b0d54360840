// bullet's rigid bodies and joints through its adapter (issue 23): the
// probe's rows for every gyroscopic setting (btRigidBody flags 8, 4, 2, 0 and
// btMultiBody), the setting judged by the intermediate-axis flip, the
// read-back's frames, the large pendulum against its closed form, the
// hinge chain's joint drift and energy, the heavy top, fast_spin's caps
// (lifted, hard-coded, and the explicit term's own limit), and the refusals
// with their reasons. Every figure quoted was measured on this machine
// (Bullet 3.24, bullet-float64, g++ -O2).
#include "rigid_checks.h"

#include <string>

extern "C" {
#include "stepbench/elliptic.h"
}

namespace {

const char *const kBodyMethods[] = {"gyro_implicit_body", "gyro_implicit_world", "gyro_explicit", "gyro_off",
                                    "multibody"};
const char *const kMaximal[] = {"gyro_implicit_body", "gyro_implicit_world", "gyro_explicit", "gyro_off"};
const char *const kRigid3d[] = {"tumbling_box", "symmetric_top_free", "fast_spin", "heavy_top",
                                "pendulum_large", "double_pendulum", "hinge_chain"};

bool is(const char *a, const char *b) { return std::string(a) == b; }

const sb_method *find_method(const char *name)
{
    const sb_engine &e = sbtest::engine("bullet");
    for (uint32_t m = 0; m < e.method_count; ++m)
        if (is(e.methods[m].name, name))
            return &e.methods[m];
    return nullptr;
}

// |a - b| / |b|
double relative(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

double speed(const sb_body_state &st)
{
    return std::sqrt(st.omega[0] * st.omega[0] + st.omega[1] * st.omega[1] + st.omega[2] * st.omega[2]);
}

// The rotation angle (rad) from a to b, unit quaternions of either sign.
double turn(const double a[4], const double b[4])
{
    const double dot = std::fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
    return 2 * std::acos(std::fmin(1.0, dot));
}

// (E(end) - E(start)) / (m g * 2 m): the energy drift of a chain or double
// pendulum, scenes that start at rest level with the pivot (E = 0, so no
// ratio); 2 m is both scenes' length.
double energy_drift(const sb_scene &s, const sbtest::BodyRun &r)
{
    double mass = 0;
    for (size_t i = 0; i < s.body_count; ++i)
        mass += s.bodies[i].mass;
    return (sb_bodies_energy(&s, r.end.data()) - sb_bodies_energy(&s, r.start.data())) / (mass * 9.81 * 2.0);
}

sb_status create_status(const sb_scene &s, const char *method, std::vector<sb_option> options, std::string *err)
{
    const sb_engine &e = sbtest::engine("bullet");
    char buf[512] = "";
    sb_instance *inst = nullptr;
    const sb_status st = e.create(&s, method, options.data(), options.size(), &inst, buf, sizeof buf);
    if (inst)
        e.destroy(inst);
    *err = buf;
    return st;
}

}  // namespace

TEST(RigidBullet, BodyMethodsClaimRigidBodiesAndJointsIn3DOnly)
{
    const sb_engine &e = sbtest::engine("bullet");
    EXPECT_EQ(e.precision, SB_PRECISION_DOUBLE);  // bullet-float64: btScalar is double
    ASSERT_NE(e.read_bodies, nullptr);
    const uint64_t body = SB_CAP_DIM3 | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS;
    for (const char *name : kBodyMethods) {
        const sb_method *m = find_method(name);
        ASSERT_NE(m, nullptr) << name;
        EXPECT_EQ(m->capabilities, body) << name;  // no 2-D: the planar scenes are skipped by the caps
        EXPECT_EQ(m->order, 1) << name;            // symplectic Euler
        EXPECT_EQ(std::string(m->description).find('\n'), std::string::npos) << name;
    }
    for (const char *name : {"forces", "spring6dof"}) {  // the particle methods stay what they were
        const sb_method *m = find_method(name);
        ASSERT_NE(m, nullptr) << name;
        EXPECT_EQ(m->capabilities & SB_CAP_RIGID_BODIES, 0u) << name;
    }
}

TEST(RigidBullet, ExplicitAndMultibodyAreTheCoresSymplecticEuler)
{
    // Bullet EXPLICIT and btMultiBody (damping 0) read E 1.002313, |L|
    // 1.001156, world L turned 4.1e-4 rad, flip 5.792 s (issue 23): the
    // scheme of the core's symplectic_euler (explicit gyroscopic term,
    // exponential map). Measured: all three 1.002313283972 / 1.001156015326 /
    // 4.072e-4 / 5.7920, equal to the 12 digits printed; 1e-10 relative
    // leaves room for another summation order.
    const sbtest::BodyRun core = sbtest::probe_row("core", "symplectic_euler");
    ASSERT_EQ(core.status, SB_OK) << core.error;
    for (const char *method : {"gyro_explicit", "multibody"}) {
        const sbtest::BodyRun r = sbtest::probe_row("bullet", method);
        ASSERT_EQ(r.status, SB_OK) << method << ": " << r.error;
        EXPECT_NEAR(r.energy_ratio, 1.002313, 5e-7) << method;  // the table's digits
        EXPECT_NEAR(r.momentum_ratio, 1.001156, 5e-7) << method;
        EXPECT_NEAR(r.momentum_angle, 4.1e-4, 0.05e-4) << method;
        EXPECT_NEAR(r.first_flip, 5.792, 5e-4) << method;
        EXPECT_LE(relative(r.energy_ratio, core.energy_ratio), 1e-10) << method;
        EXPECT_LE(relative(r.momentum_ratio, core.momentum_ratio), 1e-10) << method;
        EXPECT_LE(relative(r.momentum_angle, core.momentum_angle), 1e-6) << method;  // a small angle: fewer digits
        EXPECT_DOUBLE_EQ(r.first_flip, core.first_flip) << method;                 // the same step
    }
}

TEST(RigidBullet, ImplicitBodyIsBulletsDefaultRowAndImplicitWorldTheSameStep)
{
    // Bullet btRigidBody default (IMPLICIT_BODY = 8, one Newton step):
    // 0.997695 / 0.998847 / 4.2e-4 rad / 5.787 s (issue 23). Measured
    // 0.997694717854 / 0.998846652013 / 4.171e-4 / 5.7870: MuJoCo implicit's
    // 0.997694718 / 0.998846652 too.
    const sbtest::BodyRun r = sbtest::probe_row("bullet", "gyro_implicit_body");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 0.997695, 5e-7);
    EXPECT_NEAR(r.momentum_ratio, 0.998847, 5e-7);
    EXPECT_NEAR(r.energy_ratio, 0.997694718, 5e-10);
    EXPECT_NEAR(r.momentum_ratio, 0.998846652, 5e-10);
    EXPECT_NEAR(r.momentum_angle, 4.2e-4, 0.05e-4);
    EXPECT_NEAR(r.first_flip, 5.787, 5e-4);
    // IMPLICIT_WORLD (4, not in the table) takes the same Newton step in the
    // world frame: one Newton step of I w1 + h w1 x I w1 = I w0 is covariant
    // under rotation, so the rows agree to round-off (measured: all 12 digits)
    const sbtest::BodyRun w = sbtest::probe_row("bullet", "gyro_implicit_world");
    ASSERT_EQ(w.status, SB_OK) << w.error;
    EXPECT_LE(relative(w.energy_ratio, r.energy_ratio), 1e-10);
    EXPECT_LE(relative(w.momentum_ratio, r.momentum_ratio), 1e-10);
    EXPECT_LE(relative(w.momentum_angle, r.momentum_angle), 1e-6);
    EXPECT_DOUBLE_EQ(w.first_flip, r.first_flip);
}

TEST(RigidBullet, GyroOffKeepsTheInvariantsAndNeverFlips)
{
    // flags 0: 1.000000 / 1.000000 / 2.7e-3 rad / never (issue 23): w is
    // constant in the world, so E and |L| are kept to round-off (measured
    // 1.000000000000 both) while the world L turns (measured 2.721e-3 rad)
    const sbtest::BodyRun r = sbtest::probe_row("bullet", "gyro_off");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 1.0, 1e-12);
    EXPECT_NEAR(r.momentum_ratio, 1.0, 1e-12);
    EXPECT_NEAR(r.momentum_angle, 2.7e-3, 0.05e-3);
    EXPECT_LT(r.first_flip, 0.0);
}

TEST(RigidBullet, TheGyroscopicSettingIsJudgedByTheFlip)
{
    // the closed form flips at 5.789013 s; measured: the implicit settings
    // 5.787 (2.0 ms early), the explicit ones 5.792 (3.0 ms late), off never.
    // Each within its measured error plus one step of 1 ms.
    for (const char *method : kBodyMethods) {
        const sbtest::BodyRun r = sbtest::probe_row("bullet", method);
        ASSERT_EQ(r.status, SB_OK) << method << ": " << r.error;
        if (is(method, "gyro_off")) {
            EXPECT_LT(r.first_flip, 0.0) << method;  // never in 10 s
            continue;
        }
        const bool implicit = is(method, "gyro_implicit_body") || is(method, "gyro_implicit_world");
        EXPECT_NEAR(r.first_flip, sbtest::kProbeFirstFlip, implicit ? 3.0e-3 : 4.0e-3) << method;
        EXPECT_GT(r.first_flip, 0.0) << method;
    }
}

// The probe's bodies of conformance.c: two free bodies, the second with its
// principal axes turned in its body frame.
const char kFramesScene[] = R"({"name": "frames", "gravity": [0, -9.81, 0], "duration": 1, "samples": 0,
  "bodies": [
    {"mass": 2, "inertia": [1, 2, 3], "x": [0.1, 1, 0.2], "v": [0.3, 0, 0.1], "omega": [0.2, 1.5, 0.3]},
    {"mass": 1, "inertia": {"principal": [0.5, 0.7, 1.1], "frame": [0.9238795325112867, 0, 0.3826834323650898, 0]},
     "x": [-0.4, 1.5, 0.6], "q": [0.8660254037844387, 0.5, 0, 0], "omega": [-1, 0.4, 0.8]}]})";

// A hinged body whose inertia frame is turned, moving as its hinge allows
// (v = w x x): the frames of the read-back, jointed.
const char kTurnedPendulum[] = R"({"name": "turned_pendulum", "duration": 1, "samples": 0,
  "bodies": [{"mass": 1, "inertia": {"principal": [0.08, 0.02, 0.09], "frame": [0.9238795325112867, 0.3826834323650898, 0, 0]},
              "shape": {"type": "sphere", "radius": 0.6}, "x": [0.3, -0.4, 0],
              "q": [0.9659258262890683, 0, 0, 0.25881904510252074], "v": [0.8, 0.6, 0], "omega": [0, 0, 2]}],
  "joints": [{"type": "hinge", "a": 0, "b": "world", "anchor": [0, 0, 0], "axis": [0, 0, 1]}]})";

TEST(RigidBullet, TheReadBackStartsAtTheScene)
{
    // q of the scene's body frame (either sign), world omega, centre of mass
    // and its velocity: the scene's to round-off (1e-12; a quaternion
    // product and a rotation each way, and btMultiBody's joint rates
    // composed back)
    auto check = [](const sb_scene &s, const char *label) {
        for (const char *method : kBodyMethods) {
            const sbtest::BodyRun r = sbtest::run_bodies(s, "bullet", method, 1e-3, 0);
            ASSERT_EQ(r.status, SB_OK) << label << " " << method << ": " << r.error;
            for (size_t i = 0; i < s.body_count; ++i) {
                const sb_body &b = s.bodies[i];
                const sb_body_state &st = r.start[i];
                const double dot = st.q[0] * b.q[0] + st.q[1] * b.q[1] + st.q[2] * b.q[2] + st.q[3] * b.q[3];
                const double sign = dot < 0 ? -1 : 1;
                for (int d = 0; d < 4; ++d)
                    EXPECT_NEAR(sign * st.q[d], b.q[d], 1e-12) << label << " " << method << " body " << i;
                for (int d = 0; d < 3; ++d) {
                    EXPECT_NEAR(st.x[d], b.x[d], 1e-12) << label << " " << method << " body " << i;
                    EXPECT_NEAR(st.v[d], b.v[d], 1e-12) << label << " " << method << " body " << i;
                    EXPECT_NEAR(st.omega[d], b.omega[d], 1e-12) << label << " " << method << " body " << i;
                }
            }
        }
    };
    for (const char *name : kRigid3d) {
        sbtest::Scene scene(name);
        check(scene.s, name);
    }
    for (const char *text : {kFramesScene, kTurnedPendulum}) {
        sbtest::Parsed parsed(text);
        ASSERT_EQ(parsed.error, "");
        check(parsed.s, parsed.s.name);
    }
}

// theta(t) of pendulum_large against its closed form
//   theta = 2 arcsin(k sn(K - w0 t, k^2)),  k = sin(theta0 / 2),  w0^2 = m g d / I_pivot,
// the largest |theta - theta_exact| (rad) over one period 4 K / w0 (4.0 s).
double pendulum_error(const char *method, double dt)
{
    sbtest::Scene scene("pendulum_large");
    const sb_scene &s = scene.s;
    const sb_body &b = s.bodies[0];
    const double g = 9.81, d = std::hypot(b.x[0], b.x[1]);
    const double pivot = b.inertia[2] + b.mass * d * d;  // the rod turns about z, a principal axis
    const double w0 = std::sqrt(b.mass * g * d / pivot), theta0 = std::atan2(b.x[0], -b.x[1]);
    const double k = std::sin(theta0 / 2), m = k * k, K = sb_elliptic_k(m), period = 4 * K / w0;
    const sb_engine &e = sbtest::engine("bullet");
    sb_instance *inst = nullptr;
    char err[256];
    if (e.create(&s, method, nullptr, 0, &inst, err, sizeof err) != SB_OK)
        return INFINITY;
    double worst = 0;
    const long steps = std::lround(period / dt);
    sb_body_state st;
    for (long n = 1; n <= steps; ++n) {
        if (e.step(inst, dt, err, sizeof err) != SB_OK || e.read_bodies(inst, &st) != SB_OK) {
            worst = INFINITY;
            break;
        }
        double sn, cn, dn;
        sb_jacobi(K - w0 * dt * double(n), m, &sn, &cn, &dn);
        worst = std::fmax(worst, std::fabs(std::atan2(st.x[0], -st.x[1]) - 2 * std::asin(k * sn)));
    }
    e.destroy(inst);
    return worst;
}

TEST(RigidBullet, PendulumLargeFollowsItsClosedFormAtFirstOrder)
{
    // from 170 degrees, one period: measured max |theta error| 7.859e-4 rad
    // at dt 2e-4 and 3.809e-4 at 1e-4 for every btRigidBody setting (the rod
    // turns about a principal axis: no gyroscopic term), 7.641e-4 and
    // 3.821e-4 for btMultiBody; bounds 20 % above, the order within 0.1 of 1
    for (const char *method : kBodyMethods) {
        const double coarse = pendulum_error(method, 2e-4), fine = pendulum_error(method, 1e-4);
        EXPECT_LT(fine, 4.6e-4) << method;
        EXPECT_NEAR(std::log2(coarse / fine), 1.0, 0.1) << method << " " << coarse << " " << fine;
    }
}

TEST(RigidBullet, HingeChainJointDriftAndEnergy)
{
    // 8 links from level, 2 s at dt 1e-3. Maximal coordinates: the anchors
    // part by 1.322e-3 m at worst (erp 0.2, 10 iterations), the energy drifts
    // by -3.945e-3 m g L, the same for every gyroscopic setting (planar: w
    // along a principal axis, w x I w = 0); erp 0.8 keeps the gap to 3.9e-4 m
    // and erp 0 lets it grow to 2.2e-2 m. btMultiBody: no gap (round-off,
    // 5e-16 m) but the explicit step gains 2.723e-2 m g L, first order in h
    // (1.308e-2 at 5e-4). The motion is planar, so no hinge axis tilts
    // (measured 0 for all). Bounds 20 % above the measured.
    sbtest::Scene scene("hinge_chain");
    for (const char *method : kBodyMethods) {
        const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "bullet", method, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << method << ": " << r.error;
        const double drift = energy_drift(scene.s, r);
        EXPECT_LT(r.worst_drift.axis_angle, 1e-12) << method;
        if (is(method, "multibody")) {
            EXPECT_LT(r.worst_drift.anchor_gap, 1e-12) << method;  // reduced coordinates: joints exact
            EXPECT_GT(drift, 0.0) << method;
            EXPECT_LT(drift, 3.3e-2) << method;
            const sbtest::BodyRun half = sbtest::run_bodies(scene.s, "bullet", method, 5e-4);
            EXPECT_NEAR(drift / energy_drift(scene.s, half), 2.0, 0.2) << method;  // first order
        } else {
            EXPECT_GT(r.worst_drift.anchor_gap, 1e-4) << method;  // maximal coordinates drift, measurably
            EXPECT_LT(r.worst_drift.anchor_gap, 1.6e-3) << method;
            EXPECT_LT(drift, 0.0) << method;  // Baumgarte's correction takes energy out
            EXPECT_GT(drift, -4.8e-3) << method;
        }
    }
    // the options act: erp 0.8 pulls the anchors closer, erp 0 lets them part
    const sbtest::BodyRun stiff = sbtest::run_bodies(scene.s, "bullet", "gyro_implicit_body", 1e-3, -1, {{"erp", "0.8"}});
    const sbtest::BodyRun loose = sbtest::run_bodies(scene.s, "bullet", "gyro_implicit_body", 1e-3, -1, {{"erp", "0"}});
    ASSERT_EQ(stiff.status, SB_OK) << stiff.error;
    ASSERT_EQ(loose.status, SB_OK) << loose.error;
    EXPECT_LT(stiff.worst_drift.anchor_gap, 4.8e-4);
    EXPECT_GT(loose.worst_drift.anchor_gap, 1.8e-2);
}

TEST(RigidBullet, HeavyTopAndDoublePendulum)
{
    // heavy_top (a top on a ball joint, spin ~100 rad/s), 5 s at 1e-3.
    // Maximal: E ratio measured 1.001126 (implicit settings), 1.001795
    // (explicit), 0.999986 (off); ball gap 3.4e-5 m. btMultiBody at 1e-3
    // diverges (E x 4.5e7): its explicit step of the spin's gyroscopic and
    // Coriolis terms about the pivot is unstable there (the free body's
    // exact row above shows the mapping right); at 1e-4 it keeps E to
    // 1.001947 with the ball exact. Bounds: 20 % of the drift above.
    sbtest::Scene top("heavy_top");
    for (const char *method : kMaximal) {
        const sbtest::BodyRun r = sbtest::run_bodies(top.s, "bullet", method, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << method << ": " << r.error;
        EXPECT_NEAR(r.energy_ratio, 1.0, is(method, "gyro_explicit") ? 2.2e-3 : 1.4e-3) << method;
        EXPECT_LT(r.worst_drift.anchor_gap, 4.2e-5) << method;
    }
    const sbtest::BodyRun coarse = sbtest::run_bodies(top.s, "bullet", "multibody", 1e-3);
    EXPECT_GT(coarse.energy_ratio, 1e3);  // the divergence, recorded
    const sbtest::BodyRun fine = sbtest::run_bodies(top.s, "bullet", "multibody", 1e-4);
    EXPECT_NEAR(fine.energy_ratio, 1.0, 2.4e-3);
    EXPECT_LT(fine.worst_drift.anchor_gap, 1e-12);
    // double_pendulum, 10 s at 1e-3 from level (chaotic: energy and joints
    // only): maximal gap 3.573e-4 m, btMultiBody exact; energy drift
    // -3.985e-4 and -5.370e-3 m g L (20 % above)
    sbtest::Scene pendulum("double_pendulum");
    for (const char *method : kBodyMethods) {
        const sbtest::BodyRun r = sbtest::run_bodies(pendulum.s, "bullet", method, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << method << ": " << r.error;
        if (is(method, "multibody")) {
            EXPECT_LT(r.worst_drift.anchor_gap, 1e-12) << method;
            EXPECT_LT(std::fabs(energy_drift(pendulum.s, r)), 6.5e-3) << method;
        } else {
            EXPECT_LT(r.worst_drift.anchor_gap, 4.3e-4) << method;
            EXPECT_LT(std::fabs(energy_drift(pendulum.s, r)), 4.8e-4) << method;
        }
    }
}

// v turned by the unit quaternion q = (w, x, y, z)
void rotate(const double q[4], const double v[3], double out[3])
{
    const double u[3] = {q[1], q[2], q[3]};
    const double t[3] = {2 * (u[1] * v[2] - u[2] * v[1]), 2 * (u[2] * v[0] - u[0] * v[2]), 2 * (u[0] * v[1] - u[1] * v[0])};
    for (int d = 0; d < 3; ++d)
        out[d] = v[d] + q[0] * t[d] + (u[(d + 1) % 3] * t[(d + 2) % 3] - u[(d + 2) % 3] * t[(d + 1) % 3]);
}

// heavy_top's symmetry axis at its end against steady precession: the
// scene's w = phi' z + psi' e3 (theta' = 0), so e3(t) = Rz(phi' t) e3(0);
// the angle (rad) between the axis read back and that.
double precession_error(const char *method, double dt)
{
    sbtest::Scene scene("heavy_top");
    const sb_body &b = scene.s.bodies[0];
    const double z[3] = {0, 0, 1};
    double e3[3];
    rotate(b.q, z, e3);
    // w = a z + c e3, solved in the (y, z) plane where both lie (e3 has no x here)
    const double c = b.omega[1] / e3[1], phi_rate = b.omega[2] - c * e3[2];
    const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "bullet", method, dt);
    const double T = scene.s.duration, turn_z = phi_rate * T;
    const double expect[3] = {e3[0] * std::cos(turn_z) - e3[1] * std::sin(turn_z),
                              e3[0] * std::sin(turn_z) + e3[1] * std::cos(turn_z), e3[2]};
    double axis[3];
    rotate(r.end[0].q, z, axis);
    return sb_vector_angle(axis, expect);
}

TEST(RigidBullet, HeavyTopPrecessesSteadilyOnlyWithTheGyroscopicTerm)
{
    // the axis after 5 s against steady precession (phi' = 2.69 rad/s),
    // measured: the implicit settings 5.552e-2 rad at 1e-3 and 6.039e-3 at
    // 1e-4 (first order), explicit 8.806e-2 and 1.015e-2, btMultiBody
    // 7.9e-1 (diverging, above) and 1.003e-1; gyro_off does not precess at
    // all (1.03 rad off at either step: the precession IS the gyroscopic
    // term). Bounds 20 % above the measured.
    for (const char *method : kBodyMethods) {
        const double coarse = precession_error(method, 1e-3), fine = precession_error(method, 1e-4);
        if (is(method, "gyro_off")) {
            EXPECT_GT(fine, 0.9) << method;
            continue;
        }
        const double bound = is(method, "multibody") ? 0.12 : is(method, "gyro_explicit") ? 1.22e-2 : 7.3e-3;
        EXPECT_LT(fine, bound) << method;
        if (!is(method, "multibody")) {
            EXPECT_NEAR(std::log10(coarse / fine), 1.0, 0.15) << method;  // first order
        }
    }
}

TEST(RigidBullet, FastSpinCapsLiftedHardCodedAndTheExplicitTermsLimit)
{
    // fast_spin: 500 rad/s about the major axis of diag(1, 2, 3), 2 s.
    sbtest::Scene scene("fast_spin");
    const double w0 = std::sqrt(0.5 * 0.5 + 500.0 * 500.0);
    // the implicit settings keep |w| (measured 499.999951 at 1e-3: 1e-7)
    // and gyro_off exactly (w constant in the world)
    for (const char *method : {"gyro_implicit_body", "gyro_implicit_world", "gyro_off"}) {
        const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "bullet", method, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << method << ": " << r.error;
        EXPECT_NEAR(speed(r.end[0]), w0, is(method, "gyro_off") ? 1e-9 : 1e-6 * w0) << method;
    }
    // The explicit gyroscopic term is explicit Euler on the spin's wobble
    // (frequency 500 rad/s in the body): it grows by sqrt(1 + (500 h)^2) a
    // step, so at 1e-3 the run overflows (measured: non-finite, as the
    // core's symplectic_euler). Bullet's own cap m_maxGyroscopicForce = 100
    // hides it (measured |w| 500.0077, E 1.0000168); the method lifts the cap
    // and the option restores it.
    const sbtest::BodyRun lifted = sbtest::run_bodies(scene.s, "bullet", "gyro_explicit", 1e-3);
    ASSERT_EQ(lifted.status, SB_OK) << lifted.error;
    EXPECT_FALSE(std::isfinite(speed(lifted.end[0])) && speed(lifted.end[0]) < 1e3);
    const sbtest::BodyRun capped =
        sbtest::run_bodies(scene.s, "bullet", "gyro_explicit", 1e-3, -1, {{"max_gyroscopic_force", "100"}});
    ASSERT_EQ(capped.status, SB_OK) << capped.error;
    EXPECT_NEAR(speed(capped.end[0]), w0, 2e-5 * w0);
    // btMultiBody: the same explicit term; its coordinate-speed clamp (100
    // rad/s by default) is lifted, so the overflow shows (measured: every
    // coordinate at the lifted clamp 1e30) instead of a clamp at 100
    const sbtest::BodyRun mb = sbtest::run_bodies(scene.s, "bullet", "multibody", 1e-3);
    ASSERT_EQ(mb.status, SB_OK) << mb.error;
    EXPECT_GT(speed(mb.end[0]), 1e3);
    const sbtest::BodyRun mb_step = sbtest::run_bodies(scene.s, "bullet", "multibody", 1e-3, 1);
    EXPECT_GT(speed(mb_step.end[0]), 499.0);  // one step: not clamped to 100
    // Hard-coded in both: a step turns the orientation by |w| h up to pi/4;
    // beyond, integrateTransform scales the angle to pi/4 / h but not w, so
    // the quaternion (w sin(pi/8) / |w|_capped, cos(pi/8)) renormalised turns
    // by 2 atan(tan(pi/8) |w| h / (pi/4)) (measured 0.9706427 at |w| h = 1,
    // 1.6241096 at 2). gyro_off keeps w, so its one step is exactly that.
    for (double dt : {1e-3, 1.5e-3, 2e-3, 4e-3}) {
        const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "bullet", "gyro_off", dt, 1);
        ASSERT_EQ(r.status, SB_OK) << r.error;
        const double angle = w0 * dt, cap = M_PI / 4;
        const double expect = angle <= cap ? angle : 2 * std::atan(std::tan(M_PI / 8) * angle / cap);
        EXPECT_NEAR(turn(r.start[0].q, r.end[0].q), expect, 1e-9) << dt;
        // and w is not clamped: btRigidBody::integrateVelocities' |w| h <= pi/2
        // is not on the world's path (|w| h = 2 at 4 ms)
        EXPECT_NEAR(speed(r.end[0]), w0, 1e-9) << dt;
        // btMultiBody's base the same, to its one step's change of w (measured 6e-7 rad)
        const sbtest::BodyRun m = sbtest::run_bodies(scene.s, "bullet", "multibody", dt, 1);
        EXPECT_NEAR(turn(m.start[0].q, m.end[0].q), expect, 2e-6) << dt;
    }
}

TEST(RigidBullet, RefusalsNameWhatIsWrong)
{
    std::string err;
    // a particle method does not step bodies; a body method does not do 2-D
    sbtest::Scene box("tumbling_box");
    EXPECT_EQ(create_status(box.s, "forces", {}, &err), SB_ERR_UNSUPPORTED);
    EXPECT_NE(err.find("rigid bodies take gyro_implicit_body"), std::string::npos) << err;
    sbtest::Scene planar("pendulum_large_2d");
    EXPECT_EQ(create_status(planar.s, "gyro_off", {}, &err), SB_ERR_UNSUPPORTED);
    EXPECT_NE(err.find("cannot express: dim2"), std::string::npos) << err;
    // springs are not for the body methods
    sbtest::Scene springs("spring_oscillator");
    EXPECT_EQ(create_status(springs.s, "gyro_explicit", {}, &err), SB_ERR_UNSUPPORTED);
    EXPECT_NE(err.find("springs"), std::string::npos) << err;
    // particles beside bodies: not yet
    sbtest::Parsed mix(R"({"name": "mix", "duration": 1, "samples": 0,
      "particles": [{"x": [0, 1, 0], "v": [0, 0, 0], "mass": 1}],
      "bodies": [{"mass": 1, "inertia": [1, 2, 3], "x": [0, 0, 0], "omega": [0, 1, 0]}]})");
    ASSERT_EQ(mix.error, "");
    for (const char *method : kBodyMethods) {
        EXPECT_EQ(create_status(mix.s, method, {}, &err), SB_ERR_UNSUPPORTED) << method;
        EXPECT_NE(err.find("no particles beside rigid bodies yet"), std::string::npos) << err;
    }
    // bad options: one line naming the option
    EXPECT_EQ(create_status(box.s, "gyro_off", {{"erp", "2"}}, &err), SB_ERR_INVALID);
    EXPECT_NE(err.find("option erp: expected a number in [0, 1]"), std::string::npos) << err;
    EXPECT_EQ(create_status(box.s, "gyro_off", {{"max_gyroscopic_force", "1"}}, &err), SB_ERR_INVALID);
    EXPECT_NE(err.find("no option \"max_gyroscopic_force\""), std::string::npos) << err;
    EXPECT_EQ(create_status(box.s, "multibody", {{"erp", "0.2"}}, &err), SB_ERR_INVALID);
    EXPECT_NE(err.find("method multibody has no option \"erp\""), std::string::npos) << err;
    EXPECT_EQ(create_status(box.s, "gyro_off", {{"iterations", "0"}}, &err), SB_ERR_INVALID);
    // a loop: maximal coordinates take it, btMultiBody refuses it with the joint
    sbtest::Parsed loop(R"({"name": "loop", "duration": 1, "samples": 0,
      "bodies": [{"mass": 1, "inertia": [0.08, 0.001, 0.08], "shape": {"type": "capsule", "radius": 0.05, "half_length": 0.45},
                  "x": [0.5, 0, 0], "q": [0.7071067811865476, 0, 0, 0.7071067811865475]},
                 {"mass": 1, "inertia": [0.08, 0.001, 0.08], "shape": {"type": "capsule", "radius": 0.05, "half_length": 0.45},
                  "x": [1.5, 0, 0], "q": [0.7071067811865476, 0, 0, 0.7071067811865475]}],
      "joints": [{"type": "hinge", "a": 0, "b": "world", "anchor": [0, 0, 0], "axis": [0, 0, 1]},
                 {"type": "hinge", "a": 1, "b": 0, "anchor": [1, 0, 0], "axis": [0, 0, 1]},
                 {"type": "ball", "a": 1, "b": "world", "anchor": [2, 0, 0]}]})");
    ASSERT_EQ(loop.error, "");
    EXPECT_EQ(create_status(loop.s, "multibody", {}, &err), SB_ERR_UNSUPPORTED);
    // walked from the world, joints 0 and 2 reach both bodies: joint 1 closes the loop
    EXPECT_NE(err.find("joints[1] closes a loop"), std::string::npos) << err;
    EXPECT_EQ(create_status(loop.s, "gyro_implicit_body", {}, &err), SB_OK) << err;
}

TEST(RigidBullet, ParticleScenesOnABodyMethodRunAsForces)
{
    // a scene of free particles has no rotation to set: every body method
    // steps it exactly as `forces` (the same btRigidBody calls)
    sbtest::Scene scene("projectile");
    sbtest::Run forces(scene.s, "forces", 1e-3, 0, -1, "bullet");
    ASSERT_EQ(forces.r.status, SB_RUN_OK) << forces.r.detail;
    for (const char *method : kBodyMethods) {
        sbtest::Run run(scene.s, method, 1e-3, 0, -1, "bullet");
        ASSERT_EQ(run.r.status, SB_RUN_OK) << method << ": " << run.r.detail;
        EXPECT_EQ(sbtest::relative_difference(forces.r, run.r, scene.s), 0.0) << method;
    }
}
