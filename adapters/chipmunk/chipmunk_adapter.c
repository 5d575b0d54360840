/* Chipmunk2D 7.0 (double, 2-D) as a stepbench engine.
 *
 * Mapping of a scene (2-D scenes only; a 3-D scene is skipped, "2-D engine"):
 *   - each free particle is a dynamic cpBody with the particle's mass and
 *     infinite moment (it never turns: every force acts at its centre);
 *     pinned particles are not bodies but fixed points of the space's static
 *     body; sleeping stays off (Chipmunk's default), space damping 1 (none);
 *   - one cpSpaceStep(space, h) per call. Chipmunk moves every body first
 *     (x += h v) and then updates velocities (v += h (g + F/m)) with the
 *     forces at the new positions: the positions-first symplectic Euler, the
 *     core's symplectic_euler_x_first;
 *   - method `forces`: the adapter replaces each body's velocity update
 *     function; the first call of a step computes the scene's spring and
 *     drag forces (as the core computes them) from the moved positions and
 *     the old velocities, every call then applies its body's share. Forces
 *     set once before cpSpaceStep would be evaluated at the old positions —
 *     forward Euler in disguise;
 *   - method `damped_spring`: each spring a cpDampedSpring (rest length,
 *     stiffness k, damping c): the spring force from the moved positions is
 *     applied as an impulse, and the damping decays the relative velocity
 *     along the spring by exp(-c h / m_eff) — integrated exactly, so no
 *     damping limit on h. Drag is still a force (velocity update function);
 *   - option iterations=N: the impulse solver's iterations (default 10);
 *   - contacts (only when the scene has colliders or sphere contacts): each
 *     free particle a circle shape of its radius (radius 0 cannot collide:
 *     skipped); a plane a long static segment, a box a static box polygon,
 *     a sphere a static circle (particles inside a sphere: skipped).
 *     Chipmunk multiplies the two shapes' elasticities and frictions, so
 *     every shape carries sqrt(e) and sqrt(mu): particle against collider
 *     and particle against particle both get the scene's e and mu. The
 *     collision slop (0.1 m by default: a whole particle radius in these
 *     metre scenes) is set to 1e-6 m.
 * Rigid bodies (method pivot_joint): chipmunk_bodies.c maps the scene's bodies,
 * hinges and their contacts with planes and each other (its header comment
 * has the mapping); on a scene of particles
 * alone pivot_joint is the `forces` mapping (no springs, pins or contacts).
 * Debian's libchipmunk is a debug build: its first cpSpaceNew prints a
 * banner on stdout (the adapter sends it to /dev/null, since stdout carries
 * the harness's JSON), and its run-time checks abort the process on a
 * non-finite body; the adapter therefore stops stepping a run whose state
 * exceeds 1e150 and reports that state as NaN, which the harness records
 * as diverged.
 */
#define _POSIX_C_SOURCE 200809L
#include <chipmunk/chipmunk.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "adapter_common.h"
#include "chipmunk_bodies.h"

#define CHIPMUNK_CAPS                                                                                          \
    (SB_CAP_DIM2 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_DRAG | SB_CAP_PINNED | SB_CAP_PLANE |          \
     SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER | SB_CAP_SPHERE_CONTACTS | SB_CAP_RESTITUTION | SB_CAP_FRICTION)

/* shape categories: particles collide with statics, and with each other
 * only when the scene asks for sphere contacts */
#define CATEGORY_PARTICLE 1u
#define CATEGORY_STATIC 2u
/* Half the length of the segment standing for a plane. */
#define PLANE_HALF_LENGTH 1e4
/* Beyond this the next steps reach infinity, which the debug build aborts on. */
#define DIVERGED_BOUND 1e150

/* pivot_joint: bodies and hinges, and their contacts (planes, body pairs) */
#define PIVOT_CAPS (SB_CAP_DIM2 | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS)
#define BODY_CONTACT_CAPS (SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION)

static const sb_method chipmunk_methods[] = {
    {"forces",
     "springs and drag as forces in the velocity update (at the moved positions): positions-first symplectic Euler",
     1, CHIPMUNK_CAPS},
    {"damped_spring",
     "springs as cpDampedSpring (spring impulse at the moved positions, damping decayed exactly); drag as forces", 1,
     CHIPMUNK_CAPS},
    {"pivot_joint",
     "bodies as cpBody (mass, moment), hinges as cpPivotJoint; positions-first symplectic Euler + sequential impulses "
     "(iterations=10, error_bias=(1-0.1)^60), double, sleep off, damping 0, no speed cap; contacts: circle, sharp box "
     "and capsule (segment of radius r) shapes, a plane a 2e4 m segment of radius 0; every shape sqrt(mu) and "
     "sqrt(e) (product combine), no restitution threshold, Coulomb friction per contact point, collisionSlop 1e-4 m "
     "(default 0.1), collisionBias (1-0.1)^60 by bias velocities, persistence 3 steps",
     1, PIVOT_CAPS | BODY_CONTACT_CAPS},
};

struct sb_instance {
    const sb_scene *scene; /* borrowed: the host keeps it alive */
    cpSpace *space;
    cpBody **bodies;       /* NULL for pinned particles */
    cpShape **shapes;      /* owned shapes, particles' and colliders' */
    size_t shape_count;
    cpConstraint **springs;
    size_t spring_count;
    int native_springs;
    int forces_fresh;      /* the forces of this step are computed */
    int diverged;          /* stopped: the state left the representable range */
    double *x, *v, *f;     /* dof-long scratch */
    chipmunk_bodies *rigid; /* method pivot_joint on a scene of bodies (owns its space) */
};

/* The velocity update of every body: v += h (g + F/m), F the scene's
 * forces at the moved positions and the old velocities. */
static void update_velocity(cpBody *body, cpVect gravity, cpFloat damping, cpFloat dt)
{
    sb_instance *inst = cpSpaceGetUserData(cpBodyGetSpace(body));
    const sb_scene *s = inst->scene;
    const size_t i = (size_t)(uintptr_t)cpBodyGetUserData(body);
    const int has_forces = s->drag > 0.0 || (!inst->native_springs && s->spring_count > 0);
    if (has_forces && !inst->forces_fresh) {
        for (size_t k = 0; k < s->particle_count; ++k) {
            const cpBody *b = inst->bodies[k];
            const cpVect p = b ? cpBodyGetPosition(b) : cpv(s->particles[k].x[0], s->particles[k].x[1]);
            const cpVect w = b ? cpBodyGetVelocity(b) : cpvzero;
            inst->x[2 * k] = p.x, inst->x[2 * k + 1] = p.y;
            inst->v[2 * k] = w.x, inst->v[2 * k + 1] = w.y;
        }
        if (inst->native_springs) {
            for (size_t k = 0; k < 2 * s->particle_count; ++k)
                inst->f[k] = s->particles[k / 2].fixed ? 0.0 : -s->drag * inst->v[k];
        } else {
            sb_adapter_scene_forces(s, inst->x, inst->v, inst->f);
        }
        inst->forces_fresh = 1;
    }
    cpBodySetForce(body, has_forces ? cpv(inst->f[2 * i], inst->f[2 * i + 1]) : cpvzero);
    cpBodyUpdateVelocity(body, gravity, damping, dt);
}

static void chipmunk_destroy(sb_instance *inst)
{
    if (!inst)
        return;
    chipmunk_bodies_destroy(inst->rigid);
    if (inst->space) {
        for (size_t k = 0; k < inst->spring_count; ++k) {
            cpSpaceRemoveConstraint(inst->space, inst->springs[k]);
            cpConstraintFree(inst->springs[k]);
        }
        for (size_t k = 0; k < inst->shape_count; ++k) {
            cpSpaceRemoveShape(inst->space, inst->shapes[k]);
            cpShapeFree(inst->shapes[k]);
        }
        for (size_t k = 0; inst->bodies && k < inst->scene->particle_count; ++k) {
            if (inst->bodies[k]) {
                cpSpaceRemoveBody(inst->space, inst->bodies[k]);
                cpBodyFree(inst->bodies[k]);
            }
        }
        cpSpaceFree(inst->space);
    }
    free(inst->bodies), free(inst->shapes), free(inst->springs);
    free(inst->x), free(inst->v), free(inst->f);
    free(inst);
}

/* The debug build's banner goes to stdout on the first cpSpaceNew; stdout
 * is the harness's JSON, so the banner goes to /dev/null. */
static cpSpace *new_space_quietly(void)
{
    static int banner_shown;
    if (banner_shown)
        return cpSpaceNew();
    banner_shown = 1;
    fflush(stdout);
    const int saved = dup(STDOUT_FILENO), null = open("/dev/null", O_WRONLY);
    if (saved >= 0 && null >= 0)
        dup2(null, STDOUT_FILENO);
    cpSpace *space = cpSpaceNew();
    fflush(stdout);
    if (saved >= 0 && null >= 0)
        dup2(saved, STDOUT_FILENO);
    if (saved >= 0)
        close(saved);
    if (null >= 0)
        close(null);
    return space;
}

static void add_shape(sb_instance *inst, cpShape *shape, cpBitmask category, cpBitmask mask)
{
    const sb_contact_params *cp = &inst->scene->contact;
    cpShapeSetElasticity(shape, sqrt(cp->restitution));
    cpShapeSetFriction(shape, sqrt(cp->friction));
    cpShapeSetFilter(shape, cpShapeFilterNew(CP_NO_GROUP, category, mask));
    cpSpaceAddShape(inst->space, shape);
    inst->shapes[inst->shape_count++] = shape;
}

static sb_status fail(sb_instance *inst, sb_status status, char *err, size_t err_size, const char *message)
{
    snprintf(err, err_size, "%s", message);
    chipmunk_destroy(inst);
    return status;
}

static sb_status chipmunk_create(const sb_scene *scene, const char *method, const sb_option *options,
                                 size_t option_count, sb_instance **out, char *err, size_t err_size)
{
    *out = NULL;
    const int native = strcmp(method, "damped_spring") == 0;
    const int pivot = strcmp(method, "pivot_joint") == 0;
    if (!native && !pivot && strcmp(method, "forces") != 0) {
        snprintf(err, err_size, "engine chipmunk has no method \"%s\"", method);
        return SB_ERR_INVALID;
    }
    if (chipmunk_scene_body_count(scene) > 0) {
        if (!pivot) {
            snprintf(err, err_size, "method %s has no rigid bodies (method pivot_joint has)", method);
            return SB_ERR_UNSUPPORTED;
        }
        sb_instance *inst = calloc(1, sizeof *inst);
        cpSpace *space = inst ? new_space_quietly() : NULL;
        if (!space) {
            free(inst);
            snprintf(err, err_size, "out of memory");
            return SB_ERR_NOMEM;
        }
        inst->scene = scene;
        const sb_status st = chipmunk_bodies_create(scene, space, options, option_count, &inst->rigid, err, err_size);
        if (st != SB_OK) {
            free(inst);
            return st;
        }
        *out = inst;
        return SB_OK;
    }
    /* pivot_joint on particles alone: the `forces` mapping, refusing
     * whatever its joint capabilities lack (springs, pins, contacts: its
     * contact capabilities are the bodies') */
    const uint64_t lacking = pivot ? sb_scene_needs(scene) & ~(uint64_t)PIVOT_CAPS : 0;
    for (unsigned bit = 0; bit < SB_CAP_COUNT; ++bit) {
        if (lacking & ((uint64_t)1 << bit)) {
            snprintf(err, err_size, "method pivot_joint cannot express %s (methods forces and damped_spring can)",
                     sb_capability_name(bit));
            return SB_ERR_UNSUPPORTED;
        }
    }
    int iterations = 10;
    for (size_t i = 0; i < option_count; ++i) {
        if (strcmp(options[i].name, "iterations") == 0) {
            if (sb_adapter_option_count(&options[i], &iterations, err, err_size) != 0)
                return SB_ERR_INVALID;
        } else {
            snprintf(err, err_size, "method %s has no option \"%s\" (options: iterations)", method, options[i].name);
            return SB_ERR_INVALID;
        }
    }
    if (scene->dim != 2) {
        snprintf(err, err_size, "engine chipmunk is a 2-D engine; the scene is %d-D", scene->dim);
        return SB_ERR_UNSUPPORTED;
    }
    const int contacts = scene->collider_count > 0 || scene->contact.pairs;
    for (size_t c = 0; contacts && c < scene->collider_count; ++c) {
        if (scene->colliders[c].type == SB_COLLIDER_SPHERE && scene->colliders[c].inside) {
            snprintf(err, err_size, "engine chipmunk cannot express colliders[%zu]: particles inside a sphere", c);
            return SB_ERR_UNSUPPORTED;
        }
    }
    for (size_t i = 0; contacts && i < scene->particle_count; ++i) {
        if (!scene->particles[i].fixed && !(scene->particles[i].radius > 0.0)) {
            snprintf(err, err_size, "engine chipmunk cannot collide particles[%zu]: radius 0 (a point has no shape)", i);
            return SB_ERR_UNSUPPORTED;
        }
    }
    sb_instance *inst = calloc(1, sizeof *inst);
    if (!inst) {
        snprintf(err, err_size, "out of memory");
        return SB_ERR_NOMEM;
    }
    const size_t n = scene->particle_count;
    inst->scene = scene;
    inst->native_springs = native;
    inst->bodies = calloc(n ? n : 1, sizeof(cpBody *));
    inst->shapes = calloc(n + scene->collider_count + 1, sizeof(cpShape *));
    inst->springs = calloc(scene->spring_count + 1, sizeof(cpConstraint *));
    inst->x = calloc(2 * n + 1, sizeof(double));
    inst->v = calloc(2 * n + 1, sizeof(double));
    inst->f = calloc(2 * n + 1, sizeof(double));
    inst->space = new_space_quietly();
    if (!inst->bodies || !inst->shapes || !inst->springs || !inst->x || !inst->v || !inst->f || !inst->space)
        return fail(inst, SB_ERR_NOMEM, err, err_size, "out of memory");
    cpSpaceSetUserData(inst->space, inst);
    cpSpaceSetGravity(inst->space, cpv(scene->gravity[0], scene->gravity[1]));
    cpSpaceSetIterations(inst->space, iterations);
    cpSpaceSetDamping(inst->space, 1.0);
    cpSpaceSetCollisionSlop(inst->space, 1e-6);
    for (size_t i = 0; i < n; ++i) {
        const sb_particle *p = &scene->particles[i];
        if (p->fixed)
            continue;
        cpBody *b = cpSpaceAddBody(inst->space, cpBodyNew(p->mass, INFINITY));
        cpBodySetPosition(b, cpv(p->x[0], p->x[1]));
        cpBodySetVelocity(b, cpv(p->v[0], p->v[1]));
        cpBodySetUserData(b, (cpDataPointer)(uintptr_t)i);
        cpBodySetVelocityUpdateFunc(b, update_velocity);
        inst->bodies[i] = b;
    }
    if (contacts) {
        cpBody *ground = cpSpaceGetStaticBody(inst->space);
        for (size_t i = 0; i < n; ++i)
            if (inst->bodies[i])
                add_shape(inst, cpCircleShapeNew(inst->bodies[i], scene->particles[i].radius, cpvzero),
                          CATEGORY_PARTICLE, CATEGORY_STATIC | (scene->contact.pairs ? CATEGORY_PARTICLE : 0u));
        for (size_t c = 0; c < scene->collider_count; ++c) {
            const sb_collider *col = &scene->colliders[c];
            cpShape *shape;
            if (col->type == SB_COLLIDER_PLANE) {
                /* the line n.x = offset: its closest point to the origin, and along it */
                const cpVect normal = cpv(col->normal[0], col->normal[1]), along = cpvperp(normal);
                const cpVect base = cpvmult(normal, col->offset);
                shape = cpSegmentShapeNew(ground, cpvadd(base, cpvmult(along, -PLANE_HALF_LENGTH)),
                                          cpvadd(base, cpvmult(along, PLANE_HALF_LENGTH)), 0.0);
            } else if (col->type == SB_COLLIDER_SPHERE) {
                shape = cpCircleShapeNew(ground, col->radius, cpv(col->center[0], col->center[1]));
            } else {
                shape = cpBoxShapeNew2(ground, cpBBNew(col->min[0], col->min[1], col->max[0], col->max[1]), 0.0);
            }
            add_shape(inst, shape, CATEGORY_STATIC, CATEGORY_PARTICLE);
        }
    }
    if (native) {
        cpBody *ground = cpSpaceGetStaticBody(inst->space);
        for (size_t k = 0; k < scene->spring_count; ++k) {
            const sb_spring *sp = &scene->springs[k];
            cpBody *a = inst->bodies[sp->a], *b = inst->bodies[sp->b];
            /* a pinned end: a point of the static body, anchored where the particle is */
            const sb_particle *pa = &scene->particles[sp->a], *pb = &scene->particles[sp->b];
            const cpVect anchor_a = a ? cpvzero : cpv(pa->x[0], pa->x[1]);
            const cpVect anchor_b = b ? cpvzero : cpv(pb->x[0], pb->x[1]);
            cpConstraint *spring = cpDampedSpringNew(a ? a : ground, b ? b : ground, anchor_a, anchor_b, sp->rest,
                                                     sp->k, sp->damping);
            cpSpaceAddConstraint(inst->space, spring);
            inst->springs[inst->spring_count++] = spring;
        }
    }
    *out = inst;
    return SB_OK;
}

static sb_status chipmunk_read_state(sb_instance *inst, double *positions, double *velocities)
{
    const sb_scene *s = inst->scene;
    for (size_t i = 0; i < s->particle_count; ++i) {
        const cpBody *b = inst->bodies[i];
        const cpVect p = b ? cpBodyGetPosition(b) : cpv(s->particles[i].x[0], s->particles[i].x[1]);
        const cpVect w = b ? cpBodyGetVelocity(b) : cpvzero;
        const double lost = inst->diverged ? NAN : 0.0;
        if (positions)
            positions[2 * i] = p.x + lost, positions[2 * i + 1] = p.y + lost;
        if (velocities)
            velocities[2 * i] = w.x + lost, velocities[2 * i + 1] = w.y + lost;
    }
    return SB_OK;
}

static sb_status chipmunk_step(sb_instance *inst, double h, char *err, size_t err_size)
{
    if (inst->rigid)
        return chipmunk_bodies_step(inst->rigid, h, err, err_size);
    if (inst->diverged)
        return SB_OK;
    for (size_t i = 0; i < inst->scene->particle_count; ++i) {
        const cpBody *b = inst->bodies[i];
        if (!b)
            continue;
        const cpVect p = cpBodyGetPosition(b), w = cpBodyGetVelocity(b);
        if (!(fabs(p.x) + fabs(p.y) + h * (fabs(w.x) + fabs(w.y)) < DIVERGED_BOUND)) {
            inst->diverged = 1;
            return SB_OK;
        }
    }
    inst->forces_fresh = 0;
    cpSpaceStep(inst->space, h);
    return SB_OK;
}

static sb_status chipmunk_read_bodies(sb_instance *inst, sb_body_state *out)
{
    return inst->rigid ? chipmunk_bodies_read(inst->rigid, out) : SB_OK;
}

static char chipmunk_version[64];

static sb_engine chipmunk_engine = {
    SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), "chipmunk", chipmunk_version,
    SB_PRECISION_DOUBLE, CHIPMUNK_CAPS | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS, (uint32_t)(sizeof chipmunk_methods / sizeof chipmunk_methods[0]),
    chipmunk_methods, chipmunk_create, chipmunk_step, chipmunk_read_state, chipmunk_destroy, NULL,
    0, NULL, NULL, 0, NULL, NULL, chipmunk_read_bodies};

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t host_abi_major, uint32_t host_abi_minor)
{
    (void)host_abi_major;
    (void)host_abi_minor;
    snprintf(chipmunk_version, sizeof chipmunk_version, "%s", cpVersionString);
    chipmunk_engine.precision = sizeof(cpFloat) == sizeof(double) ? SB_PRECISION_DOUBLE : SB_PRECISION_FLOAT;
    return &chipmunk_engine;
}
