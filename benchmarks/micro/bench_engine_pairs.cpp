// Pair queries of every engine and method, through the plugin ABI as the
// stepbench command runs them: build and query time per run (counters
// build_ms and query_ms, from the engine's own timing) against n, on
// uniform sphere clouds (r = 0.5 m, about 4 neighbours; 2-D for Box2D) and,
// for the fast methods, clustered ones and a million spheres.
// Methods too slow or too large for a size are left out at that size:
// brute force above 1e4, ODE simple and quadtree above 1e4, Bullet's axis
// sweep above 1e4 (its insertion is quadratic), ODE hash above its bitmap.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "bench_capture.h"
#include "bench_host.h"

extern "C" {
#include "stepbench/scene_load.h"
}

namespace {

struct Cloud {
    int dim;
    std::vector<double> c, r;
};

const Cloud &cloud(long n, int dim, bool clustered)
{
    static std::map<std::tuple<long, int, bool>, Cloud> cache;
    auto it = cache.find({n, dim, clustered});
    if (it != cache.end())
        return it->second;
    const std::string json = "{\"dim\": " + std::to_string(dim) +
                             R"(, "duration": 1, "generator": "sphere_cloud", "params": {"n": )" + std::to_string(n) +
                             (clustered ? R"(, "distribution": "clustered")" : "") + "}}";
    sb_scene s;
    char err[512];
    if (sb_scene_parse(json.data(), json.size(), "bench", &s, err, sizeof err) != 0)
        throw std::runtime_error(err);
    Cloud c{dim, {}, {}};
    for (size_t i = 0; i < s.particle_count; ++i) {
        for (int d = 0; d < dim; ++d)
            c.c.push_back(s.particles[i].x[d]);
        c.r.push_back(s.particles[i].radius);
    }
    sb_scene_free(&s);
    return cache[{n, dim, clustered}] = c;
}

void pairs(benchmark::State &state, const char *engine, const char *method, int dim, bool clustered = false)
{
    const sb_loaded_engine *e = sb_host_find(&bench_host(), engine);
    if (!e || !e->engine.pairs) {
        state.SkipWithError("engine not loaded");
        return;
    }
    const Cloud &c = cloud(state.range(0), dim, clustered);
    sb_pair_output out = sb_host_pair_output();
    double build = 0, query = 0;
    char err[256];
    for (auto _ : state) {
        out.count = 0;
        if (e->engine.pairs(method, c.r.size(), dim, c.c.data(), c.r.data(), &out, err, sizeof err) != SB_OK) {
            state.SkipWithError(err);
            break;
        }
        build += (double)out.build_ns;
        query += (double)out.query_ns;
    }
    const double runs = (double)state.iterations();
    state.counters["build_ms"] = build / runs / 1e6;
    state.counters["query_ms"] = query / runs / 1e6;
    state.counters["pairs"] = (double)out.count;
    state.SetComplexityN(state.range(0));
    std::free(out.pairs);
}

}  // namespace

#define UP_TO(limit) ->RangeMultiplier(10)->Range(1000, limit)->Complexity()->Unit(benchmark::kMillisecond)

BENCHMARK_CAPTURE(pairs, core_sphere_tree, "core", "sphere_tree", 3) UP_TO(100000);
BENCHMARK_CAPTURE(pairs, core_brute, "core", "brute", 3) UP_TO(10000);
BENCHMARK_CAPTURE(pairs, bullet_dbvt, "bullet", "dbvt", 3) UP_TO(100000);
BENCHMARK_CAPTURE(pairs, bullet_dbvt_optimized, "bullet", "dbvt_optimized", 3) UP_TO(100000);
BENCHMARK_CAPTURE(pairs, bullet_dbvt_broadphase, "bullet", "dbvt_broadphase", 3) UP_TO(100000);
BENCHMARK_CAPTURE(pairs, bullet_axis_sweep, "bullet", "axis_sweep", 3) UP_TO(10000);
BENCHMARK_CAPTURE(pairs, ode_simple, "ode", "simple", 3) UP_TO(10000);
BENCHMARK_CAPTURE(pairs, ode_hash, "ode", "hash", 3) UP_TO(100000);
BENCHMARK_CAPTURE(pairs, ode_sap, "ode", "sap", 3) UP_TO(100000);
BENCHMARK_CAPTURE(pairs, ode_quadtree, "ode", "quadtree", 3) UP_TO(10000);
BENCHMARK_CAPTURE(pairs, fcl_dynamic_aabb_tree, "fcl", "dynamic_aabb_tree", 3) UP_TO(100000);
BENCHMARK_CAPTURE(pairs, fcl_ssap, "fcl", "ssap", 3) UP_TO(100000);
BENCHMARK_CAPTURE(pairs, fcl_spatial_hashing, "fcl", "spatial_hashing", 3) UP_TO(100000);
BENCHMARK_CAPTURE(pairs, box2d_dynamic_tree_2d, "box2d", "dynamic_tree", 2) UP_TO(100000);
BENCHMARK_CAPTURE(pairs, core_sphere_tree_2d, "core", "sphere_tree", 2) UP_TO(100000);

// The goal's sets (issue 14): uniform and clustered at 1e5 and 1e6, the core
// against the fastest peers of the uniform runs above.
#define GOAL ->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(3)
BENCHMARK_CAPTURE(pairs, goal_core_sphere_tree_uniform, "core", "sphere_tree", 3, false) GOAL;
BENCHMARK_CAPTURE(pairs, goal_bullet_dbvt_uniform, "bullet", "dbvt", 3, false) GOAL;
BENCHMARK_CAPTURE(pairs, goal_fcl_dynamic_aabb_tree_uniform, "fcl", "dynamic_aabb_tree", 3, false) GOAL;
BENCHMARK_CAPTURE(pairs, goal_core_sphere_tree_clustered, "core", "sphere_tree", 3, true) GOAL;
BENCHMARK_CAPTURE(pairs, goal_bullet_dbvt_clustered, "bullet", "dbvt", 3, true) GOAL;
BENCHMARK_CAPTURE(pairs, goal_fcl_dynamic_aabb_tree_clustered, "fcl", "dynamic_aabb_tree", 3, true) GOAL;
BENCHMARK_CAPTURE(pairs, goal_core_sphere_tree_2d_uniform, "core", "sphere_tree", 2, false) GOAL;
BENCHMARK_CAPTURE(pairs, goal_box2d_dynamic_tree_2d_uniform, "box2d", "dynamic_tree", 2, false) GOAL;

namespace {

// Issue 14's ratios from the goal set of this run: the core's build + query
// and query alone over the best peer's (least build + query, least query)
// at each size and distribution; printed only for sets that ran.
void print_goal_ratios(const CapturingReporter &runs)
{
    struct Set {
        const char *label, *core;
        std::vector<const char *> peers;
    };
    const std::vector<Set> sets = {
        {"uniform 3-D", "goal_core_sphere_tree_uniform", {"goal_bullet_dbvt_uniform", "goal_fcl_dynamic_aabb_tree_uniform"}},
        {"clustered 3-D", "goal_core_sphere_tree_clustered",
         {"goal_bullet_dbvt_clustered", "goal_fcl_dynamic_aabb_tree_clustered"}},
        {"uniform 2-D", "goal_core_sphere_tree_2d_uniform", {"goal_box2d_dynamic_tree_2d_uniform"}}};
    for (const Set &set : sets)
        for (const char *n : {"100000", "1000000"}) {
            const auto *core = runs.find(std::string("pairs/") + set.core + "/" + n + "/");
            if (!core)
                continue;
            const double core_total = CapturingReporter::counter(*core, "build_ms") +
                                      CapturingReporter::counter(*core, "query_ms");
            const double core_query = CapturingReporter::counter(*core, "query_ms");
            std::string best, best_query;
            double best_total = 0.0, least_query = 0.0;
            for (const char *peer : set.peers) {
                const auto *p = runs.find(std::string("pairs/") + peer + "/" + n + "/");
                if (!p)
                    continue;
                const double total = CapturingReporter::counter(*p, "build_ms") + CapturingReporter::counter(*p, "query_ms");
                const double query = CapturingReporter::counter(*p, "query_ms");
                if (best.empty() || total < best_total)
                    best = peer, best_total = total;
                if (best_query.empty() || query < least_query)
                    best_query = peer, least_query = query;
            }
            if (best.empty())
                continue;
            std::printf("issue 14, %s n=%s: core build+query %.1f ms / best peer %s %.1f ms = %.2f (goal <= 0.5: %s); "
                        "query %.1f / %s %.1f = %.2f (%s)\n",
                        set.label, n, core_total, best.c_str() + 5, best_total, core_total / best_total,
                        core_total <= 0.5 * best_total ? "met" : "not met", core_query, best_query.c_str() + 5,
                        least_query, core_query / least_query, core_query <= 0.5 * least_query ? "met" : "not met");
        }
}

}  // namespace

int main(int argc, char **argv) { return run_and_summarise(argc, argv, print_goal_ratios); }
