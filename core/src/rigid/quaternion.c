/* Quaternion arithmetic for orientations, (w, x, y, z). */
#include "stepbench/quaternion.h"

#include <math.h>

void sb_quat_mul(const double a[4], const double b[4], double out[4])
{
    out[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    out[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    out[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    out[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

/* q v q^-1 for unit q = (s, u): v + 2 s (u x v) + 2 u x (u x v). */
static void rotate(double s, const double u[3], const double v[3], double out[3])
{
    double t[3] = {2.0 * (u[1] * v[2] - u[2] * v[1]), 2.0 * (u[2] * v[0] - u[0] * v[2]),
                   2.0 * (u[0] * v[1] - u[1] * v[0])};
    double r[3] = {v[0] + s * t[0] + (u[1] * t[2] - u[2] * t[1]), v[1] + s * t[1] + (u[2] * t[0] - u[0] * t[2]),
                   v[2] + s * t[2] + (u[0] * t[1] - u[1] * t[0])};
    out[0] = r[0];
    out[1] = r[1];
    out[2] = r[2];
}

void sb_quat_rotate(const double q[4], const double v[3], double out[3])
{
    rotate(q[0], q + 1, v, out);
}

void sb_quat_rotate_inverse(const double q[4], const double v[3], double out[3])
{
    const double u[3] = {-q[1], -q[2], -q[3]};
    rotate(q[0], u, v, out);
}

void sb_quat_normalize(double q[4])
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; ++i)
        q[i] /= n;
}

/* exp(h w / 2) = (cos(a/2), sin(a/2) w/|w|) with a = h|w|; sin(a/2)/|w| by
 * its Taylor series below 1e-4 rad, where the quotient loses digits. */
void sb_quat_integrate_body(double q[4], const double w[3], double h)
{
    double speed = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    double half = 0.5 * h * speed;
    double scale = half < 1e-4 ? 0.5 * h * (1.0 - half * half / 6.0) : sin(half) / speed;
    double turn[4] = {cos(half), scale * w[0], scale * w[1], scale * w[2]}, out[4];
    sb_quat_mul(q, turn, out);
    for (int i = 0; i < 4; ++i)
        q[i] = out[i];
    sb_quat_normalize(q);
}

double sb_quat_angle_between(const double a[4], const double b[4])
{
    double dot = fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
    /* |a^-1 b| components: w = a.b, |xyz| = |a x b part|; atan2 keeps digits near 0 */
    double conj[4] = {a[0], -a[1], -a[2], -a[3]}, d[4];
    sb_quat_mul(conj, b, d);
    double vec = sqrt(d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
    return 2.0 * atan2(vec, dot);
}
