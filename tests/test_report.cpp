// stepbench report: a results fixture with hand-picked numbers becomes a
// Markdown and an HTML report holding exactly those numbers, the plots
// beside them, every problem case with its reason; bad input is refused
// with a one-line error and nothing written.
#include "cli_support.h"

#include <algorithm>

#include <set>

using namespace clitest;

namespace {

const std::string fixture = STEPBENCH_SOURCE_DIR "/tests/data/report_fixture.jsonl";

std::set<std::string> files_in(const fs::path &d)
{
    std::set<std::string> names;
    if (fs::exists(d))
        for (const auto &e : fs::directory_iterator(d))
            names.insert(e.path().filename().string());
    return names;
}

bool has(const std::string &text, const std::string &needle) { return text.find(needle) != std::string::npos; }

size_t count(const std::string &text, const std::string &needle)
{
    size_t n = 0;
    for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + needle.size()))
        ++n;
    return n;
}

// The most header cells of any table in `html`: a table's width in columns.
size_t widest_table(const std::string &html)
{
    size_t widest = 0;
    for (size_t at = html.find("<table>"); at != std::string::npos; at = html.find("<table>", at + 1))
        widest = std::max(widest, count(html.substr(at, html.find("</tr>", at) - at), "<th>"));
    return widest;
}

}  // namespace

class Report : public Cli {};

TEST_F(Report, FixtureBecomesMarkdownHtmlAndPlotsHoldingItsNumbers)
{
    const fs::path out = dir / "report";
    const Result r = run({"report", fixture, "-o", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    // every file whole, and nothing else (no temporaries left behind)
    EXPECT_EQ(files_in(out), (std::set<std::string>{
                                 "README.md", "index.html", "accuracy_spring_oscillator.png",
                                 "accuracy_spring_oscillator.svg", "convergence_damped_oscillator.png",
                                 "convergence_damped_oscillator.svg", "energy_spring_oscillator.png",
                                 "energy_spring_oscillator.svg", "stiffness_damped_oscillator.png",
                                 "stiffness_damped_oscillator.svg", "pairs.png", "pairs.svg"}));
    const std::string md = slurp(out / "README.md");
    EXPECT_TRUE(has(md, "| Test CPU 9000 | 2 | 24.0 | gcc 12.2.0 |")) << md;
    EXPECT_TRUE(has(md, "Cases ran one at a time")) << md;  // the fixture's record has no --jobs above 1
    // The verdict, first: at 1e-2 of the 1.1 m scene ODE's 0.3 ms run (error 4e-3 m) beats rk4's 1.25 ms;
    // at 1e-4 only rk4 reaches it, at its coarser step; at 1e-6 only rk4's finer step does. Each cell cites
    // its case; the stability limit is the one measured on the same scene, where there is one. Under it,
    // each engine's fastest, one row per engine (a column per engine ran off the page at eleven).
    EXPECT_LT(md.find("## Verdict"), md.find("## Machine")) << md;
    EXPECT_TRUE(has(md, "| 0.01 (0.011 m) | ode/forces [1] | 0.3 | 0.01 | not measured |\n")) << md;
    EXPECT_TRUE(has(md, "| 0.0001 (0.00011 m) | core/rk4 [2] | 1.25 | 0.02 | 0.2812 |\n")) << md;
    EXPECT_TRUE(has(md, "| 1e-06 (1.1e-06 m) | core/rk4 [3] | 2.5 | 0.01 | 0.2812 |\n")) << md;
    EXPECT_TRUE(has(md, "| fastest of each engine | within 0.01 (0.011 m) | within 0.0001 (0.00011 m) | within 1e-06 "
                        "(1.1e-06 m) |")) << md;
    EXPECT_TRUE(has(md, "| core | rk4 1.25 ms [2] | rk4 1.25 ms [2] | rk4 2.5 ms [3] |")) << md;
    EXPECT_TRUE(has(md, "| ode | forces 0.3 ms [1] | — | — |")) << md;
    EXPECT_TRUE(has(md, "Cases: [1] `accuracy|spring_oscillator|ode|forces|dt=0.01` · [2] "
                        "`accuracy|spring_oscillator|core|rk4|dt=0.02` · [3] `accuracy|spring_oscillator|core|rk4|dt=0.01`"))
        << md;
    // times: the median, the fastest to the slowest repeat, repeats × inner runs (a file from before
    // every repeat was kept still reads, from its min and max)
    EXPECT_TRUE(has(md, "| spring_oscillator | core/rk4 | 0.01 | 1.250e-07 | 2.500 | 2.400–2.600 | 3 |")) << md;
    EXPECT_TRUE(has(md, "| spring_oscillator | core/rk4 | 0.02 | 2.000e-06 | 1.250 | 1.200–1.300 | 3 × 4 |")) << md;
    EXPECT_TRUE(has(md, "Each time is the median of 3 timed repeats per case")) << md;
    EXPECT_TRUE(has(md, "| damped_oscillator | core/verlet | 1.987 | 2 | 0.1 … 0.025 |")) << md;
    // energy at the sweep's middle dt: the largest |E - E0|/|E0| and the last value
    EXPECT_TRUE(has(md, "| spring_oscillator | core/rk4 | 0.02 | 2.500e-06 | -2.500e-06 |")) << md;
    // measured beside theory: 1.9921875 / 2 = 0.996, and the capped evidence
    EXPECT_TRUE(has(md, "| drag_decay | core/euler | 1.992 | 2.012 | 2 | 0.996 | bounded to 2.05 s, perturbation "
                        "× 3.2e+09 |  | 2/k, k = c/m = 1 1/s |")) << md;
    // a limit past its theory by more than 3 % carries its growth a step and the words that explain it
    EXPECT_TRUE(has(md, "| damped_oscillator | core/euler | 0.261 | 0.2636 | 0.2 | 1.305 (at the measured limit a "
                        "perturbation grows 1.00029× a step, below the 1.5× over the run the test can tell from the "
                        "scene's own growth: a longer run would bring the limit down) |  | 1.00029 / 1.00050 (own "
                        "0.99990) |")) << md;
    EXPECT_TRUE(has(md, "| damped_oscillator | core/symplectic_euler | 1e+04 | 0.0195 | 0.02 | 0.975 |")) << md;
    EXPECT_TRUE(has(md, "| damped_oscillator | core/implicit_euler | 100 | > 10 | none (A-stable) | — |")) << md;
    // 1 ms at n = 1000, 4 ms at n = 2000: the fitted exponent is log2(4) = 2
    // and the spread of build + query per repeat: 4.0, 4.2 and 4.0 ms
    EXPECT_TRUE(has(md, "| core/sphere_tree (3-D) | 2000 | 1.000 | 3.000 | 4.000–4.200 | 3 | 3650 | 2.00 |")) << md;
    EXPECT_TRUE(has(md, "| core/sphere_tree (3-D) | 1000 | 0.250 | 0.750 | 1.000–1.000 | 3 | 1809 | 2.00 |")) << md;
    // determinism: the ones that are not, named, and first in the table
    EXPECT_TRUE(has(md, "**1 of 2 are not deterministic:** nondeterministic/only on free_fall.")) << md;
    EXPECT_TRUE(has(md, "| nondeterministic/only | free_fall | 0.01 | **no** | 00000000000000aa / 00000000000000bb | 6 "
                        "| 2.5e-07 |")) << md;
    EXPECT_LT(md.find("| nondeterministic/only | free_fall"), md.find("| core/rk4 | chain | 0.001 | yes |")) << md;
    // problem cases with their reasons; | in case ids escaped for Markdown
    EXPECT_TRUE(has(md, "| accuracy\\|spring_oscillator\\|box2d\\|forces\\|dt=0.01 | skipped | box2d is 2-D; "
                        "the scene is 3-D |")) << md;
    EXPECT_TRUE(has(md, "| pairs\\|3d\\|ode\\|hash\\|n=1000 | crashed | worker killed by signal 11")) << md;
    EXPECT_TRUE(has(md, "core\\|euler\\|dt=0.02 | unstable | position error 12 m")) << md;
    // an unstable run is not a point on the error-against-time plot
    EXPECT_FALSE(has(md, "| spring_oscillator | core/euler |")) << md;
    // Extreme cases: their table and sentence, every outcome a result (a
    // diverging extreme case is not listed among the problems).
    EXPECT_TRUE(has(md, "## Extreme cases")) << md;
    EXPECT_TRUE(has(md, "| bullet/forces ccd=on | 0.001 | ok | no reference | 1.500e+00 | -2.001, 0, 0 |  |")) << md;
    EXPECT_TRUE(has(md, "| ode/forces ccd=on | — | rejected | — | — | — | engine ode has no continuous collision "
                        "detection (ccd=on) |")) << md;
    EXPECT_TRUE(has(md, "**extreme_tunnelling** — a thin wall. Outcome: 1 of 2 ran to the end; every one ends at "
                        "(-2.001, 0, 0) m; 1 rejected (ode/forces ccd=on).")) << md;
    EXPECT_TRUE(has(md, "**extreme_stiff_spring** — k = 1e9. Outcome: 1 diverged (core/rk4; the first at step 7).")) << md;
    EXPECT_FALSE(has(md, "| extreme\\|extreme_stiff_spring")) << md;
    const std::string page = slurp(out / "index.html");
    EXPECT_TRUE(has(page, "<img src=\"data:image/png;base64,")) << "plots must be embedded: the page is offline";
    EXPECT_TRUE(has(page, "<td>1.250e-07</td>"));
    EXPECT_LT(page.find("<h2>Verdict</h2>"), page.find("<h2>Machine</h2>"));
    EXPECT_TRUE(has(page, "<td>ode/forces [1]</td>"));
    EXPECT_TRUE(has(page, "<td>box2d is 2-D; the scene is 3-D</td>"));
    // The Markdown the text holds is HTML on the page: code spans (a case id's | and all), bold, emphasis,
    // in paragraphs and in cells alike; no backtick or ** is left (the embedded PNGs' base64 has neither).
    EXPECT_TRUE(has(page, "Cases: [1] <code>accuracy|spring_oscillator|ode|forces|dt=0.01</code> · [2] <code>"))
        << page.substr(page.find("Cases:"), 200);
    EXPECT_TRUE(has(page, "<p><strong>spring_oscillator</strong> (scene size 1.1 m)</p>"));
    EXPECT_TRUE(has(page, "<em>Stable to</em> is the largest stable dt"));
    EXPECT_TRUE(has(page, "<code>--jobs 1</code>"));
    EXPECT_TRUE(has(page, "<td><strong>no</strong></td>"));
    EXPECT_EQ(count(page, "`"), 0u);
    EXPECT_EQ(count(page, "**"), 0u);
    // the fixture's one accuracy plot has two curves: one panel, every dt labelled (each is an end)
    const std::string svg = slurp(out / "accuracy_spring_oscillator.svg");
    EXPECT_TRUE(has(svg, "id=\"axes_1\"") && !has(svg, "id=\"axes_2\""));
    EXPECT_EQ(count(svg, "<!-- 0.01 s -->"), 2u);  // rk4's finer end and ODE's only point
    EXPECT_EQ(count(svg, "<!-- 0.02 s -->"), 1u);
    EXPECT_EQ(slurp(out / "pairs.png").substr(1, 3), "PNG");
    EXPECT_TRUE(has(slurp(out / "pairs.svg"), "<svg"));
}

TEST_F(Report, ShardsOfTwoMachinesAreNamedAndTheirComparisonsFlagged)
{
    const std::string machine = R"({"record": "machine", "suite": "s", "jobs": 1, "cpu": "CPU)";
    const std::string rest = R"(", "cores": 2, "memory_bytes": 1000, "kernel": "k", "compiler": "gcc", "commit": "c",
        "date": "d", "engines": []})";
    auto flat = [](std::string t) {
        t.erase(std::remove(t.begin(), t.end(), '\n'), t.end());
        return t + "\n";
    };
    const std::string a = flat(machine + " A" + rest) +
                          R"({"case": "accuracy|spring_oscillator|core|rk4|dt=0.01", "kind": "accuracy", "scene": )"
                          R"("spring_oscillator", "engine": "core", "method": "rk4", "status": "ok", "dt": 0.01, )"
                          R"("wall_ns": 2500000, "repeats": 1, "scene_size": 1.1, "max_pos": 1.25e-07})" "\n";
    const std::string b = flat(machine + " B" + rest) +
                          R"({"case": "accuracy|spring_oscillator|ode|forces|dt=0.01", "kind": "accuracy", "scene": )"
                          R"("spring_oscillator", "engine": "ode", "method": "forces", "status": "ok", "dt": 0.01, )"
                          R"("wall_ns": 300000, "repeats": 1, "scene_size": 1.1, "max_pos": 0.004})" "\n";
    const fs::path shard_a = dir / "a.jsonl", shard_b = dir / "b.jsonl", out = dir / "report";
    std::ofstream(shard_a) << a;
    std::ofstream(shard_b) << b;
    const Result r = run({"report", shard_a.string(), shard_b.string(), "-o", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string md = slurp(out / "README.md");
    EXPECT_TRUE(has(md, "**These results come from 2 machines**")) << md;
    EXPECT_TRUE(has(md, "| M1 | CPU A | 2 |")) << md;
    EXPECT_TRUE(has(md, "| M2 | CPU B | 2 |")) << md;
    // the verdict: ODE's case is the fastest at 1e-2; the core's, from the other machine, is flagged there,
    // and not where it is the fastest itself
    EXPECT_TRUE(has(md, "| 0.01 (0.011 m) | ode/forces [1] (M2) | 0.3 | 0.01 | not measured |")) << md;
    EXPECT_TRUE(has(md, "| core | rk4 2.5 ms [2] (M1 †) | rk4 2.5 ms [2] (M1) | rk4 2.5 ms [2] (M1) |")) << md;
    EXPECT_TRUE(has(md, "| ode | forces 0.3 ms [1] (M2) | — | — |")) << md;
    // and the table of times names each case's machine
    EXPECT_TRUE(has(md, "| spring_oscillator | core/rk4 | 0.01 | 1.250e-07 | 2.500 | 2.500–2.500 | 1 | M1 |")) << md;
    EXPECT_TRUE(has(md, "| spring_oscillator | ode/forces | 0.01 | 4.000e-03 | 0.300 | 0.300–0.300 | 1 | M2 |")) << md;
}

// Eleven engines on one scene, as the default suite has: the verdict stays a few columns wide, and the
// error-against-time plot is split into panels, each curve labelled with its dt at its ends only.
TEST_F(Report, ElevenEnginesKeepTheVerdictNarrowAndThePlotReadable)
{
    std::string lines = R"({"record": "machine", "suite": "s", "jobs": 1, "cpu": "c", "cores": 2, "memory_bytes": 1, )"
                        R"("kernel": "k", "compiler": "gcc", "commit": "c", "date": "d", "engines": []})" "\n";
    const std::vector<std::string> curves = {"core/rk4", "core/symplectic_euler", "core/euler", "box2d/forces",
                                             "box2d3/forces", "bullet/forces", "chipmunk/forces", "jolt/forces",
                                             "mujoco/euler", "ode/forces", "physx/forces", "rapier/forces",
                                             "simbody/rk_merson"};
    const std::vector<std::string> dts = {"0.04", "0.02", "0.01", "0.005"};
    for (size_t k = 0; k < curves.size(); ++k) {
        const std::string engine = curves[k].substr(0, curves[k].find('/')), method = curves[k].substr(engine.size() + 1);
        for (size_t j = 0; j < dts.size(); ++j)  // every curve within 1e-2 of the 1 m scene: a cell per engine
            lines += R"({"case": "accuracy|s|)" + engine + "|" + method + "|dt=" + dts[j] +
                     R"(", "kind": "accuracy", "scene": "s", "engine": ")" + engine + R"(", "method": ")" + method +
                     R"(", "status": "ok", "dt": )" + dts[j] + R"(, "wall_ns": )" + std::to_string((k + 1) * (j + 1) * 100000) +
                     R"(, "repeats": 1, "scene_size": 1, "max_pos": )" + std::to_string(0.008 / double(1 << (j + k % 3))) +
                     "}\n";
    }
    const std::string results = write_scene("eleven.jsonl", lines);
    const fs::path out = dir / "report";
    const Result r = run({"report", results, "-o", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string page = slurp(out / "index.html");
    const size_t from = page.find("<h2>Verdict</h2>");
    const std::string verdict = page.substr(from, page.find("<h2>Machine</h2>") - from);
    // the fastest per tolerance (5 columns), then each engine's fastest as a row (1 + 3 tolerances)
    EXPECT_EQ(widest_table(verdict), 5u) << verdict;
    EXPECT_TRUE(has(verdict, "<td>simbody</td><td>rk_merson 1.3 ms [")) << verdict;
    const std::string md = slurp(out / "README.md");
    EXPECT_TRUE(has(md, "| physx | forces 1.1 ms [")) << md;
    // 13 curves, at most 6 a panel, the core's first: core + box2d + box2d3 + bullet, then six single
    // curves, then simbody's
    const std::string svg = slurp(out / "accuracy_s.svg");
    EXPECT_TRUE(has(svg, "id=\"axes_3\"") && !has(svg, "id=\"axes_4\"")) << "three panels";
    for (const auto &name : curves)  // every curve is in some panel's legend
        EXPECT_EQ(count(svg, "<!-- " + name + " -->"), 1u) << name;
    EXPECT_TRUE(has(svg, "<!-- dashed: the Pareto front of all engines; grey: the curves of the other panels -->"));
    // dt labels at the curves' ends only (where they collide, fewer): none at the middle steps
    EXPECT_GE(count(svg, "<!-- 0.04 s -->"), 1u);
    EXPECT_GE(count(svg, "<!-- 0.005 s -->"), 1u);
    EXPECT_EQ(count(svg, "<!-- 0.02"), 0u);
    EXPECT_EQ(count(svg, "<!-- 0.01"), 0u);
}

TEST_F(Report, ANonJsonLineIsNamedAndNothingIsWritten)
{
    const std::string bad = write_scene("bad.jsonl", slurp(fixture).substr(0, 40) + "\n");
    const fs::path out = dir / "report";
    const Result r = run({"report", bad, "-o", out.string()});
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err.rfind("stepbench report: " + bad + ":1: not a JSON line (", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(files_in(out).empty());
}

TEST_F(Report, ALineThatIsNeitherMachineNorCaseIsNamed)
{
    const std::string bad = write_scene("bad.jsonl", "{\"record\":\"machine\"}\n{\"x\": 1}\n");
    const Result r = run({"report", bad, "-o", (dir / "report").string()});
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err, "stepbench report: " + bad + ":2: neither a machine record nor a case\n");
    EXPECT_TRUE(files_in(dir / "report").empty());
}

TEST_F(Report, UsageErrors)
{
    Result r = run({"report", fixture});
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(has(r.err, "missing -o DIR")) << r.err;
    r = run({"report", (dir / "absent.jsonl").string(), "-o", (dir / "report").string()});
    EXPECT_EQ(r.status, 1);
    EXPECT_TRUE(has(r.err, (dir / "absent.jsonl").string() + ": cannot read the results file")) << r.err;
    EXPECT_FALSE(fs::exists(dir / "report"));
}

TEST_F(Report, RigidBodiesGetTheirMeasuresReferencesAndInvariantsOverTime)
{
    // A fixture of a top on a ball joint (closed form) and a hinge chain
    // (the jointed reference, Simbody checked by MuJoCo): the rigid tables
    // hold each record's measures, the reference table names the check, and
    // the top's conserved momentum and both scenes' joint gaps are plotted.
    const fs::path out = dir / "report";
    const Result r = run({"report", STEPBENCH_SOURCE_DIR "/tests/data/report_rigid_fixture.jsonl", "-o", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::set<std::string> files = files_in(out);
    for (const char *plot : {"momentum_heavy_top", "joints_heavy_top", "joints_hinge_chain"})
        EXPECT_EQ(files.count(std::string(plot) + ".png") + files.count(std::string(plot) + ".svg"), 2u) << plot;
    EXPECT_EQ(files.count("momentum_hinge_chain.png"), 0u);  // a hinge to the world conserves no momentum
    const std::string md = slurp(out / "README.md");
    EXPECT_TRUE(has(md, "| hinge_chain | jointed reference: simbody rk_merson at accuracy 1e-12 (reduced coordinates), "
                        "to 2 s of 2 s | mujoco rk4 at dt = 0.0001 s: within 8e-11 m (1.5e-11 of the scene size) to "
                        "2 s |")) << md;
    EXPECT_TRUE(has(md, "| engine/method | dt (s) | status | error (m) | orientation error (rad) | energy drift | "
                        "L_g drift | joint gap (m) | hinge axis (rad) |")) << md;
    EXPECT_TRUE(has(md, "| ode/gyro_implicit | 0.001 | ok | 1.400e+00 | 1.397e+00 | 2.120e-03 | 8.430e-02 | "
                        "2.000e-05 | — |")) << md;
    EXPECT_TRUE(has(md, "| ode/gyro_implicit | 0.001 | ok | 2.100e-03 | — | 3.100e-03 | 1.600e-04 | 2.000e-04 |"))
        << md;
    EXPECT_TRUE(has(md, "### Invariants and joints against time")) << md;
}
