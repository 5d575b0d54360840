// Forces: analytic spring Jacobians against finite differences, the
// coincident-ends case, Newton's third law, gravity, drag and pinning.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

extern "C" {
#include "stepbench/forces.h"
#include "stepbench/system.h"
}

namespace {

// Central differences of the force on a with respect to xa (or va).
void finite_difference_jacobian(const sb_spring &sp, int dim, const double *xa, const double *xb,
                                const double *va, const double *vb, bool wrt_velocity,
                                double *out)
{
    for (int j = 0; j < dim; ++j) {
        double xp[3], xm[3];
        const double *base = wrt_velocity ? va : xa;
        for (int d = 0; d < dim; ++d)
            xp[d] = xm[d] = base[d];
        // Step ~ cbrt(eps) * scale balances truncation against round-off.
        const double step = 1e-5 * (1.0 + std::fabs(base[j]));
        xp[j] += step;
        xm[j] -= step;
        double fp[3], fm[3];
        if (wrt_velocity) {
            sb_spring_force(&sp, dim, xa, xb, xp, vb, fp);
            sb_spring_force(&sp, dim, xa, xb, xm, vb, fm);
        } else {
            sb_spring_force(&sp, dim, xp, xb, va, vb, fp);
            sb_spring_force(&sp, dim, xm, xb, va, vb, fm);
        }
        for (int i = 0; i < dim; ++i)
            out[i * dim + j] = (fp[i] - fm[i]) / (2.0 * step);
    }
}

double max_abs(const double *a, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; ++i)
        m = std::fmax(m, std::fabs(a[i]));
    return m;
}

}  // namespace

TEST(Spring, JacobiansMatchCentralDifferences)
{
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int dim = 2; dim <= 3; ++dim) {
        for (int trial = 0; trial < 200; ++trial) {
            sb_spring sp{0, 1, 50.0 + 100.0 * (u(rng) + 1.0), 0.0, 0.0};
            sp.rest = trial % 4 == 0 ? 0.0 : 0.5 + u(rng) * 0.4;  // stretched and compressed
            sp.damping = trial % 3 == 0 ? 0.0 : 2.0 * (u(rng) + 1.0);
            double xa[3] = {0, 0, 0}, xb[3] = {0, 0, 0}, va[3] = {0, 0, 0}, vb[3] = {0, 0, 0};
            for (int d = 0; d < dim; ++d) {
                xa[d] = u(rng);
                xb[d] = u(rng);
                va[d] = u(rng);
                vb[d] = u(rng);
            }
            double jx[9], jv[9], fx[9], fv[9];
            sb_spring_jacobian(&sp, dim, xa, xb, va, vb, jx, jv);
            finite_difference_jacobian(sp, dim, xa, xb, va, vb, false, fx);
            finite_difference_jacobian(sp, dim, xa, xb, va, vb, true, fv);
            const int n = dim * dim;
            // Central differences are accurate to O(step^2 f''') ~ 1e-10 of
            // the entries here; 1e-6 relative leaves room for the 1/l^2
            // curvature of short springs.
            const double scale_x = max_abs(jx, n) + 1e-12, scale_v = max_abs(jv, n) + 1e-12;
            for (int i = 0; i < n; ++i) {
                EXPECT_NEAR(jx[i], fx[i], 1e-6 * scale_x) << "dF/dx entry " << i << " dim " << dim;
                EXPECT_NEAR(jv[i], fv[i], 1e-6 * scale_v) << "dF/dv entry " << i << " dim " << dim;
            }
        }
    }
}

TEST(Spring, ZeroRestLengthIsMinusKD)
{
    const sb_spring sp{0, 1, 30.0, 0.0, 0.0};
    const double xa[3] = {1.0, -2.0, 0.5}, xb[3] = {0.25, 0.5, -1.0}, v0[3] = {0, 0, 0};
    double f[3];
    sb_spring_force(&sp, 3, xa, xb, v0, v0, f);
    for (int d = 0; d < 3; ++d)
        EXPECT_EQ(f[d], -30.0 * (xa[d] - xb[d]));  // the same operations, so exact
}

TEST(Spring, CoincidentEndsGiveNoNaN)
{
    const double x[3] = {0.3, 0.3, 0.3}, va[3] = {1, 2, 3}, vb[3] = {-1, 0, 1};
    for (double rest : {0.0, 1.0}) {
        for (double damping : {0.0, 5.0}) {
            const sb_spring sp{0, 1, 100.0, rest, damping};
            double f[3], jx[9], jv[9];
            sb_spring_force(&sp, 3, x, x, va, vb, f);
            sb_spring_jacobian(&sp, 3, x, x, va, vb, jx, jv);
            for (int d = 0; d < 3; ++d)
                EXPECT_EQ(f[d], 0.0) << "rest " << rest << " damping " << damping;
            for (int i = 0; i < 9; ++i) {
                EXPECT_TRUE(std::isfinite(jx[i]));
                EXPECT_TRUE(std::isfinite(jv[i]));
            }
            // -k I: the limit of the radial stiffness for zero rest length.
            EXPECT_EQ(jx[0], -100.0);
            EXPECT_EQ(jx[1], 0.0);
        }
    }
}

TEST(System, NewtonsThirdLawGravityDragAndPinning)
{
    sb_particle p[3] = {};
    p[0].x[0] = 0.0;
    p[0].mass = 2.0;
    p[1].x[0] = 1.7;
    p[1].x[1] = 0.4;
    p[1].v[0] = 0.5;
    p[1].mass = 3.0;
    p[2].x[2] = 1.0;
    p[2].v[1] = 9.0;  // pinned: this velocity is ignored
    p[2].mass = 1.0;
    p[2].fixed = 1;
    sb_spring springs[2] = {{0, 1, 40.0, 1.0, 0.0}, {1, 2, 10.0, 0.5, 0.0}};
    sb_scene s = sb_scene_default();
    s.particle_count = 3;
    s.particles = p;
    s.spring_count = 1;
    s.springs = springs;
    s.gravity[0] = 0.0;
    s.gravity[1] = 0.0;
    char err[256];
    sb_system *sys = sb_system_create(&s, err, sizeof err);
    ASSERT_NE(sys, nullptr) << err;
    double a[9];
    sb_system_accel(sys, sb_system_positions(sys), sb_system_velocities(sys), 0.0, a);
    for (int d = 0; d < 3; ++d)  // m_a a_a = -m_b a_b, to round-off
        EXPECT_NEAR(2.0 * a[d], -3.0 * a[3 + d], 1e-12);
    EXPECT_EQ(sb_system_velocities(sys)[7], 0.0);  // pinned velocity forced to zero
    sb_system_destroy(sys);

    // Gravity and drag without springs: a = g - (c/m) v exactly.
    s.spring_count = 0;
    s.gravity[1] = -9.81;
    s.drag = 0.6;
    sys = sb_system_create(&s, err, sizeof err);
    ASSERT_NE(sys, nullptr) << err;
    sb_system_accel(sys, sb_system_positions(sys), sb_system_velocities(sys), 0.0, a);
    EXPECT_EQ(a[3], -(0.6 * (1.0 / 3.0)) * 0.5);
    EXPECT_EQ(a[4], -9.81);
    for (int d = 0; d < 3; ++d)
        EXPECT_EQ(a[6 + d], 0.0);  // pinned: no force at all
    sb_system_destroy(sys);
}
