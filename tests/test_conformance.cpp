// stepbench conformance: a plugin with wrong claims fails with exactly the
// lines of its defects, a plugin writing to stdout fails the silence line,
// non-determinism is noted and not failed, and bad input gets one line.
// (Every shipped plugin passing is CTest's conformance.* tests.)
#include "cli_support.h"

#include <set>
#include <utility>

using namespace clitest;

namespace {

std::string test_plugin(const std::string &name) { return std::string(STEPBENCH_TEST_PLUGIN_DIR) + "/" + name + ".so"; }

struct Line {
    std::string check, method, result, measured;
};

// The lines of `conformance --json`; the JSON must be all of stdout.
std::vector<Line> lines_of(const Result &r)
{
    std::vector<Line> lines;
    json_t *j = parse(r.out);
    if (!j)
        return lines;
    size_t i;
    json_t *line;
    json_array_foreach(json_object_get(j, "checks"), i, line)
    {
        auto text = [&](const char *key) { return std::string(json_string_value(json_object_get(line, key))); };
        lines.push_back({text("check"), text("method"), text("result"), text("measured")});
    }
    json_decref(j);
    return lines;
}

const Line *find(const std::vector<Line> &lines, const std::string &check)
{
    for (const Line &l : lines)
        if (l.check == check)
            return &l;
    return nullptr;
}

}  // namespace

TEST_F(Cli, ConformanceFailsAPluginWithWrongClaimsOnExactlyItsDefects)
{
    const Result r = run({"conformance", test_plugin("wrong_claims"), "--json", "--valgrind", "off"});
    EXPECT_EQ(r.status, 1) << r.err;
    const auto lines = lines_of(r);
    std::set<std::pair<std::string, std::string>> failed;
    for (const Line &l : lines)
        if (l.result == "FAIL")
            failed.insert({l.check, l.method});
    const std::set<std::pair<std::string, std::string>> expected = {{"order: projectile", "rk2"},
                                                                     {"order: spring_oscillator", "rk2"}};
    EXPECT_EQ(failed, expected);
    // Declares order 2, steps forward Euler: the fitted order is 1.
    const Line *order = find(lines, "order: projectile");
    ASSERT_TRUE(order);
    EXPECT_EQ(order->measured.rfind("order 1.0", 0), 0u) << order->measured;
    EXPECT_NE(order->measured.find("declared 2"), std::string::npos) << order->measured;
    // Claims springs, leaves them out: no convergence to the oscillator's closed form.
    const Line *springs = find(lines, "order: spring_oscillator");
    ASSERT_TRUE(springs);
    EXPECT_EQ(springs->measured.rfind("does not converge to the closed form", 0), 0u) << springs->measured;
    // What it does right passes.
    for (const char *check : {"descriptor", "bad arguments", "refuses what it lacks", "handles what it claims",
                              "read_state", "repeat", "precision", "silent on stdout"}) {
        const Line *l = find(lines, check);
        ASSERT_TRUE(l) << check;
        EXPECT_EQ(l->result, "pass") << check << ": " << l->measured;
    }
    EXPECT_EQ(find(lines, "destroy frees")->result, "skip");
}

TEST_F(Cli, ConformanceTableNamesEachFailureAndCountsThem)
{
    const Result r = run({"conformance", test_plugin("wrong_claims"), "--valgrind", "off"});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.out.find("\nFAIL   order: projectile        rk2    order 1.0"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\nFAIL   order: spring_oscillator rk2    does not converge"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\n11 checks: 8 passed, 2 failed, 0 noted, 1 skipped\n"), std::string::npos) << r.out;
}

TEST_F(Cli, ConformanceCatchesAPluginWritingToStdout)
{
    const Result r = run({"conformance", test_plugin("chatty"), "--json", "--valgrind", "off"});
    EXPECT_EQ(r.status, 1);
    const auto lines = lines_of(r);  // stdout is still only the answer
    const Line *silent = find(lines, "silent on stdout");
    ASSERT_TRUE(silent);
    EXPECT_EQ(silent->result, "FAIL");
    EXPECT_NE(silent->measured.find("first: \"chatty: creating an instance\""), std::string::npos) << silent->measured;
}

TEST_F(Cli, ConformanceNotesRunsThatAreNotBitIdentical)
{
    const Result r = run({"conformance", test_plugin("nondeterministic"), "--json", "--valgrind", "off"});
    const auto lines = lines_of(r);
    const Line *repeat = find(lines, "repeat");
    ASSERT_TRUE(repeat);
    EXPECT_EQ(repeat->result, "note");
    EXPECT_EQ(repeat->measured.rfind("NOT bit-identical after 300 steps", 0), 0u) << repeat->measured;
}

TEST_F(Cli, ConformanceRefusesBadInputInOneLine)
{
    struct Case {
        std::vector<std::string> args;
        int status;
        std::string err;
    };
    const std::vector<Case> cases = {
        {{"conformance", "/nowhere/sb_engine_x.so"}, 1, "stepbench: /nowhere/sb_engine_x.so: no such plugin file\n"},
        {{"conformance", test_plugin("wrong_major")}, 1, ""},
        {{"conformance", "core", "--method", "leapfrog"}, 1, "stepbench: engine core has no method \"leapfrog\"\n"},
        {{"conformance", "core", "--valgrind", "maybe"}, 2,
         "stepbench conformance: --valgrind: expected auto, on or off, got \"maybe\" (see stepbench conformance "
         "--help)\n"},
        {{"conformance"}, 2, "stepbench conformance: missing PLUGIN (see stepbench conformance --help)\n"},
    };
    for (const Case &c : cases) {
        const Result r = run(c.args);
        EXPECT_EQ(r.status, c.status) << c.args.back();
        EXPECT_EQ(r.out, "") << c.args.back();
        if (!c.err.empty())
            EXPECT_EQ(r.err, c.err);
        else
            EXPECT_NE(r.err.find("wrong_major"), std::string::npos) << r.err;
    }
}
