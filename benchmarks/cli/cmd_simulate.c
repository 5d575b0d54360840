/* stepbench simulate SCENE --engine E --method M --dt H [...] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "cli.h"
#include "run_json.h"
#include "simulate.h"
#include "stepbench/scene_load.h"

static const char help[] =
    "usage: stepbench simulate SCENE --engine E --method M --dt H\n"
    "                          [--duration T] [--samples N] [--option NAME=VALUE]...\n"
    "                          [--out FILE] [--plugin PATH] [--plugin-dir DIR]\n"
    "\n"
    "Runs SCENE (a scene JSON file) on engine E with method M for round(T / H)\n"
    "steps of H seconds and prints, as JSON, the sampled trajectory, the wall\n"
    "time of the stepping loop alone (wall_ns) and of set-up (setup_ns), and\n"
    "the error against the scene's closed-form reference when it has one.\n"
    "\n"
    "  --engine E      engine name (default: core); see stepbench list engines\n"
    "  --method M      required; see stepbench list methods\n"
    "  --dt H          step in seconds, > 0; T must be a whole number of steps\n"
    "  --duration T    simulated time in seconds (default: the scene's)\n"
    "  --samples N     output samples in [0, T], both ends (default: the scene's;\n"
    "                  0 writes none, timing only)\n"
    "  --option K=V    passed to the method (repeatable)\n"
    "  --out FILE      write there (atomically) instead of stdout\n"
    "\n"
    "status is ok; diverged (state became NaN/Inf) or unstable (position error\n"
    "above 10 x the scene size), with the step in status_detail, the samples up\n"
    "to there kept and exit status 0; or skipped with the reason when the engine\n"
    "cannot express the scene. Errors: one line on stderr, exit status 1 or 2,\n"
    "no output file.\n";

#define MAX_OPTIONS 32

int sb_cmd_simulate(int argc, char **argv)
{
    const char *scene_path = NULL, *engine_name = "core", *method = NULL, *out_path = NULL;
    double dt = 0.0, duration = 0.0;
    long long samples = -1;
    int have_dt = 0;
    sb_cli_plugins plugins = {0};
    sb_option options[MAX_OPTIONS];
    char *option_text[MAX_OPTIONS];
    size_t option_count = 0;
    int rc = SB_EXIT_OK;

    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const int r = sb_cli_plugin_arg("simulate", argc, argv, &i, &plugins);
        if (r < 0) {
            rc = SB_EXIT_USAGE;
            goto done;
        }
        if (r > 0)
            continue;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(help, stdout);
            goto done;
        }
        if (a[0] == '-' && a[1] == '-') {
            static const char *const valued[] = {"--engine", "--method", "--dt", "--duration",
                                                 "--samples", "--out", "--option", NULL};
            int known = 0;
            for (const char *const *v = valued; *v; ++v)
                known |= strcmp(a, *v) == 0;
            if (!known) {
                rc = sb_cli_usage("simulate", "unknown option %s", a);
                goto done;
            }
            if (i + 1 >= argc) {
                rc = sb_cli_usage("simulate", "%s needs a value", a);
                goto done;
            }
            const char *value = argv[++i];
            if (strcmp(a, "--engine") == 0) {
                engine_name = value;
            } else if (strcmp(a, "--method") == 0) {
                method = value;
            } else if (strcmp(a, "--out") == 0) {
                out_path = value;
            } else if (strcmp(a, "--dt") == 0) {
                if (sb_cli_positive(value, &dt) != 0) {
                    rc = sb_cli_usage("simulate", "--dt: expected a finite number > 0, got \"%s\"", value);
                    goto done;
                }
                have_dt = 1;
            } else if (strcmp(a, "--duration") == 0) {
                if (sb_cli_positive(value, &duration) != 0) {
                    rc = sb_cli_usage("simulate", "--duration: expected a finite number > 0, got \"%s\"", value);
                    goto done;
                }
            } else if (strcmp(a, "--samples") == 0) {
                if (sb_cli_integer(value, 0, 100000000, &samples) != 0 || samples == 1) {
                    rc = sb_cli_usage("simulate", "--samples: expected 0 or an integer in [2, 100000000], got \"%s\"", value);
                    goto done;
                }
            } else { /* --option */
                const char *eq = strchr(value, '=');
                if (!eq || eq == value) {
                    rc = sb_cli_usage("simulate", "--option: expected NAME=VALUE, got \"%s\"", value);
                    goto done;
                }
                if (option_count == MAX_OPTIONS) {
                    rc = sb_cli_usage("simulate", "at most %d --option", MAX_OPTIONS);
                    goto done;
                }
                char *copy = strdup(value);
                if (!copy) {
                    rc = sb_cli_fail("out of memory");
                    goto done;
                }
                copy[eq - value] = '\0';
                option_text[option_count] = copy;
                options[option_count].name = copy;
                options[option_count].value = copy + (eq - value) + 1;
                option_count++;
            }
        } else if (!scene_path) {
            scene_path = a;
        } else {
            rc = sb_cli_usage("simulate", "unexpected argument \"%s\"", a);
            goto done;
        }
    }
    if (!scene_path) {
        rc = sb_cli_usage("simulate", "missing SCENE");
        goto done;
    }
    if (!method) {
        rc = sb_cli_usage("simulate", "missing --method");
        goto done;
    }
    if (!have_dt) {
        rc = sb_cli_usage("simulate", "missing --dt");
        goto done;
    }

    char err[1024];
    sb_scene scene;
    if (sb_scene_load(scene_path, &scene, err, sizeof err) != 0) {
        rc = sb_cli_fail("%s", err);
        goto done;
    }
    sb_host host = {0};
    sb_cli_load_plugins(&plugins, &host);
    const sb_loaded_engine *le = sb_cli_engine(&host, engine_name);
    if (!le) {
        rc = SB_EXIT_FAIL;
    } else {
        sb_run_config cfg = sb_run_config_default();
        cfg.dt = dt;
        cfg.duration = duration;
        cfg.samples = samples;
        cfg.options = options;
        cfg.option_count = option_count;
        sb_run_result result;
        if (sb_simulate(&le->engine, method, &scene, &cfg, &result, err, sizeof err) != 0) {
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
                    sb_write_run_json(af.f, &scene, &le->engine, method, &result);
                    if (sb_atomic_commit(&af, err, sizeof err) != 0)
                        rc = sb_cli_fail("%s", err);
                }
            } else {
                sb_write_run_json(stdout, &scene, &le->engine, method, &result);
                if (fflush(stdout) != 0)
                    rc = sb_cli_fail("writing to stdout failed");
            }
            sb_run_result_free(&result);
        }
    }
    sb_host_close(&host);
    sb_scene_free(&scene);
done:
    for (size_t k = 0; k < option_count; ++k)
        free(option_text[k]);
    return rc;
}
