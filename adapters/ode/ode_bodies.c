/* ODE 0.16's rigid bodies and joints as stepbench's (issue 23).
 *
 * Mapping of a scene of bodies:
 *   - each sb_body is a dBody whose frame is the scene's body frame: its
 *     origin the centre of mass (dMassSetParameters with c = 0: ODE asserts
 *     the centre of mass at the body origin), its inertia tensor in that
 *     frame I_body = R diag(I1, I2, I3) R^T, R the rotation of the scene's
 *     inertia_frame (the principal axes in the body frame);
 *   - dBodySetQuaternion takes (w, x, y, z) turning the body frame into the
 *     world, as the scene's q; dBodySetAngularVel and dBodyGetAngularVel
 *     are world-frame omega, as plugin.h's; so the read-back is ODE's own
 *     state with no change of frame;
 *   - a hinge is a dJointCreateHinge, a ball a dJointCreateBall, attached
 *     to (a, b), or to (a, 0) when b is the world; anchor and axis are set
 *     in world coordinates after dJointAttach, at the bodies' t = 0 pose,
 *     and ODE keeps them in each body's frame. Maximal coordinates: every
 *     body keeps 6 dof and each joint adds constraint rows, held by the
 *     LCP solve and pushed back by the world's ERP (Baumgarte: a fraction
 *     erp of the position error corrected per step) with CFM softening the
 *     rows, so the joints drift by a measured amount;
 *   - one dWorldStep (or dWorldQuickStep) per step: velocities from the
 *     forces and constraint impulses, then x += h v and, with ODE's
 *     default infinitesimal rotation mode (dBodySetFiniteRotationMode 0),
 *     q += h/2 (0, w) q renormalised: symplectic Euler;
 *   - the gyroscopic term: dBodySetGyroscopicMode 1 (ODE's default) takes
 *     the body's w x I w implicitly (one linearised step of
 *     I (w' - w)/h = -w' x I w', Lacoursiere); 0 drops it, so a
 *     torque-free body's world omega stays constant (E and |L| kept
 *     exactly, the body never flips).
 *   - contacts (issue 24), made only when the scene has colliders or
 *     contact.pairs, so a scene without them steps as before: each body's
 *     shape is a geom on its dBody, centred on the centre of mass in the
 *     body frame (a dSphere; a dBox of twice the half extents; a dCapsule
 *     of the radius and 2 half_length, whose axis ODE puts along the geom's
 *     z, turned onto the body's y by dGeomSetOffsetRotation R_x(-90 deg));
 *     a body with no shape has no geom. A plane collider n.x = offset,
 *     solid where n.x < offset, is dCreatePlane(n, offset): ODE's plane
 *     a x + b y + c z = d is solid on the same side (depth d - n.p); a
 *     sphere or box collider a static dSphere or dBox (no body) at its
 *     centre, met from outside. Bodies collide with the colliders, and with each other only when the scene sets
 *     contact.pairs (category bits); two bodies a joint connects do not
 *     collide (the usual ODE near callback: a hinge's links overlap at the
 *     anchor by construction). Each step dSpaceCollide calls the near
 *     callback, which makes up to 8 dContact joints a pair in one group,
 *     the step solves them with the bodies' joints, and the group is
 *     emptied;
 *   - a contact: the normal row is u_n >= 0 with force >= 0; with e > 0
 *     dContactBounce asks u_n' >= -e u_n for any approach speed
 *     (bounce_vel = 0, the lowest threshold ODE takes). Penetration is
 *     pushed out by the world's ERP and CFM (Baumgarte: erp * depth / h
 *     a step, no cap: dWorldSetContactMaxCorrectingVel dInfinity and
 *     surface layer 0, both ODE's defaults, set here), not a contact's own
 *     dContactSoftERP/SoftCFM. Friction is a pyramid: two rows along
 *     dPlaneSpace(n) (ODE's fixed pair of tangents of the normal, not the
 *     slip's direction; no dContactFDir1), each bounded by mu times the
 *     contact's normal force (dContactApprox1; without it mu would be a
 *     force limit in newtons). Sliding obliquely to those two directions,
 *     both rows saturate and the friction is mu N (+-1, +-1): up to sqrt 2
 *     stronger than Coulomb's cone and not against the slip, so a slope
 *     turned to them slides slower and bends its path (the test measures
 *     it). mu and e are the scene's contact.friction and contact.restitution
 *     set on every contact in the callback, so a pair's values are exact
 *     and no combine rule enters.
 * Every default that changes the answer is set here, not inherited:
 * auto-disable (sleeping) off, linear and angular damping 0, the angular
 * speed cap dInfinity, the world's ERP/CFM from the options (ODE's 0.2 and
 * 1e-10 by default), quickstep's iterations (ODE's 20),
 * over-relaxation (ODE's 1.3, not an option) and its random row order
 * (seeded with 0 at create).
 */
#include "ode_bodies.h"

#include <math.h>
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adapter_common.h"
#include "stepbench/quaternion.h"

struct ode_bodies {
    const sb_scene *scene;  /* borrowed: the host keeps it alive */
    dWorldID world;         /* owns the bodies and joints */
    dBodyID *bodies;        /* scene order */
    int quickstep;
    dSpaceID space;         /* NULL without contacts; owns the geoms */
    dJointGroupID contacts; /* this step's contact joints */
};

/* geom categories: bodies collide with the static colliders, and with each other
 * only when the scene asks for contact pairs */
#define CATEGORY_BODY 1u
#define CATEGORY_STATIC 2u
enum { MAX_CONTACTS = 8 }; /* a pair's contact points: dBox-dBox gives up to 8 */

static const char *const kBodyMethods[ODE_BODY_METHOD_COUNT] = {"gyro_implicit", "gyro_off", "quick_gyro_implicit"};

int ode_body_method(const char *name)
{
    for (int m = 0; m < ODE_BODY_METHOD_COUNT; ++m)
        if (strcmp(name, kBodyMethods[m]) == 0)
            return m;
    return -1;
}

int ode_body_settings_parse(int method, const sb_option *options, size_t option_count, ode_body_settings *out,
                            char *err, size_t err_size)
{
    const char *name = kBodyMethods[method];
    *out = (ode_body_settings){method != 1, method == 2, 20, 0.2, 1e-10};
    for (size_t i = 0; i < option_count; ++i) {
        const sb_option *o = &options[i];
        if (strcmp(o->name, "erp") == 0) {
            if (sb_adapter_option_positive(o, &out->erp, err, err_size) != 0)
                return -1;
            if (out->erp > 1.0) {
                snprintf(err, err_size, "option erp: expected a number in (0, 1], got \"%s\"", o->value);
                return -1;
            }
        } else if (strcmp(o->name, "cfm") == 0) {
            if (sb_adapter_option_positive(o, &out->cfm, err, err_size) != 0)
                return -1;
        } else if (strcmp(o->name, "iterations") == 0 && out->quickstep) {
            if (sb_adapter_option_count(o, &out->iterations, err, err_size) != 0)
                return -1;
        } else {
            snprintf(err, err_size, "method %s has no option \"%s\" (options: erp, cfm%s)", name, o->name,
                     out->quickstep ? ", iterations" : "");
            return -1;
        }
    }
    return 0;
}

void ode_bodies_destroy(ode_bodies *b)
{
    if (!b)
        return;
    if (b->contacts)
        dJointGroupDestroy(b->contacts);
    if (b->space)
        dSpaceDestroy(b->space); /* destroys its geoms */
    if (b->world)
        dWorldDestroy(b->world); /* destroys its bodies and joints */
    free(b->bodies);
    free(b);
}

/* The inertia tensor in the body frame: I_body = R diag(I) R^T, R's
 * columns the principal axes (the inertia_frame turning e_j). */
static void body_frame_tensor(const sb_body *body, double T[3][3])
{
    double R[3][3];
    for (int j = 0; j < 3; ++j) {
        const double e[3] = {j == 0, j == 1, j == 2};
        double col[3];
        sb_quat_rotate(body->inertia_frame, e, col);
        for (int i = 0; i < 3; ++i)
            R[i][j] = col[i];
    }
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) {
            double s = 0.0;
            for (int j = 0; j < 3; ++j)
                s += R[i][j] * body->inertia[j] * R[k][j];
            T[i][k] = s;
        }
    /* exactly symmetric, as dMassSetParameters stores one triangle */
    T[1][0] = T[0][1], T[2][0] = T[0][2], T[2][1] = T[1][2];
}

/* The bodies' shapes and the scene's planes as geoms in one space (see
 * the mapping above), and the world's contact settings. */
static void add_geoms(ode_bodies *b, const sb_scene *scene)
{
    const size_t n = scene->body_count;
    dWorldSetContactMaxCorrectingVel(b->world, dInfinity); /* ODE's default: no cap on the push-out */
    dWorldSetContactSurfaceLayer(b->world, 0.0);           /* ODE's default: no allowed penetration */
    b->space = n < 64 ? dSimpleSpaceCreate(0) : dHashSpaceCreate(0);
    b->contacts = dJointGroupCreate(0);
    for (size_t i = 0; i < n; ++i) {
        const sb_shape *sh = &scene->bodies[i].shape;
        dGeomID g;
        if (sh->type == SB_SHAPE_SPHERE) {
            g = dCreateSphere(b->space, sh->radius);
        } else if (sh->type == SB_SHAPE_BOX) {
            g = dCreateBox(b->space, 2 * sh->half_extents[0], 2 * sh->half_extents[1], 2 * sh->half_extents[2]);
        } else if (sh->type == SB_SHAPE_CAPSULE) {
            g = dCreateCapsule(b->space, sh->radius, 2 * sh->half_length);
        } else {
            continue; /* no shape: the body collides with nothing */
        }
        dGeomSetBody(g, b->bodies[i]);
        if (sh->type == SB_SHAPE_CAPSULE) {
            /* ODE's capsule lies along the geom's z; R_x(-90 deg) takes z
             * to the body's y (its columns: the geom's axes in the body) */
            dMatrix3 R;
            dRFromAxisAndAngle(R, 1, 0, 0, -M_PI / 2);
            dGeomSetOffsetRotation(g, R);
        }
        dGeomSetCategoryBits(g, CATEGORY_BODY);
        dGeomSetCollideBits(g, CATEGORY_STATIC | (scene->contact.pairs ? CATEGORY_BODY : 0u));
    }
    for (size_t c = 0; c < scene->collider_count; ++c) {
        const sb_collider *col = &scene->colliders[c]; /* a sphere is met from outside: create refused inside */
        dGeomID g;
        if (col->type == SB_COLLIDER_PLANE) {
            g = dCreatePlane(b->space, col->normal[0], col->normal[1], col->normal[2], col->offset);
        } else if (col->type == SB_COLLIDER_SPHERE) {
            g = dCreateSphere(b->space, col->radius); /* no body: static where it is put */
            dGeomSetPosition(g, col->center[0], col->center[1], col->center[2]);
        } else {
            g = dCreateBox(b->space, col->max[0] - col->min[0], col->max[1] - col->min[1], col->max[2] - col->min[2]);
            dGeomSetPosition(g, 0.5 * (col->min[0] + col->max[0]), 0.5 * (col->min[1] + col->max[1]),
                             0.5 * (col->min[2] + col->max[2]));
        }
        dGeomSetCategoryBits(g, CATEGORY_STATIC);
        dGeomSetCollideBits(g, CATEGORY_BODY);
    }
}

/* dSpaceCollide's callback for a pair whose bounding boxes overlap: the
 * pair's contact points, each a contact joint with the scene's mu and e. */
static void near_callback(void *data, dGeomID ga, dGeomID gb)
{
    ode_bodies *b = data;
    const dBodyID ba = dGeomGetBody(ga), bb = dGeomGetBody(gb);
    if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact))
        return; /* jointed bodies do not collide */
    dContact contact[MAX_CONTACTS];
    const int count = dCollide(ga, gb, MAX_CONTACTS, &contact[0].geom, sizeof(dContact));
    const sb_contact_params *cp = &b->scene->contact;
    for (int i = 0; i < count; ++i) {
        dSurfaceParameters *s = &contact[i].surface;
        memset(s, 0, sizeof *s);
        s->mode = dContactApprox1 | (cp->restitution > 0.0 ? dContactBounce : 0);
        s->mu = cp->friction;             /* Coulomb: the bound is mu times the normal force (Approx1) */
        s->bounce = cp->restitution;      /* Newton's e */
        s->bounce_vel = 0.0;              /* no threshold: every approach bounces */
        const dJointID j = dJointCreateContact(b->world, b->contacts, &contact[i]);
        dJointAttach(j, ba, bb);          /* the normal points into ga's body, as dCollide gives it */
    }
}

sb_status ode_bodies_create(const sb_scene *scene, const char *method, const ode_body_settings *settings,
                            ode_bodies **out, char *err, size_t err_size)
{
    *out = NULL;
    if (scene->dim != 3) {
        snprintf(err, err_size, "method %s is 3-D: ODE's bodies turn in 3-D, a %d-D scene is skipped", method,
                 scene->dim);
        return SB_ERR_UNSUPPORTED;
    }
    if (scene->particle_count || scene->spring_count) {
        snprintf(err, err_size,
                 "method %s steps rigid bodies alone: the scene also has %zu particles, %zu springs, %zu colliders%s",
                 method, scene->particle_count, scene->spring_count, scene->collider_count,
                 scene->contact.pairs ? " and sphere contacts" : "");
        return SB_ERR_UNSUPPORTED;
    }
    for (size_t c = 0; c < scene->collider_count; ++c)
        if (scene->colliders[c].type == SB_COLLIDER_SPHERE && scene->colliders[c].inside) {
            snprintf(err, err_size, "method %s cannot express colliders[%zu]: bodies inside a sphere (ODE's dSphere "
                     "is solid)", method, c);
            return SB_ERR_UNSUPPORTED;
        }
    const size_t n = scene->body_count;
    for (size_t k = 0; k < scene->joint_count; ++k) {
        const sb_joint *j = &scene->joints[k];
        if (j->type != SB_JOINT_HINGE && j->type != SB_JOINT_BALL) {
            snprintf(err, err_size, "joints[%zu]: unknown joint type %d", k, (int)j->type);
            return SB_ERR_INVALID;
        }
        if (j->a >= n || (j->b != SB_WORLD && j->b >= n) || j->a == j->b) {
            snprintf(err, err_size, "joints[%zu]: bodies a = %u, b = %u do not name two of the %zu bodies", k, j->a,
                     j->b, n);
            return SB_ERR_INVALID;
        }
    }
    ode_bodies *b = calloc(1, sizeof *b);
    if (b)
        b->bodies = calloc(n ? n : 1, sizeof(dBodyID));
    if (!b || !b->bodies) {
        free(b);
        snprintf(err, err_size, "out of memory for %zu bodies", n);
        return SB_ERR_NOMEM;
    }
    b->scene = scene;
    b->quickstep = settings->quickstep;
    b->world = dWorldCreate();
    dWorldSetGravity(b->world, scene->gravity[0], scene->gravity[1], scene->gravity[2]);
    dWorldSetERP(b->world, settings->erp);
    dWorldSetCFM(b->world, settings->cfm);
    dWorldSetAutoDisableFlag(b->world, 0);
    dWorldSetLinearDamping(b->world, 0.0);
    dWorldSetAngularDamping(b->world, 0.0);
    dWorldSetMaxAngularSpeed(b->world, dInfinity);
    dWorldSetQuickStepNumIterations(b->world, settings->iterations);
    /* dWorldQuickStep reorders its rows at random every 8 sweeps (ODE's
     * RANDOMLY_REORDER_CONSTRAINTS, from the process-wide dRand): a fixed
     * seed at create makes a run repeat whatever ran before it. */
    if (settings->quickstep)
        dRandSetSeed(0);
    for (size_t i = 0; i < n; ++i) {
        const sb_body *body = &scene->bodies[i];
        double T[3][3];
        body_frame_tensor(body, T);
        dMass m;
        dMassSetParameters(&m, body->mass, 0, 0, 0, T[0][0], T[1][1], T[2][2], T[0][1], T[0][2], T[1][2]);
        if (!dMassCheck(&m)) { /* dBodySetMass would assert */
            snprintf(err, err_size, "bodies[%zu]: ODE refuses its mass %g and inertia (%g, %g, %g)", i, body->mass,
                     body->inertia[0], body->inertia[1], body->inertia[2]);
            ode_bodies_destroy(b);
            return SB_ERR_INVALID;
        }
        dBodyID id = dBodyCreate(b->world);
        dBodySetMass(id, &m);
        dBodySetPosition(id, body->x[0], body->x[1], body->x[2]);
        const dQuaternion q = {body->q[0], body->q[1], body->q[2], body->q[3]}; /* (w, x, y, z) both */
        dBodySetQuaternion(id, q);
        dBodySetLinearVel(id, body->v[0], body->v[1], body->v[2]);
        dBodySetAngularVel(id, body->omega[0], body->omega[1], body->omega[2]); /* world frame both */
        dBodySetAutoDisableFlag(id, 0);
        dBodySetDamping(id, 0.0, 0.0);
        dBodySetMaxAngularSpeed(id, dInfinity);
        dBodySetFiniteRotationMode(id, 0);
        dBodySetGyroscopicMode(id, settings->gyroscopic);
        dBodySetGravityMode(id, 1);
        b->bodies[i] = id;
    }
    for (size_t k = 0; k < scene->joint_count; ++k) {
        const sb_joint *j = &scene->joints[k];
        const dBodyID a = b->bodies[j->a], other = j->b == SB_WORLD ? 0 : b->bodies[j->b];
        dJointID id;
        if (j->type == SB_JOINT_HINGE) {
            id = dJointCreateHinge(b->world, 0);
            dJointAttach(id, a, other);
            dJointSetHingeAnchor(id, j->anchor[0], j->anchor[1], j->anchor[2]);
            dJointSetHingeAxis(id, j->axis[0], j->axis[1], j->axis[2]);
        } else {
            id = dJointCreateBall(b->world, 0);
            dJointAttach(id, a, other);
            dJointSetBallAnchor(id, j->anchor[0], j->anchor[1], j->anchor[2]);
        }
    }
    if (scene->collider_count || scene->contact.pairs)
        add_geoms(b, scene);
    *out = b;
    return SB_OK;
}

sb_status ode_bodies_step(ode_bodies *b, double h, char *err, size_t err_size)
{
    if (b->space)
        dSpaceCollide(b->space, b, near_callback);
    const int ok = b->quickstep ? dWorldQuickStep(b->world, h) : dWorldStep(b->world, h);
    if (b->contacts)
        dJointGroupEmpty(b->contacts);
    if (!ok) {
        snprintf(err, err_size, "%s returned failure (out of memory in ODE's step)",
                 b->quickstep ? "dWorldQuickStep" : "dWorldStep");
        return SB_ERR_INTERNAL;
    }
    for (size_t i = 0; i < b->scene->body_count; ++i) {
        const dReal *x = dBodyGetPosition(b->bodies[i]), *w = dBodyGetAngularVel(b->bodies[i]);
        if (!isfinite(x[0] + x[1] + x[2] + w[0] + w[1] + w[2])) {
            snprintf(err, err_size, "bodies[%zu]: non-finite state after %s with h = %g s", i,
                     b->quickstep ? "dWorldQuickStep" : "dWorldStep", h);
            return SB_ERR_NUMERIC;
        }
    }
    return SB_OK;
}

void ode_bodies_read(const ode_bodies *b, sb_body_state *out)
{
    for (size_t i = 0; i < b->scene->body_count; ++i) {
        const dBodyID id = b->bodies[i];
        const dReal *x = dBodyGetPosition(id), *q = dBodyGetQuaternion(id), *v = dBodyGetLinearVel(id),
                    *w = dBodyGetAngularVel(id);
        sb_body_state *s = &out[i];
        for (int d = 0; d < 3; ++d) {
            s->x[d] = x[d];
            s->v[d] = v[d];
            s->omega[d] = w[d];
        }
        for (int d = 0; d < 4; ++d)
            s->q[d] = q[d];
    }
}
