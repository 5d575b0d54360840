/* stepbench convergence SCENE — measured convergence order per method. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "convergence.h"
#include "json_writer.h"
#include "simulate.h"
#include "stepbench/scene_load.h"

int sb_cmd_convergence(int argc, char **argv)
{
    const char *scene_path = NULL, *engine_name = "core", *methods = NULL;
    long long base_steps = 100, levels = 15;
    double at = 1e-3;
    int json = 0;
    sb_cli_plugins plugins = {0};
    const sb_cli_opt opts[] = {
        {.name = "SCENE", .kind = SB_CLI_STRING, .dest = &scene_path, .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED},
        {.name = "--engine", .kind = SB_CLI_STRING, .dest = &engine_name, .value = "E", .help = "default core"},
        {.name = "--methods", .kind = SB_CLI_STRING, .dest = &methods, .value = "LIST",
         .help = "comma-separated (default: every method with an order)"},
        {.name = "--base-steps", .kind = SB_CLI_INTEGER, .dest = &base_steps, .value = "N", .min = 1,
         .max = 1000000000, .expected = "an integer >= 1", .help = "steps at the coarsest dt (default 100)"},
        {.name = "--levels", .kind = SB_CLI_INTEGER, .dest = &levels, .value = "L", .min = 4, .max = SB_SWEEP_MAX,
         .help = "dt values, each half the one before (default 15)"},
        {.name = "--at", .kind = SB_CLI_POSITIVE, .dest = &at, .value = "H",
         .help = "the dt of the error column (default 1e-3)"},
        {.name = "--json", .kind = SB_CLI_FLAG, .dest = &json, .help = "one JSON object instead of the table"},
        SB_CLI_PLUGIN_OPTIONS(&plugins),
        {0}};
    const sb_cli_command command = {
        "convergence",
        "For each method, runs SCENE (which needs a closed-form reference) at\n"
        "dt = duration / (N 2^k), k = 0 .. L-1, and fits the convergence order:\n"
        "the least-squares slope of log max position error against log dt over\n"
        "the asymptotic range, found from the data (the longest run of >= 4\n"
        "points whose local slopes agree to +-0.1, between the round-off floor\n"
        "and 10 % of how far the reference moves). Prints a table with the\n"
        "expected order and the max error at dt = H.\n",
        opts, NULL};
    sb_cli_session session;
    const int started = sb_cli_start(&command, argc, argv, &scene_path, &plugins, &engine_name, &session);
    if (started != SB_CLI_RUN)
        return started;
    char err[1024];
    int rc = SB_EXIT_OK;
    if (methods) {
        /* every named method must exist */
        for (const char *p = methods; *p && rc == SB_EXIT_OK;) {
            const char *comma = strchr(p, ',');
            const size_t n = comma ? (size_t)(comma - p) : strlen(p);
            char name[128];
            snprintf(name, sizeof name, "%.*s", (int)(n < 127 ? n : 127), p);
            if (!sb_engine_find_method(&session.engine->engine, name))
                rc = sb_cli_fail("engine %s has no method \"%s\"", engine_name, name);
            p += n + (comma ? 1 : 0);
        }
    }
    sb_json j;
    if (rc == SB_EXIT_OK && json) {
        sb_json_begin(&j, stdout);
        sb_json_object(&j);
        sb_json_key(&j, "scene");
        sb_json_string(&j, session.scene.name);
        sb_json_key(&j, "engine");
        sb_json_string(&j, engine_name);
        sb_json_key(&j, "methods");
        sb_json_array(&j);
    } else if (rc == SB_EXIT_OK) {
        printf("Convergence on %s (engine %s), dt = %g s / (%lld * 2^k), k < %lld\n\n",
               session.scene.name, engine_name, session.scene.duration, base_steps, levels);
        printf("| stepper | measured order | theoretical order | fit range dt (s) | max error at dt = %g (m) |\n", at);
        printf("|---|---|---|---|---|\n");
    }
    for (uint32_t m = 0; rc == SB_EXIT_OK && m < session.engine->engine.method_count; ++m) {
        const sb_method *method = &session.engine->engine.methods[m];
        if (!sb_name_in_list(methods, method->name) || (!methods && method->order <= 0))
            continue;
        sb_sweep sweep;
        if (sb_convergence_sweep(&session.engine->engine, method->name, &session.scene, base_steps, (size_t)levels, &sweep,
                                 err, sizeof err) != 0) {
            rc = sb_cli_fail("%s", err);
            break;
        }
        sb_run_config cfg = sb_run_config_default();
        cfg.dt = at;
        sb_run_result r;
        if (sb_simulate(&session.engine->engine, method->name, &session.scene, &cfg, &r, err, sizeof err) != 0) {
            rc = sb_cli_fail("%s", err);
            break;
        }
        const int at_ok = r.status == SB_RUN_OK;
        char measured[64], range[64], at_error[64];
        if (sweep.fit.exact)
            snprintf(measured, sizeof measured, "exact (round-off)");
        else if (sweep.fit.ok)
            snprintf(measured, sizeof measured, "%.3f", sweep.fit.order);
        else
            snprintf(measured, sizeof measured, "no asymptotic range");
        if (sweep.fit.ok)
            snprintf(range, sizeof range, "%.3g … %.3g (%zu points)", sweep.dt[sweep.fit.first],
                     sweep.dt[sweep.fit.first + sweep.fit.count - 1], sweep.fit.count);
        else
            snprintf(range, sizeof range, "—");
        if (at_ok)
            snprintf(at_error, sizeof at_error, "%.3e", r.max_pos);
        else
            snprintf(at_error, sizeof at_error, "%s", sb_run_status_name(r.status));
        if (json) {
            sb_json_object(&j);
            sb_json_key(&j, "method");
            sb_json_string(&j, method->name);
            sb_json_key(&j, "theoretical_order");
            sb_json_integer(&j, method->order);
            sb_sweep_write_json(&j, &sweep);
            sb_json_key(&j, "error_at");
            sb_json_number(&j, at);
            sb_json_key(&j, "max_pos_at");
            sb_json_number(&j, at_ok ? r.max_pos : NAN);
            sb_json_end_object(&j);
        } else {
            printf("| %s | %s | %d | %s | %s |\n", method->name, measured, method->order, range, at_error);
            fflush(stdout);
        }
        sb_run_result_free(&r);
    }
    if (rc == SB_EXIT_OK && json) {
        sb_json_end_array(&j);
        sb_json_end_object(&j);
        fputc('\n', stdout);
    }
    sb_cli_close(&session);
    return rc;
}
