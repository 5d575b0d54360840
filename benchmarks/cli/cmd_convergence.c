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

static const char help[] =
    "usage: stepbench convergence SCENE [--engine E] [--methods a,b,...]\n"
    "                             [--base-steps N] [--levels L] [--at H] [--json]\n"
    "\n"
    "For each method, runs SCENE (which needs a closed-form reference) at\n"
    "dt = duration / (N 2^k), k = 0 .. L-1, and fits the convergence order:\n"
    "the least-squares slope of log max position error against log dt over\n"
    "the asymptotic range, found from the data (the longest run of >= 4\n"
    "points whose local slopes agree to +-0.1, between the round-off floor\n"
    "and 10 % of how far the reference moves). Prints a table with the\n"
    "expected order and "
    "the max error at dt = H.\n"
    "\n"
    "  --engine E       default core\n"
    "  --methods LIST   comma-separated (default: every method with an order)\n"
    "  --base-steps N   steps at the coarsest dt (default 100)\n"
    "  --levels L       dt values, each half the one before (default 15)\n"
    "  --at H           the dt of the error column (default 1e-3)\n"
    "  --json           one JSON object instead of the table\n";

static int method_selected(const char *list, const char *name)
{
    if (!list)
        return 1;
    const size_t len = strlen(name);
    for (const char *p = list; *p;) {
        const char *comma = strchr(p, ',');
        const size_t n = comma ? (size_t)(comma - p) : strlen(p);
        if (n == len && strncmp(p, name, n) == 0)
            return 1;
        p += n + (comma ? 1 : 0);
    }
    return 0;
}

int sb_cmd_convergence(int argc, char **argv)
{
    const char *scene_path = NULL, *engine_name = "core", *methods = NULL;
    long long base_steps = 100, levels = 15;
    double at = 1e-3;
    int json = 0;
    sb_cli_plugins plugins = {0};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const int r = sb_cli_plugin_arg("convergence", argc, argv, &i, &plugins);
        if (r < 0)
            return SB_EXIT_USAGE;
        if (r > 0)
            continue;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(help, stdout);
            return SB_EXIT_OK;
        }
        if (strcmp(a, "--json") == 0) {
            json = 1;
            continue;
        }
        if (a[0] == '-') {
            if (strcmp(a, "--engine") && strcmp(a, "--methods") && strcmp(a, "--base-steps") &&
                strcmp(a, "--levels") && strcmp(a, "--at"))
                return sb_cli_usage("convergence", "unknown option %s", a);
            if (i + 1 >= argc)
                return sb_cli_usage("convergence", "%s needs a value", a);
            const char *v = argv[++i];
            if (strcmp(a, "--engine") == 0)
                engine_name = v;
            else if (strcmp(a, "--methods") == 0)
                methods = v;
            else if (strcmp(a, "--base-steps") == 0 && sb_cli_integer(v, 1, 1000000000, &base_steps))
                return sb_cli_usage("convergence", "--base-steps: expected an integer >= 1, got \"%s\"", v);
            else if (strcmp(a, "--levels") == 0 && sb_cli_integer(v, 4, SB_SWEEP_MAX, &levels))
                return sb_cli_usage("convergence", "--levels: expected an integer in [4, %d], got \"%s\"",
                                    SB_SWEEP_MAX, v);
            else if (strcmp(a, "--at") == 0 && sb_cli_positive(v, &at))
                return sb_cli_usage("convergence", "--at: expected a finite number > 0, got \"%s\"", v);
            continue;
        }
        if (scene_path)
            return sb_cli_usage("convergence", "unexpected argument \"%s\"", a);
        scene_path = a;
    }
    if (!scene_path)
        return sb_cli_usage("convergence", "missing SCENE");

    char err[1024];
    sb_scene scene;
    if (sb_scene_load(scene_path, &scene, err, sizeof err) != 0)
        return sb_cli_fail("%s", err);
    sb_host host = {0};
    sb_cli_load_plugins(&plugins, &host);
    const sb_loaded_engine *le = sb_cli_engine(&host, engine_name);
    int rc = le ? SB_EXIT_OK : SB_EXIT_FAIL;
    if (le && methods) {
        /* every named method must exist */
        for (const char *p = methods; *p && rc == SB_EXIT_OK;) {
            const char *comma = strchr(p, ',');
            const size_t n = comma ? (size_t)(comma - p) : strlen(p);
            char name[128];
            snprintf(name, sizeof name, "%.*s", (int)(n < 127 ? n : 127), p);
            if (!sb_engine_find_method(&le->engine, name))
                rc = sb_cli_fail("engine %s has no method \"%s\"", engine_name, name);
            p += n + (comma ? 1 : 0);
        }
    }
    sb_json j;
    if (rc == SB_EXIT_OK && json) {
        sb_json_begin(&j, stdout);
        sb_json_object(&j);
        sb_json_key(&j, "scene");
        sb_json_string(&j, scene.name);
        sb_json_key(&j, "engine");
        sb_json_string(&j, engine_name);
        sb_json_key(&j, "methods");
        sb_json_array(&j);
    } else if (rc == SB_EXIT_OK) {
        printf("Convergence on %s (engine %s), dt = %g s / (%lld * 2^k), k < %lld\n\n",
               scene.name, engine_name, scene.duration, base_steps, levels);
        printf("| stepper | measured order | theoretical order | fit range dt (s) | max error at dt = %g (m) |\n", at);
        printf("|---|---|---|---|---|\n");
    }
    for (uint32_t m = 0; rc == SB_EXIT_OK && m < le->engine.method_count; ++m) {
        const sb_method *method = &le->engine.methods[m];
        if (!method_selected(methods, method->name) || (!methods && method->order <= 0))
            continue;
        sb_sweep sweep;
        if (sb_convergence_sweep(&le->engine, method->name, &scene, base_steps, (size_t)levels, &sweep,
                                 err, sizeof err) != 0) {
            rc = sb_cli_fail("%s", err);
            break;
        }
        sb_run_config cfg = sb_run_config_default();
        cfg.dt = at;
        sb_run_result r;
        if (sb_simulate(&le->engine, method->name, &scene, &cfg, &r, err, sizeof err) != 0) {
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
            sb_json_key(&j, "measured_order");
            if (sweep.fit.ok)
                sb_json_number(&j, sweep.fit.order);
            else
                sb_json_null(&j);
            sb_json_key(&j, "exact");
            sb_json_bool(&j, sweep.fit.exact);
            sb_json_key(&j, "fit_first");
            sb_json_integer(&j, (long long)sweep.fit.first);
            sb_json_key(&j, "fit_count");
            sb_json_integer(&j, (long long)sweep.fit.count);
            sb_json_key(&j, "dt");
            sb_json_array(&j);
            for (size_t k = 0; k < sweep.count; ++k)
                sb_json_number(&j, sweep.dt[k]);
            sb_json_end_array(&j);
            sb_json_key(&j, "max_pos");
            sb_json_array(&j);
            for (size_t k = 0; k < sweep.count; ++k)
                sb_json_number(&j, sweep.max_pos[k]);
            sb_json_end_array(&j);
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
    sb_host_close(&host);
    sb_scene_free(&scene);
    return rc;
}
