// stepbench run: worker isolation (crashes and hangs recorded, the suite
// goes on), kill-and-resume losing nothing, shards, suite validation.
#include "cli_support.h"

#include <signal.h>

#include <chrono>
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
}

TEST_F(Cli, SuiteFilesAreValidatedWithTheirPath)
{
    struct Case { std::string json, message; };
    const std::vector<Case> cases = {
        {R"({"groups": [{"kind": "speed"}]})",
         ": groups[0].kind: expected one of \"accuracy\", \"convergence\", \"stability\", \"pairs\", got \"speed\""},
        {R"({"groups": [{"kind": "accuracy", "scenes": ["free_fall"], "engines": {"core": ["rk4"]}, "dt": [0.1], "colour": 1}]})",
         ": groups[0].colour: unknown field; expected one of kind, scenes, engines, dt, repeats, base_steps, levels, dt_max, n, dim"},
        {R"({"groups": [{"kind": "accuracy", "scenes": ["nowhere"], "engines": {"core": ["rk4"]}, "dt": [0.1]}]})",
         ": groups[0].scenes[0]: no scene \"nowhere\" (looked for " STEPBENCH_SOURCE_DIR "/benchmarks/scenes/nowhere.json)"},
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
