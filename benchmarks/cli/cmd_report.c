/* stepbench report RESULTS... -o DIR — hands over to reports/make_report.py
 * in the project's virtual environment (matplotlib), made by setup.sh. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static const char help[] =
    "usage: stepbench report RESULTS.jsonl... -o DIR\n"
    "\n"
    "Writes DIR/README.md and DIR/index.html (one offline page, plots embedded)\n"
    "with the plots beside them as PNG and SVG: error against run time with the\n"
    "Pareto front, energy against time, convergence with fitted orders,\n"
    "stability limits beside their linear theory, stability against stiffness,\n"
    "pair-query time against n with fitted exponents, the machine record, and\n"
    "every skipped, crashed, timed-out or failed case with its reason. Several\n"
    "results files (shards) merge. Uses matplotlib in the project's virtual\n"
    "environment ($STEPBENCH_PYTHON, else .venv/bin/python, made by setup.sh).\n";

int sb_cmd_report(int argc, char **argv)
{
    for (int i = 1; i < argc; ++i)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(help, stdout);
            return SB_EXIT_OK;
        }
    int have_out = 0, inputs = 0;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "-o") == 0 || strcmp(argv[i], "--out") == 0) {
            if (i + 1 >= argc)
                return sb_cli_usage("report", "%s needs a directory", argv[i]);
            have_out = 1;
            ++i;
        } else if (argv[i][0] == '-') {
            return sb_cli_usage("report", "unknown option %s", argv[i]);
        } else {
            if (access(argv[i], R_OK) != 0)
                return sb_cli_fail("%s: cannot read the results file", argv[i]);
            ++inputs;
        }
    }
    if (!inputs)
        return sb_cli_usage("report", "missing RESULTS.jsonl");
    if (!have_out)
        return sb_cli_usage("report", "missing -o DIR");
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
