// The converged rk4 reference (DESIGN.md §6) for scenes without a closed
// form: it agrees with a closed form where one exists, comparisons at any
// dt are exact, methods show their orders against it, and the cache is
// keyed by content, reused, and rebuilt when damaged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "support.h"

extern "C" {
#include "converged_reference.h"
}

namespace fs = std::filesystem;
using sbtest::engine;
using sbtest::Scene;

namespace {

// A reference table that frees itself.
struct Table {
    sb_converged_reference r{};
    int rc;
    std::string error;
    Table(const sb_scene &s, const char *cache_dir)
    {
        char err[512] = "";
        rc = sb_converged_reference_get(&engine("core"), &s, cache_dir, &r, err, sizeof err);
        error = err;
    }
    Table(const Table &) = delete;
    Table &operator=(const Table &) = delete;
    ~Table() { sb_converged_reference_free(&r); }
};

struct Errors {
    double max_pos = 0.0, rms_pos = 0.0;
    size_t times = 0;
};

Errors compare(const Table &t, const sb_scene &s, const char *engine_name, const char *method, double dt)
{
    Errors e;
    char err[512] = "";
    EXPECT_EQ(sb_converged_reference_compare(&t.r, &engine("core"), &engine(engine_name), method, nullptr, 0, &s, dt,
                                             &e.max_pos, &e.rms_pos, &e.times, err, sizeof err),
              0)
        << err;
    return e;
}

std::string slurp(const fs::path &p)
{
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

fs::path scratch(const char *name)
{
    const fs::path d = fs::temp_directory_path() / (std::string("stepbench_ref_") + name + "_" + std::to_string(getpid()));
    fs::remove_all(d);
    return d;
}

}  // namespace

TEST(ConvergedReference, AgreesWithTheClosedForm)
{
    Scene sc("damped_oscillator");
    Table t(sc.s, nullptr);
    ASSERT_EQ(t.rc, 0) << t.error;
    EXPECT_LT(t.r.change, t.r.tolerance);
    sb_reference ref;
    ASSERT_NE(sb_reference_detect(&sc.s, &ref, nullptr, 0), SB_FORM_NONE);
    std::vector<double> x(t.r.dof), v(t.r.dof);
    double worst = 0.0;
    for (size_t j = 0; j <= SB_REFERENCE_INTERVALS; ++j) {
        sb_reference_eval(&ref, sc.s.duration * (double)j / SB_REFERENCE_INTERVALS, x.data(), v.data());
        worst = std::max(worst, sb_max_particle_error(t.r.x + j * t.r.dof, x.data(), sc.s.particle_count, sc.s.dim));
    }
    // rk4's error is about 1/15 of the last halving's change.
    EXPECT_LT(worst, t.r.tolerance) << "table dt " << t.r.dt;
}

TEST(ConvergedReference, ComparisonOffTheTableTimesEqualsTheClosedForm)
{
    // 1777 steps: no table time but the ends falls on a step, so every
    // comparison carries the table forward by a fraction of a step.
    Scene sc("damped_oscillator");
    const double dt = sc.s.duration / 1777.0;
    Table t(sc.s, nullptr);
    ASSERT_EQ(t.rc, 0) << t.error;
    const Errors e = compare(t, sc.s, "core", "symplectic_euler", dt);
    EXPECT_EQ(e.times, SB_REFERENCE_INTERVALS + 1u);

    // The same errors from the closed form at the same steps.
    std::vector<int64_t> steps;
    for (size_t j = 0; j <= SB_REFERENCE_INTERVALS; ++j)
        steps.push_back((int64_t)std::ceil(sc.s.duration * (double)j / SB_REFERENCE_INTERVALS / dt - 1e-9));
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = dt;
    cfg.sample_steps = steps.data();
    cfg.sample_step_count = steps.size();
    sb_run_result r;
    char err[256];
    ASSERT_EQ(sb_simulate(&engine("core"), "symplectic_euler", &sc.s, &cfg, &r, err, sizeof err), 0) << err;
    ASSERT_EQ(r.sample_count, steps.size());
    sb_reference ref;
    sb_reference_detect(&sc.s, &ref, nullptr, 0);
    std::vector<double> x(r.dof), v(r.dof);
    double worst = 0.0;
    for (size_t k = 0; k < r.sample_count; ++k) {
        EXPECT_DOUBLE_EQ(r.t[k], (double)steps[k] * dt);
        sb_reference_eval(&ref, r.t[k], x.data(), v.data());
        worst = std::max(worst, sb_max_particle_error(r.x + k * r.dof, x.data(), sc.s.particle_count, sc.s.dim));
    }
    sb_run_result_free(&r);
    EXPECT_GT(worst, 1e-4);  // a real error to compare, not round-off
    EXPECT_NEAR(e.max_pos, worst, 10.0 * t.r.tolerance);
}

TEST(ConvergedReference, MethodsShowTheirOrdersOnAChain)
{
    // chain: eight particles on soft damped springs swinging from a pin;
    // no closed form. Orders from two step sizes, against the table.
    Scene sc("chain");
    sb_reference ref;
    ASSERT_EQ(sb_reference_detect(&sc.s, &ref, nullptr, 0), SB_FORM_NONE);
    Table t(sc.s, nullptr);
    ASSERT_EQ(t.rc, 0) << t.error;
    const struct {
        const char *engine, *method;
        double order;
    } expected[] = {{"core", "rk4", 4.0}, {"core", "verlet", 2.0}, {"core", "symplectic_euler", 1.0},
                    {"core", "bdf2", 2.0}, {"ode", "forces", 1.0}, {"bullet", "forces", 1.0}};
    for (const auto &m : expected) {
        if (!sb_host_find(&sbtest::host(), m.engine))
            GTEST_FAIL() << "engine " << m.engine << " not built";
        const Errors coarse = compare(t, sc.s, m.engine, m.method, 0.001);
        const Errors fine = compare(t, sc.s, m.engine, m.method, 0.0005);
        const double order = std::log2(coarse.max_pos / fine.max_pos);
        EXPECT_NEAR(order, m.order, 0.15) << m.engine << " " << m.method << ": " << coarse.max_pos << " -> "
                                          << fine.max_pos;
    }
}

TEST(ConvergedReference, ContentHashFollowsWhatIsSimulated)
{
    Scene a("chain"), b("chain");
    EXPECT_EQ(sb_scene_content_hash(&a.s), sb_scene_content_hash(&b.s));
    const char *own_name = b.s.name;  // the name is not simulated
    b.s.name = "another name";
    EXPECT_EQ(sb_scene_content_hash(&a.s), sb_scene_content_hash(&b.s));
    b.s.name = own_name;
    b.s.samples = 7;  // nor is the output sampling
    EXPECT_EQ(sb_scene_content_hash(&a.s), sb_scene_content_hash(&b.s));
    Scene c("chain");
    c.s.springs[3].k = std::nextafter(c.s.springs[3].k, 1e300);
    EXPECT_NE(sb_scene_content_hash(&a.s), sb_scene_content_hash(&c.s));
    Scene d("chain");
    d.s.particles[7].v[2] = 1e-300;
    EXPECT_NE(sb_scene_content_hash(&a.s), sb_scene_content_hash(&d.s));
}

TEST(ConvergedReference, CacheIsReusedAndRebuiltWhenDamaged)
{
    const fs::path dir = scratch("cache");
    Scene sc("chain_2d");
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.json", (unsigned long long)sb_scene_content_hash(&sc.s));
    const fs::path file = dir / "nested" / name;
    const std::string cache = (dir / "nested").string();

    Table first(sc.s, cache.c_str());
    ASSERT_EQ(first.rc, 0) << first.error;
    EXPECT_EQ(first.r.cached, 0);
    ASSERT_TRUE(fs::exists(file));

    Table second(sc.s, cache.c_str());
    ASSERT_EQ(second.rc, 0) << second.error;
    EXPECT_EQ(second.r.cached, 1);
    EXPECT_EQ(second.r.dt, first.r.dt);
    EXPECT_EQ(second.r.steps, first.r.steps);
    const size_t n = (SB_REFERENCE_INTERVALS + 1) * first.r.dof;
    for (size_t i = 0; i < n; ++i) {
        ASSERT_EQ(second.r.x[i], first.r.x[i]) << i;  // 17 digits round-trip exactly
        ASSERT_EQ(second.r.v[i], first.r.v[i]) << i;
    }

    // Half a file (a crash mid-write elsewhere) is not trusted.
    const std::string text = slurp(file);
    std::ofstream(file, std::ios::trunc) << text.substr(0, text.size() / 2);
    Table third(sc.s, cache.c_str());
    ASSERT_EQ(third.rc, 0) << third.error;
    EXPECT_EQ(third.r.cached, 0);
    EXPECT_EQ(third.r.x[n - 1], first.r.x[n - 1]);
    fs::remove_all(dir);
}

TEST(ConvergedReference, ScenesThatDoNotConvergeSaySoAndTheAnswerIsCached)
{
    // Spheres raining into a box collide many times: the trajectory is not
    // smooth in dt, and halving the step never settles it.
    const fs::path dir = scratch("fail");
    Scene sc("sphere_rain");
    Table first(sc.s, dir.string().c_str());
    ASSERT_NE(first.rc, 0);
    EXPECT_EQ(first.error.rfind("core rk4 stopped converging: halving dt to ", 0), 0u) << first.error;
    EXPECT_NE(first.error.find("(1e-10 of the scene size)"), std::string::npos) << first.error;
    Table second(sc.s, dir.string().c_str());
    ASSERT_NE(second.rc, 0);
    EXPECT_EQ(second.error, first.error);
    EXPECT_EQ(second.r.cached, 1);
    fs::remove_all(dir);
}
