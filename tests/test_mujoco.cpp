// MuJoCo through its adapter: its integrators named by the core's steppers
// to round-off, every method's order (the forces methods through
// mjcb_passive at every RK4 stage), what its joint damping really is,
// reasoned skips, and a diverging run reported as diverged although MuJoCo
// resets it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support.h"

extern "C" {
#include "convergence.h"
}

namespace {

const char *const kMethods[] = {"euler", "rk4", "implicit", "euler_forces", "rk4_forces", "implicit_forces"};

}  // namespace

TEST(Mujoco, ReportsItsVersionAndDoublePrecision)
{
    const sb_engine &e = sbtest::engine("mujoco");
    EXPECT_STREQ(e.version, "2.2.2");  // mj_versionString() of Debian 12's libmujoco
    EXPECT_EQ(e.precision, SB_PRECISION_DOUBLE);
}

TEST(Mujoco, IntegratorsAreTheCoresSteppers)
{
    // mjINT_EULER is symplectic Euler (qvel first, then qpos with the new
    // qvel) and mjINT_RK4 the classical RK4; without damping mjINT_IMPLICIT
    // is the same step as Euler. Tendons and the adapter's forces alike.
    // 1e-12 relative: the same double arithmetic in another order
    // (measured 1e-15 to 2e-15).
    struct Expect { const char *method, *core; };
    for (const char *name : {"projectile", "spring_oscillator", "chain"}) {
        sbtest::Scene scene(name);
        const bool damped = std::string(name) == "chain";
        for (const Expect &x : {Expect{"euler", "symplectic_euler"}, Expect{"rk4", "rk4"},
                                Expect{"euler_forces", "symplectic_euler"}, Expect{"rk4_forces", "rk4"},
                                Expect{"implicit", "symplectic_euler"}, Expect{"implicit_forces", "symplectic_euler"}}) {
            if (damped && std::string(x.method) == "implicit")
                continue;  // its tendon damping is implicit: below
            sbtest::Run core(scene.s, x.core, 1e-3);
            sbtest::Run run(scene.s, x.method, 1e-3, 0, -1, "mujoco");
            ASSERT_EQ(run.r.status, SB_RUN_OK) << name << " " << x.method << ": " << run.r.detail;
            EXPECT_LE(sbtest::relative_difference(core.r, run.r, scene.s), 1e-12) << name << " " << x.method;
        }
    }
}

TEST(Mujoco, JointDampingIsImplicitInEulerAndImplicit)
{
    // Drag is each slide joint's damping in the tendon methods. MuJoCo 2.2
    // takes dof damping implicitly in both mjINT_EULER and mjINT_IMPLICIT:
    // v1 = v0 / (1 + h c/m), x1 = x0 + h v1, the core's backward Euler
    // exactly (1e-12; measured 2e-16), unlike the forces methods' explicit drag.
    sbtest::Scene scene("drag_decay");
    sbtest::Run backward(scene.s, "implicit_euler", 1e-3);
    sbtest::Run symplectic(scene.s, "symplectic_euler", 1e-3);
    for (const char *method : {"euler", "implicit"}) {
        sbtest::Run run(scene.s, method, 1e-3, 0, -1, "mujoco");
        EXPECT_LE(sbtest::relative_difference(backward.r, run.r, scene.s), 1e-12) << method;
    }
    sbtest::Run forces(scene.s, "euler_forces", 1e-3, 0, -1, "mujoco");
    EXPECT_LE(sbtest::relative_difference(symplectic.r, forces.r, scene.s), 1e-12);
}

TEST(Mujoco, EveryMethodReachesItsOrder)
{
    // The lesson of the probe: forces applied once per step hold RK4 to
    // first order; through mjcb_passive, at every stage, rk4_forces is
    // fourth order like MuJoCo's own tendons.
    sbtest::Scene scene("damped_oscillator");
    for (const char *method : kMethods) {
        sb_sweep sweep;
        char err[512];
        // dt = 10 s / (100 2^k), k < 13, as for the other engines
        ASSERT_EQ(sb_convergence_sweep(&sbtest::engine("mujoco"), method, &scene.s, 100, 13, &sweep, err, sizeof err), 0)
            << err;
        ASSERT_TRUE(sweep.fit.ok) << method;
        const sb_method *m = sb_engine_find_method(&sbtest::engine("mujoco"), method);
        EXPECT_NEAR(sweep.fit.order, m->order, 0.15) << method;  // +-0.15 as for the core's steppers
    }
}

TEST(Mujoco, SkipsContactsWithTheReasonAndTakesNoOptions)
{
    sbtest::Scene ball("bouncing_ball");
    sbtest::Run run(ball.s, "euler", 1e-3, 0.01, 2, "mujoco");
    EXPECT_EQ(run.r.status, SB_RUN_SKIPPED);
    EXPECT_NE(std::string(run.r.detail).find("cannot express: plane_collider, restitution"), std::string::npos)
        << run.r.detail;
    sbtest::Scene osc("spring_oscillator");
    const sb_option option = {"iterations", "4"};
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = 1e-3;
    cfg.options = &option;
    cfg.option_count = 1;
    sb_run_result r;
    char err[256];
    ASSERT_EQ(sb_simulate(&sbtest::engine("mujoco"), "euler", &osc.s, &cfg, &r, err, sizeof err), 0) << err;
    EXPECT_EQ(r.status, SB_RUN_FAILED);
    EXPECT_STREQ(r.detail, "create failed: method euler has no option \"iterations\" (it takes none)");
    sb_run_result_free(&r);
}

TEST(Mujoco, ADivergingRunIsReportedAsDivergedNotReset)
{
    // MuJoCo answers a bad qacc by resetting the state to the model's
    // initial one; the adapter sees the warning and reports NaN from there.
    // dt = 0.5 s on w = 10 rad/s is far past the limit 2/w.
    sbtest::Scene scene("spring_oscillator");
    for (const char *method : {"euler", "rk4_forces"}) {
        sbtest::Run run(scene.s, method, 0.5, 2000.0, 0, "mujoco");
        EXPECT_EQ(run.r.status, SB_RUN_DIVERGED) << method << ": " << run.r.detail;
    }
}
