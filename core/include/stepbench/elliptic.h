/// Complete and incomplete elliptic integrals of the first kind and the
/// Jacobi elliptic functions: what the closed forms of a torque-free rigid
/// body and of a pendulum at a large amplitude are written in.
///
/// Every function takes the parameter m = k^2 (0 <= m < 1), as Abramowitz &
/// Stegun chapters 16-17 do, not the modulus k.
#ifndef STEPBENCH_ELLIPTIC_H
#define STEPBENCH_ELLIPTIC_H

#ifdef __cplusplus
extern "C" {
#endif

/// K(m) = F(pi/2 | m), the quarter period of sn; +inf at m = 1.
double sb_elliptic_k(double m);

/// F(phi | m) = integral from 0 to phi of dt / sqrt(1 - m sin^2 t), for any
/// real phi (odd, and F(phi + pi) = F(phi) + 2 K(m)).
double sb_elliptic_f(double phi, double m);

/// sn, cn and dn of u at parameter m: sn = sin(am u), cn = cos(am u),
/// dn = sqrt(1 - m sn^2). Accurate to a few ulps of 1 for |u| up to ~1e3 K.
void sb_jacobi(double u, double m, double *sn, double *cn, double *dn);

#ifdef __cplusplus
}
#endif
#endif
