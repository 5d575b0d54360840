/* The linear stability limit a stability case is compared with (DESIGN.md
 * §2): from the scene's fastest rates, and the stepper's region on the
 * real axis (decay) or the imaginary axis (oscillation). */
#pragma once

#include <stddef.h>

#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_linear_rates {
    double omega_max;  ///< sqrt of the largest eigenvalue of M^-1 K at the initial state, rad/s (0: no springs)
    double decay_max;  ///< largest drag rate c / m over the free particles, 1/s
} sb_linear_rates;

typedef struct sb_stability_theory {
    int kind;          ///< SB_THEORY_*
    double limit_dt;   ///< s, when kind is SB_THEORY_LIMIT
    char basis[160];   ///< the formula used, e.g. "2/omega_max, omega_max = 10 rad/s"
} sb_stability_theory;

enum { SB_THEORY_NONE = 0, SB_THEORY_LIMIT = 1, SB_THEORY_UNCONDITIONAL = 2, SB_THEORY_NEVER = 3 };

/// The scene's rates; 0 on success, -1 with a message in err.
int sb_linear_rates_of(const sb_scene *scene, sb_linear_rates *rates, char *err, size_t err_size);

/// The theory for engine/method on those rates. Engines' "forces" methods
/// integrate with symplectic Euler; their joints have no stated theory.
sb_stability_theory sb_stability_theory_for(const char *engine, const char *method, const sb_linear_rates *rates);

#ifdef __cplusplus
}
#endif
