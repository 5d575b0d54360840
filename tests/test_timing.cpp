// Timing of suite cases: the inner-run rule, the times a record keeps, the
// round-robin order in which a timing set's repeats run, and what a suite
// run records for its timed cases.
#include <gtest/gtest.h>
#include <jansson.h>

#include <algorithm>
#include <string>
#include <vector>

#include "case_common.h"
#include "case_kind.h"
#include "case_run.h"
#include "support.h"

namespace {

// A timed kind that logs its calls: "begin A", "repeat A", "end A"; case
// "short" takes one repeat only, the others take their `repeats`.
std::vector<std::string> calls;

struct logged {
    const sb_case *c;
    int done;
};

void *log_begin(const sb_case_context *cx)
{
    calls.push_back(std::string("begin ") + cx->c->method);
    return new logged{cx->c, 0};
}

int log_repeat(void *state)
{
    auto *l = static_cast<logged *>(state);
    calls.push_back(std::string("repeat ") + l->c->method);
    ++l->done;
    const int wanted = std::string(l->c->method) == "short" ? 1 : l->c->repeats;
    return l->done < wanted;
}

void log_end(void *state, const sb_case_context *cx)
{
    auto *l = static_cast<logged *>(state);
    calls.push_back(std::string("end ") + cx->c->method);
    sb_case_status(cx->j, "ok", "");
    delete l;
}

const sb_case_timing log_timing = {log_begin, log_repeat, log_end};
const sb_case_kind log_kind = {"logged", SB_CASE_SWEEP_NONE, 1, 0, 0, 3, "failed", nullptr, nullptr, &log_timing};

sb_case logged_case(const char *method)
{
    sb_case c{};
    c.kind = &log_kind;
    std::snprintf(c.id, sizeof c.id, "logged|%s", method);
    std::snprintf(c.engine, sizeof c.engine, "core");  // a loaded engine with pair methods
    std::snprintf(c.method, sizeof c.method, "%s", method);
    c.repeats = 3;
    c.n = 10;
    c.dim = 3;
    return c;
}

}  // namespace

TEST(Timing, InnerRunsMakeEachRepeatAtLeastTheMinimumLong)
{
    EXPECT_EQ(sb_case_inner_runs(SB_CASE_MIN_TIMED_NS), 1);
    EXPECT_EQ(sb_case_inner_runs(10 * SB_CASE_MIN_TIMED_NS), 1);
    EXPECT_EQ(sb_case_inner_runs(SB_CASE_MIN_TIMED_NS / 5), 5);
    EXPECT_EQ(sb_case_inner_runs(SB_CASE_MIN_TIMED_NS / 5 - 1), 6);  // rounds up: 6 runs pass the minimum
    EXPECT_EQ(sb_case_inner_runs(1), SB_CASE_MAX_INNER_RUNS);
    EXPECT_EQ(sb_case_inner_runs(0), SB_CASE_MAX_INNER_RUNS);
    for (uint64_t ns : {1000ull, 37777ull, 999999ull, 2500001ull}) {
        const int inner = sb_case_inner_runs(ns);
        EXPECT_GE(inner * ns, SB_CASE_MIN_TIMED_NS) << ns;
        EXPECT_LT((inner - 1) * ns, SB_CASE_MIN_TIMED_NS) << ns;  // and no more than needed
    }
}

TEST(Timing, TimesKeepEveryRepeatInOrderWithMedianMinAndMax)
{
    sb_case_times t;
    ASSERT_EQ(sb_case_times_init(&t, 5), 0);
    for (uint64_t total : {300ull, 100ull, 500ull, 200ull, 400ull})
        sb_case_times_add(&t, total * 10, 10);  // ten inner runs: per-run times 30, 10, 50, 20, 40
    sb_case_times_add(&t, 1, 1);                // a sixth repeat does not fit and is not kept
    char *text = nullptr;
    size_t length = 0;
    FILE *out = open_memstream(&text, &length);
    sb_json j;
    sb_json_begin(&j, out);
    sb_json_object(&j);
    sb_case_times_write(&j, "wall_ns", &t);
    sb_json_end_object(&j);
    std::fclose(out);
    EXPECT_STREQ(text, R"({"wall_ns":300,"wall_ns_min":100,"wall_ns_max":500,"wall_ns_repeats":[300,100,500,200,400]})");
    std::free(text);
    sb_case_times_free(&t);
}

TEST(Timing, ASetRunsItsRepeatsRoundRobinAfterEveryWarmUp)
{
    calls.clear();
    const sb_case a = logged_case("A"), b = logged_case("B"), s = logged_case("short");
    const sb_case *set[] = {&a, &s, &b};
    char *text = nullptr;
    size_t length = 0;
    FILE *out = open_memstream(&text, &length);
    ASSERT_EQ(sb_run_case_set(set, 3, &sbtest::host(), out), 0);
    std::fclose(out);
    // rounds alternate their order (A B, B A, ...), so a drift steady over
    // a round falls on neighbours alike
    const std::vector<std::string> expected = {
        "begin A",  "begin short", "begin B",                     // every warm-up first
        "repeat A", "repeat short", "repeat B",                   // repeat 1 of each, forwards
        "repeat B", "repeat A",                                   // repeat 2 backwards; "short" did one
        "repeat A", "repeat B",                                   // repeat 3 forwards again
        "end A",    "end short",    "end B"};                     // records in the order given
    EXPECT_EQ(calls, expected);
    const std::string lines = text;
    std::free(text);
    EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 3);
    EXPECT_LT(lines.find("\"case\":\"logged|A\""), lines.find("\"case\":\"logged|short\""));
    EXPECT_LT(lines.find("\"case\":\"logged|short\""), lines.find("\"case\":\"logged|B\""));
}

TEST(Timing, CasesOfOneGroupAtOnePointAreTimedTogether)
{
    const std::string text = R"({"groups": [
        {"kind": "accuracy", "scenes": ["spring_oscillator"], "engines": {"core": ["rk4", "euler"], "ode": ["forces"]},
         "dt": [0.01, 0.001]},
        {"kind": "accuracy", "scenes": ["spring_oscillator"], "engines": {"core": ["verlet"]}, "dt": [0.01]},
        {"kind": "stability", "scenes": ["drag_decay"], "engines": {"core": ["rk4", "euler"]}},
        {"kind": "pairs", "n": [100, 200], "engines": {"core": ["brute", "sphere_tree"]}}]})";
    sb_suite suite;
    char err[512];
    ASSERT_EQ(sb_suite_parse(text.data(), text.size(), "sets.json", &sbtest::host(),
                             STEPBENCH_SOURCE_DIR "/benchmarks/scenes", &suite, err, sizeof err),
              0)
        << err;
    auto find = [&](const std::string &id) -> const sb_case * {
        for (size_t k = 0; k < suite.count; ++k)
            if (id == suite.cases[k].id)
                return &suite.cases[k];
        ADD_FAILURE() << "no case " << id;
        return &suite.cases[0];
    };
    const sb_case *rk4 = find("accuracy|spring_oscillator|core|rk4|dt=0.01");
    EXPECT_TRUE(sb_case_same_timing_set(rk4, find("accuracy|spring_oscillator|core|euler|dt=0.01")));
    EXPECT_TRUE(sb_case_same_timing_set(rk4, find("accuracy|spring_oscillator|ode|forces|dt=0.01")));
    EXPECT_FALSE(sb_case_same_timing_set(rk4, find("accuracy|spring_oscillator|core|euler|dt=0.001")));  // other dt
    EXPECT_FALSE(sb_case_same_timing_set(rk4, find("accuracy|spring_oscillator|core|verlet|dt=0.01")));  // other group
    EXPECT_FALSE(sb_case_same_timing_set(find("stability|drag_decay|core|rk4|max=1"),
                                         find("stability|drag_decay|core|euler|max=1")));  // not a timed kind
    EXPECT_TRUE(sb_case_same_timing_set(find("pairs|3d|core|brute|n=100"), find("pairs|3d|core|sphere_tree|n=100")));
    EXPECT_FALSE(sb_case_same_timing_set(find("pairs|3d|core|brute|n=100"), find("pairs|3d|core|brute|n=200")));
    sb_suite_free(&suite);
}

TEST(Timing, AnAccuracyRecordKeepsEveryRepeatAndItsInnerRuns)
{
    const std::string text = R"({"groups": [{"kind": "accuracy", "scenes": ["spring_oscillator"],
        "engines": {"core": ["symplectic_euler"]}, "dt": [0.01], "repeats": 4}]})";
    sb_suite suite;
    char err[512];
    ASSERT_EQ(sb_suite_parse(text.data(), text.size(), "one.json", &sbtest::host(),
                             STEPBENCH_SOURCE_DIR "/benchmarks/scenes", &suite, err, sizeof err),
              0)
        << err;
    char *line = nullptr;
    size_t length = 0;
    FILE *out = open_memstream(&line, &length);
    sb_run_case(&suite.cases[0], &sbtest::host(), out);
    std::fclose(out);
    json_error_t e;
    json_t *r = json_loads(line, 0, &e);
    ASSERT_NE(r, nullptr) << line;
    EXPECT_STREQ(json_string_value(json_object_get(r, "status")), "ok");
    json_t *walls = json_object_get(r, "wall_ns_repeats");
    ASSERT_EQ(json_array_size(walls), 4u);
    std::vector<long long> sorted;
    for (size_t k = 0; k < 4; ++k)
        sorted.push_back(json_integer_value(json_array_get(walls, k)));
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(json_integer_value(json_object_get(r, "wall_ns")), sorted[2]);  // the upper median
    EXPECT_EQ(json_integer_value(json_object_get(r, "wall_ns_min")), sorted[0]);
    EXPECT_EQ(json_integer_value(json_object_get(r, "wall_ns_max")), sorted[3]);
    EXPECT_EQ(json_integer_value(json_object_get(r, "repeats")), 4);
    // 1000 steps of one particle take far under the minimum: the run is repeated
    const long long inner = json_integer_value(json_object_get(r, "inner_runs"));
    EXPECT_GT(inner, 1);
    EXPECT_EQ(json_integer_value(json_object_get(r, "steps")), 1000);
    EXPECT_EQ(json_integer_value(json_object_get(r, "steps_timed")), 1000 * inner * 4);
    json_decref(r);
    std::free(line);
    sb_suite_free(&suite);
}
