/* Elliptic integrals and Jacobi functions by the arithmetic-geometric mean.
 *
 * K(m): Gauss's AGM. With a0 = 1, b0 = sqrt(1 - m), a_{n+1} = (a_n + b_n)/2,
 * b_{n+1} = sqrt(a_n b_n), both converge quadratically to AGM(1, sqrt(1-m))
 * and K(m) = pi / (2 AGM) (A&S 17.6.1).
 *
 * F(phi | m): Carlson's symmetric form, F = sin(phi) RF(cos^2, 1 - m sin^2, 1)
 * for |phi| <= pi/2 (DLMF 19.25.5), RF by Carlson's duplication (DLMF 19.36.1:
 * each step quarters the spread of its arguments; stop when it is below
 * (3 eps)^(1/6) and finish with the fifth-order series). Outside, reduce by
 * F(phi + n pi) = F(phi) + 2 n K.
 *
 * sn, cn, dn: the descending Landen transformation (A&S 16.4). Run the AGM
 * keeping c_n = (a_{n-1} - b_{n-1}) / 2 until c_N is below round-off, set
 * phi_N = 2^N a_N u, and come back down with
 *   phi_{n-1} = (phi_n + asin(c_n sin(phi_n) / a_n)) / 2;
 * then am u = phi_0, sn = sin phi_0, cn = cos phi_0 and dn = sqrt(1 - m + m cn^2)
 * (A&S's cn / cos(phi_1 - phi_0) is 0/0 where cn vanishes at m near 1, which
 * is where a body spun near its intermediate axis lives).
 */
#include "stepbench/elliptic.h"

#include <float.h>
#include <math.h>

#include "../pi.h"

#define AGM_STEPS 40  /* quadratic convergence: 6 steps reach 1e-16 unless m is within 1e-300 of 1 */

double sb_elliptic_k(double m)
{
    if (m >= 1.0)
        return INFINITY;
    double a = 1.0, b = sqrt(1.0 - m);
    for (int n = 0; n < AGM_STEPS && fabs(a - b) > DBL_EPSILON * a; ++n) {
        double an = 0.5 * (a + b);
        b = sqrt(a * b);
        a = an;
    }
    return SB_PI / (a + b);  /* pi / (2 AGM), AGM ~ (a + b)/2 */
}

/* Carlson's RF(x, y, z) for x, y, z >= 0, at most one of them zero. */
static double carlson_rf(double x, double y, double z)
{
    const double tolerance = 0.0025;  /* (3 eps)^(1/6) rounded down: the series' error ~ tol^6 < eps */
    for (;;) {
        double mean = (x + y + z) / 3.0;
        double dx = 1.0 - x / mean, dy = 1.0 - y / mean, dz = 1.0 - z / mean;
        if (fmax(fabs(dx), fmax(fabs(dy), fabs(dz))) < tolerance) {
            double e2 = dx * dy - dz * dz, e3 = dx * dy * dz;
            return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / sqrt(mean);
        }
        double sx = sqrt(x), sy = sqrt(y), sz = sqrt(z);
        double lambda = sx * sy + sy * sz + sz * sx;
        x = 0.25 * (x + lambda);
        y = 0.25 * (y + lambda);
        z = 0.25 * (z + lambda);
    }
}

double sb_elliptic_f(double phi, double m)
{
    double turns = nearbyint(phi / SB_PI);  /* phi = turns pi + rest, |rest| <= pi/2 */
    double rest = phi - turns * SB_PI;
    double s = sin(rest), c = cos(rest);
    double f = s * carlson_rf(c * c, 1.0 - m * s * s, 1.0);
    return turns == 0.0 ? f : f + 2.0 * turns * sb_elliptic_k(m);
}

void sb_jacobi(double u, double m, double *sn, double *cn, double *dn)
{
    if (m < DBL_EPSILON) {  /* m = 0: sin, cos, 1 (the AGM would not start) */
        *sn = sin(u);
        *cn = cos(u);
        *dn = 1.0;
        return;
    }
    double a[AGM_STEPS + 1], c[AGM_STEPS + 1];
    a[0] = 1.0;
    c[0] = sqrt(m);
    double b = sqrt(1.0 - m);
    int n = 0;
    while (n < AGM_STEPS && fabs(c[n]) > DBL_EPSILON) {
        a[n + 1] = 0.5 * (a[n] + b);
        c[n + 1] = 0.5 * (a[n] - b);
        b = sqrt(a[n] * b);
        ++n;
    }
    double phi = ldexp(a[n] * u, n);
    for (; n > 0; --n)
        phi = 0.5 * (phi + asin(c[n] * sin(phi) / a[n]));
    *sn = sin(phi);
    *cn = cos(phi);
    *dn = sqrt((1.0 - m) + m * *cn * *cn);
}
