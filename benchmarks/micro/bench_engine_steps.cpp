// One step of a small system through the plugin ABI, as the stepbench
// command takes it: the core's implicit Euler (Newton, tol 1e-10, and the
// one-step linearised method) against ODE's dball, whose step is a dense
// direct solve, on the shipped chain generator (k = 2000 N/m, damping
// 0.5 N s/m, 0.1 kg a particle) with 8 and 32 particles at dt = 1e-3 s.
// Issue 14's goal: the Newton step no slower than ODE's on <= 32 particles.
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>

#include "bench_host.h"

extern "C" {
#include "stepbench/scene_load.h"
}

namespace {

void chain_step(benchmark::State &state, const char *engine, const char *method)
{
    const sb_loaded_engine *e = sb_host_find(&bench_host(), engine);
    if (!e) {
        state.SkipWithError("engine not loaded");
        return;
    }
    const std::string json = R"({"duration": 1000, "gravity": [0, -9.81, 0], "generator": "chain", "params": {"n": )" +
                             std::to_string(state.range(0)) +
                             R"(, "spacing": 0.25, "k": 2000, "damping": 0.5, "mass": 0.1}})";
    sb_scene s;
    char err[512];
    if (sb_scene_parse(json.data(), json.size(), "bench", &s, err, sizeof err) != 0)
        throw std::runtime_error(err);
    sb_instance *inst = nullptr;
    if (e->engine.create(&s, method, nullptr, 0, &inst, err, sizeof err) != SB_OK) {
        state.SkipWithError(err);
        sb_scene_free(&s);
        return;
    }
    for (auto _ : state)
        if (e->engine.step(inst, 1e-3, err, sizeof err) != SB_OK) {
            state.SkipWithError(err);
            break;
        }
    state.counters["particles"] = (double)state.range(0);
    e->engine.destroy(inst);
    sb_scene_free(&s);
}

}  // namespace

#define CHAINS ->Arg(8)->Arg(32)->Unit(benchmark::kMicrosecond)
BENCHMARK_CAPTURE(chain_step, core_implicit_euler, "core", "implicit_euler") CHAINS;
BENCHMARK_CAPTURE(chain_step, core_implicit_euler_1step, "core", "implicit_euler_1step") CHAINS;
BENCHMARK_CAPTURE(chain_step, ode_dball, "ode", "dball") CHAINS;

BENCHMARK_MAIN();
