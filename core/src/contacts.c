/* Collision response: static colliders with back-up or projection, and
 * sphere-sphere impulses.
 *
 * Back-up (contact.mode = backup). Step the whole system by h from X0 to
 * X1. For every free particle and collider, the segment x0 -> x1 tells
 * where the particle's sphere first reaches the surface (ray-surface
 * intersection, colliders.c): the fraction f of the step. Take the
 * earliest f > 0, go back to X0, step f h (all particles move together,
 * so the others stay consistent), put the particle on the surface, respond
 * there, and advance the remaining (1 - f) h the same way; at most
 * SB_MAX_BACKUPS contact times per step, after which the rest of the step
 * is projected. A particle already touching at the start of a step
 * (resting on a surface) has f = 0 and is projected instead, or backing up
 * would never leave that instant.
 *
 * Projection (contact.mode = project). Step by h; a particle found inside
 * (H < r) moves along the normal to H = r and responds there. Its
 * penetration, up to |v| h, is lost from the trajectory: the bounce
 * happens late and from the wrong height, and a thin wall can be stepped
 * over entirely.
 *
 * Response. v = v_n + v_t with v_n = (v . n) n; if v . n < 0,
 * v <- v_t - e v_n, and Coulomb friction removes at most mu (1 + e) |v_n|
 * from v_t (the tangential impulse is bounded by mu times the normal).
 *
 * Sphere pairs (contact.pairs). After each step, every pair with
 * |x_i - x_j| < r_i + r_j that is approaching gets the impulse
 *     j = -(1 + e) (w . n) / (1/m_i + 1/m_j),  w = v_i - v_j,
 *     v_i += j n / m_i,  v_j -= j n / m_j,
 * and the overlap is removed by moving both apart in proportion to their
 * inverse masses. For equal masses and e = 1 the normal velocities
 * exchange; momentum is conserved exactly (up to round-off) for any masses.
 * Pinned particles have infinite mass. The broad phase is the sphere tree
 * over the particles, refitted each step and rebuilt when refitting has
 * grown its node spheres past SB_TREE_REBUILD_RATIO (1.5) of their sum at
 * the last build; pairs are handled in sorted order, so the result does
 * not depend on the tree.
 *
 * Static colliders live in a tree of their own, built once (the lecture's
 * separate static objects): spheres and boxes by their bounding spheres;
 * planes are unbounded and always tested. Each particle's sphere, grown by
 * how far it moved in the step, queries it for the colliders to test. As separating a
 * pair can push one into a collider, the colliders are projected once more
 * after the pairs. */
#include "stepbench/contacts.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/colliders.h"
#include "stepbench/sphere_tree.h"

#define SB_MAX_BACKUPS 8

struct sb_contacts {
    const sb_scene *scene;
    size_t dof;
    double *x0, *v0;
    double *radii;
    sb_pair_list pairs;
    sb_sphere_tree tree;        /* particles, for sphere pairs */
    int have_tree;
    /* static colliders: bounding spheres of the bounded ones, and a tree */
    double *static_centers, *static_radii;
    uint32_t *static_index;     /* tree primitive -> collider index */
    size_t static_count;
    sb_sphere_tree static_tree;
    sb_pair_list hits;
    sb_contact_counters counters;
};

sb_contacts *sb_contacts_create(const sb_scene *scene)
{
    sb_contacts *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->scene = scene;
    c->dof = scene->particle_count * (size_t)scene->dim;
    c->x0 = malloc(sizeof(double) * (c->dof ? c->dof : 1));
    c->v0 = malloc(sizeof(double) * (c->dof ? c->dof : 1));
    c->radii = malloc(sizeof(double) * (scene->particle_count ? scene->particle_count : 1));
    if (!c->x0 || !c->v0 || !c->radii) {
        sb_contacts_destroy(c);
        return NULL;
    }
    for (size_t i = 0; i < scene->particle_count; ++i)
        c->radii[i] = scene->particles[i].radius;
    /* the static tree, built once */
    const size_t nc = scene->collider_count ? scene->collider_count : 1;
    c->static_centers = malloc(sizeof(double) * 3 * nc);
    c->static_radii = malloc(sizeof(double) * nc);
    c->static_index = malloc(sizeof(uint32_t) * nc);
    if (!c->static_centers || !c->static_radii || !c->static_index) {
        sb_contacts_destroy(c);
        return NULL;
    }
    for (size_t k = 0; k < scene->collider_count; ++k) {
        const sb_collider *col = &scene->colliders[k];
        double *centre = c->static_centers + 3 * c->static_count;
        if (col->type == SB_COLLIDER_PLANE)
            continue;
        if (col->type == SB_COLLIDER_SPHERE && col->inside)
            continue; /* the inside of a sphere: everything is near it */
        if (col->type == SB_COLLIDER_SPHERE) {
            for (int d = 0; d < 3; ++d)
                centre[d] = col->center[d];
            c->static_radii[c->static_count] = col->radius;
        } else {
            double r2 = 0.0;
            for (int d = 0; d < 3; ++d) {
                const int flat = !isfinite(col->min[d]); /* a 2-D box */
                centre[d] = flat ? 0.0 : 0.5 * (col->min[d] + col->max[d]);
                const double half = flat ? 0.0 : 0.5 * (col->max[d] - col->min[d]);
                r2 += half * half;
            }
            c->static_radii[c->static_count] = sqrt(r2) * (1.0 + 1e-9) + 1e-12;
        }
        c->static_index[c->static_count++] = (uint32_t)k;
    }
    if (sb_sphere_tree_build(&c->static_tree, 3, c->static_count, c->static_centers, c->static_radii) != 0) {
        sb_contacts_destroy(c);
        return NULL;
    }
    return c;
}

void sb_contacts_destroy(sb_contacts *c)
{
    if (!c)
        return;
    free(c->x0);
    free(c->v0);
    free(c->radii);
    sb_pair_list_free(&c->pairs);
    sb_pair_list_free(&c->hits);
    if (c->have_tree)
        sb_sphere_tree_free(&c->tree);
    sb_sphere_tree_free(&c->static_tree);
    free(c->static_centers);
    free(c->static_radii);
    free(c->static_index);
    free(c);
}

const sb_contact_counters *sb_contacts_counters(const sb_contacts *c) { return &c->counters; }

static double dot(const double *a, const double *b, int dim)
{
    double s = 0.0;
    for (int k = 0; k < dim; ++k)
        s += a[k] * b[k];
    return s;
}

int sb_contact_respond(double *v, const double *n, int dim, double e, double mu)
{
    const double vn = dot(v, n, dim);
    if (!(vn < 0.0))
        return 0;
    double vt[3];
    for (int k = 0; k < dim; ++k)
        vt[k] = v[k] - vn * n[k];
    double scale = 1.0;
    if (mu > 0.0) {
        const double speed = sqrt(dot(vt, vt, dim));
        const double loss = mu * (1.0 + e) * -vn;
        scale = speed > loss ? 1.0 - loss / speed : 0.0;
    }
    for (int k = 0; k < dim; ++k)
        v[k] = scale * vt[k] - e * vn * n[k];
    return 1;
}

/* A particle's 3-vector (z = 0 in 2-D). */
static void get3(const double *a, size_t i, int dim, double *out)
{
    out[0] = a[i * (size_t)dim];
    out[1] = a[i * (size_t)dim + 1];
    out[2] = dim == 3 ? a[i * (size_t)dim + 2] : 0.0;
}

/* Moves particle i out of collider c to H = r and responds; 1 if it was inside. */
static int project(sb_contacts *cw, const sb_collider *c, size_t i, double *x, double *v)
{
    const sb_scene *s = cw->scene;
    const int dim = s->dim;
    const double r = s->particles[i].radius;
    double p[3], n[3];
    get3(x, i, dim, p);
    const double h = sb_collider_distance(c, p);
    if (!(h < r))
        return 0;
    sb_collider_normal(c, p, n);
    for (int k = 0; k < dim; ++k)
        x[i * (size_t)dim + (size_t)k] += (r - h) * n[k];
    cw->counters.projections++;
    if (sb_contact_respond(v + i * (size_t)dim, n, dim, s->contact.restitution, s->contact.friction))
        cw->counters.bounces++;
    return 1;
}

/* Colliders particle i may touch: the unbounded ones (planes, sphere
 * insides) always, the others as the static tree finds them. Calls
 * visit(collider index) for each. */
static void near_colliders(sb_contacts *cw, size_t i, const double *x, double reach,
                           void (*visit)(sb_contacts *, size_t collider, size_t i, double *x, double *v), double *xs,
                           double *vs)
{
    const sb_scene *s = cw->scene;
    for (size_t c = 0; c < s->collider_count; ++c) {
        const sb_collider *col = &s->colliders[c];
        if (col->type == SB_COLLIDER_PLANE || (col->type == SB_COLLIDER_SPHERE && col->inside))
            visit(cw, c, i, xs, vs);
    }
    if (cw->static_count == 0)
        return;
    double p[3];
    get3(x, i, s->dim, p);
    cw->hits.count = 0;
    if (sb_sphere_tree_query_sphere(&cw->static_tree, p, reach, &cw->hits, NULL) != 0) {
        /* out of memory: test every bounded collider instead */
        for (size_t k = 0; k < cw->static_count; ++k)
            visit(cw, cw->static_index[k], i, xs, vs);
        return;
    }
    /* a query's hits are (primitive, 0); copy them out first: visit may not recurse, but keep it simple */
    for (size_t h = 0; h < cw->hits.count; ++h)
        visit(cw, cw->static_index[cw->hits.pairs[2 * h]], i, xs, vs);
}

static void visit_project(sb_contacts *cw, size_t collider, size_t i, double *x, double *v)
{
    project(cw, &cw->scene->colliders[collider], i, x, v);
}

static void project_all(sb_contacts *cw, double *x, double *v)
{
    const sb_scene *s = cw->scene;
    for (size_t i = 0; i < s->particle_count; ++i)
        if (!s->particles[i].fixed)
            near_colliders(cw, i, x, s->particles[i].radius * (1.0 + 1e-9) + 1e-12, visit_project, x, v);
}

static int pair_impulses(sb_contacts *cw, double *x, double *v)
{
    const sb_scene *s = cw->scene;
    const int dim = s->dim;
    const double e = s->contact.restitution;
    cw->pairs.count = 0;
    /* refit the tree over the moved particles; rebuild when it degraded */
    if (!cw->have_tree || cw->tree.centers != x || sb_sphere_tree_refit(&cw->tree) > SB_TREE_REBUILD_RATIO) {
        if (cw->have_tree)
            sb_sphere_tree_free(&cw->tree);
        cw->have_tree = 0;
        if (sb_sphere_tree_build(&cw->tree, dim, s->particle_count, x, cw->radii) != 0)
            return -1;
        cw->have_tree = 1;
        cw->counters.tree_rebuilds++;
    }
    if (sb_sphere_tree_self_pairs(&cw->tree, &cw->pairs, NULL) != 0)
        return -1;
    sb_pair_list_sort(&cw->pairs);
    for (size_t p = 0; p < cw->pairs.count; ++p) {
        const size_t i = cw->pairs.pairs[2 * p], j = cw->pairs.pairs[2 * p + 1];
        const sb_particle *pi = &s->particles[i], *pj = &s->particles[j];
        if (pi->fixed && pj->fixed)
            continue;
        double d[3] = {0, 0, 0}, w[3] = {0, 0, 0};
        for (int k = 0; k < dim; ++k) {
            d[k] = x[i * (size_t)dim + (size_t)k] - x[j * (size_t)dim + (size_t)k];
            w[k] = v[i * (size_t)dim + (size_t)k] - v[j * (size_t)dim + (size_t)k];
        }
        /* positions may have moved since the tree's test: check again */
        const double l = sqrt(dot(d, d, dim)), reach = pi->radius + pj->radius;
        if (!(l < reach) || !(l > 0.0))
            continue;
        double n[3];
        for (int k = 0; k < dim; ++k)
            n[k] = d[k] / l;
        const double wi = pi->fixed ? 0.0 : 1.0 / pi->mass, wj = pj->fixed ? 0.0 : 1.0 / pj->mass;
        const double wn = dot(w, n, dim);
        if (wn < 0.0) {
            const double jn = -(1.0 + e) * wn / (wi + wj);
            for (int k = 0; k < dim; ++k) {
                v[i * (size_t)dim + (size_t)k] += jn * wi * n[k];
                v[j * (size_t)dim + (size_t)k] -= jn * wj * n[k];
            }
            cw->counters.pair_impulses++;
        }
        const double push = (reach - l) / (wi + wj);
        for (int k = 0; k < dim; ++k) {
            x[i * (size_t)dim + (size_t)k] += push * wi * n[k];
            x[j * (size_t)dim + (size_t)k] -= push * wj * n[k];
        }
    }
    return 0;
}

/* The earliest contact fraction f in (0, 1] over free particles and
 * colliders for the segments x0 -> x; -1 when there is none. */
static double earliest_touch(const sb_contacts *cw, const double *x)
{
    const sb_scene *s = cw->scene;
    double best = -1.0;
    for (size_t i = 0; i < s->particle_count; ++i) {
        if (s->particles[i].fixed)
            continue;
        double a[3], b[3];
        get3(cw->x0, i, s->dim, a);
        get3(x, i, s->dim, b);
        for (size_t c = 0; c < s->collider_count; ++c) {
            const sb_collider *col = &s->colliders[c];
            if (col->type != SB_COLLIDER_PLANE && !(col->type == SB_COLLIDER_SPHERE && col->inside) &&
                cw->static_count > 0) {
                /* bounded: only if its bounding sphere is within the
                 * segment's reach (the static tree's test, by hand for one) */
                continue;
            }
            const double f = sb_collider_first_touch(col, a, b, s->particles[i].radius);
            if (f > 0.0 && (best < 0.0 || f < best))
                best = f;
        }
        if (cw->static_count > 0) {
            /* the sphere around the segment: its midpoint, half its length
             * plus the particle's radius */
            double mid[3], half = 0.0;
            for (int d = 0; d < 3; ++d) {
                mid[d] = 0.5 * (a[d] + b[d]);
                half += (b[d] - a[d]) * (b[d] - a[d]);
            }
            half = 0.5 * sqrt(half);
            sb_contacts *mutable_cw = (sb_contacts *)cw;
            mutable_cw->hits.count = 0;
            if (sb_sphere_tree_query_sphere(&cw->static_tree, mid, half + s->particles[i].radius * (1.0 + 1e-9) + 1e-12,
                                            &mutable_cw->hits, NULL) == 0) {
                for (size_t h = 0; h < cw->hits.count; ++h) {
                    const sb_collider *col = &s->colliders[cw->static_index[cw->hits.pairs[2 * h]]];
                    const double f = sb_collider_first_touch(col, a, b, s->particles[i].radius);
                    if (f > 0.0 && (best < 0.0 || f < best))
                        best = f;
                }
            }
        }
    }
    return best;
}

int sb_contacts_step(sb_contacts *cw, sb_advance_fn advance, void *context, double *x, double *v, double t,
                     double h)
{
    const sb_scene *s = cw->scene;
    const size_t bytes = sizeof(double) * cw->dof;
    int rc = 0;
    if (s->collider_count > 0 && s->contact.mode == SB_CONTACT_BACKUP) {
        double remaining = h;
        for (int backups = 0;; ++backups) {
            memcpy(cw->x0, x, bytes);
            memcpy(cw->v0, v, bytes);
            if ((rc = advance(context, x, v, t, remaining)) != 0)
                return rc;
            const double f = backups < SB_MAX_BACKUPS ? earliest_touch(cw, x) : -1.0;
            if (backups == SB_MAX_BACKUPS)
                cw->counters.capped_steps++;
            if (f < 0.0) {
                project_all(cw, x, v); /* resting contacts, and the capped rest */
                break;
            }
            /* back up to the contact time and respond there */
            memcpy(x, cw->x0, bytes);
            memcpy(v, cw->v0, bytes);
            if ((rc = advance(context, x, v, t, f * remaining)) != 0)
                return rc;
            cw->counters.backups++;
            project_all(cw, x, v);
            /* Those that reached a surface without quite entering it
             * (the step's path is curved, the segment straight) respond too. */
            for (size_t i = 0; i < s->particle_count; ++i) {
                if (s->particles[i].fixed)
                    continue;
                double p[3], n[3];
                get3(x, i, s->dim, p);
                for (size_t c = 0; c < s->collider_count; ++c) {
                    const sb_collider *col = &s->colliders[c];
                    if (sb_collider_distance(col, p) <= s->particles[i].radius * (1.0 + 1e-9) + 1e-12) {
                        sb_collider_normal(col, p, n);
                        if (sb_contact_respond(v + i * (size_t)s->dim, n, s->dim, s->contact.restitution,
                                               s->contact.friction))
                            cw->counters.bounces++;
                    }
                }
            }
            t += f * remaining;
            remaining -= f * remaining;
            if (!(remaining > 0.0))
                break;
        }
    } else {
        if ((rc = advance(context, x, v, t, h)) != 0)
            return rc;
        if (s->collider_count > 0)
            project_all(cw, x, v);
    }
    if (s->contact.pairs) {
        if (pair_impulses(cw, x, v) != 0)
            return -1;
        /* separating a pair can push one of them into a collider */
        if (s->collider_count > 0)
            project_all(cw, x, v);
    }
    return 0;
}
