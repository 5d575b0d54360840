/* stepbench — forces and their analytic Jacobians.
 *
 * Each force adds into an acceleration (or force) array and has its
 * Jacobians dF/dx and dF/dv in closed form, for the implicit steppers.
 * Matrices are dim x dim, row-major, in the caller's arrays.
 */
#ifndef STEPBENCH_FORCES_H
#define STEPBENCH_FORCES_H

#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Force on particle a of a spring (on b it is the negation); xa, xb, va, vb
/// and the result are dim-long.
void sb_spring_force(const sb_spring *spring, int dim, const double *xa, const double *xb,
                     const double *va, const double *vb, double *force_a);

/// Jacobians of the force on a: dFa/dxa (= -dFa/dxb) into dfdx and
/// dFa/dva (= -dFa/dvb) into dfdv, each dim x dim row-major.
/// dfdx includes the (non-symmetric) derivative of the damping term.
void sb_spring_jacobian(const sb_spring *spring, int dim, const double *xa, const double *xb,
                        const double *va, const double *vb, double *dfdx, double *dfdv);

/// Potential energy stored in a spring, k (|d| - rest)^2 / 2.
double sb_spring_energy(const sb_spring *spring, int dim, const double *xa, const double *xb);

#ifdef __cplusplus
}
#endif

#endif
