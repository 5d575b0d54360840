// Checks the engine adapters' tests share (gtest assertions over support.h's
// runs).
#ifndef STEPBENCH_TEST_ENGINE_CHECKS_H
#define STEPBENCH_TEST_ENGINE_CHECKS_H

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <string>

#include "support.h"

namespace sbtest {

// What a float state may drift from a double one in `steps` steps: one
// rounding of 2^-24 a step, relative to the trajectory's size.
inline double float_rounding(double steps) { return steps * std::ldexp(1.0, -24); }

// `engine`'s `forces` method against the core's symplectic Euler on each
// scene at dt = 1e-3: the run succeeds and its trajectory is within
// tolerance(steps) of the core's, relative to the scene's size.
template <class Tolerance>
void expect_forces_is_symplectic_euler(const char *engine, std::initializer_list<const char *> scenes,
                                       Tolerance tolerance)
{
    for (const char *name : scenes) {
        Scene scene(name);
        const double dt = 1e-3, steps = scene.s.duration / dt;
        Run core(scene.s, "symplectic_euler", dt);
        Run run(scene.s, "forces", dt, 0, -1, engine);
        ASSERT_EQ(run.r.status, SB_RUN_OK) << engine << " on " << name << ": " << run.r.detail;
        EXPECT_LE(relative_difference(core.r, run.r, scene.s), tolerance(steps)) << engine << " on " << name;
    }
}

// `engine`'s native-spring `method` on the undamped oscillator (k = 100,
// m = 1, w = 10) for 10 s at h = 1e-3, with 1 and 4 substeps: backward
// Euler on the spring in each substep multiplies the energy by
// 1 / (1 + (h/s)^2 w^2) a substep, (1 + (h/s)^2 w^2)^(-s n) over n steps;
// the measured ratio within `relative` of it.
inline void expect_backward_euler_per_substep(const char *engine, const char *method, double relative)
{
    Scene scene("spring_oscillator");
    const double h = 1e-3, w = 10.0, n = 1e4;
    for (const char *substeps : {"1", "4"}) {
        const sb_option option = {"substeps", substeps};
        Run joint(scene.s, method, h, 0, 201, engine, {option});
        ASSERT_EQ(joint.r.status, SB_RUN_OK) << joint.r.detail;
        const double s = std::stod(substeps), expected = std::pow(1.0 + (h / s) * (h / s) * w * w, -s * n);
        EXPECT_NEAR(energy_ratio(joint, scene.s), expected, relative * expected)
            << engine << "/" << method << ", " << substeps << " substeps";
    }
}

// `engine`'s `forces` on the oscillator at h = 1e-3 for 10 s: with one
// substep, symplectic Euler, the energy stays within h w = 1 %; with four,
// the force of the step's start held through every substep gains (ratio
// above 1.2).
inline void expect_forces_held_over_substeps_gain_energy(const char *engine)
{
    Scene scene("spring_oscillator");
    const sb_option four = {"substeps", "4"};
    Run one(scene.s, "forces", 1e-3, 0, 201, engine);
    Run held(scene.s, "forces", 1e-3, 0, 201, engine, {four});
    ASSERT_EQ(held.r.status, SB_RUN_OK) << held.r.detail;
    EXPECT_NEAR(energy_ratio(one, scene.s), 1.0, 0.01) << engine;
    EXPECT_GT(energy_ratio(held, scene.s), 1.2) << engine;
}

}  // namespace sbtest

#endif
