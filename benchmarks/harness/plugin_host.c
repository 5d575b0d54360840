/* Loading engine plugins with dlopen and checking their descriptors. */
#include "plugin_host.h"

#include "dir_list.h"
#include "install_layout.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The fields of ABI 1.0 end with `counters`; a descriptor shorter than
 * that is truncated. */
#define SB_ENGINE_MIN_SIZE (offsetof(sb_engine, counters) + sizeof(((sb_engine *)0)->counters))

int sb_host_accept(const sb_engine *desc, const char *label, sb_engine *out, char *err,
                   size_t err_size)
{
    memset(out, 0, sizeof *out);
    if (!desc) {
        snprintf(err, err_size, "plugin %s: entry returned no descriptor", label);
        return -1;
    }
    if (desc->abi_major != SB_ABI_MAJOR) {
        snprintf(err, err_size, "plugin %s: built for ABI %u.%u, this host speaks ABI %u.%u; not loaded",
                 label, desc->abi_major, desc->abi_minor, (unsigned)SB_ABI_MAJOR,
                 (unsigned)SB_ABI_MINOR);
        return -1;
    }
    if (desc->struct_size < SB_ENGINE_MIN_SIZE) {
        snprintf(err, err_size,
                 "plugin %s: truncated descriptor (%u bytes, ABI %u.0 needs at least %zu); not loaded",
                 label, desc->struct_size, (unsigned)SB_ABI_MAJOR, SB_ENGINE_MIN_SIZE);
        return -1;
    }
    /* Read no further than the plugin's struct: fields the plugin does not
     * have (it is older) stay zero; fields we do not know (it is newer)
     * are ignored. */
    const size_t n = desc->struct_size < sizeof *out ? desc->struct_size : sizeof *out;
    memcpy(out, desc, n);
    if (!out->name || !*out->name || !out->version || !out->create || !out->step ||
        !out->read_state || !out->destroy || (out->method_count > 0 && !out->methods)) {
        snprintf(err, err_size, "plugin %s: descriptor lacks a name, version or required function; not loaded",
                 label);
        return -1;
    }
    if (out->precision != SB_PRECISION_FLOAT && out->precision != SB_PRECISION_DOUBLE) {
        snprintf(err, err_size, "plugin %s: unknown precision %d; not loaded", label, (int)out->precision);
        return -1;
    }
    return 0;
}

static sb_loaded_engine *append(sb_host *host)
{
    if (host->count == host->capacity) {
        const size_t cap = host->capacity ? 2 * host->capacity : 8;
        sb_loaded_engine *e = realloc(host->engines, cap * sizeof *e);
        if (!e)
            return NULL;
        host->engines = e;
        host->capacity = cap;
    }
    sb_loaded_engine *e = &host->engines[host->count++];
    memset(e, 0, sizeof *e);
    return e;
}

/* Loads one plugin file as engine NAME + suffix ("" for its own name). */
static void load_file(sb_host *host, const char *path, const char *suffix)
{
    sb_loaded_engine *e = append(host);
    if (!e)
        return;
    snprintf(e->path, sizeof e->path, "%s", path);
    e->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!e->handle) {
        snprintf(e->error, sizeof e->error, "plugin %s: cannot load: %s", path, dlerror());
        return;
    }
    void *sym = dlsym(e->handle, SB_PLUGIN_ENTRY_NAME);
    if (!sym) {
        snprintf(e->error, sizeof e->error, "plugin %s: no entry symbol %s; not loaded", path,
                 SB_PLUGIN_ENTRY_NAME);
        return;
    }
    sb_plugin_entry_fn entry;
    memcpy(&entry, &sym, sizeof entry); /* object pointer -> function pointer, POSIX-sanctioned */
    const sb_engine *desc = entry(SB_ABI_MAJOR, SB_ABI_MINOR);
    if (sb_host_accept(desc, path, &e->engine, e->error, sizeof e->error) == 0) {
        if (*suffix) {
            const size_t n = strlen(e->engine.name) + strlen(suffix) + 1;
            e->renamed = malloc(n);
            if (!e->renamed) {
                snprintf(e->error, sizeof e->error, "plugin %s: out of memory; not loaded", path);
                return;
            }
            snprintf(e->renamed, n, "%s%s", e->engine.name, suffix);
            e->engine.name = e->renamed;
        }
        for (size_t i = 0; i + 1 < host->count; ++i) {
            if (host->engines[i].ok && strcmp(host->engines[i].engine.name, e->engine.name) == 0) {
                snprintf(e->error, sizeof e->error,
                         "plugin %s: engine \"%s\" already loaded from %s; not loaded", path,
                         e->engine.name, host->engines[i].path);
                return;
            }
        }
        e->ok = 1;
    }
}

void sb_host_load_file(sb_host *host, const char *path)
{
    load_file(host, path, "");
}

int sb_host_load_dir_renamed(sb_host *host, const char *dir, const char *suffix)
{
    sb_names files;
    if (sb_list_files(dir, ".so", &files) != 0)
        return -1;
    for (size_t i = 0; i < files.count; ++i) {
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, files.names[i]);
        load_file(host, path, suffix);
    }
    sb_names_free(&files);
    return 0;
}

void sb_host_load_dir(sb_host *host, const char *dir)
{
    sb_host_load_dir_renamed(host, dir, ""); /* no plugin directory: nothing to load */
}

const char *sb_host_default_dir(char *buf, size_t size)
{
    return sb_layout_path_or_env("STEPBENCH_PLUGIN_DIR", "lib/stepbench/plugins", buf, size);
}

const sb_loaded_engine *sb_host_find(const sb_host *host, const char *name)
{
    for (size_t i = 0; i < host->count; ++i)
        if (host->engines[i].ok && strcmp(host->engines[i].engine.name, name) == 0)
            return &host->engines[i];
    return NULL;
}

int sb_method_steps_particles(const sb_method *m)
{
    /* colliders, sphere contacts, restitution and friction are bodies' too
     * (the core's sequential_impulses claims planes on spheres alone;
     * Bullet's body methods static spheres and boxes) */
    const uint64_t particle_features = SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_DRAG | SB_CAP_PINNED;
    return !(m->capabilities & SB_CAP_RIGID_BODIES) || (m->capabilities & particle_features) != 0;
}

const sb_method *sb_engine_find_method(const sb_engine *engine, const char *name)
{
    for (uint32_t i = 0; i < engine->method_count; ++i)
        if (strcmp(engine->methods[i].name, name) == 0)
            return &engine->methods[i];
    return NULL;
}

void sb_host_close(sb_host *host)
{
#ifndef SB_KEEP_PLUGINS_LOADED /* sanitizer builds keep them, so leak reports can name plugin frames */
    for (size_t i = 0; i < host->count; ++i) {
        if (host->engines[i].handle)
            dlclose(host->engines[i].handle);
    }
#endif
    for (size_t i = 0; i < host->count; ++i)
        free(host->engines[i].renamed);
    free(host->engines);
    memset(host, 0, sizeof *host);
}

static int grow_pairs(sb_pair_output *out, size_t capacity)
{
    uint32_t *p = realloc(out->pairs, sizeof(uint32_t) * 2 * (capacity ? capacity : 1));
    if (!p)
        return -1;
    out->pairs = p;
    out->capacity = capacity;
    return 0;
}

sb_pair_output sb_host_pair_output(void)
{
    sb_pair_output out;
    memset(&out, 0, sizeof out);
    out.grow = grow_pairs;
    return out;
}

int sb_name_in_list(const char *list, const char *name)
{
    if (!list)
        return 1;
    const size_t len = strlen(name);
    for (const char *p = list; *p;) {
        const char *comma = strchr(p, ',');
        const size_t n = comma ? (size_t)(comma - p) : strlen(p);
        if (n == len && strncmp(p, name, n) == 0)
            return 1;
        p += n + (comma ? 1 : 0);
    }
    return 0;
}
