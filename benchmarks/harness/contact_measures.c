/* Stands / falls and creep of bodies in contact (contact_measures.h). */
#include "contact_measures.h"

#include <math.h>

static double distance3(const double a[3], const double b[3])
{
    const double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

double sb_body_size(const sb_body *b)
{
    switch (b->shape.type) {
    case SB_SHAPE_BOX: {
        const double *h = b->shape.half_extents;
        double m = fmin(h[0], h[1]);
        return h[2] > 0.0 ? fmin(m, h[2]) : m;  // a 2-D box has no z extent
    }
    case SB_SHAPE_SPHERE:
    case SB_SHAPE_CAPSULE: return b->shape.radius;
    case SB_SHAPE_NONE: break;
    }
    return 0.0;
}

sb_stand_judgement sb_bodies_stand(const sb_scene *s, const sb_body_state *start, const sb_body_state *now)
{
    sb_stand_judgement j = {1, 0.0, 0};
    for (size_t i = 0; i < s->body_count; ++i) {
        const double moved = distance3(now[i].x, start[i].x);
        if (!(moved < sb_body_size(&s->bodies[i])))  // a NaN falls
            j.stands = 0;
        if (moved > j.drift || isnan(moved)) {
            j.drift = moved;
            j.which = i;
        }
    }
    return j;
}

sb_creep sb_body_creep(const double n[3], const sb_body_state *start, const sb_body_state *now)
{
    double d[3], along = 0.0;
    for (int k = 0; k < 3; ++k) {
        d[k] = now->x[k] - start->x[k];
        along += d[k] * n[k];
    }
    for (int k = 0; k < 3; ++k)
        d[k] -= along * n[k];
    const double *v = now->v;
    return (sb_creep){sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])};
}
