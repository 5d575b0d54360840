/* stepbench harness — eigenvalues of small dense real matrices (Eigen's
 * real eigensolver behind a C interface), for the stability theory. */
#ifndef STEPBENCH_SPECTRAL_RADIUS_H
#define STEPBENCH_SPECTRAL_RADIUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// The n eigenvalues (real parts in re, imaginary in im) of the n x n
/// row-major matrix a; 0 on success, -1 when the solver did not converge.
int sb_eigenvalues(const double *a, size_t n, double *re, double *im);

/// max |eigenvalue| of the n x n row-major matrix a; 0 on success, -1 otherwise.
int sb_spectral_radius(const double *a, size_t n, double *radius);

#ifdef __cplusplus
}
#endif

#endif
