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

struct sb_block_matrix;

/// What a stepper sees of a system.
typedef struct sb_dynamics {
    size_t dof;
    const void *context;
    /// a = F(x, v, t) / m; a does not alias x or v.
    void (*accel)(const void *context, const double *x, const double *v, double t, double *a);

    /* Implicit steppers also need the mass and the force Jacobians; a
     * system that cannot provide them leaves these NULL. */
    int dim;                       ///< coordinates per particle (block size)
    const double *mass;            ///< dof-long, kg
    const unsigned char *fixed;    ///< per particle: pinned (no motion)
    size_t matrix_blocks;          ///< off-diagonal blocks assemble() writes
    /// A = M - ck dF/dx - cd dF/dv at (x, v); returns clamped-spring count.
    size_t (*assemble)(const void *context, const double *x, const double *v, double ck,
                       double cd, struct sb_block_matrix *A);
    /// out = (dF/dx) in at x.
    void (*stiffness_times)(const void *context, const double *x, const double *in, double *out);
    /// The size of the force's terms at (x, v) (2-norm over particles of
    /// the sums of their magnitudes), N: the scale of its round-off.
    double (*force_magnitude)(const void *context, const double *x, const double *v);
} sb_dynamics;

/// Advances (x, v) from t to t + h in place. scratch holds
/// scratch_vectors * dof doubles owned by the caller.
typedef void (*sb_step_fn)(const sb_dynamics *dynamics, double *x, double *v, double t,
                           double h, double *scratch);

/// An implicit stepper: advances (x, v) by h using its workspace (see
/// implicit.h); 0 on success, else the state is unchanged.
struct sb_implicit_state;
typedef int (*sb_implicit_step_fn)(const sb_dynamics *dynamics, double *x, double *v, double t,
                                   double h, struct sb_implicit_state *state);

typedef struct sb_stepper_info {
    const char *name;         ///< e.g. "rk4"
    int order;                ///< global convergence order
    const char *description;  ///< one line
    size_t scratch_vectors;   ///< dof-long scratch vectors step() needs (explicit)
    sb_step_fn step;          ///< explicit steppers; NULL for implicit ones
    sb_implicit_step_fn implicit_step; ///< implicit steppers; NULL for explicit ones
} sb_stepper_info;

size_t sb_stepper_count(void);
const sb_stepper_info *sb_stepper_at(size_t index);
/// NULL when no stepper has that name.
const sb_stepper_info *sb_stepper_find(const char *name);

#ifdef __cplusplus
}
#endif

#endif
