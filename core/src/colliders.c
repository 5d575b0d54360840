/* Implicit-surface colliders: plane, sphere (outside or inside), box. */
#include "stepbench/colliders.h"

#include <math.h>

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

double sb_collider_distance(const sb_collider *c, const double *x)
{
    switch (c->type) {
    case SB_COLLIDER_PLANE:
        return dot3(c->normal, x) - c->offset;
    case SB_COLLIDER_SPHERE: {
        double d[3] = {x[0] - c->center[0], x[1] - c->center[1], x[2] - c->center[2]};
        const double l = sqrt(dot3(d, d));
        return c->inside ? c->radius - l : l - c->radius;
    }
    case SB_COLLIDER_BOX: {
        double outside2 = 0.0, inside = -INFINITY;
        for (int k = 0; k < 3; ++k) {
            const double lo = c->min[k] - x[k], hi = x[k] - c->max[k];
            const double e = lo > hi ? lo : hi; /* > 0 outside this slab */
            if (e > 0.0)
                outside2 += e * e;
            inside = e > inside ? e : inside;
        }
        return outside2 > 0.0 ? sqrt(outside2) : inside;
    }
    }
    return INFINITY;
}

void sb_collider_normal(const sb_collider *c, const double *x, double *n)
{
    n[0] = n[1] = n[2] = 0.0;
    switch (c->type) {
    case SB_COLLIDER_PLANE:
        n[0] = c->normal[0], n[1] = c->normal[1], n[2] = c->normal[2];
        return;
    case SB_COLLIDER_SPHERE: {
        double d[3] = {x[0] - c->center[0], x[1] - c->center[1], x[2] - c->center[2]};
        const double l = sqrt(dot3(d, d));
        if (!(l > 0.0)) {
            n[1] = 1.0; /* the centre: any direction; up */
            return;
        }
        for (int k = 0; k < 3; ++k)
            n[k] = (c->inside ? -d[k] : d[k]) / l;
        return;
    }
    case SB_COLLIDER_BOX: {
        double outside[3], len2 = 0.0, best = -INFINITY;
        int axis = 0, sign = 1;
        for (int k = 0; k < 3; ++k) {
            const double lo = c->min[k] - x[k], hi = x[k] - c->max[k];
            outside[k] = lo > 0.0 ? -lo : (hi > 0.0 ? hi : 0.0);
            len2 += outside[k] * outside[k];
            const double e = lo > hi ? lo : hi;
            if (e > best) {
                best = e;
                axis = k;
                sign = hi > lo ? 1 : -1;
            }
        }
        if (len2 > 0.0) {
            const double l = sqrt(len2);
            for (int k = 0; k < 3; ++k)
                n[k] = outside[k] / l;
        } else {
            n[axis] = sign; /* inside: out through the nearest face */
        }
        return;
    }
    }
}

double sb_collider_first_touch(const sb_collider *c, const double *a, const double *b, double r)
{
    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    if (sb_collider_distance(c, a) < r)
        return 0.0;
    switch (c->type) {
    case SB_COLLIDER_PLANE: {
        /* H is linear along the segment: H(a) + f (H(b) - H(a)) = r */
        const double ha = sb_collider_distance(c, a) - r, hb = sb_collider_distance(c, b) - r;
        return hb < 0.0 ? ha / (ha - hb) : -1.0;
    }
    case SB_COLLIDER_SPHERE: {
        /* |a + f d - c| = R +- r: a quadratic in f */
        const double R = c->inside ? c->radius - r : c->radius + r;
        const double m[3] = {a[0] - c->center[0], a[1] - c->center[1], a[2] - c->center[2]};
        const double A = dot3(d, d), B = 2.0 * dot3(m, d), C = dot3(m, m) - R * R;
        const double disc = B * B - 4.0 * A * C;
        if (!(A > 0.0) || disc < 0.0)
            return -1.0;
        const double s = sqrt(disc);
        /* outside: the entering root; inside: the leaving root */
        const double f = c->inside ? (-B + s) / (2.0 * A) : (-B - s) / (2.0 * A);
        return f >= 0.0 && f <= 1.0 ? f : -1.0;
    }
    case SB_COLLIDER_BOX: {
        /* slabs of the box grown by r */
        double enter = 0.0, leave = 1.0;
        for (int k = 0; k < 3; ++k) {
            const double lo = c->min[k] - r, hi = c->max[k] + r;
            if (d[k] == 0.0) {
                if (a[k] < lo || a[k] > hi)
                    return -1.0;
                continue;
            }
            double t0 = (lo - a[k]) / d[k], t1 = (hi - a[k]) / d[k];
            if (t0 > t1) {
                const double t = t0;
                t0 = t1;
                t1 = t;
            }
            enter = t0 > enter ? t0 : enter;
            leave = t1 < leave ? t1 : leave;
            if (enter > leave)
                return -1.0;
        }
        return enter;
    }
    }
    return -1.0;
}
