// Rigid-body runs through an engine's plugin, as the adapters' tests use
// them: the bodies read back at every step, the invariants at the end,
// joint drift, and the intermediate-axis flip of the probe (issue 23).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support.h"

extern "C" {
#include "body_measures.h"
#include "stepbench/rigid_body.h"
}

namespace sbtest {

struct BodyRun {
    sb_status status = SB_ERR_INTERNAL;
    std::string error;                       // create's or step's one line
    std::vector<sb_body_state> start, end;   // every body, read back
    double energy_ratio = NAN;               // E(end) / E(start), the whole system (gravity's potential in)
    double momentum_ratio = NAN;             // |L|(end) / |L|(start), about the world origin
    double momentum_angle = NAN;             // rad between L(start) and L(end)
    double first_flip = -1;                  // body 0: first step ending with principal w_y <= 0 after > 0 (s)
    sb_joint_drift worst_drift{0, 0};        // the largest over the run
};

// Runs `scene` on engine/method at dt for `steps` steps (the scene's
// duration when steps < 0), reading the bodies back after every step.
inline BodyRun run_bodies(const sb_scene &scene, const char *engine_name, const char *method, double dt,
                          long steps = -1, std::vector<sb_option> options = {})
{
    BodyRun run;
    const sb_engine &e = engine(engine_name);
    if (!e.read_bodies) {
        run.error = std::string(engine_name) + " has no read_bodies";
        return run;
    }
    if (steps < 0)
        steps = std::lround(scene.duration / dt);
    char err[512] = "";
    sb_instance *inst = nullptr;
    run.status = e.create(&scene, method, options.data(), options.size(), &inst, err, sizeof err);
    if (run.status != SB_OK) {
        run.error = err;
        return run;
    }
    const size_t n = scene.body_count;
    run.start.resize(n);
    run.end.resize(n);
    e.read_bodies(inst, run.start.data());
    std::vector<sb_body_state> now(run.start);
    auto principal_wy = [&](const sb_body_state &st) { return sb_rigid_from_body_state(&scene.bodies[0], &st).state.omega[1]; };
    double before = principal_wy(now[0]);
    for (long k = 0; k < steps; ++k) {
        run.status = e.step(inst, dt, err, sizeof err);
        if (run.status != SB_OK) {
            run.error = err;
            break;
        }
        e.read_bodies(inst, now.data());
        const double wy = principal_wy(now[0]);
        if (run.first_flip < 0 && before > 0 && wy <= 0)
            run.first_flip = dt * double(k + 1);
        before = wy;
        const sb_joint_drift d = sb_bodies_joint_drift(&scene, now.data());
        run.worst_drift.anchor_gap = std::fmax(run.worst_drift.anchor_gap, d.anchor_gap);
        run.worst_drift.axis_angle = std::fmax(run.worst_drift.axis_angle, d.axis_angle);
    }
    e.destroy(inst);
    run.end = now;
    double L0[3], L1[3];
    sb_bodies_angular_momentum(&scene, run.start.data(), L0);
    sb_bodies_angular_momentum(&scene, run.end.data(), L1);
    run.energy_ratio = sb_bodies_energy(&scene, run.end.data()) / sb_bodies_energy(&scene, run.start.data());
    run.momentum_ratio = std::sqrt(L1[0] * L1[0] + L1[1] * L1[1] + L1[2] * L1[2]) /
                         std::sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]);
    run.momentum_angle = sb_vector_angle(L0, L1);
    return run;
}

// The probe of issue 23 on engine/method: tumbling_box (I = diag(1, 2, 3),
// w0 = (0.01, 2, 0) rad/s in the body, no gravity) for 10 s at 1e-3 s.
inline BodyRun probe_row(const char *engine_name, const char *method, std::vector<sb_option> options = {})
{
    Scene scene("tumbling_box");
    return run_bodies(scene.s, engine_name, method, 1e-3, 10000, std::move(options));
}

// The closed form's first flip of the probe (torque_free.h; LL section 37).
constexpr double kProbeFirstFlip = 5.789013;

}  // namespace sbtest
