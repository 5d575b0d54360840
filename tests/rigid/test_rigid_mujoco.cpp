// MuJoCo's rigid bodies and joints through its adapter (issue 23): the
// probe's rows of its three integrators (Euler to round-off the core's
// symplectic Euler), the gyroscopic term tested by the flip, the read-back
// in the scene's frames, the large pendulum against its closed form, and
// the reduced coordinates' joints that cannot drift.
#include "rigid_checks.h"

extern "C" {
#include "stepbench/elliptic.h"
}

#include <cmath>
#include <string>
#include <vector>

namespace {

const char *const kRigidMethods[] = {"euler", "rk4", "implicit"};

double norm(const double a[3]) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// Largest difference between the read-back's start and the scene's bodies,
// each vector's relative to its size (at least 1 m, m/s, rad/s).
double start_gap(const sb_scene &s, const std::vector<sb_body_state> &start)
{
    double worst = 0;
    for (size_t i = 0; i < s.body_count; ++i) {
        const sb_body &b = s.bodies[i];
        const sb_body_state &st = start[i];
        for (int k = 0; k < 3; ++k) {
            worst = std::fmax(worst, std::fabs(st.x[k] - b.x[k]) / std::fmax(1.0, norm(b.x)));
            worst = std::fmax(worst, std::fabs(st.v[k] - b.v[k]) / std::fmax(1.0, norm(b.v)));
            worst = std::fmax(worst, std::fabs(st.omega[k] - b.omega[k]) / std::fmax(1.0, norm(b.omega)));
        }
        // q and -q are the same turn
        double plus = 0, minus = 0;
        for (int k = 0; k < 4; ++k) {
            plus = std::fmax(plus, std::fabs(st.q[k] - b.q[k]));
            minus = std::fmax(minus, std::fabs(st.q[k] + b.q[k]));
        }
        worst = std::fmax(worst, std::fmin(plus, minus));
    }
    return worst;
}

// The energy a run gained, over the potential energy the bodies would give
// up hanging straight below the world's first joint: the jointed scenes
// start at rest level with that anchor, E0 = 0, so E's ratio is no measure.
double energy_change(const sb_scene &s, const sbtest::BodyRun &r)
{
    double drop = 0;
    const double *anchor = s.joints[0].anchor;
    for (size_t i = 0; i < s.body_count; ++i) {
        double arm[3] = {s.bodies[i].x[0] - anchor[0], s.bodies[i].x[1] - anchor[1], s.bodies[i].x[2] - anchor[2]};
        drop += s.bodies[i].mass * norm(s.gravity) * norm(arm);
    }
    return (sb_bodies_energy(&s, r.end.data()) - sb_bodies_energy(&s, r.start.data())) / drop;
}

// A run stepping the mujoco instance by hand: create, step, read back.
struct Instance {
    const sb_engine &e = sbtest::engine("mujoco");
    sb_instance *inst = nullptr;
    sb_status status;
    char err[512] = "";
    Instance(const sb_scene &s, const char *method) { status = e.create(&s, method, nullptr, 0, &inst, err, sizeof err); }
    ~Instance()
    {
        if (inst)
            e.destroy(inst);
    }
    Instance(const Instance &) = delete;
    Instance &operator=(const Instance &) = delete;
};

}  // namespace

TEST(RigidMujoco, EveryRigidMethodClaimsBodiesAndBothJoints)
{
    const sb_engine &e = sbtest::engine("mujoco");
    const uint64_t rigid = SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS;
    for (uint32_t k = 0; k < e.method_count; ++k) {
        const sb_method &m = e.methods[k];
        const bool forces = std::string(m.name).find("_forces") != std::string::npos;
        EXPECT_EQ((m.capabilities & rigid) == rigid, !forces) << m.name;  // the *_forces methods are particles only
    }
    ASSERT_NE(e.read_bodies, nullptr);
}

TEST(RigidMujoco, EulerIsTheCoresSymplecticEulerOnTheProbe)
{
    // mjINT_EULER on a free body: omega += h I^-1 (-w x I w) in the body
    // frame (the gyroscopic term in the bias force, explicit), then
    // q <- q exp(h w / 2) with the new w: the core's symplectic_euler.
    // The probe's row to the issue's digits (half a unit of the last one),
    // and the core's run to round-off: 1e-12, the same arithmetic in
    // another order over 1e4 steps (measured: E and |L| ratios 4.4e-16
    // apart, q 1.5e-14, omega 4.2e-14 rad/s; the same flip step).
    const sbtest::BodyRun r = sbtest::probe_row("mujoco", "euler");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 1.002313284, 5e-10);
    EXPECT_NEAR(r.momentum_ratio, 1.001156015, 5e-10);
    EXPECT_NEAR(r.momentum_angle, 4.1e-4, 0.05e-4);
    EXPECT_NEAR(r.first_flip, 5.792, 5e-4);
    const sbtest::BodyRun core = sbtest::probe_row("core", "symplectic_euler");
    ASSERT_EQ(core.status, SB_OK) << core.error;
    EXPECT_NEAR(r.energy_ratio, core.energy_ratio, 1e-12);
    EXPECT_NEAR(r.momentum_ratio, core.momentum_ratio, 1e-12);
    EXPECT_EQ(r.first_flip, core.first_flip);
    for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(r.end[0].q[k], core.end[0].q[k], 1e-12) << k;
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(r.end[0].omega[k], core.end[0].omega[k], 1e-12) << k;
}

TEST(RigidMujoco, ImplicitIsTheProbesImplicitGyroscopicRow)
{
    // mjINT_IMPLICIT in 2.2 takes the bias force's velocity derivative
    // (the gyroscopic term's included) implicitly: one linearised backward
    // Euler step on w, Bullet's IMPLICIT_BODY. The issue's row to its digits
    // (half a unit of the last one).
    const sbtest::BodyRun r = sbtest::probe_row("mujoco", "implicit");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 0.997694718, 5e-10);
    EXPECT_NEAR(r.momentum_ratio, 0.998846652, 5e-10);
    EXPECT_NEAR(r.momentum_angle, 4.2e-4, 0.05e-4);
    EXPECT_NEAR(r.first_flip, 5.787, 5e-4);
}

TEST(RigidMujoco, Rk4IsTheProbesRk4Row)
{
    // mjINT_RK4 (the gyroscopic term in every stage, the quaternion
    // integrated per stage): E and |L| to the issue's 12 digits, the world
    // L's angle 2.4e-9 (half a unit of the last digit), the flip 5.790.
    const sbtest::BodyRun r = sbtest::probe_row("mujoco", "rk4");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(r.energy_ratio, 1.0, 5e-13);
    EXPECT_NEAR(r.momentum_ratio, 1.0, 5e-13);
    EXPECT_NEAR(r.momentum_angle, 2.4e-9, 0.05e-9);
    EXPECT_NEAR(r.first_flip, 5.790, 5e-4);
}

TEST(RigidMujoco, TheGyroscopicTermIsOnInEveryMethodSoTheBoxFlips)
{
    // MuJoCo has no gyroscopic switch: every method flips the box near the
    // closed form's 5.789013 s. Each within its measured error and a step:
    // Euler +2.99e-3, implicit -2.01e-3, RK4 +0.99e-3 (the first step
    // ending past the flip), so 4e-3.
    for (const char *m : kRigidMethods) {
        const sbtest::BodyRun r = sbtest::probe_row("mujoco", m);
        ASSERT_EQ(r.status, SB_OK) << m << ": " << r.error;
        EXPECT_NEAR(r.first_flip, sbtest::kProbeFirstFlip, 4e-3) << m;
    }
}

TEST(RigidMujoco, TheReadBackStartsAtTheScenesState)
{
    // x, q of the scene's body frame, world v and world omega, for free
    // bodies, ball and hinge children, nested chains and the 2-D scenes:
    // 1e-14 of each vector's size (at least 1), a few dozen roundings of
    // turning omega into the joint's frame and back and of composing the
    // nested poses (measured 0 everywhere but heavy_top's omega, 7.2e-16).
    for (const char *name : {"tumbling_box", "symmetric_top_free", "fast_spin", "heavy_top", "pendulum_large",
                             "double_pendulum", "hinge_chain", "pendulum_large_2d", "double_pendulum_2d",
                             "hinge_chain_2d"}) {
        sbtest::Scene scene(name);
        for (const char *m : kRigidMethods) {
            const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "mujoco", m, 1e-3, 0);
            ASSERT_EQ(r.status, SB_OK) << name << " " << m << ": " << r.error;
            EXPECT_LE(start_gap(scene.s, r.start), 1e-14) << name << " " << m;
        }
    }
}

TEST(RigidMujoco, LargePendulumFollowsItsClosedForm)
{
    // theta(t) = 2 arcsin(k sn(K - w0 t | k^2)), k = sin(theta0 / 2),
    // w0^2 = m g d / I_pivot, theta the COM's angle from straight down.
    // 10 s (2.5 periods of 3.99 s) at dt 1e-4, the worst |theta error| of
    // every 100th step. Euler and implicit are the same step on one hinge
    // (no velocity-dependent force to linearise): first order, measured
    // 3.82e-4 rad, bound 4.5e-4; RK4 measured 3.7e-12 rad (the closed form's
    // own round-off is ~1e-13), bound 2e-11. 2-D and 3-D alike (measured
    // equal): the planar scene maps as it is.
    for (const char *name : {"pendulum_large", "pendulum_large_2d"}) {
        sbtest::Scene scene(name);
        const sb_body &b = scene.s.bodies[0];
        const double d = std::hypot(b.x[0], b.x[1]);
        const double I_pivot = b.inertia[2] + b.mass * d * d;
        const double w0 = std::sqrt(b.mass * 9.81 * d / I_pivot);
        const double theta0 = std::atan2(b.x[0], -b.x[1]);
        const double k = std::sin(theta0 / 2), K = sb_elliptic_k(k * k);
        EXPECT_NEAR(w0 * w0, 14.715, 1e-9);  // the scene's README figure
        for (const char *m : kRigidMethods) {
            Instance run(scene.s, m);
            ASSERT_EQ(run.status, SB_OK) << name << " " << m << ": " << run.err;
            const double dt = 1e-4;
            double worst = 0;
            sb_body_state st{};
            for (long step = 1; step <= 100000; ++step) {
                ASSERT_EQ(run.e.step(run.inst, dt, run.err, sizeof run.err), SB_OK) << run.err;
                if (step % 100)
                    continue;
                run.e.read_bodies(run.inst, &st);
                double sn, cn, dn;
                sb_jacobi(K - w0 * dt * double(step), k * k, &sn, &cn, &dn);
                const double theta = std::atan2(st.x[0], -st.x[1]);
                worst = std::fmax(worst, std::fabs(std::remainder(theta - 2 * std::asin(k * sn), 2 * M_PI)));
            }
            EXPECT_LE(worst, std::string(m) == "rk4" ? 2e-11 : 4.5e-4) << name << " " << m;
        }
    }
}

TEST(RigidMujoco, HingeChainKeepsItsJointsAndItsEnergy)
{
    // Reduced coordinates: the joints are the degrees of freedom, so the
    // anchors and axes stay together to round-off whatever the method
    // (measured anchor gap <= 9e-16 m, axis angle 0: 1e-13 bounds either).
    // Energy at dt 1e-3, over the drop of the bodies to hanging straight
    // down (the scenes start at rest level with the pivot: E0 = 0, no
    // ratio), measured; each bound 1.3 times the measured change:
    //   hinge_chain (2 s):      euler +0.0545, implicit -0.0446, rk4 +2.5e-7
    //   double_pendulum (10 s): euler -0.0107, implicit +0.0411, rk4 -1.1e-9
    // (implicit linearises the Coriolis forces: no sign of drift promised).
    struct Expect { const char *scene, *method; double change; };
    for (const Expect &x : {Expect{"hinge_chain", "euler", 0.0545}, Expect{"hinge_chain", "implicit", -0.0446},
                            Expect{"hinge_chain", "rk4", 2.5e-7}, Expect{"hinge_chain_2d", "euler", 0.0545},
                            Expect{"hinge_chain_2d", "implicit", -0.0446}, Expect{"hinge_chain_2d", "rk4", 2.5e-7},
                            Expect{"double_pendulum", "euler", -0.0107}, Expect{"double_pendulum", "implicit", 0.0411},
                            Expect{"double_pendulum", "rk4", -1.12e-9}}) {
        sbtest::Scene scene(x.scene);
        const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "mujoco", x.method, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << x.scene << " " << x.method << ": " << r.error;
        EXPECT_LE(r.worst_drift.anchor_gap, 1e-13) << x.scene << " " << x.method;
        EXPECT_LE(r.worst_drift.axis_angle, 1e-13) << x.scene << " " << x.method;
        const double change = energy_change(scene.s, r);
        EXPECT_LE(std::fabs(change), 1.3 * std::fabs(x.change)) << x.scene << " " << x.method;
        EXPECT_GT(change * x.change, 0) << x.scene << " " << x.method << " " << change;  // the measured sign
    }
}

TEST(RigidMujoco, FastSpinIsNotCapped)
{
    // MuJoCo 2.2 has no angular-speed cap: 500 rad/s about the major axis
    // (plus 0.5 about the minor) is kept by RK4 and the implicit step.
    // Euler's explicit gyroscopic term makes the nutation grow by
    // sqrt(1 + (h W)^2) a step, W = w3 sqrt((I3 - I1)(I3 - I2) / (I1 I2))
    // = 500 rad/s: 1.118 at 1 ms, so it leaves the spin within ~0.1 s.
    sbtest::Scene scene("fast_spin");
    const double w0 = norm(scene.s.bodies[0].omega);
    for (const char *m : kRigidMethods) {
        Instance run(scene.s, m);
        ASSERT_EQ(run.status, SB_OK) << m << ": " << run.err;
        sb_body_state st{};
        long left = -1;
        for (long step = 1; step <= 2000; ++step) {
            ASSERT_EQ(run.e.step(run.inst, 1e-3, run.err, sizeof run.err), SB_OK) << run.err;
            run.e.read_bodies(run.inst, &st);
            if (left < 0 && !(std::fabs(st.omega[2] - w0) < 1.0))
                left = step;
        }
        if (std::string(m) == "euler") {
            // measured: w_z off by 1 rad/s at step 39, NaN (MuJoCo's reset, reported as diverged) at the end
            EXPECT_GE(left, 30);
            EXPECT_LE(left, 50);
            EXPECT_TRUE(std::isnan(st.omega[2]));
        } else {
            // measured |w| 500.000137 (rk4), 499.999951 (implicit) of 500.00025: no cap acts
            EXPECT_EQ(left, -1) << m;
            EXPECT_NEAR(norm(st.omega), w0, 1e-3) << m;
        }
    }
}

TEST(RigidMujoco, HeavyTopPrecessesSteadily)
{
    // The scene starts in steady precession: E, L_z (about the pivot at the
    // origin, gravity along -z) and the COM's height stay. 5 s at dt 1e-4.
    // Measured: rk4 E 1 + 7.5e-11, L_z 1 + 1.6e-9, height 5.5e-9 m (bounds
    // 1e-9, 1e-8, 5e-8); euler E 1.00195, L_z 1.0421, height 4.6e-3 m;
    // implicit E 0.99722, L_z 0.9391, height 6.5e-3 m (the explicit and
    // linearised gyroscopic terms at |w| h = 0.01; bounds 1.3 times those).
    struct Expect { const char *method; double energy, lz, height; };
    const Expect expect[] = {{"euler", 0.00195, 0.0421, 4.6e-3}, {"rk4", 7.7e-10, 7.7e-9, 3.8e-8},
                             {"implicit", 0.00278, 0.0609, 6.5e-3}};
    sbtest::Scene scene("heavy_top");
    for (const Expect &x : expect) {
        const char *m = x.method;
        const double dt = 1e-4;
        Instance run(scene.s, m);
        ASSERT_EQ(run.status, SB_OK) << m << ": " << run.err;
        sb_body_state st{}, start{};
        run.e.read_bodies(run.inst, &start);
        double height = 0;
        for (long step = 1; step <= 50000; ++step) {
            ASSERT_EQ(run.e.step(run.inst, dt, run.err, sizeof run.err), SB_OK) << run.err;
            run.e.read_bodies(run.inst, &st);
            height = std::fmax(height, std::fabs(st.x[2] - start.x[2]));
        }
        double L0[3], L1[3];
        sb_bodies_angular_momentum(&scene.s, &start, L0);
        sb_bodies_angular_momentum(&scene.s, &st, L1);
        const double energy = sb_bodies_energy(&scene.s, &st) / sb_bodies_energy(&scene.s, &start);
        EXPECT_LE(std::fabs(energy - 1), 1.3 * x.energy) << m;
        EXPECT_LE(std::fabs(L1[2] / L0[2] - 1), 1.3 * x.lz) << m;
        EXPECT_LE(height, 1.3 * x.height) << m;
    }
}

TEST(RigidMujoco, TheHarnessMeasuresTheTopsMomentumAlongGravity)
{
    // sb_simulate's L_g drift (body_measures.h) over heavy_top's 5 s at
    // 1e-3: rk4 keeps it to 1.1e-6 of |L0|; the linearised implicit
    // gyroscopic term loses the steady precession (measured 1.25, the top
    // turned over: orientation error 3.14 rad). A hinge to the world, or
    // free bodies, have no such invariant.
    sbtest::Scene top("heavy_top"), pendulum("pendulum_large");
    sbtest::Run rk4(top.s, "rk4", 1e-3, 0, 51, "mujoco"), implicit(top.s, "implicit", 1e-3, 0, 51, "mujoco");
    ASSERT_EQ(rk4.r.status, SB_RUN_OK) << rk4.r.detail;
    ASSERT_EQ(implicit.r.status, SB_RUN_OK) << implicit.r.detail;
    ASSERT_TRUE(rk4.r.has_axial_momentum);
    EXPECT_LT(rk4.r.axial_momentum_drift, 2e-6);
    EXPECT_GT(rk4.r.axial_momentum_drift, 0.0);
    EXPECT_GT(implicit.r.axial_momentum_drift, 1.0);
    sbtest::Run hinge(pendulum.s, "rk4", 1e-3, 0, 3, "mujoco");
    EXPECT_FALSE(hinge.r.has_axial_momentum);
}

TEST(RigidMujoco, RefusesWhatReducedCoordinatesCannotHold)
{
    // a loop: the double pendulum's second link also hinged to the world
    sbtest::Scene scene("double_pendulum");
    std::vector<sb_joint> joints(scene.s.joints, scene.s.joints + scene.s.joint_count);
    sb_joint closing = joints[0];
    closing.a = 1;
    closing.anchor[0] = 2.0;
    joints.push_back(closing);
    sb_joint *own = scene.s.joints;
    const size_t own_count = scene.s.joint_count;
    scene.s.joints = joints.data();
    scene.s.joint_count = joints.size();
    {
        Instance run(scene.s, "euler");
        EXPECT_EQ(run.status, SB_ERR_UNSUPPORTED);
        EXPECT_NE(std::string(run.err).find("closes a loop"), std::string::npos) << run.err;
    }
    scene.s.joints = own;
    scene.s.joint_count = own_count;
    // a velocity the hinge does not allow
    scene.s.bodies[1].v[2] = 1.0;
    {
        Instance run(scene.s, "rk4");
        EXPECT_EQ(run.status, SB_ERR_UNSUPPORTED);
        EXPECT_NE(std::string(run.err).find("breaks joint 1"), std::string::npos) << run.err;
    }
    scene.s.bodies[1].v[2] = 0.0;
    // the forces methods have no rigid bodies
    {
        Instance run(scene.s, "euler_forces");
        EXPECT_EQ(run.status, SB_ERR_UNSUPPORTED);
        EXPECT_NE(std::string(run.err).find("no rigid bodies"), std::string::npos) << run.err;
    }
    // particles beside the bodies (only the count is read before refusing)
    scene.s.particle_count = 1;
    {
        Instance run(scene.s, "implicit");
        EXPECT_EQ(run.status, SB_ERR_UNSUPPORTED);
        EXPECT_NE(std::string(run.err).find("no particles beside them"), std::string::npos) << run.err;
    }
    scene.s.particle_count = 0;
    // a hand-built joint naming a body the scene lacks (the loader refuses it first)
    scene.s.joints[1].a = 7;
    {
        Instance run(scene.s, "euler");
        EXPECT_EQ(run.status, SB_ERR_INVALID);
        EXPECT_NE(std::string(run.err).find("joint 1 is not a hinge or ball between two of the scene's 2 bodies"),
                  std::string::npos)
            << run.err;
    }
    scene.s.joints[1].a = 1;
}


TEST(RigidMujoco, AChainDeeperThanMujocosXmlParserNestsStillLoads)
{
    // MuJoCo 2.2's XML parser nests elements at most 100 deep; the adapter
    // goes on in included parts every 64 links. 200 links of hinge_chain's
    // kind, 0.25 m each, hanging straight down, swung by 1 rad/s at the top:
    // the start read back exactly (measured 0) and the joints together
    // after 100 steps (measured anchor gap 7.2e-15 m, axis angle 0, along
    // 50 m of chain: the round-off of composing 200 poses; bound 1e-12).
    std::string json = R"({"name": "deep_chain", "dim": 3, "gravity": [0, -9.81, 0], "duration": 0.1, "bodies": [)";
    const int n = 200;
    for (int i = 0; i < n; ++i) {
        const double y = -0.25 * (i + 0.5), w = 1.0;
        json += std::string(i ? ", " : "") + R"({"mass": 0.1, "inertia": [0.0005208333333333333, 2e-05, 0.0005208333333333333],)" +
                R"( "shape": {"type": "capsule", "radius": 0.02, "half_length": 0.105}, "x": [0, )" +
                std::to_string(y) + R"(, 0], "v": [)" + std::to_string(-w * y) + R"(, 0, 0], "omega": [0, 0, 1]})";
    }
    json += R"(], "joints": [)";
    for (int i = 0; i < n; ++i)
        json += std::string(i ? ", " : "") + R"({"type": "hinge", "a": )" + std::to_string(i) + R"(, "b": )" +
                (i ? std::to_string(i - 1) : std::string("\"world\"")) + R"(, "anchor": [0, )" +
                std::to_string(-0.25 * i) + R"(, 0], "axis": [0, 0, 1]})";
    json += "]}";
    sbtest::Parsed scene(json);
    ASSERT_EQ(scene.error, "");
    const sbtest::BodyRun r = sbtest::run_bodies(scene.s, "mujoco", "euler", 1e-3, 100);
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_LE(start_gap(scene.s, r.start), 1e-14);
    EXPECT_LE(r.worst_drift.anchor_gap, 1e-12);
    EXPECT_LE(r.worst_drift.axis_angle, 1e-12);
}

// ---- contacts (issue 24) ---------------------------------------------------
// The bodies' shapes against the scene's planes and each other: MuJoCo's
// soft contacts (mujoco_bodies.c derives the mapping), at dt 1e-3 as the
// rigid tests above. Each figure measured, asserted against its closed form.

#include "contact_checks.h"

namespace {

namespace contact = sbtest::contact;

const double kG = 9.81;

double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The pyramid's slide: MuJoCo's contact frame for a normal n (mju_makeFrame
// in 2.2: the first tangent is (0, 1, 0) made orthogonal to n, or (0, 0, 1)
// when |n_y| >= 0.5), and the friction of condim 3's four edges n +- mu t1,
// n +- mu t2 opposing a slip at angle alpha to t1: the edges' forces
// f1 t1 + f2 t2 in the ratio cos : sin sum to N, so |F| = mu N /
// (|cos alpha| + |sin alpha|), the cone's mu N only along an axis.
double pyramid_slide(const sb_scene &s)
{
    const double *n = s.colliders[0].normal;
    double t1[3] = {0, 0, 0};
    t1[std::fabs(n[1]) < 0.5 ? 1 : 2] = 1;
    const double along = dot3(n, t1);
    for (int k = 0; k < 3; ++k)
        t1[k] -= along * n[k];
    double down[3];
    const double gn = dot3(s.gravity, n);
    for (int k = 0; k < 3; ++k)
        down[k] = s.gravity[k] - gn * n[k];
    const double c = std::fabs(dot3(t1, down)) / (contact::length(t1) * contact::length(down));
    const double sine = std::sqrt(1 - c * c), cosine_slope = -gn / kG, sine_slope = contact::length(down) / kG;
    const double mu = s.contact.friction;
    return kG * (sine_slope - mu * cosine_slope / (c + sine));
}

// A ball of radius 0.1 m meeting the plane y = 0 at 1 m/s with no gravity:
// the speed it leaves with, over the speed it came in with.
double bounce(const char *method, double restitution)
{
    const std::string json =
        R"({"name": "bounce", "dim": 3, "gravity": [0, 0, 0], "duration": 0.3, "samples": 2, "bodies": [)"
        R"({"mass": 1, "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 0.11, 0], "v": [0, -1, 0]}],)"
        R"( "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}], "contact": {"restitution": )" +
        std::to_string(restitution) + R"(, "friction": 0}})";
    sbtest::Parsed scene(json);
    EXPECT_EQ(scene.error, "");
    auto run = contact::run(scene.s, "mujoco", method, 1e-3);
    EXPECT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
    return contact::body(*run, run->r.sample_count - 1).v[1];
}

}  // namespace

TEST(RigidMujoco, EveryRigidMethodClaimsPlanesPairsFrictionAndRestitution)
{
    const sb_engine &e = sbtest::engine("mujoco");
    const uint64_t contacts = SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION;
    for (uint32_t k = 0; k < e.method_count; ++k) {
        const sb_method &m = e.methods[k];
        const bool forces = std::string(m.name).find("_forces") != std::string::npos;
        EXPECT_EQ((m.capabilities & contacts) == contacts, !forces) << m.name;
        // sphere and box colliders are not claimed (the particles cannot collide)
        EXPECT_EQ(m.capabilities & (SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER), 0u) << m.name;
        if (!forces) {
            EXPECT_NE(std::string(m.description).find("solimp d = impedance 0.9999"), std::string::npos) << m.name;
        }
    }
}

TEST(RigidMujoco, TheBoxSlidesDownTheSlopeAtTheClosedFormsAcceleration)
{
    // a = g (sin 30 - 0.3 cos 30) = 2.3563 m/s^2, from the speeds at 0.2 s
    // and 1 s. Measured: euler 2.36431 (+0.34 %), rk4 2.36246 (+0.26 %),
    // implicit 2.35502 (-0.05 %); the error is the soft box rocking on its
    // four corner contacts, not a steady bias (euler at 5e-4 s: -0.41 %, at
    // 2.5e-4 s: +0.06 %), so 0.5 % for every method. The position error
    // against x = a t^2 / 2 (r.max_pos): euler 4.99e-3 m, rk4 8.2e-4,
    // implicit 3.97e-3, bounds 1.3 times those.
    sbtest::Scene s("incline_slide");
    const double a = kG * (0.5 - 0.3 * std::sqrt(3.0) / 2);
    struct Expect { const char *method; double max_pos; };
    for (const Expect &x : {Expect{"euler", 4.99e-3}, Expect{"rk4", 8.2e-4}, Expect{"implicit", 3.97e-3}}) {
        auto run = contact::run(s.s, "mujoco", x.method, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
        EXPECT_NEAR(contact::acceleration(*run, 0.2, 1.0) / a, 1.0, 5e-3) << x.method;
        EXPECT_LE(run->r.max_pos, 1.3 * x.max_pos) << x.method;
        // it slides straight down the fall line (measured 4.3e-4 rad euler)
        EXPECT_LT(contact::path_angle_from_fall_line(*run, s.s, s.s.colliders[0].normal, run->r.sample_count - 1),
                  2e-3)
            << x.method;
    }
}

TEST(RigidMujoco, OnTheTurnedSlopeThePyramidWeakensFrictionAndBendsThePath)
{
    // The same slope turned 45 degrees about y. MuJoCo's contact frame does
    // not turn with it: the fall line lies 49.2 degrees from the first
    // tangent (pyramid_slide), so the pyramid's friction is mu N / 1.411 and
    // the box slides at g (sin 30 - 0.3 cos 30 / 1.411) = 3.098 m/s^2 where
    // the cone gives 2.356: measured euler 3.0892, rk4 3.0864, implicit
    // 3.0848 (0.3 to 0.4 % under the pyramid's figure: the path bends, 1 %
    // bound). Its path turns off the fall line by 0.0573 rad (euler), 0.0582
    // (rk4), 0.0593 (implicit): the edges' forces do not exactly oppose the
    // slip; 0.058 +- 0.005. On the straight slope the fall line is MuJoCo's
    // second tangent, one pair of edges acts and the pyramid is exact (above).
    sbtest::Scene turned("incline_slide_turned"), straight("incline_slide");
    const double cone = kG * (0.5 - 0.3 * std::sqrt(3.0) / 2), pyramid = pyramid_slide(turned.s);
    EXPECT_NEAR(pyramid, 3.098, 1e-3);
    EXPECT_NEAR(pyramid_slide(straight.s), cone, 1e-12);
    const double *n = turned.s.colliders[0].normal;
    for (const char *m : kRigidMethods) {
        auto run = contact::run(turned.s, "mujoco", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
        const double a = contact::acceleration(*run, 0.2, 1.0);
        EXPECT_NEAR(a / pyramid, 1.0, 1e-2) << m;
        EXPECT_GT(a / cone, 1.25) << m;  // 31 % faster than Coulomb's cone
        EXPECT_NEAR(contact::path_angle_from_fall_line(*run, turned.s, n, run->r.sample_count - 1), 0.058, 5e-3)
            << m;
    }
}

TEST(RigidMujoco, WithTheEllipticConeTheTurnedSlopeIsTheStraightOne)
{
    // cone=elliptic: friction is a cone in MuJoCo's contact frame, which
    // has no preferred direction, so the turned slope is the straight one
    // turned: measured the same acceleration to 7 digits (euler 2.367129,
    // +0.46 % of the closed form; rk4 2.361267, +0.21 %; implicit 2.378190,
    // +0.93 %: the rocking above, 1 % bound) and a path 6.9e-4 rad (euler)
    // to 1.2e-3 rad (rk4) off the fall line (bound 2e-3).
    sbtest::Scene turned("incline_slide_turned"), straight("incline_slide");
    const double cone = kG * (0.5 - 0.3 * std::sqrt(3.0) / 2);
    const std::vector<sb_option> elliptic = {{"cone", "elliptic"}};
    for (const char *m : kRigidMethods) {
        auto a = contact::run(turned.s, "mujoco", m, 1e-3, -1, elliptic);
        auto b = contact::run(straight.s, "mujoco", m, 1e-3, -1, elliptic);
        ASSERT_EQ(a->r.status, SB_RUN_OK) << a->r.detail;
        ASSERT_EQ(b->r.status, SB_RUN_OK) << b->r.detail;
        const double turned_a = contact::acceleration(*a, 0.2, 1.0), straight_a = contact::acceleration(*b, 0.2, 1.0);
        EXPECT_NEAR(turned_a / cone, 1.0, 1e-2) << m;
        EXPECT_NEAR(turned_a / straight_a, 1.0, 1e-6) << m;
        EXPECT_LT(contact::path_angle_from_fall_line(*a, turned.s, turned.s.colliders[0].normal, a->r.sample_count - 1),
                  2e-3)
            << m;
    }
}

TEST(RigidMujoco, FrictionHoldsTheBoxButTheSoftContactLetsItCreep)
{
    // mu 0.8 > tan 30: it must stay. A soft contact leaks (1 - d) of the
    // pull (mujoco_bodies.c), so it creeps: measured over 10 s 9.96e-5 m
    // (euler, implicit), 6.67e-5 m (rk4), at 3.25e-6 m/s (all three) with
    // d = 0.9999; bounds 1.3 times those. At MuJoCo's default d = 0.95 the
    // leak is 500 times larger: measured 1.62e-3 m/s, 1.63e-2 m in 10 s.
    sbtest::Scene s("incline_stick");
    const double *n = s.s.colliders[0].normal;
    struct Expect { const char *method; double distance; };
    for (const Expect &x : {Expect{"euler", 9.96e-5}, Expect{"rk4", 6.67e-5}, Expect{"implicit", 9.96e-5}}) {
        auto run = contact::run(s.s, "mujoco", x.method, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
        const sb_creep creep = contact::creep(*run, n);
        EXPECT_LE(creep.distance, 1.3 * x.distance) << x.method;
        EXPECT_LE(creep.speed, 1.3 * 3.25e-6) << x.method;
    }
    auto loose = contact::run(s.s, "mujoco", "euler", 1e-3, -1, {{"impedance", "0.95"}});
    ASSERT_EQ(loose->r.status, SB_RUN_OK) << loose->r.detail;
    const sb_creep creep = contact::creep(*loose, n);
    EXPECT_GT(creep.speed, 400 * 3.25e-6);
    EXPECT_GT(creep.distance, 100 * 9.96e-5);
}

TEST(RigidMujoco, ARestingBoxSinksByTheSoftContactsLeak)
{
    // A 1 kg box (0.2 x 0.1 x 0.2 m) resting on the plane y = 0 for 1 s: it
    // sinks until its contacts' leak is held, measured 1.533e-8 m with
    // d = 0.9999 and 7.664e-6 m with MuJoCo's default d = 0.95, the same in
    // every method (at rest, to 2e-15 m/s). One contact row would sink by
    // (1 - d) g / (d K) = 3.9e-7 m and 2.1e-4 m (K = 1/T^2 = 2500 /s^2): the
    // four corners' sixteen pyramid edges share the load, and the box sinks
    // 1/26 of that in both. Bounds 1 % (the figure is steady).
    const std::string json =
        R"({"name": "resting_box", "dim": 3, "gravity": [0, -9.81, 0], "duration": 1, "samples": 11, "bodies": [)"
        R"({"mass": 1, "shape": {"type": "box", "half_extents": [0.1, 0.05, 0.1]}, "x": [0, 0.05, 0]}],)"
        R"( "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}], "contact": {"restitution": 0, "friction": 0.5}})";
    sbtest::Parsed scene(json);
    ASSERT_EQ(scene.error, "");
    for (const char *m : kRigidMethods) {
        for (const char *d : {"0.9999", "0.95"}) {
            auto run = contact::run(scene.s, "mujoco", m, 1e-3, -1, {{"impedance", d}});
            ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
            const sb_body_state &end = contact::body(*run, run->r.sample_count - 1);
            EXPECT_NEAR(0.05 - end.x[1], std::string(d) == "0.95" ? 7.664e-6 : 1.533e-8,
                        std::string(d) == "0.95" ? 7.664e-8 : 1.533e-10)
                << m << " " << d;
            EXPECT_LT(std::fabs(end.v[1]), 1e-12) << m << " " << d;
        }
    }
}

TEST(RigidMujoco, TheSphereRollsAtFiveSeventhsOfGSinTheta)
{
    // a = (5/7) g sin 30 = 3.5036 m/s^2: measured 3.503571 in every method
    // (the closed form's 3.5035714), so 1e-5 relative. The position error
    // against the closed form (r.max_pos, an axis tip at 1 m): euler and
    // implicit 3.755e-2 m, the core's semi-implicit Euler term a h t / 2
    // (1 + 1/r) = 3.854e-2 m (test_rigid_contacts.cpp; bound 5 %); rk4
    // 3.70e-4 m, bound 1.3 times: first order too (7.5e-4, 3.7e-4, 1.9e-4,
    // 1.0e-4 m at 2, 1, 0.5, 0.25 ms), 1/100 of Euler's: RK4's stages do
    // not make the contact fourth order.
    sbtest::Scene s("rolling_sphere");
    const double a = 5.0 / 7.0 * kG * 0.5;
    for (const char *m : kRigidMethods) {
        auto run = contact::run(s.s, "mujoco", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
        EXPECT_NEAR(contact::acceleration(*run, 0.2, 2.0) / a, 1.0, 1e-5) << m;
        if (std::string(m) == "rk4")
            EXPECT_LE(run->r.max_pos, 1.3 * 3.70e-4);
        else
            EXPECT_NEAR(run->r.max_pos, a * 1e-3 * 2.0 / 2 * (1 + 1 / 0.1), 0.05 * 3.854e-2) << m;
    }
}

TEST(RigidMujoco, TheSlidingBallStopsSlippingLateByTheSoftFrictionsTail)
{
    // v0 = 2 m/s, mu 0.2: Coulomb stops the slip at t* = 2 v0 / (7 mu g) =
    // 0.29125 s at 5/7 v0 = 1.4286 m/s. MuJoCo's friction row asks for the
    // acceleration -B u of a slip u (B = 2/T = 100 /s) and is capped by
    // mu N: the cap holds (the slip falls at a_s = 7/2 mu g = 6.87 m/s^2)
    // until B u < a_s, then the slip decays as e^(-B t). So it falls below
    // 1e-3 m/s at t* + (ln(a_s / (B 1e-3)) - 1) / B = 0.3236 s, the next
    // sample (every 5 ms) 0.325 s: measured 0.325 in every method. The final
    // speed: measured 1.428517 (euler, implicit: -5.5e-5 m/s), 1.428564
    // (rk4: -7e-6), bound 7e-5 m/s.
    sbtest::Scene s("sliding_to_rolling");
    const double *n = s.s.colliders[0].normal;
    const double t_star = 2 * 2.0 / (7 * 0.2 * kG), a_s = 3.5 * 0.2 * kG, B = 100;
    const double t_soft = t_star + (std::log(a_s / (B * 1e-3)) - 1) / B;
    EXPECT_NEAR(t_soft, 0.3236, 1e-4);
    for (const char *m : kRigidMethods) {
        auto run = contact::run(s.s, "mujoco", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
        const double t = contact::slip_stop_time(*run, n, 0.1, 1e-3);
        EXPECT_GE(t, t_soft) << m;
        EXPECT_LT(t, t_soft + 0.005) << m;  // the first sample after it
        EXPECT_NEAR(contact::length(contact::body(*run, run->r.sample_count - 1).v), 5.0 / 7.0 * 2.0, 7e-5) << m;
    }
}

TEST(RigidMujoco, TheCradleMovesTheFourTouchingBallsAsOneBlock)
{
    // Closed form with e = 1: 0, 0, 0, 0, 1 m/s. MuJoCo solves every
    // contact at once, and a soft contact's rows follow r'' = -B r' - K r in
    // constraint space: the three contacts between the touching balls start
    // at r = 0, r' = 0 and stay there, so balls 1-4 are one 4 kg block the
    // striker meets elastically (e = 1: B = 0): (1 - 4)/5 = -0.6 m/s back,
    // 2/5 = 0.4 forward for each of the four. Measured euler -0.6019,
    // 0.3982, 0.3995, 0.4012, 0.4031 (the block's own contacts ring a
    // little), rk4 -0.6005, 0.3995, 0.3999, 0.4002, 0.4009, implicit as
    // euler to 1e-4: bounds 0.005 (euler, implicit), 0.001 (rk4). Momentum
    // is kept to round-off (measured 1.5e-14 euler, 3.6e-15 rk4, 0 implicit,
    // with mu = 0 written as condim 1; bound 1e-12); the undamped contact
    // spring gains energy in the explicit steps: measured E/E0 1.003857
    // (euler, implicit), 1.001027 (rk4), bounds 1.3 times the gain.
    sbtest::Scene s("newtons_cradle");
    const double expect[5] = {-0.6, 0.4, 0.4, 0.4, 0.4};
    struct Gain { const char *method; double energy; };
    for (const Gain &g : {Gain{"euler", 3.857e-3}, Gain{"rk4", 1.027e-3}, Gain{"implicit", 3.857e-3}}) {
        const char *m = g.method;
        auto run = contact::run(s.s, "mujoco", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
        const std::vector<double> v = contact::outgoing_velocities(*run);
        ASSERT_EQ(v.size(), 5u);
        double momentum = 0, energy = 0;
        for (size_t i = 0; i < 5; ++i) {
            EXPECT_NEAR(v[i], expect[i], std::string(m) == "rk4" ? 1e-3 : 5e-3) << m << " ball " << i;
            momentum += v[i];
            energy += 0.5 * v[i] * v[i];
        }
        EXPECT_NEAR(momentum, 1.0, 1e-12) << m;
        EXPECT_GE(energy / 0.5 - 1, 0.0) << m;
        EXPECT_LE(energy / 0.5 - 1, 1.3 * g.energy) << m;
    }
}

TEST(RigidMujoco, TheTenBoxStackStands)
{
    // Ten 0.2 m boxes: every box within its half side (0.1 m) of its
    // start. The scene's 10 s take 4 s (euler) to 17 s (rk4) here, and the
    // stack has settled by 2 s: the drift (the box that moved most) at 2 s
    // is the 10 s one to 4 digits, measured euler 9.121e-5 m (box 1),
    // implicit 2.437e-4 (box 8), rk4 4.717e-5 (box 2: not run here, 3.4 s
    // for 2 s). The stack sinks by its contacts and stays; bounds 1.3 times.
    sbtest::Scene s("box_stack");
    struct Expect { const char *method; double drift; };
    for (const Expect &x : {Expect{"euler", 9.121e-5}, Expect{"implicit", 2.437e-4}}) {
        sbtest::Run run(s.s, x.method, 1e-3, 2.0, 21, "mujoco");
        ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
        const sb_stand_judgement j = contact::stand(run, s.s);
        EXPECT_EQ(j.stands, 1) << x.method;
        EXPECT_LE(j.drift, 1.3 * x.drift) << x.method;
        EXPECT_GT(j.drift, 0.7 * x.drift) << x.method;  // it does sink
    }
}

// Four 1 m blocks with overhangs 1/(2i) of their length scaled by 1 + eps
// must fall and by 1 - eps stand; MuJoCo gets eps = 20 % and 5 % right in
// every method. The scenes' 3 s take 0.6 to 2 s a run here: the judgement is
// made at 1 s, where the top block has already gone (the 3 s runs judge
// alike: drifts 0.26 m and 0.27 m falling, 1e-6 to 6e-6 m standing).
TEST(RigidMujoco, TheHarmonicStacksBeyondTheBalanceFall)
{
    // Measured drift at 1 s (the top block, box 3): falls_20 0.2626 m
    // (euler), 0.2609 (rk4), 0.2626 (implicit); falls_5 0.301, 0.297, 0.300.
    // Falling: beyond its size 0.1 m; bound 0.2 m.
    for (const char *m : kRigidMethods)
        for (const char *name : {"harmonic_stack_falls_20", "harmonic_stack_falls_5"}) {
            sbtest::Scene s(name);
            sbtest::Run run(s.s, m, 1e-3, 1.0, 21, "mujoco");
            ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
            const sb_stand_judgement j = contact::stand(run, s.s);
            EXPECT_EQ(j.stands, 0) << name << " " << m;
            EXPECT_GT(j.drift, 0.2) << name << " " << m;
            EXPECT_EQ(j.which, 3u) << name << " " << m;
        }
}

TEST(RigidMujoco, TheHarmonicStacksWithinTheBalanceStand)
{
    // Measured drift at 1 s: stands_20 2.3e-6 m (euler), 4.6e-6 (rk4), 2.2e-6
    // (implicit); stands_5 2.3e-6, 8.3e-7, 6.4e-6: the contacts' sink, no
    // tipping (bound 1e-5 m).
    for (const char *m : kRigidMethods)
        for (const char *name : {"harmonic_stack_stands_20", "harmonic_stack_stands_5"}) {
            sbtest::Scene s(name);
            sbtest::Run run(s.s, m, 1e-3, 1.0, 21, "mujoco");
            ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
            const sb_stand_judgement j = contact::stand(run, s.s);
            EXPECT_EQ(j.stands, 1) << name << " " << m;
            EXPECT_LT(j.drift, 1e-5) << name << " " << m;
        }
}

TEST(RigidMujoco, RestitutionIsTheContactSpringsDampingRatio)
{
    // A ball meets a plane at 1 m/s with no gravity: the contact spring's
    // damping ratio zeta(e) (mujoco_bodies.c) returns it at e v0, or at
    // exp(-2) = 0.135 for e <= exp(-2) (critical damping). Measured:
    //   e         0      0.1    0.3     0.5     0.8     1
    //   euler     0.1240 0.1240 0.2890  0.4917  0.7968  1.00018
    //   rk4       0.1331 0.1331 0.2975  0.4979  0.7990  1.00003
    //   implicit  as euler (to 2e-5)
    // Euler's error is its first order in h w0 = 0.05 (the spring and the
    // damper taken at the step's start); bounds 0.015 (euler, implicit),
    // 0.005 (rk4).
    for (const char *m : kRigidMethods)
        for (double e : {0.0, 0.1, 0.3, 0.5, 0.8, 1.0}) {
            const double target = std::fmax(e, std::exp(-2.0));
            EXPECT_NEAR(bounce(m, e), target, std::string(m) == "rk4" ? 5e-3 : 1.5e-2) << m << " e " << e;
        }
}

TEST(RigidMujoco, RefusesWhatItsContactsCannotExpress)
{
    // a 2-D scene with contacts: its bodies are free 3-D bodies in MuJoCo,
    // its boxes' third half extent 0
    {
        sbtest::Scene scene("rolling_sphere_2d");
        Instance run(scene.s, "euler");
        EXPECT_EQ(run.status, SB_ERR_UNSUPPORTED);
        EXPECT_STREQ(run.err,
                     "engine mujoco's contacts are 3-D: a 2-D scene's bodies are free 3-D bodies that only "
                     "symmetry would keep in the plane, and its boxes have no depth");
    }
    sbtest::Scene scene("rolling_sphere");
    // bodies inside a sphere collider: a MuJoCo geom is solid
    {
        sb_collider inside{};
        inside.type = SB_COLLIDER_SPHERE;
        inside.radius = 10;
        inside.inside = 1;
        sb_collider *own = scene.s.colliders;
        scene.s.colliders = &inside;
        Instance run(scene.s, "rk4");
        scene.s.colliders = own;
        EXPECT_EQ(run.status, SB_ERR_UNSUPPORTED);
        EXPECT_STREQ(run.err, "engine mujoco cannot express collider 0: bodies inside a sphere (a MuJoCo geom is solid)");
    }
    // the options
    {
        const sb_engine &e = sbtest::engine("mujoco");
        sb_instance *inst = nullptr;
        char err[256] = "";
        const sb_option bad[] = {{"cone", "round"}, {"impedance", "1"}, {"substeps", "2"}};
        const char *expect[] = {"option cone: expected pyramidal or elliptic, got \"round\"",
                                "option impedance: expected a number in [0.0001, 0.9999], got \"1\"",
                                "method implicit has no option \"substeps\" (options: cone, impedance, timeconst)"};
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(e.create(&scene.s, "implicit", &bad[k], 1, &inst, err, sizeof err), SB_ERR_INVALID);
            EXPECT_STREQ(err, expect[k]);
        }
    }
    // particles collide with nothing: refused by the adapter, naming the needs
    {
        sbtest::Scene ball("bouncing_ball");
        Instance run(ball.s, "euler");
        EXPECT_EQ(run.status, SB_ERR_UNSUPPORTED);
        EXPECT_STREQ(run.err,
                     "engine mujoco, method euler cannot express: plane_collider, restitution for particles (MuJoCo's "
                     "contacts are soft, solref and solimp, with no coefficient of restitution; only its rigid bodies "
                     "collide)");
    }
}

TEST(RigidMujoco, TheContactSpringFollowsTheStepAsRefsafeWould)
{
    // MuJoCo's refsafe (T >= 2 h) does not act on the direct solref, so
    // the adapter's step sets T = max(0.02, 2 h) itself. Without it the
    // ten-box stack blew up at h = 0.02 s (h B = 2: measured drift 15 m in
    // 2 s, euler); with it it stands, measured drift 1.40e-2 m (euler),
    // 2.70e-2 m (implicit) at 2 s (bounds 1.3 times; its own half side is
    // 0.1 m). At h <= 0.01 s nothing changes (the drifts above at 1e-3 s;
    // 1.31e-3 m at 0.01 s, euler). At 0.04 s it falls (1.0 m, euler).
    sbtest::Scene s("box_stack");
    struct Expect { const char *method; double drift; };
    for (const Expect &x : {Expect{"euler", 1.40e-2}, Expect{"implicit", 2.70e-2}}) {
        sbtest::Run run(s.s, x.method, 0.02, 2.0, 21, "mujoco");
        ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
        const sb_stand_judgement j = contact::stand(run, s.s);
        EXPECT_EQ(j.stands, 1) << x.method;
        EXPECT_LE(j.drift, 1.3 * x.drift) << x.method;
    }
}

TEST(RigidMujoco, CapsulesLieAlongTheBodysYAndBoxCollidersHoldBodies)
{
    // A capsule (radius 0.05 m, half length 0.2 m) standing on its end on
    // the plane y = 0 rests with its centre at 0.25 m: MuJoCo's capsule lies
    // along its geom's z, the adapter's fromto puts it along the body's y
    // (along z it would drop to 0.05 m). A box resting on a box collider
    // (the static box [-1, 1] x [-1, 0] x [-1, 1]) stays on its top face.
    // Measured sink 6.13e-8 m (capsule, one contact at its end) and 3.07e-8
    // m (box on box, MuJoCo's box-box contacts), every method; bound 1e-6 m.
    const std::string capsule =
        R"({"name": "standing_capsule", "dim": 3, "gravity": [0, -9.81, 0], "duration": 1, "samples": 11, "bodies": [)"
        R"({"mass": 1, "shape": {"type": "capsule", "radius": 0.05, "half_length": 0.2}, "x": [0, 0.25, 0]}],)"
        R"( "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}], "contact": {"restitution": 0, "friction": 0.5}})";
    const std::string box =
        R"({"name": "box_on_box", "dim": 3, "gravity": [0, -9.81, 0], "duration": 1, "samples": 11, "bodies": [)"
        R"({"mass": 1, "shape": {"type": "box", "half_extents": [0.1, 0.05, 0.1]}, "x": [0, 0.05, 0]}],)"
        R"( "colliders": [{"type": "box", "min": [-1, -1, -1], "max": [1, 0, 1]}], "contact": {"restitution": 0, "friction": 0.5}})";
    struct Case { const std::string *json; double rest; };
    for (const Case &c : {Case{&capsule, 0.25}, Case{&box, 0.05}}) {
        sbtest::Parsed scene(*c.json);
        ASSERT_EQ(scene.error, "");
        for (const char *m : kRigidMethods) {
            Instance run(scene.s, m);
            ASSERT_EQ(run.status, SB_OK) << run.err;
            for (int k = 0; k < 1000; ++k)
                ASSERT_EQ(run.e.step(run.inst, 1e-3, run.err, sizeof run.err), SB_OK) << run.err;
            sb_body_state st{};
            run.e.read_bodies(run.inst, &st);
            EXPECT_GE(c.rest - st.x[1], 0.0) << m;
            EXPECT_LT(c.rest - st.x[1], 1e-6) << m;
        }
    }
}

#include "cli_support.h"

namespace {
using clitest::Cli;
using clitest::Result;
}  // namespace

TEST_F(Cli, IdentifyNamesTheCoreMethodOfEachRotationUpdate)
{
    // stepbench identify on the tumbling box: MuJoCo implicit is the core's
    // implicit gyroscopic step and MuJoCo Euler its symplectic Euler, to
    // round-off (measured 4.4e-15 and 9.2e-15 of the scene size); so are
    // Bullet's default (4.2e-13) and btMultiBody (1.0e-13)
    struct Expect { const char *engine, *method, *core; };
    for (const Expect &x : {Expect{"mujoco", "implicit", "implicit_gyroscopic"}, Expect{"mujoco", "euler", "symplectic_euler"},
                            Expect{"bullet", "gyro_implicit_body", "implicit_gyroscopic"},
                            Expect{"bullet", "multibody", "symplectic_euler"}}) {
        if (!sb_host_find(&sbtest::host(), x.engine))
            continue;  // bullet is tested where it is built
        const Result r = run({"identify", "--engine", x.engine, "--method", x.method, "--scene",
                              sbtest::scene_path("tumbling_box"), "--json"});
        ASSERT_EQ(r.status, 0) << r.err;
        json_t *j = clitest::parse(r.out);
        ASSERT_NE(j, nullptr) << r.out;
        EXPECT_STREQ(json_string_value(json_object_get(j, "best")), x.core) << x.engine << "/" << x.method;
        const double difference = json_number_value(json_object_get(json_object_get(j, "relative_difference"), x.core));
        EXPECT_LT(difference, 1e-12) << x.engine << "/" << x.method;
        json_decref(j);
    }
}

