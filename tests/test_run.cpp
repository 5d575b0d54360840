// stepbench run: worker isolation (crashes and hangs recorded, the suite
// goes on), kill-and-resume losing nothing, shards, suite validation.
#include "cli_support.h"

#include <signal.h>

#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <thread>

using namespace clitest;

namespace {

std::string plugin(const std::string &name) { return std::string(STEPBENCH_TEST_PLUGIN_DIR) + "/" + name + ".so"; }

// The case lines of a results file: id -> status; machine records counted.
std::multimap<std::string, std::string> cases_of(const fs::path &results, int *machine_records)
{
    std::multimap<std::string, std::string> out;
    std::istringstream in(slurp(results));
    std::string line;
    *machine_records = 0;
    while (std::getline(in, line)) {
        json_error_t e;
        json_t *j = json_loads(line.c_str(), 0, &e);
        EXPECT_NE(j, nullptr) << "not JSON: " << line;
        if (!j)
            continue;
        if (json_object_get(j, "record"))
            ++*machine_records;
        else
            out.emplace(json_string_value(json_object_get(j, "case")), json_string_value(json_object_get(j, "status")));
        json_decref(j);
    }
    return out;
}

}  // namespace

TEST_F(Cli, CrashesAndHangsAreRecordedAndTheSuiteGoesOn)
{
    const std::string suite = write_scene("faulty.json", R"({"groups": [{"kind": "accuracy", "scenes": ["free_fall"],
        "engines": {"crash_step": ["only"], "hang_step": ["only"], "core": ["rk4"]}, "dt": [0.01]}]})");
    const fs::path results = dir / "results.jsonl";
    const Result r = run({"run", suite, "--out", results.string(), "--timeout", "2", "--plugin", plugin("crash_step"),
                          "--plugin", plugin("hang_step")});
    ASSERT_EQ(r.status, 0) << r.err;
    int machine = 0;
    const auto cases = cases_of(results, &machine);
    EXPECT_EQ(machine, 1);
    ASSERT_EQ(cases.size(), 3u);
    EXPECT_EQ(cases.find("accuracy|free_fall|crash_step|only|dt=0.01")->second, "crashed");
    EXPECT_EQ(cases.find("accuracy|free_fall|hang_step|only|dt=0.01")->second, "timeout");
    EXPECT_EQ(cases.find("accuracy|free_fall|core|rk4|dt=0.01")->second, "ok");
    EXPECT_NE(slurp(results).find("worker killed by signal 11 (Segmentation fault)"), std::string::npos);
    EXPECT_NE(slurp(results).find("no result within 2 s; the worker was killed"), std::string::npos);
    // the three are one timing set: its worker died on the first, and each ran again alone
    EXPECT_NE(r.err.find("a worker timing 3 cases together ended early (worker killed by signal 11 "
                         "(Segmentation fault)); running the 3 left one at a time"),
              std::string::npos)
        << r.err;
}

TEST_F(Cli, ARunKilledMidwayAndResumedRecordsEveryCaseOnce)
{
    // Eight cases of about a second each: the kill lands mid-suite.
    const std::string suite = write_scene("slow.json", R"({"groups": [{"kind": "convergence",
        "scenes": ["damped_oscillator"], "engines": {"core": ["euler", "midpoint", "trapezoid", "rk4",
        "symplectic_euler", "verlet", "implicit_euler", "bdf2"]}, "base_steps": 100, "levels": 14}]})");
    const fs::path results = dir / "results.jsonl";
    const pid_t pid = fork();
    if (pid == 0) {
        execl(STEPBENCH_BINARY, STEPBENCH_BINARY, "run", suite.c_str(), "--out", results.c_str(), (char *)nullptr);
        _exit(127);
    }
    // wait for the machine record and two cases, then SIGKILL
    for (int tries = 0; tries < 600; ++tries) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        const std::string text = fs::exists(results) ? slurp(results) : "";
        if (std::count(text.begin(), text.end(), '\n') >= 3)
            break;
    }
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    int machine = 0;
    const size_t before = cases_of(results, &machine).size();
    EXPECT_GE(before, 2u);
    EXPECT_LT(before, 8u) << "the kill came too late to test anything";
    const Result r = run({"run", suite, "--out", results.string(), "--resume"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto cases = cases_of(results, &machine);
    EXPECT_EQ(machine, 1);
    EXPECT_EQ(cases.size(), 8u);
    std::set<std::string> unique;
    for (const auto &c : cases)
        unique.insert(c.first);
    EXPECT_EQ(unique.size(), 8u);  // every case exactly once
    EXPECT_NE(r.err.find("cases to run (" + std::to_string(before) + " already recorded)"), std::string::npos) << r.err;
}

TEST_F(Cli, ASuiteNamesItsOwnScenesByPathRelativeToItself)
{
    // a user's suite and scenes in their own directory, run from elsewhere
    const fs::path mine = dir / "mine", more = mine / "more";
    fs::create_directories(more);
    fs::copy_file(STEPBENCH_SOURCE_DIR "/benchmarks/scenes/free_fall.json", mine / "drop.json");
    fs::copy_file(STEPBENCH_SOURCE_DIR "/benchmarks/scenes/projectile.json", more / "throw.json");
    const fs::path suite = mine / "suite.json", results = dir / "results.jsonl";
    std::ofstream(suite) << R"({"groups": [{"kind": "accuracy", "scenes": ["drop.json", "more/throw.json", "free_fall"],
        "engines": {"core": ["rk4"]}, "dt": [0.01]}]})";
    const Result r = run({"run", suite.string(), "--out", results.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    int machine = 0;
    const auto cases = cases_of(results, &machine);
    ASSERT_EQ(cases.size(), 3u);
    // ids name the entries as the suite wrote them; each ran its own file
    EXPECT_EQ(cases.find("accuracy|drop.json|core|rk4|dt=0.01")->second, "ok");
    EXPECT_EQ(cases.find("accuracy|more/throw.json|core|rk4|dt=0.01")->second, "ok");
    EXPECT_EQ(cases.find("accuracy|free_fall|core|rk4|dt=0.01")->second, "ok");
    auto by_id = records_by_id(results);
    EXPECT_STREQ(json_string_value(json_object_get(by_id["accuracy|more/throw.json|core|rk4|dt=0.01"], "scene")),
                 "projectile");
    for (auto &kv : by_id)
        json_decref(kv.second);
    // a missing one is the usual one-line refusal, naming where it looked
    std::ofstream(suite) << R"({"groups": [{"kind": "accuracy", "scenes": ["drop.json", "gone.json"],
        "engines": {"core": ["rk4"]}, "dt": [0.01]}]})";
    const Result bad = run({"run", suite.string(), "--out", (dir / "bad.jsonl").string()});
    EXPECT_EQ(bad.status, 1);
    EXPECT_EQ(bad.err, "stepbench: " + suite.string() + ": groups[0].scenes[1]: no scene \"gone.json\" (looked for " +
                           (mine / "gone.json").string() + ")\n");
    EXPECT_FALSE(fs::exists(dir / "bad.jsonl"));
}

TEST_F(Cli, ShardsSplitASuiteWithoutOverlap)
{
    const fs::path a = dir / "a.jsonl", b = dir / "b.jsonl", all = dir / "all.jsonl";
    ASSERT_EQ(run({"run", "smoke", "--out", a.string(), "--shard", "1/2"}).status, 0);
    ASSERT_EQ(run({"run", "smoke", "--out", b.string(), "--shard", "2/2"}).status, 0);
    ASSERT_EQ(run({"run", "smoke", "--out", all.string()}).status, 0);
    int m = 0;
    const auto ca = cases_of(a, &m), cb = cases_of(b, &m), call = cases_of(all, &m);
    std::set<std::string> sa, sb, sall;
    for (const auto &c : ca)
        sa.insert(c.first);
    for (const auto &c : cb)
        sb.insert(c.first);
    for (const auto &c : call)
        sall.insert(c.first);
    for (const auto &x : sa)
        EXPECT_EQ(sb.count(x), 0u) << x;
    std::set<std::string> u = sa;
    u.insert(sb.begin(), sb.end());
    EXPECT_EQ(u, sall);
    EXPECT_GT(sa.size(), 0u);
    EXPECT_GT(sb.size(), 0u);

    // --list names exactly what a run would record, and runs nothing.
    auto listed = [&](const std::vector<std::string> &extra) {
        std::vector<std::string> args = {"run", "smoke", "--list", "--out", (dir / "never.jsonl").string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const Result r = run(args);
        EXPECT_EQ(r.status, 0) << r.err;
        std::set<std::string> ids;
        std::istringstream in(r.out);
        for (std::string line; std::getline(in, line);)
            EXPECT_TRUE(ids.insert(line).second) << "listed twice: " << line;
        return ids;
    };
    EXPECT_EQ(listed({}), sall);
    EXPECT_EQ(listed({"--shard", "1/2"}), sa);
    EXPECT_EQ(listed({"--shard", "2/2"}), sb);
    EXPECT_FALSE(fs::exists(dir / "never.jsonl"));
}

TEST_F(Cli, SuiteFilesAreValidatedWithTheirPath)
{
    struct Case { std::string json, message; };
    const std::vector<Case> cases = {
        {R"({"groups": [{"kind": "speed"}]})",
         ": groups[0].kind: expected one of \"accuracy\", \"convergence\", \"self_convergence\", \"stability\", \"stand_limit\", \"stiffness\", "
         "\"pairs\", \"extreme\", \"determinism\", got \"speed\""},
        {R"({"groups": [{"kind": "accuracy", "scenes": ["free_fall"], "engines": {"core": ["rk4"]}, "dt": [0.1], "colour": 1}]})",
         ": groups[0].colour: unknown field; expected one of kind, scenes, engines, dt, repeats, base_steps, levels, dt_max, n, dim, k, shows, baseline, options, horizon"},
        {R"({"groups": [{"kind": "stiffness", "scenes": ["damped_oscillator"], "engines": {"core": ["rk4"]}}]})",
         ": groups[0].k: missing; expected a list of stiffnesses or {\"from\", \"to\", \"count\"}"},
        {R"({"groups": [{"kind": "accuracy", "scenes": ["nowhere"], "engines": {"core": ["rk4"]}, "dt": [0.1]}]})",
         ": groups[0].scenes[0]: no scene \"nowhere\" (looked for " STEPBENCH_BUILD_DIR "/share/stepbench/scenes/nowhere.json)"},
        {R"({"groups": [{"kind": "accuracy", "scenes": ["free_fall"], "engines": {"havok": ["rk4"]}, "dt": [0.1]}]})",
         ": groups[0].engines.havok: engine \"havok\" is not loaded"},
        {R"({"groups": [{"kind": "accuracy", "scenes": ["free_fall"], "engines": {"core": ["leapfrog"]}, "dt": [0.1]}]})",
         ": groups[0].engines.core[0]: engine core has no method \"leapfrog\""},
        {R"({"groups": [{"kind": "accuracy", "scenes": ["free_fall"], "engines": {"core": ["rk4"]}, "dt": [-1]}]})",
         ": groups[0].dt[0]: expected a number > 0, got an integer"},
        {R"({"groups": [{"kind": "accuracy", "scenes": ["free_fall"], "engines": {"core": ["rk4"]}}]})",
         ": groups[0].dt: missing; expected a list of steps or {\"from\", \"to\", \"count\"}"},
        {R"({"groups": []})", ": groups: expected a non-empty list of case groups, got an array"},
        {R"({"groups": [{"kind": "pairs", "n": [0], "engines": {"core": ["sphere_tree"]}}]})",
         ": groups[0].n[0]: expected a number of spheres in [1, 100000000], got an integer"},
    };
    for (const Case &c : cases) {
        const std::string suite = write_scene("suite.json", c.json);
        const Result r = run({"run", suite, "--out", (dir / "out.jsonl").string()});
        EXPECT_EQ(r.status, 1) << c.json;
        EXPECT_EQ(r.err, "stepbench: " + suite + c.message + "\n");
        EXPECT_FALSE(fs::exists(dir / "out.jsonl"));
    }
}

TEST_F(Cli, AnAdapterThisMachineDidNotBuildIsSkippedWithTheReason)
{
    // Only the core's plugin: a suite naming the project's MuJoCo adapter
    // still runs, its cases recorded as skipped, while "havok" (above) is
    // an error — no adapter of that name exists.
    const std::string core_only = (dir / "core_only").string();
    fs::create_directory(core_only);
    fs::create_symlink(STEPBENCH_PLUGIN_DIR "/sb_engine_core.so", core_only + "/sb_engine_core.so");
    const fs::path suite = dir / "s.json", out = dir / "out.jsonl";
    std::ofstream(suite) << R"({"name": "s", "groups": [{"kind": "accuracy", "scenes": ["free_fall"],
        "engines": {"core": ["rk4"], "mujoco": ["euler", "rk4"]}, "dt": [0.01]}]})";
    const Result r = run({"run", suite.string(), "--out", out.string(), "--plugin-dir", core_only});
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, json_t *> by_id = records_by_id(out);
    ASSERT_EQ(by_id.size(), 3u);
    EXPECT_STREQ(json_string_value(json_object_get(by_id["accuracy|free_fall|core|rk4|dt=0.01"], "status")), "ok");
    for (const char *id : {"accuracy|free_fall|mujoco|euler|dt=0.01", "accuracy|free_fall|mujoco|rk4|dt=0.01"}) {
        json_t *c = by_id[id];
        ASSERT_NE(c, nullptr) << id;
        EXPECT_STREQ(json_string_value(json_object_get(c, "status")), "skipped");
        EXPECT_STREQ(json_string_value(json_object_get(c, "status_detail")),
                     "engine mujoco is not loaded: this machine did not build its adapter (see the configure output)");
    }
    for (auto &kv : by_id)
        json_decref(kv.second);
}

TEST_F(Cli, AGrowthThatANonlinearityCapsIsNotCalledStable)
{
    // damped_oscillator: past symplectic Euler's damped limit (0.181 s) the
    // oscillation grows until the particle swings through the anchor, where
    // the radial spring caps it inside 10 x the scene size; the bound alone
    // called it stable to 0.1904 s. A 1e-9 perturbation of the start grows
    // a billion-fold there: the limit is the theory's, and the record keeps
    // the capped dt and the growth as the evidence.
    const fs::path suite = dir / "cap.json", out = dir / "out.jsonl";
    std::ofstream(suite) << R"({"name": "cap", "groups": [{"kind": "stability", "scenes": ["damped_oscillator"],
        "engines": {"core": ["symplectic_euler"]}, "dt_max": 1}]})";
    const Result r = run({"run", suite.string(), "--out", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, json_t *> by_id = records_by_id(out);
    json_t *c = by_id["stability|damped_oscillator|core|symplectic_euler|max=1"];
    ASSERT_NE(c, nullptr);
    const double limit = json_number_value(json_object_get(c, "limit_dt"));
    const double theory = json_number_value(json_object_get(c, "theory_dt"));
    EXPECT_NEAR(theory, 0.18100, 1e-5);           // (-c + sqrt(c^2 + 4 w^2)) / w^2
    EXPECT_NEAR(limit / theory, 1.0, 0.01);        // the search's 1 % resolution
    const double capped = json_number_value(json_object_get(c, "capped_dt"));
    EXPECT_GT(capped, limit);                      // bounded there, yet not stable ...
    EXPECT_GT(json_number_value(json_object_get(c, "capped_growth")), 1e6);  // ... its perturbation grew
    for (auto &kv : by_id)
        json_decref(kv.second);
}

TEST_F(Cli, ASlowGrowthPastTheLimitIsCaughtByItsRate)
{
    // Forward Euler on damped_oscillator (w = 10, zeta = 0.1): its damped
    // limit is 2 zeta / w = 0.02 s, and at (1 + eps) times it the growth a
    // step is only about 2 zeta^2 eps (4e-4 at eps = 2 %): the radial
    // spring caps the oscillation after a two-fold growth, long before a
    // million-fold, so the million-fold test alone read 1.305 x the theory.
    // The growth-rate test (perturbation.h) brings every explicit method
    // within 3 %, and the record carries the rates it judged by.
    const fs::path suite = dir / "rate.json", out = dir / "out.jsonl";
    std::ofstream(suite) << R"({"name": "rate", "groups": [{"kind": "stability", "scenes": ["damped_oscillator"],
        "engines": {"core": ["euler", "midpoint", "rk4"]}, "dt_max": 1}]})";
    const Result r = run({"run", suite.string(), "--out", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, json_t *> by_id = records_by_id(out);
    for (const char *m : {"euler", "midpoint", "rk4"}) {
        json_t *c = by_id[std::string("stability|damped_oscillator|core|") + m + "|max=1"];
        ASSERT_NE(c, nullptr) << m;
        const double limit = json_number_value(json_object_get(c, "limit_dt"));
        const double theory = json_number_value(json_object_get(c, "theory_dt"));
        EXPECT_NEAR(limit / theory, 1.0, 0.03) << m << ": " << limit << " vs " << theory;  // the issue's goal
        // accepted: a growth over the run's last two thirds below 1.5 x, i.e.
        // at most ln(1.5) over the 1333 steps between the thirds' centres
        const double at_limit = json_number_value(json_object_get(c, "growth_per_step"));
        EXPECT_LE(at_limit, std::exp(std::log(1.5) / 1333.0)) << m;
        EXPECT_TRUE(json_is_number(json_object_get(c, "own_growth_per_step"))) << m;
    }
    // forward Euler just past its limit: growing, but by under 1 % a step
    const double past = json_number_value(json_object_get(
        by_id["stability|damped_oscillator|core|euler|max=1"], "unbounded_growth_per_step"));
    EXPECT_GT(past, 1.0);
    EXPECT_LT(past, 1.01);
    for (auto &kv : by_id)
        json_decref(kv.second);
}

// A stiffness sweep on the undamped-theory oscillator: every spring gets
// each k, the measured limit follows 2/omega = 2 sqrt(m/k) (so a 100-fold
// k is a 10-fold smaller dt), and the theory the harness reports is that
// formula with omega_max from its own eigenvalue estimate.
TEST_F(Cli, StiffnessSweepFollowsTheLinearLimit)
{
    const std::string suite = write_scene("stiff.json", R"({"name": "stiff", "groups": [
        {"kind": "stiffness", "scenes": ["spring_oscillator"], "engines": {"core": ["symplectic_euler", "implicit_euler"]},
         "k": [100, 10000], "dt_max": 8}]})");
    const fs::path out = dir / "out.jsonl";
    const Result r = run({"run", suite, "--out", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, json_t *> by_id = records_by_id(out);
    ASSERT_EQ(by_id.size(), 4u);
    const char *se100 = "stiffness|spring_oscillator|core|symplectic_euler|k=100|max=8";
    const char *se1e4 = "stiffness|spring_oscillator|core|symplectic_euler|k=10000|max=8";
    ASSERT_TRUE(by_id.count(se100) && by_id.count(se1e4));
    for (const char *id : {se100, se1e4}) {
        json_t *c = by_id[id];
        ASSERT_STREQ(json_string_value(json_object_get(c, "status")), "ok") << id;
        const double k = json_number_value(json_object_get(c, "k"));
        const double theory = json_number_value(json_object_get(c, "theory_dt"));
        EXPECT_STREQ(json_string_value(json_object_get(c, "theory")), "limit");
        EXPECT_NEAR(theory, 2.0 / std::sqrt(k), 1e-9 * theory) << id;  // m = 1 kg, anchor pinned
        // undamped: symplectic Euler's limit is 2/omega itself, found to the search's 1 %
        const double limit = json_number_value(json_object_get(c, "limit_dt"));
        EXPECT_GT(limit, 0.98 * theory) << id;
        EXPECT_LE(limit, theory * 1.0001) << id;
    }
    const double ratio = json_number_value(json_object_get(by_id[se100], "limit_dt")) /
                         json_number_value(json_object_get(by_id[se1e4], "limit_dt"));
    EXPECT_NEAR(ratio, 10.0, 0.2);
    json_t *imp = by_id["stiffness|spring_oscillator|core|implicit_euler|k=10000|max=8"];
    ASSERT_NE(imp, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(imp, "theory")), "unconditional");
    EXPECT_TRUE(json_is_null(json_object_get(imp, "limit_dt")));  // bounded at every dt tried
    for (auto &kv : by_id)
        json_decref(kv.second);
}

// The energy series of an accuracy case on a conservative scene, checked
// against RK4's closed form on the oscillator: R(z) = 1 + z + z^2/2 + z^3/6 +
// z^4/24 gives |R(i h w)|^2 = 1 - (h w)^6/72 + (h w)^8/576, so after n steps
// E/E0 = |R|^(2n) exactly (spring_oscillator: linear along the spring, w = 10 rad/s).
TEST_F(Cli, AccuracyCasesRecordEnergyAgainstTime)
{
    const fs::path out = dir / "out.jsonl";
    ASSERT_EQ(run({"run", "smoke", "--out", out.string()}).status, 0);
    std::map<std::string, json_t *> by_id = records_by_id(out);
    json_t *rk4 = by_id["accuracy|spring_oscillator|core|rk4|dt=0.01"];
    ASSERT_NE(rk4, nullptr);
    json_t *t = json_object_get(rk4, "energy_t"), *e = json_object_get(rk4, "energy_rel");
    ASSERT_EQ(json_array_size(t), 41u);
    ASSERT_EQ(json_array_size(e), 41u);
    EXPECT_EQ(json_number_value(json_array_get(e, 0)), 0.0);
    for (size_t k = 0; k < 41; ++k) {
        const double steps = json_number_value(json_array_get(t, k)) / 0.01;
        const double expected = std::pow(1.0 - std::pow(0.1, 6) / 72.0 + std::pow(0.1, 8) / 576.0, steps) - 1.0;
        EXPECT_NEAR(json_number_value(json_array_get(e, k)), expected, 1e-6 * std::fabs(expected) + 1e-15) << k;
    }
    for (auto &kv : by_id)
        json_decref(kv.second);
}

TEST_F(Cli, ScenesWithoutAClosedFormAreMeasuredAgainstTheConvergedReference)
{
    // chain has no closed form: its accuracy cases name the converged rk4
    // reference, keep it in references/ beside the results (one file, for
    // every case), and rk4's error falls 16x when dt halves.
    const fs::path suite = dir / "chain.json", out = dir / "out.jsonl";
    std::ofstream(suite) << R"({"name": "chain", "groups": [{"kind": "accuracy", "scenes": ["chain"],
        "engines": {"core": ["rk4", "symplectic_euler"]}, "dt": [0.002, 0.001], "repeats": 1}]})";
    const Result r = run({"run", suite.string(), "--out", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, json_t *> by_id = records_by_id(out);
    ASSERT_EQ(by_id.size(), 4u);
    for (auto &kv : by_id) {
        const char *ref = json_string_value(json_object_get(kv.second, "reference"));
        ASSERT_NE(ref, nullptr) << kv.first;
        EXPECT_EQ(std::string(ref).rfind("converged: core rk4 at dt = ", 0), 0u) << ref;
        EXPECT_EQ(json_integer_value(json_object_get(kv.second, "reference_times")), 21) << kv.first;
    }
    const double coarse = json_number_value(json_object_get(by_id["accuracy|chain|core|rk4|dt=0.002"], "max_pos"));
    const double fine = json_number_value(json_object_get(by_id["accuracy|chain|core|rk4|dt=0.001"], "max_pos"));
    EXPECT_NEAR(std::log2(coarse / fine), 4.0, 0.15) << coarse << " " << fine;
    // one table for every case, and (where Simbody is built) one check of it
    size_t tables = 0, checks = 0;
    for (const auto &f : fs::directory_iterator(dir / "references")) {
        const std::string name = f.path().filename().string();
        checks += name.size() > 11 && name.compare(name.size() - 11, 11, "-check.json") == 0;
        tables += f.path().extension() == ".json";
    }
    EXPECT_EQ(tables - checks, 1u);
    EXPECT_LE(checks, 1u);
    const char *check = json_string_value(json_object_get(by_id["accuracy|chain|core|rk4|dt=0.001"], "reference_check"));
    ASSERT_NE(check, nullptr);
    if (checks == 1)
        EXPECT_EQ(std::string(check).rfind("simbody rk_merson (error-controlled to 1e-12): within ", 0), 0u) << check;
    else
        EXPECT_STREQ(check, "not checked: engine simbody is not loaded");
    for (auto &kv : by_id)
        json_decref(kv.second);
}

TEST_F(Cli, ExtremeCasesRecordEveryOutcome)
{
    // Coincident spring ends must not make NaN; k = 1e9 at dt = 1e-3 kills
    // symplectic Euler (limit 2/omega = 6.3e-5 s) but not backward Euler;
    // a 2-D engine rejects a 3-D scene with its reason.
    const fs::path suite = dir / "extreme.json", out = dir / "out.jsonl";
    std::ofstream(suite) << R"({"name": "x", "groups": [
        {"kind": "extreme", "scenes": ["extreme_coincident_ends"], "engines": {"core": ["rk4", "implicit_euler"]},
         "dt": [0.01], "shows": "coincident"},
        {"kind": "extreme", "scenes": ["extreme_stiff_spring"], "engines": {"core": ["symplectic_euler", "implicit_euler"],
         "box2d": ["forces"]}, "dt": [0.001], "shows": "stiff"},
        {"kind": "extreme", "scenes": ["extreme_offset"], "engines": {"core": ["rk4"]}, "dt": [0.001],
         "baseline": "spring_oscillator", "shows": "offset"},
        {"kind": "extreme", "scenes": ["extreme_offset_2d"], "engines": {"box2d": ["forces"]}, "dt": [0.001],
         "baseline": "spring_oscillator_2d", "shows": "offset in float"}]})";
    const Result r = run({"run", suite.string(), "--out", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, json_t *> by_id = records_by_id(out);
    auto status_of = [&](const std::string &id) {
        json_t *j = by_id[id];
        return j ? std::string(json_string_value(json_object_get(j, "status"))) : std::string("missing");
    };
    for (const char *m : {"rk4", "implicit_euler"}) {
        const std::string id = std::string("extreme|extreme_coincident_ends|core|") + m + "|dt=0.01";
        ASSERT_EQ(status_of(id), "ok") << id;
        json_t *x = json_object_get(by_id[id], "final_x");
        ASSERT_EQ(json_array_size(x), 3u);
        for (size_t d = 0; d < 3; ++d)
            EXPECT_TRUE(std::isfinite(json_number_value(json_array_get(x, d)))) << id;
        // with no direction the spring has no force: the ends stay exactly put
        EXPECT_EQ(json_number_value(json_object_get(by_id[id], "max_displacement")), 0.0) << id;
    }
    const std::string blown = status_of("extreme|extreme_stiff_spring|core|symplectic_euler|dt=0.001");
    EXPECT_TRUE(blown == "diverged" || blown == "unstable") << blown;
    EXPECT_NE(std::string(json_string_value(json_object_get(
                  by_id["extreme|extreme_stiff_spring|core|symplectic_euler|dt=0.001"], "status_detail")))
                  .find("at step"),
              std::string::npos);
    EXPECT_EQ(status_of("extreme|extreme_stiff_spring|core|implicit_euler|dt=0.001"), "ok");
    EXPECT_EQ(status_of("extreme|extreme_stiff_spring|box2d|forces|dt=0.001"), "rejected");
    EXPECT_NE(std::string(json_string_value(json_object_get(by_id["extreme|extreme_stiff_spring|box2d|forces|dt=0.001"],
                                                            "status_detail")))
                  .find("cannot express"),
              std::string::npos);
    // The 1e6 m offset costs digits, recorded against the run at the origin:
    // a little in double, where rk4's own error is near the 1e-10 m that
    // double resolves at 1e6 m; most of them in Box2D's float (a float step
    // at 1e6 m is 0.0625 m, against a 0.1 m amplitude).
    for (const char *id : {"extreme|extreme_offset|core|rk4|dt=0.001", "extreme|extreme_offset_2d|box2d|forces|dt=0.001"}) {
        json_t *offset = by_id[id];
        ASSERT_NE(offset, nullptr) << id;
        EXPECT_EQ(status_of(id), "ok") << id;
        const double lost = json_number_value(json_object_get(offset, "digits_lost"));
        const double here = json_number_value(json_object_get(offset, "max_pos"));
        const double origin = json_number_value(json_object_get(offset, "baseline_max_pos"));
        EXPECT_NEAR(lost, std::log10(here / origin), 1e-12) << id;
        EXPECT_GT(lost, 0.0) << id;
    }
    EXPECT_GT(json_number_value(json_object_get(by_id["extreme|extreme_offset_2d|box2d|forces|dt=0.001"], "max_pos")),
              1e-2);
    for (auto &kv : by_id)
        json_decref(kv.second);
}

TEST_F(Cli, AParticleThrownAwayIsUnstableEvenWithoutAReference)
{
    // The runaway plugin keeps every particle at its start but throws the
    // last one to x = 1e20 m at step 10: finite throughout, on a scene with
    // no closed form. Every kind judges it by the same bound: 10 x the
    // scene's free-flight size (here the 0.1 m rest length: nothing moves
    // in free flight without gravity or velocity) from the start.
    const fs::path suite = dir / "runaway.json", out = dir / "out.jsonl";
    std::ofstream(suite) << R"({"name": "x", "groups": [
        {"kind": "extreme", "scenes": ["extreme_coincident_ends"], "engines": {"runaway": ["only"]},
         "dt": [0.01], "shows": "one particle thrown away"},
        {"kind": "accuracy", "scenes": ["extreme_coincident_ends"], "engines": {"runaway": ["only"]}, "dt": [0.01]}]})";
    const Result r = run({"run", suite.string(), "--out", out.string(), "--plugin", plugin("runaway")});
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, json_t *> by_id = records_by_id(out);
    for (const char *id : {"extreme|extreme_coincident_ends|runaway|only|dt=0.01",
                           "accuracy|extreme_coincident_ends|runaway|only|dt=0.01"}) {
        ASSERT_NE(by_id[id], nullptr) << id;
        EXPECT_EQ(std::string(json_string_value(json_object_get(by_id[id], "status"))), "unstable") << id;
        EXPECT_EQ(std::string(json_string_value(json_object_get(by_id[id], "status_detail"))),
                  "particle 1 is 1e+20 m from its start, beyond 10 x the scene's free-flight size (0.1 m), "
                  "at step 10 (t = 0.1 s)")
            << id;
    }
    EXPECT_EQ(json_number_value(json_object_get(by_id["extreme|extreme_coincident_ends|runaway|only|dt=0.01"], "bound")),
              1.0);
    for (auto &kv : by_id)
        json_decref(kv.second);
}

TEST_F(Cli, TunnellingWithAndWithoutContinuousCollisionDetection)
{
    // 1000 m/s at a thin wall, 1 m per step, no step landing in the wall:
    // the core's back-up finds the crossing and projection does not; each
    // engine tunnels without its continuous collision detection and bounces
    // with it; ODE has none and rejects ccd=on with its reason.
    const fs::path suite = dir / "tunnel.json", out = dir / "out.jsonl";
    std::ofstream(suite) << R"({"name": "t", "groups": [
        {"kind": "extreme", "scenes": ["extreme_tunnelling", "extreme_tunnelling_project"],
         "engines": {"core": ["rk4"]}, "dt": [0.001]},
        {"kind": "extreme", "scenes": ["extreme_tunnelling"], "engines": {"ode": ["forces"], "bullet": ["forces"]},
         "dt": [0.001], "options": {"ccd": "off"}},
        {"kind": "extreme", "scenes": ["extreme_tunnelling"], "engines": {"ode": ["forces"], "bullet": ["forces"]},
         "dt": [0.001], "options": {"ccd": "on"}},
        {"kind": "extreme", "scenes": ["extreme_tunnelling_2d"], "engines": {"box2d": ["forces"]},
         "dt": [0.001], "options": {"ccd": "off"}},
        {"kind": "extreme", "scenes": ["extreme_tunnelling_2d"], "engines": {"box2d": ["forces"]},
         "dt": [0.001], "options": {"ccd": "on"}}]})";
    const Result r = run({"run", suite.string(), "--out", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, json_t *> by_id = records_by_id(out);
    auto final_x = [&](const std::string &id) {
        json_t *j = by_id[id];
        EXPECT_NE(j, nullptr) << id;
        return j ? json_number_value(json_array_get(json_object_get(j, "final_x"), 0)) : NAN;
    };
    EXPECT_LT(final_x("extreme|extreme_tunnelling|core|rk4|dt=0.001"), 0.0);
    EXPECT_GT(final_x("extreme|extreme_tunnelling_project|core|rk4|dt=0.001"), 0.01);
    EXPECT_GT(final_x("extreme|extreme_tunnelling|ode|forces|dt=0.001|ccd=off"), 0.01);
    EXPECT_GT(final_x("extreme|extreme_tunnelling|bullet|forces|dt=0.001|ccd=off"), 0.01);
    EXPECT_LT(final_x("extreme|extreme_tunnelling|bullet|forces|dt=0.001|ccd=on"), 0.0);
    EXPECT_GT(final_x("extreme|extreme_tunnelling_2d|box2d|forces|dt=0.001|ccd=off"), 0.05);
    EXPECT_LT(final_x("extreme|extreme_tunnelling_2d|box2d|forces|dt=0.001|ccd=on"), 0.0);
    json_t *ode_on = by_id["extreme|extreme_tunnelling|ode|forces|dt=0.001|ccd=on"];
    ASSERT_NE(ode_on, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(ode_on, "status")), "rejected");
    EXPECT_STREQ(json_string_value(json_object_get(ode_on, "status_detail")),
                 "engine ode has no continuous collision detection (ccd=on)");
    EXPECT_STREQ(json_string_value(json_object_get(json_object_get(ode_on, "options"), "ccd")), "on");
    for (auto &kv : by_id)
        json_decref(kv.second);

    // Options belong to accuracy and extreme groups only, and must be strings or numbers.
    std::ofstream(suite, std::ios::trunc) << R"({"groups": [{"kind": "stability", "scenes": ["drag_decay"],
        "engines": {"core": ["rk4"]}, "options": {"tol": 1e-6}}]})";
    Result bad = run({"run", suite.string(), "--out", (dir / "bad.jsonl").string()});
    EXPECT_EQ(bad.status, 1);
    EXPECT_EQ(bad.err, "stepbench: " + suite.string() +
                           ": groups[0].options: only accuracy, stand_limit, extreme and determinism groups take options\n");
    // a horizon belongs to self_convergence groups only
    std::ofstream(suite, std::ios::trunc) << R"({"groups": [{"kind": "convergence", "scenes": ["drag_decay"],
        "engines": {"core": ["rk4"]}, "horizon": 1}]})";
    bad = run({"run", suite.string(), "--out", (dir / "bad.jsonl").string()});
    EXPECT_EQ(bad.status, 1);
    EXPECT_EQ(bad.err, "stepbench: " + suite.string() + ": groups[0].horizon: only self_convergence groups take it\n");
    std::ofstream(suite, std::ios::trunc) << R"({"groups": [{"kind": "accuracy", "scenes": ["drag_decay"],
        "engines": {"core": ["rk4"]}, "dt": [0.1], "options": {"tol": [1]}}]})";
    bad = run({"run", suite.string(), "--out", (dir / "bad.jsonl").string()});
    EXPECT_EQ(bad.status, 1);
    EXPECT_EQ(bad.err, "stepbench: " + suite.string() +
                           ": groups[0].options.tol: expected a string (under 64 characters) or a number, got an array\n");
    EXPECT_FALSE(fs::exists(dir / "bad.jsonl"));
}

TEST_F(Cli, StabilityWithoutAClosedFormIsBoundedByTheConvergedReference)
{
    // chain has no closed form: the search bounds the error against the
    // converged rk4 table, and symplectic Euler's limit is the damped
    // linear theory's (measured 1.005; the bound alone let a slowly
    // growing run pass up to 1.04 — the perturbation test stops that).
    const fs::path suite = dir / "st.json", out = dir / "out.jsonl";
    std::ofstream(suite) << R"({"name": "st", "groups": [{"kind": "stability", "scenes": ["chain"],
        "engines": {"core": ["symplectic_euler"]}, "dt_max": 1}]})";
    const Result r = run({"run", suite.string(), "--out", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, json_t *> by_id = records_by_id(out);
    json_t *c = by_id["stability|chain|core|symplectic_euler|max=1"];
    ASSERT_NE(c, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(c, "status")), "ok");
    const std::string criterion = json_string_value(json_object_get(c, "criterion"));
    EXPECT_EQ(criterion.rfind("finite, and within 10 x the scene size (", 0), 0u) << criterion;
    EXPECT_NE(criterion.find(" m) of the converged rk4 reference over the scene's duration"), std::string::npos);
    const double limit = json_number_value(json_object_get(c, "limit_dt"));
    const double theory = json_number_value(json_object_get(c, "theory_dt"));
    EXPECT_NEAR(limit / theory, 1.0, 0.03) << limit << " vs " << theory;  // the issue's +-3 %
    for (auto &kv : by_id)
        json_decref(kv.second);
}
