// Broken plugins: each is refused or fails with its own clear message, the
// host survives, and the other engines still run.
#include "cli_support.h"

#include "stepbench/plugin.h"

using namespace clitest;

namespace {

const std::string kScene = std::string(STEPBENCH_SOURCE_DIR) + "/benchmarks/scenes/free_fall.json";

std::string plugin(const std::string &name) { return std::string(STEPBENCH_TEST_PLUGIN_DIR) + "/" + name + ".so"; }

}  // namespace

TEST_F(Cli, BrokenPluginsAreRefusedWithTheirReasonAndTheRestStillRuns)
{
    struct Case { const char *name; std::string message; };
    const std::vector<Case> cases = {
        {"wrong_major", "built for ABI " + std::to_string(SB_ABI_MAJOR + 1) + ".0, this host speaks ABI " +
                            std::to_string(SB_ABI_MAJOR) + "." + std::to_string(SB_ABI_MINOR) + "; not loaded"},
        {"no_entry", "no entry symbol sb_plugin_entry; not loaded"},
        {"truncated", "truncated descriptor ("},
    };
    for (const Case &c : cases) {
        const std::string path = plugin(c.name);
        Result r = run({"list", "engines", "--plugin", path});
        EXPECT_EQ(r.status, 0) << c.name;
        EXPECT_NE(r.out.find("core "), std::string::npos) << c.name << ": the other engines are still listed";
        EXPECT_EQ(r.err.rfind("stepbench: plugin " + path + ": " + c.message, 0), 0u) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
        // Asking for it by name gives the same reason; the core still simulates.
        r = run({"simulate", kScene, "--engine", c.name, "--method", "only", "--dt", "0.01", "--plugin", path});
        EXPECT_EQ(r.status, 1) << c.name;
        EXPECT_EQ(r.err.rfind(std::string("stepbench: no engine \"") + c.name + "\": plugin " + path + ": " + c.message, 0),
                  0u)
            << r.err;
        r = run({"simulate", kScene, "--engine", "core", "--method", "rk4", "--dt", "0.01", "--samples", "0",
                 "--plugin", path});
        EXPECT_EQ(r.status, 0) << c.name << ": " << r.err;
    }
}

TEST_F(Cli, CreateAndStepErrorsEndTheRunWithTheirMessage)
{
    Result r = run({"simulate", kScene, "--engine", "create_error", "--method", "only", "--dt", "0.01", "--plugin",
                    plugin("create_error"), "--out", (dir / "out.json").string()});
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err, "stepbench: create failed: create_error refuses every scene (test plugin)\n");
    EXPECT_TRUE(leftovers("").empty());

    r = run({"simulate", kScene, "--engine", "step_error", "--method", "only", "--dt", "0.01", "--plugin",
             plugin("step_error"), "--out", (dir / "out.json").string()});
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err, "stepbench: step 5 failed: step_error fails its fifth step (test plugin)\n");
    EXPECT_TRUE(leftovers("").empty());

    // The same engine works up to there: 4 steps are fine.
    r = run({"simulate", kScene, "--engine", "step_error", "--method", "only", "--dt", "0.01", "--duration", "0.04",
             "--plugin", plugin("step_error")});
    EXPECT_EQ(r.status, 0) << r.err;
}

TEST_F(Cli, PluginsCanComeFromTheEnvironment)
{
    ::setenv("STEPBENCH_PLUGINS", plugin("step_error").c_str(), 1);
    const Result r = run({"list", "engines"});
    ::unsetenv("STEPBENCH_PLUGINS");
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("step_error "), std::string::npos) << r.out;
}
