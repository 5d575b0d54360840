/// Unit quaternions for orientations, (w, x, y, z) order throughout (as ODE,
/// MuJoCo and Simbody store them). A body's q turns body coordinates into
/// world ones: v_world = q v_body q^-1.
#ifndef STEPBENCH_QUATERNION_H
#define STEPBENCH_QUATERNION_H

#ifdef __cplusplus
extern "C" {
#endif

/// out = a b (out may alias neither).
void sb_quat_mul(const double a[4], const double b[4], double out[4]);

/// out = q v q^-1 (rotate v from body to world); out may alias v.
void sb_quat_rotate(const double q[4], const double v[3], double out[3]);

/// out = q^-1 v q (rotate v from world to body); out may alias v.
void sb_quat_rotate_inverse(const double q[4], const double v[3], double out[3]);

/// q scaled to unit length.
void sb_quat_normalize(double q[4]);

/// q <- q exp(h w / 2): the turn of a body-frame angular velocity w held for
/// h seconds, the exact flow of q' = q (0, w) / 2 for constant w (the
/// exponential map; MuJoCo's mju_quatIntegrate). Renormalised.
void sb_quat_integrate_body(double q[4], const double w[3], double h);

/// The angle (rad, in [0, pi]) of the rotation a^-1 b: how far apart two
/// orientations are, whatever the sign of either quaternion.
double sb_quat_angle_between(const double a[4], const double b[4]);

#ifdef __cplusplus
}
#endif
#endif
