// simbody's rigid bodies and joints through its adapter (issue 23): the
// probe's rows, the flip, the read-back's frames, the pendulum against its
// closed form, the heavy top's steady precession, the hinge chain's joints
// and energy, the accuracy-1e-12 references of the jointed scenes, and the
// refusals.
#include "rigid_checks.h"

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>

extern "C" {
#include "stepbench/elliptic.h"
}

namespace {

const char *const kMethods[] = {"explicit_euler", "semi_explicit_euler", "semi_explicit_euler2", "rk2", "rk3",
                                "rk_merson", "rk_feldberg", "verlet", "cpodes"};

const char *const kRigidScenes[] = {"tumbling_box",    "symmetric_top_free", "fast_spin",         "heavy_top",
                                    "pendulum_large",  "double_pendulum",    "hinge_chain",       "pendulum_large_2d",
                                    "double_pendulum_2d", "hinge_chain_2d"};

// Steps `scene` on simbody's `method` at dt, `steps` times, calling
// each(t, bodies) after every step; "" on success, else the failing line.
std::string each_step(const sb_scene &scene, const char *method, double dt, long steps,
                      std::vector<sb_option> options,
                      const std::function<void(double, const std::vector<sb_body_state> &)> &each)
{
    const sb_engine &e = sbtest::engine("simbody");
    char err[512] = "";
    sb_instance *inst = nullptr;
    if (e.create(&scene, method, options.data(), options.size(), &inst, err, sizeof err) != SB_OK)
        return err;
    std::vector<sb_body_state> now(scene.body_count);
    std::string failed;
    for (long k = 0; k < steps && failed.empty(); ++k) {
        if (e.step(inst, dt, err, sizeof err) != SB_OK)
            failed = err;
        else if (e.read_bodies(inst, now.data()) != SB_OK)
            failed = "read_bodies failed";
        else
            each(dt * double(k + 1), now);
    }
    e.destroy(inst);
    return failed;
}

double norm3(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// The probe's row on simbody's method with options, run once per test
// process (each run is 10^4 steps read back, about a second).
const sbtest::BodyRun &probe(const char *method, std::vector<sb_option> options = {})
{
    static std::map<std::string, sbtest::BodyRun> rows;
    std::string key = method;
    for (const sb_option &o : options)
        key += std::string(" ") + o.name + "=" + o.value;
    auto it = rows.find(key);
    if (it == rows.end())
        it = rows.emplace(key, sbtest::probe_row("simbody", method, std::move(options))).first;
    return it->second;
}

sb_status create_status(const sb_scene &scene, const char *method, std::vector<sb_option> options, std::string *err)
{
    const sb_engine &e = sbtest::engine("simbody");
    char line[512] = "";
    sb_instance *inst = nullptr;
    const sb_status s = e.create(&scene, method, options.data(), options.size(), &inst, line, sizeof line);
    if (inst)
        e.destroy(inst);
    *err = line;
    return s;
}

}  // namespace

TEST(RigidSimbody, EveryMethodClaimsRigidBodiesAndJoints)
{
    const sb_engine &e = sbtest::engine("simbody");
    ASSERT_NE(e.read_bodies, nullptr);
    const uint64_t rigid = SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS;
    EXPECT_EQ(e.method_count, sizeof kMethods / sizeof kMethods[0]);
    for (uint32_t k = 0; k < e.method_count; ++k)
        EXPECT_EQ(e.methods[k].capabilities & rigid, rigid) << e.methods[k].name;
}

TEST(RigidSimbody, TheReadBackStartsAtTheScene)
{
    // Every shipped rigid scene, 3-D and 2-D: the assembled state, read
    // back, is the scene's start in the scene's frames (COM, q of the body
    // frame, COM velocity, world omega). 1e-14: the frames' products at t
    // = 0 (X_PF = X_WP^-1 X_WJ, X_BM = X_WB^-1 X_WJ) cost round-off, measured
    // <= 1.1e-16 in q and 5.6e-17 m in x.
    for (const char *name : kRigidScenes) {
        sbtest::Scene scene(name);
        sbtest::BodyRun r = sbtest::run_bodies(scene.s, "simbody", "rk_merson", 1e-3, 0);
        ASSERT_EQ(r.status, SB_OK) << name << ": " << r.error;
        for (size_t i = 0; i < scene.s.body_count; ++i) {
            const sb_body &b = scene.s.bodies[i];
            const sb_body_state &s = r.start[i];
            for (int d = 0; d < 3; ++d) {
                EXPECT_NEAR(s.x[d], b.x[d], 1e-14) << name << " body " << i;
                EXPECT_NEAR(s.v[d], b.v[d], 1e-14 * (1 + norm3(b.v))) << name << " body " << i;
                EXPECT_NEAR(s.omega[d], b.omega[d], 1e-14 * (1 + norm3(b.omega))) << name << " body " << i;
            }
            for (int d = 0; d < 4; ++d)
                EXPECT_NEAR(s.q[d], b.q[d], 1e-14) << name << " body " << i;  // the scene's sign kept
        }
    }
}

TEST(RigidSimbody, SemiExplicitEulerIsTheCoresSymplecticEuler)
{
    // The probe's row of Simbody's SemiExplicitEuler at a fixed 1e-3 s is
    // the issue's 1.002313284 / 1.001156015 / 4.1e-4 rad / 5.792 s, and it
    // is the core's symplectic Euler (explicit gyroscopic term, exponential
    // map): u = (w, v) in Ground first, then q with the new u and the
    // quaternion renormalised, where the core turns by the exponential map.
    // Both turn about the new w, which the turn leaves unchanged, so the
    // body-frame w, hence E, |L| and the flip, are the core's (measured
    // equal to 1e-14); world L's direction is not: 5.5e-9 rad apart.
    const sbtest::BodyRun &r = probe("semi_explicit_euler");
    ASSERT_EQ(r.status, SB_OK) << r.error;
    sbtest::BodyRun core = sbtest::probe_row("core", "symplectic_euler");
    ASSERT_EQ(core.status, SB_OK) << core.error;
    EXPECT_NEAR(r.energy_ratio, 1.002313284, 5e-10);   // the table's 10 digits
    EXPECT_NEAR(r.momentum_ratio, 1.001156015, 5e-10);
    EXPECT_NEAR(r.momentum_angle, 4.1e-4, 0.05e-4);    // the table's 2 digits
    EXPECT_NEAR(r.first_flip, 5.792, 5e-4);            // one step of 1e-3 s resolves the flip
    EXPECT_NEAR(r.energy_ratio, core.energy_ratio, 1e-12);      // "to ~1e-12", the brief
    EXPECT_NEAR(r.momentum_ratio, core.momentum_ratio, 1e-12);
    EXPECT_NEAR(r.momentum_angle, core.momentum_angle, 1e-8);  // 2x measured
    EXPECT_EQ(r.first_flip, core.first_flip);
}

TEST(RigidSimbody, RungeKuttaMersonAtItsAccuracyIsTheProbesRow)
{
    // The probe ran Simbody as it comes: error-controlled, interpolating
    // between its own steps (interpolate=on). At accuracy 1e-3 it takes
    // steps of ~0.5 s and the interpolant flips 0.19 s early; at 1e-8 it is
    // within a step of the closed form. Bounds: the table's digits.
    const sbtest::BodyRun &coarse = probe("rk_merson", {{"accuracy", "1e-3"}, {"interpolate", "on"}});
    ASSERT_EQ(coarse.status, SB_OK) << coarse.error;
    EXPECT_NEAR(coarse.energy_ratio, 1.002901, 5e-7);
    EXPECT_NEAR(coarse.momentum_ratio, 1.004974, 5e-7);
    EXPECT_NEAR(coarse.momentum_angle, 1.9e-3, 0.05e-3);
    EXPECT_NEAR(coarse.first_flip, 5.600, 5e-4);
    const sbtest::BodyRun &fine = probe("rk_merson", {{"accuracy", "1e-8"}, {"interpolate", "on"}});
    ASSERT_EQ(fine.status, SB_OK) << fine.error;
    EXPECT_NEAR(fine.energy_ratio, 1.000000002, 5e-10);
    EXPECT_NEAR(fine.momentum_ratio, 1.000000005, 5e-10);
    EXPECT_NEAR(fine.momentum_angle, 3.5e-8, 0.05e-8);
    EXPECT_NEAR(fine.first_flip, 5.790, 5e-4);
    // Without interpolation (the adapter's default) every call's time ends
    // a step: at 1e-3 s a call, 1e-3 never shortens a step further, and the
    // run is the fixed-step one, exactly (measured).
    const sbtest::BodyRun &landing = probe("rk_merson", {{"accuracy", "1e-3"}});
    const sbtest::BodyRun &fixed = probe("rk_merson");
    ASSERT_EQ(landing.status, SB_OK) << landing.error;
    ASSERT_EQ(fixed.status, SB_OK) << fixed.error;
    EXPECT_EQ(landing.energy_ratio, fixed.energy_ratio);
    EXPECT_EQ(landing.momentum_angle, fixed.momentum_angle);
}

TEST(RigidSimbody, EveryMethodFlipsTheBoxWhenTheClosedFormDoes)
{
    // Simbody's equations are exact: the gyroscopic term is always in (no
    // setting turns it off, so no method here never flips). Each method's
    // first flip at 1e-3 s against the closed form's 5.789013 s, within its
    // measured error plus one step of 1e-3 s (the flip is seen at a step's
    // end): explicit Euler 5.798, semi-explicit Euler 5.792, SemiExplicit-
    // Euler2 5.791, the others 5.790.
    struct Expect { const char *method; double error; };
    for (const Expect &x : {Expect{"explicit_euler", 0.009}, Expect{"semi_explicit_euler", 0.003},
                            Expect{"semi_explicit_euler2", 0.002}, Expect{"rk2", 0.001}, Expect{"rk_merson", 0.001},
                            Expect{"verlet", 0.001}}) {
        const sbtest::BodyRun &r = probe(x.method);
        ASSERT_EQ(r.status, SB_OK) << x.method << ": " << r.error;
        EXPECT_NEAR(r.first_flip, sbtest::kProbeFirstFlip, x.error + 1e-3) << x.method;
    }
}

TEST(RigidSimbody, APrincipalFrameTurnedInTheBodyIsTheSameMotion)
{
    // The probe's box given by its tensor in a body frame turned 30 degrees
    // about x from the principal one (inertia_frame), turned back by q: the
    // same motion, so the same row (1e-12: round-off of the frame changes,
    // as the core's test; measured 1.6e-15 and 1.8e-15).
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    const double yy = 2 * c * c + 3 * s * s, zz = 2 * s * s + 3 * c * c, yz = c * s * (2 - 3);
    char json[640];
    std::snprintf(json, sizeof json,
                  R"({"duration": 10, "gravity": [0, 0, 0], "bodies": [{"mass": 1,
                      "inertia": {"tensor": [[1, 0, 0], [0, %.17g, %.17g], [0, %.17g, %.17g]]},
                      "q": [%.17g, %.17g, 0, 0], "x": [0, 0, 0], "omega": [0.01, 2, 0]}]})",
                  yy, yz, yz, zz, std::cos(-M_PI / 12), std::sin(-M_PI / 12));
    sbtest::Parsed turned(json);
    ASSERT_EQ(turned.error, "");
    sbtest::BodyRun other = sbtest::run_bodies(turned.s, "simbody", "semi_explicit_euler", 1e-3, 10000);
    ASSERT_EQ(other.status, SB_OK) << other.error;
    const sbtest::BodyRun &plain = probe("semi_explicit_euler");
    std::printf("[ measured ] turned frame: E ratio %.3g, |L| ratio %.3g apart\n",
                other.energy_ratio - plain.energy_ratio, other.momentum_ratio - plain.momentum_ratio);
    EXPECT_NEAR(other.energy_ratio, plain.energy_ratio, 1e-12);
    EXPECT_NEAR(other.momentum_ratio, plain.momentum_ratio, 1e-12);
    EXPECT_EQ(other.first_flip, plain.first_flip);
}

TEST(RigidSimbody, PendulumLargeFollowsTheClosedForm)
{
    // theta(t) = 2 arcsin(k sn(K - w0 t, k)), k = sin(theta0 / 2), theta0 =
    // 170 degrees, w0^2 = m g d / I_pivot = 14.715 s^-2 (period 4K/w0 =
    // 3.995546 s), theta from the downward vertical through the pivot.
    // 3-D (a Pin about z) and 2-D (the same Pin): RK-Merson at a fixed 1e-3 s
    // stays within 7.4e-11 rad over 10 s (measured; bound 1e-9 for the
    // round-off near the top, where the motion is most sensitive); at the
    // same dt RK2 within 1.7e-4 rad and semi-explicit Euler 3.8e-3 (bounds
    // at 1.5x measured).
    const double k = std::sin(85.0 * M_PI / 180.0), m = k * k, K = sb_elliptic_k(m), w0 = std::sqrt(14.715);
    struct Expect { const char *scene, *method; double bound; };
    for (const Expect &x : {Expect{"pendulum_large", "rk_merson", 1e-9}, Expect{"pendulum_large_2d", "rk_merson", 1e-9},
                            Expect{"pendulum_large", "rk2", 2.5e-4},
                            Expect{"pendulum_large", "semi_explicit_euler", 5.7e-3}}) {
        sbtest::Scene scene(x.scene);
        double worst = 0.0;
        const std::string failed =
            each_step(scene.s, x.method, 1e-3, 10000, {}, [&](double t, const std::vector<sb_body_state> &b) {
                double sn, cn, dn;
                sb_jacobi(K - w0 * t, m, &sn, &cn, &dn);
                const double theta = std::atan2(b[0].x[0], -b[0].x[1]);
                worst = std::fmax(worst, std::fabs(theta - 2.0 * std::asin(k * sn)));
            });
        ASSERT_EQ(failed, "") << x.scene << " " << x.method;
        EXPECT_LE(worst, x.bound) << x.scene << " " << x.method;
        std::printf("[ measured ] %s %s dt 1e-3: max |theta - closed form| %.3g rad over 10 s\n", x.scene, x.method,
                    worst);
    }
}

TEST(RigidSimbody, HeavyTopPrecessesSteadily)
{
    // heavy_top starts in steady precession: symmetry axis 30 degrees from
    // the vertical, precession rate phi' = 2.687 rad/s about z (from the
    // scene's omega: w = phi' z + psi' e3; it solves I1_pivot phi'^2 cos 30
    // - I3 w3 phi' + m g l = 0). RK-Merson at 1e-3 s over 5 s (h |w| = 0.1):
    // the axis stays at 30 degrees within 4.2e-8 rad, the COM's azimuth
    // follows -pi/2 + phi' t within 1.8e-6 rad and E within 6.1e-10
    // (measured, its truncation error: 32x less at 5e-4 s, and 9e-12 rad,
    // 1.3e-9 rad, 4e-14 at accuracy 1e-12; bounds 2x). The ball joint's
    // anchor stays at the origin (0.1 m from the COM) to round-off.
    sbtest::Scene scene("heavy_top");
    const sb_body &b0 = scene.s.bodies[0];
    const double e3[3] = {0, -0.5, std::sqrt(0.75)};
    const double psi = -b0.omega[1] / 0.5, phi = b0.omega[2] - e3[2] * psi;
    double nutation = 0, phase = 0;
    const std::string failed =
        each_step(scene.s, "rk_merson", 1e-3, 5000, {}, [&](double t, const std::vector<sb_body_state> &b) {
            const double *x = b[0].x;
            nutation = std::fmax(nutation, std::fabs(std::acos(x[2] / norm3(x)) - M_PI / 6));
            const double az = std::remainder(std::atan2(x[1], x[0]) - (-M_PI / 2 + phi * t), 2 * M_PI);
            phase = std::fmax(phase, std::fabs(az));
        });
    ASSERT_EQ(failed, "");
    sbtest::BodyRun r = sbtest::run_bodies(scene.s, "simbody", "rk_merson", 1e-3, 5000);
    ASSERT_EQ(r.status, SB_OK) << r.error;
    std::printf("[ measured ] heavy_top rk_merson 1e-3: nutation %.3g rad, precession phase %.3g rad, E-1 %.3g, "
                "gap %.3g m\n",
                nutation, phase, r.energy_ratio - 1, r.worst_drift.anchor_gap);
    EXPECT_NEAR(phi, 2.687, 1e-3);
    EXPECT_LE(nutation, 8.4e-8);
    EXPECT_LE(phase, 3.7e-6);
    EXPECT_NEAR(r.energy_ratio, 1.0, 1.2e-9);
    EXPECT_LE(r.worst_drift.anchor_gap, 1e-14);  // reduced coordinates: the anchor is a q-independent station
}

TEST(RigidSimbody, HingeChainStaysOnItsJoints)
{
    // Reduced coordinates: a Pin keeps its anchor and axis by construction,
    // so the only drift is the round-off of the frames' products: measured
    // <= 4.5e-16 m and exactly 0 rad (the links turn about z only) at 1e-3 s
    // for every method. The chain starts at rest on y = 0, E0 = 0: energy
    // error is |E(2 s) - E0| over M g (1 m), measured per method at 1e-3 s
    // (semi-explicit Euler 0.0545, RK2 5.2e-5, RK-Merson 4.95e-9, Verlet
    // 4.2e-5; bounds 2x).
    sbtest::Scene scene("hinge_chain");
    double mg = 0;
    for (size_t i = 0; i < scene.s.body_count; ++i)
        mg += scene.s.bodies[i].mass * 9.81;
    struct Expect { const char *method; double energy; };
    for (const Expect &x : {Expect{"semi_explicit_euler", 0.11}, Expect{"rk2", 1.04e-4}, Expect{"rk_merson", 9.9e-9},
                            Expect{"verlet", 8.4e-5}}) {
        sbtest::BodyRun r = sbtest::run_bodies(scene.s, "simbody", x.method, 1e-3);
        ASSERT_EQ(r.status, SB_OK) << x.method << ": " << r.error;
        const double de =
            std::fabs(sb_bodies_energy(&scene.s, r.end.data()) - sb_bodies_energy(&scene.s, r.start.data())) / mg;
        std::printf("[ measured ] hinge_chain %s dt 1e-3: gap %.3g m, axis %.3g rad, |dE|/(M g 1 m) %.3g\n", x.method,
                    r.worst_drift.anchor_gap, r.worst_drift.axis_angle, de);
        EXPECT_LE(r.worst_drift.anchor_gap, 1e-14) << x.method;
        EXPECT_LE(r.worst_drift.axis_angle, 1e-14) << x.method;
        EXPECT_LE(de, x.energy) << x.method;
    }
    // The 2-D chain is the same Pins about z: its links' moments about x
    // and y (a plate's, I/2) never enter, so it is the 3-D run to round-off
    // (measured 0 m apart after 2 s: the same arithmetic).
    sbtest::Scene flat("hinge_chain_2d");
    sbtest::BodyRun a = sbtest::run_bodies(scene.s, "simbody", "rk_merson", 1e-3);
    sbtest::BodyRun b = sbtest::run_bodies(flat.s, "simbody", "rk_merson", 1e-3);
    ASSERT_EQ(b.status, SB_OK) << b.error;
    double apart = 0;
    for (size_t i = 0; i < scene.s.body_count; ++i)
        for (int d = 0; d < 3; ++d)
            apart = std::fmax(apart, std::fabs(a.end[i].x[d] - b.end[i].x[d]));
    std::printf("[ measured ] hinge_chain 2-D vs 3-D: %.3g m\n", apart);
    EXPECT_LE(apart, 1e-12);
}

TEST(RigidSimbody, ReferencesAtAccuracy1e12AgreeWithOnesAt1e10)
{
    // The harness's reference for the jointed scenes without a closed form:
    // RK-Merson error-controlled to 1e-12, read at the scene's samples. A
    // second run at 1e-10 agrees to (measured) 4.4e-11 m over the double
    // pendulum's first 2 s (2.0e-8 m by 10 s: it is chaotic) and 1.7e-11 m
    // over the hinge chain's first 1 s (6.3e-11 m over its 2 s); bounds 10x.
    struct Expect { const char *scene; double dt, duration, agree; };
    for (const Expect &x : {Expect{"double_pendulum", 0.05, 2.0, 4.4e-10}, Expect{"hinge_chain", 0.02, 1.0, 1.7e-10}}) {
        sbtest::Scene scene(x.scene);
        const long steps = std::lround(x.duration / x.dt);
        std::vector<std::vector<sb_body_state>> fine, coarse;
        auto t0 = std::chrono::steady_clock::now();
        std::string failed = each_step(scene.s, "rk_merson", x.dt, steps, {{"accuracy", "1e-12"}},
                                       [&](double, const std::vector<sb_body_state> &b) { fine.push_back(b); });
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ASSERT_EQ(failed, "") << x.scene;
        failed = each_step(scene.s, "rk_merson", x.dt, steps, {{"accuracy", "1e-10"}},
                           [&](double, const std::vector<sb_body_state> &b) { coarse.push_back(b); });
        ASSERT_EQ(failed, "") << x.scene;
        double worst = 0;
        for (size_t k = 0; k < fine.size(); ++k)
            for (size_t i = 0; i < scene.s.body_count; ++i)
                for (int d = 0; d < 3; ++d)
                    worst = std::fmax(worst, std::fabs(fine[k][i].x[d] - coarse[k][i].x[d]));
        std::printf("[ measured ] %s: accuracy 1e-12 %.2f s for %.1f s; 1e-12 vs 1e-10 %.3g m\n", x.scene, seconds,
                    x.duration, worst);
        EXPECT_LE(worst, x.agree) << x.scene;
    }
}

TEST(RigidSimbody, FastSpinIsNotCapped)
{
    // Simbody has no angular-speed cap: fast_spin (500 rad/s about the
    // major axis) keeps |w| and E under RK-Merson at 1e-3 s (h |w| = 0.5
    // rad a step; measured |w| 500.000131 at 2 s from 500.00025, E within
    // 1.2e-8). Semi-explicit Euler's explicit gyroscopic term is unstable
    // there (it leaves every bound), the scheme's and not a cap.
    sbtest::Scene scene("fast_spin");
    sbtest::BodyRun r = sbtest::run_bodies(scene.s, "simbody", "rk_merson", 1e-3);
    ASSERT_EQ(r.status, SB_OK) << r.error;
    EXPECT_NEAR(norm3(r.end[0].omega), 500.000131, 1e-5);
    EXPECT_NEAR(r.energy_ratio, 1.0, 2.4e-8);  // 2x measured
}

TEST(RigidSimbody, AFreeBodyIn2DIsPlanar)
{
    // A 2-D body no joint holds is a Planar mobilizer (turn about z, slide
    // in x, y): thrown and spinning under gravity, RK-Merson integrates the
    // parabola and the constant spin exactly, and the read-back is the 2-D
    // form (q about z, omega along z, nothing out of the plane). 1e-12:
    // round-off over 1000 steps (measured 6.2e-14).
    sbtest::Parsed thrown(R"({"dim": 2, "duration": 1, "gravity": [0, -9.81],
        "bodies": [{"mass": 2, "inertia": 0.5, "x": [0, 0], "v": [1, 2], "angle": 0.3, "omega": 5}]})");
    ASSERT_EQ(thrown.error, "");
    double worst = 0;
    bool planar = true;
    const std::string failed =
        each_step(thrown.s, "rk_merson", 1e-3, 1000, {}, [&](double t, const std::vector<sb_body_state> &b) {
            const sb_body_state &s = b[0];
            const double a = 0.3 + 5 * t;
            worst = std::fmax(worst, std::fabs(s.x[0] - t));
            worst = std::fmax(worst, std::fabs(s.x[1] - (2 * t - 0.5 * 9.81 * t * t)));
            worst = std::fmax(worst, std::fabs(s.v[1] - (2 - 9.81 * t)));
            worst = std::fmax(worst, std::fabs(s.q[0] - std::cos(a / 2)) + std::fabs(s.q[3] - std::sin(a / 2)));
            worst = std::fmax(worst, std::fabs(s.omega[2] - 5));
            planar = planar && s.q[1] == 0 && s.q[2] == 0 && s.x[2] == 0 && s.v[2] == 0 && s.omega[0] == 0 &&
                     s.omega[1] == 0;
        });
    ASSERT_EQ(failed, "");
    std::printf("[ measured ] thrown 2-D body: %.3g off the closed form\n", worst);
    EXPECT_LE(worst, 1e-12);
    EXPECT_TRUE(planar);
}

TEST(RigidSimbody, ATreeNoJointHoldsToTheWorldIsFree)
{
    // A dumbbell of two balls joined by a ball joint, turning at 2 rad/s
    // about z and drifting, no gravity: body 0 is the root of its tree (a
    // Free mobilizer on Ground), body 1 hangs on it by a Ball. The scene's
    // velocities fit the joint (its anchor moves alike on both), so the
    // start is the scene's; E, |L| about the origin and the anchor keep to
    // round-off over 1 s at 1e-3 s (measured 1.2e-14, 1.0e-14, 9.5e-16 m).
    sbtest::Parsed bell(R"({"duration": 1, "gravity": [0, 0, 0], "bodies": [
        {"mass": 1, "shape": {"type": "sphere", "radius": 0.5}, "x": [0, 0, 0], "v": [1, 0, 0], "omega": [0, 0, 2]},
        {"mass": 1, "shape": {"type": "sphere", "radius": 0.5}, "x": [1, 0, 0], "v": [1, 2, 0], "omega": [0, 0, 2]}],
        "joints": [{"type": "ball", "a": 1, "b": 0, "anchor": [0.5, 0, 0]}]})");
    ASSERT_EQ(bell.error, "");
    sbtest::BodyRun r = sbtest::run_bodies(bell.s, "simbody", "rk_merson", 1e-3);
    ASSERT_EQ(r.status, SB_OK) << r.error;
    for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(r.start[1].v[d], bell.s.bodies[1].v[d], 1e-15);
    std::printf("[ measured ] dumbbell: E-1 %.3g, |L|-1 %.3g, gap %.3g m\n", r.energy_ratio - 1, r.momentum_ratio - 1,
                r.worst_drift.anchor_gap);
    EXPECT_NEAR(r.energy_ratio, 1.0, 1e-12);
    EXPECT_NEAR(r.momentum_ratio, 1.0, 1e-12);
    EXPECT_LE(r.worst_drift.anchor_gap, 1e-14);
}

TEST(RigidSimbody, RefusesWhatATreeOfMobilizersCannotExpress)
{
    std::string err;
    // a loop: the pendulum's rod held by a second hinge to the world
    sbtest::Parsed loop(R"({"duration": 1, "bodies": [{"mass": 1, "inertia": [1, 1, 1],
        "shape": {"type": "sphere", "radius": 1}, "x": [0.5, 0, 0]}],
        "joints": [{"type": "hinge", "a": 0, "b": "world", "anchor": [0, 0, 0], "axis": [0, 0, 1]},
                   {"type": "ball", "a": 0, "b": "world", "anchor": [1, 0, 0]}]})");
    ASSERT_EQ(loop.error, "");
    EXPECT_EQ(create_status(loop.s, "rk_merson", {}, &err), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(err, "engine simbody cannot express joint 1 (ball): it closes a loop at body 0, already reached "
                   "through joint 0, and Simbody's mobilizers form a tree");
    // a start that does not fit its joint: a hinge about z, the body turning about x
    sbtest::Parsed off(R"({"duration": 1, "bodies": [{"mass": 1, "inertia": [1, 1, 1],
        "shape": {"type": "sphere", "radius": 1}, "x": [0.5, 0, 0], "omega": [1, 0, 0]}],
        "joints": [{"type": "hinge", "a": 0, "b": "world", "anchor": [0, 0, 0], "axis": [0, 0, 1]}]})");
    ASSERT_EQ(off.error, "");
    EXPECT_EQ(create_status(off.s, "rk_merson", {}, &err), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(err, "engine simbody cannot start body 0 as the scene does: its velocity does not fit its hinge "
                   "(joint 0) (off by 1 rad/s and 0 m/s; reduced coordinates start on their joints)");
    // particles beside bodies
    sbtest::Parsed mixed(R"({"duration": 1, "particles": [{"x": [0, 0, 0], "mass": 1}],
        "bodies": [{"mass": 1, "inertia": [1, 1, 1], "x": [0, 0, 0]}]})");
    ASSERT_EQ(mixed.error, "");
    EXPECT_EQ(create_status(mixed.s, "rk_merson", {}, &err), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(err, "engine simbody maps a scene of rigid bodies and joints alone: no particles beside the bodies");
    // interpolation needs error control
    sbtest::Scene box("tumbling_box");
    EXPECT_EQ(create_status(box.s, "rk_merson", {{"interpolate", "on"}}, &err), SB_ERR_INVALID);
    EXPECT_EQ(err, "option interpolate: method rk_merson steps fixed, landing on every call's time; interpolation "
                   "needs accuracy=TOL");
    EXPECT_EQ(create_status(box.s, "rk_merson", {{"interpolate", "yes"}}, &err), SB_ERR_INVALID);
    EXPECT_EQ(err, "option interpolate: expected on or off, got \"yes\"");
}
