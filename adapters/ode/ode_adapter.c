/* ODE 0.16 as a stepbench engine.
 *
 * Mapping of a scene:
 *   - each free particle is a dBody with the particle's mass at its centre
 *     (a sphere mass of its radius, or 1 cm for a point: the inertia never
 *     matters because every force acts at the centre); pinned particles are
 *     not bodies at all but fixed points of the world;
 *   - gravity is the world's; ODE's auto-disable and damping stay off;
 *   - one dWorldStep (solver=step, default) or dWorldQuickStep
 *     (solver=quickstep, iterations=N, default 20) per call;
 *   - method `forces`: the adapter adds the scene's spring and drag forces
 *     (computed as the core computes them) before every step, and ODE
 *     integrates them: symplectic Euler;
 *   - method `dball`: each spring is a dDBall joint holding the rest length,
 *     made soft with ERP = hk/(hk + c) and CFM = 1/(hk + c) (ODE manual,
 *     "How do I make a spring"), which ODE solves implicitly; drag is still
 *     a force. Exact for springs along their line; a DBall joint acts only
 *     along the line between its anchors, as the scene's springs do.
 *   - contacts (only when the scene has colliders or sphere contacts):
 *     each particle gets a sphere geom of its radius (a point particle,
 *     radius 0, cannot collide in ODE and is skipped with that reason);
 *     a plane collider is a dPlane, a box a static dBox, a sphere a static
 *     dSphere (particles inside a sphere cannot be expressed: skipped). The
 *     near callback makes contact joints with the scene's restitution
 *     (dContactBounce, bounce_vel = 0: no threshold) and Coulomb friction
 *     mu; ODE keeps its soft-contact ERP 0.2 and CFM 1e-10, so a resting
 *     contact sinks slightly and is pushed out over a few steps.
 *   - rigid bodies and hinge/ball joints (methods gyro_implicit, gyro_off,
 *     quick_gyro_implicit): ode_bodies.c, which says how they map, and how
 *     the bodies collide with plane colliders and each other (issue 24).
 *     Those methods step a scene of bodies alone; on a scene of free particles
 *     without contacts (what their caps let through) they run as `forces`
 *     does, with dWorldQuickStep for the quick one.
 */
#include <ode/ode.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adapter_common.h"
#include "ode_bodies.h"

#define ODE_CAPS                                                                                   \
    (SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_DRAG | SB_CAP_PINNED | \
     SB_CAP_PLANE | SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER | SB_CAP_SPHERE_CONTACTS |             \
     SB_CAP_RESTITUTION | SB_CAP_FRICTION)

/* geom categories: particles collide with statics, and with each other
 * only when the scene asks for sphere contacts */
#define CATEGORY_PARTICLE 1u
#define CATEGORY_STATIC 2u

static const sb_method ode_methods[] = {
    {"forces", "springs and drag as forces the adapter adds each step; ODE integrates (symplectic Euler)", 1,
     ODE_CAPS},
    {"dball", "springs as dDBall joints with ERP = hk/(hk+c), CFM = 1/(hk+c) (implicit); drag as forces", 1,
     ODE_CAPS},
    ODE_BODY_METHOD_ENTRIES,
};

struct sb_instance {
    const sb_scene *scene; /* borrowed: the host keeps it alive for the instance's life */
    dWorldID world;
    dBodyID *bodies;       /* NULL for pinned particles */
    dJointID *joints;      /* dball: one per spring */
    int use_joints, quickstep, iterations;
    double joint_h;        /* the h the joints' ERP/CFM were set for */
    double *x, *v, *f;     /* dof-long scratch */
    dSpaceID space;        /* NULL without contacts */
    dJointGroupID contacts;
    ode_bodies *rigid;     /* a scene of rigid bodies: everything else unused */
};

static int ode_initialised;

/* ODE keeps per-thread scratch memory after dWorldStep until dCloseODE;
 * the module that initialised ODE closes it when it is unloaded, or the
 * memory is lost with the module (valgrind and LeakSanitizer say so). */
__attribute__((destructor)) static void ode_close_on_unload(void)
{
    if (ode_initialised)
        dCloseODE();
}

static void set_joint_softness(sb_instance *inst, double h)
{
    for (size_t k = 0; k < inst->scene->spring_count; ++k) {
        const sb_spring *sp = &inst->scene->springs[k];
        const double hk = h * sp->k, c = sp->damping;
        dJointSetDBallParam(inst->joints[k], dParamERP, hk / (hk + c));
        dJointSetDBallParam(inst->joints[k], dParamCFM, 1.0 / (hk + c));
    }
    inst->joint_h = h;
}

static void near_callback(void *data, dGeomID a, dGeomID b)
{
    sb_instance *inst = data;
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (!ba && !bb)
        return;
    dContact contact[4];
    const int n = dCollide(a, b, 4, &contact[0].geom, sizeof(dContact));
    const sb_contact_params *cp = &inst->scene->contact;
    for (int i = 0; i < n; ++i) {
        contact[i].surface.mode = (cp->restitution > 0.0 ? dContactBounce : 0);
        contact[i].surface.mu = cp->friction;
        contact[i].surface.bounce = cp->restitution;
        contact[i].surface.bounce_vel = 0.0;
        dJointID j = dJointCreateContact(inst->world, inst->contacts, &contact[i]);
        dJointAttach(j, ba, bb);
    }
}

static void ode_destroy(sb_instance *inst)
{
    if (!inst)
        return;
    ode_bodies_destroy(inst->rigid);
    if (inst->contacts)
        dJointGroupDestroy(inst->contacts);
    if (inst->space)
        dSpaceDestroy(inst->space); /* destroys its geoms */
    if (inst->world)
        dWorldDestroy(inst->world); /* destroys its bodies and joints */
    free(inst->bodies);
    free(inst->joints);
    free(inst->x), free(inst->v), free(inst->f);
    free(inst);
}

/* A rigid-body method takes what its caps claim (3-D bodies, hinge and
 * ball joints; free particles) and refuses the rest with the reason. The
 * scene is read no further than the host filled it. */
static sb_status body_method_fits(const sb_scene *scene, const char *method, char *err, size_t err_size)
{
    sb_scene known = sb_scene_default();
    known.body_count = 0;
    known.joint_count = 0;
    memcpy(&known, scene, scene->struct_size < sizeof known ? scene->struct_size : sizeof known);
    uint64_t lacking = sb_scene_needs(&known) & ~(uint64_t)ODE_BODY_CAPS;
    if (known.body_count)
        lacking &= ~(uint64_t)(SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER); /* ode_bodies_create names them */
    else if (known.collider_count || known.contact.pairs) {
        /* the caps' contacts are the bodies' (ode_bodies.c); particles
         * collide in forces and dball, whose mu is another mapping */
        snprintf(err, err_size, "method %s collides rigid bodies: a particle scene's contacts are stepped by forces "
                 "and dball", method);
        return SB_ERR_UNSUPPORTED;
    }
    if (lacking & SB_CAP_DIM2) {
        snprintf(err, err_size, "method %s is 3-D (ODE's bodies turn in 3-D here): a 2-D scene is skipped", method);
        return SB_ERR_UNSUPPORTED;
    }
    for (unsigned c = 0; c < SB_CAP_COUNT; ++c)
        if (lacking & (1ull << c)) {
            snprintf(err, err_size, "method %s cannot express %s (it steps rigid bodies and joints; forces and dball "
                     "step particle scenes)", method, sb_capability_name(c));
            return SB_ERR_UNSUPPORTED;
        }
    return SB_OK;
}

static sb_status ode_create(const sb_scene *scene, const char *method, const sb_option *options,
                            size_t option_count, sb_instance **out, char *err, size_t err_size)
{
    *out = NULL;
    const int joints = strcmp(method, "dball") == 0;
    const int body_method = ode_body_method(method);
    if (!joints && body_method < 0 && strcmp(method, "forces") != 0) {
        snprintf(err, err_size, "engine ode has no method \"%s\"", method);
        return SB_ERR_INVALID;
    }
    ode_body_settings settings;
    if (body_method >= 0) {
        if (ode_body_settings_parse(body_method, options, option_count, &settings, err, err_size) != 0)
            return SB_ERR_INVALID;
        const sb_status fits = body_method_fits(scene, method, err, err_size);
        if (fits != SB_OK)
            return fits;
    }
    const int has_bodies = scene->struct_size >= sizeof(sb_scene) && scene->body_count > 0;
    if (has_bodies && body_method < 0) {
        snprintf(err, err_size, "method %s has no rigid bodies (gyro_implicit, gyro_off and quick_gyro_implicit step them)",
                 method);
        return SB_ERR_UNSUPPORTED;
    }
    if (!ode_initialised) {
        dInitODE2(0);
        ode_initialised = 1;
    }
    sb_instance *inst = calloc(1, sizeof *inst);
    if (!inst) {
        snprintf(err, err_size, "out of memory");
        return SB_ERR_NOMEM;
    }
    inst->scene = scene;
    if (has_bodies) {
        const sb_status st = ode_bodies_create(scene, method, &settings, &inst->rigid, err, err_size);
        if (st != SB_OK) {
            ode_destroy(inst);
            return st;
        }
        *out = inst;
        return SB_OK;
    }
    inst->use_joints = joints;
    inst->iterations = 20;
    if (body_method >= 0) { /* free particles: the forces mapping, options already read */
        inst->quickstep = settings.quickstep;
        inst->iterations = settings.iterations;
        option_count = 0;
    }
    for (size_t i = 0; i < option_count; ++i) {
        const sb_option *o = &options[i];
        if (strcmp(o->name, "solver") == 0) {
            if (strcmp(o->value, "step") != 0 && strcmp(o->value, "quickstep") != 0) {
                snprintf(err, err_size, "option solver: expected step or quickstep, got \"%s\"", o->value);
                ode_destroy(inst);
                return SB_ERR_INVALID;
            }
            inst->quickstep = o->value[0] == 'q';
        } else if (strcmp(o->name, "iterations") == 0) {
            if (sb_adapter_option_count(o, &inst->iterations, err, err_size) != 0) {
                ode_destroy(inst);
                return SB_ERR_INVALID;
            }
        } else if (strcmp(o->name, "ccd") == 0) {
            /* ODE has no continuous collision detection: off is what it
             * does anyway, on cannot be expressed. */
            int on = 0;
            if (sb_adapter_option_on_off(o, &on, err, err_size) != 0) {
                ode_destroy(inst);
                return SB_ERR_INVALID;
            }
            if (on) {
                snprintf(err, err_size, "engine ode has no continuous collision detection (ccd=on)");
                ode_destroy(inst);
                return SB_ERR_UNSUPPORTED;
            }
        } else {
            snprintf(err, err_size, "method %s has no option \"%s\" (options: solver, iterations, ccd)", method,
                     o->name);
            ode_destroy(inst);
            return SB_ERR_INVALID;
        }
    }
    const size_t n = scene->particle_count, dim = (size_t)scene->dim, dof = n * dim;
    inst->bodies = calloc(n ? n : 1, sizeof(dBodyID));
    inst->joints = calloc(scene->spring_count ? scene->spring_count : 1, sizeof(dJointID));
    inst->x = calloc(dof ? dof : 1, sizeof(double));
    inst->v = calloc(dof ? dof : 1, sizeof(double));
    inst->f = calloc(dof ? dof : 1, sizeof(double));
    if (!inst->bodies || !inst->joints || !inst->x || !inst->v || !inst->f) {
        ode_destroy(inst);
        snprintf(err, err_size, "out of memory for %zu particles", n);
        return SB_ERR_NOMEM;
    }
    inst->world = dWorldCreate();
    dWorldSetGravity(inst->world, scene->gravity[0], scene->gravity[1], scene->gravity[2]);
    dWorldSetAutoDisableFlag(inst->world, 0);
    dWorldSetDamping(inst->world, 0.0, 0.0);
    dWorldSetQuickStepNumIterations(inst->world, inst->iterations);
    if (body_method >= 0) {
        dWorldSetERP(inst->world, settings.erp);
        dWorldSetCFM(inst->world, settings.cfm);
    }
    for (size_t i = 0; i < n; ++i) {
        const sb_particle *p = &scene->particles[i];
        if (p->fixed)
            continue;
        dBodyID b = dBodyCreate(inst->world);
        dMass m;
        dMassSetSphereTotal(&m, p->mass, p->radius > 0.0 ? p->radius : 0.01);
        dBodySetMass(b, &m);
        dBodySetPosition(b, p->x[0], p->x[1], p->x[2]);
        dBodySetLinearVel(b, p->v[0], p->v[1], p->v[2]);
        dBodySetGravityMode(b, 1);
        inst->bodies[i] = b;
    }
    if (scene->collider_count > 0 || scene->contact.pairs) {
        for (size_t c = 0; c < scene->collider_count; ++c) {
            if (scene->colliders[c].type == SB_COLLIDER_SPHERE && scene->colliders[c].inside) {
                ode_destroy(inst);
                snprintf(err, err_size, "engine ode cannot express colliders[%zu]: particles inside a sphere", c);
                return SB_ERR_UNSUPPORTED;
            }
        }
        for (size_t i = 0; i < n; ++i) {
            if (!scene->particles[i].fixed && !(scene->particles[i].radius > 0.0)) {
                ode_destroy(inst);
                snprintf(err, err_size, "engine ode cannot collide particles[%zu]: radius 0 (a point has no geom)", i);
                return SB_ERR_UNSUPPORTED;
            }
        }
        inst->space = n < 64 ? dSimpleSpaceCreate(0) : dHashSpaceCreate(0);
        inst->contacts = dJointGroupCreate(0);
        for (size_t i = 0; i < n; ++i) {
            if (!inst->bodies[i])
                continue;
            dGeomID g = dCreateSphere(inst->space, scene->particles[i].radius);
            dGeomSetBody(g, inst->bodies[i]);
            dGeomSetCategoryBits(g, CATEGORY_PARTICLE);
            dGeomSetCollideBits(g, CATEGORY_STATIC | (scene->contact.pairs ? CATEGORY_PARTICLE : 0u));
        }
        for (size_t c = 0; c < scene->collider_count; ++c) {
            const sb_collider *col = &scene->colliders[c];
            dGeomID g;
            if (col->type == SB_COLLIDER_PLANE) {
                g = dCreatePlane(inst->space, col->normal[0], col->normal[1], col->normal[2], col->offset);
            } else if (col->type == SB_COLLIDER_SPHERE) {
                g = dCreateSphere(inst->space, col->radius);
                dGeomSetPosition(g, col->center[0], col->center[1], col->center[2]);
            } else {
                /* a 2-D scene's box has no z extent: give it a unit one */
                const double lz = scene->dim == 2 ? 1.0 : col->max[2] - col->min[2];
                g = dCreateBox(inst->space, col->max[0] - col->min[0], col->max[1] - col->min[1], lz);
                dGeomSetPosition(g, 0.5 * (col->min[0] + col->max[0]), 0.5 * (col->min[1] + col->max[1]),
                                 scene->dim == 2 ? 0.0 : 0.5 * (col->min[2] + col->max[2]));
            }
            dGeomSetCategoryBits(g, CATEGORY_STATIC);
            dGeomSetCollideBits(g, CATEGORY_PARTICLE);
        }
    }
    if (joints) {
        for (size_t k = 0; k < scene->spring_count; ++k) {
            const sb_spring *sp = &scene->springs[k];
            if (sp->k <= 0.0) {
                ode_destroy(inst);
                snprintf(err, err_size, "method dball cannot express springs[%zu] with k = 0 (CFM = 1/(hk + c) needs k > 0)", k);
                return SB_ERR_UNSUPPORTED;
            }
            dBodyID a = inst->bodies[sp->a], b = inst->bodies[sp->b];
            if (!a) { /* ODE attaches to the world with body 0 in the second slot */
                a = b;
                b = 0;
            }
            dJointID j = dJointCreateDBall(inst->world, 0);
            dJointAttach(j, a, b);
            const sb_particle *pa = &scene->particles[a == inst->bodies[sp->a] ? sp->a : sp->b];
            const sb_particle *pb = &scene->particles[a == inst->bodies[sp->a] ? sp->b : sp->a];
            dJointSetDBallAnchor1(j, pa->x[0], pa->x[1], pa->x[2]);
            dJointSetDBallAnchor2(j, pb->x[0], pb->x[1], pb->x[2]);
            dJointSetDBallDistance(j, sp->rest);
            inst->joints[k] = j;
        }
    }
    *out = inst;
    return SB_OK;
}

static sb_status ode_read_bodies(sb_instance *inst, sb_body_state *out)
{
    if (inst->rigid)
        ode_bodies_read(inst->rigid, out);
    return SB_OK; /* a particle scene has no bodies */
}

static sb_status ode_read_state(sb_instance *inst, double *positions, double *velocities)
{
    const sb_scene *s = inst->scene;
    const size_t dim = (size_t)s->dim;
    for (size_t i = 0; i < s->particle_count; ++i) {
        const dReal *p = inst->bodies[i] ? dBodyGetPosition(inst->bodies[i]) : NULL;
        const dReal *v = inst->bodies[i] ? dBodyGetLinearVel(inst->bodies[i]) : NULL;
        for (size_t d = 0; d < dim; ++d) {
            if (positions)
                positions[i * dim + d] = p ? p[d] : s->particles[i].x[d];
            if (velocities)
                velocities[i * dim + d] = v ? v[d] : 0.0;
        }
    }
    return SB_OK;
}

static sb_status ode_step(sb_instance *inst, double h, char *err, size_t err_size)
{
    if (inst->rigid)
        return ode_bodies_step(inst->rigid, h, err, err_size);
    const sb_scene *s = inst->scene;
    const size_t dim = (size_t)s->dim;
    if (inst->use_joints && inst->joint_h != h)
        set_joint_softness(inst, h);
    /* forces: springs (unless joints carry them) and drag */
    if (s->drag > 0.0 || (!inst->use_joints && s->spring_count > 0)) {
        ode_read_state(inst, inst->x, inst->v);
        if (inst->use_joints) {
            for (size_t i = 0; i < s->particle_count * dim; ++i)
                inst->f[i] = s->particles[i / dim].fixed ? 0.0 : -s->drag * inst->v[i];
        } else {
            sb_adapter_scene_forces(s, inst->x, inst->v, inst->f);
        }
        for (size_t i = 0; i < s->particle_count; ++i) {
            if (!inst->bodies[i])
                continue;
            const double *f = inst->f + i * dim;
            dBodyAddForce(inst->bodies[i], f[0], f[1], dim == 3 ? f[2] : 0.0);
        }
    }
    if (inst->space)
        dSpaceCollide(inst->space, inst, near_callback);
    const int ok = inst->quickstep ? dWorldQuickStep(inst->world, h) : dWorldStep(inst->world, h);
    if (inst->contacts)
        dJointGroupEmpty(inst->contacts);
    if (!ok) {
        snprintf(err, err_size, "%s returned failure (out of memory in ODE's step)",
                 inst->quickstep ? "dWorldQuickStep" : "dWorldStep");
        return SB_ERR_INTERNAL;
    }
    return SB_OK;
}

static char ode_version[64];
static const sb_method ode_pair_methods[4];
static const sb_method ode_mesh_methods[1];
static sb_status ode_mesh_pairs(const char *method, const sb_mesh_view *a, const sb_mesh_view *b,
                                sb_pair_output *out, char *err, size_t err_size);
static sb_status ode_pairs(const char *method, size_t n, int dim, const double *centers, const double *radii,
                           sb_pair_output *out, char *err, size_t err_size);

static sb_engine ode_engine = {
    SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), "ode", ode_version,
    SB_PRECISION_DOUBLE, ODE_CAPS | ODE_BODY_CAPS, (uint32_t)(sizeof ode_methods / sizeof ode_methods[0]), ode_methods,
    ode_create, ode_step, ode_read_state, ode_destroy, NULL,
    4, ode_pair_methods, ode_pairs,
    1, ode_mesh_methods, ode_mesh_pairs, ode_read_bodies};

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t host_abi_major, uint32_t host_abi_minor)
{
    (void)host_abi_major;
    (void)host_abi_minor;
    /* The library's own build: its configuration string names the precision. */
    const char *config = dGetConfiguration();
    snprintf(ode_version, sizeof ode_version, "%s%s", dODE_VERSION,
             config && strstr(config, "ODE_double_precision") ? "" : " (not double precision!)");
    ode_engine.precision = config && strstr(config, "ODE_single_precision") ? SB_PRECISION_FLOAT : SB_PRECISION_DOUBLE;
    return &ode_engine;
}

/* ---- pair queries (ABI 1.1) --------------------------------------------
 * Each sphere a dSphere geom in one of ODE's spaces; dSpaceCollide reports
 * the candidate pairs whose bounding boxes overlap, and the exact sphere
 * test (the core's arithmetic) filters them, so every method answers the
 * same set. Build = creating the space and geoms; query = dSpaceCollide. */
static const sb_method ode_pair_methods[] = {
    {"simple", "dSimpleSpace: every pair of boxes tested", 0, SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"hash", "dHashSpace (multi-resolution hash grid; its n^2/8-byte pair bitmap limits n)", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"sap", "dSweepAndPruneSpace (sweep and prune along x, then y, z)", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"quadtree", "dQuadTreeSpace over the set's bounding box (depth 6)", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
};

typedef struct pair_query {
    const double *centers, *radii;
    int dim;
    sb_pair_output *out;
    double candidates;
    int failed;
} pair_query;

static void pair_callback(void *data, dGeomID a, dGeomID b)
{
    pair_query *q = data;
    const uint32_t i = (uint32_t)(uintptr_t)dGeomGetData(a), j = (uint32_t)(uintptr_t)dGeomGetData(b);
    q->candidates += 1.0;
    if (sb_adapter_spheres_overlap(q->centers, q->radii, q->dim, i, j) && sb_adapter_push_pair(q->out, i, j) != 0)
        q->failed = 1;
}

static sb_status ode_pairs(const char *method, size_t n, int dim, const double *centers, const double *radii,
                           sb_pair_output *out, char *err, size_t err_size)
{
    int which = -1;
    for (int m = 0; m < 4; ++m)
        if (strcmp(method, ode_pair_methods[m].name) == 0)
            which = m;
    if (which < 0) {
        snprintf(err, err_size, "engine ode has no pair method \"%s\" (simple, hash, sap, quadtree)", method);
        return SB_ERR_INVALID;
    }
    /* The hash space keeps an n x n bit matrix of reported pairs. */
    const double bitmap = (double)n * (double)n / 8.0;
    if (which == 1 && bitmap > 4.0 * 1073741824.0) {
        snprintf(err, err_size, "method hash skips %zu spheres: its pair bitmap would take %.3g GiB", n,
                 bitmap / 1073741824.0);
        return SB_ERR_UNSUPPORTED;
    }
    if (!ode_initialised) {
        dInitODE2(0);
        ode_initialised = 1;
    }
    const uint64_t t0 = sb_adapter_now_ns();
    dSpaceID space;
    if (which == 0) {
        space = dSimpleSpaceCreate(0);
    } else if (which == 1) {
        space = dHashSpaceCreate(0);
    } else if (which == 2) {
        space = dSweepAndPruneSpaceCreate(0, dSAP_AXES_XYZ);
    } else {
        double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        for (size_t i = 0; i < n; ++i)
            for (int d = 0; d < dim; ++d) {
                const double c = centers[i * (size_t)dim + (size_t)d];
                lo[d] = i == 0 || c < lo[d] ? c : lo[d];
                hi[d] = i == 0 || c > hi[d] ? c : hi[d];
            }
        dVector3 centre = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]), 0};
        dVector3 extents = {hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1, 0};
        space = dQuadTreeSpaceCreate(0, centre, extents, 6);
    }
    dSpaceSetCleanup(space, 1);
    for (size_t i = 0; i < n; ++i) {
        /* The geom only proposes candidates, so its radius is widened a
         * little (1e-9 relative, 1e-9 m absolute): a point (radius 0) gets a
         * box ODE reports, and rounding cannot drop a pair. */
        dGeomID g = dCreateSphere(space, radii[i] * (1.0 + 1e-9) + 1e-9);
        dGeomSetPosition(g, centers[i * (size_t)dim], centers[i * (size_t)dim + 1], dim == 3 ? centers[i * (size_t)dim + 2] : 0.0);
        dGeomSetData(g, (void *)(uintptr_t)i);
    }
    const uint64_t t1 = sb_adapter_now_ns();
    pair_query q = {centers, radii, dim, out, 0.0, 0};
    dSpaceCollide(space, &q, pair_callback);
    const uint64_t t2 = sb_adapter_now_ns();
    dSpaceDestroy(space);
    return sb_adapter_pairs_done(out, n, q.failed, t0, t1, t2, q.candidates, err, err_size);
}

/* ---- mesh queries (ABI 1.2) ---------------------------------------------
 * Both meshes dTriMesh geoms (OPCODE trees); dCollide's contacts name the
 * triangles they come from (side1, side2). ODE reports contacts, not the
 * pair set: it merges and culls nearby contacts, so its pairs are a subset
 * of the intersecting ones, which the counters and tests show. */
static const sb_method ode_mesh_methods[] = {
    {"trimesh", "dTriMesh against dTriMesh: the triangle pairs ODE's contacts name (a subset: ODE culls contacts)",
     0, SB_CAP_DIM3},
};

static dGeomID make_trimesh(const sb_mesh_view *m, dTriMeshDataID *data, int **indices)
{
    *indices = malloc(sizeof(int) * 3 * (m->triangle_count ? m->triangle_count : 1));
    if (!*indices)
        return NULL;
    for (size_t k = 0; k < 3 * m->triangle_count; ++k)
        (*indices)[k] = (int)m->triangles[k];
    *data = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildDouble(*data, m->vertices, 3 * (int)sizeof(double), (int)m->vertex_count, *indices,
                                3 * (int)m->triangle_count, 3 * (int)sizeof(int));
    return dCreateTriMesh(0, *data, NULL, NULL, NULL);
}

static int compare_pair(const void *a, const void *b)
{
    const uint32_t *p = a, *q = b;
    return p[0] != q[0] ? (p[0] < q[0] ? -1 : 1) : (p[1] < q[1] ? -1 : (p[1] > q[1] ? 1 : 0));
}

static sb_status ode_mesh_pairs(const char *method, const sb_mesh_view *a, const sb_mesh_view *b,
                                sb_pair_output *out, char *err, size_t err_size)
{
    if (strcmp(method, "trimesh") != 0) {
        snprintf(err, err_size, "engine ode has no mesh method \"%s\" (trimesh)", method);
        return SB_ERR_INVALID;
    }
    if (!ode_initialised) {
        dInitODE2(0);
        ode_initialised = 1;
    }
    const uint64_t t0 = sb_adapter_now_ns();
    dTriMeshDataID da = NULL, db = NULL;
    int *ia = NULL, *ib = NULL;
    dGeomID ga = make_trimesh(a, &da, &ia), gb = make_trimesh(b, &db, &ib);
    const uint64_t t1 = sb_adapter_now_ns();
    enum { MAX_CONTACTS = 65535 };
    dContactGeom *contacts = malloc(sizeof(dContactGeom) * MAX_CONTACTS);
    int n = 0;
    if (ga && gb && contacts)
        n = dCollide(ga, gb, MAX_CONTACTS, contacts, sizeof(dContactGeom));
    const uint64_t t2 = sb_adapter_now_ns();
    int rc = ga && gb && contacts ? 0 : -1;
    if (rc == 0 && (size_t)n > out->capacity && out->grow(out, (size_t)n) != 0)
        rc = -1;
    out->count = 0;
    int unattributed = 0;
    for (int k = 0; rc == 0 && k < n; ++k) {
        if (contacts[k].side1 < 0 || contacts[k].side2 < 0) {
            unattributed++; /* ODE could not say which triangles */
            continue;
        }
        out->pairs[2 * out->count] = (uint32_t)contacts[k].side1;
        out->pairs[2 * out->count + 1] = (uint32_t)contacts[k].side2;
        out->count++;
    }
    /* one entry per triangle pair */
    if (rc == 0 && out->count > 1) {
        qsort(out->pairs, out->count, 2 * sizeof(uint32_t), compare_pair);
        size_t kept = 1;
        for (size_t k = 1; k < out->count; ++k)
            if (compare_pair(out->pairs + 2 * k, out->pairs + 2 * (kept - 1)) != 0) {
                out->pairs[2 * kept] = out->pairs[2 * k];
                out->pairs[2 * kept + 1] = out->pairs[2 * k + 1];
                kept++;
            }
        out->count = kept;
    }
    if (ga)
        dGeomDestroy(ga);
    if (gb)
        dGeomDestroy(gb);
    if (da)
        dGeomTriMeshDataDestroy(da);
    if (db)
        dGeomTriMeshDataDestroy(db);
    free(ia), free(ib), free(contacts);
    if (rc != 0) {
        snprintf(err, err_size, "out of memory in ODE's trimesh query");
        return SB_ERR_NOMEM;
    }
    out->build_ns = t1 - t0;
    out->query_ns = t2 - t1;
    out->counter_count = 2;
    out->counters[0].name = "contacts";
    out->counters[0].value = n;
    out->counters[1].name = "unattributed_contacts";
    out->counters[1].value = unattributed;
    return SB_OK;
}
