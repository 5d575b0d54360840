/// Rigid bodies in the core: a body's state, its invariants, and the
/// lecture's steppers on the rigid-body state.
///
/// The body's inertia is diagonal in its own frame (principal axes; a scene's
/// full tensor is diagonalised at load and the principal frame folded into
/// q), so Euler's equations take their plain form there:
///   I w' = -w x (I w) + tau           (w and tau in the body frame)
///   q'   = q (0, w) / 2               (q: body to world, (w, x, y, z))
///   x'   = v,  m v' = F               (world frame)
#ifndef STEPBENCH_RIGID_BODY_H
#define STEPBENCH_RIGID_BODY_H

#include <stddef.h>

#include "stepbench/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/// The motion of one body. Hot state, stepped in place.
typedef struct sb_rigid_state {
    double x[3];      ///< centre of mass, world frame (m)
    double q[4];      ///< orientation, body to world, (w, x, y, z), unit
    double v[3];      ///< velocity of the centre of mass, world frame (m/s)
    double omega[3];  ///< angular velocity, BODY frame (rad/s), as MuJoCo's free joint
} sb_rigid_state;

/// One rigid body: its constant parameters and its state.
typedef struct sb_rigid_body {
    double mass;        ///< kg, > 0
    double inertia[3];  ///< principal moments about the centre of mass (kg m^2), > 0
    sb_rigid_state state;
} sb_rigid_body;

/// The body a scene's `body` is in a reported `state` (plugin.h's frames:
/// q of the scene's body frame, world omega), in its principal frame:
///   q_principal = q_body f,  omega_principal = q_principal^-1 omega_world q_principal
/// with f = body->inertia_frame. What every invariant of a read-back is
/// computed on.
sb_rigid_body sb_rigid_from_body_state(const sb_body *body, const sb_body_state *state);

/// The scene's body at t = 0 as plugin.h's state (its x, q, v, world omega).
sb_body_state sb_body_start(const sb_body *body);

/// The reverse: a principal-frame body as plugin.h's sb_body_state of the
/// scene's `body`.
sb_body_state sb_rigid_to_body_state(const sb_body *body, const sb_rigid_body *rigid);

/// Rotational kinetic energy, (I1 w1^2 + I2 w2^2 + I3 w3^2) / 2 (J).
double sb_rigid_rotational_energy(const sb_rigid_body *body);

/// Kinetic energy, translational plus rotational (J).
double sb_rigid_kinetic_energy(const sb_rigid_body *body);

/// Angular momentum about the centre of mass in the world frame, q (I w) q^-1
/// (kg m^2/s): constant for a torque-free body.
void sb_rigid_angular_momentum_world(const sb_rigid_body *body, double L[3]);

/// Advances every body by h under a uniform gravity (m/s^2, world frame);
/// the bodies are free (no joints, no contacts): gravity acts at the centre
/// of mass, so no torque.
typedef void (*sb_rigid_step_fn)(sb_rigid_body *bodies, size_t count, const double gravity[3], double h);

typedef struct sb_rigid_stepper_info {
    const char *name;         ///< e.g. "rk4"
    int order;                ///< global order of the rotation (and translation)
    const char *orientation;  ///< how q is advanced, one phrase
    const char *description;  ///< one line: the scheme and what it keeps
    sb_rigid_step_fn step;
} sb_rigid_stepper_info;

size_t sb_rigid_stepper_count(void);
const sb_rigid_stepper_info *sb_rigid_stepper_at(size_t index);
/// NULL when no rigid-body stepper has that name.
const sb_rigid_stepper_info *sb_rigid_stepper_find(const char *name);

#ifdef __cplusplus
}
#endif
#endif
