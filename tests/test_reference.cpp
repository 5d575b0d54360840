// The closed-form references are checked against the equations of motion
// themselves (not against a stepper): x' = v and v' = F(x, v)/m by central
// differences in time, and the initial conditions.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support.h"

extern "C" {
#include "stepbench/reference.h"
#include "stepbench/system.h"
}

namespace {

// Residual of the ODE along the reference at time t, relative to the
// scale of the velocity and acceleration.
void expect_satisfies_ode(const sb_scene &s, const sb_reference &ref, double t)
{
    char err[256];
    sb_system *sys = sb_system_create(&s, err, sizeof err);
    ASSERT_NE(sys, nullptr) << err;
    const size_t dof = sb_system_dof(sys);
    std::vector<double> x(dof), v(dof), xp(dof), vp(dof), xm(dof), vm(dof), a(dof);
    // dt 1e-5: truncation ~ dt^2 |x'''| ~ 1e-8 of the scale for w = 10,
    // round-off ~ 1e-16 / 1e-5 = 1e-11.
    const double dt = 1e-5;
    sb_reference_eval(&ref, t, x.data(), v.data());
    sb_reference_eval(&ref, t + dt, xp.data(), vp.data());
    sb_reference_eval(&ref, t - dt, xm.data(), vm.data());
    sb_system_accel(sys, x.data(), v.data(), t, a.data());
    double vscale = 1e-3, ascale = 1e-3;
    for (size_t i = 0; i < dof; ++i) {
        vscale = std::fmax(vscale, std::fabs(v[i]));
        ascale = std::fmax(ascale, std::fabs(a[i]));
    }
    for (size_t i = 0; i < dof; ++i) {
        // 1e-6 of the scale: far above the difference error, far below
        // any mistake in a formula.
        EXPECT_NEAR((xp[i] - xm[i]) / (2 * dt), v[i], 1e-6 * vscale) << s.name << " t=" << t << " i=" << i;
        EXPECT_NEAR((vp[i] - vm[i]) / (2 * dt), a[i], 1e-6 * ascale) << s.name << " t=" << t << " i=" << i;
    }
    sb_system_destroy(sys);
}

void expect_initial_state(const sb_scene &s, const sb_reference &ref)
{
    const size_t dim = (size_t)s.dim;
    std::vector<double> x(s.particle_count * dim), v(x.size());
    sb_reference_eval(&ref, 0.0, x.data(), v.data());
    for (size_t i = 0; i < s.particle_count; ++i) {
        for (size_t d = 0; d < dim; ++d) {
            // Exact up to the last bit or two of the closed-form arithmetic.
            EXPECT_NEAR(x[i * dim + d], s.particles[i].x[d], 1e-14);
            EXPECT_NEAR(v[i * dim + d], s.particles[i].fixed ? 0.0 : s.particles[i].v[d], 1e-14);
        }
    }
}

sb_scene oscillator_scene(sb_particle *p, sb_spring *spring, double rest, double damping,
                          double drag, const double v0[3], const double g[3])
{
    p[0] = sb_particle{};
    p[1] = sb_particle{};
    p[0].fixed = 1;
    p[0].mass = 1.0;
    p[1].x[0] = 1.3;
    p[1].x[1] = 0.4;
    p[1].mass = 2.0;
    for (int d = 0; d < 3; ++d)
        p[1].v[d] = v0[d];
    *spring = sb_spring{0, 1, 50.0, rest, damping};
    sb_scene s = sb_scene_default();
    s.name = "oscillator";
    s.particle_count = 2;
    s.particles = p;
    s.spring_count = 1;
    s.springs = spring;
    s.drag = drag;
    s.duration = 5.0;
    for (int d = 0; d < 3; ++d)
        s.gravity[d] = g[d];
    return s;
}

}  // namespace

TEST(Reference, ShippedScenesSatisfyTheirEquations)
{
    for (const char *name : {"free_fall", "projectile", "drag_decay", "spring_oscillator",
                             "damped_oscillator"}) {
        sbtest::Scene scene(name);
        sb_reference ref;
        ASSERT_NE(sb_reference_detect(&scene.s, &ref, nullptr, 0), SB_FORM_NONE) << name;
        expect_initial_state(scene.s, ref);
        for (double t : {0.01, 0.37, 1.0, 0.9 * scene.s.duration})
            expect_satisfies_ode(scene.s, ref, t);
    }
}

TEST(Reference, EveryDampingRegimeAndTheIsotropicCase)
{
    sb_particle p[2];
    sb_spring spring;
    // Along the spring direction (1.3, 0.4): velocity and gravity on that line.
    const double len = std::sqrt(1.3 * 1.3 + 0.4 * 0.4);
    const double u[3] = {1.3 / len, 0.4 / len, 0.0};
    const double v_line[3] = {0.2 * u[0], 0.2 * u[1], 0.0};
    const double g_line[3] = {-2.0 * u[0], -2.0 * u[1], 0.0};
    const double zero[3] = {0, 0, 0};
    const double v_any[3] = {0.3, -0.7, 0.2}, g_down[3] = {0, -9.81, 0};
    // Critical damping for k = 50, m = 2 is c = 2 sqrt(k m) = 20.
    struct Case { double rest, damping, drag; const double *v0, *g; sb_reference_form form; };
    const Case cases[] = {
        {1.0, 0.0, 0.0, v_line, zero, SB_FORM_OSCILLATOR_LINE},     // undamped
        {1.0, 3.0, 0.0, v_line, g_line, SB_FORM_OSCILLATOR_LINE},   // under-damped, gravity
        {1.0, 18.0, 2.0, v_line, zero, SB_FORM_OSCILLATOR_LINE},    // critical: 18 + 2 = 20
        {1.0, 60.0, 0.0, v_line, zero, SB_FORM_OSCILLATOR_LINE},    // over-damped
        {0.0, 0.0, 1.5, v_any, g_down, SB_FORM_OSCILLATOR_ISOTROPIC}, // any v0, drag
    };
    for (const Case &c : cases) {
        sb_scene s = oscillator_scene(p, &spring, c.rest, c.damping, c.drag, c.v0, c.g);
        sb_reference ref;
        ASSERT_EQ(sb_reference_detect(&s, &ref, nullptr, 0), c.form) << "damping " << c.damping;
        expect_initial_state(s, ref);
        for (double t : {0.05, 0.5, 2.0})
            expect_satisfies_ode(s, ref, t);
    }
}

TEST(Reference, CriticalDampingIsContinuous)
{
    // The closed form switches formulas at zeta = 1; either side must agree.
    sb_particle p[2];
    sb_spring spring;
    const double v0[3] = {0, 0, 0}, g[3] = {0, 0, 0};
    double y[3];
    int k = 0;
    for (double damping : {20.0 * (1 - 1e-9), 20.0, 20.0 * (1 + 1e-9)}) {
        sb_scene s = oscillator_scene(p, &spring, 1.0, damping, 0.0, v0, g);
        sb_reference ref;
        ASSERT_EQ(sb_reference_detect(&s, &ref, nullptr, 0), SB_FORM_OSCILLATOR_LINE);
        double x[6], v[6];
        sb_reference_eval(&ref, 1.0, x, v);
        y[k++] = x[3];
    }
    // A 1e-9 change in damping moves the solution by ~1e-9 of its size; a
    // formula error would show at 1e-2.
    EXPECT_NEAR(y[0], y[1], 1e-8);
    EXPECT_NEAR(y[2], y[1], 1e-8);
}

TEST(Reference, NoClosedFormWhenTheMotionLeavesTheLine)
{
    sb_particle p[2];
    sb_spring spring;
    const double g0[3] = {0, 0, 0};
    const double sideways[3] = {0.0, 0.0, 1.0};
    sb_scene s = oscillator_scene(p, &spring, 1.0, 0.0, 0.0, sideways, g0);
    sb_reference ref;
    char why[256];
    EXPECT_EQ(sb_reference_detect(&s, &ref, why, sizeof why), SB_FORM_NONE);
    EXPECT_STREQ(why, "the initial velocity is not along the spring");

    // Fast enough along the line to reach the anchor: no closed form.
    const double len = std::sqrt(1.3 * 1.3 + 0.4 * 0.4);
    const double inward[3] = {-50.0 * 1.3 / len, -50.0 * 0.4 / len, 0.0};
    s = oscillator_scene(p, &spring, 1.0, 0.0, 0.0, inward, g0);
    EXPECT_EQ(sb_reference_detect(&s, &ref, why, sizeof why), SB_FORM_NONE);
    EXPECT_STREQ(why, "the particle could reach its anchor");

    s.reference = SB_REFERENCE_NONE;
    EXPECT_EQ(sb_reference_detect(&s, &ref, why, sizeof why), SB_FORM_NONE);
}
