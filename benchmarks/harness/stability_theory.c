#include "stability_theory.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/system.h"

/* The fastest mode of the linearised spring network: the largest
 * eigenvalue of M^-1 K, K = -dF/dx at the initial positions. M^-1 K is
 * similar to the symmetric M^-1/2 K M^-1/2, so power iteration on
 * y = M^-1/2 x converges to its largest-magnitude eigenvalue; pinned
 * coordinates are zero (the system's mass-per-dof rows there are unused).
 * 500 iterations from a deterministic start put the estimate well inside
 * the 1 % the stability search resolves for the scenes here; power
 * iteration approaches the largest eigenvalue from below. */
static double largest_mode(sb_system *sys, size_t dof)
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
done:
    free(y);
    free(x);
    free(f);
    return lambda;
}

int sb_linear_rates_of(const sb_scene *scene, sb_linear_rates *rates, char *err, size_t err_size)
{
    memset(rates, 0, sizeof *rates);
    for (size_t i = 0; i < scene->particle_count; ++i)
        if (!scene->particles[i].fixed && scene->drag > 0.0)
            rates->decay_max = fmax(rates->decay_max, scene->drag / scene->particles[i].mass);
    if (scene->spring_count == 0)
        return 0;
    sb_system *sys = sb_system_create(scene, err, err_size);
    if (!sys)
        return -1;
    const double lambda = largest_mode(sys, sb_system_dof(sys));
    rates->omega_max = lambda > 0.0 ? sqrt(lambda) : 0.0;
    sb_system_destroy(sys);
    return 0;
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

sb_stability_theory sb_stability_theory_for(const char *engine, const char *method, const sb_linear_rates *r)
{
    static const char *const implicit[] = {"implicit_euler", "implicit_euler_1step", "implicit_midpoint", "bdf2", NULL};
    static const char *const euler_like[] = {"euler", "midpoint", "trapezoid", NULL};
    static const char *const symplectic[] = {"symplectic_euler", "symplectic_euler_x_first", "verlet", NULL};
    sb_stability_theory t = {SB_THEORY_NONE, 0.0, ""};
    const char *as = core_equivalent(engine, method, r->omega_max <= 0.0);
    if (!as)
        return t;
    const char *named = strcmp(engine, "core") == 0 ? "" : " (as core ";
    char suffix[80] = "";
    if (*named)
        snprintf(suffix, sizeof suffix, "%s%s)", named, as);
    if (is(as, implicit)) {
        t.kind = SB_THEORY_UNCONDITIONAL;
        snprintf(t.basis, sizeof t.basis, "A-stable: no limit%s", suffix);
    } else if (r->omega_max > 0.0) {
        const double w = r->omega_max;
        if (is(as, euler_like)) {
            t.kind = SB_THEORY_NEVER;
            snprintf(t.basis, sizeof t.basis, "|R(i h omega)| > 1 for every h without damping (omega_max = %.4g rad/s)%s",
                     w, suffix);
        } else if (is(as, symplectic)) {
            t.kind = SB_THEORY_LIMIT;
            t.limit_dt = 2.0 / w;
            snprintf(t.basis, sizeof t.basis, "2/omega_max, omega_max = %.4g rad/s (undamped)%s", w, suffix);
        } else if (strcmp(as, "rk4") == 0) {
            t.kind = SB_THEORY_LIMIT;
            t.limit_dt = 2.0 * sqrt(2.0) / w;
            snprintf(t.basis, sizeof t.basis, "2 sqrt(2)/omega_max, omega_max = %.4g rad/s (undamped)%s", w, suffix);
        }
    } else if (r->decay_max > 0.0) {
        const double k = r->decay_max;
        if (strcmp(as, "rk4") == 0) {
            t.kind = SB_THEORY_LIMIT;
            t.limit_dt = 2.7853 / k;
            snprintf(t.basis, sizeof t.basis, "2.7853/k, k = c/m = %.4g 1/s%s", k, suffix);
        } else if (is(as, euler_like) || is(as, symplectic)) {
            t.kind = SB_THEORY_LIMIT;
            t.limit_dt = 2.0 / k;
            snprintf(t.basis, sizeof t.basis, "2/k, k = c/m = %.4g 1/s%s", k, suffix);
        }
    }
    return t;
}
