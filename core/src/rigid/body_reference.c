/* Closed-form references of rigid-body scenes (body_reference.h).
 *
 * The orientation of a free body: q' = q A(t), A = (0, w(t)) / 2 with the
 * exact body-frame w(t). The fourth-order Magnus method (Blanes, Casas &
 * Ros; Iserles et al.) for Y' = A(t) Y is Y(t + h) = exp(Omega) Y(t),
 *   Omega = h/2 (A1 + A2) - sqrt(3)/12 h^2 [A1, A2],
 * with A1, A2 at the Gauss points t + (1/2 -+ sqrt(3)/6) h. Our q' = q A is
 * that form for the conjugate (conj(q)' = -A conj(q)), so
 *   q(t + h) = q(t) exp(h/2 (A1 + A2) + sqrt(3)/12 h^2 [A1, A2]),
 * and for pure quaternions A = (0, a), [A1, A2] = (0, 2 a1 x a2), so with
 * a = w/2 the exponent is (0, h/4 (w1 + w2) + sqrt(3)/24 h^2 (w1 x w2)).
 * Its error comes only from how fast w changes (a constant w is exact), so
 * steps of 1e-3 s keep a tumbling box within 1e-13 rad over 10 s.
 */
#include "stepbench/body_reference.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact_reference.h"
#include "stepbench/elliptic.h"
#include "stepbench/quaternion.h"
#include "stepbench/rigid_body.h"

#define SQRT3 1.7320508075688772935

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double out[3])
{
    const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(out, c, sizeof c);
}

void sb_magnus4_step(double q[4], const double w1[3], const double w2[3], double h)
{
    /* sb_quat_integrate_body turns q by exp(h w / 2): w = (w1 + w2)/2 + sqrt(3)/12 h (w1 x w2) */
    double c[3], w[3];
    cross3(w1, w2, c);
    for (int d = 0; d < 3; ++d)
        w[d] = 0.5 * (w1[d] + w2[d]) + SQRT3 / 12.0 * h * c[d];
    sb_quat_integrate_body(q, w, h);
}

/* ---- the torque-free rotor -------------------------------------------- */

static void rotor_omega(const sb_free_rotor *r, double t, double w[3])
{
    if (r->kind == 2) {
        sb_torque_free_omega(&r->tf, t, w);
        return;
    }
    memcpy(w, r->omega0, sizeof r->omega0);
    if (r->kind == 0)
        return;
    /* symmetric about `axis` (a, b the others, cyclic): I w_a' = (I - I3) w_b w3,
     * so (w_a, w_b) turns at Omega = (I3 - I) w3 / I: w_a = c w_a0 - s w_b0, w_b = s w_a0 + c w_b0 */
    const int a = (r->axis + 1) % 3, b = (r->axis + 2) % 3;
    const double c = cos(r->precession * t), s = sin(r->precession * t);
    w[a] = c * r->omega0[a] - s * r->omega0[b];
    w[b] = s * r->omega0[a] + c * r->omega0[b];
}

static void rotor_step(const sb_free_rotor *r, double q[4], double t, double h)
{
    double w1[3], w2[3];
    rotor_omega(r, t + (0.5 - SQRT3 / 6.0) * h, w1);
    rotor_omega(r, t + (0.5 + SQRT3 / 6.0) * h, w2);
    sb_magnus4_step(q, w1, w2, h);
}

static int rotor_init(sb_free_rotor *r, const sb_rigid_body *b, double duration, char *why, size_t why_size)
{
    memset(r, 0, sizeof *r);
    memcpy(r->inertia, b->inertia, sizeof r->inertia);
    memcpy(r->omega0, b->state.omega, sizeof r->omega0);
    const double *I = b->inertia;
    const double tol = 1e-12 * (I[0] + I[1] + I[2]);
    const int eq01 = fabs(I[0] - I[1]) <= tol, eq12 = fabs(I[1] - I[2]) <= tol, eq02 = fabs(I[0] - I[2]) <= tol;
    if (eq01 && eq12) {
        r->kind = 0;
    } else if (eq01 || eq12 || eq02) {
        r->kind = 1;
        r->axis = eq01 ? 2 : eq12 ? 0 : 1;
        const double It = I[(r->axis + 1) % 3];
        r->precession = (I[r->axis] - It) * r->omega0[r->axis] / It;
    } else if (sb_torque_free_init(&r->tf, I, r->omega0) == 0) {
        r->kind = 2;
    } else {
        snprintf(why, why_size, "a body starts on the separatrix (M^2 = 2 E I2): no elliptic closed form");
        return -1;
    }
    /* steps: at most 1e-3 s and 0.05 rad of the fastest turn, |w| <= sqrt(2 E / I_min) */
    const double Imin = fmin(I[0], fmin(I[1], I[2]));
    const double E = 0.5 * (I[0] * r->omega0[0] * r->omega0[0] + I[1] * r->omega0[1] * r->omega0[1] +
                            I[2] * r->omega0[2] * r->omega0[2]);
    const double wmax = sqrt(2.0 * E / Imin);
    double h = 1e-3;
    if (wmax * h > 0.05)
        h = 0.05 / wmax;
    r->count = (size_t)ceil(duration / h) + 2;
    if (r->count > 50000000) {
        snprintf(why, why_size, "the body turns too fast for the reference's table (%g rad/s over %g s)", wmax, duration);
        return -1;
    }
    r->h = h;
    r->q = malloc(sizeof(double) * 4 * r->count);
    if (!r->q) {
        snprintf(why, why_size, "out of memory for the reference's orientation table");
        return -1;
    }
    memcpy(r->q, b->state.q, sizeof(double) * 4);
    for (size_t k = 1; k < r->count; ++k) {
        memcpy(r->q + 4 * k, r->q + 4 * (k - 1), sizeof(double) * 4);
        rotor_step(r, r->q + 4 * k, (double)(k - 1) * h, h);
    }
    return 0;
}

static void rotor_eval(const sb_free_rotor *r, double t, double q[4], double w[3])
{
    size_t k = (size_t)floor(t / r->h);
    if (k >= r->count)
        k = r->count - 1;
    memcpy(q, r->q + 4 * k, sizeof(double) * 4);
    const double rest = t - (double)k * r->h;
    if (rest > 0.0)
        rotor_step(r, q, (double)k * r->h, rest);
    rotor_omega(r, t, w);
}

/* ---- recognising a scene ----------------------------------------------- */

static sb_rigid_body start_of(const sb_body *b)
{
    const sb_body_state st = sb_body_start(b);
    return sb_rigid_from_body_state(b, &st);
}

static int only_bodies(const sb_scene *s, char *why, size_t why_size)
{
    if (s->particle_count || s->spring_count || s->collider_count || s->drag > 0.0) {
        snprintf(why, why_size, "particles, springs, colliders or drag beside the bodies");
        return 0;
    }
    return 1;
}

/* The turn by angle a about the unit axis n. */
static void turn_about(const double n[3], double a, double q[4])
{
    q[0] = cos(0.5 * a);
    for (int d = 0; d < 3; ++d)
        q[d + 1] = sin(0.5 * a) * n[d];
}

static int detect_pendulum(const sb_scene *s, sb_body_reference *ref, char *why, size_t why_size)
{
    const sb_joint *j = &s->joints[0];
    const sb_body *b = &s->bodies[0];
    if (s->body_count != 1 || s->joint_count != 1 || j->type != SB_JOINT_HINGE || j->b != SB_WORLD) {
        snprintf(why, why_size, "jointed bodies other than one body on one hinge to the world");
        return 0;
    }
    if (dot3(b->v, b->v) != 0.0 || dot3(b->omega, b->omega) != 0.0) {
        snprintf(why, why_size, "a hinged body not released at rest");
        return 0;
    }
    const double *n = j->axis;
    const double gn = dot3(s->gravity, n);
    double gp[3], r[3];
    for (int d = 0; d < 3; ++d) {
        gp[d] = s->gravity[d] - gn * n[d];
        r[d] = b->x[d] - j->anchor[d];
    }
    const double rn = dot3(r, n);
    for (int d = 0; d < 3; ++d)
        r[d] -= rn * n[d];
    const double g = sqrt(dot3(gp, gp)), dist = sqrt(dot3(r, r));
    if (!(g > 0.0) || !(dist > 0.0)) {
        snprintf(why, why_size, "a hinge with no gravity across it or its centre of mass on the axis");
        return 0;
    }
    /* theta0: from hanging (along gp) to r, about n */
    double c[3];
    cross3(gp, r, c);
    ref->theta0 = atan2(dot3(c, n), dot3(gp, r));
    if (fabs(ref->theta0) >= 3.14159265358979 - 1e-9) {
        snprintf(why, why_size, "a pendulum released upside down stays there (unstable equilibrium)");
        return 0;
    }
    /* the moment about the axis: n . (R I R^T) n + m d^2 */
    const sb_rigid_body rb = start_of(b);
    double nb[3];
    sb_quat_rotate_inverse(rb.state.q, n, nb);
    const double pivot = rb.inertia[0] * nb[0] * nb[0] + rb.inertia[1] * nb[1] * nb[1] + rb.inertia[2] * nb[2] * nb[2] +
                         b->mass * dist * dist;
    memcpy(ref->axis, n, sizeof ref->axis);
    memcpy(ref->anchor, j->anchor, sizeof ref->anchor);
    ref->w0 = sqrt(b->mass * g * dist / pivot);
    ref->k = sin(0.5 * fabs(ref->theta0));
    ref->quarter = sb_elliptic_k(ref->k * ref->k);
    return 1;
}

static void pendulum_eval(const sb_body_reference *ref, double t, sb_body_state *out)
{
    const sb_body *b = &ref->scene->bodies[0];
    const double m = ref->k * ref->k, sign = ref->theta0 < 0.0 ? -1.0 : 1.0;
    double sn, cn, dn;
    sb_jacobi(ref->quarter - ref->w0 * t, m, &sn, &cn, &dn);
    /* theta = 2 arcsin(k sn(K - w0 t)); theta' = -2 k w0 cn(K - w0 t) (dn = sqrt(1 - k^2 sn^2)) */
    const double theta = sign * 2.0 * asin(ref->k * sn), rate = -sign * 2.0 * ref->k * ref->w0 * cn;
    double turn[4], arm0[3], arm[3];
    turn_about(ref->axis, theta - ref->theta0, turn);
    for (int d = 0; d < 3; ++d)
        arm0[d] = b->x[d] - ref->anchor[d];
    sb_quat_rotate(turn, arm0, arm);
    sb_quat_mul(turn, b->q, out->q);
    for (int d = 0; d < 3; ++d) {
        out->x[d] = ref->anchor[d] + arm[d];
        out->omega[d] = rate * ref->axis[d];
    }
    cross3(out->omega, arm, out->v);
}

static int detect_steady_top(const sb_scene *s, sb_body_reference *ref, char *why, size_t why_size)
{
    const sb_joint *j = &s->joints[0];
    const sb_body *b = &s->bodies[0];
    if (s->body_count != 1 || s->joint_count != 1 || j->type != SB_JOINT_BALL || j->b != SB_WORLD)
        return 0;
    const sb_rigid_body rb = start_of(b);
    const double *I = rb.inertia;
    const double tol = 1e-12 * (I[0] + I[1] + I[2]);
    int axis = -1;
    for (int a = 0; a < 3; ++a)
        if (fabs(I[(a + 1) % 3] - I[(a + 2) % 3]) <= tol)
            axis = a;
    const double g = sqrt(dot3(s->gravity, s->gravity));
    if (axis < 0 || !(g > 0.0)) {
        snprintf(why, why_size, "a body on a ball joint that is not a symmetric top under gravity");
        return 0;
    }
    double e3[3], e[3] = {0, 0, 0}, r[3];
    e[axis] = 1.0;
    sb_quat_rotate(rb.state.q, e, e3);
    for (int d = 0; d < 3; ++d)
        r[d] = b->x[d] - j->anchor[d];
    const double l = dot3(r, e3);
    double off[3];
    for (int d = 0; d < 3; ++d)
        off[d] = r[d] - l * e3[d];
    const double up[3] = {-s->gravity[0] / g, -s->gravity[1] / g, -s->gravity[2] / g};
    if (sqrt(dot3(off, off)) > 1e-12 * fabs(l) || !(fabs(l) > 0.0)) {
        snprintf(why, why_size, "a top whose centre of mass is off its symmetry axis through the pivot");
        return 0;
    }
    /* w = phidot up + psidot e3 must be the start's, and phidot a root of
     * I1' cos(theta) phidot^2 - I3 w3 phidot + m g l = 0 */
    double w[3];
    sb_quat_rotate(rb.state.q, rb.state.omega, w);
    const double cth = dot3(up, e3);
    if (fabs(cth) > 1.0 - 1e-12) {
        snprintf(why, why_size, "a top standing straight up or hanging straight down");
        return 0;
    }
    /* solve w = a up + c e3 in the plane of up and e3 */
    const double wu = dot3(w, up), we = dot3(w, e3), det = 1.0 - cth * cth;
    const double phidot = (wu - cth * we) / det, spin_rate = (we - cth * wu) / det;
    double res[3];
    for (int d = 0; d < 3; ++d)
        res[d] = w[d] - phidot * up[d] - spin_rate * e3[d];
    const double It = I[(axis + 1) % 3] + b->mass * l * l, I3 = I[axis], w3 = we;
    const double residual = It * cth * phidot * phidot - I3 * w3 * phidot + b->mass * g * l;
    const double scale = It * phidot * phidot + fabs(I3 * w3 * phidot) + b->mass * g * fabs(l);
    double v_expected[3];
    cross3(w, r, v_expected);
    const double dv[3] = {b->v[0] - v_expected[0], b->v[1] - v_expected[1], b->v[2] - v_expected[2]};
    if (sqrt(dot3(res, res)) > 1e-9 * sqrt(dot3(w, w)) || fabs(residual) > 1e-9 * scale ||
        sqrt(dot3(dv, dv)) > 1e-9 * (sqrt(dot3(b->v, b->v)) + 1e-300)) {
        snprintf(why, why_size, "a top not started in steady precession");
        return 0;
    }
    memcpy(ref->vertical, up, sizeof up);
    memcpy(ref->anchor, j->anchor, sizeof ref->anchor);
    ref->phidot = phidot;
    ref->psidot = spin_rate;
    ref->spin_axis = axis;
    return 1;
}

static void steady_top_eval(const sb_body_reference *ref, double t, sb_body_state *out)
{
    const sb_body *b = &ref->scene->bodies[0];
    sb_rigid_body rb = start_of(b);
    double precess[4], spin[4], e[3] = {0, 0, 0}, tmp[4];
    e[ref->spin_axis] = 1.0;
    turn_about(ref->vertical, ref->phidot * t, precess);
    turn_about(e, ref->psidot * t, spin); /* about the body's own symmetry axis */
    sb_quat_mul(precess, rb.state.q, tmp);
    sb_quat_mul(tmp, spin, rb.state.q);
    double arm0[3], arm[3], e3[3];
    for (int d = 0; d < 3; ++d)
        arm0[d] = b->x[d] - ref->anchor[d];
    sb_quat_rotate(precess, arm0, arm);
    sb_quat_rotate(rb.state.q, e, e3);
    double w[3];
    for (int d = 0; d < 3; ++d) {
        w[d] = ref->phidot * ref->vertical[d] + ref->psidot * e3[d];
        rb.state.x[d] = ref->anchor[d] + arm[d];
    }
    cross3(w, arm, rb.state.v);
    sb_quat_rotate_inverse(rb.state.q, w, rb.state.omega);
    *out = sb_rigid_to_body_state(b, &rb);
}

sb_body_form sb_body_reference_detect(const sb_scene *s, double duration, sb_body_reference *ref, char *why,
                                      size_t why_size)
{
    char scratch[160];
    if (!why) {
        why = scratch;
        why_size = sizeof scratch;
    }
    memset(ref, 0, sizeof *ref);
    ref->scene = s;
    why[0] = '\0';
    if (s->body_count == 0) {
        snprintf(why, why_size, "no rigid bodies");
        return SB_BODY_FORM_NONE;
    }
    if (s->reference == SB_REFERENCE_NONE) {
        snprintf(why, why_size, "the scene turns its reference off");
        return SB_BODY_FORM_NONE;
    }
    if (s->joint_count == 0 && s->collider_count && s->body_count == 1 && s->bodies[0].shape.type == SB_SHAPE_BOX)
        return sb_contact_reference_box_on_plane(s, ref, why, why_size) ? (ref->form = SB_BODY_FORM_BOX_ON_PLANE)
                                                                        : SB_BODY_FORM_NONE;
    if (s->joint_count == 0 && s->collider_count)
        return sb_contact_reference_sphere_on_plane(s, ref, why, why_size) ? (ref->form = SB_BODY_FORM_SPHERE_ON_PLANE)
                                                                           : SB_BODY_FORM_NONE;
    if (s->joint_count == 0 && s->contact.pairs)
        return sb_contact_reference_cradle(s, ref, why, why_size) ? (ref->form = SB_BODY_FORM_CRADLE)
                                                                  : SB_BODY_FORM_NONE;
    if (!only_bodies(s, why, why_size))
        return SB_BODY_FORM_NONE;
    if (s->joint_count == 0) {
        ref->rotors = calloc(s->body_count, sizeof *ref->rotors);
        if (!ref->rotors) {
            snprintf(why, why_size, "out of memory");
            return SB_BODY_FORM_NONE;
        }
        ref->rotor_count = s->body_count;
        for (size_t i = 0; i < s->body_count; ++i) {
            const sb_rigid_body rb = start_of(&s->bodies[i]);
            if (rotor_init(&ref->rotors[i], &rb, duration, why, why_size) != 0) {
                sb_body_reference_free(ref);
                return SB_BODY_FORM_NONE;
            }
        }
        return ref->form = SB_BODY_FORM_TORQUE_FREE;
    }
    if (s->joints[0].type == SB_JOINT_BALL)
        return detect_steady_top(s, ref, why, why_size) ? (ref->form = SB_BODY_FORM_STEADY_TOP) : SB_BODY_FORM_NONE;
    return detect_pendulum(s, ref, why, why_size) ? (ref->form = SB_BODY_FORM_PENDULUM) : SB_BODY_FORM_NONE;
}

void sb_body_reference_eval(const sb_body_reference *ref, double t, sb_body_state *out)
{
    const sb_scene *s = ref->scene;
    switch (ref->form) {
    case SB_BODY_FORM_TORQUE_FREE:
        for (size_t i = 0; i < ref->rotor_count; ++i) {
            const sb_body *b = &s->bodies[i];
            sb_rigid_body rb = start_of(b);
            for (int d = 0; d < 3; ++d) {
                rb.state.x[d] = b->x[d] + b->v[d] * t + 0.5 * s->gravity[d] * t * t;
                rb.state.v[d] = b->v[d] + s->gravity[d] * t;
            }
            rotor_eval(&ref->rotors[i], t, rb.state.q, rb.state.omega);
            out[i] = sb_rigid_to_body_state(b, &rb);
        }
        return;
    case SB_BODY_FORM_PENDULUM:
        pendulum_eval(ref, t, out);
        return;
    case SB_BODY_FORM_STEADY_TOP:
        steady_top_eval(ref, t, out);
        return;
    case SB_BODY_FORM_SPHERE_ON_PLANE:
    case SB_BODY_FORM_BOX_ON_PLANE:
    case SB_BODY_FORM_CRADLE:
        sb_contact_reference_eval(ref, t, out);
        return;
    case SB_BODY_FORM_NONE:
        return;
    }
}

const char *sb_body_reference_describe(const sb_body_reference *ref)
{
    switch (ref->form) {
    case SB_BODY_FORM_TORQUE_FREE:
        return "closed form: torque-free rotation (Euler's equations by Jacobi elliptic functions, orientation by "
               "4th-order Magnus on the exact omega)";
    case SB_BODY_FORM_PENDULUM:
        return "closed form: pendulum at any amplitude (theta = 2 arcsin(k sn(K - w0 t)))";
    case SB_BODY_FORM_STEADY_TOP:
        return "closed form: heavy top in steady precession";
    case SB_BODY_FORM_SPHERE_ON_PLANE:
        return isinf(ref->t1) ? "closed form: sphere rolling without slipping (a = g_t / (1 + k), k = I/(m r^2))"
                              : "closed form: sphere sliding to rolling (slip stops at t* = |u0| / ((1 + 1/k) mu g))";
    case SB_BODY_FORM_BOX_ON_PLANE:
        return dot3(ref->a1, ref->a1) > 0.0 ? "closed form: box sliding down its slope (a = g (sin theta - mu cos theta))"
                                    : "closed form: box held by friction on its slope (tan theta <= mu: it stays)";
    case SB_BODY_FORM_CRADLE:
        return "closed form: Newton's cradle by binary collisions (the striker stops, the last ball leaves)";
    case SB_BODY_FORM_NONE:
        break;
    }
    return "none";
}

void sb_body_reference_free(sb_body_reference *ref)
{
    for (size_t i = 0; i < ref->rotor_count; ++i)
        free(ref->rotors[i].q);
    free(ref->rotors);
    ref->rotors = NULL;
    ref->rotor_count = 0;
    ref->form = SB_BODY_FORM_NONE;
}
