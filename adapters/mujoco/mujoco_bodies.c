/* The scene's rigid bodies and joints as a MuJoCo 2.2 model.
 *
 * Mapping (MuJoCo is a reduced-coordinate engine: joints are the model's
 * degrees of freedom, so they cannot drift apart):
 *   - each scene body is an MJCF <body> whose frame IS the scene's body
 *     frame: origin at the centre of mass, orientation q. Its <inertial> sits
 *     at the origin (pos 0) with the principal moments as diaginertia and
 *     the principal frame as its quat (= inertia_frame, identity in the
 *     shipped scenes), so MuJoCo's xpos and xquat are the scene's x and q;
 *   - the tree is found by walking from the world: the bodies joined to the
 *     world first, then along the joints; a body (or a group of jointed
 *     bodies) no chain reaches from the world is a free root, its
 *     lowest-index body carrying a <freejoint/>. A joint closing a loop is
 *     refused (SB_ERR_UNSUPPORTED: a tree of joints cannot hold it). Child
 *     bodies nest inside their parents with pos and quat relative to the
 *     parent's frame;
 *   - hinge: <joint type="hinge" pos axis> with the world anchor and axis of
 *     t = 0 expressed in the child's frame; ball: <joint type="ball" pos>.
 *     No damping, armature, friction loss, springs or limits (MuJoCo's
 *     defaults, all zero or off, written nowhere else);
 *   - velocities: a free root's qvel is its world COM velocity and its
 *     BODY-frame omega (MuJoCo's free joint); a hinge's the relative turn
 *     rate (omega_child - omega_parent) . axis; a ball's the relative omega
 *     in the child's frame (the joint quaternion multiplies on the right).
 *     The linear velocities of jointed bodies follow from the joints; a
 *     scene whose velocities break a joint is refused, as no reduced
 *     coordinate holds them;
 *   - contacts (a scene with colliders or contact.pairs; otherwise no geoms
 *     and the contact flag off, as before): below. Gravity from the scene.
 *     MuJoCo 2.2 has no sleeping and no
 *     angular-speed cap; the gyroscopic term is always in the bias force
 *     (explicit in mjINT_EULER and mjINT_RK4's stages, linearised with the
 *     rest of the bias force's velocity derivative in mjINT_IMPLICIT);
 *   - read-back: mj_kinematics, mj_comPos and mj_comVel on the current
 *     qpos and qvel (mj_step leaves them at the start of the step), then
 *     xpos, xquat and mj_objectVelocity at the body's origin (= its COM) in
 *     world orientation: (omega, v), both world frame.
 * 2-D scenes map as they are: their bodies turn about z (a 2-D body's
 * moments about x and y are half its z moment, which never act in planar
 * motion), their hinges are about z and gravity lies in the plane.
 *
 * Contacts. Each body's shape is a geom in its body frame: box (size = the
 * half extents), sphere, capsule (fromto (0, -l, 0) .. (0, l, 0): MuJoCo's
 * capsule lies along its geom's z, this puts it along the body's y); a body
 * without a shape has no geom. Geoms never set the inertia (compiler
 * inertiafromgeom false: the <inertial> above is the body's). Each plane
 * collider is a plane geom on the world body at offset n, its z axis (the
 * plane geom's normal: solid below z = 0) along n (zaxis), so the half-space
 * n.x >= offset is outside; a sphere collider a world sphere geom (the
 * bodies outside it; inside is refused: a geom is solid), a box collider a
 * world box geom. Who meets whom, by contype/conaffinity (a pair collides
 * when contype1 & conaffinity2 or contype2 & conaffinity1): world geoms
 * contype 1 conaffinity 2, body geoms contype 2 and conaffinity 1, or 3
 * with contact.pairs so that body geoms also meet each other. MuJoCo drops
 * the pairs of a body and its parent (filterparent) except when the parent
 * is the world, so free bodies (children of the world) meet the world's
 * geoms; a jointed child never meets its parent's geom.
 *
 * Every geom carries the same contact parameters, so every combine rule
 * (friction: the larger of the two; solref, solimp: mixed by solmix, equal
 * here) returns them:
 *   - condim 3 (normal and sliding friction; no torsional or rolling
 *     friction, 4 and 6, which the scenes' Coulomb contact has not), or 1
 *     (frictionless) when mu = 0, which MuJoCo would raise to its least
 *     friction 1e-5 (mjMINMU); friction (mu, 0, 0); margin 0 and gap 0 (a contact exists while the
 *     shapes overlap); priority 0, solmix 1;
 *   - MuJoCo's contact is soft: a constraint row with violation r (< 0:
 *     overlap) and speed v reaches acceleration a1 with
 *       a1 + d (b v + k r) = (1 - d) a0
 *     (a0 the unconstrained acceleration, d the impedance solimp). With
 *     dmin = dmax = d (no dependence on the overlap) and solref in its direct
 *     form (-K, -B), b = B/d and k = K/d^2, so under no other force a
 *     contact is a unit-mass spring and damper, r'' = -B r' - K r: omega0 =
 *     sqrt(K), damping ratio zeta = B / (2 omega0). The adapter writes
 *     K = 1/T^2, B = 2 zeta / T (T = timeconst: with zeta = 1 that is
 *     MuJoCo's default solref (0.02, 1)). The (1 - d) a0 leak is what makes
 *     a held contact creep and sink: one row held against g sinks by
 *     (1 - d) g / (d K) (a box's four corners, sixteen pyramid edges,
 *     share the load and sink 1/26 of that: 1.5e-8 m, measured), and
 *     friction holding a tangential pull a0_t lets it slide at about
 *     (1 - d) a0_t / (d B) (3.2e-6 m/s on the 30 degree slope, measured);
 *     d = 0.9999 (MuJoCo's largest; its default is 0.9 rising to 0.95 over
 *     1 mm) makes both 1/500 of the default's;
 *   - restitution (MuJoCo has no coefficient): the contact is a spring and
 *     damper that pushes and never pulls, so the body leaves when the force
 *     K r + B r' reaches zero, not when r does. From r(0) = 0, r'(0) = -v0:
 *     r = -(v0/wd) e^(-zeta w0 t) sin(wd t), wd = w0 sqrt(1 - zeta^2); the
 *     force vanishes at wd t = pi - 2 asin(zeta) = 2 acos(zeta), where the
 *     speed is v0 e^(-zeta w0 t), so
 *       e = exp(-2 zeta acos(zeta) / sqrt(1 - zeta^2))
 *     (1 at zeta = 0, exp(-2) = 0.135 at zeta = 1: a critically damped
 *     contact spring still throws the body back). The adapter inverts it
 *     (mujoco_damping_ratio, bisection); e <= exp(-2) takes zeta = 1, so an
 *     impact with e = 0 leaves with up to 0.135 of its approach speed (less
 *     under a steady load such as gravity): more damping B = 2 zeta / T is
 *     explicit in the step and unsettles it once h B > 2;
 *   - solver: Newton (MuJoCo's default), iterations 100, tolerance 1e-8,
 *     noslip iterations 0 (all MuJoCo's defaults, written out), impratio 1,
 *     cone pyramidal (MuJoCo's default: condim 3 gives four edges
 *     n +- mu t1, n +- mu t2 in the contact frame MuJoCo makes from the
 *     normal) or elliptic (option cone); MuJoCo 2.2 has no continuous
 *     collision detection (multiccd, several points per convex pair, off:
 *     the box pairs have their own functions);
 *   - the step: MuJoCo's safety clamp of the time constant (refsafe:
 *     T >= 2 h) acts on a positive solref only; the direct one would go
 *     unstable once h B or h w0 reaches 2 (measured: the ten-box stack
 *     explodes at h = 0.02 s), so the adapter's step rewrites the geoms'
 *     solref with T = max(timeconst, 2 h) (mujoco_adapter.c, step_solref).
 */
#include "mujoco_bodies.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mujoco_put(mujoco_text *t, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        const int n = t->failed ? 0 : vsnprintf(t->s + t->length, t->capacity - t->length, fmt, ap);
        va_end(ap);
        if (t->failed || n < 0) {
            t->failed = 1;
            return;
        }
        if ((size_t)n < t->capacity - t->length) {
            t->length += (size_t)n;
            return;
        }
        char *bigger = realloc(t->s, 2 * t->capacity + (size_t)n + 1);
        if (!bigger) {
            t->failed = 1;
            return;
        }
        t->s = bigger;
        t->capacity = 2 * t->capacity + (size_t)n + 1;
    }
}

size_t mujoco_scene_body_count(const sb_scene *s)
{
    const size_t needed = offsetof(sb_scene, joints) + sizeof s->joints;
    return s->struct_size >= needed ? s->body_count : 0;
}

void mujoco_tree_free(mujoco_tree *tree)
{
    free(tree->parent), free(tree->joint), free(tree->body_id);
    tree->parent = tree->joint = tree->body_id = NULL;
}

mujoco_contact_settings mujoco_contact_settings_default(void)
{
    return (mujoco_contact_settings){0, 0.9999, 0.02};
}

/* e(zeta) of the opening comment, and its inverse on [0, 1] */
static double restitution_of(double zeta)
{
    return zeta >= 1.0 ? exp(-2.0) : exp(-2.0 * zeta * acos(zeta) / sqrt(1.0 - zeta * zeta));
}

double mujoco_damping_ratio(double restitution)
{
    if (restitution >= 1.0)
        return 0.0;
    if (restitution <= exp(-2.0))
        return 1.0;
    double lo = 0.0, hi = 1.0; /* e falls as zeta grows */
    for (int k = 0; k < 100; ++k) {
        const double mid = 0.5 * (lo + hi);
        if (restitution_of(mid) > restitution)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* ---- small vector algebra (MuJoCo's quaternions: (w, x, y, z)) ------------ */

static void sub3(const double a[3], const double b[3], double r[3])
{
    for (int k = 0; k < 3; ++k)
        r[k] = a[k] - b[k];
}

static void cross3(const double a[3], const double b[3], double r[3])
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm3(const double a[3]) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

/* v (world) in the frame whose orientation is q: q^-1 v q */
static void to_frame(const double q[4], const double v[3], double r[3])
{
    double inverse[4];
    mju_negQuat(inverse, q);
    mju_rotVecQuat(r, v, inverse);
}

/* ---- the tree ---------------------------------------------------------------- */

/* Walks from the world (then from each free root) along the joints: fills
 * tree->parent and tree->joint. -1 with the reason for a loop, -2 for a
 * joint naming no body of the scene (a hand-built scene: the loader refuses
 * it first), -3 out of memory. */
static int find_tree(const sb_scene *s, mujoco_tree *t, char *err, size_t err_size)
{
    const size_t n = t->count;
    int *queue = malloc(sizeof(int) * (n ? n : 1));
    char *used = calloc(s->joint_count ? s->joint_count : 1, 1);
    if (!queue || !used) {
        free(queue), free(used);
        snprintf(err, err_size, "out of memory for the tree of %zu bodies", n);
        return -3;
    }
    for (size_t i = 0; i < n; ++i)
        t->parent[i] = -2, t->joint[i] = -1; /* -2: not reached yet */
    size_t head = 0, tail = 0;
    int failed = 0;
    for (size_t j = 0; j < s->joint_count && !failed; ++j) {
        const sb_joint *jt = &s->joints[j];
        if (jt->a >= n || (jt->b != SB_WORLD && jt->b >= n) || jt->a == jt->b ||
            (jt->type != SB_JOINT_HINGE && jt->type != SB_JOINT_BALL)) {
            snprintf(err, err_size, "joint %zu is not a hinge or ball between two of the scene's %zu bodies", j, n);
            failed = 2;
        }
    }
    for (size_t j = 0; j < s->joint_count && !failed; ++j) {
        const sb_joint *jt = &s->joints[j];
        if (jt->b != SB_WORLD)
            continue;
        if (t->parent[jt->a] != -2) {
            snprintf(err, err_size,
                     "joint %zu joins body %u to the world a second time: a loop, and MuJoCo's reduced coordinates need "
                     "a tree",
                     j, jt->a);
            failed = 1;
            break;
        }
        used[j] = 1;
        t->parent[jt->a] = -1, t->joint[jt->a] = (int)j;
        queue[tail++] = (int)jt->a;
    }
    size_t next_root = 0;
    while (!failed) {
        if (head == tail) { /* a part no chain from the world reaches: a free root */
            while (next_root < n && t->parent[next_root] != -2)
                ++next_root;
            if (next_root == n)
                break;
            t->parent[next_root] = -1;
            queue[tail++] = (int)next_root;
        }
        const int u = queue[head++];
        for (size_t j = 0; j < s->joint_count && !failed; ++j) {
            const sb_joint *jt = &s->joints[j];
            if (used[j] || jt->b == SB_WORLD || ((int)jt->a != u && (int)jt->b != u))
                continue;
            const int other = (int)jt->a == u ? (int)jt->b : (int)jt->a;
            if (t->parent[other] != -2) {
                snprintf(err, err_size,
                         "joint %zu (bodies %u and %u) closes a loop: MuJoCo's reduced coordinates need a tree", j,
                         jt->a, jt->b);
                failed = 1;
                break;
            }
            used[j] = 1;
            t->parent[other] = u, t->joint[other] = (int)j;
            queue[tail++] = other;
        }
    }
    free(queue), free(used);
    return failed == 2 ? -2 : failed ? -1 : 0;
}

/* The scene's velocities must be ones the joints allow: the child's COM
 * moves as v_parent + w_parent x (anchor - x_parent) + w_child x (x_child -
 * anchor), and a hinge's relative omega lies along its axis. Non-zero with
 * the reason when they do not (1e-9 of the velocities' scale: the scenes'
 * 17 digits hold them to ~1e-16). */
static int check_velocities(const sb_scene *s, const mujoco_tree *t, char *err, size_t err_size)
{
    static const double zero[3] = {0, 0, 0};
    for (size_t i = 0; i < t->count; ++i) {
        if (t->joint[i] < 0)
            continue;
        const sb_joint *jt = &s->joints[t->joint[i]];
        const sb_body *c = &s->bodies[i];
        const sb_body *p = t->parent[i] >= 0 ? &s->bodies[t->parent[i]] : NULL;
        const double *vp = p ? p->v : zero, *wp = p ? p->omega : zero;
        double arm_p[3], arm_c[3], turn_p[3], turn_c[3], gap[3], relative[3];
        sub3(jt->anchor, p ? p->x : jt->anchor, arm_p);
        sub3(c->x, jt->anchor, arm_c);
        cross3(wp, arm_p, turn_p);
        cross3(c->omega, arm_c, turn_c);
        for (int k = 0; k < 3; ++k)
            gap[k] = c->v[k] - (vp[k] + turn_p[k] + turn_c[k]);
        sub3(c->omega, wp, relative);
        const double scale = 1.0 + norm3(c->v) + norm3(vp) + norm3(turn_p) + norm3(turn_c);
        if (norm3(gap) > 1e-9 * scale) {
            snprintf(err, err_size,
                     "body %zu's velocity breaks joint %d by %.3g m/s: MuJoCo's reduced coordinates cannot hold it", i,
                     t->joint[i], norm3(gap));
            return -1;
        }
        double off_axis[3];
        cross3(relative, jt->axis, off_axis);
        if (jt->type == SB_JOINT_HINGE && norm3(off_axis) > 1e-9 * (1.0 + norm3(c->omega) + norm3(wp))) {
            snprintf(err, err_size,
                     "body %zu turns off the axis of hinge %d by %.3g rad/s: MuJoCo's reduced coordinates cannot "
                     "hold it",
                     i, t->joint[i], norm3(off_axis));
            return -1;
        }
    }
    return 0;
}

/* MuJoCo 2.2's XML parser (tinyxml2) nests elements at most 100 deep: a
 * chain deeper than MJCF_PART_DEPTH bodies goes on in another file of the
 * virtual file system, <include>d inside its parent (MuJoCo splices an
 * included file's children in place, so the model is the same). */
#define MJCF_PART_DEPTH 64

typedef struct writer {
    const sb_scene *s;
    const mujoco_tree *tree;
    int *first_child, *next_sibling; /* per body, -1: none */
    mujoco_files *files;
    int contacts;                    /* the scene has colliders or contact.pairs: geoms */
    char surface[400];               /* every geom's contact attributes (the opening comment) */
} writer;

static size_t new_part(mujoco_files *f)
{
    if (f->count == f->capacity) {
        const size_t capacity = 2 * f->capacity + 4;
        mujoco_text *bigger = realloc(f->part, capacity * sizeof *bigger);
        if (!bigger) {
            f->failed = 1;
            return 0;
        }
        f->part = bigger, f->capacity = capacity;
    }
    f->part[f->count] = (mujoco_text){malloc(4096), 0, 4096, 0};
    if (!f->part[f->count].s)
        f->failed = 1;
    return f->count++;
}

/* One body, its joint and, nested inside it, its children, into part `part`. */
static void put_body(writer *w, size_t part, size_t i, int depth)
{
    if (w->files->failed)
        return;
    const sb_scene *s = w->s;
    const sb_body *b = &s->bodies[i];
    const int parent = w->tree->parent[i];
    double pos[3], quat[4];
    if (parent < 0) {
        memcpy(pos, b->x, sizeof pos);
        memcpy(quat, b->q, sizeof quat);
    } else { /* relative to the parent: R_p^T (x - x_p), q_p^-1 q */
        const sb_body *p = &s->bodies[parent];
        double d[3], inverse[4];
        sub3(b->x, p->x, d);
        to_frame(p->q, d, pos);
        mju_negQuat(inverse, p->q);
        mju_mulQuat(quat, inverse, b->q);
    }
    const int indent = 2 * depth + 4;
    mujoco_put(&w->files->part[part], "%*s<body name=\"b%zu\" pos=\"%.17g %.17g %.17g\" quat=\"%.17g %.17g %.17g %.17g\">\n",
               indent, "", i, pos[0], pos[1], pos[2], quat[0], quat[1], quat[2], quat[3]);
    if (w->tree->joint[i] < 0) {
        mujoco_put(&w->files->part[part], "%*s  <freejoint/>\n", indent, "");
    } else {
        const sb_joint *jt = &s->joints[w->tree->joint[i]];
        double arm[3], at[3], axis[3];
        sub3(jt->anchor, b->x, arm);
        to_frame(b->q, arm, at);
        if (jt->type == SB_JOINT_HINGE) {
            to_frame(b->q, jt->axis, axis);
            mujoco_put(&w->files->part[part],
                       "%*s  <joint type=\"hinge\" pos=\"%.17g %.17g %.17g\" axis=\"%.17g %.17g %.17g\"/>\n", indent, "",
                       at[0], at[1], at[2], axis[0], axis[1], axis[2]);
        } else {
            mujoco_put(&w->files->part[part], "%*s  <joint type=\"ball\" pos=\"%.17g %.17g %.17g\"/>\n", indent, "",
                       at[0], at[1], at[2]);
        }
    }
    const double *f = b->inertia_frame;
    mujoco_put(&w->files->part[part],
               "%*s  <inertial pos=\"0 0 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\" "
               "quat=\"%.17g %.17g %.17g %.17g\"/>\n",
               indent, "", b->mass, b->inertia[0], b->inertia[1], b->inertia[2], f[0], f[1], f[2], f[3]);
    const sb_shape *shape = &b->shape;
    if (w->contacts && shape->type != SB_SHAPE_NONE) {
        const char *type = shape->type == SB_SHAPE_BOX ? "box" : shape->type == SB_SHAPE_SPHERE ? "sphere" : "capsule";
        mujoco_put(&w->files->part[part], "%*s  <geom name=\"g%zu\" type=\"%s\" contype=\"2\" conaffinity=\"%d\" %s", indent,
                   "", i, type, s->contact.pairs ? 3 : 1, w->surface);
        if (shape->type == SB_SHAPE_BOX)
            mujoco_put(&w->files->part[part], " size=\"%.17g %.17g %.17g\"/>\n", shape->half_extents[0],
                       shape->half_extents[1], shape->half_extents[2]);
        else if (shape->type == SB_SHAPE_SPHERE)
            mujoco_put(&w->files->part[part], " size=\"%.17g\"/>\n", shape->radius);
        else /* along the body's y */
            mujoco_put(&w->files->part[part], " size=\"%.17g\" fromto=\"0 %.17g 0 0 %.17g 0\"/>\n", shape->radius,
                       -shape->half_length, shape->half_length);
    }
    if (w->first_child[i] >= 0 && depth + 1 >= MJCF_PART_DEPTH) {
        const size_t more = new_part(w->files);
        if (w->files->failed)
            return;
        mujoco_put(&w->files->part[part], "%*s  <include file=\"part%zu.xml\"/>\n", indent, "", more);
        mujoco_put(&w->files->part[more], "<mujoco>\n");
        for (int k = w->first_child[i]; k >= 0; k = w->next_sibling[k])
            put_body(w, more, (size_t)k, 0);
        mujoco_put(&w->files->part[more], "</mujoco>\n");
    } else {
        for (int k = w->first_child[i]; k >= 0; k = w->next_sibling[k])
            put_body(w, part, (size_t)k, depth + 1);
    }
    mujoco_put(&w->files->part[part], "%*s</body>\n", indent, "");
}

void mujoco_files_free(mujoco_files *f)
{
    for (size_t k = 0; k < f->count; ++k)
        free(f->part[k].s);
    free(f->part);
    *f = (mujoco_files){0};
}

/* The scene's colliders as geoms of the world body (the opening comment). */
static void put_colliders(writer *w)
{
    const sb_scene *s = w->s;
    mujoco_text *t = &w->files->part[0];
    for (size_t k = 0; k < s->collider_count; ++k) {
        const sb_collider *c = &s->colliders[k];
        mujoco_put(t, "    <geom name=\"c%zu\" contype=\"1\" conaffinity=\"2\" %s", k, w->surface);
        if (c->type == SB_COLLIDER_PLANE)
            mujoco_put(t, " type=\"plane\" size=\"0 0 1\" pos=\"%.17g %.17g %.17g\" zaxis=\"%.17g %.17g %.17g\"/>\n",
                       c->offset * c->normal[0], c->offset * c->normal[1], c->offset * c->normal[2], c->normal[0],
                       c->normal[1], c->normal[2]);
        else if (c->type == SB_COLLIDER_SPHERE)
            mujoco_put(t, " type=\"sphere\" size=\"%.17g\" pos=\"%.17g %.17g %.17g\"/>\n", c->radius, c->center[0],
                       c->center[1], c->center[2]);
        else
            mujoco_put(t, " type=\"box\" size=\"%.17g %.17g %.17g\" pos=\"%.17g %.17g %.17g\"/>\n",
                       0.5 * (c->max[0] - c->min[0]), 0.5 * (c->max[1] - c->min[1]), 0.5 * (c->max[2] - c->min[2]),
                       0.5 * (c->max[0] + c->min[0]), 0.5 * (c->max[1] + c->min[1]), 0.5 * (c->max[2] + c->min[2]));
    }
}

/* What the contacts cannot express: non-zero with the reason. */
static int check_contacts(const sb_scene *s, char *err, size_t err_size)
{
    if (s->dim == 2) {
        snprintf(err, err_size,
                 "engine mujoco's contacts are 3-D: a 2-D scene's bodies are free 3-D bodies that only symmetry "
                 "would keep in the plane, and its boxes have no depth");
        return -1;
    }
    for (size_t k = 0; k < s->collider_count; ++k)
        if (s->colliders[k].type == SB_COLLIDER_SPHERE && s->colliders[k].inside) {
            snprintf(err, err_size,
                     "engine mujoco cannot express collider %zu: bodies inside a sphere (a MuJoCo geom is solid)", k);
            return -1;
        }
    return 0;
}

int mujoco_bodies_mjcf(const sb_scene *s, const char *integrator, const mujoco_contact_settings *contact,
                       mujoco_tree *tree, mujoco_files *files, sb_status *status, char *err, size_t err_size)
{
    const size_t n = mujoco_scene_body_count(s);
    *files = (mujoco_files){0};
    tree->count = n;
    tree->parent = malloc(sizeof(int) * (n ? n : 1));
    tree->joint = malloc(sizeof(int) * (n ? n : 1));
    tree->body_id = malloc(sizeof(int) * (n ? n : 1));
    *status = SB_ERR_NOMEM;
    if (!tree->parent || !tree->joint || !tree->body_id) {
        snprintf(err, err_size, "out of memory for the tree of %zu bodies", n);
        return -1;
    }
    const int walk = find_tree(s, tree, err, err_size);
    *status = walk == -2 ? SB_ERR_INVALID : walk == -3 ? SB_ERR_NOMEM : SB_ERR_UNSUPPORTED;
    const int contacts = s->collider_count > 0 || s->contact.pairs;
    if (walk != 0 || check_velocities(s, tree, err, err_size) != 0 || (contacts && check_contacts(s, err, err_size)))
        return -1;
    *status = SB_ERR_NOMEM;
    writer w = {s, tree, malloc(sizeof(int) * (n ? n : 1)), malloc(sizeof(int) * (n ? n : 1)), files, contacts, ""};
    /* solref (-K, -B), solimp (d, d, ...): the opening comment */
    const double T = contact->timeconst, d = contact->impedance;
    const double zeta = mujoco_damping_ratio(s->contact.restitution);
    snprintf(w.surface, sizeof w.surface,
             "condim=\"%d\" friction=\"%.17g 0 0\" solref=\"%.17g %.17g\" solimp=\"%.17g %.17g 0.001 0.5 2\" "
             "margin=\"0\" gap=\"0\" priority=\"0\" solmix=\"1\"",
             s->contact.friction > 0.0 ? 3 : 1, s->contact.friction, -1.0 / (T * T), -2.0 * zeta / T, d, d);
    if (!w.first_child || !w.next_sibling) {
        free(w.first_child), free(w.next_sibling);
        snprintf(err, err_size, "out of memory for the model of %zu bodies", n);
        return -1;
    }
    for (size_t i = 0; i < n; ++i)
        w.first_child[i] = w.next_sibling[i] = -1;
    for (size_t i = n; i-- > 0;) /* children in scene order */
        if (tree->parent[i] >= 0)
            w.next_sibling[i] = w.first_child[tree->parent[i]], w.first_child[tree->parent[i]] = (int)i;
    new_part(files);
    const double gz = s->dim == 3 ? s->gravity[2] : 0.0;
    if (!files->failed && !contacts)
        mujoco_put(&files->part[0],
                   "<mujoco model=\"stepbench_bodies\">\n"
                   "  <option gravity=\"%.17g %.17g %.17g\" timestep=\"0.001\" integrator=\"%s\">\n"
                   "    <flag contact=\"disable\"/>\n  </option>\n  <worldbody>\n",
                   s->gravity[0], s->gravity[1], gz, integrator);
    if (!files->failed && contacts) {
        mujoco_put(&files->part[0],
                   "<mujoco model=\"stepbench_bodies\">\n  <compiler inertiafromgeom=\"false\"/>\n"
                   "  <option gravity=\"%.17g %.17g %.17g\" timestep=\"0.001\" integrator=\"%s\" cone=\"%s\" "
                   "impratio=\"1\" solver=\"Newton\" iterations=\"100\" tolerance=\"1e-8\" "
                   "noslip_iterations=\"0\">\n"
                   "    <flag contact=\"enable\" multiccd=\"disable\" filterparent=\"enable\" refsafe=\"enable\"/>\n"
                   "  </option>\n  <worldbody>\n",
                   s->gravity[0], s->gravity[1], gz, integrator, contact->elliptic ? "elliptic" : "pyramidal");
        put_colliders(&w);
    }
    for (size_t i = 0; i < n && !files->failed; ++i)
        if (tree->parent[i] < 0)
            put_body(&w, 0, i, 0);
    if (!files->failed)
        mujoco_put(&files->part[0], "  </worldbody>\n</mujoco>\n");
    free(w.first_child), free(w.next_sibling);
    for (size_t k = 0; k < files->count; ++k)
        files->failed |= files->part[k].failed;
    if (files->failed) {
        mujoco_files_free(files);
        snprintf(err, err_size, "out of memory for the model of %zu bodies", n);
        return -1;
    }
    *status = SB_OK;
    return 0;
}

int mujoco_tree_attach(mujoco_tree *tree, const sb_scene *s, const mjModel *m, mjData *d, char *err, size_t err_size)
{
    static const double zero[3] = {0, 0, 0};
    for (size_t i = 0; i < tree->count; ++i) {
        char name[32];
        snprintf(name, sizeof name, "b%zu", i);
        const int id = mj_name2id(m, mjOBJ_BODY, name);
        if (id < 0 || m->body_jntnum[id] != 1) {
            snprintf(err, err_size, "MuJoCo's model lost body %zu or its joint", i);
            return -1;
        }
        tree->body_id[i] = id;
        const sb_body *b = &s->bodies[i];
        const int dof = m->jnt_dofadr[m->body_jntadr[id]];
        if (tree->joint[i] < 0) { /* free: world v, body-frame omega */
            double w[3];
            to_frame(b->q, b->omega, w);
            for (int k = 0; k < 3; ++k)
                d->qvel[dof + k] = b->v[k], d->qvel[dof + 3 + k] = w[k];
            continue;
        }
        const sb_joint *jt = &s->joints[tree->joint[i]];
        const double *wp = tree->parent[i] >= 0 ? s->bodies[tree->parent[i]].omega : zero;
        double relative[3];
        sub3(b->omega, wp, relative);
        if (jt->type == SB_JOINT_HINGE) {
            d->qvel[dof] = relative[0] * jt->axis[0] + relative[1] * jt->axis[1] + relative[2] * jt->axis[2];
        } else {
            double w[3];
            to_frame(b->q, relative, w);
            for (int k = 0; k < 3; ++k)
                d->qvel[dof + k] = w[k];
        }
    }
    return 0;
}

void mujoco_bodies_read(const mujoco_tree *tree, const mjModel *m, mjData *d, sb_body_state *out)
{
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_comVel(m, d);
    for (size_t i = 0; i < tree->count; ++i) {
        const int id = tree->body_id[i];
        mjtNum velocity[6]; /* (omega, v) at the body's origin, world orientation */
        mj_objectVelocity(m, d, mjOBJ_BODY, id, velocity, 0);
        for (int k = 0; k < 3; ++k) {
            out[i].x[k] = d->xpos[3 * id + k];
            out[i].omega[k] = velocity[k];
            out[i].v[k] = velocity[3 + k];
        }
        for (int k = 0; k < 4; ++k)
            out[i].q[k] = d->xquat[4 * id + k];
    }
}
