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
        "results files (shards) merge. Uses matplotlib in the project's virtual\n"
        "environment ($STEPBENCH_PYTHON, else .venv/bin/python, made by setup.sh).\n",
        opts, NULL};
    const int parsed = sb_cli_parse(&command, argc, argv);
    if (parsed != SB_CLI_RUN)
        return parsed;
    for (size_t i = 0; i < results.count; ++i)
        if (access(results.items[i], R_OK) != 0)
            return sb_cli_fail("%s: cannot read the results file", results.items[i]);
    const char *env = getenv("STEPBENCH_PYTHON");
    char python[1024], script[1024];
    snprintf(python, sizeof python, "%s", env && *env ? env : STEPBENCH_SOURCE_DIR "/.venv/bin/python");
    snprintf(script, sizeof script, "%s/reports/make_report.py", STEPBENCH_SOURCE_DIR);
    if (access(python, X_OK) != 0)
        return sb_cli_fail("no Python for reports at %s; run ./setup.sh to make the virtual environment", python);
    char **args = calloc((size_t)argc + 3, sizeof(char *));
    if (!args)
        return sb_cli_fail("out of memory");
    args[0] = python;
    args[1] = script;
    for (int i = 1; i < argc; ++i)
        args[i + 1] = argv[i];
    fflush(NULL);
    execv(python, args);
    free(args);
    return sb_cli_fail("cannot run %s", python);
}
