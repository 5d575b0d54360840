// Simbody through its adapter: its fixed-step integrators named by the
// core's steppers, every method's order, error control through the
// accuracy option, reasoned skips — and Simbody as the independent check of
// the converged rk4 references (reference_check.h).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support.h"

extern "C" {
#include "convergence.h"
#include "reference_check.h"
}

TEST(Simbody, ReportsItsVersionAndDoublePrecision)
{
    const sb_engine &e = sbtest::engine("simbody");
    EXPECT_STREQ(e.version, "3.7");  // SimTK_version_simbody of Debian 12's libsimbody
    EXPECT_EQ(e.precision, SB_PRECISION_DOUBLE);
}

TEST(Simbody, FixedStepIntegratorsAreTheCoresSteppers)
{
    // ExplicitEuler is forward Euler, SemiExplicitEuler updates u before q
    // (symplectic Euler), and RungeKutta2 is Heun's trapezoid (on the
    // nonlinear chain it is the trapezoid, not the midpoint, that it
    // matches; on linear scenes the two are one method). 1e-12 relative:
    // the same steps in Simbody's own arithmetic (measured 5e-14 to 9e-13).
    // Forward Euler only where it stays bounded: on the undamped chain it
    // grows by 1e12 and so does any difference.
    struct Expect { const char *scene, *method, *core; };
    for (const Expect &x : {Expect{"projectile", "explicit_euler", "euler"},
                            Expect{"damped_oscillator", "explicit_euler", "euler"},
                            Expect{"damped_oscillator", "semi_explicit_euler", "symplectic_euler"},
                            Expect{"chain", "semi_explicit_euler", "symplectic_euler"},
                            Expect{"damped_oscillator", "rk2", "trapezoid"}, Expect{"chain", "rk2", "trapezoid"}}) {
        sbtest::Scene scene(x.scene);
        sbtest::Run core(scene.s, x.core, 1e-3);
        sbtest::Run run(scene.s, x.method, 1e-3, 0, -1, "simbody");
        ASSERT_EQ(run.r.status, SB_RUN_OK) << x.scene << " " << x.method << ": " << run.r.detail;
        EXPECT_LE(sbtest::relative_difference(core.r, run.r, scene.s), 1e-12) << x.scene << " " << x.method;
    }
    // Every call is one step of h, however long: at h = 5 s on drag_decay
    // (c/m = 1/s) symplectic Euler multiplies v by 1 - 5 = -4 a step and
    // the run leaves its bound (SemiExplicitEuler keeps the step it was
    // built with, so the adapter builds it for h).
    sbtest::Scene decay("drag_decay");
    sbtest::Run big(decay.s, "semi_explicit_euler", 5.0, 0, -1, "simbody");
    EXPECT_EQ(big.r.status, SB_RUN_UNSTABLE) << big.r.detail;
    EXPECT_EQ(big.counter("integrator_steps"), (double)big.r.steps_taken);  // one integrator step a call
    // ... and on the chain RungeKutta2 is not the midpoint (measured 3.9e-5 apart).
    sbtest::Scene chain("chain");
    sbtest::Run midpoint(chain.s, "midpoint", 1e-3);
    sbtest::Run rk2(chain.s, "rk2", 1e-3, 0, -1, "simbody");
    EXPECT_GT(sbtest::relative_difference(midpoint.r, rk2.r, chain.s), 1e-6);
}

TEST(Simbody, EveryFixedStepMethodReachesItsOrder)
{
    sbtest::Scene scene("damped_oscillator");
    const sb_engine &e = sbtest::engine("simbody");
    for (uint32_t k = 0; k < e.method_count; ++k) {
        const sb_method &m = e.methods[k];
        if (m.order == 0)
            continue;  // cpodes: error-controlled only
        sb_sweep sweep;
        char err[512];
        // dt = 10 s / (100 2^k), k < 10: 0.1 s down to 2e-4 s (Simbody
        // takes tens of microseconds a step; the finer levels of the other
        // engines' sweeps would take minutes)
        ASSERT_EQ(sb_convergence_sweep(&e, m.name, &scene.s, 100, 10, &sweep, err, sizeof err), 0) << err;
        ASSERT_TRUE(sweep.fit.ok) << m.name;
        EXPECT_NEAR(sweep.fit.order, m.order, 0.15) << m.name;  // +-0.15 as for the core's steppers
    }
}

TEST(Simbody, AccuracyOptionLetsTheIntegratorChooseItsSteps)
{
    // Error-controlled RungeKuttaMerson, called every 0.1 s: it takes many
    // more steps than calls, and its error follows the accuracy asked for.
    sbtest::Scene scene("damped_oscillator");
    double previous = INFINITY;
    for (const char *accuracy : {"1e-4", "1e-8"}) {
        sbtest::Run run(scene.s, "rk_merson", 0.1, 0, -1, "simbody", {{"accuracy", accuracy}});
        ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
        EXPECT_GT(run.counter("integrator_steps"), 100.0) << accuracy;  // 100 calls
        EXPECT_LT(run.r.max_pos, previous) << accuracy;
        previous = run.r.max_pos;
    }
    // 1e-8 relative accuracy on a 0.1 m amplitude: well under a micrometre
    EXPECT_LT(previous, 1e-6);
    sbtest::Run cpodes(scene.s, "cpodes", 0.1, 0, -1, "simbody", {{"accuracy", "1e-8"}});
    EXPECT_EQ(cpodes.r.status, SB_RUN_OK) << cpodes.r.detail;
    EXPECT_LT(cpodes.r.max_pos, 1e-5);  // CPodes' error is the local one: looser than the tolerance
    // CPodes has no fixed step: without the option it runs to 1e-8, the same run
    sbtest::Run plain(scene.s, "cpodes", 0.1, 0, -1, "simbody");
    EXPECT_EQ(plain.r.max_pos, cpodes.r.max_pos);
    EXPECT_EQ(plain.counter("integrator_steps"), cpodes.counter("integrator_steps"));
}

TEST(Simbody, SkipsContactsWithTheReason)
{
    sbtest::Scene ball("bouncing_ball");
    sbtest::Run run(ball.s, "rk_merson", 1e-3, 0.01, 2, "simbody");
    EXPECT_EQ(run.r.status, SB_RUN_SKIPPED);
    EXPECT_NE(std::string(run.r.detail).find("cannot express: plane_collider, restitution"), std::string::npos)
        << run.r.detail;
}

TEST(Simbody, AgreesWithTheConvergedReferences)
{
    // The converged references are the core's own rk4; Simbody's
    // error-controlled RungeKuttaMerson, with its own force elements, lies
    // within 1e-8 of the scene size of them (measured 1.2e-12 on chain and
    // 4.9e-11 on stiff_chain): the references are not the core agreeing
    // with itself.
    for (const char *name : {"chain", "stiff_chain"}) {
        sbtest::Scene scene(name);
        sb_converged_reference ref;
        char err[512];
        ASSERT_EQ(sb_converged_reference_get(&sbtest::engine("core"), &scene.s, nullptr, &ref, err, sizeof err), 0)
            << err;
        sb_reference_check check;
        sb_reference_check_get(&ref, &sbtest::engine("core"), &sbtest::engine("simbody"), &scene.s, nullptr, &check);
        ASSERT_TRUE(check.ok) << name << ": " << check.text;
        EXPECT_LT(check.relative, 1e-8) << name << ": " << check.text;
        // ... while a wrong scene is far off: the check can fail (shown on
        // the chain; on stiff_chain Simbody's run alone takes seconds).
        if (std::string(name) != "chain") {
            sb_converged_reference_free(&ref);
            continue;
        }
        sbtest::Scene stiffer(name);
        for (size_t k = 0; k < stiffer.s.spring_count; ++k)
            stiffer.s.springs[k].k *= 1.001;
        sb_reference_check wrong;
        sb_reference_check_get(&ref, &sbtest::engine("core"), &sbtest::engine("simbody"), &stiffer.s, nullptr, &wrong);
        ASSERT_TRUE(wrong.ok) << wrong.text;
        EXPECT_GT(wrong.relative, 1e-6) << name;
        sb_converged_reference_free(&ref);
    }
}
