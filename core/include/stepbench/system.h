/* stepbench — the particle system, as the lecture abstracts it.
 *
 * A particle system holds N particles in 2 or 3 dimensions and exposes its
 * phase-space state X = (x, v), dof = N * dim position coordinates and as
 * many velocities, and the derivative f(X, t) = (v, F(x, v, t) / m).
 * Because the first half of f is the state's own v, the system only has to
 * evaluate the second half: sb_system_accel().
 *
 * Pinned particles have zero acceleration and zero velocity, so any stepper
 * leaves them exactly where they are.
 */
#ifndef STEPBENCH_SYSTEM_H
#define STEPBENCH_SYSTEM_H

#include <stddef.h>

#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_system sb_system;

/// Builds a system from a validated scene; NULL with a message in err on failure.
sb_system *sb_system_create(const sb_scene *scene, char *err, size_t err_size);
void sb_system_destroy(sb_system *system);

int sb_system_dim(const sb_system *system);
size_t sb_system_particle_count(const sb_system *system);
/// Number of position coordinates, N * dim (and of velocity coordinates).
size_t sb_system_dof(const sb_system *system);

/// The state X, read and written in place: dof positions, dof velocities,
/// dim numbers per particle in scene order.
double *sb_system_positions(sb_system *system);
double *sb_system_velocities(sb_system *system);
double sb_system_time(const sb_system *system);
void sb_system_set_time(sb_system *system, double t);

/// a = F(x, v, t) / m for every coordinate (0 for pinned particles).
/// x, v and a are dof-long; a may not alias x or v.
void sb_system_accel(const sb_system *system, const double *x, const double *v,
                     double t, double *a);

/// Force-evaluation count since creation (one per sb_system_accel call).
unsigned long long sb_system_force_evals(const sb_system *system);

#ifdef __cplusplus
}
#endif

#endif
