/* The one table that maps stepper names to their functions. */
#include <string.h>

#include "steppers_explicit.h"

static const sb_stepper_info steppers[] = {
    {"euler", 1, "forward Euler: x += h v, v += h a (explicit, order 1)", 1, sb_step_euler},
    {"midpoint", 2, "explicit midpoint: slope at X + h/2 f(X) (order 2)", 3, sb_step_midpoint},
    {"trapezoid", 2, "explicit trapezoid (Heun): mean of slopes at both ends (order 2)", 4,
     sb_step_trapezoid},
    {"rk4", 4, "classical Runge-Kutta, four slopes (order 4)", 5, sb_step_rk4},
    {"symplectic_euler", 1, "symplectic Euler: v += h a, then x += h v (order 1)", 1,
     sb_step_symplectic_euler},
    {"verlet", 2, "velocity Verlet: x += h v + h^2 a/2, v += h (a0 + a1)/2 (order 2)", 3,
     sb_step_verlet},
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
