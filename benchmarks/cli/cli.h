/* stepbench command — helpers shared by the subcommands. */
#ifndef STEPBENCH_CLI_H
#define STEPBENCH_CLI_H

#include <stddef.h>

#include "plugin_host.h"

/// Exit codes: 0 success, 1 failure (bad input, run error), 2 usage error.
enum { SB_EXIT_OK = 0, SB_EXIT_FAIL = 1, SB_EXIT_USAGE = 2 };

/// Prints "stepbench: <message>" on stderr; returns SB_EXIT_FAIL.
int sb_cli_fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/// Prints "stepbench CMD: <message> (see stepbench CMD --help)"; returns SB_EXIT_USAGE.
int sb_cli_usage(const char *command, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/// Parses a whole string as a finite number > 0; 0 on success.
int sb_cli_positive(const char *text, double *out);
/// Parses a whole string as an integer in [lo, hi]; 0 on success.
int sb_cli_integer(const char *text, long long lo, long long hi, long long *out);

/// Options shared by commands that talk to engines.
typedef struct sb_cli_plugins {
    const char *plugin_dir;      ///< --plugin-dir, NULL: default
    const char *paths[16];       ///< --plugin PATH (repeatable)
    size_t path_count;
} sb_cli_plugins;

/// If argv[*i] is --plugin or --plugin-dir, consumes it (and its value) and
/// returns 1; 0 if not ours; -1 (message printed) on a missing value.
int sb_cli_plugin_arg(const char *command, int argc, char **argv, int *i, sb_cli_plugins *p);

/// Loads the plugin directory and the explicit plugins.
void sb_cli_load_plugins(const sb_cli_plugins *p, sb_host *host);

/// The accepted engine of that name; prints the one-line reason and
/// returns NULL when there is none.
const sb_loaded_engine *sb_cli_engine(const sb_host *host, const char *name);

/// Directory of the shipped scenes ($STEPBENCH_SCENES_DIR or the source tree's).
const char *sb_cli_scenes_dir(void);

int sb_cmd_list(int argc, char **argv);
int sb_cmd_simulate(int argc, char **argv);
int sb_cmd_convergence(int argc, char **argv);
int sb_cmd_identify(int argc, char **argv);
int sb_cmd_pairs(int argc, char **argv);
int sb_cmd_mesh_query(int argc, char **argv);
int sb_cmd_run(int argc, char **argv);
int sb_cmd_report(int argc, char **argv);

#endif
