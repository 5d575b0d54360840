/* The core registered as the engine "core" through the plugin ABI. The
 * harness reaches the core's steppers only through this descriptor. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/plugin.h"
#include "stepbench/stepper.h"
#include "stepbench/system.h"

#ifndef STEPBENCH_VERSION
#define STEPBENCH_VERSION "0.0.0"
#endif

struct sb_instance {
    sb_system *system;
    const sb_stepper_info *stepper;
    sb_dynamics dynamics;
    double *scratch;
    unsigned long long steps;
};

/* What every core stepper can express today; colliders and contacts come
 * with the collision work. */
#define CORE_CAPS                                                                        \
    (SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_DRAG | \
     SB_CAP_PINNED)

static sb_method core_methods[16];
static uint32_t core_method_count;

static void accel_adapter(const void *context, const double *x, const double *v, double t,
                          double *a)
{
    sb_system_accel((const sb_system *)context, x, v, t, a);
}

static sb_status core_create(const sb_scene *scene, const char *method, const sb_option *options,
                             size_t option_count, sb_instance **out, char *err, size_t err_size)
{
    *out = NULL;
    const sb_stepper_info *stepper = sb_stepper_find(method);
    if (!stepper) {
        snprintf(err, err_size, "engine core has no method \"%s\"", method);
        return SB_ERR_INVALID;
    }
    if (option_count > 0) {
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
    const size_t dof = sb_system_dof(inst->system);
    inst->scratch = malloc(sizeof(double) * (stepper->scratch_vectors * dof + 1));
    if (!inst->scratch) {
        sb_system_destroy(inst->system);
        free(inst);
        snprintf(err, err_size, "out of memory for %zu scratch vectors", stepper->scratch_vectors);
        return SB_ERR_NOMEM;
    }
    inst->stepper = stepper;
    inst->dynamics.dof = dof;
    inst->dynamics.context = inst->system;
    inst->dynamics.accel = accel_adapter;
    *out = inst;
    return SB_OK;
}

static sb_status core_step(sb_instance *inst, double h, char *err, size_t err_size)
{
    (void)err;
    (void)err_size;
    const double t = sb_system_time(inst->system);
    inst->stepper->step(&inst->dynamics, sb_system_positions(inst->system),
                        sb_system_velocities(inst->system), t, h, inst->scratch);
    inst->steps++;
    /* t = steps * h would drift less, but h may change between calls. */
    sb_system_set_time(inst->system, t + h);
    return SB_OK;
}

static sb_status core_read_state(sb_instance *inst, double *positions, double *velocities)
{
    const size_t bytes = sizeof(double) * sb_system_dof(inst->system);
    if (positions)
        memcpy(positions, sb_system_positions(inst->system), bytes);
    if (velocities)
        memcpy(velocities, sb_system_velocities(inst->system), bytes);
    return SB_OK;
}

static void core_destroy(sb_instance *inst)
{
    if (!inst)
        return;
    sb_system_destroy(inst->system);
    free(inst->scratch);
    free(inst);
}

static size_t core_counters(sb_instance *inst, sb_counter *out, size_t capacity)
{
    if (capacity > 0) {
        out[0].name = "force_evals";
        out[0].value = (double)sb_system_force_evals(inst->system);
    }
    return 1;
}

static sb_engine core_engine = {
    SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), "core", STEPBENCH_VERSION,
    SB_PRECISION_DOUBLE, CORE_CAPS, 0, core_methods,
    core_create, core_step, core_read_state, core_destroy, core_counters};

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t host_abi_major, uint32_t host_abi_minor)
{
    (void)host_abi_minor;
    if (host_abi_major != SB_ABI_MAJOR)
        return &core_engine; /* the host refuses the mismatch with both versions named */
    if (core_method_count == 0) {
        for (size_t i = 0; i < sb_stepper_count() && i < 16; ++i) {
            const sb_stepper_info *s = sb_stepper_at(i);
            core_methods[i].name = s->name;
            core_methods[i].description = s->description;
            core_methods[i].order = s->order;
            core_methods[i].capabilities = CORE_CAPS;
        }
        core_method_count = (uint32_t)(sb_stepper_count() < 16 ? sb_stepper_count() : 16);
        core_engine.method_count = core_method_count;
    }
    return &core_engine;
}
