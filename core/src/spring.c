/* Hookean spring with rest length and damping along the spring.
 *
 * With d = xa - xb, l = |d|, u = d / l and w = va - vb, the force on a is
 *
 *     Fa = -(k (l - L) + c (w . u)) u,          Fb = -Fa.
 *
 * Jacobians (P = u u^T projects on the spring, Q = I - P across it):
 *
 *     dFa/dxa = -k (P + (1 - L/l) Q) - (c / l) (u w^T Q + (w . u) Q)
 *     dFa/dva = -c P
 *
 * using du/dd = Q / l and d(w . u)/dd = w^T Q / l. The elastic part is the
 * symmetric stiffness every implicit method needs; the damping part of
 * dFa/dxa is not symmetric. dFa/dxb = -dFa/dxa, dFa/dvb = -dFa/dva.
 *
 * Coincident ends (l = 0): u is undefined. With L = 0 the elastic force is
 * -k d = 0 there and its Jacobian -k I, which is what (P + (1 - L/l) Q)
 * gives for L = 0 in every direction, so we use it. With L > 0 the direction
 * of the push is undefined; the force is taken as zero (no NaN, no
 * preferred direction) and the elastic Jacobian as -k I. Damping along an
 * undefined direction is zero.
 */
#include <math.h>
#include <string.h>

#include "stepbench/forces.h"

static double dot(const double *a, const double *b, int dim)
{
    double s = 0.0;
    for (int i = 0; i < dim; ++i)
        s += a[i] * b[i];
    return s;
}

void sb_spring_force(const sb_spring *sp, int dim, const double *xa, const double *xb,
                     const double *va, const double *vb, double *fa)
{
    double d[3] = {0, 0, 0};
    for (int i = 0; i < dim; ++i)
        d[i] = xa[i] - xb[i];
    const double l = sqrt(dot(d, d, dim));
    if (sp->rest == 0.0 && sp->damping == 0.0) {
        /* Zero rest length, undamped: the linear force -k d, no division. */
        for (int i = 0; i < dim; ++i)
            fa[i] = -sp->k * d[i];
        return;
    }
    if (!(l > 0.0)) {
        for (int i = 0; i < dim; ++i)
            fa[i] = 0.0;
        return;
    }
    double w_dot_u = 0.0;
    if (sp->damping != 0.0) {
        for (int i = 0; i < dim; ++i)
            w_dot_u += (va[i] - vb[i]) * d[i];
        w_dot_u /= l;
    }
    const double magnitude = sp->k * (l - sp->rest) + sp->damping * w_dot_u;
    for (int i = 0; i < dim; ++i)
        fa[i] = -magnitude * d[i] / l;
}

void sb_spring_jacobian(const sb_spring *sp, int dim, const double *xa, const double *xb,
                        const double *va, const double *vb, double *dfdx, double *dfdv)
{
    double d[3] = {0, 0, 0}, w[3] = {0, 0, 0};
    for (int i = 0; i < dim; ++i) {
        d[i] = xa[i] - xb[i];
        w[i] = va[i] - vb[i];
    }
    const double l = sqrt(dot(d, d, dim));
    memset(dfdx, 0, sizeof(double) * (size_t)(dim * dim));
    memset(dfdv, 0, sizeof(double) * (size_t)(dim * dim));
    if (!(l > 0.0)) {
        for (int i = 0; i < dim; ++i)
            dfdx[i * dim + i] = -sp->k;
        return;
    }
    double u[3] = {0, 0, 0};
    for (int i = 0; i < dim; ++i)
        u[i] = d[i] / l;
    const double wu = dot(w, u, dim);
    const double across = 1.0 - sp->rest / l;
    /* (w^T Q)_j = w_j - (w . u) u_j */
    double wq[3] = {0, 0, 0};
    for (int j = 0; j < dim; ++j)
        wq[j] = w[j] - wu * u[j];
    for (int i = 0; i < dim; ++i) {
        for (int j = 0; j < dim; ++j) {
            const double p = u[i] * u[j];
            const double q = (i == j ? 1.0 : 0.0) - p;
            dfdx[i * dim + j] = -sp->k * (p + across * q)
                                - (sp->damping / l) * (u[i] * wq[j] + wu * q);
            dfdv[i * dim + j] = -sp->damping * p;
        }
    }
}

/* For the implicit matrix: the elastic Jacobian and the velocity Jacobian,
 * both symmetric. Compression (l < L) makes t = 1 - L/l negative, so the
 * transverse stiffness -k t Q pushes sideways: a compressed spring is a
 * buckling strut, and M - h^2 Ks loses definiteness once h^2 k |t| exceeds
 * m. Clamping t at 0 (the "definiteness fix" of Choi & Ko 2002) keeps the
 * along-spring stiffness and drops the destabilising transverse part; the
 * Newton iteration still converges to the exact implicit step, because the
 * residual always uses the true force. */
int sb_spring_implicit_blocks(const sb_spring *sp, int dim, const double *xa, const double *xb,
                              int clamp_compressed, double *ks, double *dv)
{
    double d[3] = {0, 0, 0};
    for (int i = 0; i < dim; ++i)
        d[i] = xa[i] - xb[i];
    const double l = sqrt(dot(d, d, dim));
    if (!(l > 0.0)) {
        for (int i = 0; i < dim * dim; ++i) {
            ks[i] = 0.0;
            dv[i] = 0.0;
        }
        for (int i = 0; i < dim; ++i)
            ks[i * dim + i] = -sp->k;
        return 0;
    }
    double t = sp->rest == 0.0 ? 1.0 : 1.0 - sp->rest / l;
    int clamped = 0;
    if (clamp_compressed && t < 0.0) {
        t = 0.0;
        clamped = 1;
    }
    for (int i = 0; i < dim; ++i) {
        for (int j = 0; j < dim; ++j) {
            const double p = d[i] * d[j] / (l * l);
            const double q = (i == j ? 1.0 : 0.0) - p;
            ks[i * dim + j] = -sp->k * (p + t * q);
            dv[i * dim + j] = -sp->damping * p;
        }
    }
    return clamped;
}

double sb_spring_energy(const sb_spring *sp, int dim, const double *xa, const double *xb)
{
    double d[3] = {0, 0, 0};
    for (int i = 0; i < dim; ++i)
        d[i] = xa[i] - xb[i];
    if (sp->rest == 0.0)
        return 0.5 * sp->k * dot(d, d, dim);
    const double stretch = sqrt(dot(d, d, dim)) - sp->rest;
    return 0.5 * sp->k * stretch * stretch;
}
