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
 * Nothing here is contact-related: scenes with colliders or sphere contacts
 * are skipped with their reason until the adapter gains contacts.
 */
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adapter_common.h"

#define ODE_CAPS (SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_DRAG | SB_CAP_PINNED)

static const sb_method ode_methods[] = {
    {"forces", "springs and drag as forces the adapter adds each step; ODE integrates (symplectic Euler)", 1,
     ODE_CAPS},
    {"dball", "springs as dDBall joints with ERP = hk/(hk+c), CFM = 1/(hk+c) (implicit); drag as forces", 1,
     ODE_CAPS},
};

struct sb_instance {
    const sb_scene *scene; /* borrowed: the host keeps it alive for the instance's life */
    dWorldID world;
    dBodyID *bodies;       /* NULL for pinned particles */
    dJointID *joints;      /* dball: one per spring */
    int use_joints, quickstep, iterations;
    double joint_h;        /* the h the joints' ERP/CFM were set for */
    double *x, *v, *f;     /* dof-long scratch */
};

static int ode_initialised;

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

static void ode_destroy(sb_instance *inst)
{
    if (!inst)
        return;
    if (inst->world)
        dWorldDestroy(inst->world); /* destroys its bodies and joints */
    free(inst->bodies);
    free(inst->joints);
    free(inst->x), free(inst->v), free(inst->f);
    free(inst);
}

static sb_status ode_create(const sb_scene *scene, const char *method, const sb_option *options,
                            size_t option_count, sb_instance **out, char *err, size_t err_size)
{
    *out = NULL;
    const int joints = strcmp(method, "dball") == 0;
    if (!joints && strcmp(method, "forces") != 0) {
        snprintf(err, err_size, "engine ode has no method \"%s\"", method);
        return SB_ERR_INVALID;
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
    inst->use_joints = joints;
    inst->iterations = 20;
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
        } else {
            snprintf(err, err_size, "method %s has no option \"%s\" (options: solver, iterations)", method, o->name);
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
    const int ok = inst->quickstep ? dWorldQuickStep(inst->world, h) : dWorldStep(inst->world, h);
    if (!ok) {
        snprintf(err, err_size, "%s returned failure (out of memory in ODE's step)",
                 inst->quickstep ? "dWorldQuickStep" : "dWorldStep");
        return SB_ERR_INTERNAL;
    }
    return SB_OK;
}

static char ode_version[64];

static sb_engine ode_engine = {
    SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), "ode", ode_version,
    SB_PRECISION_DOUBLE, ODE_CAPS, (uint32_t)(sizeof ode_methods / sizeof ode_methods[0]), ode_methods,
    ode_create, ode_step, ode_read_state, ode_destroy, NULL};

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
