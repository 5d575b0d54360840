// Input that must be refused (issue 7): every kind, through the command as
// a user runs it — the exact one-line message naming the file, the JSON
// path and what was expected; exit status 1; nothing on stdout; no output
// file, whole or half, left in the directory.
#include "cli_support.h"

#include <cstdlib>

using namespace clitest;

namespace {

const std::string kOne = R"("particles": [{"x": [0, 0, 0]}])";
const std::string kTwo = R"("particles": [{"x": [0, 0, 0]}, {"x": [1, 0, 0]}])";

struct Refusal {
    std::string json, message;
};

}  // namespace

TEST_F(Cli, EveryRefusedSceneInputGivesItsOneLineError)
{
    const std::vector<Refusal> refusals = {
        // masses: zero, negative, non-finite
        {R"({"duration": 1, "particles": [{"x": [0, 0, 0], "mass": 0}]})",
         ": particles[0].mass: expected a number > 0, got 0"},
        {R"({"duration": 1, "particles": [{"x": [0, 0, 0], "mass": -1}]})",
         ": particles[0].mass: expected a number > 0, got -1"},
        {R"({"duration": 1, "particles": [{"x": [0, 0, 0], "mass": 1e999}]})",
         ":1:60: invalid JSON: number out of range (numbers must be finite doubles)"},
        // duration: zero, negative, non-finite
        {R"({"duration": 0, )" + kOne + "}", ": duration: expected a number > 0, got 0"},
        {R"({"duration": -2, )" + kOne + "}", ": duration: expected a number > 0, got -2"},
        {R"({"duration": Infinity, )" + kOne + "}",
         ":1:21: invalid JSON: NaN and Infinity are not numbers in JSON (numbers must be finite)"},
        // radii, stiffness, damping, drag: negative or non-finite
        {R"({"duration": 1, "particles": [{"x": [0, 0, 0], "radius": -0.1}]})",
         ": particles[0].radius: expected a number >= 0, got -0.1"},
        {R"({"duration": 1, )" + kTwo + R"(, "springs": [{"a": 0, "b": 1, "k": -5}]})",
         ": springs[0].k: expected a number >= 0, got -5"},
        {R"({"duration": 1, )" + kTwo + R"(, "springs": [{"a": 0, "b": 1, "k": 5, "damping": -1}]})",
         ": springs[0].damping: expected a number >= 0, got -1"},
        {R"({"duration": 1, )" + kTwo + R"(, "springs": [{"a": 0, "b": 1, "k": NaN}]})",
         ":1:104: invalid JSON: NaN and Infinity are not numbers in JSON (numbers must be finite)"},
        {R"({"duration": 1, "drag": -0.5, )" + kOne + "}", ": drag: expected a number >= 0, got -0.5"},
        {R"({"duration": 1, "colliders": [{"type": "sphere", "center": [0, 0, 0], "radius": 0}], )" + kOne + "}",
         ": colliders[0].radius: expected a number > 0, got 0"},
        // NaN or Inf anywhere
        {R"({"duration": 1, "gravity": [0, -Infinity, 0], )" + kOne + "}",
         ":1:32: invalid JSON: NaN and Infinity are not numbers in JSON (numbers must be finite)"},
        {R"({"duration": 1, "particles": [{"x": [0, NaN, 0]}]})",
         ":1:43: invalid JSON: NaN and Infinity are not numbers in JSON (numbers must be finite)"},
        // spring indices out of range, a spring from a particle to itself
        {R"({"duration": 1, )" + kTwo + R"(, "springs": [{"a": 0, "b": 2, "k": 1}]})",
         ": springs[0].b: expected a particle index in [0, 1], got 2"},
        {R"({"duration": 1, )" + kTwo + R"(, "springs": [{"a": 1, "b": 1, "k": 1}]})",
         ": springs[0].b: expected a particle other than a (1), got 1"},
        // unknown enum values
        {R"({"duration": 1, "colliders": [{"type": "cone"}], )" + kOne + "}",
         ": colliders[0].type: expected one of \"plane\", \"sphere\", \"box\", got \"cone\""},
        {R"({"duration": 1, "contact": {"mode": "bounce"}, )" + kOne + "}",
         ": contact.mode: expected one of \"backup\", \"project\", got \"bounce\""},
        {R"({"duration": 1, "generator": "sphere_cloud", "params": {"distribution": "gaussian"}})",
         ": params.distribution: expected one of \"uniform\", \"clustered\", got \"gaussian\""},
        // a 2-D scene with z
        {R"({"duration": 1, "dim": 2, "particles": [{"x": [0, 0, 1]}]})",
         ": particles[0].x[2]: a 2-D scene needs z = 0, got 1"},
        {R"({"duration": 1, "dim": 2, "gravity": [0, -9.81, 2], )" + kOne + "}",
         ": gravity[2]: a 2-D scene needs z = 0, got 2"},
    };
    for (const auto &r : refusals)
        expect_rejected(r.json, r.message);
}

TEST_F(Cli, AZeroRadiusIsAPointParticle)
{
    const std::string scene = write_scene("point.json", R"({"duration": 1, "particles": [{"x": [0, 0, 0], "radius": 0}]})");
    const Result r = run({"simulate", scene, "--method", "rk4", "--dt", "0.1", "--samples", "0"});
    EXPECT_EQ(r.status, 0) << r.err;
}

TEST_F(Cli, ScenesLargerThanTheMemoryAllowedAreRefusedBeforeAllocating)
{
    // A 2000 x 2000 cloth (4e6 particles, 2n(n-1) structural and 2(n-1)^2
    // shear springs) needs about 2.2 GiB; held to 64 MiB it is refused
    // before a byte of it is allocated, with the exact sizes.
    const std::string scene = write_scene("big.json",
        R"({"duration": 1, "generator": "cloth", "params": {"n": 2000}})");
    setenv("STEPBENCH_MEMORY_LIMIT", "67108864", 1);
    const Result r = run({"simulate", scene, "--method", "rk4", "--dt", "0.1", "--out", (dir / "out.json").string()});
    unsetenv("STEPBENCH_MEMORY_LIMIT");
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err, "stepbench: " + scene +
                         ": params: 4000000 particles and 15988002 springs need about 2.18 GiB, more than the "
                         "0.0625 GiB STEPBENCH_MEMORY_LIMIT allows\n");
    EXPECT_TRUE(leftovers("big.json").empty());
}

TEST_F(Cli, RefusedStepsAndDurationsOnTheCommandLine)
{
    const std::string scene = std::string(STEPBENCH_SOURCE_DIR) + "/benchmarks/scenes/free_fall.json";
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--dt", "0"}, "--dt: expected a finite number > 0, got \"0\""},
        {{"--dt", "-0.01"}, "--dt: expected a finite number > 0, got \"-0.01\""},
        {{"--dt", "nan"}, "--dt: expected a finite number > 0, got \"nan\""},
        {{"--dt", "inf"}, "--dt: expected a finite number > 0, got \"inf\""},
        {{"--dt", "0.1", "--duration", "0"}, "--duration: expected a finite number > 0, got \"0\""},
        {{"--dt", "0.1", "--duration", "-1"}, "--duration: expected a finite number > 0, got \"-1\""},
        {{"--dt", "0.1", "--duration", "inf"}, "--duration: expected a finite number > 0, got \"inf\""},
    };
    for (const auto &c : cases) {
        std::vector<std::string> args = {"simulate", scene, "--method", "rk4", "--out", (dir / "out.json").string()};
        args.insert(args.end(), c.first.begin(), c.first.end());
        const Result r = run(args);
        EXPECT_EQ(r.status, 2) << c.second;
        EXPECT_EQ(r.err, "stepbench simulate: " + c.second + " (see stepbench simulate --help)\n");
        EXPECT_FALSE(fs::exists(dir / "out.json"));
        EXPECT_TRUE(leftovers("").empty());
    }
}
