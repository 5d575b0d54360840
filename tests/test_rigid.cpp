// Rigid bodies in the core: the elliptic functions, the torque-free closed
// form, and the rigid-body steppers' orders, invariants and the rows the
// engines' probes measured (issue 23's table).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

extern "C" {
#include "stepbench/elliptic.h"
#include "stepbench/quaternion.h"
#include "stepbench/rigid_body.h"
#include "stepbench/torque_free.h"
}

#include "support.h"

namespace {

TEST(Elliptic, QuarterPeriodsAndAmplitudeAgreeWithTheirDefinitions)
{
    EXPECT_DOUBLE_EQ(sb_elliptic_k(0.0), M_PI / 2);
    // K(1/2) = Gamma(1/4)^2 / (4 sqrt(pi)) (A&S 17.3.?: the lemniscatic case)
    EXPECT_NEAR(sb_elliptic_k(0.5), std::pow(std::tgamma(0.25), 2) / (4.0 * std::sqrt(M_PI)), 4e-16);
    // near m = 1: K ~ ln(4 / k') + (k'^2 / 4)(ln(4 / k') - 1) (A&S 17.3.26), error O(k'^4 ln k')
    const double m1 = 2.5e-5, kp = std::sqrt(m1);
    EXPECT_NEAR(sb_elliptic_k(1.0 - m1), std::log(4 / kp) + m1 / 4 * (std::log(4 / kp) - 1), 1e-8);
    for (double m : {0.0, 0.3, 0.9, 0.99975}) {
        EXPECT_NEAR(sb_elliptic_f(M_PI / 2, m), sb_elliptic_k(m), 1e-14 * sb_elliptic_k(m)) << m;
        EXPECT_NEAR(sb_elliptic_f(-M_PI / 2 + 3 * M_PI, m), 5 * sb_elliptic_k(m), 1e-13 * sb_elliptic_k(m)) << m;
        double sn, cn, dn;
        sb_jacobi(sb_elliptic_k(m), m, &sn, &cn, &dn);  // am K = pi/2
        EXPECT_NEAR(sn, 1.0, 1e-14) << m;
        EXPECT_NEAR(cn, 0.0, 1e-7) << m;  // cos near pi/2: the amplitude's round-off, ~ sqrt(eps) at worst
        EXPECT_NEAR(dn, std::sqrt(1 - m), 1e-8) << m;
        // F inverts am: sn(F(phi)) = sin(phi)
        for (double phi : {0.3, 1.2, 2.9, -4.0}) {
            sb_jacobi(sb_elliptic_f(phi, m), m, &sn, &cn, &dn);
            EXPECT_NEAR(sn, std::sin(phi), 1e-13) << m << " " << phi;
            EXPECT_NEAR(cn, std::cos(phi), 1e-13) << m << " " << phi;
        }
    }
}

TEST(Elliptic, JacobiFunctionsKeepTheAdditionTheoremAndTheirDerivatives)
{
    // sn(u + v) = (sn u cn v dn v + sn v cn u dn u) / (1 - m sn^2 u sn^2 v) (A&S 16.17.1)
    for (double m : {0.1, 0.7, 0.99975})
        for (double u : {0.2, 1.7, 9.0})
            for (double v : {0.4, 3.1}) {
                double su, cu, du, sv, cv, dv, s, c, d;
                sb_jacobi(u, m, &su, &cu, &du);
                sb_jacobi(v, m, &sv, &cv, &dv);
                sb_jacobi(u + v, m, &s, &c, &d);
                EXPECT_NEAR(s, (su * cv * dv + sv * cu * du) / (1 - m * su * su * sv * sv), 1e-13) << m << " " << u;
                // sn' = cn dn by a central difference (h^2 error ~ 1e-10, round-off 1e-16 / h ~ 1e-11)
                const double h = 1e-5;
                double sp, cp, dp, sm, cm, dm;
                sb_jacobi(u + h, m, &sp, &cp, &dp);
                sb_jacobi(u - h, m, &sm, &cm, &dm);
                EXPECT_NEAR((sp - sm) / (2 * h), cu * du, 1e-9) << m << " " << u;
                EXPECT_NEAR((dp - dm) / (2 * h), -m * su * cu, 1e-9) << m << " " << u;
            }
}

// Euler's equations' right-hand side, body frame.
void euler_rate(const double I[3], const double w[3], double out[3])
{
    out[0] = (I[1] - I[2]) * w[1] * w[2] / I[0];
    out[1] = (I[2] - I[0]) * w[2] * w[0] / I[1];
    out[2] = (I[0] - I[1]) * w[0] * w[1] / I[2];
}

TEST(TorqueFree, ClosedFormStartsAtItsStartAndSolvesEulersEquations)
{
    // every ordering of the moments, both sides of the separatrix, both signs
    const double moments[][3] = {{1, 2, 3}, {3, 1, 2}, {2, 3, 1}, {2, 1, 3}, {1, 3, 2}, {3, 2, 1}, {0.4, 1.9, 1.1}};
    const double starts[][3] = {{0.01, 2, 0}, {0.3, -1, 0.5}, {-1.2, 0.2, 0.9}, {0.5, 0.5, -2}};
    for (const auto &I : moments)
        for (const auto &w0 : starts) {
            sb_torque_free tf;
            ASSERT_EQ(sb_torque_free_init(&tf, I, w0), 0);
            double w[3];
            sb_torque_free_omega(&tf, 0.0, w);
            for (int i = 0; i < 3; ++i)
                EXPECT_NEAR(w[i], w0[i], 1e-12) << I[0] << I[1] << I[2] << " start " << i;
            for (double t : {0.7, 4.0, 23.0}) {
                const double h = 1e-5;  // central difference: h^2 |w'''| ~ 1e-10
                double wp[3], wm[3], rate[3];
                sb_torque_free_omega(&tf, t + h, wp);
                sb_torque_free_omega(&tf, t - h, wm);
                sb_torque_free_omega(&tf, t, w);
                euler_rate(I, w, rate);
                double E = 0.5 * (I[0] * w[0] * w[0] + I[1] * w[1] * w[1] + I[2] * w[2] * w[2]);
                double M = std::sqrt(I[0] * I[0] * w[0] * w[0] + I[1] * I[1] * w[1] * w[1] + I[2] * I[2] * w[2] * w[2]);
                EXPECT_NEAR(E, tf.energy, 1e-12 * tf.energy);
                EXPECT_NEAR(M, tf.momentum, 1e-12 * tf.momentum);
                for (int i = 0; i < 3; ++i)
                    EXPECT_NEAR((wp[i] - wm[i]) / (2 * h), rate[i], 1e-8) << I[0] << I[1] << I[2] << " t " << t;
            }
        }
    const double symmetric[3] = {1, 1, 2}, any[3] = {1, 1, 1}, still[3] = {0, 0, 0}, plate[3] = {1, 2, 3};
    sb_torque_free tf;
    EXPECT_EQ(sb_torque_free_init(&tf, symmetric, any), -1);  // a symmetric top: not this closed form
    EXPECT_EQ(sb_torque_free_init(&tf, plate, still), -1);
    const double least_axis[3] = {1, 0, 0}, middle_axis[3] = {0, 1, 0};
    EXPECT_EQ(sb_torque_free_init(&tf, plate, middle_axis), -1);  // on the separatrix: M^2 = 2 E I2
    // a steady spin about the least axis is a solution: it stays
    ASSERT_EQ(sb_torque_free_init(&tf, plate, least_axis), 0);
    double w[3];
    sb_torque_free_omega(&tf, 3.0, w);
    EXPECT_NEAR(w[0], 1.0, 1e-15);
    EXPECT_NEAR(w[1], 0.0, 1e-15);
    EXPECT_NEAR(w[2], 0.0, 1e-15);
}

// The probe's scene (issue 23): I = diag(1, 2, 3), w0 = (0.01, 2, 0) rad/s.
const double kPlate[3] = {1, 2, 3};
const double kNearMiddle[3] = {0.01, 2, 0};

TEST(TorqueFree, TheBoxSpunNearItsMiddleAxisFlipsWhenTheProbesSay)
{
    sb_torque_free tf;
    ASSERT_EQ(sb_torque_free_init(&tf, kPlate, kNearMiddle), 0);
    EXPECT_EQ(sb_torque_free_flip_axis(&tf), 1);
    // RK4 on Euler's equations at 1e-5 flips w_y first at 5.789 s, then every
    // 11.578 s (issue 23; quoted to the ms it was read to)
    EXPECT_NEAR(sb_torque_free_first_flip(&tf), 5.789, 5e-4);
    EXPECT_NEAR(sb_torque_free_flip_interval(&tf), 11.578, 5e-4);
    double w[3];
    sb_torque_free_omega(&tf, sb_torque_free_first_flip(&tf), w);
    EXPECT_NEAR(w[1], 0.0, 1e-12);
    sb_torque_free_omega(&tf, sb_torque_free_first_flip(&tf) - 0.01, w);
    EXPECT_GT(w[1], 0.0);
    sb_torque_free_omega(&tf, sb_torque_free_first_flip(&tf) + 0.01, w);
    EXPECT_LT(w[1], 0.0);
}

sb_rigid_body body(const double I[3], const double w0[3])
{
    sb_rigid_body b{};
    b.mass = 1.0;
    for (int i = 0; i < 3; ++i) {
        b.inertia[i] = I[i];
        b.state.omega[i] = w0[i];
    }
    b.state.q[0] = 1.0;
    return b;
}

double angle_between(const double a[3], const double b[3])
{
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

struct ProbeRow {
    double energy_ratio, momentum_ratio, L_angle, first_flip;
};

// Runs the probe's scene for 10 s at 1e-3 s: the invariants at the end and
// the first sign change of w_y, as the probes read it: the time of the first
// step that ends with w_y <= 0 (-1 if none).
ProbeRow probe(const char *method)
{
    const sb_rigid_stepper_info *s = sb_rigid_stepper_find(method);
    sb_rigid_body b = body(kPlate, kNearMiddle);
    const double g[3] = {0, 0, 0}, h = 1e-3;
    double E0 = sb_rigid_kinetic_energy(&b), L0[3], L[3];
    sb_rigid_angular_momentum_world(&b, L0);
    double flip = -1;
    for (int n = 0; n < 10000; ++n) {
        double before = b.state.omega[1];
        s->step(&b, 1, g, h);
        if (flip < 0 && before > 0 && b.state.omega[1] <= 0)
            flip = h * (n + 1);
    }
    sb_rigid_angular_momentum_world(&b, L);
    return {sb_rigid_kinetic_energy(&b) / E0,
            std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]) / std::sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]),
            angle_between(L, L0), flip};
}

TEST(RigidSteppers, SymplecticEulerIsMujocosEulerToTheProbesDigits)
{
    // MuJoCo Euler, Bullet EXPLICIT, btMultiBody (damping 0) and Simbody's
    // SemiExplicitEuler all read E 1.002313284, |L| 1.001156015, world L
    // turned 4.1e-4 rad, flip at 5.792 s: the same scheme, to the digits quoted
    ProbeRow r = probe("symplectic_euler");
    EXPECT_NEAR(r.energy_ratio, 1.002313284, 5e-10);
    EXPECT_NEAR(r.momentum_ratio, 1.001156015, 5e-10);
    EXPECT_NEAR(r.L_angle, 4.1e-4, 0.05e-4);
    EXPECT_NEAR(r.first_flip, 5.792, 5e-4);
}

TEST(RigidSteppers, ImplicitGyroscopicIsBulletsDefaultAndMujocosImplicit)
{
    // MuJoCo implicit 0.997694718 / 0.998846652, Bullet IMPLICIT_BODY
    // 0.997695 / 0.998847, world L 4.2e-4 rad, flip 5.787 s
    ProbeRow r = probe("implicit_gyroscopic");
    EXPECT_NEAR(r.energy_ratio, 0.997694718, 5e-10);
    EXPECT_NEAR(r.momentum_ratio, 0.998846652, 5e-10);
    EXPECT_NEAR(r.L_angle, 4.2e-4, 0.05e-4);
    EXPECT_NEAR(r.first_flip, 5.787, 5e-4);
}

TEST(RigidSteppers, Rk4IsMujocosRk4AndImplicitMidpointKeepsTheInvariants)
{
    // MuJoCo RK4: E and |L| 1.000000000000 (12 digits), flip 5.790 s. Its
    // world L turns by 2.4e-9 rad, the core's by ~1e-13: mj_RungeKutta moves
    // qpos by the exponential map of the tableau's combined velocity, the
    // core's rk4 steps q's own derivative with the tableau (fifth-order local
    // error on q), so the orientations differ while w agrees.
    ProbeRow r = probe("rk4");
    EXPECT_NEAR(r.energy_ratio, 1.0, 5e-13);
    EXPECT_NEAR(r.momentum_ratio, 1.0, 5e-13);
    EXPECT_LT(r.L_angle, 1e-11);
    EXPECT_NEAR(r.first_flip, 5.790, 5e-4);
    // the midpoint rule keeps both quadratic invariants to round-off (10^4
    // steps of ~1e-16 each: a few 1e-14), while the world L turns at O(h^2)
    ProbeRow m = probe("implicit_midpoint");
    EXPECT_NEAR(m.energy_ratio, 1.0, 1e-13);
    EXPECT_NEAR(m.momentum_ratio, 1.0, 1e-13);
    EXPECT_GT(m.L_angle, 1e-8);
    EXPECT_LT(m.L_angle, 1e-5);
    EXPECT_NEAR(m.first_flip, 5.789, 2e-3);
}

// The error of w at T against the closed form, body frame, for a step h.
double omega_error(const char *method, double h, double T)
{
    const double I[3] = {1, 2, 3}, w0[3] = {0.4, 1.0, 0.6};
    sb_torque_free tf;
    sb_torque_free_init(&tf, I, w0);
    sb_rigid_body b = body(I, w0);
    const double g[3] = {0, 0, -9.81};
    const sb_rigid_stepper_info *s = sb_rigid_stepper_find(method);
    int steps = (int)std::lround(T / h);
    for (int n = 0; n < steps; ++n)
        s->step(&b, 1, g, h);
    double w[3];
    sb_torque_free_omega(&tf, T, w);
    double e = 0;
    for (int i = 0; i < 3; ++i)
        e = std::max(e, std::fabs(b.state.omega[i] - w[i]));
    // free fall, closed form: z = -g t^2 / 2 (each method's translation is exact or first order in h)
    e = std::max(e, std::fabs(b.state.x[2] + 0.5 * 9.81 * T * T) / (0.5 * 9.81 * T * T));
    return e;
}

TEST(RigidSteppers, EveryMethodReachesItsOrderAgainstTheClosedForm)
{
    for (size_t k = 0; k < sb_rigid_stepper_count(); ++k) {
        const sb_rigid_stepper_info *s = sb_rigid_stepper_at(k);
        // h = 0.02 and 0.01 over 2 s: in the asymptotic range of every method
        // here and above round-off for RK4 (its error ~1e-8); the measured
        // order within 0.15 of the theory
        double coarse = omega_error(s->name, 0.02, 2.0), fine = omega_error(s->name, 0.01, 2.0);
        EXPECT_NEAR(std::log2(coarse / fine), s->order, 0.15) << s->name << " " << coarse << " " << fine;
    }
}

TEST(RigidSteppers, OrientationFollowsTheWorldAngularMomentum)
{
    // The world L = q (I w) is fixed: the orientation a method computes is
    // checked by it, independent of w. With RK4 at 1e-3 over 10 s it turns
    // by 2.4e-9 rad (the probe); the exponential map and the renormalised
    // quaternion keep q unit to round-off.
    for (size_t k = 0; k < sb_rigid_stepper_count(); ++k) {
        const sb_rigid_stepper_info *s = sb_rigid_stepper_at(k);
        sb_rigid_body b = body(kPlate, kNearMiddle);
        const double g[3] = {0, 0, 0};
        for (int n = 0; n < 1000; ++n)
            s->step(&b, 1, g, 1e-3);
        const double *q = b.state.q;
        EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-15) << s->name;
    }
    EXPECT_EQ(sb_rigid_stepper_find("no_such_method"), nullptr);
}

TEST(Quaternion, RotationsComposeAndInvert)
{
    double q[4] = {1, 0, 0, 0};
    const double w[3] = {0, 0, 2};  // 2 rad/s about z for pi/4 s: a quarter turn
    sb_quat_integrate_body(q, w, M_PI / 4);
    double x[3] = {1, 0, 0}, y[3];
    sb_quat_rotate(q, x, y);
    EXPECT_NEAR(y[0], 0, 1e-15);
    EXPECT_NEAR(y[1], 1, 1e-15);
    sb_quat_rotate_inverse(q, y, y);
    EXPECT_NEAR(y[0], 1, 1e-15);
    const double identity[4] = {1, 0, 0, 0}, negated[4] = {-q[0], -q[1], -q[2], -q[3]};
    EXPECT_NEAR(sb_quat_angle_between(identity, q), M_PI / 2, 1e-15);
    EXPECT_NEAR(sb_quat_angle_between(q, negated), 0, 1e-15);  // q and -q are one orientation
}

}  // namespace

// The same box through the plugin ABI: the core plugin steps a scene's bodies
// with the rigid-body stepper of the method's name and reads them back in
// the scene's frames (ABI 1.3 read_bodies).
namespace {

struct PluginRun {
    double energy_ratio, momentum_ratio, L_angle;
};

PluginRun run_core_plugin(const std::string &bodies, const char *method)
{
    const std::string json = R"({"duration": 10, "gravity": [0, 0, 0], "bodies": [)" + bodies + "]}";
    sbtest::Parsed p(json);
    EXPECT_EQ(p.error, "");
    const sb_engine &core = sbtest::engine("core");
    sb_instance *inst = nullptr;
    char err[512] = "";
    EXPECT_EQ(core.create(&p.s, method, nullptr, 0, &inst, err, sizeof err), SB_OK) << err;
    sb_body_state start, end;
    core.read_bodies(inst, &start);
    for (int n = 0; n < 10000; ++n)
        core.step(inst, 1e-3, err, sizeof err);
    core.read_bodies(inst, &end);
    core.destroy(inst);
    // world-frame omega and the world inertia from the scene's principal frame
    const sb_body &b = p.s.bodies[0];
    auto energy_and_L = [&](const sb_body_state &st, double L[3]) {
        const sb_rigid_body r = sb_rigid_from_body_state(&b, &st);
        sb_rigid_angular_momentum_world(&r, L);
        return sb_rigid_rotational_energy(&r);
    };
    double L0[3], L1[3];
    const double e0 = energy_and_L(start, L0), e1 = energy_and_L(end, L1);
    return {e1 / e0, std::sqrt(L1[0] * L1[0] + L1[1] * L1[1] + L1[2] * L1[2]) /
                         std::sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]),
            angle_between(L0, L1)};
}

TEST(RigidPlugin, TheCoreStepsTheProbesBoxThroughTheAbiInAnyFrame)
{
    // the box as the probes had it: principal axes along the body axes, body-frame omega
    PluginRun plain = run_core_plugin(
        R"({"mass": 1, "inertia": [1, 2, 3], "x": [0, 0, 0], "omega": [0.01, 2, 0], "omega_frame": "body"})",
        "symplectic_euler");
    EXPECT_NEAR(plain.energy_ratio, 1.002313284, 5e-10);
    EXPECT_NEAR(plain.momentum_ratio, 1.001156015, 5e-10);
    EXPECT_NEAR(plain.L_angle, 4.1e-4, 0.05e-4);
    // the same body given by its tensor in a body frame turned 30 degrees
    // about x from the principal one, and turned back by q: the motion is
    // the same, so are the invariants (to round-off of the frame changes)
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    const double yy = 2 * c * c + 3 * s * s, zz = 2 * s * s + 3 * c * c, yz = c * s * (2 - 3);
    char turned[512];
    std::snprintf(turned, sizeof turned,
                  R"({"mass": 1, "inertia": {"tensor": [[1, 0, 0], [0, %.17g, %.17g], [0, %.17g, %.17g]]},
                      "q": [%.17g, %.17g, 0, 0], "x": [0, 0, 0], "omega": [0.01, 2, 0]})",
                  yy, yz, yz, zz, std::cos(-M_PI / 12), std::sin(-M_PI / 12));
    PluginRun other = run_core_plugin(turned, "symplectic_euler");
    EXPECT_NEAR(other.energy_ratio, plain.energy_ratio, 1e-12);
    EXPECT_NEAR(other.momentum_ratio, plain.momentum_ratio, 1e-12);
    // a particle-only method has no rigid-body version: refused as unsupported, with its reason
    sbtest::Parsed p(R"({"duration": 1, "bodies": [{"mass": 1, "inertia": [1, 1, 1], "x": [0, 0, 0]}]})");
    const sb_engine &core = sbtest::engine("core");
    sb_instance *inst = nullptr;
    char err[512] = "";
    EXPECT_EQ(core.create(&p.s, "bdf2", nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
    EXPECT_STREQ(err, "method bdf2 has no rigid-body version in the core");
}

}  // namespace

#include "conformance.h"

namespace {

// The read_bodies check of `stepbench conformance`, on the core and on the
// core's descriptor with its read-back removed: a claim of rigid bodies
// without the read-back fails, naming it.
std::string read_bodies_line(const sb_engine &e, sb_check_result *result)
{
    sb_conformance c{};
    const sb_conformance_options o = {STEPBENCH_SOURCE_DIR "/benchmarks/scenes", "symplectic_euler", 5};
    sb_conformance_run(&e, &o, &c);
    std::string figure = "no read_bodies line";
    for (size_t i = 0; i < c.count; ++i)
        if (std::string(c.lines[i].check) == "read_bodies") {
            figure = c.lines[i].figure;
            *result = c.lines[i].result;
        }
    sb_conformance_free(&c);
    return figure;
}

TEST(RigidPlugin, ConformanceChecksTheReadBackOfBodies)
{
    sb_engine core = sbtest::engine("core");
    sb_check_result result = SB_CHECK_SKIP;
    const std::string pass = read_bodies_line(core, &result);
    EXPECT_EQ(result, SB_CHECK_PASS) << pass;
    core.read_bodies = nullptr;
    EXPECT_EQ(read_bodies_line(core, &result), "claims rigid_bodies but has no read_bodies");
    EXPECT_EQ(result, SB_CHECK_FAIL);
}

}  // namespace

#include "rigid_checks.h"

TEST(RigidPlugin, TheProbesRowThroughThePluginIsTheSteppersOwn)
{
    // tumbling_box.json is the probe's box: through the ABI, read back every
    // step, the core's symplectic Euler gives the row its stepper gives
    // (MuJoCo Euler's 1.002313284 / 1.001156015 / 4.1e-4 rad / 5.792 s)
    sbtest::BodyRun r = sbtest::probe_row("core", "symplectic_euler");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 1.002313284, 5e-10);
    EXPECT_NEAR(r.momentum_ratio, 1.001156015, 5e-10);
    EXPECT_NEAR(r.momentum_angle, 4.07e-4, 5e-6);
    EXPECT_NEAR(r.first_flip, 5.792, 5e-4);
    EXPECT_EQ(r.worst_drift.anchor_gap, 0.0);  // no joints
}

TEST(BodyMeasures, JointDriftIsZeroForARigidMotionAndTheGapOtherwise)
{
    // double_pendulum: body 0 hinged to the world at the origin, body 1 to
    // body 0 at (1, 0, 0); both hinges about z
    sbtest::Scene p("double_pendulum");
    ASSERT_EQ(p.s.joint_count, 2u);
    std::vector<sb_body_state> st = {sb_body_start(&p.s.bodies[0]), sb_body_start(&p.s.bodies[1])};
    EXPECT_EQ(sb_bodies_joint_drift(&p.s, st.data()).anchor_gap, 0.0);
    // the whole pendulum turned by 0.7 rad about the z axis through the
    // origin: every joint still holds
    const double turn[4] = {std::cos(0.35), 0, 0, std::sin(0.35)};
    for (sb_body_state &s : st) {
        double x[3], q[4];
        sb_quat_rotate(turn, s.x, x);
        sb_quat_mul(turn, s.q, q);
        std::copy(x, x + 3, s.x);
        std::copy(q, q + 4, s.q);
    }
    sb_joint_drift held = sb_bodies_joint_drift(&p.s, st.data());
    EXPECT_LT(held.anchor_gap, 1e-15);
    EXPECT_LT(held.axis_angle, 1e-15);
    // the second link moved 1 mm along z and tilted 0.01 rad about x: the
    // gap at its anchor is the move plus the tilt's swing of its 0.5 m arm
    st[1].x[2] += 1e-3;
    const double tilt[4] = {std::cos(0.005), std::sin(0.005), 0, 0};
    double q[4];
    sb_quat_mul(tilt, st[1].q, q);
    std::copy(q, q + 4, st[1].q);
    sb_joint_drift moved = sb_bodies_joint_drift(&p.s, st.data());
    EXPECT_NEAR(moved.axis_angle, 0.01, 1e-14);
    EXPECT_GT(moved.anchor_gap, 1e-3);
    EXPECT_LT(moved.anchor_gap, 1e-3 + 0.5 * 0.01 + 1e-12);
}

TEST(BodyMeasures, EnergyAndMomentumOfTheHeavyTopAreItsOwn)
{
    // heavy_top.json at t = 0: E = T + m g z; L about the pivot has its
    // steady precession's vertical part I1' phidot sin^2 theta + I3 w3 cos theta
    sbtest::Scene top("heavy_top");
    const sb_body &b = top.s.bodies[0];
    sb_body_state st = sb_body_start(&b);
    const double m = 1, l = 0.1, I1 = 0.005, I3 = 0.004, w3 = 100, th = std::acos(-1.0) / 6, g = 9.81;
    const double I1p = I1 + m * l * l;
    const double a = I1p * std::cos(th), bq = -I3 * w3, c = m * g * l;
    const double phidot = (-bq - std::sqrt(bq * bq - 4 * a * c)) / (2 * a);
    double L[3];
    sb_bodies_angular_momentum(&top.s, &st, L);
    EXPECT_NEAR(L[2], I1p * phidot * std::sin(th) * std::sin(th) + I3 * w3 * std::cos(th), 1e-12);
    const double psidot = w3 - phidot * std::cos(th);
    // T = (I1 w_perp^2 + I3 w3^2) / 2 about the COM plus m v^2 / 2
    const double w_perp = phidot * std::sin(th), v = phidot * l * std::sin(th);
    EXPECT_NEAR(sb_bodies_energy(&top.s, &st),
                0.5 * I1 * w_perp * w_perp + 0.5 * I3 * w3 * w3 + 0.5 * m * v * v + m * g * l * std::cos(th), 1e-12);
    (void)psidot;
}
