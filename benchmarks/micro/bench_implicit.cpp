// Cost of the implicit steppers against cloth size, per method and linear
// solver, with Google Benchmark's complexity fit and CG-iteration counters;
// and the linear solve alone, the core's PCG against Eigen's
// ConjugateGradient (Jacobi preconditioner, same tolerance) on identical
// matrices.
//
// Targets, reported not tested: PCG takes no more time than Eigen's CG on
// the 128^2 cloth system; implicit_euler_1step at dt = 1/60 on 64^2 cloth
// is faster than real time on one core (real_time_factor > 1).
//
// Tolerances: the Newton methods run at tol = 1e-6 here. At the default
// 1e-10 a crumpling cloth at dt = 1/60 (h^2 k / m = 28) converges only
// linearly, about 0.9 per iteration, because the definiteness fix drops
// the compressed springs' transverse stiffness from the Jacobian; BDF2 and
// the midpoint rule then exceed the 50-iteration cap on 16^2 cloth. The
// one-step method runs at its default cg_tol (1e-11) and at 1e-4, a
// typical animation setting, and starts CG from the previous step's dv.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "stepbench/block_matrix.h"
#include "stepbench/eigen_solvers.h"
#include "stepbench/implicit.h"
#include "stepbench/scene_load.h"
#include "stepbench/system.h"
}

namespace {

// The shipped cloth scene's parameters at n x n.
sb_scene cloth(long n)
{
    const std::string json = R"({"duration": 1, "generator": "cloth", "params": {"n": )" + std::to_string(n) +
                             R"(, "spacing": 0.05, "k": 500, "damping": 0.05, "mass": 0.005}})";
    sb_scene s;
    char err[512];
    if (sb_scene_parse(json.data(), json.size(), "bench", &s, err, sizeof err) != 0)
        throw std::runtime_error(err);
    return s;
}

void accel(const void *c, const double *x, const double *v, double t, double *a)
{
    sb_system_accel(static_cast<const sb_system *>(c), x, v, t, a);
}
size_t assemble(const void *c, const double *x, const double *v, double ck, double cd, sb_block_matrix *A)
{
    return sb_system_assemble(static_cast<const sb_system *>(c), x, v, ck, cd, A);
}
void stiffness(const void *c, const double *x, const double *in, double *out)
{
    sb_system_stiffness_times(static_cast<const sb_system *>(c), x, in, out);
}
double magnitude(const void *c, const double *x, const double *v)
{
    return sb_system_force_magnitude(static_cast<const sb_system *>(c), x, v);
}

sb_dynamics dynamics_of(sb_system *sys)
{
    sb_dynamics d{};
    d.dof = sb_system_dof(sys);
    d.context = sys;
    d.accel = accel;
    d.dim = sb_system_dim(sys);
    d.mass = sb_system_mass_per_dof(sys);
    d.fixed = sb_system_fixed(sys);
    d.matrix_blocks = sb_system_matrix_blocks(sys);
    d.assemble = assemble;
    d.stiffness_times = stiffness;
    d.force_magnitude = magnitude;
    return d;
}

void implicit_step(benchmark::State &state, const char *method, int solver_kind, double h, double tol,
                   double cg_tol)
{
    const long n = state.range(0);
    sb_scene scene = cloth(n);
    char err[256];
    sb_system *sys = sb_system_create(&scene, err, sizeof err);
    const sb_dynamics dyn = dynamics_of(sys);
    sb_implicit_options o = sb_implicit_options_default();
    o.tol = tol;
    o.cg_tol = cg_tol;
    sb_linear_solver eigen{};
    if (solver_kind != 0) {
        eigen = sb_eigen_solver_create(solver_kind == 1 ? SB_EIGEN_CG : SB_EIGEN_LDLT);
        o.solver = eigen;
    }
    sb_implicit_state *ws = sb_implicit_create(&dyn, &o);
    const sb_stepper_info *stepper = sb_stepper_find(method);
    double t = 0.0;
    for (auto _ : state) {
        if (stepper->implicit_step(&dyn, sb_system_positions(sys), sb_system_velocities(sys), t, h, ws) != 0) {
            state.SkipWithError(sb_implicit_last_error(ws));
            break;
        }
        t += h;
    }
    const sb_implicit_counters *c = sb_implicit_get_counters(ws);
    const double steps = (double)state.iterations();
    state.SetComplexityN(n * n);
    state.counters["particles"] = (double)(n * n);
    state.counters["newton_per_step"] = (double)c->newton_iters / steps;
    state.counters["cg_per_step"] = (double)c->cg_iters / steps;
    state.counters["max_cg_per_solve"] = (double)c->max_cg_iters_per_solve;
    // simulated seconds per wall second: > 1 is faster than real time
    state.counters["real_time_factor"] = benchmark::Counter(h * steps, benchmark::Counter::kIsRate);
    sb_implicit_destroy(ws);
    if (eigen.context)
        sb_eigen_solver_destroy(&eigen);
    sb_system_destroy(sys);
    sb_scene_free(&scene);
}

// The real-time claim, measured with its cost: one simulated second (60
// steps of dt = 1/60) of the 64^2 cloth from rest by the one-step method at
// a solve tolerance, CG warm-started from the previous step's dv. Counters:
// ms_per_step (16.7 is real time), and step_error_m, the largest distance of
// any particle, over the 60 steps, between the step taken and the step
// solved to cg_tol 1e-12 from the same state (the converged step: what the
// tolerance costs), with cloth_size_m beside it. (Over the whole second the
// crumpling cloth amplifies any difference: even cg_tol 1e-11 ends 1.4 cm
// from 1e-12, so the per-step error is the honest measure.)
struct ClothSecond {
    double seconds = 0.0, step_error = 0.0;
};

ClothSecond cloth_second_run(double cg_tol, long n)
{
    sb_scene scene = cloth(n);
    char err[256];
    sb_system *sys = sb_system_create(&scene, err, sizeof err);
    const sb_dynamics dyn = dynamics_of(sys);
    sb_implicit_options o = sb_implicit_options_default(), exact = o;
    o.cg_tol = cg_tol;
    exact.cg_tol = 1e-12;
    sb_implicit_state *ws = sb_implicit_create(&dyn, &o), *ws_exact = sb_implicit_create(&dyn, &exact);
    const size_t dof = sb_system_dof(sys);
    double *x = sb_system_positions(sys), *v = sb_system_velocities(sys);
    std::vector<double> xe(dof), ve(dof);
    const double h = 1.0 / 60.0;
    ClothSecond out;
    for (int k = 0; k < 60; ++k) {
        std::copy(x, x + dof, xe.begin());
        std::copy(v, v + dof, ve.begin());
        sb_step_implicit_euler_1step(&dyn, xe.data(), ve.data(), k * h, h, ws_exact);
        const auto start = std::chrono::steady_clock::now();
        sb_step_implicit_euler_1step(&dyn, x, v, k * h, h, ws);
        out.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        for (size_t i = 0; i < dof; i += 3)
            out.step_error = std::max(out.step_error, std::sqrt((x[i] - xe[i]) * (x[i] - xe[i]) +
                                                                (x[i + 1] - xe[i + 1]) * (x[i + 1] - xe[i + 1]) +
                                                                (x[i + 2] - xe[i + 2]) * (x[i + 2] - xe[i + 2])));
    }
    sb_implicit_destroy(ws);
    sb_implicit_destroy(ws_exact);
    sb_system_destroy(sys);
    sb_scene_free(&scene);
    return out;
}

void cloth_second(benchmark::State &state, double cg_tol)
{
    const long n = 64;
    double total = 0.0, step_error = 0.0;
    for (auto _ : state) {
        const ClothSecond r = cloth_second_run(cg_tol, n);
        state.SetIterationTime(r.seconds);
        total += r.seconds;
        step_error = std::max(step_error, r.step_error);
    }
    state.counters["ms_per_step"] = 1e3 * total / (60.0 * (double)state.iterations());
    state.counters["step_error_m"] = step_error;
    state.counters["cloth_size_m"] = 0.05 * (double)(n - 1);
}

// The linear system of one implicit-Euler step of the n x n cloth at
// dt = 1/60, after 10 steps of motion, with its right-hand side.
struct ClothSystem {
    sb_scene scene;
    sb_system *sys;
    sb_block_matrix A{};
    std::vector<double> b;
    explicit ClothSystem(long n) : scene(cloth(n))
    {
        char err[256];
        sys = sb_system_create(&scene, err, sizeof err);
        const sb_dynamics dyn = dynamics_of(sys);
        sb_implicit_options o = sb_implicit_options_default();
        sb_implicit_state *ws = sb_implicit_create(&dyn, &o);
        const double h = 1.0 / 60.0;
        for (int k = 0; k < 10; ++k)
            sb_step_implicit_euler_1step(&dyn, sb_system_positions(sys), sb_system_velocities(sys), k * h, h, ws);
        sb_implicit_destroy(ws);
        sb_block_matrix_init(&A, 3, sb_system_particle_count(sys), sb_system_matrix_blocks(sys));
        sb_system_assemble(sys, sb_system_positions(sys), sb_system_velocities(sys), h * h, h, &A);
        b.resize(sb_system_dof(sys));
        std::mt19937_64 rng(1);
        std::uniform_real_distribution<double> u(-1, 1);
        for (size_t i = 0; i < b.size(); ++i)
            b[i] = sb_system_fixed(sys)[i / 3] ? 0.0 : u(rng);
    }
    ~ClothSystem()
    {
        sb_block_matrix_free(&A);
        sb_system_destroy(sys);
        sb_scene_free(&scene);
    }
};

const double kSolveTol = 1e-10;

void solve_pcg(benchmark::State &state)
{
    ClothSystem cs(state.range(0));
    std::vector<double> x(cs.b.size());
    sb_pcg_workspace ws{nullptr, 0};
    sb_solve_stats st{};
    for (auto _ : state) {
        std::fill(x.begin(), x.end(), 0.0);  // from zero: no warm start
        sb_pcg_solve_in(&ws, &cs.A, cs.b.data(), x.data(), kSolveTol, 100000, &st);
    }
    state.counters["iterations"] = st.iterations;
    state.counters["relative_residual"] = st.relative_residual;
    state.SetComplexityN(state.range(0) * state.range(0));
    sb_pcg_workspace_free(&ws);
}

void solve_eigen_cg(benchmark::State &state)
{
    ClothSystem cs(state.range(0));
    std::vector<double> x(cs.b.size());
    sb_eigen_matrix *m = sb_eigen_matrix_create(&cs.A);  // converted once, outside the timing
    sb_solve_stats st{};
    for (auto _ : state) {
        std::fill(x.begin(), x.end(), 0.0);
        sb_eigen_matrix_cg(m, cs.b.data(), x.data(), kSolveTol, 100000, &st);
    }
    state.counters["iterations"] = st.iterations;
    state.counters["relative_residual"] = st.relative_residual;
    state.SetComplexityN(state.range(0) * state.range(0));
    sb_eigen_matrix_destroy(m);
}

}  // namespace

#define CLOTH_SIZES ->RangeMultiplier(2)->Range(16, 128)->Complexity()->Unit(benchmark::kMillisecond)

BENCHMARK_CAPTURE(implicit_step, implicit_euler_pcg, "implicit_euler", 0, 1.0 / 60, 1e-6, 1e-7) CLOTH_SIZES;
BENCHMARK_CAPTURE(implicit_step, implicit_euler_eigen_cg, "implicit_euler", 1, 1.0 / 60, 1e-6, 1e-7) CLOTH_SIZES;
BENCHMARK_CAPTURE(implicit_step, implicit_euler_eigen_ldlt, "implicit_euler", 2, 1.0 / 60, 1e-6, 1e-7) CLOTH_SIZES;
BENCHMARK_CAPTURE(implicit_step, bdf2_pcg, "bdf2", 0, 1.0 / 60, 1e-6, 1e-7) CLOTH_SIZES;
BENCHMARK_CAPTURE(implicit_step, implicit_midpoint_pcg, "implicit_midpoint", 0, 1.0 / 60, 1e-6, 1e-7) CLOTH_SIZES;
BENCHMARK_CAPTURE(implicit_step, implicit_euler_1step_pcg, "implicit_euler_1step", 0, 1.0 / 60, 1e-10, 1e-11) CLOTH_SIZES;
BENCHMARK_CAPTURE(implicit_step, implicit_euler_1step_eigen_cg, "implicit_euler_1step", 1, 1.0 / 60, 1e-10, 1e-11) CLOTH_SIZES;
BENCHMARK_CAPTURE(implicit_step, implicit_euler_1step_eigen_ldlt, "implicit_euler_1step", 2, 1.0 / 60, 1e-10, 1e-11) CLOTH_SIZES;
BENCHMARK_CAPTURE(implicit_step, implicit_euler_1step_pcg_cgtol1e-4, "implicit_euler_1step", 0, 1.0 / 60, 1e-10, 1e-4) CLOTH_SIZES;
BENCHMARK_CAPTURE(implicit_step, implicit_euler_1step_eigen_cg_cgtol1e-4, "implicit_euler_1step", 1, 1.0 / 60, 1e-10, 1e-4) CLOTH_SIZES;
BENCHMARK(solve_pcg) CLOTH_SIZES;
#define CLOTH_SECOND ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3)
BENCHMARK_CAPTURE(cloth_second, cg_tol_1e-4, 1e-4) CLOTH_SECOND;
BENCHMARK_CAPTURE(cloth_second, cg_tol_1e-6, 1e-6) CLOTH_SECOND;
BENCHMARK_CAPTURE(cloth_second, cg_tol_1e-11, 1e-11) CLOTH_SECOND;
BENCHMARK(solve_eigen_cg) CLOTH_SIZES;

BENCHMARK_MAIN();
