/* stepbench identify --engine E --scene S — which core stepper an engine's
 * integrator really is: run the engine and every core explicit stepper at
 * the same dt, compare the trajectories sample by sample, and measure the
 * engine's own convergence order when the scene has a closed form. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "convergence.h"
#include "body_measures.h"
#include "json_writer.h"
#include "simulate.h"
#include "stepbench/scene_load.h"

static const char *const explicit_steppers[] = {"euler", "midpoint", "trapezoid", "rk4", "symplectic_euler",
                                                "symplectic_euler_x_first",
                                                "verlet"};
#define EXPLICIT_COUNT (sizeof explicit_steppers / sizeof explicit_steppers[0])
#define STEPPER_MAX 16

/* The core methods an engine is compared with: on rigid bodies every core
 * method that steps them (the implicit gyroscopic step and implicit
 * midpoint among them), else the explicit particle steppers. */
static size_t candidates(const sb_engine *core, const sb_scene *s, const char *out[STEPPER_MAX])
{
    size_t n = 0;
    if (s->body_count == 0) {
        for (size_t k = 0; k < EXPLICIT_COUNT; ++k)
            out[n++] = explicit_steppers[k];
        return n;
    }
    for (uint32_t m = 0; m < core->method_count && n < STEPPER_MAX; ++m)
        if (core->methods[m].capabilities & SB_CAP_RIGID_BODIES)
            out[n++] = core->methods[m].name;
    return n;
}

/* Two steppers this scene cannot tell apart: their differences from the
 * engine agree to 1e-12 of the scene size (forward Euler and the
 * positions-first symplectic Euler under constant gravity, for one). */
static int equally_close(double a, double b) { return fabs(a - b) <= 1e-12; }

static double trajectory_difference(const sb_run_result *a, const sb_run_result *b, size_t points, int dim)
{
    const size_t n = a->sample_count < b->sample_count ? a->sample_count : b->sample_count;
    double worst = 0.0;
    for (size_t s = 0; s < n; ++s) {
        const double e = sb_max_particle_error(a->x + s * a->dof, b->x + s * b->dof, points, dim);
        worst = e > worst || isnan(e) ? e : worst;
    }
    return worst;
}

int sb_cmd_identify(int argc, char **argv)
{
    const char *engine_name = NULL, *scene_path = NULL, *method = NULL;
    double dt = 1e-3;
    int json = 0;
    sb_cli_plugins plugins = {0};
    const sb_cli_opt opts[] = {
        {.name = "--engine", .kind = SB_CLI_STRING, .dest = &engine_name, .value = "E", .flags = SB_CLI_REQUIRED,
         .help = "the engine to identify"},
        {.name = "--scene", .kind = SB_CLI_STRING, .dest = &scene_path, .value = "SCENE", .flags = SB_CLI_REQUIRED,
         .help = "a scene JSON file"},
        {.name = "--method", .kind = SB_CLI_STRING, .dest = &method, .value = "M",
         .help = "the engine's method (default: its first)"},
        {.name = "--dt", .kind = SB_CLI_POSITIVE, .dest = &dt, .value = "H", .help = "step in seconds (default 1e-3)"},
        {.name = "--json", .kind = SB_CLI_FLAG, .dest = &json, .help = "one JSON object instead of the table"},
        SB_CLI_PLUGIN_OPTIONS(&plugins),
        {0}};
    const sb_cli_command command = {
        "identify",
        "Runs engine E (method M, default its first) and each of the core's\n"
        "explicit steppers (on rigid bodies: every core method that steps\n"
        "them) on SCENE at the same dt (default 1e-3 s) and reports\n"
        "which core stepper reproduces the engine's trajectory best: the largest\n"
        "particle position difference over the scene's samples, relative to the\n"
        "scene size. When the scene has a closed form it also measures the\n"
        "engine's convergence order over a dt sweep (duration / (100 2^k), k < 12).\n",
        opts, NULL};
    sb_cli_session session;
    const int started = sb_cli_start(&command, argc, argv, &scene_path, &plugins, &engine_name, &session);
    if (started != SB_CLI_RUN)
        return started;
    char err[1024];
    const sb_loaded_engine *core = sb_cli_engine(&session.host, "core");
    int rc = core ? SB_EXIT_OK : SB_EXIT_FAIL;
    if (rc == SB_EXIT_OK && !method)
        method = session.engine->engine.method_count ? session.engine->engine.methods[0].name : "";
    sb_run_result target = {0}, runs[STEPPER_MAX];
    memset(runs, 0, sizeof runs);
    double diff[STEPPER_MAX];
    const char *steppers[STEPPER_MAX];
    const size_t stepper_count = core ? candidates(&core->engine, &session.scene, steppers) : 0;
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = dt;
    if (rc == SB_EXIT_OK) {
        if (sb_simulate(&session.engine->engine, method, &session.scene, &cfg, &target, err, sizeof err) != 0) {
            rc = sb_cli_fail("%s", err);
        } else if (target.status != SB_RUN_OK) {
            rc = sb_cli_fail("engine %s, method %s: %s: %s", engine_name, method, sb_run_status_name(target.status),
                             target.detail);
        }
    }
    for (size_t k = 0; rc == SB_EXIT_OK && k < stepper_count; ++k) {
        if (sb_simulate(&core->engine, steppers[k], &session.scene, &cfg, &runs[k], err, sizeof err) != 0) {
            rc = sb_cli_fail("%s", err);
            break;
        }
        diff[k] = runs[k].status == SB_RUN_OK
                      ? trajectory_difference(&target, &runs[k], sb_scene_point_count(&session.scene), session.scene.dim) / target.scene_size
                      : INFINITY;
    }
    sb_sweep sweep;
    int have_order = 0;
    if (rc == SB_EXIT_OK && target.has_reference)
        have_order = sb_convergence_sweep(&session.engine->engine, method, &session.scene, 100, 12, &sweep, err, sizeof err) == 0;
    if (rc == SB_EXIT_OK) {
        size_t best = 0;
        for (size_t k = 1; k < stepper_count; ++k)
            if (diff[k] < diff[best])
                best = k;
        if (json) {
            sb_json j;
            sb_json_begin(&j, stdout);
            sb_json_object(&j);
            sb_json_key(&j, "engine");
            sb_json_string(&j, engine_name);
            sb_json_key(&j, "method");
            sb_json_string(&j, method);
            sb_json_key(&j, "scene");
            sb_json_string(&j, session.scene.name);
            sb_json_key(&j, "dt");
            sb_json_number(&j, dt);
            sb_json_key(&j, "best");
            sb_json_string(&j, steppers[best]);
            sb_json_key(&j, "equally_close");
            sb_json_array(&j);
            for (size_t k = 0; k < stepper_count; ++k)
                if (k != best && equally_close(diff[k], diff[best]))
                    sb_json_string(&j, steppers[k]);
            sb_json_end_array(&j);
            sb_json_key(&j, "relative_difference");
            sb_json_object(&j);
            for (size_t k = 0; k < stepper_count; ++k) {
                sb_json_key(&j, steppers[k]);
                sb_json_number(&j, diff[k]);
            }
            sb_json_end_object(&j);
            sb_json_key(&j, "measured_order");
            if (have_order && sweep.fit.ok)
                sb_json_number(&j, sweep.fit.order);
            else
                sb_json_null(&j);
            sb_json_end_object(&j);
            fputc('\n', stdout);
        } else {
            printf("Engine %s, method %s, on %s at dt = %g s:\n\n", engine_name, method, session.scene.name, dt);
            printf("| core stepper | max position difference / scene size |\n|---|---|\n");
            for (size_t k = 0; k < stepper_count; ++k)
                printf("| %s%s | %.3e |\n", steppers[k], k == best ? " (best)" : "", diff[k]);
            printf("\nBest match: %s", steppers[best]);
            if (diff[best] <= 1e-9)
                printf(" (identical to round-off)");
            int ties = 0;
            for (size_t k = 0; k < stepper_count; ++k)
                if (k != best && equally_close(diff[k], diff[best]))
                    printf("%s%s", ties++ ? ", " : "; equally close: ", steppers[k]);
            printf(ties ? " (this scene does not tell them apart).\n" : ".\n");
            if (have_order && sweep.fit.ok)
                printf("Measured convergence order of %s/%s: %.3f (%zu dt values).\n", engine_name, method,
                       sweep.fit.order, sweep.fit.count);
            else if (have_order && sweep.fit.exact)
                printf("Convergence order of %s/%s: exact to round-off on this session.scene.\n", engine_name, method);
            else if (!target.has_reference)
                printf("No closed form for %s: convergence order not measured.\n", session.scene.name);
            else
                printf("Convergence order of %s/%s: no asymptotic range found.\n", engine_name, method);
        }
    }
    sb_run_result_free(&target);
    for (size_t k = 0; k < stepper_count; ++k)
        sb_run_result_free(&runs[k]);
    sb_cli_close(&session);
    return rc;
}
