// The determinism kind: two runs of a case, each in a fresh process,
// compared bit for bit — the core is deterministic, a plugin nudged by the
// clock is not, and a case the engine cannot express is skipped.
#include "cli_support.h"

#include "simulate.h"
#include "state_hash.h"
#include "support.h"

using namespace clitest;

TEST_F(Cli, DeterminismTellsADeterministicEngineFromANudgedOne)
{
    const std::string suite = write_scene("det.json", R"({"groups": [
        {"kind": "determinism", "scenes": ["chain", "free_fall"], "engines": {"core": ["rk4", "implicit_euler"]},
         "dt": [0.01]},
        {"kind": "determinism", "scenes": ["free_fall"], "engines": {"nondeterministic": ["only"]}, "dt": [0.01]},
        {"kind": "determinism", "scenes": ["chain"], "engines": {"box2d": ["forces"]}, "dt": [0.01]}]})");
    const fs::path results = dir / "results.jsonl";
    const std::string plugin = std::string(STEPBENCH_TEST_PLUGIN_DIR) + "/nondeterministic.so";
    const Result r = run({"run", suite, "--out", results.string(), "--plugin", plugin});
    ASSERT_EQ(r.status, 0) << r.err;
    auto by_id = records_by_id(results);
    for (const char *id : {"determinism|chain|core|rk4|dt=0.01", "determinism|chain|core|implicit_euler|dt=0.01",
                           "determinism|free_fall|core|rk4|dt=0.01"}) {
        json_t *c = by_id[id];
        ASSERT_NE(c, nullptr) << id;
        EXPECT_STREQ(json_string_value(json_object_get(c, "status")), "ok") << id;
        EXPECT_TRUE(json_is_true(json_object_get(c, "deterministic"))) << id;
        EXPECT_EQ(json_integer_value(json_object_get(c, "differing_coordinates")), 0) << id;
        json_t *hashes = json_object_get(c, "state_hashes");
        ASSERT_EQ(json_array_size(hashes), 2u);
        EXPECT_STREQ(json_string_value(json_array_get(hashes, 0)), json_string_value(json_array_get(hashes, 1)));
    }
    // the hash is the state's: an in-process run of the same case hashes alike
    sbtest::Parsed chain(slurp(STEPBENCH_SOURCE_DIR "/benchmarks/scenes/chain.json"));
    ASSERT_EQ(chain.error, "");
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = 0.01;
    cfg.samples = 2;
    sb_run_result run_here;
    char err[256];
    ASSERT_EQ(sb_simulate(&sbtest::engine("core"), "rk4", &chain.s, &cfg, &run_here, err, sizeof err), 0) << err;
    char hash[17];
    const size_t last = (run_here.sample_count - 1) * run_here.dof;
    sb_state_hash_text(sb_state_hash(run_here.x + last, run_here.v + last, run_here.dof), hash);
    sb_run_result_free(&run_here);
    EXPECT_STREQ(json_string_value(json_array_get(
                     json_object_get(by_id["determinism|chain|core|rk4|dt=0.01"], "state_hashes"), 0)),
                 hash);
    // the nudged plugin: ok runs whose final states differ, by about the nudge times the run
    for (const char *id : {"determinism|free_fall|nondeterministic|only|dt=0.01"}) {
        json_t *c = by_id[id];
        ASSERT_NE(c, nullptr) << id;
        EXPECT_STREQ(json_string_value(json_object_get(c, "status")), "ok") << id;
        EXPECT_TRUE(json_is_false(json_object_get(c, "deterministic"))) << id;
        EXPECT_GT(json_integer_value(json_object_get(c, "differing_coordinates")), 0) << id;
        const double apart = json_number_value(json_object_get(c, "max_difference"));
        EXPECT_GT(apart, 0.0) << id;
        EXPECT_LT(apart, 1e-4) << id;  // nudges under 1e-6 m/s over a run of seconds
    }
    // an engine that cannot express the scene is skipped with its reason, as elsewhere
    json_t *skipped = by_id["determinism|chain|box2d|forces|dt=0.01"];
    ASSERT_NE(skipped, nullptr);
    EXPECT_STREQ(json_string_value(json_object_get(skipped, "status")), "skipped");
    EXPECT_NE(std::string(json_string_value(json_object_get(skipped, "status_detail"))).find("2-D"), std::string::npos)
        << json_string_value(json_object_get(skipped, "status_detail"));
    for (auto &kv : by_id)
        json_decref(kv.second);
    // the runs leave nothing behind
    for (const auto &entry : fs::directory_iterator(fs::temp_directory_path()))
        EXPECT_EQ(entry.path().filename().string().rfind("stepbench-determinism-", 0), std::string::npos)
            << entry.path();
}
