// stepbench compare: the Mann–Whitney interval against its closed forms,
// and the command on synthetic results whose answer is known (equal,
// clearly slower, noise only, status flips, other machines), bad input,
// a CI-style gate on two real runs of a suite, and A/B runs (run
// --baseline, compare --ab).
#include "cli_support.h"

#include <cmath>
#include <set>

#include "ratio_interval.h"

using namespace clitest;

namespace {

// A results file: a machine record, then one accuracy case per entry of
// `times` (its repeats, ns) with max error `error`, then `extra` lines.
std::string results(const std::vector<std::vector<double>> &times, const std::string &extra = "",
                    const std::string &cpu = "Test CPU", int cores = 2, double error = 1e-6)
{
    std::string text = R"({"record": "machine", "suite": "synthetic", "jobs": 1, "cpu": ")" + cpu +
                       R"(", "cores": )" + std::to_string(cores) +
                       R"(, "memory_bytes": 1000, "kernel": "k", "compiler": "gcc 12.2.0", "commit": "c0ffee",
                          "date": "2026-12-16T00:00:00Z", "engines": [{"name": "core", "version": "0.1.0",
                          "precision": "double"}]})";
    text.erase(std::remove(text.begin(), text.end(), '\n'), text.end());
    text += "\n";
    for (size_t k = 0; k < times.size(); ++k) {
        std::vector<double> sorted = times[k];
        std::sort(sorted.begin(), sorted.end());
        std::string list;
        for (double t : times[k])
            list += (list.empty() ? "" : ",") + std::to_string((long long)t);
        char errtext[32];
        std::snprintf(errtext, sizeof errtext, "%.17g", error);
        text += R"({"case": "accuracy|s|core|m)" + std::to_string(k) + R"(|dt=0.01", "kind": "accuracy", )"
                R"("status": "ok", "status_detail": "", "wall_ns": )" +
                std::to_string((long long)sorted[sorted.size() / 2]) + R"(, "wall_ns_repeats": [)" + list +
                R"(], "repeats": )" + std::to_string(times[k].size()) + R"(, "max_pos": )" + errtext + "}\n";
    }
    return text + extra;
}

std::vector<double> scaled(const std::vector<double> &t, double by)
{
    std::vector<double> out;
    for (double x : t)
        out.push_back(x * by);
    return out;
}

const std::vector<double> base = {100000, 103000, 98000, 101000, 99500};

}  // namespace

TEST(RatioInterval, ThreeAgainstThreeIsTheWholeRangeAtNinetyPercent)
{
    const double old_t[] = {1.0, 2.0, 3.0}, new_t[] = {2.0, 4.0, 6.0};
    sb_ratio r;
    ASSERT_EQ(sb_ratio_interval(old_t, 3, new_t, 3, 0.95, &r), 0);
    // P(U = 0) = 1/C(6, 3) = 1/20 > 0.025: k = 1, coverage 1 - 2/20
    EXPECT_DOUBLE_EQ(r.confidence, 0.9);
    EXPECT_DOUBLE_EQ(r.low, 2.0 / 3.0);  // the smallest new/old ratio
    EXPECT_DOUBLE_EQ(r.high, 6.0);       // the largest
    // new = 2 x old exactly: the pairwise ratios are 2 x_j/x_i, log-symmetric about 2
    EXPECT_NEAR(r.estimate, 2.0, 1e-12);
}

TEST(RatioInterval, FiveAgainstFiveTakesTheThirdFromEachEnd)
{
    // P(U <= 2) = 4/252 <= 0.025 < P(U <= 3) = 7/252: k = 3, coverage 1 - 8/252
    const double old_t[] = {1, 1, 1, 1, 1};
    const double new_t[] = {1.1, 1.2, 1.3, 1.4, 1.5};
    sb_ratio r;
    ASSERT_EQ(sb_ratio_interval(old_t, 5, new_t, 5, 0.95, &r), 0);
    EXPECT_NEAR(r.confidence, 1.0 - 8.0 / 252.0, 1e-12);
    // 25 ratios: each new value five times; the 3rd smallest is 1.1, the 3rd largest 1.5
    EXPECT_DOUBLE_EQ(r.low, 1.1);
    EXPECT_DOUBLE_EQ(r.high, 1.5);
    EXPECT_DOUBLE_EQ(r.estimate, 1.3);
    // at 90 %: P(U <= 4) = 12/252 <= 0.05 < P(U <= 5) = 19/252, k = 5: the 5th from each end
    ASSERT_EQ(sb_ratio_interval(old_t, 5, new_t, 5, 0.90, &r), 0);
    EXPECT_NEAR(r.confidence, 1.0 - 24.0 / 252.0, 1e-12);
    EXPECT_DOUBLE_EQ(r.low, 1.1);
    EXPECT_DOUBLE_EQ(r.high, 1.5);
}

TEST(RatioInterval, PairedRatiosTakeTheSignTestInterval)
{
    // Nine rounds; each pair's ratio new_i / old_i. Sorted: 0.8, 1.1, 1.15,
    // 1.2, 1.2, 1.25, 1.3, 1.35, 1.9: the median 1.2. B ~ Binomial(9, 1/2):
    // [r_(1), r_(9)] covers 1 - 2/512, [r_(2), r_(8)] 1 - 2 (1 + 9)/512 =
    // 96.1 %, [r_(3), r_(7)] 1 - 2 (1 + 9 + 36)/512 = 82.0 %.
    const double old_t[] = {10, 10, 10, 20, 20, 20, 40, 40, 40};  // the machine's drift, round by round
    const double new_t[] = {12, 8, 11.5, 24, 25, 38, 44, 52, 54};
    sb_ratio r;
    ASSERT_EQ(sb_paired_ratio_interval(old_t, new_t, 9, 0.95, &r), 0);
    EXPECT_DOUBLE_EQ(r.estimate, 1.2);
    EXPECT_NEAR(r.confidence, 1.0 - 20.0 / 512.0, 1e-12);
    EXPECT_DOUBLE_EQ(r.low, 1.1);
    EXPECT_DOUBLE_EQ(r.high, 1.35);
    ASSERT_EQ(sb_paired_ratio_interval(old_t, new_t, 9, 0.8, &r), 0);
    EXPECT_NEAR(r.confidence, 1.0 - 92.0 / 512.0, 1e-12);
    EXPECT_DOUBLE_EQ(r.low, 1.15);
    EXPECT_DOUBLE_EQ(r.high, 1.3);
    // the same times unpaired: the drift swamps the change, the interval holds 1
    ASSERT_EQ(sb_ratio_interval(old_t, 9, new_t, 9, 0.95, &r), 0);
    EXPECT_LT(r.low, 1.0);
    // three pairs: the whole range covers only 1 - 2/8 = 75 %
    ASSERT_EQ(sb_paired_ratio_interval(old_t, new_t, 3, 0.95, &r), 0);
    EXPECT_DOUBLE_EQ(r.confidence, 0.75);
    EXPECT_DOUBLE_EQ(r.low, 0.8);
    EXPECT_DOUBLE_EQ(r.high, 1.2);
    // an even count: the geometric mean of the middle two
    ASSERT_EQ(sb_paired_ratio_interval(old_t, new_t, 2, 0.95, &r), 0);
    EXPECT_NEAR(r.estimate, std::sqrt(0.8 * 1.2), 1e-12);
    const double zero[] = {0.0};
    EXPECT_EQ(sb_paired_ratio_interval(zero, new_t, 1, 0.95, &r), -1);
}

TEST(RatioInterval, OneAgainstOneHasNoInterval)
{
    const double a = 2.0, b = 3.0;
    sb_ratio r;
    ASSERT_EQ(sb_ratio_interval(&a, 1, &b, 1, 0.95, &r), 0);
    EXPECT_DOUBLE_EQ(r.estimate, 1.5);
    EXPECT_DOUBLE_EQ(r.confidence, 0.0);  // 1 - 2 P(U = 0) = 1 - 2/2
    // two against two: P(U = 0) = 1/6, at most 2/3
    const double c[] = {1, 2}, d[] = {1, 2};
    ASSERT_EQ(sb_ratio_interval(c, 2, d, 2, 0.95, &r), 0);
    EXPECT_NEAR(r.confidence, 2.0 / 3.0, 1e-12);
}

TEST(RatioInterval, TheNormalApproximationTakesOverSmoothly)
{
    // 100 x 100 = 10 000 pairs is exact; 100 x 101 uses the normal approximation
    std::vector<double> a(101), b(101);
    for (size_t k = 0; k < 101; ++k)
        a[k] = 1.0 + 0.01 * (double)k, b[k] = 1.0 + 0.01 * (double)((k * 37) % 101);
    sb_ratio exact, normal;
    ASSERT_EQ(sb_ratio_interval(a.data(), 100, b.data(), 100, 0.95, &exact), 0);
    ASSERT_EQ(sb_ratio_interval(a.data(), 100, b.data(), 101, 0.95, &normal), 0);
    EXPECT_NEAR(exact.confidence, 0.95, 0.002);
    EXPECT_NEAR(normal.confidence, 0.95, 0.002);
    EXPECT_GE(exact.confidence, 0.95);
    EXPECT_NEAR(normal.low, exact.low, 0.01);
    EXPECT_NEAR(normal.high, exact.high, 0.01);
}

TEST(RatioInterval, RefusesEmptyAndNonPositiveTimes)
{
    const double good[] = {1.0, 2.0}, bad[] = {1.0, 0.0};
    sb_ratio r;
    EXPECT_EQ(sb_ratio_interval(good, 0, good, 2, 0.95, &r), -1);
    EXPECT_EQ(sb_ratio_interval(good, 2, bad, 2, 0.95, &r), -1);
    EXPECT_EQ(sb_ratio_interval(bad, 2, good, 2, 0.95, &r), -1);
}

TEST_F(Cli, CompareOfARunWithItselfFindsNothing)
{
    const std::string a = write_scene("a.jsonl", results({base, scaled(base, 3.0)}));
    const Result r = run({"compare", a, a, "--fail-on-slower", "1.0", "--fail-on-status-change"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_NE(r.out.find("**Summary:** 2 cases timed in both, geometric-mean time ratio (new/old) 1.000; 0 slower "
                         "and 0 faster beyond their interval; 0 status changes; 0 error changes; 0 cases only in "
                         "OLD, 0 only in NEW."),
              std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("Warning"), std::string::npos);
}

TEST_F(Cli, CompareFindsAClearSlowdownAndGatesOnIt)
{
    const std::string a = write_scene("a.jsonl", results({base, base}));
    const std::string b = write_scene("b.jsonl", results({scaled(base, 1.5), base}));
    Result r = run({"compare", a, b});
    ASSERT_EQ(r.status, 0) << r.err;  // no gate asked for
    EXPECT_NE(r.out.find("| accuracy\\|s\\|core\\|m0\\|dt=0.01 | 0.1 | 0.15 | 1.500 | "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("| slower |"), std::string::npos) << r.out;
    // geometric mean of 1.5 and 1: sqrt(1.5)
    EXPECT_NE(r.out.find("geometric-mean time ratio (new/old) 1.225; 1 slower and 0 faster"), std::string::npos)
        << r.out;
    r = run({"compare", a, b, "--fail-on-slower", "1.10"});
    EXPECT_EQ(r.status, 3);
    EXPECT_EQ(r.err, "stepbench compare: 1 case slower than 1.1 x, beyond the interval\n");
    r = run({"compare", a, b, "--fail-on-slower", "1.6"});  // slower, but by less than the gate's 1.6
    EXPECT_EQ(r.status, 0) << r.err;
    // and the other way round it is faster
    r = run({"compare", b, a, "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    json_error_t e;
    json_t *j = json_loads(r.out.c_str(), 0, &e);
    ASSERT_NE(j, nullptr) << r.out;
    json_t *summary = json_object_get(j, "summary");
    EXPECT_EQ(json_integer_value(json_object_get(summary, "faster")), 1);
    EXPECT_EQ(json_integer_value(json_object_get(summary, "slower")), 0);
    json_t *first = json_array_get(json_object_get(j, "cases"), 0);
    EXPECT_STREQ(json_string_value(json_object_get(first, "verdict")), "faster");
    EXPECT_NEAR(json_number_value(json_object_get(first, "ratio")), 1.0 / 1.5, 1e-12);
    EXPECT_NEAR(json_number_value(json_object_get(first, "confidence")), 1.0 - 8.0 / 252.0, 1e-12);
    json_decref(j);
}

TEST_F(Cli, CompareCallsNoiseNoise)
{
    // the same five times in another order, and a second case within 2 % both ways
    const std::string a = write_scene("a.jsonl", results({base, base}));
    const std::string b = write_scene("b.jsonl", results({{99500, 101000, 98000, 103000, 100000},
                                                          {101000, 98500, 102000, 100000, 99000}}));
    const Result r = run({"compare", a, b, "--fail-on-slower", "1.0"});
    EXPECT_EQ(r.status, 0) << r.err << r.out;
    EXPECT_NE(r.out.find("0 slower and 0 faster beyond their interval"), std::string::npos) << r.out;
}

TEST_F(Cli, CompareListsEveryStatusChangeAndGatesOnThem)
{
    const std::string stable_old = R"({"case": "stability|s|core|rk4|max=8", "kind": "stability", "status": "ok", )"
                                   R"("limit_dt": 0.5})" "\n";
    const std::string stable_new = R"({"case": "stability|s|core|rk4|max=8", "kind": "stability", "status": "ok", )"
                                   R"("limit_dt": 0.25})" "\n";
    const std::string gone = R"({"case": "pairs|3d|core|brute|n=10", "kind": "pairs", "status": "ok", )"
                             R"("build_ns": 5, "query_ns": 7, "pairs": 3})" "\n";
    const std::string skip = R"({"case": "accuracy|s|box2d|forces|dt=0.01", "kind": "accuracy", )"
                             R"("status": "skipped", "status_detail": "box2d is 2-D; the scene is 3-D"})" "\n";
    std::string flipped = results({base}, stable_new + skip);
    const std::string ok = R"("status": "ok", "status_detail": "")";
    flipped.replace(flipped.find(ok), ok.size(),
                    R"("status": "unstable", "status_detail": "position error 12 m exceeds 10 x the scene size")");
    const std::string a = write_scene("a.jsonl", results({base}, stable_old + gone));
    const std::string b = write_scene("b.jsonl", flipped);
    Result r = run({"compare", a, b});
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char *row : {"| accuracy\\|s\\|core\\|m0\\|dt=0.01 | ok → unstable: position error 12 m exceeds 10 x "
                            "the scene size |",
                            "| stability\\|s\\|core\\|rk4\\|max=8 | largest stable dt 0.5 → 0.25 s (-50 %) |",
                            "| accuracy\\|s\\|box2d\\|forces\\|dt=0.01 | new case, skipped: box2d is 2-D; the scene "
                            "is 3-D |",
                            "| pairs\\|3d\\|core\\|brute\\|n=10 | not in NEW (was ok) |",
                            "4 status changes", "1 cases only in OLD, 1 only in NEW"})
        EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
    r = run({"compare", a, b, "--fail-on-status-change"});
    EXPECT_EQ(r.status, 3);
    EXPECT_EQ(r.err, "stepbench compare: 4 status changes\n");
}

TEST_F(Cli, CompareReportsAChangedError)
{
    const std::string a = write_scene("a.jsonl", results({base}, "", "Test CPU", 2, 1e-6));
    const std::string b = write_scene("b.jsonl", results({base}, "", "Test CPU", 2, 1.5e-6));
    const Result r = run({"compare", a, b, "--fail-on-status-change"});
    EXPECT_EQ(r.status, 0) << r.err;  // an error change is not a status change
    EXPECT_NE(r.out.find("| accuracy\\|s\\|core\\|m0\\|dt=0.01 | max error 1e-06 → 1.5e-06 m (+50 %) |"),
              std::string::npos)
        << r.out;
}

TEST_F(Cli, CompareWarnsWhichMachineFieldsDiffer)
{
    const std::string a = write_scene("a.jsonl", results({base}, "", "Test CPU", 2));
    const std::string b = write_scene("b.jsonl", results({base}, "", "Other CPU", 4));
    const Result r = run({"compare", a, b});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "stepbench compare: warning: different machines or set-ups: cpu (\"Test CPU\" / \"Other "
                     "CPU\"); cores (2 / 4)\n");
    EXPECT_NE(r.out.find("**Warning: the two runs come from different machines or set-ups** — cpu"),
              std::string::npos)
        << r.out;
}

TEST_F(Cli, CompareRefusesBadInputWithoutWritingAnything)
{
    const std::string a = write_scene("a.jsonl", results({base}));
    const std::string bad = write_scene("bad.jsonl", results({base}) + "{\"case\": \n");
    const std::string neither = write_scene("neither.jsonl", "{\"x\": 1}\n");
    const fs::path out = dir / "out.md";
    expect_refusals({
        {{"compare", a, (dir / "nope.jsonl").string(), "--out", out.string()}, 1,
         "stepbench: " + (dir / "nope.jsonl").string() + ": cannot read: No such file or directory\n"},
        {{"compare", bad, a, "--out", out.string()}, 1,
         "stepbench: " + bad + ":3: not a JSON line (unexpected token near end of file)\n"},
        {{"compare", a, neither}, 1, "stepbench: " + neither + ":1: neither a machine record nor a case\n"},
        {{"compare", a, a, "--fail-on-slower", "0.9"}, 2,
         "stepbench compare: --fail-on-slower: expected a ratio >= 1, got \"0.9\" (see stepbench compare --help)\n"},
        {{"compare", a, a, "--level", "1"}, 2,
         "stepbench compare: --level: expected a confidence between 0 and 1, got \"1\" (see stepbench compare "
         "--help)\n"},
        {{"compare", a}, 2, "stepbench compare: missing NEW.jsonl (see stepbench compare --help)\n"},
    }, out);
}

TEST_F(Cli, CompareGatesACiStyleCheckOnTwoRealRuns)
{
    // two runs of the smoke suite: the same code, so no status or error changes
    const fs::path a = dir / "a.jsonl", b = dir / "b.jsonl", report = dir / "compare.md";
    ASSERT_EQ(run({"run", "smoke", "--out", a.string()}).status, 0);
    ASSERT_EQ(run({"run", "smoke", "--out", b.string()}).status, 0);
    Result r = run({"compare", a.string(), b.string(), "--fail-on-status-change", "--out", report.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string md = slurp(report);
    EXPECT_NE(md.find("0 status changes; 0 error changes; 0 cases only in OLD, 0 only in NEW."), std::string::npos)
        << md;
    EXPECT_NE(md.find("**Summary:** 12 cases timed in both"), std::string::npos) << md;  // 9 accuracy, 3 pairs
    // a regression made by hand: every repeat of one case ten times slower (two real runs
    // on a loaded CI machine differ by up to about 2x repeat for repeat: 3x was not enough)
    std::string text = slurp(b), out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.find("\"case\":\"accuracy|spring_oscillator|core|rk4|dt=0.01\"") != std::string::npos) {
            json_error_t e;
            json_t *j = json_loads(line.c_str(), 0, &e);
            json_t *walls = json_object_get(j, "wall_ns_repeats");
            for (size_t k = 0; k < json_array_size(walls); ++k)
                json_array_set_new(walls, k, json_integer(10 * json_integer_value(json_array_get(walls, k))));
            char *dumped = json_dumps(j, JSON_COMPACT);
            line = dumped;
            std::free(dumped);
            json_decref(j);
        }
        out += line + "\n";
    }
    std::ofstream(b) << out;
    // The gate fails on it. (Other cases may be slower too: the two runs are timed apart, on a machine
    // CTest shares with other tests, so only the doctored case's verdict is certain.)
    r = run({"compare", a.string(), b.string(), "--fail-on-slower", "1.5"});
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_NE(r.err.find(" slower than 1.5 x, beyond the interval\n"), std::string::npos) << r.err;
    r = run({"compare", a.string(), b.string(), "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    json_error_t e;
    json_t *j = json_loads(r.out.c_str(), 0, &e);
    ASSERT_NE(j, nullptr) << r.out;
    size_t k;
    json_t *c;
    int seen = 0;
    json_array_foreach(json_object_get(j, "cases"), k, c) {
        if (std::string(json_string_value(json_object_get(c, "case"))) !=
            "accuracy|spring_oscillator|core|rk4|dt=0.01")
            continue;
        seen = 1;
        EXPECT_STREQ(json_string_value(json_object_get(c, "verdict")), "slower");
        EXPECT_GT(json_number_value(json_object_get(c, "low")), 1.5);  // ten times, give or take the noise
        EXPECT_NEAR(json_number_value(json_object_get(c, "confidence")), 0.9, 1e-12);  // 3 repeats against 3
    }
    EXPECT_TRUE(seen);
    json_decref(j);
}

namespace {

// The records of a results file, in file order: (id, engine, max_pos).
struct Row {
    std::string id, engine;
    double max_pos;
};
std::vector<Row> rows_of(const fs::path &results)
{
    std::vector<Row> out;
    std::istringstream in(slurp(results));
    std::string line;
    while (std::getline(in, line)) {
        json_error_t e;
        json_t *j = json_loads(line.c_str(), 0, &e);
        if (j && json_object_get(j, "case"))
            out.push_back({json_string_value(json_object_get(j, "case")), json_string_value(json_object_get(j, "engine")),
                           json_number_value(json_object_get(j, "max_pos"))});
        json_decref(j);
    }
    return out;
}

// A plugin directory holding only the build's core, as another build's would.
fs::path baseline_dir(const fs::path &dir)
{
    const fs::path base = dir / "base_plugins";
    fs::create_directories(base);
    fs::copy_file(fs::path(STEPBENCH_PLUGIN_DIR) / "sb_engine_core.so", base / "sb_engine_core.so");
    return base;
}

const char *const ab_suite = R"({"name": "ab", "groups": [
    {"kind": "accuracy", "scenes": ["spring_oscillator"], "engines": {"core": ["rk4", "symplectic_euler"]},
     "dt": [0.01, 0.005], "repeats": 3}]})";

}  // namespace

TEST_F(Cli, AnABRunTimesEveryCaseBesideItsBaselineTwin)
{
    const std::string suite = write_scene("ab.json", ab_suite);
    const fs::path out = dir / "ab.jsonl";
    Result r = run({"run", suite, "--out", out.string(), "--baseline", baseline_dir(dir).string(), "--repeats", "4"});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<Row> rows = rows_of(out);
    // --repeats 4 over the group's 3, in every record
    const std::string text = slurp(out);
    size_t fours = 0;
    for (size_t at = text.find("\"repeats\":4,"); at != std::string::npos; at = text.find("\"repeats\":4,", at + 1))
        ++fours;
    EXPECT_EQ(fours, 8u);
    // 4 cases and their 4 twins, each twin right after its case (one timing
    // set per dt: rk4, rk4@base, symplectic_euler, symplectic_euler@base)
    ASSERT_EQ(rows.size(), 8u);
    for (size_t k = 0; k < rows.size(); k += 2) {
        EXPECT_EQ(rows[k].engine, "core") << rows[k].id;
        EXPECT_EQ(rows[k + 1].engine, "core@base") << rows[k + 1].id;
        std::string twin = rows[k].id;
        twin.replace(twin.find("|core|"), 6, "|core@base|");
        EXPECT_EQ(rows[k + 1].id, twin);
        EXPECT_EQ(rows[k].max_pos, rows[k + 1].max_pos) << rows[k].id;  // the same build: the same answer
    }
    r = run({"compare", "--ab", out.string(), "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    json_error_t e;
    json_t *j = json_loads(r.out.c_str(), 0, &e);
    ASSERT_NE(j, nullptr) << r.out;
    json_t *summary = json_object_get(j, "summary");
    EXPECT_EQ(json_integer_value(json_object_get(summary, "timed")), 4);
    EXPECT_EQ(json_integer_value(json_object_get(summary, "status_changes")), 0);
    EXPECT_EQ(json_integer_value(json_object_get(summary, "error_changes")), 0);
    EXPECT_EQ(json_integer_value(json_object_get(summary, "only_old")), 0);
    EXPECT_EQ(json_integer_value(json_object_get(summary, "only_new")), 0);
    EXPECT_STREQ(json_string_value(json_object_get(j, "machine_differences")), "");
    EXPECT_TRUE(json_is_true(json_object_get(j, "paired")));  // twins' repeats paired round by round
    EXPECT_DOUBLE_EQ(json_number_value(json_object_get(j, "level")), 0.8);  // --ab's default
    EXPECT_STREQ(json_string_value(json_object_get(json_array_get(json_object_get(j, "cases"), 0), "case")),
                 "accuracy|spring_oscillator|core|rk4|dt=0.01");
    json_decref(j);
    // --engines core keeps the twins
    r = run({"run", suite, "--out", (dir / "list.txt").string(), "--baseline", baseline_dir(dir / "b2").string(),
             "--engines", "core", "--list"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 8) << r.out;
    // shards deal out the 4 cases and keep each twin with its case
    for (const char *shard : {"1/2", "2/2"}) {
        r = run({"run", suite, "--out", (dir / "list.txt").string(), "--baseline", (dir / "b2" / "base_plugins").string(),
                 "--shard", shard, "--list"});
        ASSERT_EQ(r.status, 0) << r.err;
        std::set<std::string> ids;
        std::istringstream in(r.out);
        for (std::string line; std::getline(in, line);)
            ids.insert(line);
        EXPECT_EQ(ids.size(), 4u) << r.out;
        for (const std::string &id : ids)
            if (id.find("|core|") != std::string::npos) {
                std::string twin = id;
                twin.replace(twin.find("|core|"), 6, "|core@base|");
                EXPECT_EQ(ids.count(twin), 1u) << shard << ": " << id << " without its twin";
            }
    }
}

TEST_F(Cli, TheSlowedCoreStepsExactlyAsTheCore)
{
    // The A/B check's 20 %-slower core (tests/broken_plugins/slowed_core.c)
    // must change the time and nothing else: against its baseline, the same
    // forwarding with nothing slowed, every case has the same status and
    // the same error (both the real core's, bit for bit).
    const std::string suite = write_scene("ab.json", ab_suite);
    const fs::path out = dir / "ab.jsonl";
    const Result r = run({"run", suite, "--out", out.string(), "--plugin-dir",
                          std::string(STEPBENCH_TEST_PLUGIN_DIR) + "/slowed", "--baseline",
                          std::string(STEPBENCH_TEST_PLUGIN_DIR) + "/wrapped"});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<Row> rows = rows_of(out);
    ASSERT_EQ(rows.size(), 8u);
    for (size_t k = 0; k < rows.size(); k += 2)
        EXPECT_EQ(rows[k].max_pos, rows[k + 1].max_pos) << rows[k].id;
    const Result c = run({"compare", "--ab", out.string(), "--fail-on-status-change"});
    EXPECT_EQ(c.status, 0) << c.err;
    EXPECT_NE(c.out.find("0 status changes; 0 error changes; 0 cases only in OLD, 0 only in NEW."), std::string::npos)
        << c.out;
}

TEST_F(Cli, ABRunsRefuseWhatIsNotABaseline)
{
    const std::string suite = write_scene("ab.json", ab_suite);
    const fs::path out = dir / "ab.jsonl", empty = dir / "empty";
    fs::create_directories(empty);
    const std::string plain = write_scene("plain.jsonl", results({base}));
    expect_refusals({
        {{"run", suite, "--out", out.string(), "--baseline", (dir / "nope").string()}, 1,
         "stepbench: --baseline " + (dir / "nope").string() + ": not a directory of plugins that can be read\n"},
        {{"run", suite, "--out", out.string(), "--baseline", empty.string()}, 1,
         "stepbench: --baseline " + empty.string() + ": no plugin there could be loaded\n"},
        {{"compare", "--ab", plain}, 1,
         "stepbench: " + plain + ": no case of an engine named NAME@base: not an A/B run (stepbench run --baseline)\n"},
        {{"compare", "--ab", plain, plain}, 2,
         "stepbench compare: --ab takes one results file (its NAME@base cases are the old), got two (see stepbench "
         "compare --help)\n"},
    }, out);
}

