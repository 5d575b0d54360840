// box2d's rigid bodies and joints through its adapter (issue 23): method
// revolute_joint (b2RevoluteJoint, float). The planar scenes only: in 2-D rotation is a scalar
// and the gyroscopic term vanishes, so the spinning (3-D) scenes are
// refused by dimension.
#include "rigid_checks.h"

#include <cstdio>

extern "C" {
#include "stepbench/elliptic.h"
}

namespace {

constexpr const char *kEngine = "box2d";
constexpr const char *kMethod = "revolute_joint";

// The pendulum's angle from the downward vertical, from its centre of mass
// (the pivot is the origin): x = d (sin theta, -cos theta).
double pendulum_angle(const sb_body_state &st)
{
    return std::atan2(st.x[0], -st.x[1]);
}

struct PendulumRun {
    sb_status status = SB_ERR_INTERNAL;
    std::string error;
    double max_theta_error = 0;  // over the first closed-form period, rad
    double period = NAN;         // mean of the full swings seen (s)
    double closed_period = NAN;  // 4 K(k) / w0 (s)
    double max_abs_theta = 0;    // over the run: beyond pi it went over the top
};

// pendulum_large_2d at dt for its 10 s: theta(t) against the closed form
// theta(t) = 2 arcsin(k sn(K - w0 t, k)), k = sin(theta0 / 2), over the first
// period, and the period from the times theta crosses 0 downwards (linear
// interpolation; theta unwrapped, so a turn over the top is seen).
PendulumRun run_pendulum(double dt, std::vector<sb_option> options = {})
{
    PendulumRun r;
    sbtest::Scene scene("pendulum_large_2d");
    const sb_engine &e = sbtest::engine(kEngine);
    char err[512] = "";
    sb_instance *inst = nullptr;
    r.status = e.create(&scene.s, kMethod, options.data(), options.size(), &inst, err, sizeof err);
    if (r.status != SB_OK) {
        r.error = err;
        return r;
    }
    sb_body_state st;
    e.read_bodies(inst, &st);
    const double theta0 = pendulum_angle(st), k = std::sin(theta0 / 2), m = k * k, K = sb_elliptic_k(m);
    const double w0 = std::sqrt(14.715);  // m g d / I_pivot = 1 * 9.81 * 0.5 / (1/3)
    r.closed_period = 4 * K / w0;
    const long steps = std::lround(scene.s.duration / dt);
    double before = theta0;
    std::vector<double> crossings;  // theta going from > 0 to <= 0
    for (long i = 1; i <= steps; ++i) {
        r.status = e.step(inst, dt, err, sizeof err);
        if (r.status != SB_OK) {
            r.error = err;
            break;
        }
        e.read_bodies(inst, &st);
        const double t = dt * double(i);
        double theta = pendulum_angle(st);
        theta += 2 * M_PI * std::round((before - theta) / (2 * M_PI));  // unwrapped
        r.max_abs_theta = std::fmax(r.max_abs_theta, std::fabs(theta));
        if (t <= r.closed_period) {
            double sn, cn, dn;
            sb_jacobi(K - w0 * t, m, &sn, &cn, &dn);
            r.max_theta_error = std::fmax(r.max_theta_error, std::fabs(theta - 2 * std::asin(k * sn)));
        }
        if (before > 0 && theta <= 0)
            crossings.push_back(t - dt * theta / (theta - before));
        before = theta;
    }
    e.destroy(inst);
    if (crossings.size() >= 2)
        r.period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
    return r;
}

// The largest |E(t) - E(0)| over a run of `scene` at dt (J), gravity's
// potential in: the chains start at rest on y = 0, so E(0) = 0 and a ratio
// E/E0 has no meaning; the drift is given against the potential energy the
// chain releases hanging straight down instead.
double max_energy_change(const sb_scene &scene, double dt)
{
    const sb_engine &e = sbtest::engine(kEngine);
    char err[512] = "";
    sb_instance *inst = nullptr;
    if (e.create(&scene, kMethod, nullptr, 0, &inst, err, sizeof err) != SB_OK)
        return NAN;
    std::vector<sb_body_state> now(scene.body_count);
    e.read_bodies(inst, now.data());
    const double e0 = sb_bodies_energy(&scene, now.data());
    double worst = 0;
    for (long i = 0, steps = std::lround(scene.duration / dt); i < steps; ++i) {
        if (e.step(inst, dt, err, sizeof err) != SB_OK) {
            worst = NAN;
            break;
        }
        e.read_bodies(inst, now.data());
        worst = std::fmax(worst, std::fabs(sb_bodies_energy(&scene, now.data()) - e0));
    }
    e.destroy(inst);
    return worst;
}

// What the chain's bodies release falling from y = 0 to hanging straight
// down from the world anchor at the origin, sum m_i g |x_i| (J).
double hanging_energy(const sb_scene &scene)
{
    double sum = 0;
    for (size_t i = 0; i < scene.body_count; ++i)
        sum += scene.bodies[i].mass * 9.81 * std::hypot(scene.bodies[i].x[0], scene.bodies[i].x[1]);
    return sum;
}

double quaternion_gap(const double a[4], const double b[4])  // up to the sign of q
{
    double plus = 0, minus = 0;
    for (int d = 0; d < 4; ++d) {
        plus = std::fmax(plus, std::fabs(a[d] - b[d]));
        minus = std::fmax(minus, std::fabs(a[d] + b[d]));
    }
    return std::fmin(plus, minus);
}

TEST(RigidBox2d, ReadBackStartIsTheScenes)
{
    for (const char *name : {"pendulum_large_2d", "double_pendulum_2d", "hinge_chain_2d"}) {
        sbtest::Scene scene(name);
        const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3, 0);
        ASSERT_EQ(run.status, SB_OK) << name << ": " << run.error;
        for (size_t i = 0; i < scene.s.body_count; ++i) {
            const sb_body &b = scene.s.bodies[i];
            const sb_body_state &st = run.start[i];
            for (int d = 0; d < 3; ++d) {  // float: 1 m values round to 6e-8, the angle to 1.2e-7 rad
                EXPECT_NEAR(st.x[d], b.x[d], 1e-6) << name << " body " << i;
                EXPECT_NEAR(st.v[d], b.v[d], 1e-6) << name << " body " << i;
                EXPECT_NEAR(st.omega[d], b.omega[d], 1e-6) << name << " body " << i;
            }
            EXPECT_LE(quaternion_gap(st.q, b.q), 1e-6) << name << " body " << i;
        }
    }
}

TEST(RigidBox2d, PendulumLarge2dFollowsTheClosedForm)
{
    const PendulumRun fine = run_pendulum(1e-4), coarse = run_pendulum(1e-3);
    ASSERT_EQ(fine.status, SB_OK) << fine.error;
    ASSERT_EQ(coarse.status, SB_OK) << coarse.error;
    // the closed form's period at 170 degrees, 4 K(k) / w0 = 3.9955458 s
    EXPECT_NEAR(fine.closed_period, 3.9955458, 1e-6);
    // never over the top: |theta| stays within its start (the energy only falls)
    EXPECT_LE(fine.max_abs_theta, 2.9670597283903604 + 1e-5);
    // measured -0.2012 s at dt 1e-4 (5 %): the position iterations take energy out each step, and near the top (170
    // degrees) a little less energy is a much shorter period
    EXPECT_LT(fine.period, fine.closed_period);
    EXPECT_NEAR(fine.period, fine.closed_period, 0.25);
    // measured 0.356 rad at dt 1e-4 over the first period
    EXPECT_LE(fine.max_theta_error, 0.45);
    // measured -0.8555 s at dt 1e-3
    EXPECT_NEAR(coarse.period, coarse.closed_period, 1.0);
    // the error is the step's: 4.25 times smaller at dt 1e-4 than at 1e-3 (measured)
    EXPECT_GT(std::fabs(coarse.period - coarse.closed_period), 3 * std::fabs(fine.period - fine.closed_period));
}

TEST(RigidBox2d, HingeChain2dDriftAndEnergyAreBounded)
{
    sbtest::Scene scene("hinge_chain_2d");
    const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // measured 2.328e-4 m at dt 1e-3 (position iterations 3; b2_linearSlop is 5 mm)
    EXPECT_LE(run.worst_drift.anchor_gap, 3e-4);
    EXPECT_GT(run.worst_drift.anchor_gap, 0.0);  // maximal coordinates: the joints do part
    // a 2-D hinge is about z in every body: the axes never part
    EXPECT_LE(run.worst_drift.axis_angle, 1e-12);
    // E(0) = 0 (at rest on y = 0), so the drift is against the 7.848 J the chain releases hanging down.
    // measured 0.5166 J lost = 6.58 % of it over the 2 s
    const double de = max_energy_change(scene.s, 1e-3) / hanging_energy(scene.s);
    EXPECT_LE(de, 0.08);
    EXPECT_LT(sb_bodies_energy(&scene.s, run.end.data()), 0.0);  // lost, not gained
}

TEST(RigidBox2d, DoublePendulum2dKeepsItsJoints)
{
    sbtest::Scene scene("double_pendulum_2d");
    const sbtest::BodyRun run = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // measured 8.06e-5 m and 3.274 J = 16.7 % of 19.62 J lost over 10 s at dt 1e-3
    EXPECT_LE(run.worst_drift.anchor_gap, 1.2e-4);
    const double de = max_energy_change(scene.s, 1e-3) / hanging_energy(scene.s);
    EXPECT_LE(de, 0.2);
}

TEST(RigidBox2d, VelocityIterationsTightenTheJoints)
{
    sbtest::Scene scene("hinge_chain_2d");
    const sbtest::BodyRun by_default = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3);
    const sbtest::BodyRun more = sbtest::run_bodies(scene.s, kEngine, kMethod, 1e-3, -1, {{"velocity_iterations", "30"}});
    ASSERT_EQ(more.status, SB_OK) << more.error;
    // measured 2.125e-4 m against 2.328e-4 m with the default 8 (position_iterations=10 changes nothing:
    // the position pass stops once every joint is within b2_linearSlop = 5 mm)
    EXPECT_LT(more.worst_drift.anchor_gap, 0.95 * by_default.worst_drift.anchor_gap);
}

TEST(RigidBox2d, RefusesWhatItCannotExpress)
{
    const sb_engine &e = sbtest::engine(kEngine);
    char err[512] = "";
    sb_instance *inst = nullptr;
    {  // the spinning scenes are 3-D: a 2-D engine refuses them by dimension
        sbtest::Scene scene("tumbling_box");
        EXPECT_EQ(e.create(&scene.s, kMethod, nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
        EXPECT_EQ(inst, nullptr);
        EXPECT_NE(std::string(err).find("2-D"), std::string::npos) << err;
    }
    sbtest::Scene scene("pendulum_large_2d");
    const sb_option bogus{"no_such_option", "1"};
    EXPECT_EQ(e.create(&scene.s, kMethod, &bogus, 1, &inst, err, sizeof err), SB_ERR_INVALID);
    EXPECT_NE(std::string(err).find("no_such_option"), std::string::npos) << err;
    // the particle methods do not take bodies
    EXPECT_EQ(e.create(&scene.s, "forces", nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
    EXPECT_NE(std::string(err).find(kMethod), std::string::npos) << err;
    // bodies beside particles are refused with the reason
    sbtest::Parsed mix(R"({"name": "mix", "dim": 2, "duration": 1,
        "particles": [{"x": [0, 1], "mass": 1}],
        "bodies": [{"mass": 1, "inertia": 0.1, "x": [0, 0]}]})");
    ASSERT_EQ(mix.error, "");
    EXPECT_EQ(e.create(&mix.s, kMethod, nullptr, 0, &inst, err, sizeof err), SB_ERR_UNSUPPORTED);
    EXPECT_NE(std::string(err).find("particles"), std::string::npos) << err;
}

TEST(RigidBox2d, AngularSpeedCap)
{
    // a free body spinning at 2000 rad/s, no gravity, 10 steps of 1e-3 s
    sbtest::Parsed spin(R"({"name": "spin_2d", "dim": 2, "gravity": [0, 0], "duration": 0.01,
        "bodies": [{"mass": 1, "inertia": 0.1, "x": [0, 0], "omega": 2000}]})");
    ASSERT_EQ(spin.error, "");
    const sbtest::BodyRun run = sbtest::run_bodies(spin.s, kEngine, kMethod, 1e-3);
    ASSERT_EQ(run.status, SB_OK) << run.error;
    // Box2D 2.4 hard-codes b2_maxRotation = pi/2 rad a step: |w| <= (pi/2) / dt = 1570.8 rad/s, to float
    EXPECT_NEAR(run.end[0].omega[2], 1570.796, 0.01);
}

}  // namespace
