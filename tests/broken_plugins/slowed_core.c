/* The core made 20 % slower on one method, for the A/B check (issue 22):
 * a plugin named "core" that loads the real core plugin and forwards
 * every call, except that an instance of SLOWED_METHOD also steps a
 * shadow copy of itself every fifth step -- one fifth more of the same
 * work, on the same state sizes, and nothing else changed. Built twice
 * (tests/CMakeLists.txt): test_plugins/slowed/ with SLOWED_METHOD "rk4",
 * test_plugins/wrapped/ with "" (no method slowed: the same forwarding,
 * whose indirection alone costs a few per cent on a 2-particle step). Run
 * against the wrapped one as the baseline (stepbench run --plugin-dir
 * .../slowed --baseline .../wrapped), every rk4 case should be flagged
 * about 1.2 x slower and no other case. */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/plugin.h"

#ifndef SB_CORE_PLUGIN
#error "SB_CORE_PLUGIN (the real core plugin's path) is set by tests/CMakeLists.txt"
#endif
#ifndef SLOWED_METHOD
#define SLOWED_METHOD "rk4"
#endif
#define SHADOW_EVERY 5

static const sb_engine *core;
static sb_engine slowed;

struct sb_instance {
    sb_instance *run, *shadow; /* shadow: NULL unless the method is slowed */
    long steps;
};

static sb_status slowed_create(const sb_scene *scene, const char *method, const sb_option *options, size_t count,
                               sb_instance **out, char *err, size_t err_size)
{
    sb_instance *inst = calloc(1, sizeof *inst);
    if (!inst)
        return SB_ERR_NOMEM;
    sb_status st = core->create(scene, method, options, count, &inst->run, err, err_size);
    if (st == SB_OK && *SLOWED_METHOD && strcmp(method, SLOWED_METHOD) == 0)
        st = core->create(scene, method, options, count, &inst->shadow, err, err_size);
    if (st != SB_OK) {
        if (inst->run)
            core->destroy(inst->run);
        free(inst);
        return st;
    }
    *out = inst;
    return SB_OK;
}

static sb_status slowed_step(sb_instance *inst, double h, char *err, size_t err_size)
{
    const sb_status st = core->step(inst->run, h, err, err_size);
    if (st == SB_OK && inst->shadow && ++inst->steps % SHADOW_EVERY == 0) {
        char ignored[64];
        core->step(inst->shadow, h, ignored, sizeof ignored);
    }
    return st;
}

static sb_status slowed_read_state(sb_instance *inst, double *x, double *v)
{
    return core->read_state(inst->run, x, v);
}

static sb_status slowed_read_bodies(sb_instance *inst, sb_body_state *out)
{
    return core->read_bodies(inst->run, out);
}

static void slowed_destroy(sb_instance *inst)
{
    if (!inst)
        return;
    core->destroy(inst->run);
    if (inst->shadow)
        core->destroy(inst->shadow);
    free(inst);
}

static size_t slowed_counters(sb_instance *inst, sb_counter *out, size_t capacity)
{
    return core->counters ? core->counters(inst->run, out, capacity) : 0;
}

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    if (!core) {
        void *handle = dlopen(SB_CORE_PLUGIN, RTLD_NOW | RTLD_LOCAL);
        void *sym = handle ? dlsym(handle, SB_PLUGIN_ENTRY_NAME) : NULL;
        sb_plugin_entry_fn entry;
        if (!sym)
            return NULL;
        memcpy(&entry, &sym, sizeof entry);
        core = entry(major, minor);
        if (!core)
            return NULL;
        memcpy(&slowed, core, core->struct_size < sizeof slowed ? core->struct_size : sizeof slowed);
        slowed.create = slowed_create;
        slowed.step = slowed_step;
        slowed.read_state = slowed_read_state;
        slowed.destroy = slowed_destroy;
        slowed.counters = core->counters ? slowed_counters : NULL;
        slowed.read_bodies = core->read_bodies ? slowed_read_bodies : NULL;
    }
    return &slowed;
}
