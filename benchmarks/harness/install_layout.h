/* stepbench harness — where the command finds its files.
 *
 * The command, built or installed, sits in a tree of one layout:
 *
 *   bin/stepbench
 *   lib/stepbench/plugins/sb_engine_*.so   the engines
 *   share/stepbench/scenes, suites         the shipped scenes and suites
 *   share/stepbench/reports                the report script
 *   share/stepbench/venv                   the reports' Python (build tree only)
 *
 * The build tree links share/stepbench/ into the sources, so a built and an
 * installed command find everything the same way: relative to their own
 * executable, with no source path compiled in. Environment variables
 * (STEPBENCH_PLUGIN_DIR, STEPBENCH_SCENES_DIR, STEPBENCH_PYTHON) override.
 */
#ifndef STEPBENCH_INSTALL_LAYOUT_H
#define STEPBENCH_INSTALL_LAYOUT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Writes "<root>/<relative>" into buf, <root> being the directory above the
/// running executable's bin/; returns buf.
const char *sb_layout_path(const char *relative, char *buf, size_t size);

/// $name when set and non-empty, else sb_layout_path(relative); returns buf.
const char *sb_layout_path_or_env(const char *name, const char *relative, char *buf, size_t size);

#ifdef __cplusplus
}
#endif

#endif
