/* stepbench command — one table-driven parser for every subcommand's
 * arguments.
 *
 * A command declares its options and operands in a table of sb_cli_opt
 * rows; sb_cli_parse walks argv against it, stores each value where its row
 * points, and prints both the usage line and the --help text from the same
 * rows, so what a command accepts and what it says it accepts cannot drift
 * apart. Every refusal is one line on stderr,
 *   stepbench CMD: MESSAGE (see stepbench CMD --help)
 * with exit status 2 (SB_EXIT_USAGE).
 */
#ifndef STEPBENCH_CLI_OPTIONS_H
#define STEPBENCH_CLI_OPTIONS_H

#include <stddef.h>
#include <stdio.h>

#include "stepbench/plugin.h"

/// Exit codes: 0 success, 1 failure (bad input, run error), 2 usage error,
/// 3 a gate of `compare` failed (the inputs were fine, the answer was no).
enum { SB_EXIT_OK = 0, SB_EXIT_FAIL = 1, SB_EXIT_USAGE = 2, SB_EXIT_GATE = 3 };

/// Prints "stepbench CMD: <message> (see stepbench CMD --help)"; returns SB_EXIT_USAGE.
int sb_cli_usage(const char *command, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/// What a row's value is and where it goes (the type `dest` points to).
typedef enum sb_cli_kind {
    SB_CLI_FLAG,     ///< no value; int, set to 1
    SB_CLI_STRING,   ///< const char *, pointing into argv
    SB_CLI_POSITIVE, ///< double, a finite number > 0
    SB_CLI_NUMBER,   ///< double, any finite number
    SB_CLI_INTEGER,  ///< long long in [min, max]
    SB_CLI_LIST,     ///< sb_cli_list; repeatable, at most `max` values (at most SB_CLI_LIST_MAX)
    SB_CLI_CUSTOM    ///< parsed by the row's `parse`
} sb_cli_kind;

enum {
    SB_CLI_REQUIRED = 1u << 0, ///< absent: "missing NAME" (or the row's `missing`)
    SB_CLI_OPERAND = 1u << 1,  ///< a positional argument; `name` is its metavariable
    SB_CLI_REPEATS = 1u << 2   ///< shown with "..." in the usage line (SB_CLI_LIST rows always are)
};

#define SB_CLI_LIST_MAX 256

/// The values of a repeatable option or operand, in the order given.
typedef struct sb_cli_list {
    const char *items[SB_CLI_LIST_MAX];
    size_t count;
} sb_cli_list;

/// A custom row's parser: 0 when `value` is taken into `dest`; otherwise -1,
/// with either a whole message in `message` or, left empty, the row's
/// "NAME: expected EXPECTED, got "VALUE"".
typedef int (*sb_cli_parse_fn)(const char *value, void *dest, char *message, size_t message_size);

typedef struct sb_cli_opt {
    const char *name;      ///< "--dt"; for an operand its metavariable, "SCENE"
    const char *alias;     ///< another spelling ("-o"), or NULL
    sb_cli_kind kind;
    void *dest;
    const char *value;     ///< the value's metavariable in usage and help ("H"); NULL for flags and operands
    const char *help;      ///< the help line; '\n' continues it on the next line, indented
    unsigned flags;        ///< SB_CLI_REQUIRED, SB_CLI_OPERAND
    long long min, max;    ///< SB_CLI_INTEGER: the range; SB_CLI_LIST: max, the most values (0: SB_CLI_LIST_MAX)
    const char *expected;  ///< the "expected ..." phrase of a refused value; NULL: the kind's
    const char *missing;   ///< the whole message when a required row is absent; NULL: "missing NAME"
    sb_cli_parse_fn parse; ///< SB_CLI_CUSTOM
} sb_cli_opt;

/// A command's arguments: its name, what it does, its rows (ending with a
/// row whose name is NULL) and notes printed after them.
typedef struct sb_cli_command {
    const char *name;        ///< "simulate"
    const char *about;       ///< paragraphs between the usage line and the options
    const sb_cli_opt *opts;
    const char *notes;       ///< paragraphs after the options, or NULL
} sb_cli_command;

/// sb_cli_parse's answer when the command should go on and run.
#define SB_CLI_RUN (-1)

/// Parses argv[1..argc-1] (argv[0] is the command's name) against the
/// command's rows. An argument beginning with '-' (other than "-" itself)
/// is an option, anything else an operand. Returns SB_CLI_RUN, or the exit
/// status to return at once: SB_EXIT_OK after printing --help (or -h) to
/// stdout, SB_EXIT_USAGE after a one-line refusal on stderr.
int sb_cli_parse(const sb_cli_command *command, int argc, char **argv);

/// Writes the --help text (usage line, about, options, notes) to `out`.
void sb_cli_print_help(const sb_cli_command *command, FILE *out);

/// --option NAME=VALUE values, as the ABI takes them (sb_option).
#define SB_CLI_METHOD_OPTIONS_MAX 32
typedef struct sb_cli_method_options {
    sb_option items[SB_CLI_METHOD_OPTIONS_MAX];
    char names[SB_CLI_METHOD_OPTIONS_MAX][128];
    size_t count;
} sb_cli_method_options;

/// SB_CLI_CUSTOM parser of one NAME=VALUE into an sb_cli_method_options.
int sb_cli_parse_method_option(const char *value, void *dest, char *message, size_t message_size);

/// Options shared by commands that talk to engines.
typedef struct sb_cli_plugins {
    const char *plugin_dir; ///< --plugin-dir, NULL: default
    sb_cli_list paths;      ///< --plugin PATH (repeatable)
} sb_cli_plugins;

/// The row of --out FILE for a command whose answer is one JSON document.
#define SB_CLI_OUT_OPTION(path)                                                                         \
    {.name = "--out", .kind = SB_CLI_STRING, .dest = (path), .value = "FILE",                           \
     .help = "write there (atomically) instead of stdout"}

/// The two rows of the plugin options, for a command's table.
#define SB_CLI_PLUGIN_OPTIONS(p)                                                                        \
    {.name = "--plugin", .kind = SB_CLI_LIST, .dest = &(p)->paths, .value = "PATH", .max = 16,          \
     .help = "load this plugin file too (repeatable)"},                                                 \
    {.name = "--plugin-dir", .kind = SB_CLI_STRING, .dest = &(p)->plugin_dir, .value = "DIR",           \
     .help = "load the plugins in DIR instead of the default directory\n"                               \
             "($STEPBENCH_PLUGIN_DIR, else lib/stepbench/plugins of the\n"                       \
             "command's tree)"}

#endif
