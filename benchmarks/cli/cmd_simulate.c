/* stepbench simulate SCENE --engine E --method M --dt H [...] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "cli.h"
#include "stepbench/text_number.h"
#include "run_json.h"
#include "simulate.h"
#include "stepbench/scene_load.h"

/* --samples: 0 (timing only) or at least both ends */
static int parse_samples(const char *value, void *dest, char *message, size_t message_size)
{
    (void)message, (void)message_size;
    long long *samples = dest;
    return sb_text_to_integer(value, 0, 100000000, samples) != 0 || *samples == 1 ? -1 : 0;
}

int sb_cmd_simulate(int argc, char **argv)
{
    const char *scene_path = NULL, *engine_name = "core", *method = NULL, *out_path = NULL;
    double dt = 0.0, duration = 0.0;
    long long samples = -1;
    sb_cli_plugins plugins = {0};
    sb_cli_method_options options = {0};
    const sb_cli_opt opts[] = {
        {.name = "SCENE", .kind = SB_CLI_STRING, .dest = &scene_path, .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED},
        {.name = "--engine", .kind = SB_CLI_STRING, .dest = &engine_name, .value = "E",
         .help = "engine name (default: core); see stepbench list engines"},
        {.name = "--method", .kind = SB_CLI_STRING, .dest = &method, .value = "M", .flags = SB_CLI_REQUIRED,
         .help = "required; see stepbench list methods"},
        {.name = "--dt", .kind = SB_CLI_POSITIVE, .dest = &dt, .value = "H", .flags = SB_CLI_REQUIRED,
         .help = "step in seconds, > 0; T must be a whole number of steps"},
        {.name = "--duration", .kind = SB_CLI_POSITIVE, .dest = &duration, .value = "T",
         .help = "simulated time in seconds (default: the scene's)"},
        {.name = "--samples", .kind = SB_CLI_CUSTOM, .dest = &samples, .value = "N", .parse = parse_samples,
         .expected = "0 or an integer in [2, 100000000]",
         .help = "output samples in [0, T], both ends (default: the scene's;\n0 writes none, timing only)"},
        {.name = "--option", .kind = SB_CLI_CUSTOM, .dest = &options, .value = "K=V", .flags = SB_CLI_REPEATS,
         .parse = sb_cli_parse_method_option, .expected = "NAME=VALUE",
         .help = "passed to the method (repeatable)"},
        SB_CLI_OUT_OPTION(&out_path),
        SB_CLI_PLUGIN_OPTIONS(&plugins),
        {0}};
    const sb_cli_command command = {
        "simulate",
        "Runs SCENE (a scene JSON file) on engine E with method M for round(T / H)\n"
        "steps of H seconds and prints, as JSON, the sampled trajectory, the wall\n"
        "time of the stepping loop alone (wall_ns) and of set-up (setup_ns), and\n"
        "the error against the scene's closed-form reference when it has one.\n",
        opts,
        "status is ok; diverged (state became NaN/Inf) or unstable (position error\n"
        "above 10 x the scene size), with the step in status_detail, the samples up\n"
        "to there kept and exit status 0; or skipped with the reason when the engine\n"
        "cannot express the scene. Errors: one line on stderr, exit status 1 or 2,\n"
        "no output file.\n"};
    sb_cli_session session;
    const int started = sb_cli_start(&command, argc, argv, &scene_path, &plugins, &engine_name, &session);
    if (started != SB_CLI_RUN)
        return started;
    char err[1024];
    int rc = SB_EXIT_OK;
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = dt;
    cfg.duration = duration;
    cfg.samples = samples;
    cfg.options = options.items;
    cfg.option_count = options.count;
    sb_run_result result;
    if (sb_simulate(&session.engine->engine, method, &session.scene, &cfg, &result, err, sizeof err) != 0) {
        rc = sb_cli_fail("%s", err);
    } else if (result.status == SB_RUN_FAILED) {
        rc = sb_cli_fail("%s", result.detail);
        sb_run_result_free(&result);
    } else {
        if (result.status == SB_RUN_SKIPPED)
            fprintf(stderr, "stepbench: skipped: %s\n", result.detail);
        if (out_path) {
            sb_atomic_file af;
            if (sb_atomic_open(&af, out_path, err, sizeof err) != 0) {
                rc = sb_cli_fail("%s", err);
            } else {
                sb_write_run_json(af.f, &session.scene, &session.engine->engine, method, &result);
                if (sb_atomic_commit(&af, err, sizeof err) != 0)
                    rc = sb_cli_fail("%s", err);
            }
        } else {
            sb_write_run_json(stdout, &session.scene, &session.engine->engine, method, &result);
            if (fflush(stdout) != 0)
                rc = sb_cli_fail("writing to stdout failed");
        }
        sb_run_result_free(&result);
    }
    sb_cli_close(&session);
    return rc;
}
