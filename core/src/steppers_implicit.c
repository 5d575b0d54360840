/* Implicit steppers in velocity form.
 *
 * Backward Euler: x1 = x0 + h v1, v1 = v0 + h a(x1, v1). With the unknown
 * dv = v1 - v0 the step is the root of
 *     r(dv) = M dv - h F(x0 + h v0 + h dv, v0 + dv)
 * whose Jacobian is dr/ddv = M - h^2 dF/dx - h dF/dv. Newton's method
 * solves J delta = -r and sets dv += delta until |r| is below tol of its
 * scale. J is symmetric for springs (DESIGN.md §2), and positive definite
 * once compressed springs' transverse stiffness is clamped (spring.c).
 *
 * Implicit midpoint: X1 = X0 + h f((X0 + X1)/2). In the same unknown,
 *     x_m = (x0 + x1)/2 = x0 + (h/2) v0 + (h/4) dv,  v_m = v0 + dv/2,
 *     r(dv) = M dv - h F(x_m, v_m),  J = M - (h^2/4) dF/dx - (h/2) dF/dv,
 * then v1 = v0 + dv and x1 = x0 + h v0 + (h/2) dv. It is the one-stage
 * Gauss–Legendre Runge–Kutta method: order 2, A-stable, symplectic; on
 * y' = i w y, |R| = |(1 + i h w/2)/(1 - i h w/2)| = 1, so an oscillator
 * keeps its energy at any h (linear forces) instead of losing it as
 * backward Euler does (|R|^2 = 1/(1 + (h w)^2)).
 *
 * Both share one Newton loop: x_e = x0 + a h v0 + b h dv, v_e = v0 + c dv,
 * J = M - b h^2 dF/dx - c h dF/dv, x1 = x0 + h v0 + e h dv with
 * (a, b, c, e) = (1, 1, 1, 1) for backward Euler, (1/2, 1/4, 1/2, 1/2) for
 * the midpoint rule.
 *
 * One-step (Baraff & Witkin 1998): linearise F about (x0, v0),
 *     F(x0 + dx, v0 + dv) ~ F0 + K dx + D dv with dx = h (v0 + dv),
 * which turns backward Euler into one linear solve,
 *     (M - h D - h^2 K) dv = h (F0 + h K v0).
 * For linear forces this is exactly backward Euler; otherwise it differs
 * by O(h^2) per step and is still first order.
 *
 * The relative residual is |r| / (|M dv| + h |F| + h |F terms|): the sizes
 * of the two terms r is the difference of, and of the force terms (each
 * spring's k l, gravity, drag) whose sum F is, since round-off in F
 * scales with them even where they cancel. When it is below tol the step
 * has converged. Should round-off still put the floor above tol, Newton's
 * quadratic convergence shows it: a residual that no longer halves, below
 * sqrt(tol), while the update is below 1e-8 of the velocities, has reached
 * the floor; the iteration stops there, counted as a stall (newton_stalls), not a failure. Where the definiteness fix
 * changes the Jacobian (compressed stiff springs) Newton converges only
 * linearly, about 0.4 per iteration on the stiff chain, hence the default
 * cap of 50 iterations.
 */
#include "stepbench/implicit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct sb_implicit_state {
    sb_implicit_options options;
    sb_implicit_counters counters;
    sb_block_matrix A;
    sb_pcg_workspace pcg_workspace; /* the default solver's scratch */
    double *dv, *delta, *r, *xe, *ve, *a, *rhs;
    /* BDF2's history: the state one step back, and that step */
    double *x_prev, *v_prev, *x_hat, *v_hat;
    double h_prev;
    int has_history;
    char last_error[256];
};

sb_implicit_options sb_implicit_options_default(void)
{
    sb_implicit_options o;
    o.tol = 1e-10;
    o.max_newton = 50;
    o.cg_tol = -1.0; /* tol / 10 */
    o.max_cg = -1;   /* 10 dof, at least 100 */
    o.fail_on_nonconvergence = 1;
    o.solver = sb_pcg_solver(NULL);
    return o;
}

sb_implicit_state *sb_implicit_create(const sb_dynamics *dyn, const sb_implicit_options *options)
{
    sb_implicit_state *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->options = *options;
    if (!s->options.solver.context && strcmp(s->options.solver.name, "pcg") == 0)
        s->options.solver = sb_pcg_solver(&s->pcg_workspace);
    if (s->options.cg_tol <= 0.0)
        s->options.cg_tol = s->options.tol / 10.0;
    if (s->options.max_cg <= 0)
        s->options.max_cg = dyn->dof * 10 > 100 ? (int)(dyn->dof * 10) : 100;
    const size_t n = dyn->dof ? dyn->dof : 1;
    double **vectors[] = {&s->dv, &s->delta, &s->r, &s->xe, &s->ve, &s->a, &s->rhs,
                          &s->x_prev, &s->v_prev, &s->x_hat, &s->v_hat};
    for (size_t i = 0; i < sizeof vectors / sizeof vectors[0]; ++i) {
        *vectors[i] = calloc(n, sizeof(double));
        if (!*vectors[i]) {
            sb_implicit_destroy(s);
            return NULL;
        }
    }
    const size_t particles = dyn->dim > 0 ? dyn->dof / (size_t)dyn->dim : 0;
    if (sb_block_matrix_init(&s->A, dyn->dim, particles, dyn->matrix_blocks) != 0) {
        sb_implicit_destroy(s);
        return NULL;
    }
    return s;
}

void sb_implicit_destroy(sb_implicit_state *s)
{
    if (!s)
        return;
    free(s->dv), free(s->delta), free(s->r), free(s->xe), free(s->ve), free(s->a), free(s->rhs);
    free(s->x_prev), free(s->v_prev), free(s->x_hat), free(s->v_hat);
    sb_block_matrix_free(&s->A);
    sb_pcg_workspace_free(&s->pcg_workspace);
    free(s);
}

const sb_implicit_counters *sb_implicit_get_counters(const sb_implicit_state *s) { return &s->counters; }
const char *sb_implicit_last_error(const sb_implicit_state *s) { return s->last_error; }

static double norm_inf(const double *x, size_t n)
{
    double m = 0.0;
    for (size_t i = 0; i < n; ++i)
        m = fabs(x[i]) > m ? fabs(x[i]) : m;
    return m;
}

/* One linear solve J delta = b, with counters; 0 when usable. A solve that
 * stops at its iteration cap is still a usable (inexact Newton) step; a
 * proof of indefiniteness or another failure is not. */
static int linear_solve(sb_implicit_state *s, const double *b, double *x, int *capped)
{
    sb_solve_stats st;
    const int rc = s->options.solver.solve(s->options.solver.context, &s->A, b, x,
                                           s->options.cg_tol, s->options.max_cg, &st);
    s->counters.newton_iters++;
    s->counters.cg_iters += (unsigned long long)st.iterations;
    if ((unsigned long long)st.iterations > s->counters.max_cg_iters_per_solve)
        s->counters.max_cg_iters_per_solve = (unsigned long long)st.iterations;
    *capped = 0;
    if (rc != 0) {
        if (strstr(st.message, "did not converge")) {
            *capped = 1;
            return 0;
        }
        snprintf(s->last_error, sizeof s->last_error, "linear solve (%s) failed: %s",
                 s->options.solver.name, st.message);
        return -1;
    }
    return 0;
}

typedef struct scheme {
    double a, b, c, e; /* see the header comment */
    double t_frac;     /* where in the step forces are evaluated */
} scheme;

/* r(dv) at the scheme's evaluation point, into s->r; returns |r| and sets
 * *rel to |r| / (|M dv| + h |F|). */
static double residual(const sb_dynamics *dyn, const double *x, const double *v, double t, double h,
                       sb_implicit_state *s, const scheme *sc, const double *dv, double *rel)
{
    const size_t n = dyn->dof, dim = (size_t)dyn->dim;
    for (size_t i = 0; i < n; ++i) {
        s->xe[i] = x[i] + sc->a * h * v[i] + sc->b * h * dv[i];
        s->ve[i] = v[i] + sc->c * dv[i];
    }
    dyn->accel(dyn->context, s->xe, s->ve, t + sc->t_frac * h, s->a);
    double inertia2 = 0.0, impulse2 = 0.0, r2 = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const double inertia = dyn->mass[i] * dv[i], impulse = h * dyn->mass[i] * s->a[i];
        s->r[i] = dyn->fixed[i / dim] ? 0.0 : inertia - impulse;
        inertia2 += inertia * inertia;
        impulse2 += impulse * impulse;
        r2 += s->r[i] * s->r[i];
    }
    /* The net force can be ~0 (near equilibrium) while its terms are large;
     * their size, not the net's, is what the residual's round-off scales
     * with, so it belongs in the scale. */
    const double terms = h * dyn->force_magnitude(dyn->context, s->xe, s->ve);
    const double scale = sqrt(inertia2) + sqrt(impulse2) + terms;
    *rel = scale > 0.0 ? sqrt(r2) / scale : 0.0;
    return sqrt(r2);
}

static int newton_step(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                       sb_implicit_state *s, const scheme *sc)
{
    const size_t n = dyn->dof;
    memset(s->dv, 0, sizeof(double) * n);
    double rel, previous_rel = INFINITY, update_rel = INFINITY;
    residual(dyn, x, v, t, h, s, sc, s->dv, &rel);
    int converged = 0;
    for (int it = 0;; ++it) {
        if (rel <= s->options.tol) {
            converged = 1;
            break;
        }
        if (it >= 2 && rel > 0.5 * previous_rel && update_rel <= 1e-8 && rel <= sqrt(s->options.tol)) {
            s->counters.newton_stalls++;
            converged = 1;
            break;
        }
        if (it >= s->options.max_newton)
            break;
        previous_rel = rel;
        /* s->xe, s->ve hold the current iterate's evaluation point */
        s->counters.clamped_springs += dyn->assemble(dyn->context, s->xe, s->ve, sc->b * h * h,
                                                     sc->c * h, &s->A);
        for (size_t i = 0; i < n; ++i) {
            s->rhs[i] = -s->r[i];
            s->delta[i] = 0.0; /* a Newton correction has no better guess */
        }
        int capped;
        if (linear_solve(s, s->rhs, s->delta, &capped) != 0)
            return -1;
        for (size_t i = 0; i < n; ++i)
            s->dv[i] += s->delta[i];
        residual(dyn, x, v, t, h, s, sc, s->dv, &rel);
        const double velocity_scale = norm_inf(v, n) + norm_inf(s->dv, n);
        update_rel = velocity_scale > 0.0 ? norm_inf(s->delta, n) / velocity_scale : 0.0;
    }
    if (!converged) {
        s->counters.nonconverged_steps++;
        if (s->options.fail_on_nonconvergence) {
            snprintf(s->last_error, sizeof s->last_error,
                     "Newton did not converge in %d iterations (relative residual %.3g > tol %.3g)",
                     s->options.max_newton, rel, s->options.tol);
            return -1;
        }
    }
    for (size_t i = 0; i < n; ++i) {
        x[i] += h * v[i] + sc->e * h * s->dv[i];
        v[i] += s->dv[i];
    }
    return 0;
}

int sb_step_implicit_euler(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                           sb_implicit_state *s)
{
    static const scheme backward_euler = {1.0, 1.0, 1.0, 1.0, 1.0};
    return newton_step(dyn, x, v, t, h, s, &backward_euler);
}

int sb_step_implicit_midpoint(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                              sb_implicit_state *s)
{
    static const scheme midpoint = {0.5, 0.25, 0.5, 0.5, 0.5};
    return newton_step(dyn, x, v, t, h, s, &midpoint);
}

int sb_step_implicit_euler_1step(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                                 sb_implicit_state *s)
{
    const size_t n = dyn->dof, dim = (size_t)dyn->dim;
    /* rhs = h (F0 + h K v0) on free coordinates */
    dyn->accel(dyn->context, x, v, t, s->a);
    dyn->stiffness_times(dyn->context, x, v, s->r);
    for (size_t i = 0; i < n; ++i)
        s->rhs[i] = dyn->fixed[i / dim] ? 0.0 : h * (dyn->mass[i] * s->a[i] + h * s->r[i]);
    s->counters.clamped_springs += dyn->assemble(dyn->context, x, v, h * h, h, &s->A);
    /* Warm start: the last step's dv (kept in s->delta), which for smooth
     * motion is close to this one's. */
    memcpy(s->dv, s->delta, sizeof(double) * n);
    int capped;
    if (linear_solve(s, s->rhs, s->dv, &capped) != 0)
        return -1;
    memcpy(s->delta, s->dv, sizeof(double) * n);
    if (capped) {
        s->counters.nonconverged_steps++;
        if (s->options.fail_on_nonconvergence) {
            snprintf(s->last_error, sizeof s->last_error,
                     "linear solve (%s) did not reach cg_tol %.3g in %d iterations",
                     s->options.solver.name, s->options.cg_tol, s->options.max_cg);
            return -1;
        }
    }
    for (size_t i = 0; i < n; ++i) {
        v[i] += s->dv[i];
        x[i] += h * v[i];
    }
    return 0;
}

/* BDF2 — the second-order backward differentiation formula,
 *     (3 X1 - 4 X0 + X-1) / 2 = h f(X1),
 * i.e. X1 = Xhat + (2h/3) f(X1) with Xhat = (4 X0 - X-1)/3. That is a
 * backward Euler step of size g = 2h/3 from Xhat, so it reuses the Newton
 * loop above unchanged: (M - g^2 dF/dx - g dF/dv) delta = -r.
 * Order 2, A-stable and L-stable: R(z) -> 0 as |z| -> infinity, so stiff
 * modes are damped out, where implicit midpoint keeps them ringing with
 * |R| = 1 (bounded, but the stiff link of a chain never settles). It needs the state one
 * step back: the first step, and any step whose h differs from the one
 * before, is a backward Euler step (local error O(h^2), once, so the
 * global order stays 2). */
int sb_step_bdf2(const sb_dynamics *dyn, double *x, double *v, double t, double h,
                 sb_implicit_state *s)
{
    static const scheme backward_euler = {1.0, 1.0, 1.0, 1.0, 1.0};
    const size_t n = dyn->dof;
    if (!s->has_history || s->h_prev != h) {
        memcpy(s->x_hat, x, sizeof(double) * n);
        memcpy(s->v_hat, v, sizeof(double) * n);
        if (newton_step(dyn, x, v, t, h, s, &backward_euler) != 0)
            return -1;
        memcpy(s->x_prev, s->x_hat, sizeof(double) * n);
        memcpy(s->v_prev, s->v_hat, sizeof(double) * n);
        s->h_prev = h;
        s->has_history = 1;
        return 0;
    }
    for (size_t i = 0; i < n; ++i) {
        s->x_hat[i] = (4.0 * x[i] - s->x_prev[i]) / 3.0;
        s->v_hat[i] = (4.0 * v[i] - s->v_prev[i]) / 3.0;
    }
    const double g = 2.0 * h / 3.0;
    /* forces at t + h = (t + h/3) + g */
    if (newton_step(dyn, s->x_hat, s->v_hat, t + h / 3.0, g, s, &backward_euler) != 0)
        return -1;
    memcpy(s->x_prev, x, sizeof(double) * n);
    memcpy(s->v_prev, v, sizeof(double) * n);
    memcpy(x, s->x_hat, sizeof(double) * n);
    memcpy(v, s->v_hat, sizeof(double) * n);
    return 0;
}
