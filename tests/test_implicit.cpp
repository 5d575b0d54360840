// The implicit steppers and their linear algebra: the assembled matrix
// against finite differences of the force, the core's PCG against Eigen's
// SimplicialLDLT, the definiteness fix, the one-step method against Newton,
// backward Euler's numerical viscosity, the stiff chain and the orders.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "support.h"

extern "C" {
#include "convergence.h"
#include "stepbench/block_matrix.h"
#include "stepbench/eigen_solvers.h"
#include "stepbench/system.h"
}

namespace {

struct System {
    sb_system *sys;
    explicit System(const sb_scene &scene)
    {
        char err[256];
        sys = sb_system_create(&scene, err, sizeof err);
        if (!sys)
            throw std::runtime_error(err);
    }
    ~System() { sb_system_destroy(sys); }
    size_t dof() const { return sb_system_dof(sys); }
};

struct Matrix {
    sb_block_matrix A{};
    explicit Matrix(const System &s)
    {
        sb_block_matrix_init(&A, sb_system_dim(s.sys), sb_system_particle_count(s.sys),
                             sb_system_matrix_blocks(s.sys));
    }
    ~Matrix() { sb_block_matrix_free(&A); }
};

// F = M a, the total force at (x, v).
std::vector<double> force(const System &s, const std::vector<double> &x, const std::vector<double> &v)
{
    std::vector<double> a(s.dof());
    sb_system_accel(s.sys, x.data(), v.data(), 0.0, a.data());
    const double *m = sb_system_mass_per_dof(s.sys);
    for (size_t i = 0; i < a.size(); ++i)
        a[i] *= m[i];
    return a;
}

// A random, moved and moving state of a scene (pinned particles stay put).
void perturb(System &s, unsigned seed, double scale)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-scale, scale);
    const unsigned char *fixed = sb_system_fixed(s.sys);
    const int dim = sb_system_dim(s.sys);
    for (size_t i = 0; i < s.dof(); ++i) {
        if (fixed[i / (size_t)dim])
            continue;
        sb_system_positions(s.sys)[i] += u(rng);
        sb_system_velocities(s.sys)[i] += u(rng);
    }
}

const char *const kCloth = R"({"duration": 1, "generator": "cloth",
    "params": {"n": 5, "spacing": 0.1, "k": 800, "shear_k": 300, "damping": DAMPING, "mass": 0.02}, "drag": 0.3})";

std::string cloth(double damping)
{
    std::string s = kCloth;
    s.replace(s.find("DAMPING"), 7, std::to_string(damping));
    return s;
}

}  // namespace

TEST(ImplicitMatrix, StiffnessAndDampingBlocksMatchFiniteDifferencesOfTheForce)
{
    for (int dim : {2, 3}) {
        // Undamped for dF/dx (the matrix leaves out damping's dF/dx), damped for dF/dv.
        for (double damping : {0.0, 0.7}) {
            std::string json = cloth(damping);
            if (dim == 2)
                json.insert(1, "\"dim\": 2, ");
            sbtest::Parsed p(json);
            ASSERT_EQ(p.error, "");
            System s(p.s);
            perturb(s, 3, 0.03);  // stretched and sheared, none compressed past the clamp
            sb_system_set_clamp_compressed(s.sys, 0);
            Matrix m(s);
            const std::vector<double> x(sb_system_positions(s.sys), sb_system_positions(s.sys) + s.dof());
            const std::vector<double> v(sb_system_velocities(s.sys), sb_system_velocities(s.sys) + s.dof());
            // A direction that leaves pinned coordinates alone.
            std::vector<double> e(s.dof()), Ae(s.dof());
            std::mt19937_64 rng(9);
            std::uniform_real_distribution<double> u(-1, 1);
            const unsigned char *fixed = sb_system_fixed(s.sys);
            for (size_t i = 0; i < e.size(); ++i)
                e[i] = fixed[i / (size_t)dim] ? 0.0 : u(rng);
            const double *mass = sb_system_mass_per_dof(s.sys);
            const double step = 1e-6;  // central differences: O(step^2) truncation
            for (int which = 0; which < 2; ++which) {
                // which 0: A = M - dF/dx, so (M - A) e = dF/dx e; which 1: dF/dv.
                sb_system_assemble(s.sys, x.data(), v.data(), which == 0 ? 1.0 : 0.0,
                                   which == 1 ? 1.0 : 0.0, &m.A);
                sb_block_matrix_apply(&m.A, e.data(), Ae.data());
                std::vector<double> xp = x, xm = x, vp = v, vm = v;
                for (size_t i = 0; i < e.size(); ++i) {
                    (which == 0 ? xp : vp)[i] += step * e[i];
                    (which == 0 ? xm : vm)[i] -= step * e[i];
                }
                const std::vector<double> fp = force(s, xp, vp), fm = force(s, xm, vm);
                double scale = 0.0, worst = 0.0;
                for (size_t i = 0; i < e.size(); ++i) {
                    if (fixed[i / (size_t)dim])
                        continue;
                    const double analytic = mass[i] * e[i] - Ae[i];
                    const double numeric = (fp[i] - fm[i]) / (2 * step);
                    scale = std::fmax(scale, std::fabs(numeric));
                    worst = std::fmax(worst, std::fabs(analytic - numeric));
                }
                if (which == 0 && damping > 0.0)
                    continue;  // damping's dF/dx is deliberately not in the matrix
                // relative 1e-6: the issue's bound, far above the O(1e-12) difference error
                EXPECT_LE(worst, 1e-6 * scale) << "dim " << dim << (which ? " dF/dv" : " dF/dx")
                                               << " damping " << damping;
            }
        }
    }
}

TEST(ImplicitMatrix, PcgAgreesWithEigenLdltOnTheClothSystem)
{
    sbtest::Parsed p(R"({"duration": 1, "generator": "cloth", "params": {"n": 12, "k": 1000, "damping": 0.1}})");
    ASSERT_EQ(p.error, "");
    System s(p.s);
    perturb(s, 5, 0.01);
    Matrix m(s);
    const double h = 1.0 / 60.0;
    sb_system_assemble(s.sys, sb_system_positions(s.sys), sb_system_velocities(s.sys), h * h, h, &m.A);
    std::vector<double> b(s.dof()), x_pcg(s.dof()), x_ldlt(s.dof());
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    for (size_t i = 0; i < b.size(); ++i)
        b[i] = sb_system_fixed(s.sys)[i / 3] ? 0.0 : u(rng);
    sb_solve_stats st;
    // 1e-12 relative residual; the condition number here is ~1e3, so the
    // solution is good to ~1e-9, inside the 1e-8 the issue asks for.
    ASSERT_EQ(sb_pcg_solve(&m.A, b.data(), x_pcg.data(), 1e-12, 10000, &st), 0) << st.message;
    sb_linear_solver ldlt = sb_eigen_solver_create(SB_EIGEN_LDLT);
    ASSERT_EQ(ldlt.solve(ldlt.context, &m.A, b.data(), x_ldlt.data(), 0, 0, &st), 0) << st.message;
    sb_eigen_solver_destroy(&ldlt);
    double diff = 0, norm = 0;
    for (size_t i = 0; i < b.size(); ++i) {
        diff += (x_pcg[i] - x_ldlt[i]) * (x_pcg[i] - x_ldlt[i]);
        norm += x_ldlt[i] * x_ldlt[i];
    }
    EXPECT_LE(std::sqrt(diff / norm), 1e-8);
    for (size_t i = 0; i < b.size(); ++i) {
        if (sb_system_fixed(s.sys)[i / 3]) {
            EXPECT_EQ(x_pcg[i], 0.0);  // pinned rows do not move
        }
    }
}

// A Newton correction for a particle that has come to rest is ~1e-160:
// its squares underflow, and unscaled CG read p.Ap = 0 as "not positive
// definite" (found by the default suite on drag_decay). CG is linear in b,
// so the solution for b * 2^-540 must be the solution for b, scaled exactly.
TEST(ImplicitMatrix, PcgSolvesRightHandSidesWhoseSquaresUnderflow)
{
    sbtest::Parsed p(R"({"duration": 1, "generator": "cloth", "params": {"n": 6, "k": 1000, "damping": 0.1}})");
    ASSERT_EQ(p.error, "");
    System s(p.s);
    Matrix m(s);
    const double h = 1.0 / 60.0;
    sb_system_assemble(s.sys, sb_system_positions(s.sys), sb_system_velocities(s.sys), h * h, h, &m.A);
    std::vector<double> b(s.dof()), tiny(s.dof()), x(s.dof()), x_tiny(s.dof());
    for (size_t i = 0; i < b.size(); ++i) {
        b[i] = sb_system_fixed(s.sys)[i / 3] ? 0.0 : std::sin(1.0 + (double)i);
        tiny[i] = std::ldexp(b[i], -540);  // ~1e-163: b_i^2 is below the smallest double
    }
    ASSERT_EQ(tiny[3] * tiny[3], 0.0);
    sb_solve_stats st;
    ASSERT_EQ(sb_pcg_solve(&m.A, b.data(), x.data(), 1e-12, 1000, &st), 0) << st.message;
    ASSERT_EQ(sb_pcg_solve(&m.A, tiny.data(), x_tiny.data(), 1e-12, 1000, &st), 0) << st.message;
    for (size_t i = 0; i < b.size(); ++i)
        EXPECT_EQ(std::ldexp(x_tiny[i], 540), x[i]) << "component " << i;
}

TEST(ImplicitMatrix, CompressedSpringsMakeItIndefiniteUnlessClamped)
{
    sbtest::Scene scene_file(sbtest::test_scene_path("compressed_chain"));
    System s(scene_file.s);
    Matrix m(s);
    const double h = 0.1;  // h^2 k / m = 100: compression dominates the mass
    std::vector<double> b(s.dof(), 0.0), x(s.dof());
    for (size_t i = 3; i < b.size(); i += 3)
        b[i + 1] = -1.0;  // a transverse load, as gravity gives
    sb_solve_stats st;
    sb_system_set_clamp_compressed(s.sys, 0);
    sb_system_assemble(s.sys, sb_system_positions(s.sys), sb_system_velocities(s.sys), h * h, h, &m.A);
    EXPECT_NE(sb_pcg_solve(&m.A, b.data(), x.data(), 1e-12, 1000, &st), 0);
    EXPECT_EQ(std::string(st.message).rfind("matrix is not positive definite (p^T A p = ", 0), 0u) << st.message;
    sb_system_set_clamp_compressed(s.sys, 1);
    const size_t clamped =
        sb_system_assemble(s.sys, sb_system_positions(s.sys), sb_system_velocities(s.sys), h * h, h, &m.A);
    EXPECT_EQ(clamped, 5u);  // every spring starts at 2/3 of its rest length
    EXPECT_EQ(sb_pcg_solve(&m.A, b.data(), x.data(), 1e-12, 1000, &st), 0) << st.message;
}

TEST(Implicit, TheIndefiniteSceneConvergesWithTheDefinitenessFix)
{
    sbtest::Scene scene(sbtest::test_scene_path("compressed_chain"));
    for (const char *method : {"implicit_euler", "implicit_euler_1step", "bdf2", "implicit_midpoint"}) {
        sbtest::Run run(scene.s, method, 0.1);
        EXPECT_EQ(run.r.status, SB_RUN_OK) << method << ": " << run.r.detail;
        EXPECT_GT(run.counter("clamped_springs"), 0.0) << method;  // the fix did act
        EXPECT_EQ(run.counter("nonconverged_steps"), 0.0) << method;
    }
    // Without it, CG meets the negative curvature and the run says so.
    sbtest::Run bare(scene.s, "implicit_euler", 0.1, 0, -1, "core", {{"definiteness", "none"}});
    EXPECT_EQ(bare.r.status, SB_RUN_FAILED);
    EXPECT_EQ(std::string(bare.r.detail).rfind("step 1 failed: linear solve (pcg) failed: matrix is not positive definite", 0), 0u)
        << bare.r.detail;
}

namespace {
// Particles on zero-rest-length springs: F = -K x + M g - c v is linear.
const char *const kLinear = R"({"duration": 1, "drag": 0.4, "particles": [
    {"x": [0, 0, 0], "fixed": true}, {"x": [0.3, -0.2, 0.1], "v": [1, 0, -1], "mass": 0.5},
    {"x": [0.9, -0.1, 0.0], "v": [0, 2, 0], "mass": 2.0}, {"x": [1.2, 0.5, 0.3], "mass": 1.0}],
  "springs": [{"a": 0, "b": 1, "k": 300, "rest": 0}, {"a": 1, "b": 2, "k": 900, "rest": 0, "damping": 0},
              {"a": 2, "b": 3, "k": 50, "rest": 0}, {"a": 1, "b": 3, "k": 120, "rest": 0}]})";

double relative_difference(const sb_run_result &a, const sb_run_result &b)
{
    double diff = 0, norm = 0;
    const size_t last = (a.sample_count - 1) * a.dof;
    for (size_t i = 0; i < a.dof; ++i) {
        diff = std::fmax(diff, std::fabs(a.x[last + i] - b.x[last + i]));
        diff = std::fmax(diff, std::fabs(a.v[last + i] - b.v[last + i]));
        norm = std::fmax(norm, std::fmax(std::fabs(a.x[last + i]), std::fabs(a.v[last + i])));
    }
    return diff / norm;
}
}  // namespace

TEST(Implicit, OneStepEqualsNewtonForLinearForces)
{
    sbtest::Parsed p(kLinear);
    ASSERT_EQ(p.error, "");
    // Direct solves, so the comparison sees the methods, not CG's tolerance.
    const std::vector<sb_option> ldlt = {{"solver", "eigen_ldlt"}};
    sbtest::Run newton(p.s, "implicit_euler", 0.01, 1.0, 2, "core", ldlt);
    sbtest::Run one(p.s, "implicit_euler_1step", 0.01, 1.0, 2, "core", ldlt);
    ASSERT_EQ(newton.r.status, SB_RUN_OK) << newton.r.detail;
    ASSERT_EQ(one.r.status, SB_RUN_OK) << one.r.detail;
    // 100 steps of round-off on O(1) numbers
    EXPECT_LE(relative_difference(newton.r, one.r), 1e-12);
    // Linear forces: Newton's first solve is already the answer, the
    // second residual check confirms it.
    EXPECT_EQ(newton.counter("newton_iters"), 100.0);
}

TEST(Implicit, WithRestLengthsOneStepDiffersAtThirdOrderPerStep)
{
    // One step from a stretched, sideways-moving state: the linearisation
    // error is F'' (h v)^2 / 2 in the force, h times that in dv: O(h^3).
    const char *json = R"({"duration": 1, "gravity": [0, 0, 0], "particles": [
        {"x": [0, 0, 0], "fixed": true}, {"x": [1.3, 0, 0], "v": [0, 3, 0]}],
        "springs": [{"a": 0, "b": 1, "k": 100, "rest": 1}]})";
    sbtest::Parsed p(json);
    ASSERT_EQ(p.error, "");
    const std::vector<sb_option> ldlt = {{"solver", "eigen_ldlt"}, {"tol", "1e-14"}};
    double previous = 0.0;
    for (double h : {0.04, 0.02, 0.01, 0.005}) {
        sbtest::Run newton(p.s, "implicit_euler", h, h, 2, "core", ldlt);
        sbtest::Run one(p.s, "implicit_euler_1step", h, h, 2, "core", ldlt);
        const double d = relative_difference(newton.r, one.r);
        ::testing::Test::RecordProperty("one_step_vs_newton_h" + std::to_string(h), std::to_string(d));
        std::printf("h = %-6g  |BW - Newton| / |state| after one step = %.3e\n", h, d);
        if (previous > 0.0) {
            // third order: the ratio tends to 8 as h halves; 6..10 allows the next term
            EXPECT_GT(previous / d, 6.0) << "h " << h;
            EXPECT_LT(previous / d, 10.0) << "h " << h;
        }
        EXPECT_GT(d, 1e-9);  // they do differ
        previous = d;
    }
}

TEST(Implicit, BackwardEulerLosesEnergyByOneOverOnePlusHOmegaSquaredPerStep)
{
    // |1/(1 - i h w)|^2 = 1/(1 + (h w)^2) per step on the undamped oscillator.
    sbtest::Scene scene("spring_oscillator");
    const double h = 0.01, w = 10.0;
    sbtest::Run run(scene.s, "implicit_euler", h, 2.0, 201);
    ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
    double previous = sb_scene_energy(&scene.s, run.r.x, run.r.v);
    for (size_t k = 1; k < run.r.sample_count; ++k) {
        const double e = sb_scene_energy(&scene.s, run.r.x + k * run.r.dof, run.r.v + k * run.r.dof);
        EXPECT_LT(e, previous) << "sample " << k;  // monotone: numerical viscosity
        // 1e-6 relative: Newton is converged to 1e-10, the energy formula
        // subtracts nothing large.
        EXPECT_NEAR((e / previous) / (1.0 / (1.0 + h * w * h * w)), 1.0, 1e-6) << "sample " << k;
        previous = e;
    }
}

TEST(Implicit, StiffChainStaysBoundedWhereExplicitMethodsDiverge)
{
    // k = 1e8 N/m on one link, m = 0.1 kg: w ~ 4.5e4 rad/s, h w ~ 450 at dt 0.01.
    sbtest::Scene scene("stiff_chain");
    const double bound = 10.0 * 0.9;  // 10 x the chain's length, DESIGN.md §6
    // Implicit midpoint (A-stable, |R| = 1) keeps the stiff mode ringing,
    // bounded; the L-stable ones damp it.
    for (const char *method : {"implicit_euler", "implicit_euler_1step", "bdf2", "implicit_midpoint"}) {
        sbtest::Run run(scene.s, method, 0.01);
        ASSERT_EQ(run.r.status, SB_RUN_OK) << method << ": " << run.r.detail;
        EXPECT_EQ(run.r.steps_taken, 200) << method;
        // No closed form: bounded here means finite (checked by the run) and
        // every particle within 10 x the scene size of the anchor, always.
        for (size_t k = 0; k < run.r.sample_count; ++k)
            for (size_t i = 0; i < 10; ++i) {
                const double *x = run.r.x + k * run.r.dof + 3 * i;
                EXPECT_LT(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), bound) << method;
            }
    }
    // the explicit ones leave that bound within a few steps (and would go
    // on to overflow): unstable, with the particle and the step
    for (const char *method : {"rk4", "symplectic_euler"}) {
        sbtest::Run run(scene.s, method, 0.01);
        EXPECT_EQ(run.r.status, SB_RUN_UNSTABLE) << method;
        EXPECT_NEAR(run.r.bound_size, std::hypot(0.9, 0.5 * 9.81 * 2.0 * 2.0), 1e-9);  // the chain and its 2 s fall
        EXPECT_NE(std::string(run.r.detail).find("from its start, beyond 10 x the scene's free-flight size (19.6 m), at step"),
                  std::string::npos)
            << run.r.detail;
    }
}

TEST(Implicit, NonConvergenceIsReportedNotHidden)
{
    sbtest::Scene scene("stiff_chain");
    sbtest::Run capped(scene.s, "implicit_euler", 0.01, 0, -1, "core", {{"max_newton", "1"}});
    EXPECT_EQ(capped.r.status, SB_RUN_FAILED);
    EXPECT_NE(std::string(capped.r.detail).find("Newton did not converge in 1 iterations (relative residual "),
              std::string::npos)
        << capped.r.detail;
    sbtest::Run going(scene.s, "implicit_euler", 0.01, 0, -1, "core",
                      {{"max_newton", "1"}, {"on_nonconvergence", "continue"}});
    EXPECT_EQ(going.r.status, SB_RUN_OK);
    EXPECT_GT(going.counter("nonconverged_steps"), 0.0);
}

TEST(Implicit, ConvergenceOrdersOnTheDampedOscillator)
{
    sbtest::Scene scene("damped_oscillator");
    for (const char *method : {"implicit_euler", "implicit_euler_1step", "bdf2", "implicit_midpoint"}) {
        const sb_method *m = sb_engine_find_method(&sbtest::engine("core"), method);
        ASSERT_NE(m, nullptr);
        sb_sweep s;
        char err[512];
        // dt = 10 s / (100 2^k), k < 13: down to 2.4e-5 s
        ASSERT_EQ(sb_convergence_sweep(&sbtest::engine("core"), method, &scene.s, 100, 13, &s, err, sizeof err), 0)
            << err;
        ASSERT_TRUE(s.fit.ok) << method;
        EXPECT_GE(s.fit.count, 4u) << method;
        EXPECT_NEAR(s.fit.order, m->order, 0.15) << method;  // as for the explicit steppers
    }
}
