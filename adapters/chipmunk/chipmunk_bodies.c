/* Chipmunk2D 7.0.3 rigid bodies, pivot joints and contacts (method
 * pivot_joint).
 *
 * Mapping (2-D scenes of bodies, joints and plane colliders; particles,
 * springs, drag or sphere / box colliders beside them are refused):
 *   - a body is cpBodyNew(m, moment): its position is its centre of
 *     gravity (its shapes carry no mass, so no centre-of-gravity offset and
 *     nothing recomputes the mass or moment), its angle a with
 *     q = (cos a/2, 0, 0, sin a/2), the moment the scene's about z (the
 *     inertia turned by inertia_frame: I_zz = sum_i I_i (R e_i . z)^2);
 *   - velocities: linear of the centre of gravity, angular w = omega_z;
 *   - a hinge (its axis must be +-z) is a cpPivotJoint at the world anchor
 *     (each body keeps it fixed in its frame); b = world is the space's
 *     static body. Its error correction is Chipmunk's default: errorBias
 *     (1 - 0.1)^60 = 1.8e-3 (the fraction of a joint error left after 1 s;
 *     option error_bias), maxBias and maxForce infinite;
 *   - contacts (only when the scene has colliders or sphere contacts): a
 *     sphere is a cpCircleShape of its radius, a box a cpBoxShape of its
 *     sides with radius 0 (sharp corners), a capsule (along body y) a
 *     cpSegmentShape from (0, -h) to (0, h) of radius r: Chipmunk's rounded
 *     segment is the 2-D capsule exactly. A plane is a segment of radius 0,
 *     2 PLANE_HALF_LENGTH = 2e4 m long, on the line n.x = offset, on the
 *     space's static body. Bodies collide with the planes, and with each
 *     other only when the scene asks for sphere contacts (shape filter
 *     categories). Chipmunk multiplies the two shapes' frictions and
 *     elasticities, so every shape carries sqrt(mu) and sqrt(e): body on
 *     plane and body on body both get the scene's mu and e. Restitution has
 *     no threshold in Chipmunk (the bounce is e times the approach speed at
 *     the start of the step, every contact). Friction is Coulomb per contact
 *     point (at most two per pair; in 2-D one tangent, so no cone or
 *     pyramid question), clamped by mu times that point's accumulated
 *     normal impulse; accumulated impulses are carried to the next step
 *     (always, Chipmunk's warm start). Penetration is pushed out by bias
 *     velocities apart from the real ones (not adding energy): each step
 *     removes the fraction 1 - collisionBias^h of the overlap beyond the
 *     collision slop; collisionBias stays Chipmunk's (1 - 0.1)^60 = 1.8e-3
 *     left after 1 s, the slop (0.1 m by default: a box's half height in
 *     these scenes) is set to COLLISION_SLOP = 1e-4 m (the contact scenes
 *     start touching and the velocity solve keeps them within microns, so
 *     none of their figures moves with it: the slop matters where bodies
 *     come to overlap, as at an impact); contact persistence stays 3 steps;
 *   - defaults made explicit: sleeping off (sleep time threshold infinite,
 *     Chipmunk's default), space damping 1 (none), iterations 10 (option
 *     iterations; Chipmunk's default). No angular-speed cap exists.
 * Chipmunk moves every body first (x += h (v + v_bias), a += h (w + w_bias))
 * and then updates velocities (v += h g) and solves the contacts' and
 * joints' velocity constraints by sequential impulses with the bias velocity
 * pulling the error back: positions-first symplectic Euler, in double.
 */
#include "chipmunk_bodies.h"

#include <chipmunk/chipmunk.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adapter_common.h"

/* Beyond this the next steps reach infinity, which the debug build aborts on. */
#define DIVERGED_BOUND 1e150

/* Half the length of the segment standing for a plane. */
#define PLANE_HALF_LENGTH 1e4
/* Overlap the contacts leave alone (Chipmunk's default 0.1 m). */
#define COLLISION_SLOP 1e-4
/* shape categories: bodies collide with the planes, and with each other only
 * when the scene asks for sphere contacts */
#define CATEGORY_BODY 1u
#define CATEGORY_STATIC 2u

struct chipmunk_bodies {
    const sb_scene *scene;
    cpSpace *space;
    size_t body_count, joint_count, shape_count;
    cpBody **bodies;
    cpConstraint **joints;
    cpShape **shapes;
};

size_t chipmunk_scene_body_count(const sb_scene *scene)
{
    if (scene->struct_size < offsetof(sb_scene, joints) + sizeof scene->joints)
        return 0;
    return scene->body_count;
}

/* The body's moment about its body z axis: z . R diag(I) R^T z, with R the
 * principal frame's orientation in the body frame. */
static double moment_about_z(const sb_body *b)
{
    const double w = b->inertia_frame[0], x = b->inertia_frame[1], y = b->inertia_frame[2], z = b->inertia_frame[3];
    const double r20 = 2 * (x * z - w * y), r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
    return b->inertia[0] * r20 * r20 + b->inertia[1] * r21 * r21 + b->inertia[2] * r22 * r22;
}

void chipmunk_bodies_destroy(chipmunk_bodies *w)
{
    if (!w)
        return;
    for (size_t k = 0; k < w->shape_count; ++k) {
        cpSpaceRemoveShape(w->space, w->shapes[k]);
        cpShapeFree(w->shapes[k]);
    }
    for (size_t k = 0; k < w->joint_count; ++k) {
        cpSpaceRemoveConstraint(w->space, w->joints[k]);
        cpConstraintFree(w->joints[k]);
    }
    for (size_t i = 0; i < w->body_count; ++i) {
        cpSpaceRemoveBody(w->space, w->bodies[i]);
        cpBodyFree(w->bodies[i]);
    }
    if (w->space)
        cpSpaceFree(w->space);
    free(w->bodies), free(w->joints), free(w->shapes);
    free(w);
}

/* A shape with the scene's surface: Chipmunk multiplies two shapes'
 * friction and elasticity, so each carries sqrt(mu) and sqrt(e). */
static void add_shape(chipmunk_bodies *w, cpShape *shape, cpBitmask category, cpBitmask mask)
{
    const sb_contact_params *cp = &w->scene->contact;
    cpShapeSetElasticity(shape, sqrt(cp->restitution));
    cpShapeSetFriction(shape, sqrt(cp->friction));
    cpShapeSetFilter(shape, cpShapeFilterNew(CP_NO_GROUP, category, mask));
    cpSpaceAddShape(w->space, shape);
    w->shapes[w->shape_count++] = shape;
}

/* The body's shape (none for SB_SHAPE_NONE): a circle, a sharp box, a
 * capsule along y as a segment of radius r (the stadium exactly). */
static void add_body_shape(chipmunk_bodies *w, cpBody *body, const sb_shape *shape)
{
    const cpBitmask mask = CATEGORY_STATIC | (w->scene->contact.pairs ? CATEGORY_BODY : 0u);
    const double r = shape->radius, h = shape->half_length;
    switch (shape->type) {
    case SB_SHAPE_NONE: return;
    case SB_SHAPE_SPHERE: add_shape(w, cpCircleShapeNew(body, r, cpvzero), CATEGORY_BODY, mask); return;
    case SB_SHAPE_BOX:
        add_shape(w, cpBoxShapeNew(body, 2.0 * shape->half_extents[0], 2.0 * shape->half_extents[1], 0.0),
                  CATEGORY_BODY, mask);
        return;
    case SB_SHAPE_CAPSULE: add_shape(w, cpSegmentShapeNew(body, cpv(0.0, -h), cpv(0.0, h), r), CATEGORY_BODY, mask); return;
    }
}

/* The scene's checks before anything is built: 0, or an error in err. */
static sb_status check_scene(const sb_scene *s, char *err, size_t err_size)
{
    if (s->dim != 2) {
        snprintf(err, err_size, "engine chipmunk is a 2-D engine; the scene is %d-D", s->dim);
        return SB_ERR_UNSUPPORTED;
    }
    if (s->particle_count > 0 || s->spring_count > 0 || s->drag > 0) {
        snprintf(err, err_size,
                 "method pivot_joint takes bodies, joints and planes only; the scene also has %zu particles, %zu "
                 "springs%s",
                 s->particle_count, s->spring_count, s->drag > 0 ? " and drag" : "");
        return SB_ERR_UNSUPPORTED;
    }
    for (size_t c = 0; c < s->collider_count; ++c) {
        if (s->colliders[c].type != SB_COLLIDER_PLANE) {
            snprintf(err, err_size, "method pivot_joint cannot express colliders[%zu]: a %s collider (bodies collide "
                     "with planes only)", c, s->colliders[c].type == SB_COLLIDER_SPHERE ? "sphere" : "box");
            return SB_ERR_UNSUPPORTED;
        }
    }
    const size_t n = chipmunk_scene_body_count(s);
    for (size_t i = 0; i < n; ++i) {
        const sb_body *b = &s->bodies[i];
        if (fabs(b->q[1]) > 1e-9 || fabs(b->q[2]) > 1e-9 || b->omega[0] != 0 || b->omega[1] != 0 || b->x[2] != 0 ||
            b->v[2] != 0) {
            snprintf(err, err_size,
                     "engine chipmunk cannot express bodies[%zu]: it leaves the plane (a 2-D body turns about z only)", i);
            return SB_ERR_UNSUPPORTED;
        }
        if (!(b->mass > 0) || !(moment_about_z(b) > 0)) {
            snprintf(err, err_size, "bodies[%zu]: mass and moment about z must be > 0", i);
            return SB_ERR_INVALID;
        }
    }
    for (size_t k = 0; k < s->joint_count; ++k) {
        const sb_joint *j = &s->joints[k];
        if (j->type != SB_JOINT_HINGE) {
            snprintf(err, err_size, "engine chipmunk cannot express joints[%zu]: only hinges (pivot joints)", k);
            return SB_ERR_UNSUPPORTED;
        }
        if (j->a >= n || (j->b != SB_WORLD && j->b >= n) || j->a == j->b) {
            snprintf(err, err_size, "joints[%zu] joins bodies %u and %u; the scene has %zu bodies", k, j->a, j->b, n);
            return SB_ERR_INVALID;
        }
        if (fabs(fabs(j->axis[2]) - 1.0) > 1e-9) {
            snprintf(err, err_size,
                     "engine chipmunk cannot express joints[%zu]: a 2-D hinge turns about z; its axis is (%g, %g, %g)",
                     k, j->axis[0], j->axis[1], j->axis[2]);
            return SB_ERR_UNSUPPORTED;
        }
    }
    return SB_OK;
}

sb_status chipmunk_bodies_create(const sb_scene *s, void *space_handle, const sb_option *options,
                                 size_t option_count, chipmunk_bodies **out, char *err, size_t err_size)
{
    *out = NULL;
    cpSpace *space = space_handle;
    int iterations = 10;
    double error_bias = pow(1.0 - 0.1, 60.0); /* Chipmunk's cpConstraintInit default */
    for (size_t i = 0; i < option_count; ++i) {
        int bad = 0;
        if (strcmp(options[i].name, "iterations") == 0) {
            bad = sb_adapter_option_count(&options[i], &iterations, err, err_size) != 0;
        } else if (strcmp(options[i].name, "error_bias") == 0) {
            char *end = NULL;
            error_bias = strtod(options[i].value, &end);
            if (end == options[i].value || *end || !(error_bias >= 0 && error_bias <= 1)) {
                snprintf(err, err_size, "option error_bias=%s: need a number in [0, 1] (the joint error left after 1 s)",
                         options[i].value);
                bad = 1;
            }
        } else {
            snprintf(err, err_size, "method pivot_joint has no option \"%s\" (options: iterations, error_bias)",
                     options[i].name);
            bad = 1;
        }
        if (bad) {
            cpSpaceFree(space);
            return SB_ERR_INVALID;
        }
    }
    const sb_status checked = check_scene(s, err, err_size);
    if (checked != SB_OK) {
        cpSpaceFree(space);
        return checked;
    }
    chipmunk_bodies *w = calloc(1, sizeof *w);
    const size_t n = chipmunk_scene_body_count(s);
    if (w) {
        w->scene = s;
        w->space = space;
        w->bodies = calloc(n + 1, sizeof *w->bodies);
        w->joints = calloc(s->joint_count + 1, sizeof *w->joints);
        w->shapes = calloc(n + s->collider_count + 1, sizeof *w->shapes); /* one a body, one a plane */
    }
    if (!w || !w->bodies || !w->joints || !w->shapes) {
        if (w)
            chipmunk_bodies_destroy(w);
        else
            cpSpaceFree(space);
        snprintf(err, err_size, "out of memory");
        return SB_ERR_NOMEM;
    }
    cpSpaceSetGravity(space, cpv(s->gravity[0], s->gravity[1]));
    cpSpaceSetIterations(space, iterations);
    cpSpaceSetDamping(space, 1.0);
    cpSpaceSetSleepTimeThreshold(space, INFINITY);
    const int contacts = s->collider_count > 0 || s->contact.pairs;
    if (contacts) {
        cpSpaceSetCollisionSlop(space, COLLISION_SLOP);
        cpSpaceSetCollisionBias(space, pow(1.0 - 0.1, 60.0)); /* Chipmunk's default, made explicit */
        cpSpaceSetCollisionPersistence(space, 3);             /* likewise: an arbiter kept 3 steps apart */
    }
    for (size_t i = 0; i < n; ++i) {
        const sb_body *b = &s->bodies[i];
        cpBody *body = cpSpaceAddBody(space, cpBodyNew(b->mass, moment_about_z(b)));
        w->bodies[w->body_count++] = body;
        cpBodySetPosition(body, cpv(b->x[0], b->x[1]));
        cpBodySetAngle(body, 2.0 * atan2(b->q[3], b->q[0]));
        cpBodySetVelocity(body, cpv(b->v[0], b->v[1]));
        cpBodySetAngularVelocity(body, b->omega[2]);
        if (contacts)
            add_body_shape(w, body, &b->shape);
    }
    cpBody *ground = cpSpaceGetStaticBody(space);
    for (size_t c = 0; c < s->collider_count; ++c) {
        /* the line n.x = offset: its closest point to the origin, and along it */
        const sb_collider *col = &s->colliders[c];
        const cpVect normal = cpv(col->normal[0], col->normal[1]), along = cpvperp(normal);
        const cpVect base = cpvmult(normal, col->offset);
        add_shape(w, cpSegmentShapeNew(ground, cpvadd(base, cpvmult(along, -PLANE_HALF_LENGTH)),
                                       cpvadd(base, cpvmult(along, PLANE_HALF_LENGTH)), 0.0),
                  CATEGORY_STATIC, CATEGORY_BODY);
    }
    for (size_t k = 0; k < s->joint_count; ++k) {
        const sb_joint *j = &s->joints[k];
        cpConstraint *joint = cpPivotJointNew(j->b == SB_WORLD ? ground : w->bodies[j->b], w->bodies[j->a],
                                              cpv(j->anchor[0], j->anchor[1]));
        cpConstraintSetErrorBias(joint, error_bias);
        cpConstraintSetMaxBias(joint, INFINITY);
        cpConstraintSetMaxForce(joint, INFINITY);
        cpConstraintSetCollideBodies(joint, cpFalse);
        cpSpaceAddConstraint(space, joint);
        w->joints[w->joint_count++] = joint;
    }
    *out = w;
    return SB_OK;
}

sb_status chipmunk_bodies_step(chipmunk_bodies *w, double h, char *err, size_t err_size)
{
    for (size_t i = 0; i < w->body_count; ++i) {
        const cpVect p = cpBodyGetPosition(w->bodies[i]), v = cpBodyGetVelocity(w->bodies[i]);
        const double a = cpBodyGetAngle(w->bodies[i]), om = cpBodyGetAngularVelocity(w->bodies[i]);
        if (!(fabs(p.x) + fabs(p.y) + fabs(a) + h * (fabs(v.x) + fabs(v.y) + fabs(om)) < DIVERGED_BOUND)) {
            /* the debug build aborts the process on a non-finite body */
            snprintf(err, err_size, "chipmunk: bodies[%zu]'s state left the representable range (diverged)", i);
            return SB_ERR_NUMERIC;
        }
    }
    cpSpaceStep(w->space, h);
    return SB_OK;
}

sb_status chipmunk_bodies_read(const chipmunk_bodies *w, sb_body_state *out)
{
    for (size_t i = 0; i < w->body_count; ++i) {
        const cpBody *b = w->bodies[i];
        const cpVect p = cpBodyGetPosition(b), v = cpBodyGetVelocity(b);
        const double half = 0.5 * cpBodyGetAngle(b);
        sb_body_state *st = &out[i];
        st->x[0] = p.x, st->x[1] = p.y, st->x[2] = 0.0;
        st->q[0] = cos(half), st->q[1] = 0.0, st->q[2] = 0.0, st->q[3] = sin(half);
        st->v[0] = v.x, st->v[1] = v.y, st->v[2] = 0.0;
        st->omega[0] = 0.0, st->omega[1] = 0.0, st->omega[2] = cpBodyGetAngularVelocity(b);
    }
    return SB_OK;
}
