/* stepbench — the command. One binary, subcommands, --help on each. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

#ifndef STEPBENCH_VERSION
#define STEPBENCH_VERSION "0.0.0"
#endif

static const char usage[] =
    "usage: stepbench COMMAND [ARGS]\n"
    "\n"
    "Physics-benchmark harness: the same scenes on the core's steppers and on\n"
    "engine plugins, measured side by side.\n"
    "\n"
    "commands:\n"
    "  list engines|methods|scenes [--json]   what is available\n"
    "  simulate SCENE --engine E --method M --dt H [--out FILE]\n"
    "                                         one run: samples, timing, error\n"
    "  convergence SCENE [--engine E] [--methods a,b]\n"
    "                                         measured convergence order per method\n"
    "  identify --engine E --scene SCENE      which core stepper an engine integrates with\n"
    "  pairs SCENE [--engine E] [--method M]  the exact overlapping pairs of a sphere set\n"
    "  mesh-query A B [--translate X,Y,Z]     which triangle pairs of two meshes intersect\n"
    "  run SUITE [--out FILE] [--resume]      a benchmark suite, each case in its own worker\n"
    "  report RESULTS... -o DIR               Markdown and HTML report with plots\n"
    "  compare OLD.jsonl NEW.jsonl            time ratios and status changes between two runs\n"
    "  conformance PLUGIN                     does a plugin do what its descriptor declares?\n"
    "\n"
    "Run 'stepbench COMMAND --help' for a command's options.\n";

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
} command;

static const command commands[] = {
    {"list", sb_cmd_list},         {"simulate", sb_cmd_simulate}, {"convergence", sb_cmd_convergence},
    {"identify", sb_cmd_identify}, {"pairs", sb_cmd_pairs},       {"mesh-query", sb_cmd_mesh_query},
    {"run", sb_cmd_run},           {"report", sb_cmd_report},     {"compare", sb_cmd_compare},
    {"conformance", sb_cmd_conformance},
    {NULL, NULL}};

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        fputs(usage, argc < 2 ? stderr : stdout);
        return argc < 2 ? SB_EXIT_USAGE : SB_EXIT_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("stepbench %s\n", STEPBENCH_VERSION);
        return SB_EXIT_OK;
    }
    for (const command *c = commands; c->name; ++c)
        if (strcmp(argv[1], c->name) == 0)
            return c->run(argc - 1, argv + 1);
    fprintf(stderr, "stepbench: unknown command \"%s\" (see stepbench --help)\n", argv[1]);
    return SB_EXIT_USAGE;
}
