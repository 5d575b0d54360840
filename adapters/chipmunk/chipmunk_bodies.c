/* Chipmunk2D 7.0.3 rigid bodies and pivot joints (method pivot_joint).
 *
 * Mapping (2-D scenes of bodies and joints only; particles, springs or
 * colliders beside them are refused):
 *   - a body is cpBodyNew(m, moment): its position is its centre of
 *     gravity (no shape, so no centre-of-gravity offset), its angle a with
 *     q = (cos a/2, 0, 0, sin a/2), the moment the scene's about z (the
 *     inertia turned by inertia_frame: I_zz = sum_i I_i (R e_i . z)^2). No
 *     shape is attached (no contacts yet): a shape with mass would
 *     recompute the mass and moment;
 *   - velocities: linear of the centre of gravity, angular w = omega_z;
 *   - a hinge (its axis must be +-z) is a cpPivotJoint at the world anchor
 *     (each body keeps it fixed in its frame); b = world is the space's
 *     static body. Its error correction is Chipmunk's default: errorBias
 *     (1 - 0.1)^60 = 1.8e-3 (the fraction of a joint error left after 1 s;
 *     option error_bias), maxBias and maxForce infinite;
 *   - defaults made explicit: sleeping off (sleep time threshold infinite,
 *     Chipmunk's default), space damping 1 (none), iterations 10 (option
 *     iterations; Chipmunk's default). No angular-speed cap exists.
 * Chipmunk moves every body first (x += h (v + v_bias), a += h (w + w_bias))
 * and then updates velocities (v += h g) and solves the joints' velocity
 * constraints by sequential impulses with the bias velocity pulling the
 * error back: positions-first symplectic Euler, in double.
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

struct chipmunk_bodies {
    const sb_scene *scene;
    cpSpace *space;
    size_t body_count, joint_count;
    cpBody **bodies;
    cpConstraint **joints;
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
    free(w->bodies), free(w->joints);
    free(w);
}

/* The scene's checks before anything is built: 0, or an error in err. */
static sb_status check_scene(const sb_scene *s, char *err, size_t err_size)
{
    if (s->dim != 2) {
        snprintf(err, err_size, "engine chipmunk is a 2-D engine; the scene is %d-D", s->dim);
        return SB_ERR_UNSUPPORTED;
    }
    if (s->particle_count > 0 || s->spring_count > 0 || s->collider_count > 0 || s->contact.pairs || s->drag > 0) {
        snprintf(err, err_size,
                 "method pivot_joint takes bodies and joints only; the scene also has %zu particles, %zu springs, "
                 "%zu colliders%s",
                 s->particle_count, s->spring_count, s->collider_count, s->drag > 0 ? " and drag" : "");
        return SB_ERR_UNSUPPORTED;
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
    }
    if (!w || !w->bodies || !w->joints) {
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
    for (size_t i = 0; i < n; ++i) {
        const sb_body *b = &s->bodies[i];
        cpBody *body = cpSpaceAddBody(space, cpBodyNew(b->mass, moment_about_z(b)));
        w->bodies[w->body_count++] = body;
        cpBodySetPosition(body, cpv(b->x[0], b->x[1]));
        cpBodySetAngle(body, 2.0 * atan2(b->q[3], b->q[0]));
        cpBodySetVelocity(body, cpv(b->v[0], b->v[1]));
        cpBodySetAngularVelocity(body, b->omega[2]);
    }
    cpBody *ground = cpSpaceGetStaticBody(space);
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
