// physx's rigid bodies and joints through its adapter (issue 23): the
// probe rows of gyro_off, gyro_on and articulation (PhysX has no row in the
// issue's table: these figures were measured here, float, PGS unless said),
// the read-back's frames, the pendulum against its closed form, the hinge
// chain's drift and energy, and what the rigid-body methods refuse.
#include "rigid_checks.h"
#include "contact_checks.h"

#include "stepbench/elliptic.h"

#include <cstdio>
#include <cstring>

namespace {

using sbtest::BodyRun;
using sbtest::Scene;

const char *const kMethods[] = {"gyro_off", "gyro_on", "articulation"};

// pendulum_large's angle from hanging straight down (-y), from the centre
// of mass about the pivot at the origin.
double pendulum_angle(const sb_body_state &b) { return std::atan2(b.x[0], -b.x[1]); }

struct PendulumRun {
    double worst_theta_error = 0;  // rad, over the run, against the closed form
    double period = NAN;           // s, between the first and third passes through the bottom
    double energy_ratio = NAN;     // E(10 s) / E(0)
    std::string error;
};

// pendulum_large on physx/method at dt for its 10 s: theta(t) against
// 2 arcsin(k sn(K - w0 t, k)), w0^2 = m g d / I_pivot = 14.715 s^-2, and the
// period from the passes through the bottom (linearly interpolated).
PendulumRun pendulum(const char *method, double dt, std::vector<sb_option> options = {})
{
    Scene scene("pendulum_large");
    PendulumRun run;
    const sb_engine &e = sbtest::engine("physx");
    char err[512] = "";
    sb_instance *inst = nullptr;
    if (e.create(&scene.s, method, options.data(), options.size(), &inst, err, sizeof err) != SB_OK) {
        run.error = err;
        return run;
    }
    sb_body_state b{};
    e.read_bodies(inst, &b);
    const double e0 = sb_bodies_energy(&scene.s, &b);
    const double theta0 = pendulum_angle(b), k = std::sin(theta0 / 2), m = k * k;
    const double K = sb_elliptic_k(m), w0 = std::sqrt(14.715);
    std::vector<double> passes;
    double before = theta0;
    const long steps = std::lround(scene.s.duration / dt);
    for (long i = 1; i <= steps; ++i) {
        if (e.step(inst, dt, err, sizeof err) != SB_OK) {
            run.error = err;
            break;
        }
        e.read_bodies(inst, &b);
        const double t = double(i) * dt, theta = pendulum_angle(b);
        double sn, cn, dn;
        sb_jacobi(K - w0 * t, m, &sn, &cn, &dn);
        run.worst_theta_error = std::fmax(run.worst_theta_error, std::fabs(theta - 2 * std::asin(k * sn)));
        if ((before > 0) != (theta > 0) && std::fabs(theta) < 1)  // through the bottom, not over the top
            passes.push_back(t - dt * theta / (theta - before));
        before = theta;
    }
    run.energy_ratio = sb_bodies_energy(&scene.s, &b) / e0;
    e.destroy(inst);
    if (passes.size() >= 3)
        run.period = passes[2] - passes[0];
    return run;
}

// The exact period 4 K(k) / w0 of pendulum_large (170 degrees): 3.995546 s.
double exact_period()
{
    const double k = std::sin(170.0 / 2 * M_PI / 180);
    return 4 * sb_elliptic_k(k * k) / std::sqrt(14.715);
}

double norm3(const double *a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// The largest difference between the states read back at the start and
// the scene's bodies (x, v, world omega; q up to its sign).
double start_error(const sb_scene &s, const std::vector<sb_body_state> &start)
{
    double worst = 0;
    for (size_t i = 0; i < s.body_count; ++i) {
        const sb_body &b = s.bodies[i];
        const sb_body_state &st = start[i];
        double dot = 0;
        for (int d = 0; d < 4; ++d)
            dot += st.q[d] * b.q[d];
        for (int d = 0; d < 4; ++d)
            worst = std::fmax(worst, std::fabs((dot < 0 ? -st.q[d] : st.q[d]) - b.q[d]));
        for (int d = 0; d < 3; ++d) {
            worst = std::fmax(worst, std::fabs(st.x[d] - b.x[d]));
            worst = std::fmax(worst, std::fabs(st.v[d] - b.v[d]));
            worst = std::fmax(worst, std::fabs(st.omega[d] - b.omega[d]));
        }
    }
    return worst;
}

// hinge_chain's energy above its rest hanging straight down: it starts
// level (E(0) = 0 with the potential's zero at y = 0, so E's own ratio is
// 0/0), each link's centre at depth x_i(0) when hanging; the ratio
// (E(end) - E_hang) / (E(0) - E_hang) is 1 for an exact run.
double chain_energy_ratio(const sb_scene &s, const BodyRun &r)
{
    double hang = 0;
    for (size_t i = 0; i < s.body_count; ++i)
        hang -= s.bodies[i].mass * 9.81 * s.bodies[i].x[0];
    return (sb_bodies_energy(&s, r.end.data()) - hang) / (sb_bodies_energy(&s, r.start.data()) - hang);
}

sb_status create_status(const sb_scene &s, const char *method, std::vector<sb_option> options, std::string *why)
{
    const sb_engine &e = sbtest::engine("physx");
    char err[512] = "";
    sb_instance *inst = nullptr;
    const sb_status st = e.create(&s, method, options.data(), options.size(), &inst, err, sizeof err);
    if (inst)
        e.destroy(inst);
    *why = err;
    return st;
}

}  // namespace

// The probe row of gyro_off (PhysX's default): with no gyroscopic term
// omega stays (0.01, 2, 0) in the world, the exp map turns the body about
// it, so E and |L| are kept to float's rounding and the world L turns
// while the body never flips. Measured: E 0.999999999, |L| 0.999999999,
// L's angle 2.721e-3 rad, no flip in 10 s.
TEST(RigidPhysx, ProbeGyroOffKeepsEAndLButTurnsLAndNeverFlips)
{
    const BodyRun r = sbtest::probe_row("physx", "gyro_off");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 1.0, 1e-7);    // measured 1 - 1e-9: float rounding of a constant omega
    EXPECT_NEAR(r.momentum_ratio, 1.0, 1e-7);  // the same
    EXPECT_NEAR(r.momentum_angle, 2.721e-3, 0.01e-3);  // measured 2.721e-3 (ODE and Bullet off: 2.7e-3)
    EXPECT_LT(r.first_flip, 0) << "gyro_off flipped at " << r.first_flip << " s";
}

// gyro_on (eENABLE_GYROSCOPIC_FORCES): the explicit step L' = L - h w x L
// rescaled to |L|, in float. Measured: E 1.000034005, |L| 1.000033041
// (the rescale in float: 3e-9 a step), L's angle 4.077e-4 rad, first flip
// 5.792 s (closed form 5.789013: +3.0e-3, as MuJoCo Euler's 5.792). The
// core's symplectic Euler (same explicit term, no rescale) gains E 2.3e-3:
// not the same scheme, so no digits are shared with it.
TEST(RigidPhysx, ProbeGyroOnFlipsNearTheClosedForm)
{
    const BodyRun r = sbtest::probe_row("physx", "gyro_on");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 1.000034, 5e-6);    // measured 1.000034005; float rounding moves the last digits
    EXPECT_NEAR(r.momentum_ratio, 1.000033, 5e-6);  // measured 1.000033041
    EXPECT_NEAR(r.momentum_angle, 4.077e-4, 0.05e-4);  // measured 4.077e-4
    EXPECT_NEAR(r.first_flip, sbtest::kProbeFirstFlip, 4e-3);  // measured 5.792: 3.0e-3 late, one step of slack
    const BodyRun core = sbtest::probe_row("core", "symplectic_euler");
    EXPECT_GT(std::fabs(core.energy_ratio - r.energy_ratio), 1e-3);  // 1.002313 vs 1.000034: the rescale is PhysX's own
}

// articulation: a free root link; the articulation's bias force holds
// w x I w explicitly (no rescale). Measured: E 0.999990144, |L|
// 0.999997046, L's angle 4.031e-4 rad, first flip 5.793 s (+4.0e-3).
TEST(RigidPhysx, ProbeArticulationHasTheGyroscopicTermAndFlips)
{
    const BodyRun r = sbtest::probe_row("physx", "articulation");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 0.999990, 5e-6);    // measured 0.999990144
    EXPECT_NEAR(r.momentum_ratio, 0.999997, 5e-6);  // measured 0.999997046
    EXPECT_NEAR(r.momentum_angle, 4.031e-4, 0.05e-4);  // measured 4.031e-4
    EXPECT_NEAR(r.first_flip, sbtest::kProbeFirstFlip, 5e-3);  // measured 5.793: 4.0e-3 late, one step of slack
}

// The read-back at t = 0 is the scene's state in its frames (q of the body
// frame, world omega, centre-of-mass x and v) for every method, on the
// heavy top (turned, moving, |omega| = 100 rad/s) and the probe: to float's
// rounding. Measured: heavy_top 1.9e-6 (maximal) and 9.5e-6 (articulation:
// joint velocities rebuilt into link velocities, 1e-7 of |omega|);
// tumbling_box 2.2e-10; hinge_chain 2.2e-7.
TEST(RigidPhysx, TheStartReadBackIsTheScenes)
{
    for (const char *name : {"heavy_top", "tumbling_box", "hinge_chain", "double_pendulum"}) {
        Scene scene(name);
        for (const char *m : kMethods) {
            const BodyRun r = sbtest::run_bodies(scene.s, "physx", m, 1e-3, 1);
            ASSERT_EQ(r.status, SB_OK) << name << " " << m << ": " << r.error;
            EXPECT_LT(start_error(scene.s, r.start), 2e-5) << name << " " << m;  // 2x the worst measured, 9.5e-6
        }
    }
}

// PhysX's caps lifted: fast_spin (500 rad/s about the major axis) keeps
// its speed under gyro_off (measured 500.00025 rad/s at 2 s; PhysX's
// default max angular velocity would hold it at 100). Under gyro_on and
// articulation the explicit gyroscopic step at h |w| = 0.5 rad turns the
// body off its axis: E 1.500022 and 1.499978, |w| 750.02 and 749.99 (|L|
// kept to 1e-5): the engine's behaviour at this step, recorded.
TEST(RigidPhysx, FastSpinIsNotCapped)
{
    Scene scene("fast_spin");
    const BodyRun off = sbtest::run_bodies(scene.s, "physx", "gyro_off", 1e-3);
    ASSERT_EQ(off.status, SB_OK) << off.error;
    EXPECT_NEAR(norm3(off.end[0].omega), 500.00025, 1e-3);  // measured 500.000250: no cap, float rounding
    for (const char *m : {"gyro_on", "articulation"}) {
        const BodyRun on = sbtest::run_bodies(scene.s, "physx", m, 1e-3);
        ASSERT_EQ(on.status, SB_OK) << on.error;
        EXPECT_NEAR(on.energy_ratio, 1.5, 1e-3) << m;   // measured 1.500022 / 1.499978
        EXPECT_NEAR(on.momentum_ratio, 1.0, 2e-5) << m;  // measured 1.000008 / 0.999993
    }
}

// pendulum_large on the articulation (one revolute dof, no drift) at dt
// 1e-3: the period and theta(t) against the closed form. Measured: period
// 3.995576 s against 3.995546 (+3.0e-5), worst theta error 3.8e-3 rad over
// 10 s, E(10)/E(0) 0.999997.
TEST(RigidPhysx, ArticulationPendulumFollowsTheClosedForm)
{
    const PendulumRun p = pendulum("articulation", 1e-3);
    ASSERT_TRUE(p.error.empty()) << p.error;
    EXPECT_NEAR(p.period, exact_period(), 1e-4);   // measured +3.0e-5 s; 3x for float's rounding
    EXPECT_LT(p.worst_theta_error, 6e-3);          // measured 3.8e-3 rad
    EXPECT_NEAR(p.energy_ratio, 1.0, 2e-5);        // measured 0.999997
}

// The maximal-coordinate pendulum (PxRevoluteJoint to the world) under PGS
// loses energy: its velocity projection is dissipative. Measured at dt
// 1e-3: E(10)/E(0) 0.823 (gyro_off and gyro_on alike), so the swing shrinks
// and the period shortens to 3.313 s (-0.68 s). Under TGS it keeps it:
// E 1.000855, period error below 1e-2 s (measured below).
TEST(RigidPhysx, MaximalPendulumLosesEnergyUnderPgsNotUnderTgs)
{
    for (const char *m : {"gyro_off", "gyro_on"}) {
        const PendulumRun pgs = pendulum(m, 1e-3);
        ASSERT_TRUE(pgs.error.empty()) << pgs.error;
        EXPECT_NEAR(pgs.energy_ratio, 0.823, 0.005) << m;          // measured 0.823011 / 0.823099
        EXPECT_NEAR(pgs.period - exact_period(), -0.682, 0.01) << m;  // measured -0.6824 / -0.6822 s
        const PendulumRun tgs = pendulum(m, 1e-3, {{"solver", "tgs"}});
        ASSERT_TRUE(tgs.error.empty()) << tgs.error;
        EXPECT_NEAR(tgs.energy_ratio, 1.0, 2e-3) << m;  // measured 1.000855 (gyro_off)
        EXPECT_NEAR(tgs.period, exact_period(), 1e-2) << m;
    }
}

// hinge_chain (8 links hinged end to end, released level) at dt 1e-3 for
// 2 s: the joints' worst anchor gap and axis angle over the run and the
// energy above the hanging rest. Maximal joints drift by PhysX's solver;
// the articulation has none but float's.
TEST(RigidPhysx, HingeChainDriftAndEnergy)
{
    Scene scene("hinge_chain");
    for (const char *m : kMethods) {
        const BodyRun r = sbtest::run_bodies(scene.s, "physx", m, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << m << ": " << r.error;
        const double ratio = chain_energy_ratio(scene.s, r);
        if (std::strcmp(m, "articulation") == 0) {
            EXPECT_LT(r.worst_drift.anchor_gap, 1e-6);  // measured 1.9e-7 m: float rounding of the link poses
            EXPECT_LT(r.worst_drift.axis_angle, 1e-6);  // measured 0
        } else {
            EXPECT_LT(r.worst_drift.anchor_gap, 5e-4);  // measured 2.8e-4 m: the solver's position error
            EXPECT_LT(r.worst_drift.axis_angle, 2e-6);  // measured 4.1e-7 / 3.3e-7 rad
        }
        if (std::strcmp(m, "articulation") == 0)
            EXPECT_NEAR(ratio, 1.055, 0.01);  // measured 1.054936 (1.005109 at 1e-4: first order, no dissipation)
        else
            EXPECT_NEAR(ratio, 0.969, 0.01) << m;  // measured 0.969102 / 0.969104: PGS's loss (TGS 1.000324)
    }
}

// heavy_top (a symmetric top on a ball joint at the origin, |omega| = 100
// rad/s) for 5 s. Maximal: the spherical joint holds it (measured at dt
// 1e-3: E 0.996359 under PGS, anchor gap 6.7e-6 m). The articulation's
// spherical joint keeps its position as a rotation vector, which PhysX
// does not support at wide angles (the spin passes pi in 0.04 s): at dt
// 1e-3 it diverges (measured E x 4.4e11, |omega| 2.1e5 rad/s, no failed
// step), at 1e-4 it holds (E 1.001955, |L| 0.999712): recorded as the
// engine's behaviour.
TEST(RigidPhysx, HeavyTopOnTheArticulationsBallNeedsSmallSteps)
{
    Scene scene("heavy_top");
    for (const char *m : {"gyro_off", "gyro_on"}) {
        const BodyRun r = sbtest::run_bodies(scene.s, "physx", m, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << m << ": " << r.error;
        EXPECT_NEAR(r.energy_ratio, 1.0, 5e-3) << m;      // measured 0.996359 / 0.997563: PGS's loss
        EXPECT_LT(r.worst_drift.anchor_gap, 2e-5) << m;   // measured 6.7e-6 / 9.0e-6 m
    }
    const BodyRun coarse = sbtest::run_bodies(scene.s, "physx", "articulation", 1e-3);
    ASSERT_EQ(coarse.status, SB_OK) << coarse.error;
    EXPECT_FALSE(coarse.energy_ratio < 1e3);  // measured 4.4e11 (or not finite): diverged
    const BodyRun fine = sbtest::run_bodies(scene.s, "physx", "articulation", 1e-4);
    ASSERT_EQ(fine.status, SB_OK) << fine.error;
    EXPECT_NEAR(fine.energy_ratio, 1.0, 4e-3);    // measured 1.001955
    EXPECT_NEAR(fine.momentum_ratio, 1.0, 1e-3);  // measured 0.999712
    EXPECT_LT(fine.worst_drift.anchor_gap, 1e-6);  // measured 6.4e-8 m: no drift in reduced coordinates
}

// The planar scenes are refused by the capabilities (PhysX is 3-D), a loop
// by the articulation, a mix of bodies and particles by every rigid method,
// a bad option by name.
TEST(RigidPhysx, RefusesWhatItCannotExpress)
{
    std::string why;
    for (const char *name : {"pendulum_large_2d", "hinge_chain_2d"}) {
        Scene scene(name);
        for (const char *m : kMethods) {
            EXPECT_EQ(create_status(scene.s, m, {}, &why), SB_ERR_UNSUPPORTED) << name << " " << m;
            EXPECT_EQ(why, "physx: cannot express: dim2");
        }
    }
    // double_pendulum with body 1 hinged to the world as well: a loop.
    Scene chain("double_pendulum");
    std::vector<sb_joint> loop(chain.s.joints, chain.s.joints + chain.s.joint_count);
    loop.push_back(loop[1]);
    loop.back().b = SB_WORLD;
    sb_scene looped = chain.s;
    looped.joints = loop.data();
    looped.joint_count = loop.size();
    EXPECT_EQ(create_status(looped, "articulation", {}, &why), SB_ERR_UNSUPPORTED);
    EXPECT_NE(why.find("closes a loop"), std::string::npos) << why;
    EXPECT_EQ(create_status(looped, "gyro_off", {}, &why), SB_OK) << why;  // maximal joints close loops
    // the probe's body beside free_fall's particle.
    Scene box("tumbling_box"), fall("free_fall");
    sb_scene mixed = fall.s;
    mixed.body_count = box.s.body_count;
    mixed.bodies = box.s.bodies;
    for (const char *m : kMethods) {
        EXPECT_EQ(create_status(mixed, m, {}, &why), SB_ERR_UNSUPPORTED) << m;
        EXPECT_NE(why.find("bodies beside particles"), std::string::npos) << why;
    }
    EXPECT_EQ(create_status(box.s, "gyro_on", {{"solver", "sor"}}, &why), SB_ERR_INVALID);
    EXPECT_EQ(why, "option solver: expected pgs or tgs, got \"sor\"");
    EXPECT_EQ(create_status(box.s, "gyro_on", {{"contact_offset", "0.1"}}, &why), SB_ERR_INVALID);
    EXPECT_EQ(create_status(box.s, "articulation", {{"velocity_iterations", "0"}}, &why), SB_ERR_INVALID);
    EXPECT_EQ(create_status(box.s, "gyro_of", {}, &why), SB_ERR_INVALID);
    EXPECT_NE(why.find("gyro_off, gyro_on, articulation"), std::string::npos) << why;
    // the particle methods do not take bodies.
    EXPECT_EQ(create_status(box.s, "forces", {}, &why), SB_ERR_UNSUPPORTED);
}

// Contact (issue 24): every rigid-body method collides (contacts.rs: patch
// friction, average combine, restitution threshold 1e-6 m/s, contact offset
// 1e-3 m, rest offset 0, PGS with 4 position and 1 velocity iteration), at
// dt 1e-3 as the tests above. Each figure was measured for gyro_off /
// gyro_on / articulation (a free body is a one-link articulation).
namespace {

namespace contact = sbtest::contact;

// g (sin 30 - mu cos 30), the slide's closed form (2.356287 m/s^2 at mu 0.3).
double slide_acceleration(double mu) { return 9.81 * (std::sin(M_PI / 6) - mu * std::cos(M_PI / 6)); }

}  // namespace

// The box slides down the 30 degree slope (mu 0.3) at the closed form's
// acceleration, from its speed at 0.2 s and 1 s. Measured 2.356291 /
// 2.356291 / 2.356295 m/s^2 (+1.7e-6 / +1.7e-6 / +3.4e-6 relative); the
// run's error against the closed form (axis tips included) 2.21e-3 /
// 2.19e-3 / 1.26e-3 m at 1 s, the path 1.6e-3 / 1.6e-3 / 3.7e-4 rad off
// the fall line.
TEST(RigidPhysx, ABoxSlidesDownTheSlopeAtGTimesSinMinusMuCos)
{
    sbtest::Scene s("incline_slide");
    const double a0 = slide_acceleration(0.3), *n = s.s.colliders[0].normal;
    for (const char *m : kMethods) {
        const auto run = contact::run(s.s, "physx", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        EXPECT_NEAR(contact::acceleration(*run, 0.2, 1.0), a0, 2e-5 * a0) << m;  // 6x the worst measured, 3.4e-6: float
        ASSERT_TRUE(run->r.has_reference) << m;
        EXPECT_LT(run->r.max_pos, 4e-3) << m;  // measured 2.2e-3 m at most
        EXPECT_LT(contact::path_angle_from_fall_line(*run, s.s, n, run->r.sample_count - 1), 3e-3) << m;  // measured 1.6e-3 rad
    }
}

// The same slope turned 45 degrees about y. PhysX's patch friction clamps
// each of its two tangent rows apart (a per-row clamp, a pyramid in the
// rows' frame), but the first row is along the bodies' relative tangent
// velocity once it passes 0.01 m/s (DyContactPrep.cpp: |v_t|^2 > 1e-4;
// a fallback n x (1, 0, 0) before), so a slide is clamped along its own
// direction: the path stays on the fall line and the acceleration is the
// cone's. Measured at dt 1e-3: 2.356264 / 2.356269 / 2.356287 m/s^2
// (-9.8e-6 / -7.6e-6 / 0 relative), path angle 3.07e-3 / 3.03e-3 /
// 1.85e-3 rad. At dt 1e-4 (gyro_off) the path bends more: 8.86e-2 rad,
// and 2.338489 m/s^2 (-7.6e-3): measured and asserted, not explained (the
// fallback rows act for the same 4 ms of the start at either step).
TEST(RigidPhysx, TheTurnedSlopeKeepsTheFallLineAtDt1e3)
{
    sbtest::Scene s("incline_slide_turned");
    const double a0 = slide_acceleration(0.3), *n = s.s.colliders[0].normal;
    for (const char *m : kMethods) {
        const auto run = contact::run(s.s, "physx", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        EXPECT_NEAR(contact::acceleration(*run, 0.2, 1.0), a0, 3e-5 * a0) << m;  // 3x the worst measured, 9.8e-6
        EXPECT_LT(contact::path_angle_from_fall_line(*run, s.s, n, run->r.sample_count - 1), 5e-3) << m;  // measured 3.1e-3 rad
    }
    const auto fine = contact::run(s.s, "physx", "gyro_off", 1e-4);
    ASSERT_EQ(fine->r.status, SB_RUN_OK) << fine->r.detail;
    const double angle = contact::path_angle_from_fall_line(*fine, s.s, n, fine->r.sample_count - 1);
    EXPECT_NEAR(angle, 8.86e-2, 2e-2);  // measured 8.86e-2 rad
    EXPECT_NEAR(contact::acceleration(*fine, 0.2, 1.0), 2.338489, 5e-3);  // measured 2.338489 m/s^2 (a0 - 7.6e-3 relative)
}

// mu 0.8 holds the box on the 30 degree slope (tan 30 = 0.577) for 10 s,
// straight and turned. Measured creep 7.4e-7 / 7.4e-7 / 4.7e-7 m (turned
// 9.0e-7 / 9.0e-7 / 5.7e-7 m); the speed at 10 s 3.0e-4 / 3.0e-4 / 1.8e-4
// m/s: a jitter of float's contact solve, not a creep (the distance does
// not grow with it).
TEST(RigidPhysx, FrictionHoldsTheBoxOnTheSlope)
{
    for (const char *name : {"incline_stick", "incline_stick_turned"}) {
        sbtest::Scene s(name);
        for (const char *m : kMethods) {
            const auto run = contact::run(s.s, "physx", m, 1e-3);
            ASSERT_EQ(run->r.status, SB_RUN_OK) << name << " " << m << ": " << run->r.detail;
            const sb_creep c = contact::creep(*run, s.s.colliders[0].normal);
            EXPECT_LT(c.distance, 1e-5) << name << " " << m;  // 10x the worst measured, 9.0e-7 m
            EXPECT_LT(c.speed, 1e-3) << name << " " << m;     // 3x the worst measured, 3.0e-4 m/s
        }
    }
}

// A sphere rolls down the 30 degree slope (mu 0.5) at (5/7) g sin 30 =
// 3.503571 m/s^2. Measured 3.503363 / 3.503352 / 3.503356 (-5.9e-5 /
// -6.2e-5 / -6.1e-5 relative: float's rolling constraint); the run's
// error 3.69e-2 / 3.66e-2 / 3.69e-2 m at 2 s (the core's semi-implicit
// Euler: 3.84e-2, the axis tips' a h t / 2 (1 + 1/r)).
TEST(RigidPhysx, ASphereRollsAtFiveSeventhsOfGSinTheta)
{
    sbtest::Scene s("rolling_sphere");
    const double a0 = 5.0 / 7.0 * 9.81 * 0.5;
    for (const char *m : kMethods) {
        const auto run = contact::run(s.s, "physx", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        EXPECT_NEAR(contact::acceleration(*run, 0.2, 2.0), a0, 1.5e-4 * a0) << m;  // 2.4x the worst measured, 6.2e-5
        EXPECT_NEAR(run->r.max_pos, 3.7e-2, 3e-3) << m;                           // measured 3.66e-2 to 3.69e-2 m
    }
}

// A ball launched sliding at 2 m/s on flat ground (mu 0.2) stops slipping
// at t* = 2 v0 / (7 mu g) = 0.29125 s and rolls on at 5/7 v0 = 1.428571
// m/s. Sampled every 1 ms: the slip first below 1e-3 m/s at 0.292 s
// (+0.75 ms, within the step the slip ends in) for every method; final
// speed 1.428509 / 1.428505 / 1.428488 m/s (-4.3e-5 / -4.6e-5 / -5.8e-5).
TEST(RigidPhysx, ASlidingBallStopsSlippingAtTStar)
{
    sbtest::Scene s("sliding_to_rolling");
    const double v0 = 2.0, tstar = 2 * v0 / (7 * 0.2 * 9.81), *n = s.s.colliders[0].normal;
    for (const char *m : kMethods) {
        const auto run = contact::run(s.s, "physx", m, 1e-3, 1001);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        // 1e-3 m/s: float's rolling slip after t* stays below 1e-4 m/s (measured)
        const double t = contact::slip_stop_time(*run, n, 0.1, 1e-3);
        EXPECT_GE(t, tstar - 1e-3) << m;  // one step either side of t*: measured +0.75 ms
        EXPECT_LT(t, tstar + 1e-3) << m;
        EXPECT_NEAR(contact::length(contact::body(*run, run->r.sample_count - 1).v), 5.0 / 7.0 * v0, 1.5e-4 * v0) << m;  // measured -5.8e-5 at worst
    }
}

// Newton's cradle (e = 1, the striker at 1 m/s): the closed form sends the
// last ball off alone (0, 0, 0, 0, 1). PhysX's PGS solves the row's four
// contacts together (one velocity iteration, restitution as each contact's
// target speed): every ball moves and the striker bounces back. Measured
// at 0.5 s: (-0.37043, 0.30615, 0.30615, 0.37906, 0.37906) under
// gyro_off and gyro_on, (-0.36614, 0.25590, 0.35044, 0.35181, 0.40799)
// under the articulation; momentum 1 is kept, the energy is not (0.31 J
// of 0.5). velocity_iterations=10 gives (-0.43852, 0.35880, 0.35880,
// 0.36046, 0.36046): not the sequence either.
TEST(RigidPhysx, NewtonsCradleMovesEveryBall)
{
    sbtest::Scene s("newtons_cradle");
    const double gyro[5] = {-0.37043, 0.30615, 0.30615, 0.37906, 0.37906};
    const double art[5] = {-0.36614, 0.25590, 0.35044, 0.35181, 0.40799};
    for (const char *m : kMethods) {
        const auto run = contact::run(s.s, "physx", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        const std::vector<double> v = contact::outgoing_velocities(*run);
        ASSERT_EQ(v.size(), 5u);
        const double *expected = std::strcmp(m, "articulation") == 0 ? art : gyro;
        double momentum = 0;
        for (size_t i = 0; i < 5; ++i) {
            EXPECT_NEAR(v[i], expected[i], 1e-3) << m << " ball " << i;  // float: measured to 1e-5
            momentum += v[i];
        }
        EXPECT_NEAR(momentum, 1.0, 1e-4) << m;  // measured 1 to 1e-5
        EXPECT_LT(v[0], -0.3) << m;             // the striker bounces back, where the closed form stops it
        double energy = 0;
        for (double u : v)
            energy += 0.5 * u * u;
        EXPECT_NEAR(energy, 0.306, 2e-3) << m;  // measured 0.30602 / 0.30602 / 0.30630 J of 0.5
    }
}

// Ten boxes stacked stand for 10 s: the top box drifts 5.30e-4 m (every
// method), the rest offset 0 and PGS's penetration recovery leaving each
// contact slightly in.
TEST(RigidPhysx, TenBoxesStackedStand)
{
    sbtest::Scene s("box_stack");
    for (const char *m : kMethods) {
        const auto run = contact::run(s.s, "physx", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        const sb_stand_judgement j = contact::stand(*run, s.s);
        EXPECT_EQ(j.stands, 1) << m;
        EXPECT_LT(j.drift, 1e-3) << m;  // measured 5.30e-4 m
    }
}

// The harmonic stacks at +20 % and +5 % fall (drift 0.27 / 0.75 / 0.27 m
// and 0.26 / 0.82 / 0.31 m in 3 s), at -20 % and -5 % stand (8.1e-5 and
// 9.8e-5 m): PhysX gets the 5 % pair right, every method.
TEST(RigidPhysx, HarmonicStacksFallAboveBalanceAndStandBelow)
{
    for (const char *m : kMethods) {
        for (const char *name : {"harmonic_stack_falls_20", "harmonic_stack_falls_5"}) {
            sbtest::Scene s(name);
            const auto run = contact::run(s.s, "physx", m, 1e-3);
            ASSERT_EQ(run->r.status, SB_RUN_OK) << name << " " << m << ": " << run->r.detail;
            EXPECT_EQ(contact::stand(*run, s.s).stands, 0) << name << " " << m;
        }
        for (const char *name : {"harmonic_stack_stands_20", "harmonic_stack_stands_5"}) {
            sbtest::Scene s(name);
            const auto run = contact::run(s.s, "physx", m, 1e-3);
            ASSERT_EQ(run->r.status, SB_RUN_OK) << name << " " << m << ": " << run->r.detail;
            const sb_stand_judgement j = contact::stand(*run, s.s);
            EXPECT_EQ(j.stands, 1) << name << " " << m;
            EXPECT_LT(j.drift, 5e-4) << name << " " << m;  // measured 9.8e-5 m at most
        }
    }
}

// A capsule (along the body's y) stands on the ground on its end: its
// centre stays at r + half_length = 0.3 m, where PhysX's own capsule
// (along x) would lie at r = 0.1 m. Measured 0.30000025 m after 0.5 s.
TEST(RigidPhysx, ACapsuleStandsAlongItsY)
{
    sbtest::Parsed p(R"({"name": "capsule_standing", "dim": 3, "gravity": [0, -9.81, 0], "duration": 0.5,
        "samples": 11, "bodies": [{"mass": 1, "shape": {"type": "capsule", "radius": 0.1, "half_length": 0.2},
        "x": [0, 0.3, 0]}], "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}],
        "contact": {"restitution": 0, "friction": 0.5}})");
    ASSERT_EQ(p.error, "");
    for (const char *m : kMethods) {
        const auto run = contact::run(p.s, "physx", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        EXPECT_NEAR(contact::body(*run, run->r.sample_count - 1).x[1], 0.3, 1e-5) << m;  // measured 0.30000025 m (float)  // measured 2e-6 m in
    }
}

// What the contact scenes' methods refuse: a collider other than a plane
// (by the caps), particles beside bodies in a contact scene.
TEST(RigidPhysx, RefusesColliderKindsAndParticlesBesideContactBodies)
{
    std::string why;
    sbtest::Scene slope("incline_slide");
    sb_collider ball = slope.s.colliders[0];
    ball.type = SB_COLLIDER_SPHERE;
    ball.radius = 1.0;
    sb_scene with_ball = slope.s;
    with_ball.colliders = &ball;
    for (const char *m : kMethods) {
        EXPECT_EQ(create_status(with_ball, m, {}, &why), SB_ERR_UNSUPPORTED) << m;
        EXPECT_EQ(why, "physx: cannot express: sphere_collider") << m;
        EXPECT_EQ(create_status(slope.s, m, {}, &why), SB_OK) << m << ": " << why;
    }
    Scene fall("free_fall");
    sb_scene mixed = slope.s;
    mixed.particle_count = fall.s.particle_count;
    mixed.particles = fall.s.particles;
    EXPECT_EQ(create_status(mixed, "gyro_off", {}, &why), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(why, "physx: bodies beside particles or springs (1 particles, 0 springs): the rigid-body methods simulate bodies, joints and their contacts alone");
}

// threads=2 (a dispatcher of two workers) steps the same world: the pyramid of 55 boxes
// ends bit for bit where one thread leaves it (the solver's islands and
// their order do not depend on the threads), and threads outside 1..64 are
// refused.
TEST(RigidPhysx, TwoThreadsStepThePyramidBitForBitAsOne)
{
    Scene s("pyramid_10");
    s.s.duration = 1.0;
    sbtest::Run one(s.s, "gyro_off", 1.0 / 60, 0.0, 2, "physx", {{"threads", "1"}});
    sbtest::Run two(s.s, "gyro_off", 1.0 / 60, 0.0, 2, "physx", {{"threads", "2"}});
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
    sbtest::Run none(s.s, "gyro_off", 1.0 / 60, 0.0, 2, "physx", {{"threads", "0"}});
    EXPECT_EQ(none.r.status, SB_RUN_FAILED);
    EXPECT_STREQ(none.r.detail, "create failed: option threads: expected an integer in [1, 64], got \"0\"");
}
