/* The one table that maps stepper names to their functions. */
#include <string.h>

#include "stepbench/implicit.h"
#include "steppers_explicit.h"

static const sb_stepper_info steppers[] = {
    {"euler", 1, "forward Euler: x += h v, v += h a (explicit, order 1)", 1, sb_step_euler, NULL},
    {"midpoint", 2, "explicit midpoint: slope at X + h/2 f(X) (order 2)", 3, sb_step_midpoint, NULL},
    {"trapezoid", 2, "explicit trapezoid (Heun): mean of slopes at both ends (order 2)", 4,
     sb_step_trapezoid, NULL},
    {"rk4", 4, "classical Runge-Kutta, four slopes (order 4)", 5, sb_step_rk4, NULL},
    {"symplectic_euler", 1, "symplectic Euler: v += h a, then x += h v (order 1)", 1,
     sb_step_symplectic_euler, NULL},
    {"symplectic_euler_x_first", 1, "symplectic Euler, positions first: x += h v, then v += h a(x) (order 1)", 1,
     sb_step_symplectic_euler_x_first, NULL},
    {"verlet", 2, "velocity Verlet: x += h v + h^2 a/2, v += h (a0 + a1)/2 (order 2)", 3,
     sb_step_verlet, NULL},
    {"implicit_euler", 1, "backward Euler, Newton until the relative residual is below tol (order 1)", 0,
     NULL, sb_step_implicit_euler},
    {"implicit_euler_1step", 1, "Baraff-Witkin: backward Euler linearised, one solve per step (order 1)", 0,
     NULL, sb_step_implicit_euler_1step},
    {"implicit_midpoint", 2, "implicit midpoint (Gauss-Legendre, A-stable, symplectic), Newton (order 2)", 0,
     NULL, sb_step_implicit_midpoint},
    {"bdf2", 2, "BDF2 (3x1 - 4x0 + x-1 = 2h v1), Newton, backward-Euler start (order 2, L-stable)", 0,
     NULL, sb_step_bdf2},
};

size_t sb_stepper_count(void) { return sizeof steppers / sizeof steppers[0]; }

const sb_stepper_info *sb_stepper_at(size_t index)
{
    return index < sb_stepper_count() ? &steppers[index] : NULL;
}

const sb_stepper_info *sb_stepper_find(const char *name)
{
    for (size_t i = 0; i < sb_stepper_count(); ++i)
        if (strcmp(steppers[i].name, name) == 0)
            return &steppers[i];
    return NULL;
}
