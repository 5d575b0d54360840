/* stepbench command — helpers shared by the subcommands. */
#ifndef STEPBENCH_CLI_H
#define STEPBENCH_CLI_H

#include <stddef.h>

#include "install_layout.h"
#include "options.h"
#include "plugin_host.h"
#include "stepbench/scene.h"

/// Prints "stepbench: <message>" on stderr; returns SB_EXIT_FAIL.
/// (The exit codes and sb_cli_usage, the refusal of a command line, are
/// options.h's: the parser is below this file.)
int sb_cli_fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/// Loads the plugin directory and the explicit plugins.
void sb_cli_load_plugins(const sb_cli_plugins *p, sb_host *host);

/// What a command that runs a scene on an engine opens.
typedef struct sb_cli_session {
    sb_scene scene;
    sb_host host;
    const sb_loaded_engine *engine;
} sb_cli_session;

/// How simulate, pairs, convergence and identify start: sb_cli_parse, then
/// the scene *scene_path names is loaded, the plugins, and the engine
/// *engine_name names is found (both read after parsing, which sets them).
/// SB_CLI_RUN with the session open (sb_cli_close it); otherwise the exit
/// status, after --help or the one-line reason, with nothing left open.
int sb_cli_start(const sb_cli_command *command, int argc, char **argv, const char *const *scene_path,
                 const sb_cli_plugins *plugins, const char *const *engine_name, sb_cli_session *session);
void sb_cli_close(sb_cli_session *session);

/// The accepted engine of that name; prints the one-line reason and
/// returns NULL when there is none.
const sb_loaded_engine *sb_cli_engine(const sb_host *host, const char *name);

/// Directory of the shipped scenes: $STEPBENCH_SCENES_DIR, else
/// share/stepbench/scenes of the command's tree (install_layout.h).
const char *sb_cli_scenes_dir(void);

int sb_cmd_list(int argc, char **argv);
int sb_cmd_simulate(int argc, char **argv);
int sb_cmd_convergence(int argc, char **argv);
int sb_cmd_identify(int argc, char **argv);
int sb_cmd_pairs(int argc, char **argv);
int sb_cmd_mesh_query(int argc, char **argv);
int sb_cmd_run(int argc, char **argv);
int sb_cmd_report(int argc, char **argv);
int sb_cmd_compare(int argc, char **argv);
int sb_cmd_conformance(int argc, char **argv);

#endif
