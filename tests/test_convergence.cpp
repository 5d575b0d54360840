// Measured convergence orders of the explicit steppers, through the plugin
// ABI, against the closed forms: the least-squares slope of log max error
// against log dt over the asymptotic range (at least 4 dt values).
#include <gtest/gtest.h>

#include <cmath>

#include "support.h"

extern "C" {
#include "convergence.h"
}

namespace {

const char *const explicit_steppers[] = {"euler",            "midpoint", "trapezoid", "rk4", "symplectic_euler",
                                         "symplectic_euler_x_first", "verlet"};

int expected_order(const char *method)
{
    const sb_method *m = sb_engine_find_method(&sbtest::engine("core"), method);
    return m ? m->order : -1;
}

sb_sweep sweep(const sb_scene &scene, const char *method)
{
    sb_sweep s;
    char err[1024];
    // dt = duration / (100 2^k), k < 15: from 0.1 s down to 6e-6 s on the
    // 10 s oscillator, wide enough for Euler's late asymptotic range.
    if (sb_convergence_sweep(&sbtest::engine("core"), method, &scene, 100, 15, &s, err, sizeof err) != 0)
        throw std::runtime_error(err);
    return s;
}

}  // namespace

TEST(Convergence, OrdersOnTheSpringOscillator)
{
    sbtest::Scene scene("spring_oscillator");
    for (const char *method : explicit_steppers) {
        const sb_sweep s = sweep(scene.s, method);
        ASSERT_TRUE(s.fit.ok) << method << ": no asymptotic range";
        EXPECT_GE(s.fit.count, 4u) << method;
        // +-0.15 around the theoretical order (DESIGN.md §2): the local
        // slopes in the window already agree to +-0.1, and the fit's
        // remaining bias is the next term of the error expansion.
        EXPECT_NEAR(s.fit.order, expected_order(method), 0.15) << method;
    }
}

TEST(Convergence, OrdersOnTheProjectile)
{
    // Constant gravity: the trajectory is a parabola. First-order methods
    // err by exactly g h t / 2 (order 1); every second-order method here
    // integrates a quadratic exactly, so "order" has no meaning and the
    // right property is an error at round-off level at every dt.
    sbtest::Scene scene("projectile");
    for (const char *method : explicit_steppers) {
        const sb_sweep s = sweep(scene.s, method);
        if (expected_order(method) == 1) {
            ASSERT_TRUE(s.fit.ok) << method;
            EXPECT_GE(s.fit.count, 4u) << method;
            EXPECT_NEAR(s.fit.order, 1.0, 0.15) << method;  // as above
        } else {
            EXPECT_TRUE(s.fit.exact) << method;
            for (size_t k = 0; k < s.count; ++k)
                // The round-off floor of the sweep: 100 eps per step of
                // the scene size (see convergence.c).
                EXPECT_LE(s.max_pos[k], s.floor[k]) << method << " dt " << s.dt[k];
        }
    }
}

TEST(Convergence, FirstOrderErrorOnFreeFallIsTheClosedForm)
{
    // Symplectic Euler from rest: y_n = y0 - g h^2 n (n+1) / 2, so its error
    // against y0 - g t^2/2 is exactly g h t / 2. ODE and Bullet give
    // y = 1.688328 at t = 0.25 s, dt = 1/240 (DESIGN.md §8).
    sbtest::Scene scene("free_fall");
    sbtest::Run run(scene.s, "symplectic_euler", 1.0 / 240.0, 0.25, 2);
    ASSERT_EQ(run.r.status, SB_RUN_OK);
    const double y = run.r.x[1 * run.r.dof + 1];
    EXPECT_NEAR(y, 1.688328, 5e-7);  // the figure is given to 7 digits
    EXPECT_NEAR(run.r.max_pos, 9.81 * (1.0 / 240.0) * 0.25 / 2.0, 1e-12);
}

TEST(SelfConvergence, TheDistanceToTheRunAtHalfTheStepIsHalfTheErrorOfAFirstOrderMethod)
{
    // With e(dt) = C dt the run at dt is C dt from the limit and C dt / 2
    // from the run at dt/2: self-consistency finds the closed-form order and
    // half its error, without the closed form. The core's sliding ball:
    // order 0.998, each distance 0.50 of the closed-form error at its dt.
    sbtest::Scene s("sliding_to_rolling");
    sb_sweep self, closed;
    char err[1024];
    ASSERT_EQ(sb_self_convergence_sweep(&sbtest::engine("core"), "sequential_impulses", &s.s, 100, 6, 0.0, &self, err,
                                        sizeof err),
              0)
        << err;
    ASSERT_EQ(sb_convergence_sweep(&sbtest::engine("core"), "sequential_impulses", &s.s, 100, 6, &closed, err,
                                   sizeof err),
              0)
        << err;
    ASSERT_EQ(self.count, 6u);
    ASSERT_TRUE(self.fit.ok);
    EXPECT_NEAR(self.fit.order, 1.0, 0.03);
    for (size_t k = 0; k < self.count; ++k) {
        EXPECT_EQ(self.dt[k], closed.dt[k]);
        EXPECT_NEAR(self.max_pos[k] / closed.max_pos[k], 0.5, 0.05) << k;
    }
    // a method that refuses the scene is a skip, with its reason
    EXPECT_EQ(sb_self_convergence_sweep(&sbtest::engine("core"), "rk4", &s.s, 100, 6, 0.0, &self, err, sizeof err), 1);
    EXPECT_STREQ(err, "the core's rigid bodies are free bodies under gravity: no colliders beside them yet");
}
