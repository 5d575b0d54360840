// The reference of jointed bodies (joint_reference.h): Simbody at accuracy
// 1e-12 meets the pendulum's closed form, MuJoCo's rk4 confirms it on the
// hinge chain over the whole run and converges to it at fourth order, a
// chaotic double pendulum is compared only up to where the two agree, an
// accuracy case records all of it, and so do the other kinds on rigid
// scenes (stability, determinism, extreme).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "cli_support.h"
#include "support.h"

extern "C" {
#include "case_converged.h"
#include "converged_reference.h"
#include "joint_reference.h"
}

using namespace clitest;

namespace {

struct Reference {
    sb_joint_reference ref{};
    std::string err;
    explicit Reference(const sb_scene &s)
    {
        char e[512] = "";
        if (sb_joint_reference_get(&sbtest::engine(SB_JOINT_REFERENCE_ENGINE), &sbtest::engine(SB_JOINT_CHECK_ENGINE),
                                   &s, nullptr, &ref, e, sizeof e) != 0)
            err = e;
    }
};

double compare(const Reference &r, const sb_scene &s, const char *engine, const char *method, double dt,
               size_t *compared = nullptr)
{
    double max_pos = 0, rms = 0;
    size_t n = 0;
    char err[512];
    if (sb_joint_reference_compare(&r.ref, &sbtest::engine(SB_JOINT_REFERENCE_ENGINE), &sbtest::engine(engine),
                                   method, nullptr, 0, &s, dt, nullptr, &max_pos, &rms, &n, err, sizeof err) != 0)
        throw std::runtime_error(err);
    if (compared)
        *compared = n;
    return max_pos;
}

} // namespace

TEST(JointReference, SimbodyAtItsReferenceAccuracyMeetsThePendulumsClosedForm)
{
    // The 1 m rod from 170 deg (a closed form: θ = 2 arcsin(k sn(K − ω0 t, k))):
    // Simbody's RK-Merson at 1e-12, reported every 1e-3 s, lies within 1e-9
    // of the scene size of it (points: the centre and the axis tips at 1 m)
    sbtest::Scene s("pendulum_large");
    sbtest::Run run(s.s, SB_JOINT_REFERENCE_METHOD, 1e-3, 0, 201, SB_JOINT_REFERENCE_ENGINE,
                    {{"accuracy", "1e-12"}});
    ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
    ASSERT_TRUE(run.r.has_reference);
    EXPECT_LT(run.r.max_pos, 1e-9 * run.r.scene_size) << run.r.max_pos;
}

TEST(JointReference, MujocoConfirmsTheHingeChainOverTheWholeRunAndConvergesToItAtFourthOrder)
{
    sbtest::Scene s("hinge_chain");
    Reference r(s.s);
    ASSERT_EQ(r.err, "");
    EXPECT_EQ(r.ref.horizon, (size_t)SB_REFERENCE_INTERVALS + 1);
    EXPECT_DOUBLE_EQ(r.ref.horizon_time, s.s.duration);
    EXPECT_LE(r.ref.check_max, SB_JOINT_HORIZON_TOLERANCE * r.ref.scene_size);
    EXPECT_DOUBLE_EQ(r.ref.check_dt, 1e-4);
    // MuJoCo's rk4 on hinge angles converges to it at fourth order: 1.56e-5
    // m at 2e-3 s, 8.4e-7 at 1e-3 (order 4.2), far above the check's 8e-11
    size_t compared = 0;
    const double coarse = compare(r, s.s, "mujoco", "rk4", 2e-3, &compared);
    const double fine = compare(r, s.s, "mujoco", "rk4", 1e-3);
    EXPECT_EQ(compared, (size_t)SB_REFERENCE_INTERVALS + 1);
    EXPECT_GT(fine, 1000 * r.ref.check_max);
    EXPECT_NEAR(std::log2(coarse / fine), 4.0, 0.3) << coarse << " " << fine;
    // ... and a maximal-coordinate engine is measured with its joints' drift in it
    EXPECT_GT(compare(r, s.s, "ode", "gyro_implicit", 2e-3), 1e-5);
}

TEST(JointReference, AChaoticDoublePendulumIsComparedUpToWhereTheTwoAgree)
{
    // Released 5 deg from upright, the two engines agree within 1e-9 of the
    // scene size for 3 s (measured 2.7e-9 m) and have parted by 9.3e-8 m at
    // 5 s: the horizon is the table time 3 s, and cases stop there. (The
    // shipped double_pendulum, released level, agrees to 3.8e-9 m over its
    // whole 10 s.)
    sbtest::Scene s(sbtest::test_scene_path("double_pendulum_upright"));
    Reference r(s.s);
    ASSERT_EQ(r.err, "");
    ASSERT_GT(r.ref.horizon, 1u);
    ASSERT_LT(r.ref.horizon, (size_t)SB_REFERENCE_INTERVALS + 1);
    EXPECT_LE(r.ref.check_max, SB_JOINT_HORIZON_TOLERANCE * r.ref.scene_size);
    EXPECT_GT(r.ref.check_end, SB_JOINT_HORIZON_TOLERANCE * r.ref.scene_size);
    char text[320];
    sb_joint_reference_check_describe(&r.ref, text, sizeof text);
    EXPECT_NE(std::string(text).find(", where they part by more than 1e-09 of it; "), std::string::npos) << text;
    size_t compared = 0;
    const double euler = compare(r, s.s, "mujoco", "euler", 1e-3, &compared);
    EXPECT_EQ(compared, r.ref.horizon);
    // cached: a second suite reads the check and the table back, to the bit
    const std::string cache = ::testing::TempDir() + "joint_reference_cache";
    std::filesystem::remove_all(cache);
    for (int pass = 0; pass < 2; ++pass) {
        sb_joint_reference again{};
        char err[512];
        ASSERT_EQ(sb_joint_reference_get(&sbtest::engine(SB_JOINT_REFERENCE_ENGINE),
                                         &sbtest::engine(SB_JOINT_CHECK_ENGINE), &s.s, cache.c_str(), &again, err,
                                         sizeof err), 0) << err;
        EXPECT_EQ(again.cached, pass);
        EXPECT_EQ(again.horizon, r.ref.horizon);
        EXPECT_EQ(again.check_end, r.ref.check_end);
        double max_pos = 0, rms = 0;
        size_t n = 0;
        ASSERT_EQ(sb_joint_reference_compare(&again, &sbtest::engine(SB_JOINT_REFERENCE_ENGINE),
                                             &sbtest::engine("mujoco"), "euler", nullptr, 0, &s.s, 1e-3, cache.c_str(),
                                             &max_pos, &rms, &n, err, sizeof err), 0) << err;
        EXPECT_EQ(max_pos, euler);
    }
}

TEST(JointReference, AnAccuracyCaseOfAJointedSceneIsMeasuredAgainstIt)
{
    sbtest::Scene s("hinge_chain_2d");
    const sb_case_converged ce =
        sb_case_converged_errors(&sbtest::host(), &sbtest::engine("box2d"), "revolute_joint", nullptr, 0, &s.s, 1e-3);
    ASSERT_TRUE(ce.ok) << ce.reference;
    EXPECT_EQ(std::string(ce.reference).rfind("jointed reference: simbody rk_merson at accuracy 1e-12 (reduced "
                                              "coordinates), to 2 s of 2 s", 0), 0u) << ce.reference;
    EXPECT_EQ(std::string(ce.check).rfind("mujoco rk4 at dt = 0.0001 s: within ", 0), 0u) << ce.check;
    EXPECT_GT(ce.max_pos, 0.0);
    EXPECT_EQ(ce.times, (size_t)SB_REFERENCE_INTERVALS + 1);
}

TEST_F(Cli, RigidScenesRunInTheStabilityDeterminismAndExtremeKinds)
{
    // One suite of the kinds beside accuracy on rigid scenes. Measured:
    // the core's symplectic Euler on the tumbling box is stable to 0.0596 s
    // (bisected to 1 %), MuJoCo's Euler on the 170 deg pendulum to 0.309 s,
    // neither beside a linear theory (rotation is nonlinear); two fresh ODE
    // processes on the hinge chain end bit for bit alike; on the 1000:1
    // chain MuJoCo's rk4 (reduced coordinates) is 8.1e-6 m from the jointed
    // reference and ODE's maximal coordinates 2.1e-3 m, with its joints apart.
    const fs::path suite = dir / "rigid_kinds.json", out = dir / "rigid_kinds.jsonl";
    std::ofstream(suite) << R"({"name": "rigid_kinds", "groups": [
      {"kind": "stability", "scenes": ["tumbling_box"], "engines": {"core": ["symplectic_euler"]}, "dt_max": 1},
      {"kind": "stability", "scenes": ["pendulum_large"], "engines": {"mujoco": ["euler"]}, "dt_max": 1},
      {"kind": "determinism", "scenes": ["hinge_chain"], "engines": {"ode": ["gyro_implicit"]}, "dt": [0.001]},
      {"kind": "extreme", "scenes": ["extreme_heavy_tip_chain"],
       "engines": {"mujoco": ["rk4"], "ode": ["gyro_implicit"]},
       "dt": [0.001], "shows": "the 1000:1 chain"}]})";
    const Result r = run({"run", suite.string(), "--out", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<std::string, json_t *> by_id = records_by_id(out);
    auto number = [&](const char *id, const char *key) {
        json_t *c = by_id[id];
        return c ? json_number_value(json_object_get(c, key)) : NAN;
    };
    auto text = [&](const char *id, const char *key) {
        json_t *c = by_id[id];
        const char *t = c ? json_string_value(json_object_get(c, key)) : nullptr;
        return std::string(t ? t : "");
    };
    const char *box = "stability|tumbling_box|core|symplectic_euler|max=1";
    const char *pendulum = "stability|pendulum_large|mujoco|euler|max=1";
    EXPECT_EQ(text(box, "status"), "ok");
    EXPECT_NEAR(number(box, "limit_dt"), 0.0596, 0.002);
    EXPECT_NEAR(number(pendulum, "limit_dt"), 0.309, 0.005);
    EXPECT_EQ(text(box, "theory_basis"), "none: rigid-body rotation is nonlinear (a linearisation at the start holds "
                                         "for small motions only); the limit is measured");
    EXPECT_NE(text(pendulum, "criterion").find("no perturbation test (a jointed scene's start cannot be moved without "
                                               "breaking its joints)"), std::string::npos);
    json_t *det = by_id["determinism|hinge_chain|ode|gyro_implicit|dt=0.001"];
    ASSERT_NE(det, nullptr);
    EXPECT_TRUE(json_is_true(json_object_get(det, "deterministic")));
    const char *reduced = "extreme|extreme_heavy_tip_chain|mujoco|rk4|dt=0.001";
    const char *maximal = "extreme|extreme_heavy_tip_chain|ode|gyro_implicit|dt=0.001";
    EXPECT_EQ(text(reduced, "reference").rfind("jointed reference: simbody rk_merson", 0), 0u)
        << text(reduced, "reference");
    EXPECT_LT(number(reduced, "max_pos"), 2e-5);
    EXPECT_GT(number(maximal, "max_pos"), 1e-3);
    const auto gap = [&](const char *id) {
        return json_number_value(json_object_get(json_object_get(by_id[id], "rigid"), "joint_gap"));
    };
    EXPECT_LT(gap(reduced), 1e-12);
    EXPECT_GT(gap(maximal), 1e-6);
    for (auto &kv : by_id)
        json_decref(kv.second);
}
