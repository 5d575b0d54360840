/* stepbench harness — finding, loading and checking engine plugins.
 *
 * Plugins are shared modules exporting SB_PLUGIN_ENTRY_NAME. The host loads
 * every *.so in the plugin directory (lib/stepbench/plugins of the tree the
 * command is in, or $STEPBENCH_PLUGIN_DIR; install_layout.h) plus any given with --plugin PATH, checks each
 * descriptor's ABI major, minor and size, and keeps a copy of the fields it
 * knows. A plugin that fails is kept with its reason; the others still run.
 */
#ifndef STEPBENCH_PLUGIN_HOST_H
#define STEPBENCH_PLUGIN_HOST_H

#include <stddef.h>

#include "stepbench/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_loaded_engine {
    char path[1024];
    void *handle;        ///< dlopen handle, NULL when loading failed
    int ok;              ///< descriptor accepted
    char error[512];     ///< why not, when !ok
    sb_engine engine;    ///< the descriptor's fields the host knows (zero beyond struct_size)
    char *renamed;       ///< the host's name for it when loaded under a suffix (engine.name points here), else NULL
} sb_loaded_engine;

/// The suffix of a baseline build's engines: `stepbench run --baseline DIR`
/// loads DIR's plugins beside the current ones, each engine NAME as
/// NAME@base, so two builds are timed in one run (A/B).
#define SB_BASELINE_SUFFIX "@base"

typedef struct sb_host {
    sb_loaded_engine *engines;
    size_t count, capacity;
} sb_host;

/// Checks a descriptor against this host (abi major, minor, struct_size) and
/// copies the known fields into *out. 0 if accepted; else a one-line reason
/// naming `label` and both versions.
int sb_host_accept(const sb_engine *desc, const char *label, sb_engine *out, char *err,
                   size_t err_size);

/// Loads one plugin file; its entry (ok or not) is appended to the host.
void sb_host_load_file(sb_host *host, const char *path);
/// Loads every *.so in a directory, sorted by name. Missing directory: no-op.
void sb_host_load_dir(sb_host *host, const char *dir);
/// The same, every engine's name followed by `suffix` (SB_BASELINE_SUFFIX).
/// 0; -1 when `dir` cannot be listed (a baseline that is not there is an
/// error, unlike a missing default directory).
int sb_host_load_dir_renamed(sb_host *host, const char *dir, const char *suffix);
/// The default plugin directory: $STEPBENCH_PLUGIN_DIR, else
/// lib/stepbench/plugins of the command's tree. Written into buf.
const char *sb_host_default_dir(char *buf, size_t size);

/// The accepted engine of that name, or NULL.
const sb_loaded_engine *sb_host_find(const sb_host *host, const char *name);
const sb_method *sb_engine_find_method(const sb_engine *engine, const char *name);

/// Whether a method steps particles: one claiming rigid_bodies and none of
/// the particle-only features (springs, spring damping, drag, pinned
/// particles, sphere and box colliders) steps bodies only: planes, sphere
/// contacts, restitution and friction are bodies' features too (every
/// method of an ABI before 1.3 claims no rigid bodies, so steps particles).
int sb_method_steps_particles(const sb_method *method);

void sb_host_close(sb_host *host);

/// 1 when `name` is one of the comma-separated names of `list` (NULL: every name).
int sb_name_in_list(const char *list, const char *name);

/// An empty pair-query output whose buffer the host grows with realloc;
/// free(out.pairs) when done.
sb_pair_output sb_host_pair_output(void);

#ifdef __cplusplus
}
#endif

#endif
