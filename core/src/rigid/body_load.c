/* A scene's rigid bodies and joints from JSON.
 *
 *   "bodies": [{"mass": 2, "inertia": [1, 2, 3], "shape": {"type": "box", "half_extents": [...]},
 *               "x": [...], "q": [w, x, y, z], "v": [...], "omega": [...], "omega_frame": "body"}]
 *   "joints": [{"type": "hinge", "a": 0, "b": "world", "anchor": [...], "axis": [...]}]
 *
 * The inertia is principal moments in the body axes ([I1, I2, I3]), or
 * {"principal": [...], "frame": [w, x, y, z]}, or {"tensor": 3 x 3}, or
 * absent when the shape supplies it (uniform density). A 2-D body has
 * "angle" and a scalar "omega" (about z) and a scalar "inertia" instead.
 * What a body cannot be is refused with its place: a quaternion far from
 * unit, a tensor not symmetric or not positive definite, moments that break
 * the triangle inequality; a joint naming a missing body or one body twice,
 * an axis of zero length, an anchor outside a body it joins.
 */
#include "body_load.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/quaternion.h"
#include "../pi.h"
#include "symmetric_eigen.h"

#define QUATERNION_TOLERANCE 1e-6  /* |q| within this of 1: a unit quaternion written to 6 digits */
#define REACH_SLACK 1e-9           /* relative: an anchor on the surface reaches */

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* A quaternion read at `path` made unit, or refused when it is far from
 * unit (a typo rather than rounding). */
static int check_unit_quaternion(loader *L, const char *path, double q[4])
{
    const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (fabs(n - 1.0) > QUATERNION_TOLERANCE)
        return sb_json_fail(&L->check, path, "expected a unit quaternion (w, x, y, z), got one of norm %.9g", n);
    sb_quat_normalize(q);
    return 0;
}

/* ---- inertia ------------------------------------------------------------- */

/* Principal moments must be those of some mass distribution: positive, and
 * I_a + I_b >= I_c for every ordering (equality: a plate). */
static int check_moments(loader *L, const char *path, const double I[3])
{
    for (int i = 0; i < 3; ++i)
        if (!(I[i] > 0.0))
            return sb_json_fail(&L->check, path, "expected a positive definite inertia, got principal moments "
                                "[%g, %g, %g]", I[0], I[1], I[2]);
    for (int c = 0; c < 3; ++c) {
        const double a = I[(c + 1) % 3], b = I[(c + 2) % 3];
        if (a + b < I[c] * (1.0 - 1e-12))
            return sb_json_fail(&L->check, path, "expected principal moments with I1 + I2 >= I3 in every ordering "
                                "(the triangle inequality of a body), got [%g, %g, %g]: %g + %g < %g",
                                I[0], I[1], I[2], a, b, I[c]);
    }
    return 0;
}

/* The inertia of a uniform body filling its shape, principal in the body
 * axes (3-D; in 2-D the moment about z is in [2]). */
void sb_shape_inertia(const sb_shape *sh, int dim, double m, double I[3])
{
    const double r = sh->radius, h = sh->half_length;
    const double *e = sh->half_extents;
    if (dim == 2) {
        double iz = 0.0;
        if (sh->type == SB_SHAPE_SPHERE)
            iz = 0.5 * m * r * r;  /* a disc, as Box2D and Chipmunk have a circle */
        else if (sh->type == SB_SHAPE_BOX)
            iz = m * (e[0] * e[0] + e[1] * e[1]) / 3.0;
        else {  /* a stadium along y: rectangle 2r x 2h and two half-discs */
            const double rect = 4.0 * h * r, disc = SB_PI * r * r;
            const double mr = m * rect / (rect + disc), md = m - mr;
            iz = mr * (4.0 * h * h + 4.0 * r * r) / 12.0 + md * (0.5 * r * r + h * h + 8.0 * h * r / (3.0 * SB_PI));
        }
        I[0] = I[1] = 0.5 * iz;
        I[2] = iz;
        return;
    }
    if (sh->type == SB_SHAPE_SPHERE) {
        I[0] = I[1] = I[2] = 0.4 * m * r * r;
    } else if (sh->type == SB_SHAPE_BOX) {
        I[0] = m * (e[1] * e[1] + e[2] * e[2]) / 3.0;
        I[1] = m * (e[0] * e[0] + e[2] * e[2]) / 3.0;
        I[2] = m * (e[0] * e[0] + e[1] * e[1]) / 3.0;
    } else {
        /* capsule along y: a cylinder of length 2h and two hemispheres, whose
         * moment about a diameter through the centre is, by the parallel-axis
         * theorem from the hemisphere's 2/5 m r^2 about its flat face and its
         * centroid 3r/8 from it, m_s (2 r^2 / 5 + h^2 + 3 h r / 4) */
        const double cyl = 2.0 * h * r * r, ball = 4.0 / 3.0 * r * r * r;  /* volumes over pi */
        const double mc = m * cyl / (cyl + ball), ms = m - mc;
        I[1] = 0.5 * mc * r * r + 0.4 * ms * r * r;
        I[0] = I[2] = mc * (r * r / 4.0 + h * h / 3.0) + ms * (0.4 * r * r + h * h + 0.75 * h * r);
    }
}

static int read_inertia(loader *L, json_t *o, const char *p, sb_body *b)
{
    static const char *const keys[] = {"principal", "frame", "tensor", NULL};
    char q[SB_JSON_PATH_MAX];
    sb_json_path_key(q, p, "inertia");
    json_t *j = json_object_get(o, "inertia");
    b->inertia_frame[0] = 1.0;
    if (!j) {
        if (b->shape.type == SB_SHAPE_NONE)
            return sb_json_fail(&L->check, q, "missing; expected the inertia, or a shape to derive it from");
        sb_shape_inertia(&b->shape, L->dim, b->mass, b->inertia);
        return 0;
    }
    if (L->dim == 2) {
        double iz = 0.0;
        if (field_number(L, o, p, "inertia", POSITIVE, 1, &iz))
            return -1;
        b->inertia[0] = b->inertia[1] = 0.5 * iz;
        b->inertia[2] = iz;
        return 0;
    }
    if (json_is_array(j))
        return field_numbers(L, o, p, "inertia", 3, 1, b->inertia) || check_moments(L, q, b->inertia);
    if (!json_is_object(j))
        return sb_json_fail(&L->check, q, "expected [I1, I2, I3], {\"principal\", \"frame\"} or {\"tensor\"}, got %s",
                            sb_json_type_name(j));
    if (sb_json_check_keys(&L->check, j, q, keys))
        return -1;
    json_t *tensor = json_object_get(j, "tensor");
    if (tensor && (json_object_get(j, "principal") || json_object_get(j, "frame")))
        return sb_json_fail(&L->check, q, "expected either \"tensor\" or \"principal\" (with \"frame\"), got both");
    if (!tensor) {
        char f[SB_JSON_PATH_MAX];
        sb_json_path_key(f, q, "frame");
        if (field_numbers(L, j, q, "principal", 3, 1, b->inertia) || check_moments(L, q, b->inertia) ||
            field_numbers(L, j, q, "frame", 4, 0, b->inertia_frame))
            return -1;
        return check_unit_quaternion(L, f, b->inertia_frame);
    }
    char t[SB_JSON_PATH_MAX];
    sb_json_path_key(t, q, "tensor");
    if (!json_is_array(tensor) || json_array_size(tensor) != 3)
        return sb_json_fail(&L->check, t, "expected 3 rows of 3 numbers");
    double A[3][3];
    for (size_t r = 0; r < 3; ++r) {
        char row[SB_JSON_PATH_MAX];
        json_t *jr = json_array_get(tensor, r);
        sb_json_path_index(row, t, r);
        if (!json_is_array(jr) || json_array_size(jr) != 3)
            return sb_json_fail(&L->check, row, "expected a row of 3 numbers");
        if (finite_numbers(L, jr, row, A[r]))
            return -1;
    }
    const double scale = fabs(A[0][0]) + fabs(A[1][1]) + fabs(A[2][2]);
    for (int r = 0; r < 3; ++r)
        for (int c = r + 1; c < 3; ++c)
            if (fabs(A[r][c] - A[c][r]) > 1e-12 * scale)
                return sb_json_fail(&L->check, t, "expected a symmetric tensor, got [%d][%d] = %g and [%d][%d] = %g",
                                    r, c, A[r][c], c, r, A[c][r]);
    double R[3][3];
    sb_symmetric_eigen3(A, b->inertia, R);
    if (check_moments(L, t, b->inertia))
        return -1;
    sb_rotation_to_quat(R, b->inertia_frame);
    return 0;
}

/* ---- shape ---------------------------------------------------------------- */

static int read_shape(loader *L, json_t *o, const char *p, sb_shape *sh)
{
    static const char *const types[] = {"sphere", "box", "capsule", NULL};
    static const char *const sphere_keys[] = {"type", "radius", NULL};
    static const char *const box_keys[] = {"type", "half_extents", NULL};
    static const char *const capsule_keys[] = {"type", "radius", "half_length", NULL};
    int rc = 0, type = 0;
    char q[SB_JSON_PATH_MAX];
    sb_json_path_key(q, p, "shape");
    json_t *j = field_object(L, o, p, "shape", &rc);
    if (rc || !j)
        return rc;
    if (field_enum(L, j, q, "type", types, 1, &type))
        return -1;
    sh->type = (sb_shape_type)(type + 1);
    if (sh->type == SB_SHAPE_SPHERE)
        return sb_json_check_keys(&L->check, j, q, sphere_keys) || field_number(L, j, q, "radius", POSITIVE, 1, &sh->radius);
    if (sh->type == SB_SHAPE_CAPSULE)
        return sb_json_check_keys(&L->check, j, q, capsule_keys) ||
               field_number(L, j, q, "radius", POSITIVE, 1, &sh->radius) ||
               field_number(L, j, q, "half_length", POSITIVE, 1, &sh->half_length);
    if (sb_json_check_keys(&L->check, j, q, box_keys) || field_vector(L, j, q, "half_extents", 1, sh->half_extents))
        return -1;
    for (int d = 0; d < L->dim; ++d)
        if (!(sh->half_extents[d] > 0.0)) {
            char e[SB_JSON_PATH_MAX], ed[SB_JSON_PATH_MAX];
            sb_json_path_key(e, q, "half_extents");
            sb_json_path_index(ed, e, (size_t)d);
            return sb_json_fail(&L->check, ed, "expected a number > 0, got %g", sh->half_extents[d]);
        }
    return 0;
}

/* How far from its centre a body reaches: its shape's bounding radius. */
static double reach(const sb_shape *sh)
{
    switch (sh->type) {
    case SB_SHAPE_SPHERE: return sh->radius;
    case SB_SHAPE_BOX: return norm3(sh->half_extents);
    case SB_SHAPE_CAPSULE: return sh->half_length + sh->radius;
    case SB_SHAPE_NONE: break;
    }
    return 0.0;
}

/* ---- bodies --------------------------------------------------------------- */

static int read_body(loader *L, json_t *o, const char *p, sb_body *b)
{
    static const char *const keys3[] = {"mass", "inertia", "shape", "x", "q", "v", "omega", "omega_frame", NULL};
    static const char *const keys2[] = {"mass", "inertia", "shape", "x", "angle", "v", "omega", NULL};
    static const char *const frames[] = {"world", "body", NULL};
    b->q[0] = 1.0;
    if (sb_json_check_keys(&L->check, o, p, L->dim == 2 ? keys2 : keys3) ||
        field_number(L, o, p, "mass", POSITIVE, 1, &b->mass) || read_shape(L, o, p, &b->shape) ||
        read_inertia(L, o, p, b) || field_vector(L, o, p, "x", 1, b->x) || field_vector(L, o, p, "v", 0, b->v))
        return -1;
    if (L->dim == 2) {
        double angle = 0.0;
        if (field_number(L, o, p, "angle", ANY, 0, &angle) || field_number(L, o, p, "omega", ANY, 0, &b->omega[2]))
            return -1;
        b->q[0] = cos(0.5 * angle);
        b->q[3] = sin(0.5 * angle);
        return 0;
    }
    int frame = 0;
    char pq[SB_JSON_PATH_MAX];
    sb_json_path_key(pq, p, "q");
    if (field_numbers(L, o, p, "q", 4, 0, b->q) || field_numbers(L, o, p, "omega", 3, 0, b->omega) ||
        field_enum(L, o, p, "omega_frame", frames, 0, &frame))
        return -1;
    if (check_unit_quaternion(L, pq, b->q))
        return -1;
    if (frame == 1)  /* body frame in the file, world frame in the scene */
        sb_quat_rotate(b->q, b->omega, b->omega);
    return 0;
}

int read_bodies(loader *L, json_t *arr, sb_scene *s)
{
    const size_t n = json_array_size(arr);
    if (n == 0)
        return 0;
    s->bodies = calloc(n, sizeof(sb_body));
    if (!s->bodies)
        return sb_json_fail(&L->check, "bodies", "out of memory for %zu bodies", n);
    s->body_count = n;
    for (size_t i = 0; i < n; ++i) {
        char p[SB_JSON_PATH_MAX];
        json_t *o;
        if (field_element(L, arr, i, "bodies", p, &o) || read_body(L, o, p, &s->bodies[i]))
            return -1;
    }
    return 0;
}

/* ---- joints --------------------------------------------------------------- */

/* A body index at o[key]: an integer in range, or (allow_world) "world". */
static int read_body_index(loader *L, json_t *o, const char *p, const char *key, size_t count, int allow_world,
                           uint32_t *out)
{
    char q[SB_JSON_PATH_MAX];
    sb_json_path_key(q, p, key);
    json_t *j = json_object_get(o, key);
    if (!j) {
        if (allow_world) {
            *out = SB_WORLD;
            return 0;
        }
        return sb_json_fail(&L->check, q, "missing; expected a body index in [0, %zu]", count - 1);
    }
    if (allow_world && json_is_string(j) && strcmp(json_string_value(j), "world") == 0) {
        *out = SB_WORLD;
        return 0;
    }
    if (!json_is_integer(j) || json_integer_value(j) < 0 || (size_t)json_integer_value(j) >= count) {
        const char *world = allow_world ? " or \"world\"" : "";
        if (json_is_integer(j))
            return sb_json_fail(&L->check, q, "expected a body index in [0, %zu]%s, got %lld", count - 1, world,
                                (long long)json_integer_value(j));
        return sb_json_fail(&L->check, q, "expected a body index in [0, %zu]%s, got %s", count - 1, world,
                            sb_json_type_name(j));
    }
    *out = (uint32_t)json_integer_value(j);
    return 0;
}

static int check_reach(loader *L, const char *p, const sb_scene *s, uint32_t body, const double anchor[3])
{
    if (body == SB_WORLD)
        return 0;
    const sb_body *b = &s->bodies[body];
    const double d[3] = {anchor[0] - b->x[0], anchor[1] - b->x[1], anchor[2] - b->x[2]};
    const double r = reach(&b->shape), distance = norm3(d);
    if (distance > r * (1.0 + REACH_SLACK) + 1e-12) {
        char q[SB_JSON_PATH_MAX];
        sb_json_path_key(q, p, "anchor");
        if (b->shape.type == SB_SHAPE_NONE)
            return sb_json_fail(&L->check, q, "body %u has no shape, so it reaches only its centre; got an anchor %g m "
                                "from it", body, distance);
        return sb_json_fail(&L->check, q, "expected a point body %u reaches (within %g m of its centre, its shape's "
                            "bounding radius), got one %g m from it", body, r, distance);
    }
    return 0;
}

int read_joints(loader *L, json_t *arr, sb_scene *s)
{
    static const char *const types[] = {"hinge", "ball", NULL};
    static const char *const hinge_keys[] = {"type", "a", "b", "anchor", "axis", NULL};
    static const char *const hinge2_keys[] = {"type", "a", "b", "anchor", NULL};
    static const char *const ball_keys[] = {"type", "a", "b", "anchor", NULL};
    const size_t n = json_array_size(arr);
    if (n == 0)
        return 0;
    if (s->body_count == 0)
        return sb_json_fail(&L->check, "joints", "expected no joints in a scene without bodies, got %zu", n);
    s->joints = calloc(n, sizeof(sb_joint));
    if (!s->joints)
        return sb_json_fail(&L->check, "joints", "out of memory for %zu joints", n);
    s->joint_count = n;
    for (size_t i = 0; i < n; ++i) {
        char p[SB_JSON_PATH_MAX], q[SB_JSON_PATH_MAX];
        json_t *o;
        int type = 0;
        sb_joint *jt = &s->joints[i];
        if (field_element(L, arr, i, "joints", p, &o) || field_enum(L, o, p, "type", types, 1, &type))
            return -1;
        jt->type = (sb_joint_type)(type + 1);
        if (L->dim == 2 && jt->type == SB_JOINT_BALL) {
            sb_json_path_key(q, p, "type");
            return sb_json_fail(&L->check, q, "a 2-D scene's joints are hinges (about z), got \"ball\"");
        }
        const char *const *keys = jt->type == SB_JOINT_BALL ? ball_keys : L->dim == 2 ? hinge2_keys : hinge_keys;
        if (sb_json_check_keys(&L->check, o, p, keys) || read_body_index(L, o, p, "a", s->body_count, 0, &jt->a) ||
            read_body_index(L, o, p, "b", s->body_count, 1, &jt->b) || field_vector(L, o, p, "anchor", 1, jt->anchor))
            return -1;
        if (jt->b == jt->a) {
            sb_json_path_key(q, p, "b");
            return sb_json_fail(&L->check, q, "expected a body other than a (%u), got %u", jt->a, jt->b);
        }
        if (jt->type == SB_JOINT_HINGE) {
            if (L->dim == 2) {
                jt->axis[2] = 1.0;
            } else {
                if (field_vector(L, o, p, "axis", 1, jt->axis))
                    return -1;
                const double len = norm3(jt->axis);
                if (!(len > 0.0)) {
                    sb_json_path_key(q, p, "axis");
                    return sb_json_fail(&L->check, q, "expected a non-zero vector, got [0, 0, 0]");
                }
                for (int d = 0; d < 3; ++d)
                    jt->axis[d] /= len;
            }
        }
        if (check_reach(L, p, s, jt->a, jt->anchor) || check_reach(L, p, s, jt->b, jt->anchor))
            return -1;
    }
    return 0;
}
