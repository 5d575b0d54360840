// The stepbench command, run as a user runs it: its JSON parsed field by
// field, and every bad input answered with its exact one-line error, a
// non-zero exit status and no output file.
#include <gtest/gtest.h>

#include <jansson.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <map>
#include <set>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"

using namespace clitest;

namespace {

const std::string kScenes = std::string(STEPBENCH_SOURCE_DIR) + "/benchmarks/scenes/";
const std::string kParticle = R"("particles": [{"x": [0, 0, 0]}])";

}  // namespace

TEST_F(Cli, SimulatePrintsTheDocumentedJson)
{
    const Result r = run({"simulate", kScenes + "spring_oscillator.json", "--engine", "core",
                          "--method", "rk4", "--dt", "1e-3"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    json_t *j = parse(r.out);
    ASSERT_NE(j, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(j, "scene")), "spring_oscillator");
    EXPECT_STREQ(json_string_value(json_object_get(j, "engine")), "core");
    EXPECT_STREQ(json_string_value(json_object_get(j, "engine_version")), STEPBENCH_VERSION);
    EXPECT_STREQ(json_string_value(json_object_get(j, "precision")), "double");
    EXPECT_STREQ(json_string_value(json_object_get(j, "method")), "rk4");
    EXPECT_EQ(json_real_value(json_object_get(j, "dt")), 1e-3);
    EXPECT_EQ(json_integer_value(json_object_get(j, "steps")), 10000);
    EXPECT_STREQ(json_string_value(json_object_get(j, "status")), "ok");
    EXPECT_STREQ(json_string_value(json_object_get(j, "status_detail")), "");
    EXPECT_TRUE(json_is_integer(json_object_get(j, "setup_ns")));
    EXPECT_GT(json_integer_value(json_object_get(j, "wall_ns")), 0);
    json_t *samples = json_object_get(j, "samples");
    ASSERT_EQ(json_array_size(samples), 201u);
    for (size_t s = 0; s < 201; ++s) {
        json_t *sample = json_array_get(samples, s);
        // sample s is at step 50 s, t = 50 s * dt
        EXPECT_DOUBLE_EQ(json_number_value(json_object_get(sample, "t")), 50.0 * (double)s * 1e-3);
        for (const char *key : {"x", "v"}) {
            json_t *a = json_object_get(sample, key);
            ASSERT_EQ(json_array_size(a), 2u);
            for (size_t i = 0; i < 2; ++i)
                EXPECT_EQ(json_array_size(json_array_get(a, i)), 3u);
        }
    }
    // the pinned anchor stays at the origin; the particle starts at 1.1
    json_t *first = json_array_get(samples, 0);
    EXPECT_EQ(json_number_value(json_array_get(json_array_get(json_object_get(first, "x"), 1), 0)), 1.1);
    json_t *err = json_object_get(j, "error");
    ASSERT_TRUE(json_is_object(err));
    EXPECT_LT(json_number_value(json_object_get(err, "max_pos")), 1e-9);  // the issue's bound
    EXPECT_GT(json_number_value(json_object_get(err, "max_pos")), 0.0);
    EXPECT_LE(json_number_value(json_object_get(err, "rms_pos")), json_number_value(json_object_get(err, "max_pos")));
    EXPECT_TRUE(json_is_number(json_object_get(err, "energy_drift")));
    json_decref(j);
}

TEST_F(Cli, SamplesZeroAndOutFile)
{
    const std::string out = (dir / "result.json").string();
    const Result r = run({"simulate", kScenes + "free_fall.json", "--method", "euler", "--dt", "0.01",
                          "--samples", "0", "--out", out});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, "");
    json_t *j = parse(slurp(out));
    ASSERT_NE(j, nullptr);
    EXPECT_EQ(json_array_size(json_object_get(j, "samples")), 0u);
    EXPECT_EQ(json_integer_value(json_object_get(j, "steps")), 100);
    // error at the final state: forward Euler from rest errs by g h t / 2 ...
    // no: it lags one step behind symplectic Euler, y_n = y0 - g h^2 n(n-1)/2,
    // so the error is g h t / 2 as well, opposite in sign.
    EXPECT_NEAR(json_number_value(json_object_get(json_object_get(j, "error"), "max_pos")),
                9.81 * 0.01 * 1.0 / 2.0, 1e-12);
    json_decref(j);
    EXPECT_EQ(leftovers("result.json").size(), 0u);  // no temporary file left
}

TEST_F(Cli, UnstableRunEndsCleanlyAtTheExactStep)
{
    // RK4 on the stiff chain at dt = 0.01: h w ~ 450 for the 1e8 N/m link.
    // No closed form: it is unstable when a particle leaves 10 x the
    // scene's free-flight size (the 0.9 m chain, hung at rest) from its
    // start, long before the state overflows; the step is the first one.
    const Result r = run({"simulate", kScenes + "stiff_chain.json", "--method", "rk4", "--dt", "0.01"});
    ASSERT_EQ(r.status, 0) << r.err;
    json_t *j = parse(r.out);
    ASSERT_NE(j, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(j, "status")), "unstable");
    const long long taken = json_integer_value(json_object_get(j, "steps_taken"));
    EXPECT_GT(taken, 0);
    EXPECT_LT(taken, 200);
    const std::string detail = json_string_value(json_object_get(j, "status_detail"));
    char tail[128];
    std::snprintf(tail, sizeof tail, " m), at step %lld (t = %.9g s)", taken, (double)taken * 0.01);
    EXPECT_EQ(detail.rfind("particle ", 0), 0u) << detail;
    // the free-flight size: the 0.9 m horizontal chain and its free fall over
    // the scene's 2 s, g t^2 / 2 = 19.62 m: the diagonal, 19.6 m
    EXPECT_NE(detail.find(" m from its start, beyond 10 x the scene's free-flight size (19.6"), std::string::npos)
        << detail;
    EXPECT_EQ(detail.substr(detail.size() - std::strlen(tail)), tail) << detail;
    json_t *samples = json_object_get(j, "samples");
    ASSERT_GE(json_array_size(samples), 1u);  // the samples before it are kept
    for (size_t s = 0; s < json_array_size(samples); ++s)
        EXPECT_LT(json_number_value(json_object_get(json_array_get(samples, s), "t")), taken * 0.01);
    json_decref(j);
}

TEST_F(Cli, UnstableRunSaysSo)
{
    // Forward Euler on drag decay (k = 1/s) is unstable for dt > 2 s.
    const Result r = run({"simulate", kScenes + "drag_decay.json", "--method", "euler", "--dt", "2.5",
                          "--duration", "5000"});
    ASSERT_EQ(r.status, 0) << r.err;
    json_t *j = parse(r.out);
    ASSERT_NE(j, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(j, "status")), "unstable");
    EXPECT_NE(std::string(json_string_value(json_object_get(j, "status_detail")))
                  .find("exceeds 10 x the scene size (1 m) at step"),
              std::string::npos);
    json_decref(j);
}

TEST_F(Cli, BadScenesAreRejectedWithTheirPath)
{
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, 0, 0], "vx": 1}]})",
                    ": particles[0].vx: unknown field; expected one of x, v, mass, radius, fixed");
    expect_rejected(R"({"duration": 1, "colour": "red", )" + kParticle + "}",
                    ": colour: unknown field; expected one of name, dim, gravity, duration, samples, "
                    "particles, springs, bodies, joints, drag, colliders, contact, reference, generator, params");
    expect_rejected(R"({"duration": "10", )" + kParticle + "}",
                    ": duration: expected a number > 0, got a string");
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, "a", 0]}]})",
                    ": particles[0].x[1]: expected a finite number, got a string");
    expect_rejected(R"({"duration": 1, "particles": {"x": [0, 0, 0]}})",
                    ": particles: expected an array, got an object");
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, 0, 0], "fixed": 1}]})",
                    ": particles[0].fixed: expected true or false, got an integer");
    expect_rejected(R"({"duration": 1e999, )" + kParticle + "}",
                    ":1:18: invalid JSON: number out of range (numbers must be finite doubles)");
    expect_rejected(R"({"duration": NaN, )" + kParticle + "}",
                    ":1:16: invalid JSON: NaN and Infinity are not numbers in JSON (numbers must be finite)");
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, 0, 0], "mass": 0}]})",
                    ": particles[0].mass: expected a number > 0, got 0");
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, 0, 0], "mass": -2.5}]})",
                    ": particles[0].mass: expected a number > 0, got -2.5");
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, 0, 0]}, {"x": [1, 0, 0]}],
                        "springs": [{"a": 0, "b": 1, "k": 1}, {"a": 0, "b": 5, "k": 1}]})",
                    ": springs[1].b: expected a particle index in [0, 1], got 5");
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, 0, 0]}, {"x": [1, 0, 0]}],
                        "springs": [{"a": -1, "b": 1, "k": 1}]})",
                    ": springs[0].a: expected a particle index in [0, 1], got -1");
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, 0, 0]}, {"x": [1, 0, 0]}],
                        "springs": [{"a": 1, "b": 1, "k": 1}]})",
                    ": springs[0].b: expected a particle other than a (1), got 1");
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, 0, 0]}, {"x": [1, 0, 0]}],
                        "springs": [{"a": 0, "b": 1, "k": -3}]})",
                    ": springs[0].k: expected a number >= 0, got -3");
    expect_rejected(R"({"dim": 4, "duration": 1, )" + kParticle + "}", ": dim: expected 2 or 3, got 4");
    expect_rejected(R"({"dim": 2.5, "duration": 1, )" + kParticle + "}",
                    ": dim: expected 2 or 3, got a number");
    expect_rejected(R"({"dim": 2, "duration": 1, "particles": [{"x": [0, 0, 1]}]})",
                    ": particles[0].x[2]: a 2-D scene needs z = 0, got 1");
    expect_rejected(R"({"dim": 2, "duration": 1, "particles": [{"x": [0, 0], "v": [1, 2, 3, 4]}]})",
                    ": particles[0].v: expected an array of 2 numbers, got an array of 4");
    expect_rejected(R"({"duration": 0, )" + kParticle + "}", ": duration: expected a number > 0, got 0");
    expect_rejected(R"({"duration": -1, )" + kParticle + "}", ": duration: expected a number > 0, got -1");
    expect_rejected(R"({)" + kParticle + "}", ": duration: missing; expected a number > 0");
    expect_rejected(R"({"duration": 1, "samples": -1, )" + kParticle + "}",
                    ": samples: expected an integer in [0, 100000000], got -1");
    expect_rejected(R"({"duration": 1, "samples": 1, )" + kParticle + "}",
                    ": samples: expected 0 (no samples) or at least 2 (both ends included), got 1");
    expect_rejected(R"({"duration": 1, "particles": []})",
                    ": particles: expected at least one particle, got an empty array");
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, 0, 0]}], "duration": 2})",
                    ":1:59: invalid JSON: duplicate object key near '\"duration\"'");
    expect_rejected(R"({"duration": 1, "particles": [{"x": [0, 0, 0]}],)",
                    ":1:48: invalid JSON: string or '}' expected near end of file");
    expect_rejected(R"([1, 2])", ": expected a JSON object at the top level, got an array");
    expect_rejected(R"({"duration": 1, "generator": "chain", "params": {"n": 4, "stiffness": 1}})",
                    ": params.stiffness: unknown field; expected one of n, spacing, rest, k, damping, "
                    "mass, radius, stiff_link, stiff_k");
    expect_rejected(R"({"duration": 1, "generator": "rope"})",
                    ": generator: expected one of \"chain\", \"cloth\", \"sphere_cloud\", \"pyramid\", \"box_rain\", got \"rope\"");
    expect_rejected(R"({"duration": 1, "generator": "chain", )" + kParticle + "}",
                    ": particles: not allowed with a generator (the generator makes them)");
}

TEST_F(Cli, MemoryCheckedBeforeAllocating)
{
    // The message names the machine's memory, so only its start is fixed.
    const std::string scene = write_scene("big.json",
        R"({"duration": 1, "generator": "sphere_cloud", "params": {"n": 100000000000}})");
    const Result r = run({"simulate", scene, "--method", "rk4", "--dt", "0.1"});
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err.rfind("stepbench: " + scene + ": params: 100000000000 particles and 0 springs need about ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("GiB of memory\n"), std::string::npos) << r.err;
}

TEST_F(Cli, BadCommandLinesAreRejected)
{
    const std::string core_only = (dir / "core_only").string();
    fs::create_directory(core_only);
    fs::create_symlink(STEPBENCH_PLUGIN_DIR "/sb_engine_core.so", core_only + "/sb_engine_core.so");
    const std::string osc = kScenes + "spring_oscillator.json";
    struct Case { std::vector<std::string> args; int status; std::string err; };
    const std::vector<Case> cases = {
        {{"simulate", osc, "--method", "rk4", "--dt", "0.003"}, 1,
         "stepbench: duration 10 s is not a whole number of steps of dt 0.0030000000000000001 s "
         "(3333.3333333333335 steps)"},
        {{"simulate", osc, "--method", "rk4", "--dt", "abc"}, 2,
         "stepbench simulate: --dt: expected a finite number > 0, got \"abc\" (see stepbench simulate --help)"},
        {{"simulate", osc, "--method", "rk4", "--dt", "-1"}, 2,
         "stepbench simulate: --dt: expected a finite number > 0, got \"-1\" (see stepbench simulate --help)"},
        {{"simulate", osc, "--method", "rk4"}, 2,
         "stepbench simulate: missing --dt (see stepbench simulate --help)"},
        {{"simulate", osc, "--dt", "0.1"}, 2,
         "stepbench simulate: missing --method (see stepbench simulate --help)"},
        {{"simulate", osc, "--method", "rk4", "--dt", "0.1", "--frobnicate"}, 2,
         "stepbench simulate: unknown option --frobnicate (see stepbench simulate --help)"},
        {{"simulate", osc, "--method", "rk4", "--dt", "0.1", "--samples", "-3"}, 2,
         "stepbench simulate: --samples: expected 0 or an integer in [2, 100000000], got \"-3\" "
         "(see stepbench simulate --help)"},
        {{"simulate", osc, "--method", "leapfrog", "--dt", "0.1"}, 1,
         "stepbench: engine core has no method \"leapfrog\" (see: stepbench list methods --engine core)"},
        // a plugin directory holding the core alone, so the list does not
        // depend on which adapters this machine builds
        {{"simulate", osc, "--engine", "havok", "--method", "rk4", "--dt", "0.1", "--plugin-dir", core_only}, 1,
         "stepbench: no engine \"havok\" (available: core)"},
        {{"simulate", osc, "--method", "rk4", "--dt", "0.1", "--option", "tol=1e-8"}, 1,
         "stepbench: create failed: method rk4 takes no option \"tol\""},
        {{"simulate", (dir / "missing.json").string(), "--method", "rk4", "--dt", "0.1"}, 1,
         "stepbench: " + (dir / "missing.json").string() + ": cannot open: No such file or directory"},
        {{"list", "widgets"}, 2,
         "stepbench list: cannot list \"widgets\"; expected engines, methods or scenes (see stepbench list --help)"},
        {{"frobnicate"}, 2, "stepbench: unknown command \"frobnicate\" (see stepbench --help)"},
    };
    for (const Case &c : cases) {
        std::vector<std::string> args = c.args;
        if (args[0] == "simulate") {
            args.push_back("--out");
            args.push_back((dir / "out.json").string());
        }
        const Result r = run(args);
        EXPECT_EQ(r.status, c.status) << c.err;
        EXPECT_EQ(r.err, c.err + "\n");
        EXPECT_TRUE(leftovers("core_only").empty()) << "output left behind for: " << c.err;
    }
}

TEST_F(Cli, ImplicitMethodsReportCountersAndTheStiffChainVerdicts)
{
    const std::string chain = kScenes + "stiff_chain.json";
    Result r = run({"simulate", chain, "--engine", "core", "--method", "implicit_euler", "--dt", "0.01"});
    ASSERT_EQ(r.status, 0) << r.err;
    json_t *j = parse(r.out);
    ASSERT_NE(j, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(j, "status")), "ok");
    json_t *c = json_object_get(j, "counters");
    for (const char *key : {"newton_iters", "cg_iters", "max_cg_iters_per_solve", "nonconverged_steps"})
        EXPECT_TRUE(json_is_number(json_object_get(c, key))) << key;
    // every step solved at least once; none failed to converge
    EXPECT_GE(json_number_value(json_object_get(c, "newton_iters")), 200.0);
    EXPECT_EQ(json_number_value(json_object_get(c, "nonconverged_steps")), 0.0);
    json_decref(j);

    r = run({"simulate", chain, "--engine", "core", "--method", "rk4", "--dt", "0.01"});
    ASSERT_EQ(r.status, 0) << r.err;
    j = parse(r.out);
    ASSERT_NE(j, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(j, "status")), "unstable");  // far past rk4's 6.3e-5 s limit
    json_decref(j);
}

TEST_F(Cli, ImplicitOptionsAreValidated)
{
    const std::string osc = kScenes + "spring_oscillator.json";
    struct Case { std::string option, err; };
    const std::vector<Case> cases = {
        {"tolerance=1e-8",
         "stepbench: create failed: method implicit_euler has no option \"tolerance\" (options: tol, max_newton, "
         "cg_tol, max_cg, solver, definiteness, on_nonconvergence)"},
        {"tol=-1", "stepbench: create failed: option tol: expected a finite number > 0, got \"-1\""},
        {"max_newton=0",
         "stepbench: create failed: option max_newton: expected an integer in [1, 100000000], got \"0\""},
        {"solver=mkl", "stepbench: create failed: option solver: expected pcg, eigen_cg or eigen_ldlt, got \"mkl\""},
        {"definiteness=maybe",
         "stepbench: create failed: option definiteness: expected clamp or none, got \"maybe\""},
    };
    for (const Case &c : cases) {
        const Result r = run({"simulate", osc, "--method", "implicit_euler", "--dt", "0.01", "--option", c.option,
                              "--out", (dir / "out.json").string()});
        EXPECT_EQ(r.status, 1) << c.option;
        EXPECT_EQ(r.err, c.err + "\n");
        EXPECT_TRUE(leftovers("").empty());
    }
    for (const char *solver : {"pcg", "eigen_cg", "eigen_ldlt"}) {
        const Result r = run({"simulate", osc, "--method", "implicit_euler", "--dt", "0.01", "--samples", "0",
                              "--option", std::string("solver=") + solver, "--option", "tol=1e-8"});
        EXPECT_EQ(r.status, 0) << solver << ": " << r.err;
    }
}

TEST_F(Cli, ListEnginesMethodsAndScenes)
{
    Result r = run({"list", "engines", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    json_t *j = parse(r.out);
    ASSERT_NE(j, nullptr);
    json_t *engines = json_object_get(j, "engines");
    ASSERT_GE(json_array_size(engines), 1u);
    json_t *core = nullptr;
    for (size_t i = 0; i < json_array_size(engines); ++i)
        if (std::string(json_string_value(json_object_get(json_array_get(engines, i), "name"))) == "core")
            core = json_array_get(engines, i);
    ASSERT_NE(core, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(core, "precision")), "double");
    EXPECT_EQ(json_array_size(json_object_get(core, "dimensions")), 2u);
    EXPECT_EQ(json_array_size(json_object_get(core, "methods")), 13u);  // 11 particle steppers, implicit_gyroscopic, sequential_impulses
    json_decref(j);

    r = run({"list", "methods", "--engine", "core"});
    ASSERT_EQ(r.status, 0);
    for (const char *m : {"euler", "midpoint", "trapezoid", "rk4", "symplectic_euler", "symplectic_euler_x_first", "verlet",
                          "implicit_euler", "implicit_euler_1step", "implicit_midpoint", "bdf2"})
        EXPECT_NE(r.out.find(std::string("core       ") + m + " "), std::string::npos) << m;

    r = run({"list", "scenes", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    j = parse(r.out);
    ASSERT_NE(j, nullptr);
    std::vector<std::string> names;
    for (size_t i = 0; i < json_array_size(j); ++i)
        names.push_back(json_string_value(json_object_get(json_array_get(j, i), "name")));
    for (const char *s : {"free_fall", "projectile", "spring_oscillator", "damped_oscillator",
                          "drag_decay", "stiff_chain", "cloth"})
        EXPECT_NE(std::find(names.begin(), names.end(), s), names.end()) << s;
    json_decref(j);
}

TEST_F(Cli, IdentifyNamesTheIntegratorOfOde)
{
    const Result r = run({"identify", "--engine", "ode", "--scene", kScenes + "projectile.json", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    json_t *j = parse(r.out);
    ASSERT_NE(j, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(j, "best")), "symplectic_euler");
    // identical to round-off; every other stepper is visibly different
    json_t *d = json_object_get(j, "relative_difference");
    EXPECT_LE(json_number_value(json_object_get(d, "symplectic_euler")), 1e-12);
    EXPECT_GE(json_number_value(json_object_get(d, "rk4")), 1e-5);
    EXPECT_NEAR(json_number_value(json_object_get(j, "measured_order")), 1.0, 0.15);
    json_decref(j);
    const Result text = run({"identify", "--engine", "ode", "--scene", kScenes + "projectile.json"});
    EXPECT_NE(text.out.find("Best match: symplectic_euler (identical to round-off)."), std::string::npos) << text.out;
}

TEST_F(Cli, ListEnginesShowsEveryEngineVersionAndPrecision)
{
    const Result r = run({"list", "engines", "--json"});
    ASSERT_EQ(r.status, 0);
    json_t *j = parse(r.out);
    ASSERT_NE(j, nullptr);
    std::map<std::string, std::string> precision;
    json_t *engines = json_object_get(j, "engines");
    for (size_t i = 0; i < json_array_size(engines); ++i) {
        json_t *e = json_array_get(engines, i);
        precision[json_string_value(json_object_get(e, "name"))] = json_string_value(json_object_get(e, "precision"));
        // two methods at least: FCL, collision only, has no stepping methods but six pair methods
        EXPECT_GE(json_array_size(json_object_get(e, "methods")) + json_array_size(json_object_get(e, "pair_methods")),
                  2u);
        for (size_t m = 0; m < json_array_size(json_object_get(e, "methods")); ++m)
            EXPECT_NE(std::string(json_string_value(json_object_get(json_array_get(json_object_get(e, "methods"), m),
                                                                    "description"))),
                      "");
    }
    EXPECT_EQ(precision["core"], "double");
    EXPECT_EQ(precision["ode"], "double");
    EXPECT_EQ(precision["bullet"], "double");
    EXPECT_EQ(precision["box2d"], "float");
    EXPECT_EQ(json_array_size(json_object_get(j, "broken")), 0u);
    json_decref(j);
}

namespace {
// The sorted pairs of one `stepbench pairs` run, with its JSON checked.
std::vector<std::pair<long long, long long>> pairs_of(Cli &t, const std::string &scene, const char *engine,
                                                      const char *method, const fs::path &dir)
{
    const std::string out = (dir / (std::string(engine) + "_" + method + ".json")).string();
    const Result r = t.run({"pairs", scene, "--engine", engine, "--method", method, "--out", out});
    EXPECT_EQ(r.status, 0) << r.err;
    json_t *j = parse(slurp(out));
    std::vector<std::pair<long long, long long>> v;
    if (!j)
        return v;
    EXPECT_STREQ(json_string_value(json_object_get(j, "status")), "ok");
    EXPECT_EQ(json_integer_value(json_object_get(j, "n")), 10000);
    EXPECT_STREQ(json_string_value(json_object_get(j, "method")), method);
    EXPECT_TRUE(json_is_integer(json_object_get(j, "build_ns")));
    EXPECT_GT(json_integer_value(json_object_get(j, "query_ns")), 0);
    json_t *pairs = json_object_get(j, "pairs");
    for (size_t k = 0; k < json_array_size(pairs); ++k) {
        json_t *p = json_array_get(pairs, k);
        v.emplace_back(json_integer_value(json_array_get(p, 0)), json_integer_value(json_array_get(p, 1)));
        EXPECT_LT(v.back().first, v.back().second);
    }
    EXPECT_TRUE(std::is_sorted(v.begin(), v.end()));
    EXPECT_EQ((long long)v.size(), json_integer_value(json_object_get(j, "count")));
    json_decref(j);
    return v;
}
}  // namespace

TEST_F(Cli, PairsAreIdenticalForEveryEngineAndMethodOnA1e4Cloud)
{
    const std::string cloud3 = kScenes + "sphere_cloud_1e4.json";
    const std::string cloud2 = write_scene("cloud_2d.json", R"({"dim": 2, "duration": 1, "generator": "sphere_cloud",
        "params": {"n": 10000, "seed": 5}})");
    struct M { const char *engine, *method; bool three_d; };
    const std::vector<M> methods = {
        {"core", "sphere_tree", true}, {"core", "sphere_tree_bottom_up", true},
        {"core", "sphere_tree_incremental", true}, {"ode", "simple", true},
        {"ode", "hash", true},         {"ode", "sap", true},             {"ode", "quadtree", true},
        {"bullet", "dbvt", true},      {"bullet", "dbvt_optimized", true}, {"bullet", "dbvt_broadphase", true},
        {"bullet", "axis_sweep", true},
        {"box2d", "dynamic_tree", false}};
    for (int dim : {3, 2}) {
        const std::string &scene = dim == 3 ? cloud3 : cloud2;
        const auto reference = pairs_of(*this, scene, "core", "brute", dir);
        // about 4 partners per sphere by construction, fewer at the faces
        EXPECT_GT(reference.size(), 10000u * 3 / 2);
        EXPECT_LT(reference.size(), 10000u * 4 / 2);
        for (const M &m : methods) {
            if (dim == 3 && !m.three_d)
                continue;
            EXPECT_EQ(pairs_of(*this, scene, m.engine, m.method, dir), reference) << m.engine << "/" << m.method;
        }
    }
    // A method that cannot take the set skips it with the reason.
    const Result skip = run({"pairs", cloud3, "--engine", "box2d"});
    EXPECT_EQ(skip.status, 0);
    EXPECT_EQ(skip.err, "stepbench: skipped: engine box2d is a 2-D engine; the sphere set is 3-D\n");
    EXPECT_NE(skip.out.find("\"status\":\"skipped\""), std::string::npos);
    const Result bad = run({"pairs", cloud3, "--method", "octree"});
    EXPECT_EQ(bad.status, 1);
    EXPECT_EQ(bad.err, "stepbench: engine core has no pair method \"octree\" (sphere_tree, sphere_tree_bottom_up, "
                       "sphere_tree_incremental, brute)\n");
}

TEST_F(Cli, MeshQueryFindsTheSameTrianglePairsByTreeAndBruteForce)
{
    std::vector<std::string> answers;
    for (const char *method : {"tree", "brute"}) {
        const Result r = run({"mesh-query", "uv_sphere:radius=1", "torus:major=1,minor=0.3", "--translate", "1.5,0,0",
                              "--rotate-z", "20", "--method", method});
        ASSERT_EQ(r.status, 0) << r.err;
        json_t *j = parse(r.out);
        ASSERT_NE(j, nullptr);
        EXPECT_TRUE(json_is_true(json_object_get(j, "intersect")));
        EXPECT_GT(json_integer_value(json_object_get(j, "count")), 0);
        EXPECT_EQ(json_array_size(json_object_get(j, "triangles")), 2u);
        char *pairs = json_dumps(json_object_get(j, "pairs"), JSON_COMPACT);
        answers.push_back(pairs);
        std::free(pairs);
        json_decref(j);
    }
    EXPECT_EQ(answers[0], answers[1]);
    const Result apart = run({"mesh-query", "uv_sphere", "uv_sphere", "--translate", "2.1,0,0"});
    ASSERT_EQ(apart.status, 0);
    EXPECT_NE(apart.out.find("\"intersect\":false"), std::string::npos);
    const Result bad = run({"mesh-query", "uv_sphere", "cube"});
    EXPECT_EQ(bad.status, 1);
    EXPECT_EQ(bad.err, "stepbench: mesh \"cube\": expected FILE.obj, uv_sphere:..., torus:... or blob:...\n");
    const Result other = run({"mesh-query", "uv_sphere", "uv_sphere", "--engine", "box2d"});
    EXPECT_EQ(other.status, 1);
    EXPECT_EQ(other.err, "stepbench: engine box2d answers no mesh queries\n");
}

TEST_F(Cli, MeshQueriesInBulletAndOde)
{
    for (const char *translate : {"1.5,0,0", "2.05,0.2,0", "0.9,0.3,0.1", "3,0,0"}) {
        auto query = [&](const char *engine) {
            const Result r = run({"mesh-query", "uv_sphere:radius=1", "torus:major=1,minor=0.3", "--translate",
                                  translate, "--rotate-z", "15", "--engine", engine});
            EXPECT_EQ(r.status, 0) << engine << ": " << r.err;
            json_t *j = parse(r.out);
            std::set<std::pair<long long, long long>> pairs;
            json_t *p = json_object_get(j, "pairs");
            for (size_t k = 0; k < json_array_size(p); ++k)
                pairs.insert({json_integer_value(json_array_get(json_array_get(p, k), 0)),
                              json_integer_value(json_array_get(json_array_get(p, k), 1))});
            json_decref(j);
            return pairs;
        };
        const auto core = query("core"), bullet = query("bullet"), ode = query("ode");
        // Bullet's GImpact boxes propose candidates, the exact test keeps
        // them: the same set as the core.
        EXPECT_EQ(bullet, core) << translate;
        // ODE reports contacts, merging nearby ones: the triangle pairs they
        // name are intersecting pairs (a subset), and there are some exactly
        // when the meshes intersect.
        EXPECT_TRUE(std::includes(core.begin(), core.end(), ode.begin(), ode.end())) << translate;
        EXPECT_EQ(ode.empty(), core.empty()) << translate;
    }
}

TEST_F(Cli, EveryCommandHasHelp)
{
    for (const char *cmd :
         {"list", "simulate", "convergence", "identify", "pairs", "mesh-query", "run", "report", "compare"}) {
        const Result r = run({cmd, "--help"});
        EXPECT_EQ(r.status, 0) << cmd;
        EXPECT_EQ(r.out.rfind(std::string("usage: stepbench ") + cmd, 0), 0u) << cmd;
        // The usage line and the option list come from one table: every
        // option the usage line names has its help line, and the usage
        // line wraps inside 79 columns.
        const std::string usage = r.out.substr(0, r.out.find("\n\n"));
        std::istringstream lines(usage);
        for (std::string line; std::getline(lines, line);)
            EXPECT_LE(line.size(), 79u) << cmd << ": " << line;
        for (size_t at = usage.find("[--"); at != std::string::npos; at = usage.find("[--", at + 1)) {
            const std::string name = usage.substr(at + 1, usage.find_first_of(" ]", at) - at - 1);
            // the help line follows the name, or the next line when the name is long
            EXPECT_TRUE(r.out.find("\n  " + name + " ") != std::string::npos ||
                        r.out.find("\n  " + name + "\n") != std::string::npos)
                << cmd << " lists no help for " << name;
        }
    }
    const Result r = run({"--help"});
    EXPECT_EQ(r.status, 0);
}

TEST_F(Cli, EveryCommandRefusesBadArgumentsAlike)
{
    // One parser serves every command: the same refusal reads the same way
    // wherever it happens, always with exit status 2.
    const std::string osc = kScenes + "spring_oscillator.json";
    std::vector<std::string> many_plugins = {"list", "engines"};
    for (int k = 0; k < 17; ++k)
        many_plugins.insert(many_plugins.end(), {"--plugin", "x.so"});
    struct Case { std::vector<std::string> args; std::string err; };
    const std::vector<Case> cases = {
        {{"identify", "--engine", "ode", "--frobnicate"}, "identify: unknown option --frobnicate"},
        {{"identify", "--engine", "ode", "stray"}, "identify: unexpected argument \"stray\""},
        {{"identify", "--scene", osc}, "identify: missing --engine"},
        {{"identify", "--engine", "ode"}, "identify: missing --scene"},
        {{"identify", "--engine", "ode", "--scene", osc, "--dt", "0"},
         "identify: --dt: expected a finite number > 0, got \"0\""},
        {{"simulate", osc, "--method", "rk4", "--dt"}, "simulate: --dt needs a value"},
        {{"simulate", osc, "--method", "rk4", "--dt", "0.1", "--option", "=1"},
         "simulate: --option: expected NAME=VALUE, got \"=1\""},
        {{"simulate", osc, "-x"}, "simulate: unknown option -x"},
        {{"convergence", osc, "--levels", "3"}, "convergence: --levels: expected an integer in [4, 32], got \"3\""},
        {{"convergence", osc, "--base-steps", "0"}, "convergence: --base-steps: expected an integer >= 1, got \"0\""},
        {{"pairs", osc, "--repeat", "0"}, "pairs: --repeat: expected an integer in [1, 1000000], got \"0\""},
        {{"pairs"}, "pairs: missing SCENE"},
        {{"mesh-query", "uv_sphere"}, "mesh-query: needs two meshes A and B"},
        {{"mesh-query", "uv_sphere", "torus", "--translate", "1,2"},
         "mesh-query: --translate: expected X,Y,Z, got \"1,2\""},
        {{"mesh-query", "uv_sphere", "torus", "--rotate-z", "abc"},
         "mesh-query: --rotate-z: expected degrees, got \"abc\""},
        {{"run", "smoke", "--jobs", "65"}, "run: --jobs: expected an integer in [1, 64], got \"65\""},
        {{"run", "smoke", "--timeout", "0"}, "run: --timeout: expected seconds >= 1, got \"0\""},
        {{"run", "smoke", "--shard", "3/2"}, "run: --shard: expected i/n with 1 <= i <= n, got \"3/2\""},
        {{"run"}, "run: missing SUITE"},
        {{"list"}, "list: say what to list: engines, methods or scenes"},
        {{"list", "engines", "extra"}, "list: unexpected argument \"extra\""},
        {many_plugins, "list: at most 16 --plugin"},
        {{"report", "x.jsonl"}, "report: missing -o DIR"},
        {{"report", "-o", "out"}, "report: missing RESULTS.jsonl"},
        {{"report", "x.jsonl", "-o"}, "report: -o needs a value"},
    };
    for (const Case &c : cases) {
        const Result r = run(c.args);
        const std::string command = c.args[0];
        EXPECT_EQ(r.status, 2) << c.err;
        EXPECT_EQ(r.err, "stepbench " + c.err + " (see stepbench " + command + " --help)\n");
        EXPECT_EQ(r.out, "") << c.err;
    }
}

TEST_F(Cli, ConvergencePrintsMeasuredOrders)
{
    const Result r = run({"convergence", kScenes + "spring_oscillator.json", "--methods",
                          "symplectic_euler,rk4", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    json_t *j = parse(r.out);
    ASSERT_NE(j, nullptr);
    json_t *methods = json_object_get(j, "methods");
    ASSERT_EQ(json_array_size(methods), 2u);
    for (size_t i = 0; i < 2; ++i) {
        json_t *m = json_array_get(methods, i);
        const double measured = json_number_value(json_object_get(m, "measured_order"));
        const double theory = (double)json_integer_value(json_object_get(m, "theoretical_order"));
        EXPECT_NEAR(measured, theory, 0.15);  // as in test_convergence.cpp
    }
    json_decref(j);
}
