// One step of a small system through the plugin ABI, as the stepbench
// command takes it: the core's implicit Euler (Newton, tol 1e-10, and the
// one-step linearised method) against ODE's dball, whose step is a dense
// direct solve, on the shipped chain generator (k = 2000 N/m, damping
// 0.5 N s/m, 0.1 kg a particle) with 8 and 32 particles at dt = 1e-3 s,
// swinging from the start (restarted every 2 s of motion).
// Issue 14's goal: the Newton step no slower than ODE's on <= 32 particles;
// also at Newton tol 1e-6, where one correction usually suffices.
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>

#include "bench_capture.h"
#include "bench_host.h"

extern "C" {
#include "stepbench/scene_load.h"
}

namespace {

void chain_step(benchmark::State &state, const char *engine, const char *method, const char *tol = nullptr)
{
    const sb_option option = {"tol", tol};
    const sb_option *options = tol ? &option : nullptr;
    const size_t option_count = tol ? 1 : 0;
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
    if (e->engine.create(&s, method, options, option_count, &inst, err, sizeof err) != SB_OK) {
        state.SkipWithError(err);
        sb_scene_free(&s);
        return;
    }
    long step = 0;
    for (auto _ : state) {
        if (++step % 2000 == 0) {
            /* the chain swings for 2 s from its start, then starts again: the
             * damped chain would otherwise come to rest, where any warm start
             * is exact and the timing flatters Newton */
            state.PauseTiming();
            e->engine.destroy(inst);
            e->engine.create(&s, method, options, option_count, &inst, err, sizeof err);
            state.ResumeTiming();
        }
        if (e->engine.step(inst, 1e-3, err, sizeof err) != SB_OK) {
            state.SkipWithError(err);
            break;
        }
    }
    state.counters["particles"] = (double)state.range(0);
    if (e->engine.counters) {
        sb_counter c[16];
        const size_t count = e->engine.counters(inst, c, 16);
        for (size_t k = 0; k < count && k < 16; ++k)
            if (std::string(c[k].name) == "newton_iters")
                state.counters["newton_per_step"] = c[k].value / (double)(step % 2000 ? step % 2000 : 2000);
    }
    e->engine.destroy(inst);
    sb_scene_free(&s);
}

}  // namespace

#define CHAINS ->Arg(8)->Arg(32)->Unit(benchmark::kMicrosecond)
BENCHMARK_CAPTURE(chain_step, core_implicit_euler, "core", "implicit_euler") CHAINS;
BENCHMARK_CAPTURE(chain_step, core_implicit_euler_tol1e-6, "core", "implicit_euler", "1e-6") CHAINS;
BENCHMARK_CAPTURE(chain_step, core_implicit_euler_1step, "core", "implicit_euler_1step") CHAINS;
BENCHMARK_CAPTURE(chain_step, ode_dball, "ode", "dball") CHAINS;

namespace {

// Issue 14's ratio from this run: each core method's CPU time a step over
// ODE dball's, per chain size.
void print_ratios(const CapturingReporter &runs)
{
    for (const char *n : {"8", "32"}) {
        const auto *ode = runs.find(std::string("chain_step/ode_dball/") + n);
        if (!ode)
            continue;
        for (const char *core : {"core_implicit_euler/", "core_implicit_euler_tol1e-6/", "core_implicit_euler_1step/"}) {
            const auto *c = runs.find(std::string("chain_step/") + core + n);
            if (!c)
                continue;
            const double ratio = c->GetAdjustedCPUTime() / ode->GetAdjustedCPUTime();
            std::printf("issue 14, %s particles: %.*s %.2f us / ode_dball %.2f us = %.2f (goal <= 1: %s)\n", n,
                        (int)std::string(core).size() - 1, core, c->GetAdjustedCPUTime(), ode->GetAdjustedCPUTime(),
                        ratio, ratio <= 1.0 ? "met" : "not met");
        }
    }
}

}  // namespace

int main(int argc, char **argv) { return run_and_summarise(argc, argv, print_ratios); }
