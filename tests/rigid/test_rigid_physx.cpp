// physx's rigid bodies and joints through its adapter (issue 23): the
// probe rows of gyro_off, gyro_on and articulation (PhysX has no row in the
// issue's table: these figures were measured here, float, PGS unless said),
// the read-back's frames, the pendulum against its closed form, the hinge
// chain's drift and energy, and what the rigid-body methods refuse.
#include "rigid_checks.h"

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
