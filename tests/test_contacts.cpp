// Collision response in the core: back-up and projection against the
// closed-form bouncing ball, tunnelling through a thin wall, and
// sphere-sphere impulses against the elastic-collision formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support.h"

extern "C" {
#include "stepbench/colliders.h"
}

namespace {

std::vector<double> apexes(const sb_run_result &r, double radius)
{
    std::vector<double> out;
    for (size_t k = 1; k + 1 < r.sample_count; ++k) {
        const double y0 = r.x[(k - 1) * r.dof + 1], y = r.x[k * r.dof + 1], y1 = r.x[(k + 1) * r.dof + 1];
        if (y >= y0 && y > y1)
            out.push_back(y - radius);
    }
    return out;
}

// The scene with contact.mode set.
std::string with_mode(const std::string &scene_file, const char *mode)
{
    std::FILE *f = std::fopen(scene_file.c_str(), "rb");
    std::string text;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0)
        text.append(buf, n);
    std::fclose(f);
    const std::string key = "\"friction\": 0.0";
    text.replace(text.find(key), key.size(), key + ", \"mode\": \"" + mode + "\"");
    return text;
}

}  // namespace

TEST(Contacts, BouncingBallWithBackupMatchesTheClosedForm)
{
    sbtest::Parsed p(with_mode(sbtest::scene_path("bouncing_ball"), "backup"));
    ASSERT_EQ(p.error, "");
    sbtest::Run run(p.s, "rk4", 1e-3);
    ASSERT_EQ(run.r.status, SB_RUN_OK) << run.r.detail;
    const std::vector<double> apex = apexes(run.r, 0.1);
    ASSERT_GE(apex.size(), 5u);
    for (int n = 1; n <= 5; ++n) {
        const double expected = std::pow(0.8, 2 * n) * 1.0;
        // 1e-3 relative (the issue's bound). RK4 is exact for the parabolas;
        // what remains is the contact time taken on the step's chord rather
        // than its parabola (g h^2 / 8 = 1.2e-6 m) and the apex falling
        // between samples: measured at most 1.4e-6.
        EXPECT_NEAR(apex[(size_t)n - 1], expected, 1e-3 * expected) << "apex " << n;
    }
    // The whole trajectory against the closed form (bounce times included):
    // 1e-8 m (measured 1.2e-10).
    ASSERT_TRUE(run.r.has_reference);
    EXPECT_LT(run.r.max_pos, 1e-8);
}

TEST(Contacts, ProjectionBouncesFromTheWrongPlace)
{
    sbtest::Parsed p(with_mode(sbtest::scene_path("bouncing_ball"), "project"));
    ASSERT_EQ(p.error, "");
    sbtest::Run run(p.s, "rk4", 1e-3);
    ASSERT_EQ(run.r.status, SB_RUN_OK);
    const std::vector<double> apex = apexes(run.r, 0.1);
    ASSERT_GE(apex.size(), 5u);
    for (int n = 1; n <= 5; ++n) {
        const double expected = std::pow(0.8, 2 * n);
        const double rel = std::fabs(apex[(size_t)n - 1] - expected) / expected;
        // The ball is pushed out from up to |v| h below the surface and
        // bounces from there: relative errors of order |v| h / h_n, here
        // 2e-3 .. 2e-2 (measured); bound 5e-2, and clearly above back-up's.
        EXPECT_LT(rel, 5e-2) << "apex " << n;
        EXPECT_GT(rel, 1e-3) << "apex " << n;
    }
}

TEST(Contacts, BackupNeverTunnelsProjectionDoesAtLargeSteps)
{
    // 1000 m/s at a 1 cm wall: 1 m per step at dt = 1e-3.
    sbtest::Scene scene("tunnelling");
    const sb_collider &wall = scene.s.colliders[0];
    for (double dt : {1e-3, 1e-4, 1e-5}) {
        sbtest::Run backup(scene.s, "rk4", dt);
        ASSERT_EQ(backup.r.status, SB_RUN_OK);
        for (size_t k = 0; k < backup.r.sample_count; ++k)
            EXPECT_LT(backup.r.x[k * backup.r.dof], wall.min[0]) << "backup passed the wall at dt " << dt;
        EXPECT_NEAR(backup.r.v[(backup.r.sample_count - 1) * backup.r.dof], -1000.0, 1e-9);  // e = 1
    }
    // From x = -1.3 the steps of 1 m land at -0.3 and 0.7: on either side.
    sbtest::Parsed projected(R"({"duration": 0.004, "gravity": [0, 0, 0],
        "particles": [{"x": [-1.3, 0, 0], "v": [1000, 0, 0], "radius": 0.001}],
        "colliders": [{"type": "box", "min": [0, -1, -1], "max": [0.01, 1, 1]}],
        "contact": {"restitution": 1.0, "mode": "project"}})");
    ASSERT_EQ(projected.error, "");
    sbtest::Run large(projected.s, "rk4", 1e-3);
    const double end = large.r.x[(large.r.sample_count - 1) * large.r.dof];
    EXPECT_GT(end, wall.max[0]) << "projection stepped over the wall at dt 1e-3";
    // At 1e-6 a step is 1 mm, less than the wall: projection catches it.
    sbtest::Run small(projected.s, "rk4", 1e-6, 0.004, 5);
    EXPECT_LT(small.r.x[(small.r.sample_count - 1) * small.r.dof], wall.min[0]);
}

TEST(Contacts, ElasticPairsExchangeVelocitiesAndConserveMomentum)
{
    sbtest::Scene equal("elastic_pair");
    sbtest::Run run(equal.s, "rk4", 1e-3);
    ASSERT_EQ(run.r.status, SB_RUN_OK);
    const double *v = run.r.v + (run.r.sample_count - 1) * run.r.dof;
    EXPECT_NEAR(v[0], -1.0, 1e-12);  // exchanged
    EXPECT_NEAR(v[3], 1.0, 1e-12);

    sbtest::Scene ratio("elastic_pair_mass_ratio");
    sbtest::Run heavy(ratio.s, "rk4", 1e-3);
    ASSERT_EQ(heavy.r.status, SB_RUN_OK);
    const double m1 = 1.0, m2 = 1000.0, u1 = 1.0, u2 = -0.25;
    const double *w = heavy.r.v + (heavy.r.sample_count - 1) * heavy.r.dof;
    const double p0 = m1 * u1 + m2 * u2, p1 = m1 * w[0] + m2 * w[3];
    EXPECT_NEAR(p1, p0, 1e-12 * std::fabs(p0));  // momentum, 1e-12 relative
    // and the elastic-collision formulas
    EXPECT_NEAR(w[0], ((m1 - m2) * u1 + 2 * m2 * u2) / (m1 + m2), 1e-12);
    EXPECT_NEAR(w[3], ((m2 - m1) * u2 + 2 * m1 * u1) / (m1 + m2), 1e-12);
}

TEST(Contacts, NothingEndsInsideAColliderInTheManyContactScenes)
{
    for (const char *name : {"cloth_on_sphere", "sphere_rain"}) {
        sbtest::Scene scene(name);
        for (const char *method : {"symplectic_euler", "implicit_euler_1step"}) {
            sbtest::Run run(scene.s, method, 1e-3);
            ASSERT_EQ(run.r.status, SB_RUN_OK) << name << " " << method << ": " << run.r.detail;
            for (size_t k = 0; k < run.r.sample_count; ++k) {
                for (size_t i = 0; i < scene.s.particle_count; ++i) {
                    if (scene.s.particles[i].fixed)
                        continue;
                    const double *x = run.r.x + k * run.r.dof + 3 * i;
                    for (size_t c = 0; c < scene.s.collider_count; ++c)
                        // projection leaves every particle on or outside the
                        // surface at the end of each step; 1e-9 m of round-off
                        EXPECT_GE(sb_collider_distance(&scene.s.colliders[c], x), scene.s.particles[i].radius - 1e-9)
                            << name << " " << method << " particle " << i;
                }
            }
        }
    }
}

TEST(Contacts, ColliderGeometry)
{
    sb_collider box{};
    box.type = SB_COLLIDER_BOX;
    for (int k = 0; k < 3; ++k) {
        box.min[k] = -1.0;
        box.max[k] = 1.0;
    }
    const double outside[3] = {3.0, 3.0, 0.0}, inside[3] = {0.5, 0.0, 0.0};
    EXPECT_DOUBLE_EQ(sb_collider_distance(&box, outside), std::sqrt(8.0));  // to the edge (1, 1)
    EXPECT_DOUBLE_EQ(sb_collider_distance(&box, inside), -0.5);             // to the face x = 1
    double n[3];
    sb_collider_normal(&box, inside, n);
    EXPECT_EQ(n[0], 1.0);
    sb_collider sphere{};
    sphere.type = SB_COLLIDER_SPHERE;
    sphere.radius = 1.0;
    const double a[3] = {-3, 0, 0}, b[3] = {3, 0, 0};
    // the segment meets the sphere grown by 0.5 at x = -1.5: f = 1.5 / 6
    EXPECT_DOUBLE_EQ(sb_collider_first_touch(&sphere, a, b, 0.5), 0.25);
    sphere.inside = 1;
    const double c[3] = {0, 0, 0}, d[3] = {2, 0, 0};
    // from the centre outwards, inside: reaches H = 0.5 at x = 0.5
    EXPECT_DOUBLE_EQ(sb_collider_first_touch(&sphere, c, d, 0.5), 0.25);
}
