/* The C interface of adapters/jolt's C++ shim: the Jolt calls JoltC 0.3.1
 * does not expose (a body's mass, gravity, physics settings, constraints),
 * made against Jolt's own headers with exactly Jolt's compile definitions
 * (shim/CMakeLists.txt copies them from the Jolt target). The Rust side
 * (src/lib.rs) declares the same functions. */
#ifndef SB_JOLT_WORLD_H
#define SB_JOLT_WORLD_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sbj_world sbj_world;

/* What a world is made of: its gravity, the scene's surface, whether
 * particles touch each other. */
typedef struct sbj_world_settings {
    double gravity[3];
    float restitution, friction;
    int particle_pairs;      /* particles collide with each other */
    int dim;                 /* 2: bodies move in x-y only */
    unsigned max_bodies;
    unsigned collision_steps; /* Update(h, collision_steps) */
} sbj_world_settings;

/* 0 when this shim and the Jolt library it links agree on Jolt's version
 * and feature flags (VerifyJoltVersionID), else -1. */
int sbj_verify_build(void);

sbj_world *sbj_world_new(const sbj_world_settings *settings);
void sbj_world_free(sbj_world *w);

/* A particle at x with velocity v: a dynamic body of mass m (its shape a
 * sphere of `radius`, touching only with `collides`), or a static one when
 * `fixed`. Returns its index, or -1. */
int sbj_add_particle(sbj_world *w, const double x[3], const double v[3], double mass, double radius, int collides,
                     int fixed);
/* Static colliders: a plane n.x = offset, a sphere, an axis-aligned box. */
int sbj_add_plane(sbj_world *w, const double normal[3], double offset);
int sbj_add_sphere(sbj_world *w, const double center[3], double radius);
int sbj_add_box(sbj_world *w, const double min[3], const double max[3]);
/* A DistanceConstraint between particles a and b: min = max = rest, its
 * limits' spring in stiffness-and-damping mode (k N/m, c N s/m). */
int sbj_add_spring(sbj_world *w, int a, int b, double rest, double k, double c);

void sbj_add_force(sbj_world *w, int particle, const double f[3]);
/* One PhysicsSystem::Update(h); 0, or -1 with Jolt's error code written. */
int sbj_step(sbj_world *w, double h, int *error);
void sbj_read(const sbj_world *w, int particle, double x[3], double v[3]);

/* Pair queries (jolt_pairs.cpp): every candidate (i, j), i < j, Jolt's
 * broad phase finds for n spheres is passed to `visit`, which returns 0 to
 * stop. With `optimize`, OptimizeBroadPhase() runs before the queries. */
typedef int (*sbj_pair_visit)(void *context, uint32_t i, uint32_t j);
int sbj_pairs(const double *centers, const double *radii, size_t n, int dim, int optimize, sbj_pair_visit visit,
              void *context, uint64_t *build_ns, uint64_t *query_ns);

#ifdef __cplusplus
}
#endif

#endif
