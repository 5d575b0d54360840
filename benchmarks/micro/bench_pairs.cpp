// Pair queries of the core against n: the sphere tree's build and self
// query separately, and brute force as the reference, on uniform and
// clustered sphere clouds (r = 0.5, about 4 neighbours each), with
// Google Benchmark's complexity fit and node-test counters.
#include <benchmark/benchmark.h>

#include <cmath>
#include <stdexcept>

#include "bench_capture.h"
#include <string>

extern "C" {
#include "stepbench/mesh.h"
#include "stepbench/scene_load.h"
#include "stepbench/sphere_tree.h"
}

namespace {

struct Cloud {
    sb_scene scene{};
    std::vector<double> c, r;
    Cloud(long n, bool clustered)
    {
        const std::string json = R"({"duration": 1, "generator": "sphere_cloud", "params": {"n": )" +
                                 std::to_string(n) + (clustered ? R"(, "distribution": "clustered")" : "") + "}}";
        char err[512];
        if (sb_scene_parse(json.data(), json.size(), "bench", &scene, err, sizeof err) != 0)
            throw std::runtime_error(err);
        for (size_t i = 0; i < scene.particle_count; ++i) {
            for (int d = 0; d < 3; ++d)
                c.push_back(scene.particles[i].x[d]);
            r.push_back(scene.particles[i].radius);
        }
    }
    ~Cloud() { sb_scene_free(&scene); }
};

void tree_build(benchmark::State &state, bool clustered, sb_tree_strategy strategy = SB_TREE_TOP_DOWN)
{
    Cloud cloud(state.range(0), clustered);
    for (auto _ : state) {
        sb_sphere_tree t;
        sb_sphere_tree_build_with(&t, strategy, 3, cloud.r.size(), cloud.c.data(), cloud.r.data());
        benchmark::DoNotOptimize(t.nodes);
        sb_sphere_tree_free(&t);
    }
    state.SetComplexityN(state.range(0));
}

void tree_query(benchmark::State &state, bool clustered, sb_tree_strategy strategy = SB_TREE_TOP_DOWN)
{
    Cloud cloud(state.range(0), clustered);
    sb_sphere_tree t;
    sb_sphere_tree_build_with(&t, strategy, 3, cloud.r.size(), cloud.c.data(), cloud.r.data());
    sb_pair_list pairs{};
    sb_tree_stats stats{};
    for (auto _ : state) {
        pairs.count = 0;
        stats = sb_tree_stats{};
        sb_sphere_tree_self_pairs(&t, &pairs, &stats);
    }
    state.counters["pairs"] = (double)pairs.count;
    state.counters["node_tests"] = (double)stats.node_tests;
    state.counters["exact_tests"] = (double)stats.primitive_tests;
    // what the built tree holds: nodes and boxes for each node, the packed
    // primitives and the order (the build's temporary records, 40 bytes a
    // sphere, are freed before it returns; the pair list is the caller's)
    state.counters["nodes"] = (double)t.node_count;
    state.counters["tree_MB"] =
        ((double)t.node_count * (sizeof(sb_tree_node) + 6 * sizeof(double)) +
         (double)t.n * (4 * sizeof(double) + sizeof(uint32_t))) / 1e6;
    state.SetComplexityN(state.range(0));
    sb_pair_list_free(&pairs);
    sb_sphere_tree_free(&t);
}

void brute(benchmark::State &state)
{
    Cloud cloud(state.range(0), false);
    sb_pair_list pairs{};
    for (auto _ : state) {
        pairs.count = 0;
        sb_brute_force_pairs(3, cloud.r.size(), cloud.c.data(), cloud.r.data(), &pairs, nullptr);
    }
    state.counters["pairs"] = (double)pairs.count;
    state.SetComplexityN(state.range(0));
    sb_pair_list_free(&pairs);
}

// Mesh against mesh: a 64 x 32 UV sphere (3968 triangles) and a 96 x 48
// torus (9216) at centre distances range(0) / 100 m, trees built once.
void mesh_query(benchmark::State &state)
{
    sb_mesh a, b;
    sb_mesh_uv_sphere(&a, 1.0, 64, 32);
    sb_mesh_torus(&b, 1.0, 0.3, 96, 48);
    const double move[3] = {(double)state.range(0) / 100.0, 0.0, 0.0};
    sb_mesh_transform(&b, 0.3, move);
    sb_mesh_tree ta, tb;
    sb_mesh_tree_build(&ta, &a);
    sb_mesh_tree_build(&tb, &b);
    sb_pair_list pairs{};
    double tests = 0;
    for (auto _ : state)
        sb_mesh_intersections(&ta, &tb, &pairs, &tests);
    state.counters["triangle_pairs"] = (double)pairs.count;
    state.counters["exact_tests"] = tests;
    sb_pair_list_free(&pairs);
    sb_mesh_tree_free(&ta), sb_mesh_tree_free(&tb);
    sb_mesh_free(&a), sb_mesh_free(&b);
}

}  // namespace

BENCHMARK(mesh_query)->Arg(50)->Arg(100)->Arg(150)->Arg(205)->Arg(300)->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(tree_build, uniform, false)->RangeMultiplier(10)->Range(1000, 1000000)->Complexity(benchmark::oNLogN)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tree_query, uniform, false)->RangeMultiplier(10)->Range(1000, 1000000)->Complexity()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tree_build, clustered, true)->RangeMultiplier(10)->Range(1000, 1000000)->Complexity(benchmark::oNLogN)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tree_query, clustered, true)->RangeMultiplier(10)->Range(1000, 1000000)->Complexity()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tree_build, uniform_bottom_up, false, SB_TREE_BOTTOM_UP)->RangeMultiplier(10)->Range(1000, 1000000)->Complexity(benchmark::oNLogN)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tree_query, uniform_bottom_up, false, SB_TREE_BOTTOM_UP)->RangeMultiplier(10)->Range(1000, 1000000)->Complexity()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tree_build, uniform_incremental, false, SB_TREE_INCREMENTAL)->RangeMultiplier(10)->Range(1000, 100000)->Complexity(benchmark::oNLogN)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tree_query, uniform_incremental, false, SB_TREE_INCREMENTAL)->RangeMultiplier(10)->Range(1000, 100000)->Complexity()->Unit(benchmark::kMillisecond);
BENCHMARK(brute)->RangeMultiplier(10)->Range(1000, 10000)->Complexity(benchmark::oNSquared)->Unit(benchmark::kMillisecond);

namespace {

// Issue 14's exponent from this run: the least-squares slope of log(build +
// query time) against log n over the sizes run (1e3 to 1e6), per set.
void print_exponents(const CapturingReporter &runs)
{
    for (const char *set : {"uniform", "clustered"}) {
        std::vector<double> x, y;
        for (long n = 1000; n <= 1000000; n *= 10) {
            const auto b = runs.runs.find("tree_build/" + std::string(set) + "/" + std::to_string(n));
            const auto q = runs.runs.find("tree_query/" + std::string(set) + "/" + std::to_string(n));
            if (b == runs.runs.end() || q == runs.runs.end())
                continue;
            x.push_back(std::log((double)n));
            y.push_back(std::log(b->second.GetAdjustedRealTime() + q->second.GetAdjustedRealTime()));
        }
        if (x.size() < 2)
            continue;
        double mx = 0, my = 0, sxy = 0, sxx = 0;
        for (size_t k = 0; k < x.size(); ++k)
            mx += x[k] / (double)x.size(), my += y[k] / (double)x.size();
        for (size_t k = 0; k < x.size(); ++k)
            sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx);
        const double slope = sxy / sxx;
        std::printf("issue 14, sphere tree %s: build + query grows as n^%.3f over %zu sizes (goal <= 1.15: %s)\n", set,
                    slope, x.size(), slope <= 1.15 ? "met" : "not met");
    }
}

}  // namespace

int main(int argc, char **argv) { return run_and_summarise(argc, argv, print_exponents); }
