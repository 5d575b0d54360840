/* The linear stability limit a stability case is compared with (DESIGN.md
 * §2, §6): the scene's damped linearisation at its initial state and the
 * stepper's own one-step map on it. */
#pragma once

#include <stddef.h>

#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Coordinates up to which the whole linearisation is used; above, its top mode.
#define SB_THEORY_FULL_MAX 64

/// The scene linearised at its initial state: x'' = -K' x - C' x' over the
/// free coordinates, K' = M^-1 K (K = -dF/dx), C' = M^-1 C (C = -dF/dv).
typedef struct sb_linear_rates {
    double omega_max;      ///< sqrt of the largest eigenvalue of K', rad/s (0: no springs)
    double decay_max;      ///< largest drag rate c / m over the free particles, 1/s
    double modal_damping;  ///< the top mode's damping u.C'u (u its mass-normalised mode), 1/s; decay_max without springs
    size_t n;              ///< coordinates of k and c: the free ones (<= SB_THEORY_FULL_MAX), or 1 (the top mode alone)
    double *k, *c;         ///< n x n row-major K' and C' (owned; sb_linear_rates_free)
} sb_linear_rates;

typedef struct sb_stability_theory {
    int kind;          ///< SB_THEORY_*
    double limit_dt;   ///< s, when kind is SB_THEORY_LIMIT
    char basis[160];   ///< the formula used, e.g. "2/omega_max, omega_max = 10 rad/s"
} sb_stability_theory;

enum { SB_THEORY_NONE = 0, SB_THEORY_LIMIT = 1, SB_THEORY_UNCONDITIONAL = 2, SB_THEORY_NEVER = 3 };

/// 1 when the motion never leaves the plane x[axis] = const: every particle
/// starts on it at rest, gravity has no component along the axis and there
/// are no colliders (the reflection about the plane maps the scene onto itself).
int sb_scene_axis_is_flat(const sb_scene *scene, int axis);

/// The scene's linearisation; 0 on success, -1 with a message in err.
/// Free it with sb_linear_rates_free.
int sb_linear_rates_of(const sb_scene *scene, sb_linear_rates *rates, char *err, size_t err_size);
/// One mode x'' = -omega^2 x - damping x' (omega 0: a decay at rate damping).
int sb_linear_rates_modal(double omega, double damping, sb_linear_rates *rates);
void sb_linear_rates_free(sb_linear_rates *rates);

/// The theory for engine/method on the linearisation: implicit steppers
/// are A-stable; an explicit one is stable at h when its one-step map's
/// spectral radius is at most 1 (Runge-Kutta methods: |R(h lambda)| <= 1
/// for every eigenvalue of A, which tells a weakly unstable method from a
/// stable one). An engine method has the theory of the core stepper it
/// integrates with (a table; none when no core stepper matches).
sb_stability_theory sb_stability_theory_for(const char *engine, const char *method, const sb_linear_rates *rates);

#ifdef __cplusplus
}
#endif
