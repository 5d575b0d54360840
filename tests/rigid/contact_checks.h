// Every engine's contact checks read the same figures off a run: the slide
// or roll acceleration down a slope, the creep of a box friction holds, the
// time a sliding ball stops slipping, the cradle's outgoing velocities and
// the harness's stands / falls judgement (contact_measures.h). Each
// engine's test asserts them against the closed forms with the tolerance it
// measured.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "support.h"

extern "C" {
#include "contact_measures.h"
}

namespace sbtest::contact {

inline double length(const double a[3])
{
    return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

// Body i's state at sample k.
inline const sb_body_state &body(const Run &run, size_t k, size_t i = 0)
{
    return run.r.bodies[k * run.r.body_count + i];
}

// The sample nearest time t.
inline size_t sample_at(const Run &run, double t)
{
    size_t best = 0;
    for (size_t k = 0; k < run.r.sample_count; ++k)
        if (std::fabs(run.r.t[k] - t) < std::fabs(run.r.t[best] - t))
            best = k;
    return best;
}

// One engine's run of a scene at dt (samples: the scene's own unless given).
inline std::unique_ptr<Run> run(const sb_scene &scene, const char *engine, const char *method, double dt,
                                long long samples = -1, const std::vector<sb_option> &options = {})
{
    return std::make_unique<Run>(scene, method, dt, 0.0, samples, engine, options);
}

// The acceleration of body 0 from its speed at t1 and t2: a slide or a roll
// from rest has constant acceleration, so any two samples give it.
inline double acceleration(const Run &run, double t1, double t2)
{
    const size_t a = sample_at(run, t1), b = sample_at(run, t2);
    return (length(body(run, b).v) - length(body(run, a).v)) / (run.r.t[b] - run.r.t[a]);
}

// The angle (rad) between body 0's path from the start to sample k and
// the direction gravity pulls along the plane of normal n.
inline double path_angle_from_fall_line(const Run &run, const sb_scene &s, const double n[3], size_t k)
{
    double d[3], down[3];
    const double gn = s.gravity[0] * n[0] + s.gravity[1] * n[1] + s.gravity[2] * n[2];
    for (int c = 0; c < 3; ++c) {
        d[c] = body(run, k).x[c] - body(run, 0).x[c];
        down[c] = s.gravity[c] - gn * n[c];
    }
    const double cosine = (d[0] * down[0] + d[1] * down[1] + d[2] * down[2]) / (length(d) * length(down));
    return std::acos(std::fmin(1.0, cosine));
}

// How far body 0 has crept along the plane of normal n by the last sample,
// and its speed there.
inline sb_creep creep(const Run &run, const double n[3])
{
    return sb_body_creep(n, &body(run, 0), &body(run, run.r.sample_count - 1));
}

// The slip v + w x (-r n) of a sphere of radius r on a plane of normal n.
inline double slip(const sb_body_state &b, const double n[3], double r)
{
    const double arm[3] = {-r * n[0], -r * n[1], -r * n[2]};
    const double u[3] = {b.v[0] + b.omega[1] * arm[2] - b.omega[2] * arm[1],
                         b.v[1] + b.omega[2] * arm[0] - b.omega[0] * arm[2],
                         b.v[2] + b.omega[0] * arm[1] - b.omega[1] * arm[0]};
    return length(u);
}

// The first sample time at which body 0's slip is below `tolerance` (m/s),
// or NAN when it never is.
inline double slip_stop_time(const Run &run, const double n[3], double r, double tolerance)
{
    for (size_t k = 0; k < run.r.sample_count; ++k)
        if (slip(body(run, k), n, r) < tolerance)
            return run.r.t[k];
    return NAN;
}

// Each ball's velocity along the row (x) at the last sample.
inline std::vector<double> outgoing_velocities(const Run &run)
{
    std::vector<double> v;
    for (size_t i = 0; i < run.r.body_count; ++i)
        v.push_back(body(run, run.r.sample_count - 1, i).v[0]);
    return v;
}

// The harness's judgement of the last sample against the first.
inline sb_stand_judgement stand(const Run &run, const sb_scene &s)
{
    return sb_bodies_stand(&s, &body(run, 0, 0), &body(run, run.r.sample_count - 1, 0));
}

}  // namespace sbtest::contact
