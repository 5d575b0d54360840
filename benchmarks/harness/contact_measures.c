/* Stands / falls and creep of bodies in contact (contact_measures.h). */
#include "contact_measures.h"

#include <math.h>
#include <stdlib.h>

#include "body_measures.h"
#include "stepbench/rigid_body.h"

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

int sb_scene_has_body_contacts(const sb_scene *s)
{
    return s->body_count > 0 && (s->collider_count > 0 || s->contact.pairs);
}

sb_contact_outcome sb_contact_outcome_of(const sb_scene *s, const sb_body_state *now, double t)
{
    sb_contact_outcome o = {0};
    o.reference_acceleration = NAN;
    sb_body_state *start = malloc(sizeof *start * s->body_count);
    if (!start) {
        o.stand.stands = 0;
        o.stand.drift = NAN;
        return o;
    }
    double potential = 0.0;
    for (size_t i = 0; i < s->body_count; ++i) {
        start[i] = sb_body_start(&s->bodies[i]);
        const double *v = now[i].v, speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        o.end_speed = speed > o.end_speed || isnan(speed) ? speed : o.end_speed;
        for (int d = 0; d < 3; ++d)
            potential -= s->bodies[i].mass * s->gravity[d] * now[i].x[d];
    }
    o.stand = sb_bodies_stand(s, start, now);
    o.end_kinetic = sb_bodies_energy(s, now) - potential;
    o.has_creep = s->body_count == 1 && s->collider_count == 1 && s->colliders[0].type == SB_COLLIDER_PLANE;
    if (o.has_creep) {
        const double *n = s->colliders[0].normal, *g = s->gravity;
        o.creep = sb_body_creep(n, &start[0], &now[0]);
        o.slide_acceleration = t > 0.0 ? 2.0 * o.creep.distance / (t * t) : 0.0;
        const double gn = g[0] * n[0] + g[1] * n[1] + g[2] * n[2];
        const double down[3] = {g[0] - gn * n[0], g[1] - gn * n[1], g[2] - gn * n[2]};
        const double path[3] = {now[0].x[0] - start[0].x[0], now[0].x[1] - start[0].x[1], now[0].x[2] - start[0].x[2]};
        o.path_angle = sb_vector_angle(path, down);
        const double dn = sqrt(down[0] * down[0] + down[1] * down[1] + down[2] * down[2]);
        if (!(o.creep.distance > 0.0) || !(dn > 1e-12 * sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])))
            o.path_angle = NAN;
    }
    o.end_count = s->body_count < SB_CONTACT_END_BODIES ? s->body_count : SB_CONTACT_END_BODIES;
    for (size_t i = 0; i < o.end_count; ++i)
        for (int d = 0; d < 3; ++d)
            o.end_v[i][d] = now[i].v[d];
    free(start);
    return o;
}
