// Shared helpers for the tests: the core engine loaded through the plugin
// ABI exactly as the stepbench command loads it, scene files, runs.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "plugin_host.h"
#include "simulate.h"
#include "stepbench/reference.h"
#include "stepbench/scene_load.h"
}

namespace sbtest {

inline std::string scene_path(const std::string &name)
{
    return std::string(STEPBENCH_SOURCE_DIR) + "/benchmarks/scenes/" + name + ".json";
}

inline std::string test_scene_path(const std::string &name)
{
    return std::string(STEPBENCH_SOURCE_DIR) + "/tests/scenes/" + name + ".json";
}

// A loaded scene that frees itself: a shipped scene's name, or a path.
struct Scene {
    sb_scene s{};
    explicit Scene(const std::string &name)
    {
        char err[1024];
        const std::string path = name.find('/') == std::string::npos ? scene_path(name) : name;
        if (sb_scene_load(path.c_str(), &s, err, sizeof err) != 0)
            throw std::runtime_error(err);
    }
    Scene(const Scene &) = delete;
    Scene &operator=(const Scene &) = delete;
    ~Scene() { sb_scene_free(&s); }
};

// The plugins of the build directory, loaded once per test process.
inline const sb_host &host()
{
    static sb_host h = [] {
        sb_host loaded{};
        sb_host_load_dir(&loaded, STEPBENCH_PLUGIN_DIR);
        return loaded;
    }();
    return h;
}

inline const sb_engine &engine(const char *name)
{
    const sb_loaded_engine *e = sb_host_find(&host(), name);
    if (!e)
        throw std::runtime_error(std::string("engine not loaded: ") + name);
    return e->engine;
}

// A scene parsed from text; error holds the loader's message, "" on success.
struct Parsed {
    sb_scene s{};
    std::string error;
    explicit Parsed(const std::string &json, const char *label = "test.json")
    {
        char err[1024] = "";
        if (sb_scene_parse(json.data(), json.size(), label, &s, err, sizeof err) != 0)
            error = err;
    }
    Parsed(const Parsed &) = delete;
    Parsed &operator=(const Parsed &) = delete;
    ~Parsed() { sb_scene_free(&s); }
};

// One run; throws on an invalid request. check_interval (steps between the
// harness's bound checks, 0: its default) as long as the run leaves the
// engine's own checks to end a diverging run.
struct Run {
    sb_run_result r{};
    Run(const sb_scene &scene, const char *method, double dt, double duration = 0.0,
        long long samples = -1, const char *engine_name = "core",
        const std::vector<sb_option> &options = {}, long long check_interval = 0)
    {
        sb_run_config cfg = sb_run_config_default();
        if (check_interval > 0)
            cfg.check_interval = check_interval;
        cfg.dt = dt;
        cfg.duration = duration;
        cfg.samples = samples;
        cfg.options = options.data();
        cfg.option_count = options.size();
        char err[1024];
        if (sb_simulate(&engine(engine_name), method, &scene, &cfg, &r, err, sizeof err) != 0)
            throw std::runtime_error(err);
    }
    Run(const Run &) = delete;
    Run &operator=(const Run &) = delete;
    ~Run() { sb_run_result_free(&r); }

    double counter(const char *name) const
    {
        for (size_t i = 0; i < r.counter_count; ++i)
            if (std::string(r.counters[i].name) == name)
                return r.counters[i].value;
        throw std::runtime_error(std::string("no counter ") + name);
    }
};

// Largest particle position difference between two runs over all their
// samples, relative to the scene size of `a`.
inline double relative_difference(const sb_run_result &a, const sb_run_result &b, const sb_scene &s)
{
    double worst = a.sample_count == b.sample_count ? 0.0 : INFINITY;
    for (size_t k = 0; k < a.sample_count && k < b.sample_count; ++k)
        worst = std::fmax(worst, sb_max_particle_error(a.x + k * a.dof, b.x + k * b.dof, s.particle_count, s.dim));
    return worst / a.scene_size;
}

// The scene's energy at a run's last sample over its energy at the start.
inline double energy_ratio(const Run &run, const sb_scene &s)
{
    const sb_run_result &r = run.r;
    const double start = sb_scene_energy(&s, r.x, r.v);
    const double end = sb_scene_energy(&s, r.x + (r.sample_count - 1) * r.dof, r.v + (r.sample_count - 1) * r.dof);
    return end / start;
}

// Apex heights of a falling ball's contact point (centre minus radius, y of
// particle 0) in a run's samples; the starting height is not an apex.
inline std::vector<double> apex_heights(const sb_run_result &r, double radius)
{
    std::vector<double> apex;
    for (size_t k = 1; k + 1 < r.sample_count; ++k) {
        const double y0 = r.x[(k - 1) * r.dof + 1], y = r.x[k * r.dof + 1], y1 = r.x[(k + 1) * r.dof + 1];
        if (y >= y0 && y > y1 && y < r.x[1])
            apex.push_back(y - radius);
    }
    return apex;
}

}  // namespace sbtest
