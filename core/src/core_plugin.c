/* The core registered as the engine "core" through the plugin ABI. The
 * harness reaches the core's steppers only through this descriptor. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rigid/rigid_world.h"
#include "rigid/sphere_contacts.h"
#include "stepbench/contacts.h"
#include "stepbench/eigen_solvers.h"
#include "stepbench/implicit.h"
#include "stepbench/plugin.h"
#include "stepbench/rigid_body.h"
#include "stepbench/mesh.h"
#include "stepbench/sphere_tree.h"
#include "stepbench/stepper.h"
#include "stepbench/text_number.h"
#include "stepbench/system.h"

#ifndef STEPBENCH_VERSION
#define STEPBENCH_VERSION "0.0.0"
#endif

struct sb_instance {
    sb_system *system;
    const sb_stepper_info *stepper;
    sb_dynamics dynamics;
    double *scratch;             /* explicit steppers */
    sb_implicit_state *implicit; /* implicit steppers */
    sb_linear_solver eigen;      /* when solver=eigen_cg|eigen_ldlt */
    sb_contacts *contacts;       /* scenes with colliders or sphere contacts */
    sb_rigid_world *rigid;       /* scenes with rigid bodies (then no system) */
    unsigned long long steps;
};

/* What every core stepper can express: contacts wrap any stepper. */
#define CORE_CAPS                                                                              \
    (SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_DRAG |       \
     SB_CAP_PINNED | SB_CAP_PLANE | SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER |             \
     SB_CAP_SPHERE_CONTACTS | SB_CAP_RESTITUTION | SB_CAP_FRICTION)

#define MAX_METHODS 16
static sb_method core_methods[MAX_METHODS];

static void accel_adapter(const void *context, const double *x, const double *v, double t, double *a)
{
    sb_system_accel((const sb_system *)context, x, v, t, a);
}

static size_t assemble_adapter(const void *context, const double *x, const double *v, double ck,
                               double cd, sb_block_matrix *A)
{
    return sb_system_assemble((const sb_system *)context, x, v, ck, cd, A);
}

static void stiffness_adapter(const void *context, const double *x, const double *in, double *out)
{
    sb_system_stiffness_times((const sb_system *)context, x, in, out);
}

static double magnitude_adapter(const void *context, const double *x, const double *v)
{
    return sb_system_force_magnitude((const sb_system *)context, x, v);
}

static const char implicit_option_list[] =
    "tol, max_newton, cg_tol, max_cg, solver, definiteness, on_nonconvergence";

static int parse_positive(const char *text, double *out) { return sb_text_to_number(text, 1, out); }

static int parse_count(const char *text, int *out)
{
    long long x;
    if (sb_text_to_integer(text, 1, 100000000, &x) != 0)
        return -1;
    *out = (int)x;
    return 0;
}

/* Options of the implicit methods, validated one by one. */
static sb_status implicit_options(sb_instance *inst, const char *method, const sb_option *options,
                                  size_t count, sb_implicit_options *out, char *err, size_t err_size)
{
    *out = sb_implicit_options_default();
    int cg_tol_given = 0;
    for (size_t i = 0; i < count; ++i) {
        const char *name = options[i].name, *value = options[i].value;
        int bad = 0;
        if (strcmp(name, "tol") == 0) {
            bad = parse_positive(value, &out->tol);
        } else if (strcmp(name, "cg_tol") == 0) {
            bad = parse_positive(value, &out->cg_tol);
            cg_tol_given = 1;
        } else if (strcmp(name, "max_newton") == 0) {
            bad = parse_count(value, &out->max_newton);
        } else if (strcmp(name, "max_cg") == 0) {
            bad = parse_count(value, &out->max_cg);
        } else if (strcmp(name, "solver") == 0) {
            if (strcmp(value, "pcg") == 0) {
                out->solver = sb_pcg_solver(NULL);
            } else if (strcmp(value, "eigen_cg") == 0 || strcmp(value, "eigen_ldlt") == 0) {
                if (inst->eigen.context)
                    sb_eigen_solver_destroy(&inst->eigen);
                inst->eigen = sb_eigen_solver_create(value[6] == 'c' ? SB_EIGEN_CG : SB_EIGEN_LDLT);
                if (!inst->eigen.solve) {
                    snprintf(err, err_size, "out of memory creating the Eigen solver");
                    return SB_ERR_NOMEM;
                }
                out->solver = inst->eigen;
            } else {
                snprintf(err, err_size, "option solver: expected pcg, eigen_cg or eigen_ldlt, got \"%s\"", value);
                return SB_ERR_INVALID;
            }
        } else if (strcmp(name, "definiteness") == 0) {
            if (strcmp(value, "clamp") == 0 || strcmp(value, "none") == 0)
                sb_system_set_clamp_compressed(inst->system, value[0] == 'c');
            else {
                snprintf(err, err_size, "option definiteness: expected clamp or none, got \"%s\"", value);
                return SB_ERR_INVALID;
            }
        } else if (strcmp(name, "on_nonconvergence") == 0) {
            if (strcmp(value, "fail") == 0 || strcmp(value, "continue") == 0)
                out->fail_on_nonconvergence = value[0] == 'f';
            else {
                snprintf(err, err_size, "option on_nonconvergence: expected fail or continue, got \"%s\"", value);
                return SB_ERR_INVALID;
            }
        } else {
            snprintf(err, err_size, "method %s has no option \"%s\" (options: %s)", method, name,
                     implicit_option_list);
            return SB_ERR_INVALID;
        }
        if (bad) {
            snprintf(err, err_size, "option %s: expected %s, got \"%s\"", name,
                     strstr(name, "max_") ? "an integer in [1, 100000000]" : "a finite number > 0", value);
            return SB_ERR_INVALID;
        }
    }
    if (!cg_tol_given)
        out->cg_tol = out->tol / 10.0;
    return SB_OK;
}

static void core_destroy(sb_instance *inst)
{
    if (!inst)
        return;
    sb_rigid_world_destroy(inst->rigid);
    sb_implicit_destroy(inst->implicit);
    sb_contacts_destroy(inst->contacts);
    if (inst->eigen.context)
        sb_eigen_solver_destroy(&inst->eigen);
    sb_system_destroy(inst->system);
    free(inst->scratch);
    free(inst);
}

/* A scene of rigid bodies: the rigid-body stepper of the method's name. */
static sb_status create_rigid(const sb_scene *scene, const char *method, size_t option_count, sb_instance **out,
                              char *err, size_t err_size)
{
    const sb_rigid_stepper_info *stepper = sb_rigid_stepper_find(method);
    const int contacts = strcmp(method, SB_SEQUENTIAL_IMPULSES) == 0; /* stepper NULL: rigid_world.h */
    if (!stepper && !contacts) {
        snprintf(err, err_size, "method %s has no rigid-body version in the core", method);
        return sb_stepper_find(method) ? SB_ERR_UNSUPPORTED : SB_ERR_INVALID;
    }
    if (option_count > 0) {
        snprintf(err, err_size, "method %s takes no option on rigid bodies", method);
        return SB_ERR_INVALID;
    }
    sb_instance *inst = calloc(1, sizeof *inst);
    if (!inst) {
        snprintf(err, err_size, "out of memory");
        return SB_ERR_NOMEM;
    }
    int unsupported = 0;
    inst->rigid = sb_rigid_world_create(scene, stepper, &unsupported, err, err_size);
    if (!inst->rigid) {
        free(inst);
        return unsupported ? SB_ERR_UNSUPPORTED : SB_ERR_NOMEM;
    }
    *out = inst;
    return SB_OK;
}

static sb_status core_create(const sb_scene *scene, const char *method, const sb_option *options,
                             size_t option_count, sb_instance **out, char *err, size_t err_size)
{
    *out = NULL;
    if (scene->struct_size >= sizeof(sb_scene) && scene->body_count > 0)
        return create_rigid(scene, method, option_count, out, err, err_size);
    const sb_stepper_info *stepper = sb_stepper_find(method);
    if (!stepper && (sb_rigid_stepper_find(method) || strcmp(method, SB_SEQUENTIAL_IMPULSES) == 0)) {
        snprintf(err, err_size, "method %s steps rigid bodies only: the scene has none", method);
        return SB_ERR_UNSUPPORTED;
    }
    if (!stepper) {
        snprintf(err, err_size, "engine core has no method \"%s\"", method);
        return SB_ERR_INVALID;
    }
    if (stepper->step && option_count > 0) {
        snprintf(err, err_size, "method %s takes no option \"%s\"", method, options[0].name);
        return SB_ERR_INVALID;
    }
    if (scene->struct_size < sizeof(sb_scene)) {
        snprintf(err, err_size, "scene struct of %u bytes is older than the core's %zu",
                 scene->struct_size, sizeof(sb_scene));
        return SB_ERR_INVALID;
    }
    sb_instance *inst = calloc(1, sizeof *inst);
    if (!inst) {
        snprintf(err, err_size, "out of memory");
        return SB_ERR_NOMEM;
    }
    inst->system = sb_system_create(scene, err, err_size);
    if (!inst->system) {
        free(inst);
        return SB_ERR_NOMEM;
    }
    sb_system *sys = inst->system;
    const size_t dof = sb_system_dof(sys);
    inst->stepper = stepper;
    inst->dynamics = (sb_dynamics){dof, sys, accel_adapter, sb_system_dim(sys), sb_system_mass_per_dof(sys),
                                   sb_system_fixed(sys), sb_system_matrix_blocks(sys), assemble_adapter,
                                   stiffness_adapter, magnitude_adapter};
    if (stepper->step) {
        inst->scratch = malloc(sizeof(double) * (stepper->scratch_vectors * dof + 1));
        if (!inst->scratch) {
            core_destroy(inst);
            snprintf(err, err_size, "out of memory for %zu scratch vectors", stepper->scratch_vectors);
            return SB_ERR_NOMEM;
        }
    } else {
        sb_implicit_options o;
        const sb_status st = implicit_options(inst, method, options, option_count, &o, err, err_size);
        if (st != SB_OK) {
            core_destroy(inst);
            return st;
        }
        inst->implicit = sb_implicit_create(&inst->dynamics, &o);
        if (!inst->implicit) {
            core_destroy(inst);
            snprintf(err, err_size, "out of memory for the implicit solver of %zu coordinates", dof);
            return SB_ERR_NOMEM;
        }
    }
    if (scene->collider_count > 0 || scene->contact.pairs) {
        inst->contacts = sb_contacts_create(scene);
        if (!inst->contacts) {
            core_destroy(inst);
            snprintf(err, err_size, "out of memory for the contact state");
            return SB_ERR_NOMEM;
        }
    }
    *out = inst;
    return SB_OK;
}

/* One plain step of the instance's stepper, as the contact code sees it. */
static int advance(void *context, double *x, double *v, double t, double h)
{
    sb_instance *inst = context;
    if (inst->stepper->step) {
        inst->stepper->step(&inst->dynamics, x, v, t, h, inst->scratch);
        return 0;
    }
    return inst->stepper->implicit_step(&inst->dynamics, x, v, t, h, inst->implicit);
}

static sb_status core_step(sb_instance *inst, double h, char *err, size_t err_size)
{
    if (inst->rigid) {
        sb_rigid_world_step(inst->rigid, h);
        inst->steps++;
        return SB_OK;
    }
    const double t = sb_system_time(inst->system);
    double *x = sb_system_positions(inst->system), *v = sb_system_velocities(inst->system);
    const int rc = inst->contacts ? sb_contacts_step(inst->contacts, advance, inst, x, v, t, h)
                                  : advance(inst, x, v, t, h);
    if (rc != 0) {
        snprintf(err, err_size, "%s", inst->implicit ? sb_implicit_last_error(inst->implicit) : "step failed");
        return SB_ERR_NUMERIC;
    }
    inst->steps++;
    sb_system_set_time(inst->system, t + h);
    return SB_OK;
}

static sb_status core_read_state(sb_instance *inst, double *positions, double *velocities)
{
    if (inst->rigid)
        return SB_OK; /* no particles beside the bodies */
    const size_t bytes = sizeof(double) * sb_system_dof(inst->system);
    if (positions)
        memcpy(positions, sb_system_positions(inst->system), bytes);
    if (velocities)
        memcpy(velocities, sb_system_velocities(inst->system), bytes);
    return SB_OK;
}

static size_t core_counters(sb_instance *inst, sb_counter *out, size_t capacity)
{
    sb_counter all[20];
    size_t n = 0;
    if (inst->rigid)
        return 0;
    all[n++] = (sb_counter){"force_evals", (double)sb_system_force_evals(inst->system)};
    if (inst->implicit) {
        const sb_implicit_counters *c = sb_implicit_get_counters(inst->implicit);
        all[n++] = (sb_counter){"newton_iters", (double)c->newton_iters};
        all[n++] = (sb_counter){"cg_iters", (double)c->cg_iters};
        all[n++] = (sb_counter){"max_cg_iters_per_solve", (double)c->max_cg_iters_per_solve};
        all[n++] = (sb_counter){"nonconverged_steps", (double)c->nonconverged_steps};
        all[n++] = (sb_counter){"clamped_springs", (double)c->clamped_springs};
        all[n++] = (sb_counter){"newton_stalls", (double)c->newton_stalls};
    }
    if (inst->contacts) {
        const sb_contact_counters *c = sb_contacts_counters(inst->contacts);
        all[n++] = (sb_counter){"contact_backups", (double)c->backups};
        all[n++] = (sb_counter){"contact_projections", (double)c->projections};
        all[n++] = (sb_counter){"contact_bounces", (double)c->bounces};
        all[n++] = (sb_counter){"pair_impulses", (double)c->pair_impulses};
        all[n++] = (sb_counter){"backup_capped_steps", (double)c->capped_steps};
        all[n++] = (sb_counter){"pair_tree_rebuilds", (double)c->tree_rebuilds};
    }
    for (size_t i = 0; i < n && i < capacity; ++i)
        out[i] = all[i];
    return n;
}

static sb_status core_read_bodies(sb_instance *inst, sb_body_state *out)
{
    if (inst->rigid)
        sb_rigid_world_read(inst->rigid, out);
    return SB_OK;
}

/* ---- pair queries (ABI 1.1) ------------------------------------------- */

static const sb_method core_pair_methods[] = {
    {"sphere_tree", "bounding-sphere tree built top-down (longest axis split at its middle), self query", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"sphere_tree_bottom_up", "bounding-sphere tree built bottom-up (Morton-ordered neighbours paired), self query",
     0, SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"sphere_tree_incremental", "bounding-sphere tree built by inserting one sphere at a time, self query", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"brute", "every pair tested: the O(n^2) reference", 0, SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
};

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000ull + (uint64_t)ts.tv_nsec;
}

static sb_status core_pairs(const char *method, size_t n, int dim, const double *centers, const double *radii,
                            sb_pair_output *out, char *err, size_t err_size)
{
    int tree = 0;
    sb_tree_strategy strategy = SB_TREE_TOP_DOWN;
    if (strcmp(method, "sphere_tree") == 0) {
        tree = 1;
    } else if (strcmp(method, "sphere_tree_bottom_up") == 0) {
        tree = 1;
        strategy = SB_TREE_BOTTOM_UP;
    } else if (strcmp(method, "sphere_tree_incremental") == 0) {
        tree = 1;
        strategy = SB_TREE_INCREMENTAL;
    } else if (strcmp(method, "brute") != 0) {
        snprintf(err, err_size,
                 "engine core has no pair method \"%s\" (sphere_tree, sphere_tree_bottom_up, sphere_tree_incremental, brute)",
                 method);
        return SB_ERR_INVALID;
    }
    sb_pair_list list = {0};
    sb_tree_stats stats = {0, 0};
    sb_sphere_tree t;
    uint64_t t0 = now_ns();
    int rc = tree ? sb_sphere_tree_build_with(&t, strategy, dim, n, centers, radii) : 0;
    const uint64_t t1 = now_ns();
    if (rc == 0)
        rc = tree ? sb_sphere_tree_self_pairs(&t, &list, &stats)
                  : sb_brute_force_pairs(dim, n, centers, radii, &list, &stats);
    const uint64_t t2 = now_ns();
    if (tree)
        sb_sphere_tree_free(&t);
    if (rc == 0 && list.count > out->capacity && out->grow(out, list.count) != 0)
        rc = -1;
    if (rc != 0) {
        sb_pair_list_free(&list);
        snprintf(err, err_size, "out of memory in the pair query of %zu spheres", n);
        return SB_ERR_NOMEM;
    }
    if (list.count) /* no pairs: both may be NULL */
        memcpy(out->pairs, list.pairs, sizeof(uint32_t) * 2 * list.count);
    out->count = list.count;
    out->build_ns = t1 - t0;
    out->query_ns = t2 - t1;
    out->counter_count = 2;
    out->counters[0] = (sb_counter){"node_tests", (double)stats.node_tests};
    out->counters[1] = (sb_counter){"exact_tests", (double)stats.primitive_tests};
    sb_pair_list_free(&list);
    (void)t0;
    return SB_OK;
}

/* ---- mesh queries (ABI 1.2) --------------------------------------------- */

static const sb_method core_mesh_methods[] = {
    {"tree", "sphere trees over both meshes' triangles, tree against tree, exact triangle tests at the leaves", 0,
     SB_CAP_DIM3},
    {"brute", "the exact triangle test on every pair: the reference", 0, SB_CAP_DIM3},
};

static sb_status core_mesh_pairs(const char *method, const sb_mesh_view *va, const sb_mesh_view *vb,
                                 sb_pair_output *out, char *err, size_t err_size)
{
    const int tree = strcmp(method, "tree") == 0;
    if (!tree && strcmp(method, "brute") != 0) {
        snprintf(err, err_size, "engine core has no mesh method \"%s\" (tree, brute)", method);
        return SB_ERR_INVALID;
    }
    /* the core's functions take a mesh; a view has the same fields */
    const sb_mesh a = {va->vertex_count, va->triangle_count, (double *)va->vertices, (uint32_t *)va->triangles};
    const sb_mesh b = {vb->vertex_count, vb->triangle_count, (double *)vb->vertices, (uint32_t *)vb->triangles};
    sb_pair_list list = {0};
    sb_mesh_tree ta, tb;
    double tests = (double)a.triangle_count * (double)b.triangle_count;
    const uint64_t t0 = now_ns();
    int rc = tree ? (sb_mesh_tree_build(&ta, &a) || sb_mesh_tree_build(&tb, &b)) : 0;
    const uint64_t t1 = now_ns();
    if (rc == 0)
        rc = tree ? sb_mesh_intersections(&ta, &tb, &list, &tests) : sb_mesh_intersections_brute(&a, &b, &list);
    const uint64_t t2 = now_ns();
    if (tree) {
        sb_mesh_tree_free(&ta);
        sb_mesh_tree_free(&tb);
    }
    if (rc == 0 && list.count > out->capacity && out->grow(out, list.count) != 0)
        rc = -1;
    if (rc != 0) {
        sb_pair_list_free(&list);
        snprintf(err, err_size, "out of memory in the mesh query");
        return SB_ERR_NOMEM;
    }
    if (list.count) /* no pairs: both may be NULL */
        memcpy(out->pairs, list.pairs, sizeof(uint32_t) * 2 * list.count);
    out->count = list.count;
    out->build_ns = t1 - t0;
    out->query_ns = t2 - t1;
    out->counter_count = 1;
    out->counters[0] = (sb_counter){"exact_tests", tests};
    sb_pair_list_free(&list);
    return SB_OK;
}

static sb_engine core_engine = {
    SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), "core", STEPBENCH_VERSION,
    SB_PRECISION_DOUBLE, CORE_CAPS | SB_CAP_RIGID_BODIES, 0, core_methods,
    core_create, core_step, core_read_state, core_destroy, core_counters,
    (uint32_t)(sizeof core_pair_methods / sizeof core_pair_methods[0]), core_pair_methods, core_pairs,
    (uint32_t)(sizeof core_mesh_methods / sizeof core_mesh_methods[0]), core_mesh_methods, core_mesh_pairs,
    core_read_bodies};

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t host_abi_major, uint32_t host_abi_minor)
{
    (void)host_abi_major; /* the host refuses a mismatch itself, naming both versions */
    (void)host_abi_minor;
    const size_t count = sb_stepper_count() < MAX_METHODS ? sb_stepper_count() : MAX_METHODS;
    for (size_t i = 0; i < count; ++i) {
        const sb_stepper_info *s = sb_stepper_at(i);
        /* a stepper with a rigid-body version (rigid_steppers.c) steps bodies too */
        const uint64_t rigid = sb_rigid_stepper_find(s->name) ? SB_CAP_RIGID_BODIES : 0;
        core_methods[i] = (sb_method){s->name, s->description, s->order, CORE_CAPS | rigid};
    }
    /* the rigid-body steppers with no particle version (the implicit
     * gyroscopic step) step bodies only */
    size_t total = count;
    for (size_t i = 0; i < sb_rigid_stepper_count() && total < MAX_METHODS; ++i) {
        const sb_rigid_stepper_info *r = sb_rigid_stepper_at(i);
        if (!sb_stepper_find(r->name))
            core_methods[total++] = (sb_method){r->name, r->description, r->order,
                                                SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_RIGID_BODIES};
    }
    /* spheres in contact (sphere_contacts.c) */
    if (total < MAX_METHODS)
        core_methods[total++] = (sb_method){SB_SEQUENTIAL_IMPULSES, SB_SEQUENTIAL_IMPULSES_DESCRIPTION, 1,
                                            SB_CAP_DIM3 | SB_CAP_RIGID_BODIES | SB_CAP_PLANE |
                                                SB_CAP_SPHERE_CONTACTS | SB_CAP_RESTITUTION | SB_CAP_FRICTION};
    core_engine.method_count = (uint32_t)total;
    return &core_engine;
}
