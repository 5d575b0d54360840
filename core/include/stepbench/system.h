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

struct sb_block_matrix;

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

/* ---- what the implicit steppers need ---------------------------------- */

/// Mass of each coordinate's particle (dof-long), kg.
const double *sb_system_mass_per_dof(const sb_system *system);
/// Pinned flag per particle.
const unsigned char *sb_system_fixed(const sb_system *system);
/// Off-diagonal blocks sb_system_assemble() writes (one per active spring).
size_t sb_system_matrix_blocks(const sb_system *system);

/// Clamp the transverse stiffness of compressed springs in the implicit
/// matrix (default on; see sb_spring_implicit_blocks).
void sb_system_set_clamp_compressed(sb_system *system, int on);

/// A = M - ck dF/dx - cd dF/dv at (x, v), pinned rows and columns those of
/// the identity. A must have been initialised with sb_system_particle_count
/// blocks and sb_system_matrix_blocks off-diagonal blocks. Returns the
/// number of springs whose transverse stiffness was clamped.
size_t sb_system_assemble(const sb_system *system, const double *x, const double *v, double ck,
                          double cd, struct sb_block_matrix *A);

/// out = (dF/dx) in at x, with the same stiffness blocks as the matrix.
void sb_system_stiffness_times(const sb_system *system, const double *x, const double *in,
                               double *out);

/// The size of the force's terms: sqrt(sum over particles of
/// (m |g| + c |v| + sum of its springs' k max(l, rest) + damping |w|)^2), N.
double sb_system_force_magnitude(const sb_system *system, const double *x, const double *v);

/// Force-evaluation count since creation (one per sb_system_accel call).
unsigned long long sb_system_force_evals(const sb_system *system);

#ifdef __cplusplus
}
#endif

#endif
