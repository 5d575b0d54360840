/* stepbench — implicit steppers: backward Euler by Newton, the one-step
 * linearised method (Baraff–Witkin), implicit midpoint and BDF2.
 *
 * They solve for the velocity change dv of a step with Newton's method,
 * each iteration a symmetric positive definite system
 *     (M - ck dF/dx - cd dF/dv) delta = -r
 * solved by a pluggable sb_linear_solver (the core's PCG, or Eigen's).
 */
#ifndef STEPBENCH_IMPLICIT_H
#define STEPBENCH_IMPLICIT_H

#include <stddef.h>

#include "stepbench/block_matrix.h"
#include "stepbench/stepper.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_implicit_options {
    double tol;                 ///< Newton: relative residual to reach; default 1e-10
    int max_newton;             ///< Newton iterations per step; default 50
    double cg_tol;              ///< linear solves: relative residual; default tol / 10
    int max_cg;                 ///< linear-solve iterations; default 10 * dof (at least 100)
    int fail_on_nonconvergence; ///< default 1: a step that does not converge is an error
    sb_linear_solver solver;    ///< default: the core's PCG
} sb_implicit_options;

sb_implicit_options sb_implicit_options_default(void);

typedef struct sb_implicit_counters {
    unsigned long long newton_iters;       ///< Newton iterations (linear solves) in all
    unsigned long long cg_iters;           ///< linear-solver iterations in all
    unsigned long long max_cg_iters_per_solve;
    unsigned long long nonconverged_steps; ///< steps that ended above the tolerance
    unsigned long long clamped_springs;    ///< spring blocks the definiteness fix changed
    unsigned long long newton_stalls;      ///< Newton ended stalled: update < 1e-8, residual not halving
} sb_implicit_counters;

typedef struct sb_implicit_state sb_implicit_state;

/// Workspace for a system of this shape; NULL when out of memory.
sb_implicit_state *sb_implicit_create(const sb_dynamics *dynamics, const sb_implicit_options *options);
void sb_implicit_destroy(sb_implicit_state *state);
const sb_implicit_counters *sb_implicit_get_counters(const sb_implicit_state *state);
/// The message of the last failed step.
const char *sb_implicit_last_error(const sb_implicit_state *state);

/* The steppers (sb_implicit_step_fn, stepper.h): advance (x, v) by h;
 * 0 on success, else the state is unchanged and sb_implicit_last_error()
 * says why. */
int sb_step_implicit_euler(const sb_dynamics *, double *x, double *v, double t, double h,
                           sb_implicit_state *);
int sb_step_implicit_euler_1step(const sb_dynamics *, double *x, double *v, double t, double h,
                                 sb_implicit_state *);
int sb_step_implicit_midpoint(const sb_dynamics *, double *x, double *v, double t, double h,
                              sb_implicit_state *);
int sb_step_bdf2(const sb_dynamics *, double *x, double *v, double t, double h, sb_implicit_state *);

#ifdef __cplusplus
}
#endif

#endif
