/* stepbench report RESULTS... -o DIR — hands over to reports/make_report.py
 * in the project's virtual environment (matplotlib), made by setup.sh. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

int sb_cmd_report(int argc, char **argv)
{
    sb_cli_list results = {{0}, 0};
    const char *out_dir = NULL;
    const sb_cli_opt opts[] = {
        {.name = "RESULTS.jsonl", .kind = SB_CLI_LIST, .dest = &results, .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED},
        {.name = "--out", .alias = "-o", .kind = SB_CLI_STRING, .dest = &out_dir, .value = "DIR",
         .flags = SB_CLI_REQUIRED, .missing = "missing -o DIR", .help = "the report's directory (made if missing)"},
        {0}};
    const sb_cli_command command = {
        "report",
        "Writes DIR/README.md and DIR/index.html (one offline page, plots embedded)\n"
        "with the plots beside them as PNG and SVG: error against run time with the\n"
        "Pareto front, energy against time, convergence with fitted orders,\n"
        "stability limits beside their linear theory, stability against stiffness,\n"
        "pair-query time against n with fitted exponents, the machine record, and\n"
        "every skipped, crashed, timed-out or failed case with its reason. Several\n"
        "results files (shards) merge. Uses matplotlib: $STEPBENCH_PYTHON, else the\n"
        "virtual environment setup.sh made, else python3 on the PATH.\n",
        opts, NULL};
    const int parsed = sb_cli_parse(&command, argc, argv);
    if (parsed != SB_CLI_RUN)
        return parsed;
    for (size_t i = 0; i < results.count; ++i)
        if (access(results.items[i], R_OK) != 0)
            return sb_cli_fail("%s: cannot read the results file", results.items[i]);
    /* The reports' Python: $STEPBENCH_PYTHON, else the virtual environment
     * setup.sh made (share/stepbench/venv in the build tree), else python3
     * on the PATH (an installed tree); make_report.py says what it lacks. */
    char python[1024], script[1024];
    const char *chosen = getenv("STEPBENCH_PYTHON");
    sb_layout_path_or_env("STEPBENCH_PYTHON", "share/stepbench/venv/bin/python", python, sizeof python);
    if (chosen && *chosen && access(python, X_OK) != 0)
        return sb_cli_fail("STEPBENCH_PYTHON=%s: not an executable", python);
    if (access(python, X_OK) != 0)
        snprintf(python, sizeof python, "python3");
    sb_layout_path("share/stepbench/reports/make_report.py", script, sizeof script);
    if (access(script, R_OK) != 0)
        return sb_cli_fail("no report script at %s", script);
    char **args = calloc((size_t)argc + 3, sizeof(char *));
    if (!args)
        return sb_cli_fail("out of memory");
    args[0] = python;
    args[1] = script;
    for (int i = 1; i < argc; ++i)
        args[i + 1] = argv[i];
    fflush(NULL);
    execvp(python, args);
    free(args);
    return sb_cli_fail("cannot run %s", python);
}
