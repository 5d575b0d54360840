// The rigid-body scenes' closed forms (body_reference.h) checked against
// what defines them: the symmetric top's orientation written out, Euler's
// and Newton's laws by finite differences, the invariants, the joints,
// rolling without slip and the cradle's momentum and energy.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

extern "C" {
#include "body_measures.h"
#include "stepbench/body_reference.h"
#include "stepbench/quaternion.h"
#include "stepbench/rigid_body.h"
}

#include "support.h"

namespace {

struct Reference {
    sb_body_reference r{};
    char why[160] = "";
    Reference(const sb_scene &s) { sb_body_reference_detect(&s, s.duration, &r, why, sizeof why); }
    ~Reference() { sb_body_reference_free(&r); }
    sb_body_state at(double t, size_t i = 0) const
    {
        std::vector<sb_body_state> out(r.scene->body_count);
        sb_body_reference_eval(&r, t, out.data());
        return out[i];
    }
};

double norm(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

TEST(BodyReference, TheSymmetricTopsOrientationIsItsClosedForm)
{
    // symmetric_top_free: I = (2, 2, 3), w0 = (1, 0, 5) in the body. Written
    // out: q(t) = R_L(|L| t / I1) q0 R_e3(-Omega t), Omega = (I3 - I1) w3 / I1
    // (the body turns about the fixed L at |L|/I1 while the body-frame w
    // precesses at Omega about e3). The Magnus table must agree to 1e-11 rad
    // over 10 s (its 1e4 steps of 1e-3 s are exact turns here, w's length
    // being constant: the error is their rounding, measured 1.0e-12 at 10 s).
    sbtest::Scene s("symmetric_top_free");
    Reference ref(s.s);
    ASSERT_EQ(ref.r.form, SB_BODY_FORM_TORQUE_FREE) << ref.why;
    const double I1 = 2, I3 = 3, w1 = 1, w3 = 5, Omega = (I3 - I1) * w3 / I1;
    const double L_body[3] = {I1 * w1, 0, I3 * w3}, L = norm(L_body);
    const double l[3] = {L_body[0] / L, L_body[1] / L, L_body[2] / L};  // q0 = identity: world = body at t = 0
    for (double t : {0.0, 0.37, 2.5, 9.999}) {
        const double a = L * t / I1, b = -Omega * t;
        const double about_L[4] = {std::cos(a / 2), std::sin(a / 2) * l[0], std::sin(a / 2) * l[1], std::sin(a / 2) * l[2]};
        const double about_e3[4] = {std::cos(b / 2), 0, 0, std::sin(b / 2)};
        double q[4];
        sb_quat_mul(about_L, about_e3, q);
        const sb_body_state st = ref.at(t);
        EXPECT_LT(sb_quat_angle_between(q, st.q), 1e-11) << "t = " << t;
    }
}

TEST(BodyReference, TheTumblingBoxKeepsItsInvariantsAndSolvesEulersEquations)
{
    // tumbling_box: E and world L constant to rounding (the Magnus steps are
    // exact rotations; measured 1e-15); and dq/dt by central differences of
    // the table equals q (0, w) / 2 with the closed form's w (to the
    // difference's h^2 error, ~1e-9 at h = 1e-4).
    sbtest::Scene s("tumbling_box");
    Reference ref(s.s);
    ASSERT_EQ(ref.r.form, SB_BODY_FORM_TORQUE_FREE) << ref.why;
    const sb_body_state st0 = ref.at(0);
    double L0[3];
    sb_bodies_angular_momentum(&s.s, &st0, L0);
    const double E0 = sb_bodies_energy(&s.s, &st0);
    for (double t : {1.0, 5.789, 9.5}) {
        const sb_body_state st = ref.at(t);
        double L[3];
        sb_bodies_angular_momentum(&s.s, &st, L);
        EXPECT_NEAR(sb_bodies_energy(&s.s, &st) / E0, 1.0, 1e-13);
        EXPECT_LT(sb_vector_angle(L, L0), 1e-12) << "t = " << t;
        const double h = 1e-4;
        const sb_body_state a = ref.at(t - h), b = ref.at(t + h);
        const sb_rigid_body rb = sb_rigid_from_body_state(&s.s.bodies[0], &st);
        const double w[4] = {0, rb.state.omega[0], rb.state.omega[1], rb.state.omega[2]};
        double dq[4];
        sb_quat_mul(rb.state.q, w, dq);
        for (int d = 0; d < 4; ++d)
            EXPECT_NEAR((b.q[d] - a.q[d]) / (2 * h), 0.5 * dq[d], 1e-8) << "t = " << t << ", q[" << d << "]";
    }
}

TEST(BodyReference, TheLargePendulumSwingsToItsMirrorAndKeepsItsEnergyAndJoint)
{
    // pendulum_large: released at 170 degrees, it is at -170 degrees half a
    // period later (period 4K(k)/w0), at rest there; E constant; the hinge
    // holds exactly (the closed form turns about the anchor).
    sbtest::Scene s("pendulum_large");
    Reference ref(s.s);
    ASSERT_EQ(ref.r.form, SB_BODY_FORM_PENDULUM) << ref.why;
    // m g d / I_pivot = 9.81 * 0.5 / (1/12 + 1/4), to the 16 digits the scene's positions are written with
    EXPECT_NEAR(ref.r.w0 * ref.r.w0, 14.715, 1e-11);
    const double half = 2 * ref.r.quarter / ref.r.w0;
    const sb_body_state mirror = ref.at(half), st0 = ref.at(0);
    EXPECT_NEAR(mirror.x[0], -s.s.bodies[0].x[0], 1e-12);
    EXPECT_NEAR(mirror.x[1], s.s.bodies[0].x[1], 1e-12);
    EXPECT_LT(norm(mirror.omega), 1e-10);
    const double E0 = sb_bodies_energy(&s.s, &st0);
    for (double t : {0.3, 1.7, half, 7.0}) {
        const sb_body_state st = ref.at(t);
        EXPECT_NEAR(sb_bodies_energy(&s.s, &st) - E0, 0.0, 1e-12) << "t = " << t;
        sb_joint_drift d = sb_bodies_joint_drift(&s.s, &st);
        EXPECT_LT(d.anchor_gap, 1e-14);
        EXPECT_LT(d.axis_angle, 1e-14);
    }
}

TEST(BodyReference, TheSteadyTopObeysTheTorqueOfGravity)
{
    // heavy_top: dL/dt about the pivot (central differences, h = 1e-5:
    // error ~h^2 |L'''| ~ 1e-9) equals r x m g; E constant; the ball joint holds.
    sbtest::Scene s("heavy_top");
    Reference ref(s.s);
    ASSERT_EQ(ref.r.form, SB_BODY_FORM_STEADY_TOP) << ref.why;
    const sb_body_state st0 = ref.at(0);
    const double E0 = sb_bodies_energy(&s.s, &st0);
    for (double t : {0.0, 0.4, 3.3}) {
        const double h = 1e-5;
        const sb_body_state st = ref.at(t), a = ref.at(t - h > 0 ? t - h : 0), b = ref.at(t + h);
        const double span = (t - h > 0 ? 2 * h : h);
        double La[3], Lb[3];
        sb_bodies_angular_momentum(&s.s, &a, La);
        sb_bodies_angular_momentum(&s.s, &b, Lb);
        const double m = s.s.bodies[0].mass, *g = s.s.gravity, *x = st.x;
        const double torque[3] = {m * (x[1] * g[2] - x[2] * g[1]), m * (x[2] * g[0] - x[0] * g[2]),
                                  m * (x[0] * g[1] - x[1] * g[0])};
        for (int d = 0; d < 3; ++d)
            EXPECT_NEAR((Lb[d] - La[d]) / span, torque[d], t > 0 ? 1e-6 : 1e-3) << "t = " << t << ", axis " << d;
        EXPECT_NEAR(sb_bodies_energy(&s.s, &st) / E0, 1.0, 1e-12);
        EXPECT_LT(sb_bodies_joint_drift(&s.s, &st).anchor_gap, 1e-14);
    }
}

TEST(BodyReference, ScenesWithoutAClosedFormSayWhy)
{
    for (const char *name : {"double_pendulum", "hinge_chain"}) {
        sbtest::Scene s(name);
        Reference ref(s.s);
        EXPECT_EQ(ref.r.form, SB_BODY_FORM_NONE) << name;
        EXPECT_STREQ(ref.why, "jointed bodies other than one body on one hinge to the world") << name;
    }
}

namespace {

double length(const double a[3])
{
    return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

// The slip v + w x (-r n) of a sphere on a plane of normal n.
double slip_of(const sb_body_state &b, const double n[3], double r)
{
    const double arm[3] = {-r * n[0], -r * n[1], -r * n[2]};
    const double u[3] = {b.v[0] + b.omega[1] * arm[2] - b.omega[2] * arm[1],
                         b.v[1] + b.omega[2] * arm[0] - b.omega[0] * arm[2],
                         b.v[2] + b.omega[0] * arm[1] - b.omega[1] * arm[0]};
    return length(u);
}

TEST(BodyReference, TheRollingSphereRollsAtFiveSeventhsOfGSinThetaKeepingItsEnergy)
{
    sbtest::Scene s("rolling_sphere");
    Reference ref(s.s);
    ASSERT_EQ(ref.r.form, SB_BODY_FORM_SPHERE_ON_PLANE) << ref.why;
    const double *n = s.s.colliders[0].normal, a = 5.0 / 7.0 * 9.81 * 0.5, r = 0.1, span = 1e-4;
    const sb_body_state st0 = ref.at(0.0);
    const double E0 = sb_bodies_energy(&s.s, &st0);
    for (double t : {0.5, 1.0, 1.9}) {
        const sb_body_state b = ref.at(t), before = ref.at(t - span), after = ref.at(t + span);
        EXPECT_LT(slip_of(b, n, r), 1e-13) << t;
        // the acceleration by central differences of the centre
        double acc[3];
        for (int d = 0; d < 3; ++d)
            acc[d] = (after.x[d] - 2 * b.x[d] + before.x[d]) / (span * span);
        EXPECT_NEAR(length(acc), a, 1e-6) << t;
        // the centre stays r off the plane, and the turn's rate is the read-back w
        EXPECT_NEAR(b.x[0] * n[0] + b.x[1] * n[1] + b.x[2] * n[2], r, 1e-14) << t;  // 2.3e-15 at 1.9 s, 6 m on
        EXPECT_NEAR(sb_quat_angle_between(before.q, after.q) / (2 * span), length(b.omega), 1e-6) << t;
        // rolling without slipping does no work: E kept
        EXPECT_NEAR(sb_bodies_energy(&s.s, &b), E0, 1e-12) << t;
    }
}

TEST(BodyReference, TheSlidingSphereStopsSlippingAtTStarAndRollsAtFiveSeventhsV0)
{
    sbtest::Scene s("sliding_to_rolling");
    Reference ref(s.s);
    ASSERT_EQ(ref.r.form, SB_BODY_FORM_SPHERE_ON_PLANE) << ref.why;
    const double *n = s.s.colliders[0].normal, tstar = 2 * 2.0 / (7 * 0.2 * 9.81);
    EXPECT_NEAR(ref.r.t1, tstar, 1e-15);
    EXPECT_GT(slip_of(ref.at(tstar - 1e-6), n, 0.1), 0.0);
    EXPECT_LT(slip_of(ref.at(tstar), n, 0.1), 1e-14);
    EXPECT_LT(slip_of(ref.at(0.9), n, 0.1), 1e-14);
    EXPECT_NEAR(length(ref.at(0.9).v), 5.0 / 7.0 * 2.0, 1e-14);
    // friction's work while sliding: the energy lost is 1/7 m v0^2 (2/7 of it)
    const sb_body_state a = ref.at(0.0), b = ref.at(1.0);
    EXPECT_NEAR(sb_bodies_energy(&s.s, &a) - sb_bodies_energy(&s.s, &b), 2.0 / 7.0 * 0.5 * 4.0, 1e-13);
}

TEST(BodyReference, TheCradleKeepsMomentumAndEnergyAndSendsOnlyTheLastBall)
{
    sbtest::Scene s("newtons_cradle");
    Reference ref(s.s);
    ASSERT_EQ(ref.r.form, SB_BODY_FORM_CRADLE) << ref.why;
    EXPECT_NEAR(ref.r.t1, 0.01, 1e-15);
    for (double t : {0.005, 0.2, 0.5}) {
        std::vector<sb_body_state> out(5);
        sb_body_reference_eval(&ref.r, t, out.data());
        double p = 0, E = 0;
        for (const sb_body_state &b : out) {
            p += b.v[0];
            E += 0.5 * b.v[0] * b.v[0];
        }
        EXPECT_EQ(p, 1.0) << t;
        EXPECT_EQ(E, 0.5) << t;
        EXPECT_NEAR(out[4].x[0], t < 0.01 ? 0.4 : 0.4 + (t - 0.01), 1e-15) << t;
    }
    // with e < 1 the form claims nothing
    s.s.contact.restitution = 0.9;
    Reference lossy(s.s);
    EXPECT_EQ(lossy.r.form, SB_BODY_FORM_NONE);
    EXPECT_STREQ(lossy.why, "a row of balls under gravity or with e < 1 (the cradle's form takes e = 1)");
}

}  // namespace

TEST(BodyReference, TheBoxSlidesDownItsSlopeAtGSinThetaMinusMuCosThetaOrStays)
{
    // 30 degrees: tan = 0.577 > mu 0.3 slides, < mu 0.8 holds
    const double th = M_PI / 6, slide = 9.81 * (std::sin(th) - 0.3 * std::cos(th)), span = 1e-3;
    for (const char *name : {"incline_slide", "incline_slide_turned", "incline_slide_2d"}) {
        sbtest::Scene s(name);
        Reference ref(s.s);
        ASSERT_EQ(ref.r.form, SB_BODY_FORM_BOX_ON_PLANE) << name << ": " << ref.why;
        const double *n = s.s.colliders[0].normal;
        const sb_body_state b0 = ref.at(0.0), b = ref.at(0.8), before = ref.at(0.8 - span), after = ref.at(0.8 + span);
        double acc[3], down[3], fall = 0;
        for (int d = 0; d < 3; ++d) {
            acc[d] = (after.x[d] - 2 * b.x[d] + before.x[d]) / (span * span);
            down[d] = s.s.gravity[d] + 9.81 * std::cos(th) * n[d];  // g along the slope
            fall += (b.x[d] - b0.x[d]) * n[d];
        }
        EXPECT_NEAR(length(acc), slide, 1e-9) << name;
        // straight down the slope (the turned slope too), on the plane, not turning
        double off = 0;
        for (int d = 0; d < 3; ++d)
            off = std::fmax(off, std::fabs(acc[d] / slide - down[d] / length(down)));
        EXPECT_LT(off, 1e-9) << name;
        EXPECT_NEAR(fall, 0.0, 1e-15) << name;
        EXPECT_LT(sb_quat_angle_between(b0.q, b.q), 1e-15) << name;  // the identity turn times q0: 6.9e-18
        EXPECT_EQ(length(b.omega), 0.0) << name;
    }
    for (const char *name : {"incline_stick", "incline_stick_turned", "incline_stick_2d"}) {
        sbtest::Scene s(name);
        Reference ref(s.s);
        ASSERT_EQ(ref.r.form, SB_BODY_FORM_BOX_ON_PLANE) << name << ": " << ref.why;
        EXPECT_STREQ(sb_body_reference_describe(&ref.r),
                     "closed form: box held by friction on its slope (tan theta <= mu: it stays)");
        const sb_body_state b0 = ref.at(0.0), b = ref.at(10.0);
        for (int d = 0; d < 3; ++d)
            EXPECT_EQ(b.x[d], b0.x[d]) << name;
        EXPECT_EQ(length(b.v), 0.0) << name;
    }
    // a box tipped off its face has no form
    sbtest::Scene s("incline_slide");
    s.s.bodies[0].q[0] = 1, s.s.bodies[0].q[1] = s.s.bodies[0].q[2] = s.s.bodies[0].q[3] = 0;
    Reference tipped(s.s);
    EXPECT_EQ(tipped.r.form, SB_BODY_FORM_NONE);
    EXPECT_STREQ(tipped.why, "a box not resting on a face");
}

TEST(BodyReference, TheDiscRollsAsTheBallWhenItsMomentIsTwoFifthsMRSquared)
{
    // 2-D: only I_z turns the disc; the scenes set it to (2/5) m r^2
    sbtest::Scene rolling("rolling_sphere_2d"), ball("rolling_sphere"), sliding("sliding_to_rolling_2d");
    Reference r2(rolling.s), r3(ball.s), s2(sliding.s);
    ASSERT_EQ(r2.r.form, SB_BODY_FORM_SPHERE_ON_PLANE) << r2.why;
    ASSERT_EQ(s2.r.form, SB_BODY_FORM_SPHERE_ON_PLANE) << s2.why;
    for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(r2.r.a1[d], r3.r.a1[d], 1e-14) << d;
        EXPECT_NEAR(r2.r.alpha1[d], r3.r.alpha1[d], 1e-13) << d;
    }
    EXPECT_NEAR(s2.r.t1, 2 * 2.0 / (7 * 0.2 * 9.81), 1e-15);
    EXPECT_NEAR(length(s2.at(0.9).v), 5.0 / 7.0 * 2.0, 1e-14);
    // the friction turns the disc by its own moment: rolling from t* (w = v / r)
    const double up[3] = {0, 1, 0};
    EXPECT_LT(slip_of(s2.at(0.9), up, 0.1), 1e-13);
    EXPECT_NEAR(length(s2.at(0.9).omega), 5.0 / 7.0 * 2.0 / 0.1, 1e-12);
}
