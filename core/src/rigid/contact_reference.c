/* Closed forms of rigid spheres in contact (body_reference.h).
 *
 * A sphere on a plane (radius r, I = k m r^2 isotropic, plane normal n,
 * gravity g with g_n = -g.n >= 0 pressing it on and g_t = g + g_n n along
 * the plane). The contact point's velocity (the slip) is u = v + w x (-r n).
 * A friction force F in the plane gives m v' = m g_t + F and
 * I w' = (-r n) x F, so u' = g_t + F/m + (r^2/I) F = g_t + (1 + 1/k) F/m.
 *   - Rolling (u = 0 at the start): u stays 0 with F = -m g_t k/(1 + k),
 *     which Coulomb allows while k/(1 + k) |g_t| <= mu g_n (for k = 2/5:
 *     mu >= (2/7) tan(theta)); then a = g_t/(1 + k) = (5/7) g sin(theta)
 *     down the slope and w' = n x a / r.
 *   - Sliding on flat ground (g_t = 0, u0 != 0): F = -mu m g_n u0/|u0|, so
 *     a = -mu g_n u0/|u0|, w' = (-r n) x F / I, and u falls at
 *     (1 + 1/k) mu g_n until t* = |u0| / ((1 + 1/k) mu g_n) (= 2 u0/(7 mu g)
 *     for k = 2/5); from then on it rolls at a constant v (5/7 v0 from w0 = 0).
 * Either is two phases of constant v' and w', split at t1 (infinite for
 * rolling). In 2-D the sphere is a disc turning about z: k = I_z/(m r^2)
 * (a scene sets I = (2/5) m r^2 to meet the 3-D ball's figures).
 *
 * A box resting at rest with a face on a plane tilted by theta (|g_t| =
 * g sin theta, g_n = g cos theta): while |g_t| <= mu g_n friction holds it
 * (F = -m g_t, the box stays: a = 0); beyond, kinetic friction opposes the
 * slip, F = -mu m g_n g_t/|g_t|, and it slides straight down the slope at
 * a = g_t (1 - mu g_n/|g_t|) = g (sin theta - mu cos theta) without
 * turning: the friction's torque about the centre is balanced by the shift
 * of the normal force towards the leading edge, which stays inside the face
 * while mu h < half its length (no tipping; the scenes' boxes are flat). When w0 lies along w' (or is zero) the turn is about one fixed
 * axis a: q(t) = R_a(theta(t)) q0 with theta the integral of w.a.
 *
 * Newton's cradle: N equal balls in a row along d, balls 2..N at rest and
 * touching, ball 1 moving at s d towards them, no gravity, e = 1. Taken as
 * binary collisions (each pair in turn, equal masses swap velocities when
 * e = 1), the striker stops at contact, at t_c = gap / s, and the last ball
 * leaves at s d; the balls between never move.
 */
#include "contact_reference.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "stepbench/quaternion.h"
#include "stepbench/rigid_body.h"

static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross(const double a[3], const double b[3], double out[3])
{
    const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(out, c, sizeof c);
}

static double norm(const double a[3])
{
    return sqrt(dot(a, a));
}

/* A sphere whose every turn has one moment (in 2-D, a disc: only z turns). */
static int isotropic_sphere(const sb_body *b, int dim)
{
    const double *I = b->inertia;
    return b->shape.type == SB_SHAPE_SPHERE &&
           (dim == 2 || (fabs(I[1] - I[0]) <= 1e-12 * I[0] && fabs(I[2] - I[0]) <= 1e-12 * I[0]));
}

static int fail(char *why, size_t why_size, const char *reason)
{
    snprintf(why, why_size, "%s", reason);
    return 0;
}

int sb_contact_reference_sphere_on_plane(const sb_scene *s, sb_body_reference *ref, char *why, size_t why_size)
{
    if (s->body_count != 1 || s->collider_count != 1 || s->colliders[0].type != SB_COLLIDER_PLANE ||
        s->particle_count || s->spring_count || s->drag > 0.0)
        return fail(why, why_size, "contacts other than one sphere on one plane");
    const sb_body *b = &s->bodies[0];
    const sb_collider *p = &s->colliders[0];
    if (!isotropic_sphere(b, s->dim))
        return fail(why, why_size, "a body on a plane that is not a sphere of isotropic inertia");
    const double r = b->shape.radius, k = b->inertia[2] / (b->mass * r * r), mu = s->contact.friction;
    const double *n = p->normal;
    const sb_body_state start = sb_body_start(b);
    const double *g = s->gravity, gn = -dot(g, n), vscale = norm(start.v) + norm(start.omega) * r + 1e-300;
    if (fabs(dot(n, b->x) - p->offset - r) > 1e-9 * r || fabs(dot(start.v, n)) > 1e-12 * vscale || gn < 0.0)
        return fail(why, why_size, "a sphere not started resting on its plane");
    double gt[3], arm[3], wr[3], u0[3];
    for (int d = 0; d < 3; ++d) {
        gt[d] = g[d] + gn * n[d];
        arm[d] = -r * n[d];
    }
    cross(start.omega, arm, wr);
    for (int d = 0; d < 3; ++d)
        u0[d] = start.v[d] + wr[d];
    const double slip = norm(u0), gtn = norm(gt);
    memset(ref->a2, 0, sizeof ref->a2);
    memset(ref->alpha2, 0, sizeof ref->alpha2);
    if (slip <= 1e-12 * vscale) {
        if (k / (1.0 + k) * gtn > mu * gn)
            return fail(why, why_size, "a sphere whose friction cannot hold it rolling on its slope");
        ref->t1 = INFINITY;
        for (int d = 0; d < 3; ++d)
            ref->a1[d] = gt[d] / (1.0 + k);
        cross(n, ref->a1, ref->alpha1);
        for (int d = 0; d < 3; ++d)
            ref->alpha1[d] /= r;
    } else if (gtn <= 1e-12 * norm(g)) {
        const double decel = mu * gn;
        ref->t1 = decel > 0.0 ? slip / ((1.0 + 1.0 / k) * decel) : INFINITY;
        double F[3];
        for (int d = 0; d < 3; ++d) {
            ref->a1[d] = -decel * u0[d] / slip;
            F[d] = b->mass * ref->a1[d];
        }
        cross(arm, F, ref->alpha1);
        for (int d = 0; d < 3; ++d)
            ref->alpha1[d] /= b->inertia[2]; /* the moment k m r^2 about any axis (2-D: z) */;
    } else {
        return fail(why, why_size, "a sphere slipping on a slope");
    }
    double c[3];
    cross(start.omega, ref->alpha1, c);
    if (norm(c) > 1e-12 * norm(start.omega) * norm(ref->alpha1))
        return fail(why, why_size, "a sphere whose spin is not about the axis friction turns it");
    const double *axis = norm(ref->alpha1) > 0.0 ? ref->alpha1 : start.omega;
    const double an = norm(axis);
    for (int d = 0; d < 3; ++d)
        ref->axis[d] = an > 0.0 ? axis[d] / an : (d == 2);
    return 1;
}

int sb_contact_reference_box_on_plane(const sb_scene *s, sb_body_reference *ref, char *why, size_t why_size)
{
    if (s->body_count != 1 || s->collider_count != 1 || s->colliders[0].type != SB_COLLIDER_PLANE ||
        s->particle_count || s->spring_count || s->drag > 0.0 || s->bodies[0].shape.type != SB_SHAPE_BOX)
        return fail(why, why_size, "contacts other than one box on one plane");
    const sb_body *b = &s->bodies[0];
    const double *n = s->colliders[0].normal, *g = s->gravity, gn = -dot(g, n);
    if (norm(b->v) > 0.0 || norm(b->omega) > 0.0 || gn < 0.0)
        return fail(why, why_size, "a box not started at rest on its plane");
    /* a face on the plane: one body axis along n, the centre that half extent above it */
    double nb[3];
    sb_quat_rotate_inverse(b->q, n, nb);
    int face = -1;
    for (int k = 0; k < s->dim; ++k)
        if (fabs(fabs(nb[k]) - 1.0) <= 1e-12)
            face = k;
    if (face < 0 || fabs(dot(n, b->x) - s->colliders[0].offset - b->shape.half_extents[face]) >
                        1e-9 * b->shape.half_extents[face])
        return fail(why, why_size, "a box not resting on a face");
    double gt[3];
    for (int d = 0; d < 3; ++d)
        gt[d] = g[d] + gn * n[d];
    const double gtn = norm(gt), mu = s->contact.friction;
    memset(ref->a1, 0, sizeof ref->a1);
    memset(ref->alpha1, 0, sizeof ref->alpha1);
    memset(ref->a2, 0, sizeof ref->a2);
    memset(ref->alpha2, 0, sizeof ref->alpha2);
    if (gtn > mu * gn)
        for (int d = 0; d < 3; ++d)
            ref->a1[d] = gt[d] * (1.0 - mu * gn / gtn);
    ref->t1 = INFINITY;
    memcpy(ref->axis, n, sizeof ref->axis);
    return 1;
}

int sb_contact_reference_cradle(const sb_scene *s, sb_body_reference *ref, char *why, size_t why_size)
{
    const size_t N = s->body_count;
    if (N < 2 || s->collider_count || s->particle_count || s->spring_count || s->drag > 0.0 || !s->contact.pairs)
        return fail(why, why_size, "sphere contacts other than a row of balls");
    if (norm(s->gravity) > 0.0 || s->contact.restitution != 1.0)
        return fail(why, why_size, "a row of balls under gravity or with e < 1 (the cradle's form takes e = 1)");
    const sb_body *b = s->bodies;
    const double r = b[0].shape.radius;
    for (size_t i = 0; i < N; ++i)
        if (!isotropic_sphere(&b[i], s->dim) || fabs(b[i].shape.radius - r) > 1e-12 * r ||
            fabs(b[i].mass - b[0].mass) > 1e-12 * b[0].mass || norm(b[i].omega) > 0.0 ||
            (i > 0 && norm(b[i].v) > 0.0))
            return fail(why, why_size, "a row of balls that are not equal, or not at rest beyond the striker");
    double d0[3] = {b[1].x[0] - b[0].x[0], b[1].x[1] - b[0].x[1], b[1].x[2] - b[0].x[2]};
    const double dist = norm(d0), speed = dot(b[0].v, d0) / dist;
    for (int d = 0; d < 3; ++d)
        ref->axis[d] = d0[d] / dist;
    double off[3];
    for (int d = 0; d < 3; ++d)
        off[d] = b[0].v[d] - speed * ref->axis[d];
    if (!(speed > 0.0) || norm(off) > 1e-12 * speed || dist < 2.0 * r * (1.0 - 1e-9))
        return fail(why, why_size, "a striker not moving straight at the row");
    for (size_t i = 1; i + 1 < N; ++i)
        for (int d = 0; d < 3; ++d)
            if (fabs(b[i + 1].x[d] - b[i].x[d] - 2.0 * r * ref->axis[d]) > 1e-9 * r)
                return fail(why, why_size, "a row of balls that do not touch in a straight line");
    ref->t1 = (dist - 2.0 * r) / speed;
    return 1;
}

/* The sphere's state after t in a phase from (x, v, w, theta). */
static void phase(const double a[3], const double alpha[3], const double axis[3], double t, double x[3], double v[3],
                  double w[3], double *theta)
{
    *theta += dot(w, axis) * t + 0.5 * dot(alpha, axis) * t * t;
    for (int d = 0; d < 3; ++d) {
        x[d] += v[d] * t + 0.5 * a[d] * t * t;
        v[d] += a[d] * t;
        w[d] += alpha[d] * t;
    }
}

void sb_contact_reference_eval(const sb_body_reference *ref, double t, sb_body_state *out)
{
    const sb_scene *s = ref->scene;
    if (ref->form == SB_BODY_FORM_CRADLE) {
        const size_t N = s->body_count;
        for (size_t i = 0; i < N; ++i)
            out[i] = sb_body_start(&s->bodies[i]);
        const double speed = dot(s->bodies[0].v, ref->axis);
        const double before = t < ref->t1 ? t : ref->t1, after = t > ref->t1 ? t - ref->t1 : 0.0;
        for (int d = 0; d < 3; ++d) {
            out[0].x[d] += speed * ref->axis[d] * before;
            out[0].v[d] = t < ref->t1 ? speed * ref->axis[d] : 0.0;
            out[N - 1].x[d] += speed * ref->axis[d] * after;
            out[N - 1].v[d] = t < ref->t1 ? 0.0 : speed * ref->axis[d];
        }
        return;
    }
    sb_body_state st = sb_body_start(&s->bodies[0]);
    double theta = 0.0;
    const double q0[4] = {st.q[0], st.q[1], st.q[2], st.q[3]};
    phase(ref->a1, ref->alpha1, ref->axis, t < ref->t1 ? t : ref->t1, st.x, st.v, st.omega, &theta);
    if (t > ref->t1)
        phase(ref->a2, ref->alpha2, ref->axis, t - ref->t1, st.x, st.v, st.omega, &theta);
    const double turn[4] = {cos(0.5 * theta), sin(0.5 * theta) * ref->axis[0], sin(0.5 * theta) * ref->axis[1],
                            sin(0.5 * theta) * ref->axis[2]};
    sb_quat_mul(turn, q0, st.q);
    *out = st;
}
