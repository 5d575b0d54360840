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

/// The blocks the implicit steppers' symmetric matrix is built from:
/// stiffness Ks = -k (P + t Q) with t = 1 - rest/l, and Dv = dFa/dva = -c P.
/// The damping term's dFa/dxa (not symmetric) is left out. With
/// clamp_compressed, t is clamped at 0 when the spring is shorter than its
/// rest length, so -Ks is positive semi-definite and M - h^2 Ks - h Dv is
/// positive definite (otherwise compression makes it indefinite for
/// large h^2 k). Returns 1 when the clamp changed the block.
int sb_spring_implicit_blocks(const sb_spring *spring, int dim, const double *xa, const double *xb,
                              int clamp_compressed, double *ks, double *dv);

/// Potential energy stored in a spring, k (|d| - rest)^2 / 2.
double sb_spring_energy(const sb_spring *spring, int dim, const double *xa, const double *xb);

#ifdef __cplusplus
}
#endif

#endif
