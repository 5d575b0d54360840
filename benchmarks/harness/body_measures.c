/* Invariants and joint drift of read-back body states (body_measures.h). */
#include "body_measures.h"

#include <math.h>

#include "stepbench/quaternion.h"
#include "stepbench/rigid_body.h"

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double out[3])
{
    const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    out[0] = c[0], out[1] = c[1], out[2] = c[2];
}

double sb_vector_angle(const double a[3], const double b[3])
{
    double c[3];
    cross3(a, b, c);
    return atan2(sqrt(dot3(c, c)), dot3(a, b));
}

double sb_bodies_energy(const sb_scene *s, const sb_body_state *states)
{
    double e = 0.0;
    for (size_t i = 0; i < s->body_count; ++i) {
        const sb_rigid_body r = sb_rigid_from_body_state(&s->bodies[i], &states[i]);
        e += sb_rigid_kinetic_energy(&r) - r.mass * dot3(s->gravity, r.state.x);
    }
    return e;
}

double sb_bodies_energy_scale(const sb_scene *s, const sb_body_state *states)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double kinetic = 0.0, mass = 0.0;
    for (size_t i = 0; i < s->body_count; ++i) {
        const sb_rigid_body r = sb_rigid_from_body_state(&s->bodies[i], &states[i]);
        kinetic += sb_rigid_kinetic_energy(&r);
        mass += r.mass;
        for (int d = 0; d < 3; ++d)
            lo[d] = fmin(lo[d], r.state.x[d]), hi[d] = fmax(hi[d], r.state.x[d]);
    }
    for (size_t j = 0; j < s->joint_count; ++j)
        for (int d = 0; d < 3; ++d)
            lo[d] = fmin(lo[d], s->joints[j].anchor[d]), hi[d] = fmax(hi[d], s->joints[j].anchor[d]);
    double diagonal = 0.0;
    for (int d = 0; d < 3; ++d)
        diagonal += hi[d] > lo[d] ? (hi[d] - lo[d]) * (hi[d] - lo[d]) : 0.0;
    return kinetic + mass * sqrt(dot3(s->gravity, s->gravity)) * sqrt(diagonal);
}

void sb_bodies_angular_momentum(const sb_scene *s, const sb_body_state *states, double L[3])
{
    L[0] = L[1] = L[2] = 0.0;
    for (size_t i = 0; i < s->body_count; ++i) {
        const sb_rigid_body r = sb_rigid_from_body_state(&s->bodies[i], &states[i]);
        double spin[3], orbit[3];
        const double p[3] = {r.mass * r.state.v[0], r.mass * r.state.v[1], r.mass * r.state.v[2]};
        sb_rigid_angular_momentum_world(&r, spin);
        cross3(r.state.x, p, orbit);
        for (int d = 0; d < 3; ++d)
            L[d] += spin[d] + orbit[d];
    }
}

int sb_bodies_axial_momentum(const sb_scene *s, const sb_body_state *states, double *along, double *size)
{
    const sb_joint *ball = NULL;
    size_t to_world = 0;
    for (size_t j = 0; j < s->joint_count; ++j) {
        if (s->joints[j].b == SB_WORLD) {
            ++to_world;
            ball = s->joints[j].type == SB_JOINT_BALL ? &s->joints[j] : NULL;
        }
    }
    const double *gv = s->gravity;
    const double g = sqrt(gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]);
    if (to_world != 1 || !ball || !(g > 0.0) || s->particle_count > 0)
        return 0;
    /* L about the anchor a: L about the origin less a x P */
    double L[3], P[3] = {0, 0, 0}, aP[3];
    sb_bodies_angular_momentum(s, states, L);
    for (size_t i = 0; i < s->body_count; ++i)
        for (int d = 0; d < 3; ++d)
            P[d] += s->bodies[i].mass * states[i].v[d];
    cross3(ball->anchor, P, aP);
    double dot = 0.0, n2 = 0.0;
    for (int d = 0; d < 3; ++d) {
        const double la = L[d] - aP[d];
        dot += la * s->gravity[d] / g;
        n2 += la * la;
    }
    *along = dot;
    *size = sqrt(n2);
    return 1;
}

/* Where body `index` carries a point and a direction it held at t = 0: the
 * world's (SB_WORLD) stay where they were. */
static void carried(const sb_scene *s, const sb_body_state *states, uint32_t index, const double point0[3],
                    const double dir0[3], double point[3], double dir[3])
{
    if (index == SB_WORLD) {
        for (int d = 0; d < 3; ++d)
            point[d] = point0[d], dir[d] = dir0[d];
        return;
    }
    const sb_body *b = &s->bodies[index];
    const sb_body_state *st = &states[index];
    const double arm0[3] = {point0[0] - b->x[0], point0[1] - b->x[1], point0[2] - b->x[2]};
    double local_arm[3], local_dir[3], arm[3];
    sb_quat_rotate_inverse(b->q, arm0, local_arm);
    sb_quat_rotate_inverse(b->q, dir0, local_dir);
    sb_quat_rotate(st->q, local_arm, arm);
    sb_quat_rotate(st->q, local_dir, dir);
    for (int d = 0; d < 3; ++d)
        point[d] = st->x[d] + arm[d];
}

sb_joint_drift sb_bodies_joint_drift(const sb_scene *s, const sb_body_state *states)
{
    sb_joint_drift drift = {0.0, 0.0};
    for (size_t j = 0; j < s->joint_count; ++j) {
        const sb_joint *jt = &s->joints[j];
        double pa[3], pb[3], na[3], nb[3];
        carried(s, states, jt->a, jt->anchor, jt->axis, pa, na);
        carried(s, states, jt->b, jt->anchor, jt->axis, pb, nb);
        const double gap[3] = {pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]};
        drift.anchor_gap = fmax(drift.anchor_gap, sqrt(dot3(gap, gap)));
        if (jt->type == SB_JOINT_HINGE)
            drift.axis_angle = fmax(drift.axis_angle, sb_vector_angle(na, nb));
    }
    return drift;
}

size_t sb_scene_point_count(const sb_scene *s)
{
    return s->particle_count + s->body_count * (size_t)(1 + s->dim);
}

void sb_body_points(const sb_scene *s, const sb_body_state *states, double *x, double *v)
{
    const size_t dim = (size_t)s->dim;
    for (size_t i = 0; i < s->body_count; ++i) {
        const sb_body_state *st = &states[i];
        double *xi = x + i * (1 + dim) * dim, *vi = v + i * (1 + dim) * dim;
        for (size_t d = 0; d < dim; ++d)
            xi[d] = st->x[d], vi[d] = st->v[d];
        for (size_t a = 0; a < dim; ++a) {
            double e[3] = {0, 0, 0}, arm[3], turn[3];
            e[a] = SB_BODY_ARM;
            sb_quat_rotate(st->q, e, arm);
            cross3(st->omega, arm, turn);
            for (size_t d = 0; d < dim; ++d) {
                xi[(1 + a) * dim + d] = st->x[d] + arm[d];
                vi[(1 + a) * dim + d] = st->v[d] + turn[d];
            }
        }
    }
}

void sb_bodies_spin(const sb_scene *s, const sb_body_state *states, double L[3])
{
    L[0] = L[1] = L[2] = 0.0;
    for (size_t i = 0; i < s->body_count; ++i) {
        const sb_rigid_body r = sb_rigid_from_body_state(&s->bodies[i], &states[i]);
        double spin[3];
        sb_rigid_angular_momentum_world(&r, spin);
        for (int d = 0; d < 3; ++d)
            L[d] += spin[d];
    }
}
