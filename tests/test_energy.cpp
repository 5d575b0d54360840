// Energy on the undamped spring oscillator (w = 10 rad/s, period 0.628 s).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support.h"

extern "C" {
#include "stepbench/reference.h"
}

namespace {

std::vector<double> energies(const sb_scene &scene, const sb_run_result &r)
{
    std::vector<double> e;
    for (size_t s = 0; s < r.sample_count; ++s)
        e.push_back(sb_scene_energy(&scene, r.x + s * r.dof, r.v + s * r.dof));
    return e;
}

const double kOmega = 10.0;                            // sqrt(k/m) of the scene
const double kTenThousandPeriods = 1e4 * 2.0 * M_PI / kOmega;  // 6283.185... s

}  // namespace

TEST(Energy, SymplecticMethodsStayBoundedOverTenThousandPeriods)
{
    sbtest::Scene scene("spring_oscillator");
    const double dt = 1e-3;
    const double duration = std::round(kTenThousandPeriods / dt) * dt;
    for (const char *method : {"symplectic_euler", "symplectic_euler_x_first", "verlet"}) {
        // 19997 samples: a prime count, so the sample spacing is not a
        // multiple of the half period and the samples see every phase.
        sbtest::Run run(scene.s, method, dt, duration, 19997);
        ASSERT_EQ(run.r.status, SB_RUN_OK) << method << ": " << run.r.detail;
        const std::vector<double> e = energies(scene.s, run.r);
        const size_t tenth = e.size() / 10;
        double first = 0, last = 0, worst = 0;
        for (size_t s = 0; s < e.size(); ++s) {
            const double drift = std::fabs(e[s] - e[0]) / e[0];
            worst = std::fmax(worst, drift);
            if (s < tenth)
                first = std::fmax(first, drift);
            if (s >= e.size() - tenth)
                last = std::fmax(last, drift);
        }
        // Symplectic maps conserve a modified energy that differs from E
        // by O(h w) (symplectic Euler) or O((h w)^2) (Verlet), with
        // h w = 0.01 here: the swing stays within a few times that ...
        EXPECT_LT(worst, std::string(method) == "verlet" ? 1e-4 : 2e-2) << method;
        // ... and does not grow: the last tenth swings no more than the first.
        EXPECT_LE(last, first * 1.05 + 1e-12) << method;
    }
}

TEST(Energy, ForwardEulerGrowsItByExactlyOnePlusHOmegaSquaredPerStep)
{
    // Forward Euler on x'' = -w^2 y multiplies v^2/2 + w^2 y^2/2 by exactly
    // 1 + (h w)^2 per step: its matrix is I + hA with A skew in that norm.
    sbtest::Scene scene("spring_oscillator");
    const double dt = 1e-3;
    sbtest::Run run(scene.s, "euler", dt, 1.0, 11);
    ASSERT_EQ(run.r.status, SB_RUN_OK);
    const std::vector<double> e = energies(scene.s, run.r);
    for (size_t s = 1; s < e.size(); ++s) {
        const double steps = std::round(run.r.t[s] / dt);
        const double expected = std::pow(1.0 + (dt * kOmega) * (dt * kOmega), steps);
        // 1e-9: round-off over <= 1000 steps in the energy's subtraction.
        EXPECT_NEAR(e[s] / e[0], expected, 1e-9) << "t " << run.r.t[s];
    }
    // Over 10^4 periods that is a factor e^628: the run cannot stay bounded.
    sbtest::Run longrun(scene.s, "euler", dt, std::round(kTenThousandPeriods / dt) * dt, 0);
    EXPECT_NE(longrun.r.status, SB_RUN_OK);
}
