/* The accuracy kind: one run at one dt, timed over the repeats (median,
 * min and max of the stepping loop), its error against the closed form or
 * the converged rk4 reference, and the energy against time of a
 * conservative scene. */
#include "case_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "converged_reference.h"
#include "reference_check.h"
#include "simulate.h"
#include "stepbench/scene.h"

/* Errors of an accuracy case on a scene without a closed form, against the
 * converged rk4 table (converged_reference.h); `reference` says which, or
 * why there is none. */
typedef struct converged_errors {
    int ok;
    char reference[384];
    char check[320];  /* the reference checked by Simbody (reference_check.h) */
    double max_pos, rms_pos, scene_size;
    size_t times;
} converged_errors;

static converged_errors measure_converged(const sb_host *host, const sb_engine *e, const char *method,
                                          const sb_option *options, size_t option_count, const sb_scene *s, double dt)
{
    converged_errors out = {0};
    const sb_loaded_engine *core = sb_host_find(host, "core");
    sb_converged_reference ref;
    char err[320];
    if (s->reference == SB_REFERENCE_NONE) {
        snprintf(out.reference, sizeof out.reference, "none: the scene turns references off");
        return out;
    }
    if (sb_converged_reference_get(core ? &core->engine : NULL, s, sb_case_reference_cache(), &ref, err, sizeof err) != 0) {
        snprintf(out.reference, sizeof out.reference, "none: %s", err);
        return out;
    }
    if (sb_converged_reference_compare(&ref, &core->engine, e, method, options, option_count, s, dt, &out.max_pos, &out.rms_pos,
                                       &out.times, err, sizeof err) != 0) {
        snprintf(out.reference, sizeof out.reference, "none: %s", err);
    } else {
        out.ok = 1;
        out.scene_size = sb_converged_reference_size(&ref, s);
        sb_converged_reference_describe(&ref, out.reference, sizeof out.reference);
        const sb_loaded_engine *checker = sb_host_find(host, SB_REFERENCE_CHECK_ENGINE);
        sb_reference_check check;
        sb_reference_check_get(&ref, &core->engine, checker ? &checker->engine : NULL, s, sb_case_reference_cache(),
                               &check);
        snprintf(out.check, sizeof out.check, "%s", check.text);
    }
    sb_converged_reference_free(&ref);
    return out;
}

/* Energy against time for a conservative scene: one more run, untimed,
 * sampled at 41 points, (E(t) - E0) / |E0| at each — the report's energy
 * plot. Omitted when E0 = 0 (no scale) or the run does not complete. */
static void write_energy_series(sb_json *j, const sb_engine *e, const char *method, const sb_option *options,
                                size_t option_count, const sb_scene *s, double dt)
{
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = dt;
    cfg.options = options;
    cfg.option_count = option_count;
    cfg.samples = 41;
    sb_run_result r;
    char err[256];
    if (sb_simulate(e, method, s, &cfg, &r, err, sizeof err) != 0)
        return;
    const double e0 = r.sample_count ? sb_scene_energy(s, r.x, r.v) : 0.0;
    if (r.status == SB_RUN_OK && e0 != 0.0) {
        sb_json_key(j, "energy_t");
        sb_json_array(j);
        for (size_t k = 0; k < r.sample_count; ++k)
            sb_json_number(j, r.t[k]);
        sb_json_end_array(j);
        sb_json_key(j, "energy_rel");
        sb_json_array(j);
        for (size_t k = 0; k < r.sample_count; ++k)
            sb_json_number(j, (sb_scene_energy(s, r.x + k * r.dof, r.v + k * r.dof) - e0) / fabs(e0));
        sb_json_end_array(j);
    }
    sb_run_result_free(&r);
}

static void run_accuracy(const sb_case_context *cx)
{
    sb_json *j = cx->j;
    const sb_case *c = cx->c;
    const sb_engine *e = cx->engine;
    const sb_host *host = cx->host;
    const sb_scene *s = cx->scene;
    char err[1024] = "";
    const double dt = sb_case_whole_step(s->duration, c->dt);
    uint64_t walls[1000];
    sb_run_result r;
    int rc = 0, runs = 0;
    sb_option options[8];
    const size_t option_count = sb_case_options(c, options);
    for (int k = 0; k < c->repeats && rc == 0; ++k) {
        sb_run_config cfg = sb_run_config_default();
        cfg.dt = dt;
        cfg.samples = 0;
        cfg.options = options;
        cfg.option_count = option_count;
        if (k > 0)
            sb_run_result_free(&r);
        rc = sb_simulate(e, c->method, s, &cfg, &r, err, sizeof err);
        if (rc == 0)
            walls[runs++] = r.wall_ns;
        if (rc == 0 && r.status != SB_RUN_OK)
            break; /* no point timing a run that ends early */
    }
    if (rc != 0) {
        sb_case_status(j, "failed", err);
    } else {
        sb_case_sort_times(walls, (size_t)runs);
        converged_errors ce = {0};
        if (!r.has_reference && r.status == SB_RUN_OK)
            ce = measure_converged(host, e, c->method, options, option_count, s, dt);
        if (ce.ok && !(ce.max_pos <= 10.0 * ce.scene_size)) {
            /* the bound of DESIGN.md §6, as sb_simulate applies it to closed forms */
            char detail[256];
            snprintf(detail, sizeof detail,
                     "position error %.3g m exceeds 10 x the scene size (%.3g m) of the converged reference",
                     ce.max_pos, ce.scene_size);
            sb_case_status(j, "unstable", detail);
        } else {
            sb_case_status(j, sb_run_status_name(r.status), r.detail);
        }
        sb_json_key(j, "dt");
        sb_json_number(j, dt);
        sb_json_key(j, "steps");
        sb_json_integer(j, (long long)r.steps);
        sb_json_key(j, "wall_ns");
        sb_json_integer(j, (long long)walls[runs / 2]);
        sb_json_key(j, "wall_ns_min");
        sb_json_integer(j, (long long)walls[0]);
        sb_json_key(j, "wall_ns_max");
        sb_json_integer(j, (long long)walls[runs - 1]);
        sb_json_key(j, "repeats");
        sb_json_integer(j, runs);
        sb_json_key(j, "setup_ns");
        sb_json_integer(j, (long long)r.setup_ns);
        sb_json_key(j, "duration");
        sb_json_number(j, r.duration);
        if (r.has_reference && r.status != SB_RUN_SKIPPED) {
            sb_json_key(j, "reference");
            sb_json_string(j, r.reference);
            sb_json_key(j, "max_pos");
            sb_json_number(j, r.max_pos);
            sb_json_key(j, "rms_pos");
            sb_json_number(j, r.rms_pos);
            sb_json_key(j, "energy_drift");
            if (r.has_energy)
                sb_json_number(j, r.energy_drift);
            else
                sb_json_null(j);
        } else if (r.status == SB_RUN_OK) {
            sb_json_key(j, "reference");
            sb_json_string(j, ce.reference);
            if (ce.ok) {
                sb_json_key(j, "max_pos");
                sb_json_number(j, ce.max_pos);
                sb_json_key(j, "rms_pos");
                sb_json_number(j, ce.rms_pos);
                sb_json_key(j, "reference_times");
                sb_json_integer(j, (long long)ce.times);
                sb_json_key(j, "reference_check");
                sb_json_string(j, ce.check);
                sb_json_key(j, "energy_drift");
                if (r.has_energy)
                    sb_json_number(j, r.energy_drift);
                else
                    sb_json_null(j);
            }
        }
        if (r.status == SB_RUN_OK && sb_scene_conserves_energy(s))
            write_energy_series(j, e, c->method, options, option_count, s, dt);
        sb_run_result_free(&r);
    }
}

const sb_case_kind sb_case_kind_accuracy = {
    .name = "accuracy",
    .sweep = SB_CASE_SWEEP_DT,
    .takes_options = 1,
    .default_repeats = 1,
    .scene_refused = "failed",
    .id = sb_case_id_at_dt,
    .run = run_accuracy,
};
