/* Rigid spheres in contact: sequential impulses on a semi-implicit Euler
 * step (the scheme of Box2D's and Bullet's sequential-impulse solvers,
 * Catto 2005; here without warm starting or accumulated impulses).
 *
 * One step of h:
 *   1. v += h g, w += h I^-1 (-w x I w)      (the free step's velocity part)
 *   2. every contact that approaches gets an impulse at its contact point
 *      (below), contact by contact in a fixed order, in passes until none
 *      approaches (at most MAX_PASSES). A contact between touching balls is
 *      a binary collision, so a row of touching balls passes the striker's
 *      momentum along one pair at a time: Newton's cradle, not a block.
 *   3. x += h v, q <- q exp(h w / 2)         (as symplectic_euler does)
 *   4. what still overlaps is pushed apart along its normal, each body by
 *      its share of the inverse mass, in passes (at most MAX_PASSES) until
 *      no overlap exceeds PROJECT_TOL; velocities untouched.
 *
 * A contact: body a, body b (or a static plane), unit normal n from b to a,
 * contact point at r_a from a's centre and r_b from b's. Its relative
 * velocity at the point is u = (v_a + w_a x r_a) - (v_b + w_b x r_b). An
 * impulse J on a (-J on b) changes it by K J, with
 *   K = (1/m_a + 1/m_b) 1 - [r_a]x I_a^-1 [r_a]x - [r_b]x I_b^-1 [r_b]x
 * (dv = J/m, dw = I^-1 (r x J), d(w x r) = -r x I^-1 (r x J)); along a unit
 * direction d the effective inverse mass is
 *   d.K d = 1/m_a + 1/m_b + (r_a x d).I_a^-1 (r_a x d) + (r_b x d).I_b^-1 (r_b x d).
 *   - Normal: u_n = u.n < 0 approaches. Newton's restitution asks u_n' = -e u_n,
 *     so j_n = -(1 + e) u_n / (n.K n). (For a sphere r is along n: n.K n =
 *     1/m_a + 1/m_b, and the normal impulse turns neither ball.)
 *   - Friction, after the normal impulse: the slip u_t = u - (u.n) n. The
 *     impulse that stops it along t = u_t/|u_t| is |u_t| / (t.K t); Coulomb
 *     bounds it by mu j_n, so j_t = min(|u_t| / (t.K t), mu j_n) against the
 *     slip: a cone (the bound is on the tangent impulse's length, in the
 *     slip's own direction), not a pyramid of two axes. For a sphere of
 *     I = k m r^2 on a plane t.K t = (1 + 1/k)/m: rolling down a slope then
 *     comes out at a = g sin(theta) / (1 + k) = (5/7) g sin(theta) exactly,
 *     and a slide stops slipping within the step it should.
 * Friction takes the same pass's j_n (nothing is accumulated), which is
 * exact for one contact per body and first order in h otherwise.
 */
#include "sphere_contacts.h"
/* Bodies with no shape are free bodies here (they collide with nothing), so
 * on a scene without contacts the step is symplectic_euler's. */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/quaternion.h"
#include "stepbench/sphere_tree.h"

enum { MAX_PASSES = 256 };      /* a row of N balls in the worst order needs N - 1 passes */
#define CONTACT_TOL 1e-9        /* a gap below this fraction of the radii is a contact */
#define PROJECT_TOL 1e-12       /* overlap left by the projection, fraction of the radii */
#define APPROACH_TOL 1e-12      /* m/s: a normal velocity below -this approaches */

typedef struct contact {
    size_t a, b;  /* b == SIZE_MAX: the static plane `plane` */
    size_t plane;
} contact;

struct sb_sphere_contacts {
    const sb_scene *scene;
    size_t n;
    double *centers, *radii; /* for the sphere tree: 3 n and n */
    contact *list;
    size_t count, capacity;
    sb_pair_list pairs;
};

static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross(const double a[3], const double b[3], double out[3])
{
    const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(out, c, sizeof c);
}

sb_sphere_contacts *sb_sphere_contacts_create(const sb_scene *s, int *unsupported, char *err, size_t err_size)
{
    *unsupported = 1;
    const char *beside = s->joint_count ? "joints" : s->particle_count ? "particles" : s->spring_count ? "springs"
                         : s->drag > 0.0 ? "drag" : NULL;
    if (beside) {
        snprintf(err, err_size, "method %s steps rigid spheres and planes only: no %s", SB_SEQUENTIAL_IMPULSES,
                 beside);
        return NULL;
    }
    static const char *const shapes[] = {"no shape", "sphere", "box", "capsule"};
    for (size_t i = 0; i < s->body_count; ++i)
        if (s->bodies[i].shape.type != SB_SHAPE_SPHERE && s->bodies[i].shape.type != SB_SHAPE_NONE) {
            const unsigned t = (unsigned)s->bodies[i].shape.type;
            snprintf(err, err_size, "method %s cannot express body %zu: a %s (only spheres collide)",
                     SB_SEQUENTIAL_IMPULSES, i, t < 4 ? shapes[t] : "shape");
            return NULL;
        }
    for (size_t i = 0; i < s->collider_count; ++i)
        if (s->colliders[i].type != SB_COLLIDER_PLANE) {
            snprintf(err, err_size, "method %s cannot express collider %zu: a %s collider (only planes)",
                     SB_SEQUENTIAL_IMPULSES, i, s->colliders[i].type == SB_COLLIDER_SPHERE ? "sphere" : "box");
            return NULL;
        }
    *unsupported = 0;
    sb_sphere_contacts *c = calloc(1, sizeof *c);
    const size_t n = s->body_count ? s->body_count : 1;
    if (c) {
        c->centers = calloc(3 * n, sizeof(double));
        c->radii = calloc(n, sizeof(double));
    }
    if (!c || !c->centers || !c->radii) {
        sb_sphere_contacts_destroy(c);
        snprintf(err, err_size, "out of memory for %zu bodies", s->body_count);
        return NULL;
    }
    c->scene = s;
    c->n = s->body_count;
    return c;
}

void sb_sphere_contacts_destroy(sb_sphere_contacts *c)
{
    if (!c)
        return;
    free(c->centers);
    free(c->radii);
    free(c->list);
    sb_pair_list_free(&c->pairs);
    free(c);
}

/* A body with no shape collides with nothing (scene.h): radius 0, no contacts. */
static int collides(const sb_sphere_contacts *c, size_t i)
{
    return c->scene->bodies[i].shape.type == SB_SHAPE_SPHERE;
}

static double radius(const sb_sphere_contacts *c, size_t i)
{
    return collides(c, i) ? c->scene->bodies[i].shape.radius : 0.0;
}

/* A contact's normal (from b to a), arms r_a, r_b and gap (< 0: overlap). */
static double geometry(const sb_sphere_contacts *c, const sb_rigid_body *bodies, const contact *k, double n[3],
                       double ra[3], double rb[3])
{
    const double *xa = bodies[k->a].state.x, r = radius(c, k->a);
    if (k->b == SIZE_MAX) {
        const sb_collider *p = &c->scene->colliders[k->plane];
        memcpy(n, p->normal, 3 * sizeof(double));
        for (int d = 0; d < 3; ++d) {
            ra[d] = -r * n[d];
            rb[d] = 0.0;
        }
        return dot(n, xa) - p->offset - r;
    }
    const double *xb = bodies[k->b].state.x, r2 = radius(c, k->b);
    double d3[3] = {xa[0] - xb[0], xa[1] - xb[1], xa[2] - xb[2]};
    const double dist = sqrt(dot(d3, d3));
    for (int d = 0; d < 3; ++d) {
        n[d] = dist > 0.0 ? d3[d] / dist : (d == 0);
        ra[d] = -r * n[d];
        rb[d] = r2 * n[d];
    }
    return dist - r - r2;
}

static void add(sb_sphere_contacts *c, size_t a, size_t b, size_t plane)
{
    if (c->count == c->capacity) {
        const size_t cap = c->capacity ? 2 * c->capacity : 16;
        contact *grown = realloc(c->list, cap * sizeof *grown);
        if (!grown)
            return; /* out of memory: the contact is missed, the step goes on */
        c->list = grown;
        c->capacity = cap;
    }
    c->list[c->count++] = (contact){a, b, plane};
}

/* Every sphere-plane and (contact.pairs) sphere-sphere contact closer than
 * `slack` of the radii: planes by their signed distance, pairs by the
 * sphere tree over the balls grown by that slack. */
static void find_contacts(sb_sphere_contacts *c, const sb_rigid_body *bodies, double slack)
{
    c->count = 0;
    double n[3], ra[3], rb[3];
    for (size_t i = 0; i < c->n; ++i)
        for (size_t p = 0; collides(c, i) && p < c->scene->collider_count; ++p) {
            contact k = {i, SIZE_MAX, p};
            if (geometry(c, bodies, &k, n, ra, rb) <= slack * radius(c, i))
                add(c, i, SIZE_MAX, p);
        }
    if (!c->scene->contact.pairs || c->n < 2)
        return;
    for (size_t i = 0; i < c->n; ++i) {
        memcpy(c->centers + 3 * i, bodies[i].state.x, 3 * sizeof(double));
        c->radii[i] = radius(c, i) * (1.0 + slack);
    }
    sb_sphere_tree tree;
    c->pairs.count = 0;
    if (sb_sphere_tree_build(&tree, 3, c->n, c->centers, c->radii) != 0)
        return;
    sb_sphere_tree_self_pairs(&tree, &c->pairs, NULL);
    sb_sphere_tree_free(&tree);
    sb_pair_list_sort(&c->pairs);
    for (size_t k = 0; k < c->pairs.count; ++k) {
        const size_t i = c->pairs.pairs[2 * k], j = c->pairs.pairs[2 * k + 1];
        if (collides(c, i) && collides(c, j))
            add(c, i, j, 0);
    }
}

/* World-frame I^-1 y of a principal-frame body: q diag(1/I) q^-1 y. */
static void inverse_inertia(const sb_rigid_body *b, const double y[3], double out[3])
{
    double local[3];
    sb_quat_rotate_inverse(b->state.q, y, local);
    for (int d = 0; d < 3; ++d)
        local[d] /= b->inertia[d];
    sb_quat_rotate(b->state.q, local, out);
}

/* The velocity of a body's point at arm r (world): v + w x r. */
static void point_velocity(const sb_rigid_body *b, const double r[3], double out[3])
{
    double w[3], wr[3];
    sb_quat_rotate(b->state.q, b->state.omega, w);
    cross(w, r, wr);
    for (int d = 0; d < 3; ++d)
        out[d] = b->state.v[d] + wr[d];
}

/* (r x d) . I^-1 (r x d): the rotation's share of d.K d. */
static double turn_share(const sb_rigid_body *b, const double r[3], const double d[3])
{
    double rd[3], irc[3];
    cross(r, d, rd);
    inverse_inertia(b, rd, irc);
    return dot(rd, irc);
}

/* J at arm r, times sign: dv = J/m, dw = I^-1 (r x J) (w kept in the body frame). */
static void apply(sb_rigid_body *b, const double r[3], const double J[3], double sign)
{
    double torque[3], dw[3];
    cross(r, J, torque);
    sb_quat_rotate_inverse(b->state.q, torque, dw);
    for (int d = 0; d < 3; ++d) {
        b->state.v[d] += sign * J[d] / b->mass;
        b->state.omega[d] += sign * dw[d] / b->inertia[d];
    }
}

/* One contact's impulse (the derivation above); 1 if it approached. */
static int resolve(const sb_sphere_contacts *c, sb_rigid_body *bodies, const contact *k)
{
    const double e = c->scene->contact.restitution, mu = c->scene->contact.friction;
    sb_rigid_body *a = &bodies[k->a], *b = k->b == SIZE_MAX ? NULL : &bodies[k->b];
    double n[3], ra[3], rb[3], u[3], ub[3] = {0, 0, 0};
    geometry(c, bodies, k, n, ra, rb);
    point_velocity(a, ra, u);
    if (b)
        point_velocity(b, rb, ub);
    for (int d = 0; d < 3; ++d)
        u[d] -= ub[d];
    const double un = dot(u, n);
    if (!(un < -APPROACH_TOL))
        return 0;
    const double inv_mass = 1.0 / a->mass + (b ? 1.0 / b->mass : 0.0);
    const double kn = inv_mass + turn_share(a, ra, n) + (b ? turn_share(b, rb, n) : 0.0);
    const double jn = -(1.0 + e) * un / kn;
    double J[3] = {jn * n[0], jn * n[1], jn * n[2]};
    /* the slip after the normal impulse: u + K J_n, J_n along n */
    double dva[3], dvb[3] = {0, 0, 0};
    apply(a, ra, J, 1.0);
    if (b)
        apply(b, rb, J, -1.0);
    point_velocity(a, ra, dva);
    if (b)
        point_velocity(b, rb, dvb);
    double ut[3];
    for (int d = 0; d < 3; ++d)
        ut[d] = dva[d] - dvb[d];
    const double ut_n = dot(ut, n);
    for (int d = 0; d < 3; ++d)
        ut[d] -= ut_n * n[d];
    const double slip = sqrt(dot(ut, ut));
    if (mu > 0.0 && slip > 0.0) {
        const double t[3] = {ut[0] / slip, ut[1] / slip, ut[2] / slip};
        const double kt = inv_mass + turn_share(a, ra, t) + (b ? turn_share(b, rb, t) : 0.0);
        const double stop = slip / kt, jt = stop < mu * jn ? stop : mu * jn;
        const double F[3] = {-jt * t[0], -jt * t[1], -jt * t[2]};
        apply(a, ra, F, 1.0);
        if (b)
            apply(b, rb, F, -1.0);
    }
    return 1;
}

/* Pushes an overlapping contact apart by inverse-mass shares; its overlap. */
static double separate(const sb_sphere_contacts *c, sb_rigid_body *bodies, const contact *k)
{
    double n[3], ra[3], rb[3];
    const double gap = geometry(c, bodies, k, n, ra, rb);
    if (gap >= 0.0)
        return 0.0;
    sb_rigid_body *a = &bodies[k->a], *b = k->b == SIZE_MAX ? NULL : &bodies[k->b];
    const double wa = 1.0 / a->mass, wb = b ? 1.0 / b->mass : 0.0;
    for (int d = 0; d < 3; ++d) {
        a->state.x[d] -= gap * n[d] * wa / (wa + wb);
        if (b)
            b->state.x[d] += gap * n[d] * wb / (wa + wb);
    }
    return -gap;
}

void sb_sphere_contacts_step(sb_sphere_contacts *c, sb_rigid_body *bodies, double h)
{
    const double *g = c->scene->gravity;
    for (size_t i = 0; i < c->n; ++i) {
        sb_rigid_state *s = &bodies[i].state;
        const double *I = bodies[i].inertia;
        const double iw[3] = {I[0] * s->omega[0], I[1] * s->omega[1], I[2] * s->omega[2]};
        double gyro[3];
        cross(s->omega, iw, gyro);
        for (int d = 0; d < 3; ++d) {
            s->v[d] += h * g[d];
            s->omega[d] -= h * gyro[d] / I[d];
        }
    }
    find_contacts(c, bodies, CONTACT_TOL);
    for (int pass = 0, any = 1; any && pass < MAX_PASSES; ++pass) {
        any = 0;
        for (size_t k = 0; k < c->count; ++k)
            any |= resolve(c, bodies, &c->list[k]);
    }
    for (size_t i = 0; i < c->n; ++i) {
        sb_rigid_state *s = &bodies[i].state;
        for (int d = 0; d < 3; ++d)
            s->x[d] += h * s->v[d];
        sb_quat_integrate_body(s->q, s->omega, h);
    }
    find_contacts(c, bodies, CONTACT_TOL); /* touching pairs too: a push may close them */
    for (int pass = 0; pass < MAX_PASSES; ++pass) {
        double worst = 0.0;
        for (size_t k = 0; k < c->count; ++k) {
            const double overlap = separate(c, bodies, &c->list[k]) / radius(c, c->list[k].a);
            worst = overlap > worst ? overlap : worst;
        }
        if (worst <= PROJECT_TOL)
            break;
    }
}
