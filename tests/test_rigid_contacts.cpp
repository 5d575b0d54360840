// Rigid spheres in contact in the core (sequential_impulses,
// sphere_contacts.c) against the closed forms of contact_reference.c:
// rolling down a slope, sliding to rolling, Newton's cradle; what the
// method refuses; and the harness's stands / falls and creep measures.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support.h"

extern "C" {
#include "contact_measures.h"
#include "stepbench/rigid_body.h"
}

namespace {

const char *const SI = "sequential_impulses";

double norm(const double a[3])
{
    return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

// The body's state at sample k.
const sb_body_state &body(const sbtest::Run &run, size_t k, size_t i = 0)
{
    return run.r.bodies[k * run.r.body_count + i];
}

// The slip of a sphere of radius r on a plane of normal n: v + w x (-r n).
double slip(const sb_body_state &b, const double n[3], double r)
{
    const double arm[3] = {-r * n[0], -r * n[1], -r * n[2]};
    const double u[3] = {b.v[0] + b.omega[1] * arm[2] - b.omega[2] * arm[1],
                         b.v[1] + b.omega[2] * arm[0] - b.omega[0] * arm[2],
                         b.v[2] + b.omega[0] * arm[1] - b.omega[1] * arm[0]};
    return norm(u);
}

// log2 of the error's ratio between dt and dt/2: the measured order.
double order(const sb_scene &s, double dt)
{
    sbtest::Run coarse(s, SI, dt), fine(s, SI, dt / 2);
    return std::log2(coarse.r.max_pos / fine.r.max_pos);
}

TEST(RigidContacts, ASphereRollsDownTheSlopeAtFiveSeventhsOfGSinTheta)
{
    sbtest::Scene s("rolling_sphere");
    sbtest::Run run(s.s, SI, 1e-3, 0, 2001);
    ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
    ASSERT_TRUE(run.r.has_reference);
    EXPECT_STREQ(run.r.reference, "closed form: sphere rolling without slipping (a = g_t / (1 + k), k = I/(m r^2))");
    const double a = 5.0 / 7.0 * 9.81 * std::sin(M_PI / 6), *n = s.s.colliders[0].normal;
    // the acceleration from the speed between 1 s and 2 s: measured
    // 3.503571428571274, (5/7) g sin(theta) to 4.4e-14 relative (every step's friction impulse is
    // the exact rolling one, t.K t = (7/2)/m)
    const double measured = norm(body(run, 2000).v) - norm(body(run, 1000).v);
    EXPECT_NEAR(measured, a, 1e-12 * a);
    // no slip at any sample: measured 9.9e-16 m/s at most
    for (size_t k = 0; k < run.r.sample_count; ++k)
        ASSERT_LT(slip(body(run, k), n, 0.1), 1e-13) << k;
    // the error against the closed form: semi-implicit Euler's a h t / 2 on the
    // centre (3.5e-3 m at 2 s), and the turn x / r off by as much over r, so
    // an axis tip at 1 m is off by up to a h t / 2 (1 + 1/r) = 3.854e-2 m
    // (measured 3.84e-2)
    EXPECT_NEAR(run.r.max_pos, a * 1e-3 * 2.0 / 2 * (1 + 1 / 0.1), 0.02 * 3.854e-2);
    // order 1: measured 1.0003 from 2e-3 to 1e-3 (0.999 by the convergence
    // command over 15 halvings)
    EXPECT_NEAR(order(s.s, 2e-3), 1.0, 0.02);
}

TEST(RigidContacts, ASlidingSphereStopsSlippingAtTStarAndRollsAtFiveSeventhsV0)
{
    sbtest::Scene s("sliding_to_rolling");
    const double dt = 1e-3, v0 = 2.0, mu = 0.2, g = 9.81, tstar = 2 * v0 / (7 * mu * g);
    sbtest::Run run(s.s, SI, dt, 0, 1001);
    ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
    EXPECT_STREQ(run.r.reference,
                 "closed form: sphere sliding to rolling (slip stops at t* = |u0| / ((1 + 1/k) mu g))");
    const double *n = s.s.colliders[0].normal;
    size_t k = 0;
    while (k < run.r.sample_count && slip(body(run, k), n, 0.1) > 1e-12)
        ++k;
    ASSERT_LT(k, run.r.sample_count);
    // the first sample without slip: 0.292 s against t* = 0.29124 s, the
    // step the slip ends in (measured 0.752 of a step after t*)
    EXPECT_GE(run.r.t[k], tstar);
    EXPECT_LT(run.r.t[k] - tstar, dt);
    // then rolling at 5/7 v0 = 1.4285714 m/s: measured to 6e-15
    EXPECT_NEAR(norm(body(run, 1000).v), 5.0 / 7.0 * v0, 1e-13);
    EXPECT_NEAR(norm(body(run, 1000).omega), 5.0 / 7.0 * v0 / 0.1, 1e-12);
    // the error against the closed form at dt 1e-3: measured 7.4e-3 m (the
    // axis tips), order 1 (measured 0.9986 from 2e-3 to 1e-3)
    EXPECT_LT(run.r.max_pos, 8e-3);
    EXPECT_NEAR(order(s.s, 2e-3), 1.0, 0.05);
}

TEST(RigidContacts, FrictionIsAConeTheSlideAt45DegreesToTheAxesIsTheSame)
{
    // a pyramid (x and z clamped apart) would bend the path and stop the
    // slip at other times along the axes; the cone keeps the direction of
    // travel and the error of the axis-aligned slide (measured 7.4237992e-3 m
    // both ways, 1.2e-14 m apart)
    const double c = std::sqrt(2.0);
    const std::string diagonal = R"({"name": "sliding_diagonal", "dim": 3, "gravity": [0, -9.81, 0], "duration": 1,
        "samples": 201, "bodies": [{"mass": 1, "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 0.1, 0],
        "v": [1.4142135623730951, 0, 1.4142135623730951]}],
        "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}],
        "contact": {"restitution": 0, "friction": 0.2}})";
    sbtest::Parsed d(diagonal);
    ASSERT_EQ(d.error, "");
    sbtest::Scene axis("sliding_to_rolling");
    sbtest::Run along(axis.s, SI, 1e-3), across(d.s, SI, 1e-3);
    ASSERT_EQ(across.r.status, SB_RUN_OK) << across.r.detail;
    ASSERT_TRUE(across.r.has_reference);
    EXPECT_NEAR(across.r.max_pos, along.r.max_pos, 1e-12);
    const sb_body_state &end = body(across, across.r.sample_count - 1);
    EXPECT_NEAR(end.v[0], 5.0 / 7.0 * c, 1e-13);
    EXPECT_NEAR(end.v[2], 5.0 / 7.0 * c, 1e-13);
}

TEST(RigidContacts, NewtonsCradleSendsTheLastBallOffAlone)
{
    sbtest::Scene s("newtons_cradle");
    EXPECT_EQ(s.s.contact.restitution, 1.0);
    // dt 1e-3 puts the contact on a step (0.01 s = 10 steps), dt 3.0e-4 between two (33.3 steps)
    for (double dt : {1e-3, 0.5 / 1666}) {
        sbtest::Run run(s.s, SI, dt, 0, 51);
        ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
        EXPECT_STREQ(run.r.reference,
                     "closed form: Newton's cradle by binary collisions (the striker stops, the last ball leaves)");
        const size_t last = run.r.sample_count - 1;
        // the outgoing velocities (0, 0, 0, 0, 1): measured exactly (each pair swaps)
        for (size_t i = 0; i < 5; ++i) {
            EXPECT_NEAR(body(run, last, i).v[0], i == 4 ? 1.0 : 0.0, 1e-15) << dt << " ball " << i;
            EXPECT_EQ(norm(body(run, last, i).omega), 0.0);
        }
        // e = 1 keeps the energy: measured 0.5 J before and after, to round-off
        double e0 = 0, e1 = 0;
        for (size_t i = 0; i < 5; ++i) {
            e0 += 0.5 * std::pow(norm(body(run, 0, i).v), 2);
            e1 += 0.5 * std::pow(norm(body(run, last, i).v), 2);
        }
        EXPECT_NEAR(e1, e0, 1e-15);
        // positions: the overshoot into the row projected out leaves the error
        // within v dt (measured 4.4e-16 m at 1e-3 and 1.63e-4 m at 3.0e-4)
        EXPECT_LT(run.r.max_pos, 1.0 * dt);
    }
}

TEST(RigidContacts, TheCradleErrorShrinksWithDt)
{
    // the error is the striker's overshoot into the row in the step of the
    // contact, d = (ceil(s) - s) v dt with s = 0.01 s / dt steps, projected
    // out by inverse-mass shares: the striker goes back 4/5 of d, the row on
    // by d/5, so the error is 0.8 d (measured 0.8 to 3e-9). At dt halved
    // from an arbitrary one d's fraction of a step doubles too: at
    // dt = 0.5 s / n, n = 1040, 2080, 4160 the error stays 7.69e-5 m, within
    // v dt but not halving. With the contact half a step off (s = m + 1/2)
    // the error is 0.4 v dt at every dt: order 1, measured 1.000000.
    sbtest::Scene s("newtons_cradle");
    double previous_dt = 0, previous_error = 0;
    for (int m : {10, 20, 40, 80}) {
        const double dt = 0.01 / (m + 0.5);
        sbtest::Run run(s.s, SI, dt);
        ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
        EXPECT_NEAR(run.r.max_pos, 0.4 * dt, 1e-12) << m;  // the stepping's round-off: 1.3e-13 m at m = 80
        if (previous_dt > 0) {
            EXPECT_NEAR(std::log(previous_error / run.r.max_pos) / std::log(previous_dt / dt), 1.0, 1e-6) << m;
        }
        previous_dt = dt;
        previous_error = run.r.max_pos;
    }
}

TEST(RigidContacts, WhatTheMethodCannotExpressIsRefusedWithItsReason)
{
    const std::string box = R"({"name": "box_on_plane", "dim": 3, "duration": 1,
        "bodies": [{"mass": 1, "shape": {"type": "box", "half_extents": [0.1, 0.1, 0.1]}, "x": [0, 0.1, 0]}],
        "colliders": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}]})";
    sbtest::Parsed b(box);
    ASSERT_EQ(b.error, "");
    sbtest::Run rb(b.s, SI, 1e-3);
    EXPECT_EQ(rb.r.status, SB_RUN_SKIPPED);
    EXPECT_STREQ(rb.r.detail, "method sequential_impulses cannot express body 0: a box (only spheres collide)");

    const std::string bowl = R"({"name": "ball_in_bowl", "dim": 3, "duration": 1,
        "bodies": [{"mass": 1, "shape": {"type": "sphere", "radius": 0.1}, "x": [0, 0, 0]}],
        "colliders": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "inside": true}]})";
    sbtest::Parsed c(bowl);
    ASSERT_EQ(c.error, "");
    sbtest::Run rc(c.s, SI, 1e-3);
    EXPECT_EQ(rc.r.status, SB_RUN_SKIPPED);
    // the host refuses it by the method's capabilities before create
    EXPECT_STREQ(rc.r.detail, "engine core, method sequential_impulses cannot express: sphere_collider");

    // the other rigid methods keep refusing contacts
    sbtest::Scene rolling("rolling_sphere"), cradle("newtons_cradle");
    sbtest::Run r1(rolling.s, "symplectic_euler", 1e-3), r2(cradle.s, "rk4", 1e-3);
    EXPECT_EQ(r1.r.status, SB_RUN_SKIPPED);
    EXPECT_STREQ(r1.r.detail, "the core's rigid bodies are free bodies under gravity: no colliders beside them yet");
    EXPECT_STREQ(r2.r.detail,
                 "the core's rigid bodies are free bodies under gravity: no sphere contacts beside them yet");
}

}  // namespace

TEST(ContactMeasures, AStackStandsWhileEveryBoxIsWithinItsSmallestHalfSideOfItsStart)
{
    sbtest::Scene s("box_stack");
    std::vector<sb_body_state> start(s.s.body_count), now;
    for (size_t i = 0; i < s.s.body_count; ++i)
        start[i] = sb_body_start(&s.s.bodies[i]);
    now = start;
    // settled by 5 mm a contact (Box2D's slop), ten deep: it stands
    for (size_t i = 0; i < now.size(); ++i)
        now[i].x[1] -= 0.005 * double(i + 1);
    sb_stand_judgement j = sb_bodies_stand(&s.s, start.data(), now.data());
    EXPECT_EQ(j.stands, 1);
    EXPECT_NEAR(j.drift, 0.05, 1e-15);
    EXPECT_EQ(j.which, 9u);
    // the top box off by its half side (0.1 m): it fell
    now = start;
    now[9].x[0] += 0.1;
    j = sb_bodies_stand(&s.s, start.data(), now.data());
    EXPECT_EQ(j.stands, 0);
    EXPECT_EQ(j.which, 9u);
    now[9].x[0] = NAN;
    EXPECT_EQ(sb_bodies_stand(&s.s, start.data(), now.data()).stands, 0);
    // creep: the part along the plane only
    const double n[3] = {0, 1, 0};
    sb_body_state moved = start[0];
    moved.x[0] += 3e-3, moved.x[1] += 4e-3, moved.v[2] = 2e-4;
    const sb_creep c = sb_body_creep(n, &start[0], &moved);
    EXPECT_NEAR(c.distance, 3e-3, 1e-15);
    EXPECT_EQ(c.speed, 2e-4);
}
