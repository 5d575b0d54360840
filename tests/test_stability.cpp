// Stability limits of the explicit steppers against theory (DESIGN.md §2),
// with the criterion of DESIGN.md §6: bounded means finite and a position
// error below 10 x the scene size, over the duration or 2000 steps,
// whichever is longer. Each stepper must stay bounded at 0.98 x its limit
// and break the criterion at 1.02 x.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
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

// A scene without a closed form is bounded by 10 x its free-flight size
// from the start (simulate.h): the extent of x0 + v0 t + g t^2 / 2 over the
// duration. Thrown at (10, 10) m/s under g = 9.81 for 2 s, a particle
// covers x in [0, 20] and y in [0, 100/(2 g)] (from its start to the apex
// at t = 10/g; it lands at y = 0.38), so the size is the diagonal of that
// box; a pinned particle adds only its spot.
TEST(Stability, FreeFlightSizeIsTheExtentOfTheThrow)
{
    const std::string json = R"({"duration": 2, "dim": 2, "gravity": [0, -9.81],
        "particles": [{"x": [0, 0], "v": [10, 10]}, {"x": [0, 0], "fixed": true}]})";
    sbtest::Parsed p(json);
    ASSERT_EQ(p.error, "");
    const double g = 9.81, apex = 100.0 / (2.0 * g);
    EXPECT_NEAR(sb_free_flight_size(&p.s, 2.0), std::hypot(20.0, apex), 1e-12);
    // over the first second it has not reached the apex (t = 1.019 s)
    EXPECT_NEAR(sb_free_flight_size(&p.s, 1.0), std::hypot(10.0, 10.0 - 0.5 * g), 1e-12);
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
        const double w = r.omega_max;
        sb_linear_rates_free(&r);
        return w;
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

namespace {

// One mode x'' = -w^2 x - c x' (w = 0: a decay at rate c), freed at the end.
struct Mode {
    sb_linear_rates r{};
    Mode(double w, double c) { EXPECT_EQ(sb_linear_rates_modal(w, c, &r), 0); }
    Mode(const Mode &) = delete;
    Mode &operator=(const Mode &) = delete;
    ~Mode() { sb_linear_rates_free(&r); }
    sb_stability_theory of(const char *method, const char *engine = "core") const
    {
        return sb_stability_theory_for(engine, method, &r);
    }
};

// The largest h with |R(h lambda)| <= 1, by bisection on the stability
// polynomial in complex arithmetic, from below a bracket [lo, hi].
double polynomial_limit(const std::function<std::complex<double>(std::complex<double>)> &R,
                        std::complex<double> lambda, double lo, double hi)
{
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (std::abs(R(mid * lambda)) <= 1.0 ? lo : hi) = mid;
    }
    return lo;
}

// The spectral radius of a 2 x 2 matrix.
double radius2(double a, double b, double c, double d)
{
    const std::complex<double> tr = a + d, det = a * d - b * c, disc = std::sqrt(tr * tr - 4.0 * det);
    return std::fmax(std::abs(0.5 * (tr + disc)), std::abs(0.5 * (tr - disc)));
}

// The largest h for which a 2 x 2 one-step matrix G(h) has radius <= 1.
double matrix_limit(const std::function<double(double)> &radius, double lo, double hi)
{
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (radius(mid) <= 1.0 + 1e-12 ? lo : hi) = mid;
    }
    return lo;
}

}  // namespace

TEST(StabilityTheory, UndampedAndDecayLimitsFollowTheStabilityTable)
{
    // DESIGN.md §2's table: w = 10 rad/s without damping, and a decay at 4 1/s.
    // The theory finds each by bisection to 1e-9 relative; the partitioned
    // methods (symplectic Euler, Verlet) count a radius up to 1 + 1e-6 as 1
    // (a free coordinate's defective eigenvalue 1 comes out of the solver as
    // 1 +- sqrt(eps)), which moves a real-axis crossing by up to 1e-6 relative.
    const Mode oscillator(10.0, 0.0), decay(0.0, 4.0);
    EXPECT_NEAR(oscillator.of("symplectic_euler").limit_dt, 0.2, 2e-9);
    EXPECT_NEAR(oscillator.of("symplectic_euler_x_first").limit_dt, 0.2, 2e-9);
    EXPECT_NEAR(oscillator.of("verlet").limit_dt, 0.2, 2e-9);
    EXPECT_NEAR(oscillator.of("rk4").limit_dt, 2.0 * std::sqrt(2.0) / 10.0, 3e-9);
    for (const char *weak : {"euler", "midpoint", "trapezoid"})
        EXPECT_EQ(oscillator.of(weak).kind, SB_THEORY_NEVER) << weak;
    EXPECT_EQ(oscillator.of("bdf2").kind, SB_THEORY_UNCONDITIONAL);
    EXPECT_NEAR(decay.of("euler").limit_dt, 0.5, 5e-10);
    EXPECT_NEAR(decay.of("symplectic_euler").limit_dt, 0.5, 5e-7);
    EXPECT_NEAR(decay.of("rk4").limit_dt, 2.7853 / 4.0, 1e-4);  // DESIGN.md's 2.7853 has 5 digits
    // Engine methods take the theory of the core stepper their tests show
    // they are: Bullet's forces and Chipmunk (symplectic Euler, either
    // order), MuJoCo's RK4, Simbody's RungeKutta2 (the trapezoid) ...
    EXPECT_NEAR(oscillator.of("forces", "bullet").limit_dt, 0.2, 2e-9);
    EXPECT_NEAR(oscillator.of("forces", "chipmunk").limit_dt, 0.2, 2e-9);
    EXPECT_NEAR(oscillator.of("rk4_forces", "mujoco").limit_dt, 2.0 * std::sqrt(2.0) / 10.0, 3e-9);
    EXPECT_EQ(oscillator.of("rk2", "simbody").kind, SB_THEORY_NEVER);
    // ... MuJoCo's Euler takes drag (joint damping) implicitly, its forces method explicitly ...
    EXPECT_EQ(decay.of("euler", "mujoco").kind, SB_THEORY_UNCONDITIONAL);
    EXPECT_NEAR(decay.of("euler_forces", "mujoco").limit_dt, 0.5, 5e-7);
    // ... ODE's joints leave drag to symplectic Euler; an integrator no core
    // stepper matches has no theory.
    EXPECT_NEAR(decay.of("dball", "ode").limit_dt, 0.5, 5e-7);
    EXPECT_EQ(oscillator.of("dball", "ode").kind, SB_THEORY_NONE);
    EXPECT_EQ(oscillator.of("rk_merson", "simbody").kind, SB_THEORY_NONE);
}

TEST(StabilityTheory, DampedOscillatorLimitsAreTheRootsOfTheirPolynomials)
{
    // x'' = -w^2 x - c x' with w = 10 rad/s, c = 2 1/s (damped_oscillator:
    // zeta = 0.1), lambda = -1 +- i sqrt(99). Each limit derived here:
    const double w = 10.0, c = 2.0;
    const std::complex<double> lambda(-1.0, std::sqrt(99.0));
    const Mode mode(w, c);
    // forward Euler: |1 + h lambda|^2 = 1 - h c + h^2 w^2 <= 1, so h <= c / w^2
    EXPECT_NEAR(mode.of("euler").limit_dt, c / (w * w), 1e-10);
    // midpoint and trapezoid: R = 1 + z + z^2/2, now stable up to a limit
    const auto R2 = [](std::complex<double> z) { return 1.0 + z + z * z / 2.0; };
    const auto R4 = [](std::complex<double> z) { return 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0; };
    const double h2 = polynomial_limit(R2, lambda, 1e-6, 0.3), h4 = polynomial_limit(R4, lambda, 1e-6, 0.3);
    EXPECT_NEAR(mode.of("midpoint").limit_dt, h2, 1e-8 * h2);
    EXPECT_NEAR(mode.of("trapezoid").limit_dt, h2, 1e-8 * h2);
    EXPECT_NEAR(mode.of("rk4").limit_dt, h4, 1e-8 * h4);
    // symplectic Euler, either order: trace 2 - h^2 w^2 - h c, determinant
    // 1 - h c; the -1 crossing 1 + tr + det = 0 gives w^2 h^2 + 2 c h = 4:
    const double hs = (-c + std::sqrt(c * c + 4.0 * w * w)) / (w * w);
    EXPECT_NEAR(mode.of("symplectic_euler").limit_dt, hs, 1e-6 * hs);  // 1e-6: the partitioned methods' radius tolerance
    EXPECT_NEAR(mode.of("symplectic_euler_x_first").limit_dt, hs, 1e-6 * hs);
    // the core's Verlet (damping at the predicted velocity v + h a0), its
    // 2 x 2 matrix written out here from the step's formulas:
    const auto verlet = [&](double h) {
        // columns: the step from (x, v) = (1, 0) and (0, 1)
        double g[2][2];
        for (int col = 0; col < 2; ++col) {
            const double x = col == 0, v = col == 1, a0 = -w * w * x - c * v;
            const double x1 = x + h * v + 0.5 * h * h * a0, vp = v + h * a0, a1 = -w * w * x1 - c * vp;
            g[0][col] = x1;
            g[1][col] = v + 0.5 * h * (a0 + a1);
        }
        return radius2(g[0][0], g[0][1], g[1][0], g[1][1]);
    };
    const double hv = matrix_limit(verlet, 1e-6, 0.3);
    EXPECT_NEAR(mode.of("verlet").limit_dt, hv, 1e-6 * hv);
    // the numbers: euler 0.02, midpoint 0.105, rk4 0.295, symplectic 0.181 (0.905 of the undamped 2/w), verlet 0.184
    EXPECT_NEAR(hs, 0.18100, 1e-5);
    std::printf("damped w = 10, c = 2: euler %.5f midpoint %.5f rk4 %.5f symplectic %.5f verlet %.5f\n",
                c / (w * w), h2, h4, hs, hv);
}

TEST(StabilityTheory, AScenesLinearisationKeepsTheModesItsMotionReaches)
{
    // damped_oscillator moves along its spring only (y = z = 0 for every
    // particle, at rest, no gravity: the reflections keep the motion on the
    // line), so its transverse modes — undamped, since the spring damps
    // along its line — are never excited: the theory is the longitudinal
    // mode's, one coordinate, w = 10, damping 2 1/s, and forward Euler has
    // the limit 0.02 s, not "never".
    sbtest::Scene scene("damped_oscillator");
    sb_linear_rates r;
    char err[256];
    ASSERT_EQ(sb_linear_rates_of(&scene.s, &r, err, sizeof err), 0) << err;
    EXPECT_EQ(r.n, 1u);
    EXPECT_NEAR(r.omega_max, 10.0, 1e-6);
    EXPECT_NEAR(r.modal_damping, 2.0, 1e-9);
    EXPECT_NEAR(sb_stability_theory_for("core", "euler", &r).limit_dt, 0.02, 1e-10);
    sb_linear_rates_free(&r);
    // the chain swings under gravity in its x-y plane: 7 free particles, 14 coordinates
    sbtest::Scene chain("chain");
    ASSERT_EQ(sb_linear_rates_of(&chain.s, &r, err, sizeof err), 0) << err;
    EXPECT_EQ(r.n, 14u);
    // symplectic Euler's limit over the whole damped linearisation is
    // below the undamped 2/omega_max (damping shrinks its real-axis reach)
    const sb_stability_theory t = sb_stability_theory_for("core", "symplectic_euler", &r);
    EXPECT_EQ(t.kind, SB_THEORY_LIMIT);
    EXPECT_LT(t.limit_dt, 2.0 / r.omega_max);
    EXPECT_GT(t.limit_dt, 0.9 * 2.0 / r.omega_max);
    sb_linear_rates_free(&r);
    // stiff_chain has no damping: 2/omega_max, although its links at rest
    // length have free (zero-stiffness, defective) transverse modes that a
    // solver returns as 1 +- sqrt(eps) eigenvalues of the one-step map
    sbtest::Scene stiff("stiff_chain");
    ASSERT_EQ(sb_linear_rates_of(&stiff.s, &r, err, sizeof err), 0) << err;
    EXPECT_NEAR(sb_stability_theory_for("core", "symplectic_euler", &r).limit_dt, 2.0 / r.omega_max,
                1e-6 * 2.0 / r.omega_max);
    sb_linear_rates_free(&r);
}
