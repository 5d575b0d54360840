// The plugin SDK as an outside engine's developer meets it: stepbench
// installed into a temporary prefix (then moved, so nothing may point back
// at this build or its sources), adapters/example built against it with
// find_package and again with pkg-config alone, a suite run by the
// installed command with the example plugin given by --plugin, and the
// plugin's conformance check.
#include "cli_support.h"

using clitest::Cli;
using clitest::Result;
using clitest::quote;
using clitest::slurp;

namespace {

// The environment of a user who has only the installed tree.
const std::string kClean = "env -u STEPBENCH_PLUGIN_DIR -u STEPBENCH_SCENES_DIR -u STEPBENCH_PYTHON";

double number(json_t *record, const char *key) { return json_number_value(json_object_get(record, key)); }

}  // namespace

TEST_F(Cli, TheInstalledSdkBuildsAnOutsidePluginThatRunsASuiteWithoutTheSourceTree)
{
    const fs::path staged = dir / "staged", prefix = dir / "elsewhere" / "stepbench";
    Result r = run_program(STEPBENCH_CMAKE, {"--install", STEPBENCH_BUILD_DIR, "--prefix", staged.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    fs::create_directories(prefix.parent_path());
    fs::rename(staged, prefix);  // relocated: the tree must find itself, not where it was put
    for (const char *file : {"bin/stepbench", "include/stepbench/plugin.h", "include/stepbench/scene.h",
                             "lib/stepbench/plugins/sb_engine_core.so", "lib/cmake/stepbench/stepbenchConfig.cmake",
                             "lib/pkgconfig/stepbench-plugin.pc", "share/stepbench/scenes/projectile.json",
                             "share/stepbench/suites/default.json", "share/stepbench/reports/make_report.py"})
        EXPECT_TRUE(fs::exists(prefix / file)) << file;
    // None of the directories the command reads from the sources or this build is compiled in.
    // (Source file names are, in debug information and the sanitizers' reports; no lookup uses them.)
    const std::string binary = slurp(prefix / "bin/stepbench");
    for (const std::string dir : {STEPBENCH_SOURCE_DIR "/benchmarks/scenes", STEPBENCH_SOURCE_DIR "/benchmarks/suites",
                                  STEPBENCH_SOURCE_DIR "/reports", STEPBENCH_SOURCE_DIR "/.venv",
                                  STEPBENCH_BUILD_DIR "/lib", STEPBENCH_BUILD_DIR "/share", STEPBENCH_BUILD_DIR "/plugins"})
        EXPECT_EQ(binary.find(dir), std::string::npos) << dir;

    // find_package(stepbench) -> stepbench::plugin, stepbench_add_plugin().
    const fs::path build = dir / "example-build";
    r = run_program(STEPBENCH_CMAKE, {"-S", STEPBENCH_SOURCE_DIR "/adapters/example", "-B", build.string(),
                                      "-DCMAKE_PREFIX_PATH=" + prefix.string(), "-DCMAKE_BUILD_TYPE=Release"});
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    r = run_program(STEPBENCH_CMAKE, {"--build", build.string()});
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    const fs::path plugin = build / "sb_engine_example.so";
    ASSERT_TRUE(fs::exists(plugin));

    // pkg-config alone: the flags point into the prefix and suffice to build it.
    const std::string pc = "PKG_CONFIG_PATH=" + quote((prefix / "lib/pkgconfig").string());
    r = run_program("pkg-config", {"--cflags", "stepbench-plugin"}, pc);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("-I" + prefix.string() + "/lib/pkgconfig/../../include"), std::string::npos) << r.out;
    const fs::path by_hand = dir / "sb_engine_example_pc.so";
    r = run_program("sh", {"-c", "cc $(pkg-config --cflags stepbench-plugin) -shared -o " + quote(by_hand.string()) +
                                     " " + quote(STEPBENCH_SOURCE_DIR "/adapters/example/example_engine.c") + " -lm"},
                    pc);
    ASSERT_EQ(r.status, 0) << r.err;
    const fs::path installed = prefix / "bin/stepbench";
    r = run_program(installed.string(), {"list", "engines", "--plugin", by_hand.string()}, kClean, dir);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("example    1.0"), std::string::npos) << r.out;

    // The suite beside the example, scenes by name from the installed tree.
    const fs::path results = dir / "results.jsonl";
    r = run_program(installed.string(),
                    {"run", STEPBENCH_SOURCE_DIR "/adapters/example/suite.json", "--plugin", plugin.string(), "--out",
                     results.string()},
                    kClean, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    auto records = clitest::records_by_id(results);
    EXPECT_EQ(records.size(), 9u);
    for (const auto &[id, record] : records)
        EXPECT_STREQ(json_string_value(json_object_get(record, "status")), "ok") << id;
    // The same method in the installed core and in the outside plugin: the same errors.
    for (const char *scene : {"projectile", "spring_oscillator"})
        for (const char *dt : {"0.01", "0.001"}) {
            const std::string tail = std::string("|symplectic_euler|dt=") + dt, at = std::string("accuracy|") + scene;
            json_t *core = records[at + "|core" + tail], *example = records[at + "|example" + tail];
            ASSERT_TRUE(core && example) << scene << " " << dt;
            EXPECT_NEAR(number(example, "max_pos"), number(core, "max_pos"), 1e-9 * number(core, "max_pos"))
                << scene << " " << dt;
        }
    json_t *convergence = records["convergence|spring_oscillator|example|symplectic_euler|50x12"];
    ASSERT_TRUE(convergence);
    EXPECT_NEAR(number(convergence, "measured_order"), 1.0, 0.1);
    for (auto &[id, record] : records)
        json_decref(record);

    // The outside plugin passes the installed command's conformance check.
    r = run_program(installed.string(), {"conformance", plugin.string()}, kClean, dir);
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find(" 0 failed"), std::string::npos) << r.out;

    // The installed report script, with a Python that has matplotlib.
    r = run_program(installed.string(), {"report", results.string(), "--out", (dir / "report").string()},
                    kClean + " STEPBENCH_PYTHON=" + quote(STEPBENCH_BUILD_DIR "/share/stepbench/venv/bin/python"), dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(slurp(dir / "report/README.md").find("example"), std::string::npos);
}
