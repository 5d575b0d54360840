#include "stability_theory.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spectral_radius.h"
#include "stepbench/stepper.h"
#include "stepbench/system.h"

/* The fastest mode of the linearised spring network: the largest
 * eigenvalue of M^-1 K, K = -dF/dx at the initial positions. M^-1 K is
 * similar to the symmetric M^-1/2 K M^-1/2, so power iteration on
 * y = M^-1/2 x converges to its largest-magnitude eigenvalue; pinned
 * coordinates are zero (the system's mass-per-dof rows there are unused).
 * 500 iterations from a deterministic start put the estimate well inside
 * the 1 % the stability search resolves for the scenes here; power
 * iteration approaches the largest eigenvalue from below. */
static double largest_mode(sb_system *sys, size_t dof, double *mode)
{
    double *y = malloc(sizeof(double) * dof), *x = malloc(sizeof(double) * dof),
           *f = malloc(sizeof(double) * dof);
    double lambda = 0.0;
    if (!y || !x || !f)
        goto done;
    const double *m = sb_system_mass_per_dof(sys);
    const unsigned char *fixed = sb_system_fixed(sys);
    const size_t d = (size_t)sb_system_dim(sys);
    for (size_t i = 0; i < dof; ++i)
        y[i] = fixed[i / d] ? 0.0 : 1.0 + 0.37 * sin(1.0 + (double)i);
    for (int it = 0; it < 500; ++it) {
        double norm = 0.0;
        for (size_t i = 0; i < dof; ++i)
            norm += y[i] * y[i];
        norm = sqrt(norm);
        if (norm == 0.0)
            break;
        for (size_t i = 0; i < dof; ++i)
            x[i] = fixed[i / d] ? 0.0 : y[i] / norm / sqrt(m[i]);
        sb_system_stiffness_times(sys, sb_system_positions(sys), x, f);
        /* y <- M^-1/2 K M^-1/2 u with u = y / |y| (so u_i = x_i sqrt(m_i));
         * the Rayleigh quotient u . y estimates the eigenvalue */
        double rayleigh = 0.0;
        for (size_t i = 0; i < dof; ++i) {
            if (fixed[i / d]) {
                y[i] = 0.0;
                continue;
            }
            const double u = x[i] * sqrt(m[i]);
            y[i] = -f[i] / sqrt(m[i]);
            rayleigh += u * y[i];
        }
        lambda = rayleigh;
    }
    /* the mode in x: u = M^-1/2 y / |y| (zero on pinned coordinates) */
    double norm = 0.0;
    for (size_t i = 0; mode && y && i < dof; ++i)
        norm += y[i] * y[i];
    for (size_t i = 0; mode && y && i < dof; ++i)
        mode[i] = norm > 0.0 && !fixed[i / d] ? y[i] / sqrt(norm) / sqrt(m[i]) : 0.0;
done:
    free(y);
    free(x);
    free(f);
    return lambda;
}

/* ---- the damped linearisation ------------------------------------------
 * At the initial state (x0, v0 = 0) the forces are linearised as
 *     F(x0 + dx, dv) = F(x0, 0) - K dx - C dv,  K = -dF/dx, C = -dF/dv,
 * so the free coordinates obey x'' = -K' x - C' x' with K' = M^-1 K and
 * C' = M^-1 C: y = (x, v), y' = A y, A = [[0, I], [-K', -C']]. K' comes
 * from the system's exact stiffness product (no definiteness clamp), C'
 * from accelerations at velocity e_j minus at rest: the forces are linear
 * in v (spring damping along each link at x0, drag), so that is exact. */

static void product_k(sb_system *sys, const double *x0, const double *e, double *out, double *work)
{
    const double *m = sb_system_mass_per_dof(sys);
    sb_system_stiffness_times(sys, x0, e, work); /* (dF/dx) e = -K e */
    for (size_t i = 0; i < sb_system_dof(sys); ++i)
        out[i] = -work[i] / m[i];
}

static void product_c(sb_system *sys, const double *x0, const double *e, const double *a_rest, double *out)
{
    sb_system_accel(sys, x0, e, 0.0, out); /* a(x0, e) = a(x0, 0) - C' e */
    for (size_t i = 0; i < sb_system_dof(sys); ++i)
        out[i] = a_rest[i] - out[i];
}

/* An axis the motion never leaves: every particle starts at the same
 * coordinate on it at rest, gravity has no component along it and no
 * collider stands in the way. The reflection about that plane maps the
 * scene onto itself, so the motion stays in the plane and the modes along
 * the axis are never excited — the transverse, undamped swing of a spring
 * that moves only along its line. Those coordinates are left out. */
int sb_scene_axis_is_flat(const sb_scene *s, int d)
{
    if (s->collider_count > 0 || s->gravity[d] != 0.0 || s->particle_count == 0)
        return 0;
    for (size_t i = 0; i < s->particle_count; ++i)
        if (s->particles[i].x[d] != s->particles[0].x[d] || s->particles[i].v[d] != 0.0)
            return 0;
    return 1;
}

void sb_linear_rates_free(sb_linear_rates *r)
{
    free(r->k);
    free(r->c);
    r->k = r->c = NULL;
    r->n = 0;
}

int sb_linear_rates_modal(double omega, double damping, sb_linear_rates *r)
{
    memset(r, 0, sizeof *r);
    r->k = malloc(sizeof(double));
    r->c = malloc(sizeof(double));
    if (!r->k || !r->c) {
        sb_linear_rates_free(r);
        return -1;
    }
    r->n = 1;
    r->k[0] = omega * omega;
    r->c[0] = damping;
    r->omega_max = omega;
    r->modal_damping = damping;
    if (omega == 0.0)
        r->decay_max = damping;
    return 0;
}

int sb_linear_rates_of(const sb_scene *scene, sb_linear_rates *rates, char *err, size_t err_size)
{
    memset(rates, 0, sizeof *rates);
    for (size_t i = 0; i < scene->particle_count; ++i)
        if (!scene->particles[i].fixed && scene->drag > 0.0)
            rates->decay_max = fmax(rates->decay_max, scene->drag / scene->particles[i].mass);
    sb_system *sys = sb_system_create(scene, err, err_size);
    if (!sys)
        return -1;
    sb_system_set_clamp_compressed(sys, 0); /* the exact Jacobian */
    const size_t dof = sb_system_dof(sys), d = (size_t)sb_system_dim(sys);
    const unsigned char *fixed = sb_system_fixed(sys);
    size_t *free_index = malloc(sizeof(size_t) * (dof + 1)), nf = 0;
    double *x0 = malloc(sizeof(double) * (dof + 1)), *e = calloc(dof + 1, sizeof(double)),
           *out = malloc(sizeof(double) * (dof + 1)), *work = malloc(sizeof(double) * (dof + 1)),
           *a_rest = malloc(sizeof(double) * (dof + 1)), *zero = calloc(dof + 1, sizeof(double)),
           *mode = calloc(dof + 1, sizeof(double));
    int rc = free_index && x0 && e && out && work && a_rest && zero && mode ? 0 : -1;
    if (rc != 0)
        snprintf(err, err_size, "out of memory for the linearisation of %zu coordinates", dof);
    int flat[3] = {0, 0, 0};
    for (int axis = 0; axis < (int)d; ++axis)
        flat[axis] = sb_scene_axis_is_flat(scene, axis);
    for (size_t i = 0; rc == 0 && i < dof; ++i) {
        x0[i] = sb_system_positions(sys)[i];
        if (!fixed[i / d] && !flat[i % d])
            free_index[nf++] = i;
    }
    if (rc == 0) {
        sb_system_accel(sys, x0, zero, 0.0, a_rest);
        const double lambda = scene->spring_count ? largest_mode(sys, dof, mode) : 0.0;
        rates->omega_max = lambda > 0.0 ? sqrt(lambda) : 0.0;
        /* the top mode's damping: u . C' u in the mass inner product, u the mode (u.Mu = 1) */
        if (rates->omega_max > 0.0) {
            product_c(sys, x0, mode, a_rest, out);
            const double *m = sb_system_mass_per_dof(sys);
            for (size_t i = 0; i < dof; ++i)
                rates->modal_damping += m[i] * mode[i] * out[i];
        } else {
            rates->modal_damping = rates->decay_max;
        }
    }
    if (rc == 0 && nf > 0 && nf <= SB_THEORY_FULL_MAX) {
        /* the whole linearisation, column by column */
        rates->n = nf;
        rates->k = malloc(sizeof(double) * nf * nf);
        rates->c = malloc(sizeof(double) * nf * nf);
        if (!rates->k || !rates->c) {
            rc = -1;
            snprintf(err, err_size, "out of memory for the linearisation of %zu coordinates", nf);
        }
        for (size_t col = 0; rc == 0 && col < nf; ++col) {
            e[free_index[col]] = 1.0;
            product_k(sys, x0, e, out, work);
            for (size_t row = 0; row < nf; ++row)
                rates->k[row * nf + col] = out[free_index[row]];
            product_c(sys, x0, e, a_rest, out);
            for (size_t row = 0; row < nf; ++row)
                rates->c[row * nf + col] = out[free_index[row]];
            e[free_index[col]] = 0.0;
        }
    } else if (rc == 0 && nf > 0) {
        /* too many coordinates for a dense eigensolve at every bisection
         * step: the top mode, x'' = -w^2 x - c x' with its Rayleigh damping */
        const double omega = rates->omega_max, damping = rates->modal_damping;
        const double decay = rates->decay_max;
        rc = sb_linear_rates_modal(omega, damping, rates);
        rates->decay_max = decay;
        if (rc != 0)
            snprintf(err, err_size, "out of memory");
    }
    if (rc != 0)
        sb_linear_rates_free(rates);
    free(free_index), free(x0), free(e), free(out), free(work), free(a_rest), free(zero), free(mode);
    sb_system_destroy(sys);
    return rc;
}

static int is(const char *method, const char *const *names)
{
    for (; *names; ++names)
        if (strcmp(method, *names) == 0)
            return 1;
    return 0;
}

/* What an engine's method integrates with, as the core stepper it matches
 * to round-off (each adapter's tests hold it): the stepper of its springs,
 * and of its drag where the engine takes that otherwise (MuJoCo's joint
 * damping is implicit in its Euler). Only these get a theory; NULL: none. */
typedef struct engine_equivalent {
    const char *engine, *method; /* engine "*": any but the core */
    const char *springs, *drag;
} engine_equivalent;

static const engine_equivalent equivalents[] = {
    /* native springs with no stepper of the core's (soft joints, Bullet's
     * axis springs): drag is still a force stepped by symplectic Euler */
    {"ode", "dball", NULL, "symplectic_euler"},
    {"bullet", "spring6dof", NULL, "symplectic_euler"},
    {"box2d", "distance_joint", NULL, "symplectic_euler"},
    {"chipmunk", "forces", "symplectic_euler_x_first", "symplectic_euler_x_first"},
    /* the damped spring decays damping exactly: no core stepper when damped */
    {"chipmunk", "damped_spring", NULL, "symplectic_euler_x_first"},
    {"mujoco", "euler", "symplectic_euler", "implicit_euler"},
    {"mujoco", "implicit", "symplectic_euler", "implicit_euler"},
    {"mujoco", "rk4", "rk4", "rk4"},
    {"mujoco", "euler_forces", "symplectic_euler", "symplectic_euler"},
    {"mujoco", "implicit_forces", "symplectic_euler", "symplectic_euler"},
    {"mujoco", "rk4_forces", "rk4", "rk4"},
    {"simbody", "explicit_euler", "euler", "euler"},
    {"simbody", "semi_explicit_euler", "symplectic_euler", "symplectic_euler"},
    {"simbody", "rk2", "trapezoid", "trapezoid"},
    /* Bullet, ODE and Box2D integrate the adapter's forces with symplectic Euler */
    {"*", "forces", "symplectic_euler", "symplectic_euler"},
};

/* The core stepper an engine's method stands for (springs or drag), or NULL. */
static const char *core_equivalent(const char *engine, const char *method, int drag)
{
    if (strcmp(engine, "core") == 0)
        return method;
    for (size_t k = 0; k < sizeof equivalents / sizeof equivalents[0]; ++k) {
        const engine_equivalent *e = &equivalents[k];
        if ((strcmp(e->engine, engine) == 0 || strcmp(e->engine, "*") == 0) && strcmp(e->method, method) == 0)
            return drag ? e->drag : e->springs;
    }
    return NULL;
}

/* ---- a stepper's one-step map on the linearisation ----------------------
 * A linear step maps y = (x, v) to G(h) y; the method is stable at h when
 * the spectral radius of G(h) is at most 1. G is found by taking one step
 * of the core's own stepper (the same code a run uses) from each basis
 * vector, on the dynamics a = -K' x - C' v. */

typedef struct linear_dynamics {
    const double *k, *c;
    size_t n;
} linear_dynamics;

static void linear_accel(const void *context, const double *x, const double *v, double t, double *a)
{
    (void)t;
    const linear_dynamics *L = context;
    for (size_t i = 0; i < L->n; ++i) {
        double s = 0.0;
        for (size_t j = 0; j < L->n; ++j)
            s -= L->k[i * L->n + j] * x[j] + L->c[i * L->n + j] * v[j];
        a[i] = s;
    }
}

/* 1 stable, 0 not, -1 out of memory or no convergence. tol: how far
 * above 1 a computed radius may be and still count as 1 — a free
 * coordinate's eigenvalue 1 is defective (x moves by h v each step), and a
 * solver returns such a pair as 1 +- sqrt(eps |G|); a real crossing of 1
 * grows faster than that, so the limit moves by far less than tol. */
static int stable_at(const double *k, const double *c, size_t n, const sb_stepper_info *st, double h, double tol)
{
    const size_t N = 2 * n;
    double *g = malloc(sizeof(double) * N * N), *y = malloc(sizeof(double) * N),
           *scratch = malloc(sizeof(double) * (st->scratch_vectors + 1) * n);
    int rc = g && y && scratch ? 0 : -1;
    const linear_dynamics L = {k, c, n};
    sb_dynamics dyn;
    memset(&dyn, 0, sizeof dyn);
    dyn.dof = n;
    dyn.context = &L;
    dyn.accel = linear_accel;
    for (size_t col = 0; rc == 0 && col < N; ++col) {
        memset(y, 0, sizeof(double) * N);
        y[col] = 1.0;
        st->step(&dyn, y, y + n, 0.0, h, scratch);
        for (size_t row = 0; row < N; ++row)
            g[row * N + col] = y[row];
    }
    double radius = 0.0;
    if (rc == 0 && sb_spectral_radius(g, N, &radius) != 0)
        rc = -1;
    free(g), free(y), free(scratch);
    return rc < 0 ? -1 : radius <= 1.0 + tol;
}

/* The largest stable h from h_start (stable, or the method is never
 * stable: 0): doubled while stable, then bisected to 1e-9 relative; above
 * h_max it counts as unbounded (INFINITY). -1 on a solver failure. */
static double largest_stable(const double *k, const double *c, size_t n, const sb_stepper_info *st, double h_start,
                             double h_max, double tol)
{
    int ok = stable_at(k, c, n, st, h_start, tol);
    if (ok <= 0)
        return ok < 0 ? -1.0 : 0.0;
    double lo = h_start, hi = 2.0 * h_start;
    while ((ok = stable_at(k, c, n, st, hi, tol)) == 1) {
        lo = hi;
        hi *= 2.0;
        if (lo > h_max)
            return INFINITY;
    }
    if (ok < 0)
        return -1.0;
    while (hi - lo > 1e-9 * lo) {
        const double mid = 0.5 * (lo + hi);
        ok = stable_at(k, c, n, st, mid, tol);
        if (ok < 0)
            return -1.0;
        *(ok ? &lo : &hi) = mid;
    }
    return lo;
}

/* Runge-Kutta methods have G(h) = R(hA): stable when |R(h lambda)| <= 1
 * for every eigenvalue lambda of A. Each pair lambda = -a +- i b is the
 * mode x'' = -(a^2 + b^2) x - 2a x', searched on its own from a start small
 * enough for its damping ratio; a mode with no damping starts at
 * h |lambda| = 0.01, where a weakly unstable method (midpoint:
 * |R|^2 = 1 + (h w)^4 / 4) already shows it grows: such a method has no limit. */
static double runge_kutta_limit(const sb_linear_rates *r, const sb_stepper_info *st, double rate, int *never)
{
    const size_t n = r->n, N = 2 * n;
    double *a = calloc(N * N, sizeof(double)), *re = malloc(sizeof(double) * N), *im = malloc(sizeof(double) * N);
    double limit = INFINITY;
    *never = 0;
    if (!a || !re || !im)
        limit = -1.0;
    for (size_t i = 0; limit >= 0.0 && i < n; ++i) {
        a[i * N + n + i] = 1.0;
        for (size_t j = 0; j < n; ++j) {
            a[(n + i) * N + j] = -r->k[i * n + j];
            a[(n + i) * N + n + j] = -r->c[i * n + j];
        }
    }
    if (limit >= 0.0 && sb_eigenvalues(a, N, re, im) != 0)
        limit = -1.0;
    for (size_t e = 0; limit >= 0.0 && e < N; ++e) {
        const double size = hypot(re[e], im[e]);
        /* the conjugate's twin, or a neutral (free) motion: a zero
         * eigenvalue that is defective (a free coordinate: x grows with
         * t v0) comes out of the solver as about sqrt(eps) of the scale */
        if (im[e] < 0.0 || size <= 1e-6 * rate)
            continue;
        const double alpha = -re[e], zeta = alpha / size;
        const double w2 = size * size, c = 2.0 * alpha;
        const double start = (zeta <= 1e-9 ? 1e-2 : 0.1 * fmin(zeta, 1e-2)) / size;
        const double h = largest_stable(&w2, &c, 1, st, start, 1e6 / size, 1e-12);
        if (h < 0.0)
            limit = -1.0;
        else if (h == 0.0)
            *never = 1;
        else
            limit = fmin(limit, h);
    }
    free(a), free(re), free(im);
    return limit;
}

/* The fastest rate of the linearisation, 1/s: sqrt of K's largest row sum
 * plus C's (Gershgorin bounds on |lambda|), for where searches start. */
static double fastest_rate(const sb_linear_rates *r)
{
    double k = 0.0, c = 0.0;
    for (size_t i = 0; i < r->n; ++i) {
        double sk = 0.0, sc = 0.0;
        for (size_t j = 0; j < r->n; ++j)
            sk += fabs(r->k[i * r->n + j]), sc += fabs(r->c[i * r->n + j]);
        k = fmax(k, sk), c = fmax(c, sc);
    }
    return sqrt(k) + c;
}

sb_stability_theory sb_stability_theory_for(const char *engine, const char *method, const sb_linear_rates *r)
{
    static const char *const implicit[] = {"implicit_euler", "implicit_euler_1step", "implicit_midpoint", "bdf2", NULL};
    static const char *const runge_kutta[] = {"euler", "midpoint", "trapezoid", "rk4", NULL};
    sb_stability_theory t = {SB_THEORY_NONE, 0.0, ""};
    const char *as = core_equivalent(engine, method, r->omega_max <= 0.0);
    if (!as)
        return t;
    char suffix[80] = "";
    if (strcmp(engine, "core") != 0)
        snprintf(suffix, sizeof suffix, " (as core %s)", as);
    if (is(as, implicit)) {
        t.kind = SB_THEORY_UNCONDITIONAL;
        snprintf(t.basis, sizeof t.basis, "A-stable: no limit%s", suffix);
        return t;
    }
    const sb_stepper_info *st = sb_stepper_find(as);
    const double rate = r->n ? fastest_rate(r) : 0.0;
    if (!st || !st->step || rate <= 0.0)
        return t;
    char model[112];
    if (r->n == 1 && r->omega_max > 0.0)
        snprintf(model, sizeof model, "top mode: omega %.4g rad/s, damping %.3g 1/s", r->omega_max, r->modal_damping);
    else if (r->n == 1)
        snprintf(model, sizeof model, "decay c/m = %.4g 1/s", r->modal_damping);
    else
        snprintf(model, sizeof model, "damped linearisation, %zu coordinates (omega_max %.4g rad/s)", r->n,
                 r->omega_max);
    int never = 0;
    const double h = is(as, runge_kutta) ? runge_kutta_limit(r, st, rate, &never)
                                         : largest_stable(r->k, r->c, r->n, st, 1e-3 / rate, 1e6 / rate, 1e-6);
    if (h < 0.0) {
        snprintf(t.basis, sizeof t.basis, "the eigensolver did not converge on the %s", model);
    } else if (never || h == 0.0) {
        t.kind = SB_THEORY_NEVER;
        snprintf(t.basis, sizeof t.basis, "|R| > 1 at every h on an undamped mode: %s%s", model, suffix);
    } else if (isinf(h)) {
        t.kind = SB_THEORY_UNCONDITIONAL;
        snprintf(t.basis, sizeof t.basis, "stable at every h tried: %s%s", model, suffix);
    } else {
        t.kind = SB_THEORY_LIMIT;
        t.limit_dt = h;
        snprintf(t.basis, sizeof t.basis, "spectral radius of the one-step map <= 1: %s%s", model, suffix);
    }
    return t;
}
