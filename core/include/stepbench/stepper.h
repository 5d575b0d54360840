/* stepbench — time steppers.
 *
 * A stepper advances a system by h through this interface alone: the state
 * X = (x, v) with `dof` coordinates each, and f(X, t) = (v, a(x, v, t)).
 * It knows nothing of particles, springs or scenes.
 */
#ifndef STEPBENCH_STEPPER_H
#define STEPBENCH_STEPPER_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// What a stepper sees of a system.
typedef struct sb_dynamics {
    size_t dof;
    const void *context;
    /// a = F(x, v, t) / m; a does not alias x or v.
    void (*accel)(const void *context, const double *x, const double *v, double t, double *a);
} sb_dynamics;

/// Advances (x, v) from t to t + h in place. scratch holds
/// scratch_vectors * dof doubles owned by the caller.
typedef void (*sb_step_fn)(const sb_dynamics *dynamics, double *x, double *v, double t,
                           double h, double *scratch);

typedef struct sb_stepper_info {
    const char *name;         ///< e.g. "rk4"
    int order;                ///< global convergence order
    const char *description;  ///< one line
    size_t scratch_vectors;   ///< dof-long scratch vectors step() needs
    sb_step_fn step;
} sb_stepper_info;

size_t sb_stepper_count(void);
const sb_stepper_info *sb_stepper_at(size_t index);
/// NULL when no stepper has that name.
const sb_stepper_info *sb_stepper_find(const char *name);

#ifdef __cplusplus
}
#endif

#endif
