// Step throughput of the core's explicit steppers, in particle-steps per
// second, beside a STREAM-style triad measured in the same binary on
// arrays of the same size.
//
// A step must at least read and write the state: x and v, 3 doubles each
// per particle, in and out: 4 x 24 = 96 bytes per particle-step. The triad
// a = b + s c moves 24 bytes per element by STREAM's count (two reads, one
// write, 8 bytes each); counted the same way, the rate the machine's
// bandwidth allows a step is triad_bytes_per_s / 96 particle-steps per
// second, and `of_triad` reports the measured rate as a
// fraction of it. Target (reported, not tested): symplectic_euler on 1e6
// free particles reaches at least 0.5.
//
// RK4 cannot move only the state: its stages go through whole arrays
// (accel fills a from a stage state, the stage loops combine them). On free
// particles, whose accel writes a without reading x or v, sb_step_rk4
// moves per particle, 24 bytes a vector (STREAM counting): accel 4 x 24
// written; stage 1 reads x, v, a and writes sum_x, sum_v, xs, vs (168);
// stages 2 and 3 read xs... six vectors and write four (240 each); stage 4
// reads six and writes x, v (192): 936 bytes. `of_rk4_traffic` is the
// measured rate as a fraction of triad_bytes_per_s / 936 (issue 14's goal:
// at least 0.25).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "stepbench/scene_load.h"
#include "stepbench/stepper.h"
#include "stepbench/system.h"
}

namespace {

// Best-of-10 triad bandwidth in bytes/s (STREAM counting) for arrays of n
// doubles, measured once per size.
double triad_bandwidth(size_t n)
{
    static std::map<size_t, double> cache;
    auto it = cache.find(n);
    if (it != cache.end())
        return it->second;
    std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
    const double s = 3.0;
    double best = 1e300;
    for (int rep = 0; rep < 10; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        for (size_t i = 0; i < n; ++i)
            a[i] = b[i] + s * c[i];
        benchmark::DoNotOptimize(a.data());
        benchmark::ClobberMemory();
        const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        best = std::min(best, dt);
    }
    return cache[n] = 24.0 * (double)n / best;
}

void accel(const void *ctx, const double *x, const double *v, double t, double *a)
{
    sb_system_accel(static_cast<const sb_system *>(ctx), x, v, t, a);
}

sb_scene load(const std::string &json)
{
    sb_scene s;
    char err[512];
    if (sb_scene_parse(json.data(), json.size(), "bench", &s, err, sizeof err) != 0)
        throw std::runtime_error(err);
    return s;
}

void run_stepper(benchmark::State &state, const char *stepper_name, sb_scene scene)
{
    char err[512];
    sb_system *sys = sb_system_create(&scene, err, sizeof err);
    const sb_stepper_info *stepper = sb_stepper_find(stepper_name);
    const size_t dof = sb_system_dof(sys);
    std::vector<double> scratch(stepper->scratch_vectors * dof + 1);
    sb_dynamics dyn{};
    dyn.dof = dof;
    dyn.context = sys;
    dyn.accel = accel;
    double t = 0.0;
    const double h = 1e-3;
    for (auto _ : state) {
        stepper->step(&dyn, sb_system_positions(sys), sb_system_velocities(sys), t, h, scratch.data());
        t += h;
        benchmark::ClobberMemory();
    }
    const double n = (double)scene.particle_count;
    state.SetItemsProcessed(state.iterations() * (int64_t)scene.particle_count);
    state.counters["particle_steps_per_s"] =
        benchmark::Counter(n * (double)state.iterations(), benchmark::Counter::kIsRate);
    // The bandwidth a step would use if it moved only the state in and out.
    state.counters["state_bytes_per_s"] =
        benchmark::Counter(96.0 * n * (double)state.iterations(), benchmark::Counter::kIsRate);
    const double triad = triad_bandwidth(dof);
    state.counters["triad_bytes_per_s"] = triad;
    // state bytes moved / triad bandwidth, as a rate: the fraction of the
    // triad-allowed step rate this stepper reaches.
    state.counters["of_triad"] =
        benchmark::Counter(96.0 * n * (double)state.iterations() / triad, benchmark::Counter::kIsRate);
    if (std::string(stepper_name) == "rk4" && scene.spring_count == 0)
        state.counters["of_rk4_traffic"] =
            benchmark::Counter(936.0 * n * (double)state.iterations() / triad, benchmark::Counter::kIsRate);
    state.counters["springs"] = (double)scene.spring_count;
    sb_system_destroy(sys);
    sb_scene_free(&scene);
}

void free_particles(benchmark::State &state, const char *stepper)
{
    const long long n = state.range(0);
    // sphere_cloud gives n particles at rest; gravity makes them fall freely.
    run_stepper(state, stepper,
                load(R"({"duration": 1, "generator": "sphere_cloud", "params": {"n": )" + std::to_string(n) + "}}"));
}

void cloth(benchmark::State &state, const char *stepper)
{
    run_stepper(state, stepper,
                load(R"({"duration": 1, "generator": "cloth", "params": {"n": )" +
                     std::to_string(state.range(0)) + R"(, "k": 500, "damping": 0.05, "mass": 0.005}})"));
}

}  // namespace

#define STEPPER_BENCHMARKS(name)                                                            \
    BENCHMARK_CAPTURE(free_particles, name, #name)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMicrosecond); \
    BENCHMARK_CAPTURE(cloth, name, #name)->RangeMultiplier(2)->Range(16, 256)->Unit(benchmark::kMicrosecond);

STEPPER_BENCHMARKS(euler)
STEPPER_BENCHMARKS(midpoint)
STEPPER_BENCHMARKS(trapezoid)
STEPPER_BENCHMARKS(rk4)
STEPPER_BENCHMARKS(symplectic_euler)
STEPPER_BENCHMARKS(verlet)

BENCHMARK_MAIN();
