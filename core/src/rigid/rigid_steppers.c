/* The lecture's steppers on the rigid-body state (x, v, q, w).
 *
 * The rotational part is Euler's equations in the body frame,
 *   w' = I^-1 (-w x I w)  (torque-free; gravity acts at the centre),
 *   q' = q (0, w) / 2,
 * and the translational part x' = v, v' = g. Two ways to move q:
 *   - the quaternion derivative: q is one more state, stepped with the
 *     others by the Runge-Kutta tableau, then renormalised (the step leaves
 *     the unit sphere by O(h^(p+1)), the projection back keeps the order);
 *   - the exponential map: q <- q exp(h w* / 2), the exact turn at a rate w*
 *     held for the step (sb_quat_integrate_body), unit by construction.
 * Which each stepper uses is in its table row.
 */
#include "stepbench/quaternion.h"
#include "stepbench/rigid_body.h"

#include <math.h>
#include <string.h>

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* w' of Euler's equations: I^-1 (-w x I w). */
static void euler_rate(const double inertia[3], const double w[3], double out[3])
{
    double iw[3] = {inertia[0] * w[0], inertia[1] * w[1], inertia[2] * w[2]}, g[3];
    cross(w, iw, g);
    for (int i = 0; i < 3; ++i)
        out[i] = -g[i] / inertia[i];
}

double sb_rigid_rotational_energy(const sb_rigid_body *b)
{
    const double *w = b->state.omega;
    return 0.5 * (b->inertia[0] * w[0] * w[0] + b->inertia[1] * w[1] * w[1] + b->inertia[2] * w[2] * w[2]);
}

double sb_rigid_kinetic_energy(const sb_rigid_body *b)
{
    const double *v = b->state.v;
    return 0.5 * b->mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + sb_rigid_rotational_energy(b);
}

void sb_rigid_angular_momentum_world(const sb_rigid_body *b, double L[3])
{
    const double *w = b->state.omega;
    double body[3] = {b->inertia[0] * w[0], b->inertia[1] * w[1], b->inertia[2] * w[2]};
    sb_quat_rotate(b->state.q, body, L);
}

/* ---- Runge-Kutta on the whole state, q by its derivative ---------------
 * One body's state as a 13-vector y = (x, v, q, w) and f(y) =
 * (v, g, q (0, w) / 2, I^-1 (-w x I w)). Forward Euler, the explicit
 * midpoint rule and classic RK4 are the particle steppers' tableaux
 * (steppers_explicit.c) on this f, with q renormalised at the end. */
enum { STATE = 13 };

static void pack(const sb_rigid_state *s, double y[STATE])
{
    memcpy(y, s->x, sizeof s->x);
    memcpy(y + 3, s->v, sizeof s->v);
    memcpy(y + 6, s->q, sizeof s->q);
    memcpy(y + 10, s->omega, sizeof s->omega);
}

static void unpack(const double y[STATE], sb_rigid_state *s)
{
    memcpy(s->x, y, sizeof s->x);
    memcpy(s->v, y + 3, sizeof s->v);
    memcpy(s->q, y + 6, sizeof s->q);
    memcpy(s->omega, y + 10, sizeof s->omega);
    sb_quat_normalize(s->q);
}

static void derivative(const sb_rigid_body *b, const double gravity[3], const double y[STATE], double f[STATE])
{
    const double *q = y + 6, *w = y + 10;
    double pure[4] = {0.0, w[0], w[1], w[2]}, dq[4];
    sb_quat_mul(q, pure, dq);
    for (int i = 0; i < 3; ++i) {
        f[i] = y[3 + i];
        f[3 + i] = gravity[i];
    }
    for (int i = 0; i < 4; ++i)
        f[6 + i] = 0.5 * dq[i];
    euler_rate(b->inertia, w, f + 10);
}

/* y + c f, every component */
static void axpy(const double y[STATE], double c, const double f[STATE], double out[STATE])
{
    for (int i = 0; i < STATE; ++i)
        out[i] = y[i] + c * f[i];
}

/* Forward Euler: y1 = y0 + h f(y0). Order 1. */
static void step_euler(sb_rigid_body *bodies, size_t count, const double g[3], double h)
{
    for (size_t n = 0; n < count; ++n) {
        double y[STATE], f[STATE];
        pack(&bodies[n].state, y);
        derivative(&bodies[n], g, y, f);
        axpy(y, h, f, y);
        unpack(y, &bodies[n].state);
    }
}

/* Explicit midpoint: y1 = y0 + h f(y0 + h/2 f(y0)). Order 2. */
static void step_midpoint(sb_rigid_body *bodies, size_t count, const double g[3], double h)
{
    for (size_t n = 0; n < count; ++n) {
        double y[STATE], f[STATE], mid[STATE];
        pack(&bodies[n].state, y);
        derivative(&bodies[n], g, y, f);
        axpy(y, 0.5 * h, f, mid);
        derivative(&bodies[n], g, mid, f);
        axpy(y, h, f, y);
        unpack(y, &bodies[n].state);
    }
}

/* Classic RK4: k1 = f(y0), k2 = f(y0 + h/2 k1), k3 = f(y0 + h/2 k2),
 * k4 = f(y0 + h k3), y1 = y0 + h (k1 + 2 k2 + 2 k3 + k4) / 6. Order 4. */
static void step_rk4(sb_rigid_body *bodies, size_t count, const double g[3], double h)
{
    for (size_t n = 0; n < count; ++n) {
        double y[STATE], k[4][STATE], stage[STATE];
        pack(&bodies[n].state, y);
        derivative(&bodies[n], g, y, k[0]);
        axpy(y, 0.5 * h, k[0], stage);
        derivative(&bodies[n], g, stage, k[1]);
        axpy(y, 0.5 * h, k[1], stage);
        derivative(&bodies[n], g, stage, k[2]);
        axpy(y, h, k[2], stage);
        derivative(&bodies[n], g, stage, k[3]);
        for (int i = 0; i < STATE; ++i)
            y[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        unpack(y, &bodies[n].state);
    }
}

/* ---- velocities first, then positions by the new velocities -------------
 * Semi-implicit (symplectic) Euler with the gyroscopic term explicit:
 *   v1 = v0 + h g,                 x1 = x0 + h v1,
 *   w1 = w0 + h I^-1 (-w0 x I w0), q1 = q0 exp(h w1 / 2).
 * Order 1. This is MuJoCo's Euler integrator on a free body (qvel += h qacc
 * with the bias force at the old velocity, then mj_integratePos with the new
 * one), Bullet's btRigidBody with BT_ENABLE_GYROSCOPIC_FORCE_EXPLICIT,
 * btMultiBody without damping and Simbody's SemiExplicitEuler. It keeps
 * neither E nor |L|: on a box spun near its intermediate axis each grows
 * slowly (E by 2.3e-3 in 10 s at h = 1e-3). */
static void step_symplectic_euler(sb_rigid_body *bodies, size_t count, const double g[3], double h)
{
    for (size_t n = 0; n < count; ++n) {
        sb_rigid_state *s = &bodies[n].state;
        double rate[3];
        euler_rate(bodies[n].inertia, s->omega, rate);
        for (int i = 0; i < 3; ++i) {
            s->v[i] += h * g[i];
            s->x[i] += h * s->v[i];
            s->omega[i] += h * rate[i];
        }
        sb_quat_integrate_body(s->q, s->omega, h);
    }
}

/* Solves the 3 x 3 system A x = b by Cramer's rule (A well conditioned:
 * the inertia plus an O(h) term). */
static void solve3(double A[3][3], const double b[3], double x[3])
{
    double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                 A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    for (int c = 0; c < 3; ++c) {
        double M[3][3];
        memcpy(M, A, sizeof M);
        for (int r = 0; r < 3; ++r)
            M[r][c] = b[r];
        x[c] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
    }
}

/* d/dw (w x I w) = [w]x I - [I w]x, with [a]x the cross-product matrix of a;
 * out = I + c (that). */
static void gyroscopic_jacobian(const double inertia[3], const double w[3], double c, double out[3][3])
{
    double iw[3] = {inertia[0] * w[0], inertia[1] * w[1], inertia[2] * w[2]};
    double wx[3][3] = {{0, -w[2], w[1]}, {w[2], 0, -w[0]}, {-w[1], w[0], 0}};
    double iwx[3][3] = {{0, -iw[2], iw[1]}, {iw[2], 0, -iw[0]}, {-iw[1], iw[0], 0}};
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
            out[r][k] = (r == k ? inertia[r] : 0.0) + c * (wx[r][k] * inertia[k] - iwx[r][k]);
}

/* Semi-implicit Euler with the gyroscopic term implicit, linearised:
 * backward Euler on the rotation, I (w1 - w0) = -h w1 x I w1, is the root
 * of r(w) = I (w - w0) + h w x I w; one Newton step from w0, with
 * J = I + h ([w0]x I - [I w0]x), gives
 *   w1 = w0 - J^-1 h (w0 x I w0),  q1 = q0 exp(h w1 / 2),
 * translation as in symplectic Euler. Order 1. This is Bullet's default
 * (BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY, computeGyroscopicImpulseImplicit_Body)
 * and what MuJoCo's implicit integrator does with the bias force's
 * velocity derivative. Backward Euler damps: E and |L| decay slowly (by
 * 2.3e-3 and 1.2e-3 in 10 s on the box above). One Newton step is not the
 * backward Euler solution, so A-stability is not inherited: its stability
 * limit is still to be measured. */
static void step_implicit_gyroscopic(sb_rigid_body *bodies, size_t count, const double g[3], double h)
{
    for (size_t n = 0; n < count; ++n) {
        sb_rigid_state *s = &bodies[n].state;
        const double *I = bodies[n].inertia;
        double iw[3] = {I[0] * s->omega[0], I[1] * s->omega[1], I[2] * s->omega[2]}, residual[3], J[3][3], dw[3];
        cross(s->omega, iw, residual);
        for (int i = 0; i < 3; ++i)
            residual[i] *= h;
        gyroscopic_jacobian(I, s->omega, h, J);
        solve3(J, residual, dw);
        for (int i = 0; i < 3; ++i) {
            s->v[i] += h * g[i];
            s->x[i] += h * s->v[i];
            s->omega[i] -= dw[i];
        }
        sb_quat_integrate_body(s->q, s->omega, h);
    }
}

/* Implicit midpoint on Euler's equations, the exponential map at the
 * midpoint rate: with wm = (w0 + w1) / 2,
 *   I (w1 - w0) = -h wm x I wm,   q1 = q0 exp(h wm / 2),
 *   x1 = x0 + h v0 + h^2 g / 2,   v1 = v0 + h g (the midpoint rule, exact here).
 * Both E = w.Iw/2 and |L|^2 = |Iw|^2 are quadratic, and the midpoint rule
 * keeps every quadratic invariant: E1 - E0 = wm . I (w1 - w0)
 * = -h wm . (wm x I wm) = 0, and |I w1|^2 - |I w0|^2 = 2 I wm . I (w1 - w0)
 * = -2h I wm . (wm x I wm) = 0. So E and |L| stay to round-off while the
 * world L drifts at O(h^2). Order 2. Solved for wm by Newton on
 * r(wm) = I (wm - w0) + (h/2) wm x I wm, J = I + (h/2) ([wm]x I - [I wm]x),
 * until the update is below round-off. */
static void step_implicit_midpoint(sb_rigid_body *bodies, size_t count, const double g[3], double h)
{
    enum { NEWTON_MAX = 50 };
    for (size_t n = 0; n < count; ++n) {
        sb_rigid_state *s = &bodies[n].state;
        const double *I = bodies[n].inertia;
        double wm[3] = {s->omega[0], s->omega[1], s->omega[2]};
        double scale = fabs(wm[0]) + fabs(wm[1]) + fabs(wm[2]);
        for (int iteration = 0; iteration < NEWTON_MAX; ++iteration) {
            double iwm[3] = {I[0] * wm[0], I[1] * wm[1], I[2] * wm[2]}, gyro[3], r[3], J[3][3], d[3];
            cross(wm, iwm, gyro);
            for (int i = 0; i < 3; ++i)
                r[i] = I[i] * (wm[i] - s->omega[i]) + 0.5 * h * gyro[i];
            gyroscopic_jacobian(I, wm, 0.5 * h, J);
            solve3(J, r, d);
            for (int i = 0; i < 3; ++i)
                wm[i] -= d[i];
            if (fabs(d[0]) + fabs(d[1]) + fabs(d[2]) <= 4.0 * 2.2e-16 * scale)
                break;
        }
        for (int i = 0; i < 3; ++i) {
            s->x[i] += h * s->v[i] + 0.5 * h * h * g[i];
            s->v[i] += h * g[i];
            s->omega[i] = 2.0 * wm[i] - s->omega[i];
        }
        sb_quat_integrate_body(s->q, wm, h);
    }
}

static const sb_rigid_stepper_info rigid_steppers[] = {
    {"euler", 1, "quaternion derivative, renormalised", "forward Euler on (x, v, q, w)", step_euler},
    {"midpoint", 2, "quaternion derivative, renormalised", "explicit midpoint on (x, v, q, w)", step_midpoint},
    {"rk4", 4, "quaternion derivative, renormalised", "classic Runge-Kutta on (x, v, q, w)", step_rk4},
    {"symplectic_euler", 1, "exponential map at the new w",
     "semi-implicit Euler, gyroscopic term explicit (MuJoCo Euler, Bullet explicit)", step_symplectic_euler},
    {"implicit_gyroscopic", 1, "exponential map at the new w",
     "semi-implicit Euler, gyroscopic term implicit by one Newton step (Bullet's default, MuJoCo implicit)",
     step_implicit_gyroscopic},
    {"implicit_midpoint", 2, "exponential map at the midpoint w",
     "implicit midpoint on Euler's equations: E and |L| kept to round-off", step_implicit_midpoint},
};

size_t sb_rigid_stepper_count(void)
{
    return sizeof rigid_steppers / sizeof rigid_steppers[0];
}

const sb_rigid_stepper_info *sb_rigid_stepper_at(size_t index)
{
    return index < sb_rigid_stepper_count() ? &rigid_steppers[index] : NULL;
}

const sb_rigid_stepper_info *sb_rigid_stepper_find(const char *name)
{
    for (size_t i = 0; i < sb_rigid_stepper_count(); ++i)
        if (strcmp(rigid_steppers[i].name, name) == 0)
            return &rigid_steppers[i];
    return NULL;
}
