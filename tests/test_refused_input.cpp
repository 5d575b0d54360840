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

TEST_F(Cli, EveryRefusedRigidBodyInputGivesItsOneLineError)
{
    // one body that is fine apart from what each case changes
    const auto body = [](const std::string &fields) {
        return R"({"duration": 1, "bodies": [{"mass": 1, "x": [0, 0, 0], )" + fields + "}]}";
    };
    const std::string rod = R"({"mass": 1, "x": [0, -0.5, 0], "shape": {"type": "box", "half_extents": [0.05, 0.5, 0.05]}})";
    const auto joint = [&](const std::string &fields) {
        return R"({"duration": 1, "bodies": [)" + rod + ", " + rod + R"(], "joints": [{)" + fields + "}]}";
    };
    const std::vector<Refusal> refusals = {
        {body(R"("inertia": [1, 2, 3], "q": [1, 0.5, 0, 0])"),
         ": bodies[0].q: expected a unit quaternion (w, x, y, z), got one of norm 1.11803399"},
        {body(R"("inertia": [1, 2, 3], "q": [1, 0, 0])"), ": bodies[0].q: expected an array of 4 numbers, got an array of 3"},
        {body(R"("inertia": [1, 2, 4])"),
         ": bodies[0].inertia: expected principal moments with I1 + I2 >= I3 in every ordering (the triangle "
         "inequality of a body), got [1, 2, 4]: 1 + 2 < 4"},
        {body(R"("inertia": [1, 0, 1])"),
         ": bodies[0].inertia: expected a positive definite inertia, got principal moments [1, 0, 1]"},
        {body(R"("inertia": {"tensor": [[2, 0, 0], [0, 2, 3], [0, 3, 2]]})"),
         ": bodies[0].inertia.tensor: expected a positive definite inertia, got principal moments [2, -1, 5]"},
        {body(R"("inertia": {"tensor": [[2, 0.5, 0], [0, 2, 0], [0, 0, 2]]})"),
         ": bodies[0].inertia.tensor: expected a symmetric tensor, got [0][1] = 0.5 and [1][0] = 0"},
        {body(R"("inertia": {"principal": [1, 1, 1], "frame": [2, 0, 0, 0]})"),
         ": bodies[0].inertia.frame: expected a unit quaternion (w, x, y, z), got one of norm 2"},
        {body(R"("v": [0, 0, 0])"), ": bodies[0].inertia: missing; expected the inertia, or a shape to derive it from"},
        {body(R"("shape": {"type": "cone"})"),
         ": bodies[0].shape.type: expected one of \"sphere\", \"box\", \"capsule\", got \"cone\""},
        {body(R"("shape": {"type": "box", "half_extents": [1, 0, 1]})"),
         ": bodies[0].shape.half_extents[1]: expected a number > 0, got 0"},
        {body(R"("inertia": [1, 1, 1], "omega_frame": "lab")"),
         ": bodies[0].omega_frame: expected one of \"world\", \"body\", got \"lab\""},
        {R"({"duration": 1, "dim": 2, "bodies": [{"mass": 1, "x": [0, 0], "inertia": 1, "q": [1, 0, 0, 0]}]})",
         ": bodies[0].q: unknown field; expected one of mass, inertia, shape, x, angle, v, omega"},
        // joints
        {joint(R"("type": "hinge", "a": 0, "b": 2, "anchor": [0, 0, 0], "axis": [0, 0, 1])"),
         ": joints[0].b: expected a body index in [0, 1] or \"world\", got 2"},
        {joint(R"("type": "hinge", "a": 1, "b": 1, "anchor": [0, 0, 0], "axis": [0, 0, 1])"),
         ": joints[0].b: expected a body other than a (1), got 1"},
        {joint(R"("type": "hinge", "a": 0, "anchor": [0, 0, 0], "axis": [0, 0, 0])"),
         ": joints[0].axis: expected a non-zero vector, got [0, 0, 0]"},
        {joint(R"("type": "ball", "a": 0, "anchor": [0, 1, 0])"),
         ": joints[0].anchor: expected a point body 0 reaches (within 0.504975 m of its centre, its shape's bounding "
         "radius), got one 1.5 m from it"},
        {joint(R"("type": "slider", "a": 0, "anchor": [0, 0, 0])"),
         ": joints[0].type: expected one of \"hinge\", \"ball\", got \"slider\""},
        {R"({"duration": 1, "dim": 2, "bodies": [{"mass": 1, "x": [0, 0], "inertia": 1}], "joints": [{"type": "ball", "a": 0, "anchor": [0, 0]}]})",
         ": joints[0].type: a 2-D scene's joints are hinges (about z), got \"ball\""},
        {R"({"duration": 1, "bodies": [{"mass": 1, "x": [0, 0, 0], "inertia": [1, 1, 1]}], "joints": [{"type": "ball", "a": 0, "anchor": [0, 0.1, 0]}]})",
         ": joints[0].anchor: body 0 has no shape, so it reaches only its centre; got an anchor 0.1 m from it"},
        {R"({"duration": 1, "joints": [], "particles": []})", ": particles: expected at least one particle, got an empty array"},
    };
    for (const auto &r : refusals)
        expect_rejected(r.json, r.message);
}
