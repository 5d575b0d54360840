// bullet's rigid bodies and joints through its adapter (issue 23): the
// probe's rows for every gyroscopic setting (btRigidBody flags 8, 4, 2, 0 and
// btMultiBody), the setting judged by the intermediate-axis flip, the
// read-back's frames, the large pendulum against its closed form, the
// hinge chain's joint drift and energy, the heavy top, fast_spin's caps
// (lifted, hard-coded, and the explicit term's own limit), and the refusals
// with their reasons; and contacts (issue 24): the slopes, the rolling and
// sliding balls, the cradle and the stacks against their closed forms and
// judgements, for btRigidBody and btMultiBody. Every figure quoted was
// measured on this machine (Bullet 3.24, bullet-float64, g++ -O2).
#include "rigid_checks.h"
#include "contact_checks.h"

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
    // issue 24: every body method collides with planes and each other
    const uint64_t contacts = SB_CAP_PLANE | SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER | SB_CAP_SPHERE_CONTACTS |
                              SB_CAP_FRICTION | SB_CAP_RESTITUTION;
    for (const char *name : kBodyMethods) {
        const sb_method *m = find_method(name);
        ASSERT_NE(m, nullptr) << name;
        EXPECT_EQ(m->capabilities, body | contacts) << name;  // no 2-D: the planar scenes are skipped by the caps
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

// ---- contacts (issue 24) ------------------------------------------------------
// Every body method collides (bullet_bodies.cpp and bullet_multibody.cpp
// have the mappings); every figure below was measured at dt 1e-3 s, the
// rigid tests' step.

namespace {

namespace contact = sbtest::contact;

constexpr double kG = 9.81;

// The slide's closed form a = g (sin 30 - mu cos 30) (contact_reference.c).
double slide_acceleration(double mu) { return kG * (std::sin(M_PI / 6) - mu * std::cos(M_PI / 6)); }

// The mean acceleration of the slide over its whole second, v(1 s) / 1 s:
// the box rocks on its contact points (|w| up to 4e-2 rad/s), so the speed
// gained between two close samples swings by 4e-3 relative around it.
double mean_slide_acceleration(const sbtest::Run &run) { return contact::acceleration(run, 0.0, 1.0); }

const char *const kContactMethods[] = {"gyro_implicit_body", "gyro_implicit_world", "gyro_explicit", "gyro_off"};

}  // namespace

TEST(RigidBulletContacts, ABoxSlidesDownThirtyDegreesAtTheCoulombAcceleration)
{
    // incline_slide (mu 0.3): a = 2.3563 m/s^2; measured 2.355028 (-5.3e-4
    // relative) for gyro_implicit_body. The friction row's clamp mu j_n is
    // exact per point; the error comes with the box's rocking (|w| up to
    // 5e-2 rad/s about axes in the slope): its four points' normal impulses
    // (and the Baumgarte push of an overlap below 4 cm) share the load
    // unevenly from step to step. Bound 1.5e-3, about
    // three times the measured, the same for every gyroscopic setting
    // (they differ only by the small w x I w of the rocking).
    sbtest::Scene s("incline_slide");
    const double a = slide_acceleration(0.3);
    ASSERT_NEAR(a, 2.3563, 1e-4);
    for (const char *method : kContactMethods) {
        auto r = contact::run(s.s, "bullet", method, 1e-3);
        ASSERT_EQ(r->r.status, SB_RUN_OK) << method << ": " << r->r.detail;
        ASSERT_TRUE(r->r.has_reference);
        const double measured = mean_slide_acceleration(*r);
        EXPECT_NEAR(measured, a, 1.5e-3 * a) << method << " " << measured;
        // the error against x(t) = a t^2 / 2 straight down the slope, q fixed:
        // measured 1.185e-3 m (gyro_implicit_body); bound 2.5e-3
        EXPECT_LT(r->r.max_pos, 2.5e-3) << method;
        EXPECT_GT(r->r.max_pos, 1e-5) << method;  // it is not the closed form: the box rocks
    }
}

TEST(RigidBulletContacts, TheTurnedSlopeSlidesStraightDownTheFallLine)
{
    // incline_slide_turned: the same slope turned 45 deg about y. Bullet's one
    // friction row per point lies along that point's slip, whatever the
    // world axes, so friction is a cone per point: the path stays on the fall
    // line (measured 7.43e-5 rad off it after 1 s). A pyramid on the plane's
    // axes, 45 deg off the slip here, would clamp both components at mu N:
    // friction sqrt(2) mu N, a = g (sin 30 - sqrt(2) 0.3 cos 30) = 1.31 m/s^2.
    // Measured mean 2.345763 m/s^2 (-4.5e-3 relative; straight -5.3e-4): the
    // box rocks more on this slope (|w| up to 5e-2 rad/s), because its
    // contact points come from perturbations about btPlaneSpace1(n)'s
    // tangents, which sit differently on the box when the slope turns: the
    // rocking's error, a hundredth of the pyramid's. Bounds: 6e-3 relative,
    // the angle 2e-4 rad.
    sbtest::Scene s("incline_slide_turned"), straight("incline_slide");
    const double a = slide_acceleration(0.3), *n = s.s.colliders[0].normal;
    auto r = contact::run(s.s, "bullet", "gyro_implicit_body", 1e-3);
    auto q = contact::run(straight.s, "bullet", "gyro_implicit_body", 1e-3);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    const double measured = mean_slide_acceleration(*r);
    const double angle = contact::path_angle_from_fall_line(*r, s.s, n, r->r.sample_count - 1);
    EXPECT_NEAR(measured, a, 6e-3 * a) << measured;
    EXPECT_NEAR(measured, mean_slide_acceleration(*q), 6e-3 * a);
    EXPECT_LT(angle, 2e-4) << angle;
    EXPECT_LT(r->r.max_pos, 1e-2) << r->r.max_pos;  // measured 7.06e-3 m: the rocking again
    // option friction_directions=2 (a second row across the slip, clamped
    // apart: a square about the slip, still not the axes') bends it more, to
    // 2.62e-3 rad (measured), bound 3.5e-3
    auto two = contact::run(s.s, "bullet", "gyro_implicit_body", 1e-3, -1, {{"friction_directions", "2"}});
    ASSERT_EQ(two->r.status, SB_RUN_OK) << two->r.detail;
    const double angle2 = contact::path_angle_from_fall_line(*two, s.s, n, two->r.sample_count - 1);
    EXPECT_GT(angle2, 5 * angle) << angle2;
    EXPECT_LT(angle2, 3.5e-3) << angle2;
}

TEST(RigidBulletContacts, FrictionHoldsTheBoxAtMuPointEight)
{
    // incline_stick (mu 0.8 > tan 30), 10 s: measured creep 6.47e-11 m, speed
    // 1.19e-12 m/s. At rest the slip is below Bullet's 1.5e-8 m/s, so the one
    // friction row goes along btPlaneSpace1(n)'s first tangent,
    // (-n_y, n_x, 0)/|.|: on this slope exactly the fall line, which holds
    // gravity's pull whole. Turned 45 deg the same tangent lies 45 deg off
    // the fall line, the pull across it is unresisted until its slip passes
    // 1.5e-8 m/s and the row turns to it: the box creeps 5.07e-7 m at
    // 5.1e-8 m/s (incline_stick_turned). Bounds ten times the measured (the
    // figures are round-off sized).
    const double *n;
    sbtest::Scene s("incline_stick"), turned("incline_stick_turned");
    auto r = contact::run(s.s, "bullet", "gyro_implicit_body", 1e-3);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    n = s.s.colliders[0].normal;
    const sb_creep c = contact::creep(*r, n);
    EXPECT_LT(c.distance, 1e-9) << c.distance;
    EXPECT_LT(c.speed, 1e-10) << c.speed;
    auto t = contact::run(turned.s, "bullet", "gyro_implicit_body", 1e-3);
    ASSERT_EQ(t->r.status, SB_RUN_OK) << t->r.detail;
    const sb_creep ct = contact::creep(*t, turned.s.colliders[0].normal);
    EXPECT_LT(ct.distance, 5e-6) << ct.distance;
    EXPECT_LT(ct.speed, 5e-7) << ct.speed;
    EXPECT_GT(ct.distance, 100 * c.distance);  // the turned slope creeps, measurably more
}

TEST(RigidBulletContacts, ASphereRollsAtFiveSeventhsOfGSinTheta)
{
    // rolling_sphere (mu 0.5): a = (5/7) g sin 30 = 3.5036 m/s^2; measured
    // 3.503571428571 between 1 s and 2 s, -2.4e-14 relative: one point, one
    // friction row along the slip, whose impulse is the exact rolling one
    // (t.K t = (7/2)/m), as the core's sequential_impulses. Bound 1e-12.
    // Its error against the closed form: semi-implicit Euler's a h t/2 on
    // the centre and the turn's on an axis tip 1 m out, a h t/2 (1 + 1/r) =
    // 3.854e-2 m (measured 3.825e-2), within 2 %.
    sbtest::Scene s("rolling_sphere");
    const double a = 5.0 / 7.0 * kG * std::sin(M_PI / 6);
    ASSERT_NEAR(a, 3.5036, 1e-4);
    for (const char *method : kContactMethods) {
        auto r = contact::run(s.s, "bullet", method, 1e-3);
        ASSERT_EQ(r->r.status, SB_RUN_OK) << method << ": " << r->r.detail;
        EXPECT_NEAR(contact::acceleration(*r, 1.0, 2.0), a, 1e-12 * a) << method;
        EXPECT_NEAR(r->r.max_pos, a * 1e-3 * 2.0 / 2 * (1 + 1 / 0.1), 0.02 * 3.854e-2) << method;
    }
}

TEST(RigidBulletContacts, ASlidingBallStopsSlippingAtTStarAndRollsAtFiveSeventhsV0)
{
    // sliding_to_rolling (v0 2 m/s, mu 0.2): t* = 2 v0/(7 mu g) = 0.29125 s;
    // measured: the slip 1.7e-3 m/s at 0.291 s, 2.2e-16 at 0.292 s: it stops
    // in the step that contains t*, as the core's; then 5/7 v0 = 1.4285714
    // m/s (measured 1.428571428571, w 14.285714285714 rad/s).
    sbtest::Scene s("sliding_to_rolling");
    const double v0 = 2.0, mu = 0.2, tstar = 2 * v0 / (7 * mu * kG), dt = 1e-3;
    ASSERT_NEAR(tstar, 0.29125, 1e-5);
    auto r = contact::run(s.s, "bullet", "gyro_implicit_body", dt, 1001);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    const double stop = contact::slip_stop_time(*r, s.s.colliders[0].normal, 0.1, 1e-9);
    EXPECT_GE(stop, tstar);
    EXPECT_LT(stop - tstar, dt) << stop;
    const sb_body_state &end = contact::body(*r, 1000);
    EXPECT_NEAR(contact::length(end.v), 5.0 / 7.0 * v0, 1e-9);
    EXPECT_NEAR(contact::length(end.omega), 5.0 / 7.0 * v0 / 0.1, 1e-8);
    EXPECT_LT(r->r.max_pos, 8e-3) << r->r.max_pos;  // measured 7.42e-3 m, as the core's 7.4e-3
}

namespace {

// Each ball's outgoing velocity and the kinetic energy after.
struct Cradle {
    std::vector<double> v;
    double energy = 0;
};

Cradle cradle(const std::vector<sb_option> &options)
{
    sbtest::Scene s("newtons_cradle");
    auto r = contact::run(s.s, "bullet", "gyro_implicit_body", 1e-3, -1, options);
    Cradle c;
    if (r->r.status != SB_RUN_OK)
        return c;
    c.v = contact::outgoing_velocities(*r);
    for (double v : c.v)
        c.energy += 0.5 * v * v;
    return c;
}

}  // namespace

TEST(RigidBulletContacts, NewtonsCradleMovesBlocksOfBallsNotOneBall)
{
    // The closed form (binary collisions, e = 1): 0, 0, 0, 0, 1 m/s. Bullet
    // takes every touching contact of a step in one solve, and its
    // restitution target e max(-u_n, 0) is each contact's approach at the
    // start of the step: balls touching at rest have none, so they move as
    // one inelastic block while the struck contact is elastic. In the scene
    // balls 1-2 and 2-3 touch (centres 0.1 and 0.09999999999999998 apart),
    // 3-4 do not by 3e-17 m (0.4 - 0.3 rounds up): the striker meets the
    // block {1, 2, 3} (mass 3, e = 1: -0.5 and +0.5 m/s), which meets ball 4
    // a step later (0.25 and 0.75 m/s). Converged (iterations 100, every
    // overlap split) that is exactly (-0.5, 0.25, 0.25, 0.25, 0.75), 0.5 J.
    const double blocks[5] = {-0.5, 0.25, 0.25, 0.25, 0.75};
    const Cradle converged = cradle({{"iterations", "100"}, {"split_threshold", "0"}});
    ASSERT_EQ(converged.v.size(), 5u);
    for (size_t i = 0; i < 5; ++i)
        EXPECT_NEAR(converged.v[i], blocks[i], 1e-9) << i;  // measured to 1e-9 printed digits
    EXPECT_NEAR(converged.energy, 0.5, 1e-9);
    // Bullet's 10 iterations leave the sweeps unconverged by 1e-3: measured
    // (-0.499023, 0.249024, 0.250488, 0.250488, 0.749022), 0.498780 J
    const double ten[5] = {-0.499023, 0.249024, 0.250488, 0.250488, 0.749022};
    const Cradle split = cradle({{"split_threshold", "0"}});
    ASSERT_EQ(split.v.size(), 5u);
    for (size_t i = 0; i < 5; ++i)
        EXPECT_NEAR(split.v[i], ten[i], 2e-6) << i;
    EXPECT_NEAR(split.energy, 0.498780, 2e-6);
    // and by default the 0.5 mm overlap ball 3 makes with ball 4 in its
    // step is pushed out by Baumgarte in the velocity (erp2 0.2: 0.1 m/s),
    // so the last ball leaves at 0.823925 m/s and the energy rises 8 %
    // (measured 0.539899 J)
    const double pushed[5] = {-0.499023, 0.223829, 0.225635, 0.225635, 0.823925};
    const Cradle byDefault = cradle({});
    ASSERT_EQ(byDefault.v.size(), 5u);
    for (size_t i = 0; i < 5; ++i)
        EXPECT_NEAR(byDefault.v[i], pushed[i], 2e-6) << i;
    EXPECT_NEAR(byDefault.energy, 0.539899, 2e-6);
}

TEST(RigidBulletContacts, TenBoxesStand)
{
    // box_stack, 10 s at 1e-3: stands; the largest drift measured 2.85e-4 m
    // (box 1), against the judgement's 0.1 m. Bound 1e-3.
    sbtest::Scene s("box_stack");
    auto r = contact::run(s.s, "bullet", "gyro_implicit_body", 1e-3);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    const sb_stand_judgement j = contact::stand(*r, s.s);
    EXPECT_EQ(j.stands, 1);
    EXPECT_LT(j.drift, 1e-3) << j.drift;
    // split_threshold=0 (every overlap split, the cradle's energy kept): the
    // split's push knows no friction and the stack walks, the top box 7.6e-2
    // m sideways (measured 7.645e-2): it still "stands" by 2.4 cm
    auto split = contact::run(s.s, "bullet", "gyro_implicit_body", 1e-3, -1, {{"split_threshold", "0"}});
    ASSERT_EQ(split->r.status, SB_RUN_OK) << split->r.detail;
    const sb_stand_judgement js = contact::stand(*split, s.s);
    EXPECT_EQ(js.stands, 1);
    EXPECT_GT(js.drift, 5e-2) << js.drift;
    EXPECT_LT(js.drift, 0.1) << js.drift;
}

TEST(RigidBulletContacts, HarmonicStacksFallAndStandAsTheyShould)
{
    // Paterson-Zwick stacks scaled by 1 +- 20 % and 1 +- 5 %, 3 s at 1e-3:
    // Bullet gets all four right. Measured drifts: falls_20 0.456 m,
    // stands_20 2.7e-4 m, falls_5 0.279 m, stands_5 1.9e-4 m (the
    // judgement's limit is the boxes' 0.1 m half height).
    struct Case {
        const char *scene;
        int stands;
    };
    for (const Case c : {Case{"harmonic_stack_falls_20", 0}, Case{"harmonic_stack_stands_20", 1},
                         Case{"harmonic_stack_falls_5", 0}, Case{"harmonic_stack_stands_5", 1}}) {
        sbtest::Scene s(c.scene);
        auto r = contact::run(s.s, "bullet", "gyro_implicit_body", 1e-3);
        ASSERT_EQ(r->r.status, SB_RUN_OK) << c.scene << ": " << r->r.detail;
        const sb_stand_judgement j = contact::stand(*r, s.s);
        EXPECT_EQ(j.stands, c.stands) << c.scene << " drift " << j.drift;
        if (c.stands)
            EXPECT_LT(j.drift, 1e-3) << c.scene;
        else
            EXPECT_GT(j.drift, 0.2) << c.scene;
    }
}

TEST(RigidBulletContacts, ShapesSitOnThePlaneAsTheSceneHasThem)
{
    // A box whose principal frame is turned 90 deg about z in its body frame
    // (the shape then a btCompoundShape child turned back: Bullet's body
    // frame is the principal one) and a capsule lying along x (its axis is
    // the body's y, as btCapsuleShape's), each resting on the plane: both
    // stay where they are (measured drift in 1 s: 1.65e-6 m the box, 9.5e-7
    // m the capsule). With the box's shape turned with its inertia (no
    // compound) it stood on its 0.3 m side and moved 2.04 m (measured).
    sbtest::Parsed box(R"({"name": "turned_frame_box", "duration": 1, "samples": 11,
      "bodies": [{"mass": 1, "inertia": {"principal": [0.0333333, 0.0041667, 0.0308333],
                  "frame": [0.7071067811865476, 0, 0, 0.7071067811865475]},
                  "shape": {"type": "box", "half_extents": [0.3, 0.05, 0.1]}, "x": [0, 0.05, 0]}],
      "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}],
      "contact": {"restitution": 0, "friction": 0.5}})");
    sbtest::Parsed capsule(R"({"name": "lying_capsule", "duration": 1, "samples": 11,
      "bodies": [{"mass": 1, "inertia": [0.01, 0.002, 0.01],
                  "shape": {"type": "capsule", "radius": 0.05, "half_length": 0.3},
                  "x": [0, 0.05, 0], "q": [0.7071067811865476, 0, 0, 0.7071067811865475]}],
      "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}],
      "contact": {"restitution": 0, "friction": 0.5}})");
    for (const sbtest::Parsed *p : {&box, &capsule}) {
        ASSERT_EQ(p->error, "");
        for (const char *method : {"gyro_implicit_body", "multibody"}) {  // btMultiBody's base: the same shapes
            auto r = contact::run(p->s, "bullet", method, 1e-3);
            ASSERT_EQ(r->r.status, SB_RUN_OK) << p->s.name << " " << method << ": " << r->r.detail;
            const sb_stand_judgement j = contact::stand(*r, p->s);
            // 5 % of a box's 0.05 m half side
            EXPECT_LT(j.drift, 1e-4) << p->s.name << " " << method << " " << j.drift;
        }
    }
}

TEST(RigidBulletContacts, WhatBulletCannotExpressIsRefusedWithItsReason)
{
    std::string err;
    // friction above Bullet's cap on the combined friction
    sbtest::Parsed grippy(R"({"name": "grippy", "duration": 1, "samples": 0,
      "bodies": [{"mass": 1, "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 0.1, 0]}],
      "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}],
      "contact": {"restitution": 0, "friction": 12}})");
    ASSERT_EQ(grippy.error, "");
    for (const char *method : kBodyMethods) {
        EXPECT_EQ(create_status(grippy.s, method, {}, &err), SB_ERR_UNSUPPORTED) << method;
        EXPECT_EQ(err, std::string("method ") + method +
                           " cannot express friction 12: Bullet caps the combined friction at 10");
    }
    sbtest::Scene rolling("rolling_sphere");
    // static spheres and boxes are solid: a ball rests on their tops (the sphere's at y = 1, the box's
    // at 0), and bodies inside a sphere are refused
    for (const char *collider : {R"({"type": "sphere", "center": [0, 0, 0], "radius": 1})",
                                 R"({"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1]})"}) {
        sbtest::Parsed on(std::string(R"({"name": "ball_on_collider", "duration": 1, "samples": 11,
          "bodies": [{"mass": 1, "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 1.1, 0]}],
          "colliders": [)") + collider + R"(], "contact": {"restitution": 0, "friction": 0.5}})");
        ASSERT_EQ(on.error, "");
        for (const char *method : kBodyMethods) {
            sbtest::Run r(on.s, method, 1e-3, 0.0, -1, "bullet");
            ASSERT_EQ(r.r.status, SB_RUN_OK) << method << ": " << r.r.detail;
            EXPECT_NEAR(r.r.bodies[(r.r.sample_count - 1) * r.r.body_count].x[1], 1.1, 1e-3) << method << collider;
        }
    }
    sbtest::Parsed bowl(R"({"name": "ball_in_bowl", "duration": 1, "samples": 0,
      "bodies": [{"mass": 1, "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 0, 0]}],
      "colliders": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "inside": true}]})");
    ASSERT_EQ(bowl.error, "");
    for (const char *method : kBodyMethods) {
        EXPECT_EQ(create_status(bowl.s, method, {}, &err), SB_ERR_UNSUPPORTED) << method;
        EXPECT_EQ(err, std::string("method ") + method +
                           " cannot express colliders[0]: bodies inside a sphere (Bullet's sphere is solid)");
    }
    // the contact options' values
    EXPECT_EQ(create_status(rolling.s, "gyro_off", {{"friction_directions", "3"}}, &err), SB_ERR_INVALID);
    EXPECT_EQ(err, "option friction_directions: expected 1 or 2, got \"3\"");
    EXPECT_EQ(create_status(rolling.s, "gyro_off", {{"split_threshold", "0.01"}}, &err), SB_ERR_INVALID);
    EXPECT_EQ(err, "option split_threshold: expected a number in [-1e3, 0], got \"0.01\"");
    // btMultiBody's contact settings are fixed (bullet_multibody.cpp)
    EXPECT_EQ(create_status(rolling.s, "multibody", {{"friction_directions", "1"}}, &err), SB_ERR_INVALID);
    EXPECT_NE(err.find("method multibody has no option \"friction_directions\""), std::string::npos) << err;
}

// btMultiBody's contacts (bullet_multibody.cpp): friction rows on the
// plane's two fixed btPlaneSpace1 tangents, scaled into mu j_n together,
// Baumgarte for every overlap.

TEST(RigidBulletContacts, MultibodyFrictionLiesOnThePlanesTangentsNotTheSlip)
{
    // The straight slope's first tangent, (-n_y, n_x, 0)/|.|, is its fall
    // line: the slide is right, mean 2.355480 m/s^2 (-3.4e-4), on the fall
    // line to 2.8e-5 rad, error 1.39e-3 m. Turned 45 deg, the tangents lie
    // 41 and 49 deg off the slip and the two rows, each solved on its own
    // and then scaled together into mu j_n, oppose it with less than mu N and
    // push it sideways: measured 2.588337 m/s^2 (+9.8 %), the path 7.42e-3
    // rad off the fall line, the box turning about n at 0.16 rad/s by 1 s.
    // (Clamped row by row instead, SOLVER_DISABLE_IMPLICIT_CONE_FRICTION, it
    // was the pyramid: 1.334 m/s^2, 0.195 rad.) The btRigidBody methods'
    // slip-aligned row gives both slopes alike (tests above). Bounds:
    // straight 1.5e-3 relative as theirs; turned the measured +-1 %.
    const double a = slide_acceleration(0.3);
    sbtest::Scene straight("incline_slide"), turned("incline_slide_turned");
    auto r = contact::run(straight.s, "bullet", "multibody", 1e-3);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    EXPECT_NEAR(mean_slide_acceleration(*r), a, 1.5e-3 * a);
    const double *ns = straight.s.colliders[0].normal, *nt = turned.s.colliders[0].normal;
    EXPECT_LT(contact::path_angle_from_fall_line(*r, straight.s, ns, r->r.sample_count - 1), 2e-4);
    EXPECT_LT(r->r.max_pos, 2.5e-3) << r->r.max_pos;
    auto t = contact::run(turned.s, "bullet", "multibody", 1e-3);
    ASSERT_EQ(t->r.status, SB_RUN_OK) << t->r.detail;
    const double measured = mean_slide_acceleration(*t);
    const double angle = contact::path_angle_from_fall_line(*t, turned.s, nt, t->r.sample_count - 1);
    EXPECT_NEAR(measured / a, 1.0985, 0.01) << measured;
    EXPECT_NEAR(angle, 7.42e-3, 0.1 * 7.42e-3) << angle;
    // held (mu 0.8), 10 s: the two rows hold it, but it creeps more than
    // the btRigidBody methods' box (6.5e-11 m): measured 1.57e-5 m at
    // 1.57e-6 m/s straight, 2.08e-6 m at 2.09e-7 m/s turned (the cause not
    // isolated: the rows' scaling into mu j_n and Baumgarte for every
    // overlap both differ). Bounds three times the measured.
    for (const char *name : {"incline_stick", "incline_stick_turned"}) {
        sbtest::Scene s(name);
        auto h = contact::run(s.s, "bullet", "multibody", 1e-3);
        ASSERT_EQ(h->r.status, SB_RUN_OK) << h->r.detail;
        const sb_creep c = contact::creep(*h, s.s.colliders[0].normal);
        EXPECT_LT(c.distance, 5e-5) << name << " " << c.distance;
        EXPECT_LT(c.speed, 5e-6) << name << " " << c.speed;
    }
}

TEST(RigidBulletContacts, MultibodyRollsAndStopsSlippingAsTheRigidBodiesDo)
{
    // A ball on flat ground or down the straight slope slips along a tangent
    // of btPlaneSpace1 (x, or the fall line), so one row takes it whole:
    // rolling 3.503571429 m/s^2 (-1.4e-14), slip stops at 0.292 s (t* =
    // 0.29125 s) rolling at 1.428571429 m/s, error 3.825e-2 and 7.42e-3 m:
    // the btRigidBody methods' figures.
    sbtest::Scene rolling("rolling_sphere"), sliding("sliding_to_rolling");
    const double a = 5.0 / 7.0 * kG * std::sin(M_PI / 6), tstar = 2 * 2.0 / (7 * 0.2 * kG);
    auto r = contact::run(rolling.s, "bullet", "multibody", 1e-3);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    EXPECT_NEAR(contact::acceleration(*r, 1.0, 2.0), a, 1e-12 * a);
    EXPECT_NEAR(r->r.max_pos, a * 1e-3 * 2.0 / 2 * (1 + 1 / 0.1), 0.02 * 3.854e-2);
    auto s = contact::run(sliding.s, "bullet", "multibody", 1e-3, 1001);
    ASSERT_EQ(s->r.status, SB_RUN_OK) << s->r.detail;
    const double stop = contact::slip_stop_time(*s, sliding.s.colliders[0].normal, 0.1, 1e-9);
    EXPECT_GE(stop, tstar);
    EXPECT_LT(stop - tstar, 1e-3) << stop;
    EXPECT_NEAR(contact::length(contact::body(*s, 1000).v), 5.0 / 7.0 * 2.0, 1e-9);
    // the cradle: the btRigidBody methods' default row exactly (blocks, and
    // the 0.5 mm overlap pushed by Baumgarte), measured
    // (-0.499023, 0.223829, 0.225635, 0.225635, 0.823925)
    sbtest::Scene cradle("newtons_cradle");
    auto c = contact::run(cradle.s, "bullet", "multibody", 1e-3);
    ASSERT_EQ(c->r.status, SB_RUN_OK) << c->r.detail;
    const std::vector<double> v = contact::outgoing_velocities(*c);
    const double pushed[5] = {-0.499023, 0.223829, 0.225635, 0.225635, 0.823925};
    ASSERT_EQ(v.size(), 5u);
    for (size_t i = 0; i < 5; ++i)
        EXPECT_NEAR(v[i], pushed[i], 2e-6) << i;
}

TEST(RigidBulletContacts, MultibodyTenBoxesStand)
{
    // box_stack, 10 s at 1e-3: stands, the largest drift measured 7.22e-4 m
    // (box 0). Bound 1e-3, the btRigidBody methods'.
    sbtest::Scene s("box_stack");
    auto r = contact::run(s.s, "bullet", "multibody", 1e-3);
    ASSERT_EQ(r->r.status, SB_RUN_OK) << r->r.detail;
    const sb_stand_judgement j = contact::stand(*r, s.s);
    EXPECT_EQ(j.stands, 1);
    EXPECT_LT(j.drift, 1e-3) << j.drift;
}

TEST(RigidBulletContacts, MultibodyHarmonicStacksFallAndStandAsTheyShould)
{
    // measured drifts: falls_20 0.268 m, stands_20 1.53e-3 m, falls_5 0.274
    // m, stands_5 1.59e-3 m: all four judged right. Bounds: 2e-3 m (stands,
    // 1.3 x the measured) and 0.2 m (falls).
    struct Case {
        const char *scene;
        int stands;
    };
    for (const Case c : {Case{"harmonic_stack_falls_20", 0}, Case{"harmonic_stack_stands_20", 1},
                         Case{"harmonic_stack_falls_5", 0}, Case{"harmonic_stack_stands_5", 1}}) {
        sbtest::Scene s(c.scene);
        auto r = contact::run(s.s, "bullet", "multibody", 1e-3);
        ASSERT_EQ(r->r.status, SB_RUN_OK) << c.scene << ": " << r->r.detail;
        const sb_stand_judgement j = contact::stand(*r, s.s);
        EXPECT_EQ(j.stands, c.stands) << c.scene << " drift " << j.drift;
        if (c.stands)
            EXPECT_LT(j.drift, 2e-3) << c.scene;
        else
            EXPECT_GT(j.drift, 0.2) << c.scene;
    }
}

// The extreme suite's fast box (100 m/s) into a 5 cm wall, a static box
// collider, without CCD: at 1/60 s a step moves it 1.7 m, so no step finds
// it in the wall and it passes (measured x = 9 m at 0.1 s, the free flight
// from -1); at 1e-4 s it stops against the wall at x = -0.1 (measured
// -0.10000000001, 1.2e-10 m/s).
TEST(RigidBullet, AFastBoxTunnelsThroughAThinWallAtAGameStepAndStopsAtASmallOne)
{
    sbtest::Scene s("extreme_thin_wall");
    sbtest::Run coarse(s.s, "gyro_implicit_body", 1.0 / 60, 0.0, 2, "bullet");
    sbtest::Run fine(s.s, "gyro_implicit_body", 1e-4, 0.0, 2, "bullet");
    ASSERT_EQ(coarse.r.status, SB_RUN_OK) << coarse.r.detail;
    ASSERT_EQ(fine.r.status, SB_RUN_OK) << fine.r.detail;
    EXPECT_NEAR(coarse.r.bodies[1].x[0], 9.0, 1e-9);
    EXPECT_NEAR(fine.r.bodies[1].x[0], -0.1, 1e-6);
}
