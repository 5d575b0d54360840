/* The explicit time steppers. Each sees only sb_dynamics: the state
 * X = (x, v) and f(X, t) = (v, a(x, v, t)). One static function per
 * stepper; stepper_table.c maps names to them.
 *
 * Stability is quoted for the test equation y' = lambda y: the decay case
 * lambda = -k (k = c/m, linear drag) and the oscillator lambda = +-i w.
 * R(z), z = h lambda, is the factor one step multiplies y by.
 */
#include <stddef.h>

#include "steppers_explicit.h"

/* Forward Euler — Taylor to first order, X(t+h) = X + h f(X, t) + O(h^2):
 *     x1 = x0 + h v0,   v1 = v0 + h a(x0, v0).
 * R(z) = 1 + z: stable for h < 2/k on decay; |R(i h w)|^2 = 1 + (h w)^2 > 1,
 * so the oscillator's energy grows at every h. Global order 1. */
void sb_step_euler(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                   double *scratch)
{
    double *a = scratch;
    dyn->accel(dyn->context, x, v, t, a);
    for (size_t i = 0; i < dyn->dof; ++i) {
        x[i] += h * v[i];
        v[i] += h * a[i];
    }
}

/* Midpoint — evaluate f half a step ahead along the Euler direction:
 *     Xm = X + (h/2) f(X, t),   X1 = X + h f(Xm, t + h/2).
 * Matches the Taylor series to h^2 (global order 2). R(z) = 1 + z + z^2/2:
 * decay stable for h < 2/k; |R(i h w)|^2 = 1 + (h w)^4 / 4, weakly unstable. */
void sb_step_midpoint(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                      double *scratch)
{
    const size_t n = dyn->dof;
    double *a = scratch, *xm = scratch + n, *vm = scratch + 2 * n;
    dyn->accel(dyn->context, x, v, t, a);
    for (size_t i = 0; i < n; ++i) {
        xm[i] = x[i] + 0.5 * h * v[i];
        vm[i] = v[i] + 0.5 * h * a[i];
    }
    dyn->accel(dyn->context, xm, vm, t + 0.5 * h, a);
    for (size_t i = 0; i < n; ++i) {
        x[i] += h * vm[i];
        v[i] += h * a[i];
    }
}

/* Explicit trapezoid (Heun) — average the slope at both ends, the end one
 * predicted by Euler:
 *     Xp = X + h f(X, t),   X1 = X + (h/2) (f(X, t) + f(Xp, t + h)).
 * Global order 2, R(z) = 1 + z + z^2/2 as for the midpoint. */
void sb_step_trapezoid(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                       double *scratch)
{
    const size_t n = dyn->dof;
    double *a0 = scratch, *xp = scratch + n, *vp = scratch + 2 * n, *a1 = scratch + 3 * n;
    dyn->accel(dyn->context, x, v, t, a0);
    for (size_t i = 0; i < n; ++i) {
        xp[i] = x[i] + h * v[i];
        vp[i] = v[i] + h * a0[i];
    }
    dyn->accel(dyn->context, xp, vp, t + h, a1);
    for (size_t i = 0; i < n; ++i) {
        x[i] += 0.5 * h * (v[i] + vp[i]);
        v[i] += 0.5 * h * (a0[i] + a1[i]);
    }
}

/* Classical Runge–Kutta — four slopes, Simpson-weighted:
 *     k1 = f(X, t),            k2 = f(X + h/2 k1, t + h/2),
 *     k3 = f(X + h/2 k2, t + h/2), k4 = f(X + h k3, t + h),
 *     X1 = X + h/6 (k1 + 2 k2 + 2 k3 + k4).
 * Global order 4. R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24: decay stable for
 * h < 2.7853/k, oscillator for h <= 2 sqrt(2)/w. The velocity half of each
 * slope is the stage velocity itself, so only the accelerations are stored. */
void sb_step_rk4(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                 double *scratch)
{
    const size_t n = dyn->dof;
    double *a = scratch, *xs = scratch + n, *vs = scratch + 2 * n;
    double *sum_x = scratch + 3 * n, *sum_v = scratch + 4 * n;
    /* stage 1 */
    dyn->accel(dyn->context, x, v, t, a);
    for (size_t i = 0; i < n; ++i) {
        sum_x[i] = v[i];
        sum_v[i] = a[i];
        xs[i] = x[i] + 0.5 * h * v[i];
        vs[i] = v[i] + 0.5 * h * a[i];
    }
    /* stage 2: slope (vs, a(xs, vs)) */
    dyn->accel(dyn->context, xs, vs, t + 0.5 * h, a);
    for (size_t i = 0; i < n; ++i) {
        sum_x[i] += 2.0 * vs[i];
        sum_v[i] += 2.0 * a[i];
        xs[i] = x[i] + 0.5 * h * vs[i];
        vs[i] = v[i] + 0.5 * h * a[i];
    }
    /* stage 3 */
    dyn->accel(dyn->context, xs, vs, t + 0.5 * h, a);
    for (size_t i = 0; i < n; ++i) {
        sum_x[i] += 2.0 * vs[i];
        sum_v[i] += 2.0 * a[i];
        xs[i] = x[i] + h * vs[i];
        vs[i] = v[i] + h * a[i];
    }
    /* stage 4 */
    dyn->accel(dyn->context, xs, vs, t + h, a);
    for (size_t i = 0; i < n; ++i) {
        x[i] += h / 6.0 * (sum_x[i] + vs[i]);
        v[i] += h / 6.0 * (sum_v[i] + a[i]);
    }
}

/* Symplectic (semi-implicit) Euler — update v first, then move x with the
 * new velocity:
 *     v1 = v0 + h a(x0, v0),   x1 = x0 + h v1.
 * The map is symplectic, so for an oscillator it conserves a modified
 * energy: stable for h < 2/w, energy bounded (no drift). On decay v
 * follows R = 1 - h k: stable for h < 2/k. Global order 1. This is what
 * Bullet, ODE and Box2D integrate with. */
void sb_step_symplectic_euler(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                              double *scratch)
{
    double *a = scratch;
    dyn->accel(dyn->context, x, v, t, a);
    for (size_t i = 0; i < dyn->dof; ++i) {
        v[i] += h * a[i];
        x[i] += h * v[i];
    }
}

/* Symplectic Euler, positions first — the adjoint of the one above: move
 * x with the old velocity, then update v with the force at the new x:
 *     x1 = x0 + h v0,   v1 = v0 + h a(x1, v0).
 * Also symplectic and of global order 1, and composing the two (half a
 * step of each) gives Verlet. For the oscillator x'' = -w^2 x its one-step
 * matrix [[1, h], [-h w^2, 1 - h^2 w^2]] has trace 2 - (h w)^2 and
 * determinant 1, the same as the velocity-first one's: stable for h < 2/w.
 * On decay a = -k v it gives v1 = (1 - h k) v0: stable for h < 2/k. This is
 * what Chipmunk2D integrates with (cpSpaceStep moves bodies before it
 * updates their velocities). */
void sb_step_symplectic_euler_x_first(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                                      double *scratch)
{
    double *a = scratch;
    for (size_t i = 0; i < dyn->dof; ++i)
        x[i] += h * v[i];
    dyn->accel(dyn->context, x, v, t + h, a);
    for (size_t i = 0; i < dyn->dof; ++i)
        v[i] += h * a[i];
}

/* Velocity Verlet — Taylor for x, trapezoid for v:
 *     x1 = x0 + h v0 + (h^2/2) a0,             a0 = a(x0, v0)
 *     v1 = v0 + (h/2) (a0 + a1),               a1 = a(x1, v0 + h a0).
 * For position-only forces a1 = a(x1) and this is the classic velocity
 * Verlet: symplectic, time-reversible, global order 2, stable for
 * h < 2/w. Velocity-dependent forces (drag, spring damping) would make a1
 * implicit in v1; evaluating them at the Euler-predicted velocity v0 + h a0
 * keeps the scheme explicit and second order. On pure decay it then gives
 * R = 1 - hk + (hk)^2/2, stable for h < 2/k, and its positions accumulate
 * h v0 (1 - hk/2) per step, whose sum over the decay is exact at the limit. */
void sb_step_verlet(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                    double *scratch)
{
    const size_t n = dyn->dof;
    double *a0 = scratch, *v_predicted = scratch + n, *a1 = scratch + 2 * n;
    dyn->accel(dyn->context, x, v, t, a0);
    for (size_t i = 0; i < n; ++i) {
        x[i] += h * v[i] + 0.5 * h * h * a0[i];
        v_predicted[i] = v[i] + h * a0[i];
    }
    dyn->accel(dyn->context, x, v_predicted, t + h, a1);
    for (size_t i = 0; i < n; ++i)
        v[i] += 0.5 * h * (a0[i] + a1[i]);
}
