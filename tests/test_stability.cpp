// Stability limits of the explicit steppers against theory (DESIGN.md §2),
// with the criterion of DESIGN.md §6: bounded means finite and a position
// error below 10 x the scene size, over the duration or 2000 steps,
// whichever is longer. Each stepper must stay bounded at 0.98 x its limit
// and break the criterion at 1.02 x.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "stability_theory.h"
#include "support.h"

namespace {

// Largest h with |R(-h k)| <= 1 on the decay axis, by bisection on the
// stability polynomial: the limit is derived here, not typed in.
double decay_limit(const std::function<double(double)> &R, double k)
{
    double lo = 1e-6, hi = 10.0;  // |R| <= 1 at lo, > 1 at hi for every method here
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (std::fabs(R(-mid * k)) <= 1.0 ? lo : hi) = mid;
    }
    return lo;
}

double rk4_R(double z) { return 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24; }

bool bounded(const sb_scene &scene, const char *method, double dt)
{
    const double steps = std::fmax(2000.0, std::ceil(scene.duration / dt));
    sbtest::Run run(scene, method, dt, steps * dt, 0);
    return run.r.status == SB_RUN_OK;
}

void check_limit(const sb_scene &scene, const char *method, double limit)
{
    EXPECT_TRUE(bounded(scene, method, 0.98 * limit)) << method << " at 0.98 x " << limit;
    EXPECT_FALSE(bounded(scene, method, 1.02 * limit)) << method << " at 1.02 x " << limit;
}

}  // namespace

TEST(Stability, DecayLimitsOnDragDecay)
{
    sbtest::Scene scene("drag_decay");
    const double k = scene.s.drag / scene.s.particles[0].mass;  // 1/s
    const auto euler_R = [](double z) { return 1 + z; };
    const auto second_R = [](double z) { return 1 + z + z * z / 2; };
    EXPECT_NEAR(decay_limit(euler_R, k), 2.0 / k, 1e-9);
    EXPECT_NEAR(decay_limit(rk4_R, k), 2.7853 / k, 1e-4);  // DESIGN.md's 2.7853
    check_limit(scene.s, "euler", decay_limit(euler_R, k));
    check_limit(scene.s, "symplectic_euler", decay_limit(euler_R, k));  // v follows 1 - hk
    check_limit(scene.s, "symplectic_euler_x_first", decay_limit(euler_R, k));  // so does its adjoint
    check_limit(scene.s, "midpoint", decay_limit(second_R, k));
    check_limit(scene.s, "trapezoid", decay_limit(second_R, k));
    check_limit(scene.s, "rk4", decay_limit(rk4_R, k));
    // Verlet evaluates drag at the predicted velocity v + h a: R = 1 + z + z^2/2.
    check_limit(scene.s, "verlet", decay_limit(second_R, k));
}

TEST(Stability, OscillatorLimits)
{
    // Undamped, w = 10, zero rest length so the force -k x is linear
    // everywhere (with a rest length, motion through the anchor is
    // nonlinear and an unstable method's growth saturates): symplectic
    // Euler and Verlet are stable for h < 2/w, RK4 for h <= 2 sqrt(2)/w.
    const std::string json = R"({"duration": 10, "gravity": [0, 0, 0],
        "particles": [{"x": [0, 0, 0], "fixed": true}, {"x": [0.1, 0, 0]}],
        "springs": [{"a": 0, "b": 1, "k": 100, "rest": 0}]})";
    sb_scene scene;
    char err[512];
    ASSERT_EQ(sb_scene_parse(json.data(), json.size(), "linear_oscillator", &scene, err, sizeof err), 0) << err;
    const double w = 10.0;
    check_limit(scene, "symplectic_euler", 2.0 / w);
    // The positions-first adjoint: one-step matrix [[1, h], [-h w^2, 1 - (h w)^2]],
    // trace 2 - (h w)^2, determinant 1: the same limit.
    check_limit(scene, "symplectic_euler_x_first", 2.0 / w);
    check_limit(scene, "verlet", 2.0 / w);
    check_limit(scene, "rk4", 2.0 * std::sqrt(2.0) / w);
    sb_scene_free(&scene);
}

// The harness's theory needs omega_max = sqrt(largest eigenvalue of M^-1 K).
// Closed forms: a mass on a pinned spring, sqrt(k/m); two free masses m1,
// m2 on one spring, sqrt(k (1/m1 + 1/m2)) (the reduced mass); a pinned chain
// of n equal masses, 2 sqrt(k/m) sin((2n - 1) pi / (2 (2n + 1))).
TEST(StabilityTheory, LargestModeMatchesClosedForms)
{
    auto omega = [](const std::string &json) {
        sbtest::Parsed p(json);
        EXPECT_EQ(p.error, "");
        sb_linear_rates r;
        char err[256];
        EXPECT_EQ(sb_linear_rates_of(&p.s, &r, err, sizeof err), 0) << err;
        return r.omega_max;
    };
    EXPECT_NEAR(omega(R"({"duration": 1, "gravity": [0, 0, 0], "particles": [
        {"x": [0, 0, 0], "mass": 1, "fixed": true}, {"x": [1.5, 0, 0], "mass": 4}],
        "springs": [{"a": 0, "b": 1, "k": 100, "rest": 1}]})"), 5.0, 1e-6);
    EXPECT_NEAR(omega(R"({"duration": 1, "gravity": [0, 0, 0], "particles": [
        {"x": [0, 0, 0], "mass": 1}, {"x": [1.2, 0, 0], "mass": 3}],
        "springs": [{"a": 0, "b": 1, "k": 300, "rest": 1}]})"), std::sqrt(300.0 * (1.0 + 1.0 / 3.0)), 1e-6);
    // pinned-free chain of 3 along x, each spring at its rest length: only
    // the axial modes are stiff, eigenvalues (k/m) 4 sin^2((2j - 1) pi / 14)
    const double expected = 2.0 * std::sqrt(50.0) * std::sin(5.0 * M_PI / 14.0);
    EXPECT_NEAR(omega(R"({"duration": 1, "gravity": [0, 0, 0], "particles": [
        {"x": [0, 0, 0], "mass": 1, "fixed": true}, {"x": [1, 0, 0], "mass": 1}, {"x": [2, 0, 0], "mass": 1},
        {"x": [3, 0, 0], "mass": 1}],
        "springs": [{"a": 0, "b": 1, "k": 50, "rest": 1}, {"a": 1, "b": 2, "k": 50, "rest": 1},
                    {"a": 2, "b": 3, "k": 50, "rest": 1}]})"), expected, 1e-4 * expected);
}

TEST(StabilityTheory, LimitsFollowTheStabilityTable)
{
    const sb_linear_rates oscillator = {10.0, 0.0}, decay = {0.0, 4.0};
    sb_stability_theory t = sb_stability_theory_for("core", "symplectic_euler", &oscillator);
    EXPECT_EQ(t.kind, SB_THEORY_LIMIT);
    EXPECT_DOUBLE_EQ(t.limit_dt, 0.2);
    t = sb_stability_theory_for("core", "rk4", &oscillator);
    EXPECT_DOUBLE_EQ(t.limit_dt, 2.0 * std::sqrt(2.0) / 10.0);
    EXPECT_EQ(sb_stability_theory_for("core", "euler", &oscillator).kind, SB_THEORY_NEVER);
    EXPECT_EQ(sb_stability_theory_for("core", "bdf2", &oscillator).kind, SB_THEORY_UNCONDITIONAL);
    t = sb_stability_theory_for("bullet", "forces", &oscillator);  // Bullet steps symplectic Euler
    EXPECT_DOUBLE_EQ(t.limit_dt, 0.2);
    EXPECT_EQ(sb_stability_theory_for("ode", "dball", &oscillator).kind, SB_THEORY_NONE);
    EXPECT_DOUBLE_EQ(sb_stability_theory_for("core", "euler", &decay).limit_dt, 0.5);
    EXPECT_DOUBLE_EQ(sb_stability_theory_for("core", "rk4", &decay).limit_dt, 2.7853 / 4.0);
    // Engine methods take the theory of the core stepper their tests show
    // they are: MuJoCo's RK4, Chipmunk's positions-first symplectic Euler,
    // Simbody's RungeKutta2 (the trapezoid: no limit without damping) ...
    EXPECT_DOUBLE_EQ(sb_stability_theory_for("mujoco", "rk4_forces", &oscillator).limit_dt, 2.0 * std::sqrt(2.0) / 10.0);
    EXPECT_DOUBLE_EQ(sb_stability_theory_for("chipmunk", "forces", &oscillator).limit_dt, 0.2);
    EXPECT_EQ(sb_stability_theory_for("simbody", "rk2", &oscillator).kind, SB_THEORY_NEVER);
    // ... MuJoCo's Euler takes drag (joint damping) implicitly, its forces method explicitly ...
    EXPECT_EQ(sb_stability_theory_for("mujoco", "euler", &decay).kind, SB_THEORY_UNCONDITIONAL);
    EXPECT_DOUBLE_EQ(sb_stability_theory_for("mujoco", "euler_forces", &decay).limit_dt, 0.5);
    // ... ODE's joints leave drag to symplectic Euler; an integrator no core
    // stepper matches has no theory.
    EXPECT_DOUBLE_EQ(sb_stability_theory_for("ode", "dball", &decay).limit_dt, 0.5);
    EXPECT_EQ(sb_stability_theory_for("simbody", "rk_merson", &oscillator).kind, SB_THEORY_NONE);
}
