// simbody's rigid bodies and joints through its adapter (issue 23): the
// probe's rows, the flip, the read-back's frames, the pendulum against its
// closed form, the heavy top's steady precession, the hinge chain's joints
// and energy, the accuracy-1e-12 references of the jointed scenes, and the
// refusals; and its contacts (issue 24) against the closed forms.
#include "rigid_checks.h"
#include "contact_checks.h"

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

// ---------------------------------------------------------------------------
// Contacts (issue 24): Simbody's compliant contact (simbody_contacts.cpp),
// Hunt-Crossley spheres and the brick-half-space penalty, Stribeck friction
// with transition velocity vt = 0.01 m/s. Every run at 1e-3 s, RK-Merson at
// a fixed step unless a test says otherwise.

namespace {

namespace contact = sbtest::contact;

const double kG = 9.81;

const double *plane_normal(const sb_scene &s) { return s.colliders[0].normal; }

// Simbody's Stribeck curve below the transition velocity vt (mu_s = mu_d):
// mu(u) = mu step5(u / vt), step5(x) = 10 x^3 - 15 x^4 + 6 x^5. A body
// friction holds needs mu(u) = `needed`: it creeps at u = vt x with
// step5(x) = needed / mu (bisection; step5 rises on [0, 1]).
double creep_fraction(double needed, double mu)
{
    double lo = 0, hi = 1;
    for (int k = 0; k < 60; ++k) {
        const double x = 0.5 * (lo + hi), step5 = x * x * x * (10 + x * (-15 + 6 * x));
        (step5 < needed / mu ? lo : hi) = x;
    }
    return 0.5 * (lo + hi);
}

double wall_seconds(std::chrono::steady_clock::time_point since)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

TEST(RigidSimbody, EveryMethodClaimsPlanesPairsFrictionAndRestitution)
{
    const sb_engine &e = sbtest::engine("simbody");
    const uint64_t contacts = SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION;
    for (uint32_t k = 0; k < e.method_count; ++k) {
        EXPECT_EQ(e.methods[k].capabilities & contacts, contacts) << e.methods[k].name;
        EXPECT_NE(std::string(e.methods[k].description).find("transition velocity 0.01 m/s"), std::string::npos);
    }
}

TEST(RigidSimbody, ABoxSlidesDownTheSlopeAtTheClosedFormAcceleration)
{
    // incline_slide: a = g (sin 30 - 0.3 cos 30) = 2.3563 m/s^2. Sliding
    // faster than 3 vt = 0.03 m/s the Stribeck curve is mu_d = 0.3 exactly,
    // and the box has settled 2.1e-5 m into its penalty contact within the
    // first hundredth of a second, so from 0.2 s on the slide is Coulomb's:
    // measured a rel. error 8.7e-12 at a fixed 1e-3 s (bound 1e-9: the
    // round-off of 0.8 s of speeds). max_pos, the position against the
    // closed form, is the start's: below vt the friction is mu step5(u/vt) <
    // mu, so the box gains 4.1e-4 m/s in its first milliseconds (measured
    // v(0.2 s) - 0.2 a) and runs 4.1e-4 m ahead by 1 s (measured; max_pos
    // 4.44e-4 m with the axis tips at 1 m, the orientation; bounds 3e-4 to
    // 5e-4).
    sbtest::Scene scene("incline_slide");
    const double closed = kG * (0.5 - 0.3 * std::sqrt(0.75));
    EXPECT_NEAR(closed, 2.3563, 5e-5);
    auto run = contact::run(scene.s, "simbody", "rk_merson", 1e-3);
    ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
    const double a = contact::acceleration(*run, 0.2, 1.0);
    std::printf("[ measured ] incline_slide rk_merson 1e-3: a %.9f m/s^2 (rel %.3g), max_pos %.3g m\n", a,
                a / closed - 1, run->r.max_pos);
    EXPECT_NEAR(a / closed, 1.0, 1e-9);
    EXPECT_GT(run->r.max_pos, 3e-4);
    EXPECT_LT(run->r.max_pos, 5e-4);
}

TEST(RigidSimbody, EveryMethodSlidesTheBoxAt1e3)
{
    // The same slide on every integrator at a fixed 1e-3 s (cpodes error-
    // controlled to 1e-8): the contact's normal mode, sqrt(4 k / m) = 632
    // rad/s, is h w = 0.63 a step, inside every method's stability but
    // explicit Euler's (|1 + h lambda|^2 = 1.24 at zeta 0.13: the mode grows
    // until the one-sided contact lets go, so it stays bounded): Euler's
    // acceleration is 0.23 % low (measured -0.00225; bound 0.3 %; on
    // incline_stick it creeps at 56 mm/s, 9x the fixed point), every other
    // method's within 1e-10 (measured <= 8.9e-11; bound 1e-9), max_pos the start's
    // 3e-4 to 1.9e-3 m (measured rk2 3.1e-4 ... semi-explicit Euler 1.9e-3).
    sbtest::Scene scene("incline_slide");
    const double closed = kG * (0.5 - 0.3 * std::sqrt(0.75));
    for (const char *m : kMethods) {
        auto run = contact::run(scene.s, "simbody", m, 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << m << ": " << run->r.detail;
        const double rel = contact::acceleration(*run, 0.2, 1.0) / closed - 1;
        std::printf("[ measured ] incline_slide %s 1e-3: a rel %.3g, max_pos %.3g m\n", m, rel, run->r.max_pos);
        if (std::string(m) == "explicit_euler")
            EXPECT_NEAR(rel, -0.00225, 0.00075) << m;
        else
            EXPECT_NEAR(rel, 0.0, 1e-9) << m;
        EXPECT_LT(run->r.max_pos, 2e-3) << m;
    }
}

TEST(RigidSimbody, TheTurnedSlopeSlidesDownItsFallLine)
{
    // The slope turned 45 degrees about y: Simbody's friction is a circular
    // cone at each contact point (f_t = mu(|u|) f_n against the slip u), so
    // nothing depends on the world axes: the same acceleration (measured rel.
    // error 8.7e-12) and a path along the fall line (measured 1.8e-5 rad, the
    // same as on the plain slope: the start's settling; bound 1e-4). A
    // pyramid along the world axes would bend the path off the fall line
    // and change a.
    sbtest::Scene scene("incline_slide_turned");
    const double closed = kG * (0.5 - 0.3 * std::sqrt(0.75));
    auto run = contact::run(scene.s, "simbody", "rk_merson", 1e-3);
    ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
    const double a = contact::acceleration(*run, 0.2, 1.0);
    const double angle =
        contact::path_angle_from_fall_line(*run, scene.s, plane_normal(scene.s), run->r.sample_count - 1);
    std::printf("[ measured ] incline_slide_turned rk_merson 1e-3: a %.9f m/s^2 (rel %.3g), angle %.3g rad, max_pos "
                "%.3g m\n",
                a, a / closed - 1, angle, run->r.max_pos);
    EXPECT_NEAR(a / closed, 1.0, 1e-9);
    EXPECT_LE(angle, 1e-4);
}

TEST(RigidSimbody, AHeldBoxCreepsAtAFractionOfTheTransitionVelocity)
{
    // incline_stick (mu 0.8 > tan 30): Simbody's friction has no sticking;
    // it holds the box where mu step5(u/vt) = tan 30, so the box creeps
    // down the slope at u = 0.6231 vt = 6.231 mm/s (creep_fraction), 6.2 cm
    // in the 10 s. Measured at 1e-3 s: 6.2312e-3 m/s (rel. 1e-6 of the
    // fixed point; bound 1e-4) and 0.0623125 m (bound: 10 s of it within
    // 0.5 %, the start's settling). 1.3 s of CPU (RK-Merson, 10^4 steps;
    // more wall time on a loaded machine).
    // The friction's slope there, mu N step5'/vt = 1100 N s/m on 1 kg, is
    // stiff: at 2e-3 s RK-Merson, and at 1e-3 s RK2 and Verlet, creep
    // faster (measured 7.9, 7.3, 7.5 mm/s: h times that slope is 1.1-2.2,
    // the steps do not resolve it); cpodes lands on it too (measured), and
    // the turned slope's box creeps the same 6.231 mm/s, 3.4e-4 rad off its
    // fall line (measured).
    sbtest::Scene scene("incline_stick");
    const double vc = 0.01 * creep_fraction(std::tan(M_PI / 6), 0.8);
    auto t0 = std::chrono::steady_clock::now();
    auto run = contact::run(scene.s, "simbody", "rk_merson", 1e-3);
    ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
    const sb_creep c = contact::creep(*run, plane_normal(scene.s));
    std::printf("[ measured ] incline_stick rk_merson 1e-3: creep %.7g m, speed %.7g m/s (fixed point %.7g; %.2f s)\n",
                c.distance, c.speed, vc, wall_seconds(t0));
    EXPECT_NEAR(vc, 6.231e-3, 1e-6);
    EXPECT_NEAR(c.speed / vc, 1.0, 1e-4);
    EXPECT_NEAR(c.distance / (10 * vc), 1.0, 5e-3);
}

TEST(RigidSimbody, ASmallerTransitionVelocityCreepsInProportion)
{
    // transition_velocity=1e-3: the creep's fixed point is 10x slower
    // (0.6231 mm/s) and the friction 10x stiffer (11000 N s/m): RK-Merson
    // needs 1e-4 s to land on it (measured 0.6231198 mm/s at 0.3 s, the
    // fixed point to 7 digits; bound 1e-3); at 2e-4 s it creeps faster,
    // 0.82 mm/s (measured).
    sbtest::Scene scene("incline_stick");
    const double vc = 1e-3 * creep_fraction(std::tan(M_PI / 6), 0.8);
    sbtest::Run run(scene.s, "rk_merson", 1e-4, 0.3, 31, "simbody", {{"transition_velocity", "1e-3"}});
    ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
    const sb_creep c = contact::creep(run, plane_normal(scene.s));
    std::printf("[ measured ] incline_stick vt 1e-3 rk_merson 1e-4: speed %.7g m/s (fixed point %.7g)\n", c.speed, vc);
    EXPECT_NEAR(c.speed / vc, 1.0, 1e-3);
}

TEST(RigidSimbody, ASphereRollsDownTheSlopeAtFiveSevenths)
{
    // rolling_sphere: a = (5/7) g sin 30 = 3.5036 m/s^2. Rolling needs
    // (2/7) tan 30 = 0.165 of mu = 0.5: the Stribeck curve gives it at a
    // slip of 0.407 vt at the contact point, so the ball rolls with a small
    // steady slip. The compliant ball rolls on a radius r' = r - x0/2 (the
    // contact point is mid-overlap, x0 = 3.44e-5 m on the slope), so
    // a = g sin 30 / (1 + (2/5)(r/r')^2): rel. -9.83e-5. Measured -9.82e-5
    // from 0.2 s to 2 s, the same at 1e-3, 5e-4 and 2.5e-4 s (bounds
    // 1e-5 about it). The slip at r below the centre (slip()) is the contact
    // point's less w x0/2: measured 2.9 mm/s at 2 s. max_pos (measured
    // 0.054 m) is the axis tips' at 1 m: the spin's angle off the closed
    // form's, which the slip and r' accumulate; the centre runs 1.6e-3 m
    // ahead at 2 s (measured: the start's gain, as the box's, less what
    // the smaller radius costs).
    sbtest::Scene scene("rolling_sphere");
    const double closed = 5.0 / 7.0 * kG * 0.5;
    EXPECT_NEAR(closed, 3.5036, 5e-5);
    auto run = contact::run(scene.s, "simbody", "rk_merson", 1e-3);
    ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
    const double a = contact::acceleration(*run, 0.2, 2.0);
    const double slip = contact::slip(contact::body(*run, run->r.sample_count - 1), plane_normal(scene.s), 0.1);
    std::printf("[ measured ] rolling_sphere rk_merson 1e-3: a %.7f m/s^2 (rel %.3g), slip %.3g m/s, max_pos %.3g m\n",
                a, a / closed - 1, slip, run->r.max_pos);
    const double x0 = std::pow(kG * std::sqrt(0.75) / (4.0 / 3.0 * std::sqrt(0.1) * 1e8), 2.0 / 3.0);
    const double rr = 0.1 / (0.1 - x0 / 2), compliant = kG * 0.5 / (1 + 0.4 * rr * rr);
    EXPECT_NEAR(x0, 3.44e-5, 0.01e-5);
    EXPECT_NEAR(a / closed - 1, compliant / closed - 1, 1e-5);
    EXPECT_LT(slip, 0.01);  // below vt: rolling
}

TEST(RigidSimbody, ASlidingBallStartsRollingAtTheClosedFormTime)
{
    // sliding_to_rolling: t* = 2 v0/(7 mu g) = 0.29125 s, then 5/7 v0 =
    // 1.4286 m/s. The slip falls at (1 + 1/k) mu g = 6.867 m/s^2 while it is
    // above 3 vt; it passes vt (the tolerance) at t* - vt / 6.867 = 0.28979
    // s. Sampled every 1 ms: measured 0.2900 s (bound: the sample and the
    // Stribeck band, 2 ms); the final speed 1.428446 m/s, rel. -8.8e-5 of
    // 5/7 v0 (bound 2e-4: the ball rolls on r - x0/2, x0 = 3.8e-5 m, which
    // alone gives -1.1e-4, and the slip's last part decays in the band).
    sbtest::Scene scene("sliding_to_rolling");
    const double t_star = 2 * 2.0 / (7 * 0.2 * kG);
    EXPECT_NEAR(t_star, 0.29125, 5e-6);
    auto run = contact::run(scene.s, "simbody", "rk_merson", 1e-3, 1001);
    ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
    const double t = contact::slip_stop_time(*run, plane_normal(scene.s), 0.1, 0.01);
    const double v = contact::length(contact::body(*run, run->r.sample_count - 1).v);
    std::printf("[ measured ] sliding_to_rolling rk_merson 1e-3: slip < vt at %.4f s (t* %.5f), v %.6f (5/7 v0 %.6f), "
                "max_pos %.3g m\n",
                t, t_star, v, 5.0 / 7.0 * 2.0, run->r.max_pos);
    EXPECT_NEAR(t, t_star - 0.01 / (3.5 * 0.2 * kG), 2e-3);
    EXPECT_NEAR(v / (5.0 / 7.0 * 2.0), 1.0, 2e-4);
}

TEST(RigidSimbody, TheCradlesCompliantContactsMoveSeveralBalls)
{
    // newtons_cradle, e = 1 (c = 0: Hertz contacts conserve energy). The
    // binary-collision closed form is 0, 0, 0, 0, 1; Simbody's contacts are
    // simultaneous and compliant (the four touching balls form a Hertz
    // chain, f ~ x^(3/2)), so the pulse disperses: the last ball leaves at
    // 0.989 m/s, the fourth follows at 0.127, the first three recoil
    // (Hinch and Saint-Jean's dispersion of a Hertzian chain). Error-
    // controlled to 1e-8 and reported every 1e-3 s, measured -0.071085,
    // -0.030274, -0.014464, 0.127045, 0.988777 (1e-10 agrees to 1e-7;
    // bounds 1e-5), momentum 1 and energy 0.5 J kept (measured 5.8e-8 below;
    // bound 2e-7). At a fixed 1e-3 s
    // a 3 ms contact gets three steps: the energy falls to 0.4869 J
    // (measured; the last ball 0.974).
    sbtest::Scene scene("newtons_cradle");
    auto run = contact::run(scene.s, "simbody", "rk_merson", 1e-3, -1, {{"accuracy", "1e-8"}});
    ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
    const std::vector<double> v = contact::outgoing_velocities(*run);
    const double expect[5] = {-0.071085, -0.030274, -0.014464, 0.127045, 0.988777};
    double p = 0, e = 0;
    std::printf("[ measured ] newtons_cradle rk_merson accuracy 1e-8:");
    for (size_t i = 0; i < v.size(); ++i) {
        std::printf(" %.6f", v[i]);
        EXPECT_NEAR(v[i], expect[i], 1e-5) << "ball " << i;
        p += v[i];
        e += 0.5 * v[i] * v[i];
    }
    std::printf(" (p %.9f, E %.9f)\n", p, e);
    EXPECT_NEAR(p, 1.0, 1e-7);
    EXPECT_NEAR(e, 0.5, 2e-7);
    auto fixed = contact::run(scene.s, "simbody", "rk_merson", 1e-3);
    ASSERT_EQ(fixed->r.status, SB_RUN_OK) << fixed->r.detail;
    double ef = 0;
    for (double x : contact::outgoing_velocities(*fixed))
        ef += 0.5 * x * x;
    EXPECT_NEAR(ef, 0.4869, 1e-3);
}

TEST(RigidSimbody, RestitutionMapsOnlyItsEnds)
{
    // A 1 kg ball of r = 0.1 m meeting the floor at 1 m/s, no gravity,
    // error-controlled to 1e-6 (a 1 m/s Hertz impact lasts ~3 ms: at a fixed
    // 1e-3 s the e = 0 run's damping, 1.5 c f_H, blows up in its first
    // step). e = 1 is c = 0: it leaves at 0.99998 m/s (measured; bound 1e-4,
    // the integrator's energy error). e = 0 is c = 20 s/m: it leaves at
    // 0.0333 m/s (measured 0.033333; bound 5e-4), Hunt-Crossley's e at 1 m/s.
    struct Expect { double e, out, tol; };
    for (const Expect &x : {Expect{0.0, 0.033333, 5e-4}, Expect{1.0, 1.0, 1e-4}}) {
        char json[512];
        std::snprintf(json, sizeof json, R"({"duration": 0.1, "samples": 101, "gravity": [0, 0, 0],
            "bodies": [{"mass": 1, "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 0.1, 0], "v": [0, -1, 0]}],
            "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}],
            "contact": {"restitution": %g, "friction": 0}})",
                      x.e);
        sbtest::Parsed drop(json);
        ASSERT_EQ(drop.error, "");
        auto run = contact::run(drop.s, "simbody", "rk_merson", 1e-3, -1, {{"accuracy", "1e-6"}});
        ASSERT_EQ(run->r.status, SB_RUN_OK) << run->r.detail;
        const double out = contact::body(*run, run->r.sample_count - 1).v[1];
        std::printf("[ measured ] drop at 1 m/s, e %g: leaves at %.6f m/s\n", x.e, out);
        EXPECT_NEAR(out, x.out, x.tol) << "e " << x.e;
    }
}

TEST(RigidSimbody, TwoDimensionalContactsAreTheThreeDimensionalOnes)
{
    // The 2-D scenes on Planar mobilizers: a disc is Simbody's sphere, a box
    // a brick (z half extent = x's): the same forces in the plane, so the
    // 3-D figures (measured equal to 7 digits: slide a 2.356287, creep
    // 0.0624 m, roll 3.503227, final speed 1.428446, cradle's last ball
    // 0.974 at a fixed step).
    struct Expect { const char *name; double t1, t2, a, tol; };
    const double slide = kG * (0.5 - 0.3 * std::sqrt(0.75)), roll = 5.0 / 7.0 * kG * 0.5;
    for (const Expect &x : {Expect{"incline_slide_2d", 0.2, 1.0, slide, 1e-9},
                            Expect{"rolling_sphere_2d", 0.2, 2.0, roll, 2e-4},
                            Expect{"sliding_to_rolling_2d", 0.5, 1.0, 0.0, 1e-3}}) {
        sbtest::Scene scene(x.name);
        auto run = contact::run(scene.s, "simbody", "rk_merson", 1e-3);
        ASSERT_EQ(run->r.status, SB_RUN_OK) << x.name << ": " << run->r.detail;
        const double a = contact::acceleration(*run, x.t1, x.t2);
        std::printf("[ measured ] %s rk_merson 1e-3: a %.7f m/s^2, max_pos %.3g m\n", x.name, a, run->r.max_pos);
        if (x.a > 0)
            EXPECT_NEAR(a / x.a, 1.0, x.tol) << x.name;
        else
            EXPECT_NEAR(a, 0.0, x.tol) << x.name;  // rolling on flat ground: constant speed
    }
    sbtest::Scene roll2("sliding_to_rolling_2d");
    auto run = contact::run(roll2.s, "simbody", "rk_merson", 1e-3);
    const double v = contact::length(contact::body(*run, run->r.sample_count - 1).v);
    EXPECT_NEAR(v / (5.0 / 7.0 * 2.0), 1.0, 2e-4);
}

TEST(RigidSimbody, RefusesWhatItsCompliantContactCannotExpress)
{
    std::string err;
    // box pairs: Simbody has no brick-brick contact, so no stack
    for (const char *name : {"box_stack", "harmonic_stack_falls_20", "harmonic_stack_stands_20",
                             "harmonic_stack_falls_5", "harmonic_stack_stands_5", "box_stack_2d"}) {
        sbtest::Scene scene(name);
        EXPECT_EQ(create_status(scene.s, "rk_merson", {}, &err), SB_ERR_UNSUPPORTED) << name;
        EXPECT_EQ(err, "method rk_merson cannot express body 0 against the other bodies: a box (Simbody's compliant "
                       "contact has brick-half-space only, no brick-brick or brick-sphere contact)")
            << name;
        auto run = contact::run(scene.s, "simbody", "rk_merson", 1e-3, 2);
        EXPECT_EQ(run->r.status, SB_RUN_SKIPPED) << name;  // the harness skips it with the line
    }
    // a capsule
    sbtest::Parsed capsule(R"({"duration": 1, "bodies": [{"mass": 1,
        "shape": {"type": "capsule", "radius": 0.1, "half_length": 0.2}, "x": [0, 0.3, 0]}],
        "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}]})");
    ASSERT_EQ(capsule.error, "");
    EXPECT_EQ(create_status(capsule.s, "verlet", {}, &err), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(err, "method verlet cannot express body 0: a capsule (Simbody has no capsule contact geometry)");
    // a restitution between the ends
    sbtest::Parsed half(R"({"duration": 1, "bodies": [{"mass": 1,
        "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 0.3, 0]}],
        "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}], "contact": {"restitution": 0.5}})");
    ASSERT_EQ(half.error, "");
    EXPECT_EQ(create_status(half.s, "rk_merson", {}, &err), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(err, "method rk_merson cannot express restitution 0.5: Simbody's Hunt-Crossley restitution depends on "
                   "the impact speed (e ~ 1 - (2/3) c v); only e = 0 (c = 20 s/m) and e = 1 (c = 0) map");
    // particles collide with nothing here: the capabilities they lack
    sbtest::Scene ball("bouncing_ball");
    EXPECT_EQ(create_status(ball.s, "rk_merson", {}, &err), SB_ERR_UNSUPPORTED);
    EXPECT_EQ(err, "engine simbody, method rk_merson cannot express: plane_collider, restitution (for particles; "
                   "rigid bodies collide)");
}
