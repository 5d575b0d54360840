// The planar engines' rigid-body checks (Box2D 2.4, Box2D v3, Chipmunk):
// the large pendulum against its closed form, the chains' energy against
// what their fall releases, orientations up to the sign of q.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "rigid_checks.h"

extern "C" {
#include "stepbench/elliptic.h"
}

namespace sbtest::planar {


// The pendulum's angle from the downward vertical, from its centre of mass
// (the pivot is the origin): x = d (sin theta, -cos theta).
inline double pendulum_angle(const sb_body_state &st)
{
    return std::atan2(st.x[0], -st.x[1]);
}

struct PendulumRun {
    sb_status status = SB_ERR_INTERNAL;
    std::string error;
    double max_theta_error = 0;  // over the first closed-form period, rad
    double period = NAN;         // mean of the full swings seen (s)
    double closed_period = NAN;  // 4 K(k) / w0 (s)
    double max_abs_theta = 0;    // over the run: beyond pi it went over the top
};

// pendulum_large_2d at dt for its 10 s: theta(t) against the closed form
// theta(t) = 2 arcsin(k sn(K - w0 t, k)), k = sin(theta0 / 2), over the first
// period, and the period from the times theta crosses 0 downwards (linear
// interpolation; theta unwrapped, so a turn over the top is seen).
inline PendulumRun run_pendulum(const char *engine_name, const char *method, double dt,
                               std::vector<sb_option> options = {})
{
    PendulumRun r;
    sbtest::Scene scene("pendulum_large_2d");
    const sb_engine &e = sbtest::engine(engine_name);
    char err[512] = "";
    sb_instance *inst = nullptr;
    r.status = e.create(&scene.s, method, options.data(), options.size(), &inst, err, sizeof err);
    if (r.status != SB_OK) {
        r.error = err;
        return r;
    }
    sb_body_state st;
    e.read_bodies(inst, &st);
    const double theta0 = pendulum_angle(st), k = std::sin(theta0 / 2), m = k * k, K = sb_elliptic_k(m);
    const double w0 = std::sqrt(14.715);  // m g d / I_pivot = 1 * 9.81 * 0.5 / (1/3)
    r.closed_period = 4 * K / w0;
    const long steps = std::lround(scene.s.duration / dt);
    double before = theta0;
    std::vector<double> crossings;  // theta going from > 0 to <= 0
    for (long i = 1; i <= steps; ++i) {
        r.status = e.step(inst, dt, err, sizeof err);
        if (r.status != SB_OK) {
            r.error = err;
            break;
        }
        e.read_bodies(inst, &st);
        const double t = dt * double(i);
        double theta = pendulum_angle(st);
        theta += 2 * M_PI * std::round((before - theta) / (2 * M_PI));  // unwrapped
        r.max_abs_theta = std::fmax(r.max_abs_theta, std::fabs(theta));
        if (t <= r.closed_period) {
            double sn, cn, dn;
            sb_jacobi(K - w0 * t, m, &sn, &cn, &dn);
            r.max_theta_error = std::fmax(r.max_theta_error, std::fabs(theta - 2 * std::asin(k * sn)));
        }
        if (before > 0 && theta <= 0)
            crossings.push_back(t - dt * theta / (theta - before));
        before = theta;
    }
    e.destroy(inst);
    if (crossings.size() >= 2)
        r.period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
    return r;
}

// The largest |E(t) - E(0)| over a run of `scene` at dt (J), gravity's
// potential in: the chains start at rest on y = 0, so E(0) = 0 and a ratio
// E/E0 has no meaning; the drift is given against the potential energy the
// chain releases hanging straight down instead.
inline double max_energy_change(const char *engine_name, const char *method, const sb_scene &scene, double dt)
{
    const sb_engine &e = sbtest::engine(engine_name);
    char err[512] = "";
    sb_instance *inst = nullptr;
    if (e.create(&scene, method, nullptr, 0, &inst, err, sizeof err) != SB_OK)
        return NAN;
    std::vector<sb_body_state> now(scene.body_count);
    e.read_bodies(inst, now.data());
    const double e0 = sb_bodies_energy(&scene, now.data());
    double worst = 0;
    for (long i = 0, steps = std::lround(scene.duration / dt); i < steps; ++i) {
        if (e.step(inst, dt, err, sizeof err) != SB_OK) {
            worst = NAN;
            break;
        }
        e.read_bodies(inst, now.data());
        worst = std::fmax(worst, std::fabs(sb_bodies_energy(&scene, now.data()) - e0));
    }
    e.destroy(inst);
    return worst;
}

// What the chain's bodies release falling from y = 0 to hanging straight
// down from the world anchor at the origin, sum m_i g |x_i| (J).
inline double hanging_energy(const sb_scene &scene)
{
    double sum = 0;
    for (size_t i = 0; i < scene.body_count; ++i)
        sum += scene.bodies[i].mass * 9.81 * std::hypot(scene.bodies[i].x[0], scene.bodies[i].x[1]);
    return sum;
}

inline double quaternion_gap(const double a[4], const double b[4])  // up to the sign of q
{
    double plus = 0, minus = 0;
    for (int d = 0; d < 4; ++d) {
        plus = std::fmax(plus, std::fabs(a[d] - b[d]));
        minus = std::fmax(minus, std::fabs(a[d] + b[d]));
    }
    return std::fmin(plus, minus);
}

}  // namespace sbtest::planar
