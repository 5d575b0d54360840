/// Closed-form references of rigid-body scenes, recognised from the
/// scene's content as the particle references are (reference.h):
///   - torque-free: free bodies (no joints) under uniform gravity at most.
///     The centre of mass is ballistic; the body-frame angular velocity is
///     Euler's equations solved: Jacobi elliptic functions for three
///     distinct moments (torque_free.h), a rotating transverse part at
///     (I3 - I1) w3 / I1 for a symmetric body, constant for a spherical
///     one. The orientation follows from q' = q (0, w(t)) / 2 with that
///     exact w(t) by the fourth-order Magnus integrator (below), at steps
///     fine enough for 1e-12 rad.
///   - pendulum: one body on one hinge to the world, released at rest,
///     gravity across the axis: theta(t) = 2 arcsin(k sn(K - w0 t | k^2)),
///     k = sin(theta0 / 2), w0^2 = m g d / I_pivot (the plane pendulum at
///     any amplitude), theta measured from hanging straight down.
///   - steady top: one symmetric body on a ball joint to the world, started
///     in steady precession (I1' phidot^2 cos theta - I3 w3 phidot + m g l = 0
///     to 1e-9 relative, the transverse moment I1' about the pivot): the
///     tilt stays, q(t) = R_z(phidot t) q0 R_e3(psidot t).
///   - sphere on a plane: one sphere (I = k m r^2) resting on one plane,
///     either rolling from no slip (a = g_t / (1 + k), which needs
///     k/(1 + k) |g_t| <= mu g_n) or sliding on flat ground until
///     t* = |u0| / ((1 + 1/k) mu g), then rolling (contact_reference.c);
///     in 2-D a disc with k = I_z/(m r^2).
///   - box on a slope: one box at rest with a face on one plane: held while
///     tan theta <= mu, else sliding at g (sin theta - mu cos theta) down
///     the slope without turning.
///   - Newton's cradle: equal balls touching in a row, the first striking at
///     s with e = 1, no gravity: binary collisions, the striker stops at
///     contact and the last ball leaves at s.
#ifndef STEPBENCH_BODY_REFERENCE_H
#define STEPBENCH_BODY_REFERENCE_H

#include <stddef.h>

#include "stepbench/plugin.h"
#include "stepbench/torque_free.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sb_body_form {
    SB_BODY_FORM_NONE = 0,
    SB_BODY_FORM_TORQUE_FREE = 1,
    SB_BODY_FORM_PENDULUM = 2,
    SB_BODY_FORM_STEADY_TOP = 3,
    SB_BODY_FORM_SPHERE_ON_PLANE = 4,
    SB_BODY_FORM_CRADLE = 5,
    SB_BODY_FORM_BOX_ON_PLANE = 6
} sb_body_form;

/// One free body's rotation in closed form (torque-free).
typedef struct sb_free_rotor {
    int kind;              ///< 0 spherical, 1 symmetric, 2 asymmetric
    double inertia[3];     ///< principal moments
    double omega0[3];      ///< body-frame w at t = 0 (principal frame)
    int axis;              ///< symmetric: the axis of the distinct moment
    double precession;     ///< symmetric: (I3 - I1) w3 / I1, rad/s
    sb_torque_free tf;     ///< asymmetric
    /* orientation at t = k h (principal frame, body to world) */
    double h;
    size_t count;
    double *q;             ///< 4 * count
} sb_free_rotor;

typedef struct sb_body_reference {
    sb_body_form form;
    const sb_scene *scene;   ///< borrowed
    size_t rotor_count;
    sb_free_rotor *rotors;   ///< torque-free: one per body
    /* pendulum */
    double axis[3], anchor[3], theta0, k, w0, quarter;
    /* steady top: the rates about the world's vertical and the body's symmetry axis */
    double vertical[3], phidot, psidot;
    int spin_axis;
    /* sphere on a plane: v' = a1, w' = alpha1 (world) until t1, then a2,
     * alpha2; the turn is about `axis`. Cradle: t1 the striker's contact,
     * `axis` the row's direction. */
    double t1, a1[3], alpha1[3], a2[3], alpha2[3];
} sb_body_reference;

/// Recognises a closed form over [0, duration]; returns its form
/// (SB_BODY_FORM_NONE with a short reason in why when there is none).
/// A torque-free reference holds memory: free it with sb_body_reference_free.
sb_body_form sb_body_reference_detect(const sb_scene *scene, double duration, sb_body_reference *ref, char *why,
                                      size_t why_size);

/// Every body's state at time t in [0, duration], in the scene's frames
/// (plugin.h's sb_body_state).
void sb_body_reference_eval(const sb_body_reference *ref, double t, sb_body_state *out);

/// One phrase naming the closed form.
const char *sb_body_reference_describe(const sb_body_reference *ref);

void sb_body_reference_free(sb_body_reference *ref);

/// One step of h of q' = q (0, w(t)) / 2 (body-frame w) by the fourth-order
/// Magnus method, given w at the two Gauss points t + (1/2 -+ sqrt(3)/6) h:
/// q <- q exp(h/2 (w1 + w2)/2 + sqrt(3)/12 h^2 (w1 x w2)/2).
void sb_magnus4_step(double q[4], const double w1[3], const double w2[3], double h);

#ifdef __cplusplus
}
#endif
#endif
