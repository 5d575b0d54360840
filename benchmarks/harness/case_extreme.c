/* The extreme kind: one run of a stiff or extreme case, any outcome. */
#define _POSIX_C_SOURCE 200809L
#include "case_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_converged.h"
#include "run_json.h"
#include "simulate.h"
#include "stepbench/scene_load.h"

/* Max over samples and particles of |x(t) - x(0)|: drift and jitter of a
 * body at rest, how far a deep penetration is pushed out. */
static double max_displacement(const sb_run_result *r, const sb_scene *s)
{
    double worst = 0.0;
    for (size_t k = 1; k < r->sample_count; ++k) {
        const double e = sb_max_particle_error(r->x + k * r->dof, r->x, s->particle_count, s->dim);
        worst = e > worst || e != e ? e : worst;
    }
    return worst;
}

/* One run of a stiff or extreme case, whatever comes of it: ok with its
 * error (against the closed form, else the converged rk4 reference where
 * one can be had, else "none" and why), diverged or unstable at a step —
 * the one bound of DESIGN.md §6 for every kind: 10 x the scene size from
 * the closed form or the converged reference, else 10 x the free-flight
 * size from the start (simulate.h) — rejected (the engine or the harness
 * refuses the case) with the reason, or a step that failed. */
static void run_extreme(const sb_case_context *cx)
{
    sb_json *j = cx->j;
    const sb_engine *e = cx->engine;
    const sb_case *c = cx->c;
    const sb_scene *s = cx->scene;
    const double dt = sb_case_whole_step(s->duration, c->dt);
    sb_option options[8];
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = dt;
    cfg.samples = 101;
    cfg.option_count = sb_case_options(c, options);
    cfg.options = options;
    sb_run_result r;
    char err[512];
    sb_json_key(j, "shows");
    sb_json_string(j, c->shows);
    if (sb_simulate(e, c->method, s, &cfg, &r, err, sizeof err) != 0) {
        sb_case_status(j, "rejected", err);
        return;
    }
    if (r.status == SB_RUN_SKIPPED || (r.status == SB_RUN_FAILED && strncmp(r.detail, "step ", 5) != 0)) {
        sb_case_status(j, "rejected", r.detail);
        sb_run_result_free(&r);
        return;
    }
    sb_case_converged ce = {0};
    if (!r.has_reference && r.status == SB_RUN_OK)
        ce = sb_case_converged_errors(cx->host, e, c->method, options, cfg.option_count, s, dt);
    char detail[256];
    if (sb_case_converged_unstable(&ce, detail, sizeof detail))
        sb_case_status(j, "unstable", detail);
    else
        sb_case_status(j, sb_run_status_name(r.status), r.detail);
    sb_json_key(j, "dt");
    sb_json_number(j, dt);
    sb_json_key(j, "steps");
    sb_json_integer(j, (long long)r.steps);
    sb_json_key(j, "steps_taken");
    sb_json_integer(j, (long long)r.steps_taken);
    sb_json_key(j, "wall_ns");
    sb_json_integer(j, (long long)r.wall_ns);
    if (!r.has_reference && r.status == SB_RUN_OK) {
        sb_case_converged_write(j, &ce);
    } else {
        sb_json_key(j, "reference");
        sb_json_string(j, r.reference);
        if (r.has_reference && r.status == SB_RUN_OK) {
            sb_json_key(j, "max_pos");
            sb_json_number(j, r.max_pos);
        }
    }
    sb_json_key(j, "bound");  /* m: beyond it the run is unstable */
    sb_json_number(j, 10.0 * r.bound_size);
    sb_json_key(j, "max_displacement");
    sb_json_number(j, max_displacement(&r, s));
    if (s->body_count > 0 && r.status == SB_RUN_OK)
        sb_write_rigid_measures(j, s, &r); /* a chain's joint gap under its mass ratio, a spin's energy */
    if (r.sample_count > 0) {
        size_t first = 0; /* the first particle that moves */
        while (first + 1 < s->particle_count && s->particles[first].fixed)
            ++first;
        const double *x = r.x + (r.sample_count - 1) * r.dof + first * (size_t)s->dim;
        sb_json_key(j, "final_t");
        sb_json_number(j, r.t[r.sample_count - 1]);
        sb_json_key(j, "final_x");
        sb_json_array(j);
        for (int d = 0; d < s->dim; ++d)
            sb_json_number(j, x[d]);
        sb_json_end_array(j);
    }
    const double max_pos = r.has_reference && r.status == SB_RUN_OK ? r.max_pos : ce.ok ? ce.max_pos : -1.0;
    sb_run_result_free(&r);
    if (c->baseline[0]) {
        /* the same engine, method and dt on the ordinary scene: how many
         * digits the extreme version costs */
        sb_scene b;
        if (sb_scene_load(c->baseline, &b, err, sizeof err) == 0) {
            if (sb_simulate(e, c->method, &b, &cfg, &r, err, sizeof err) == 0) {
                if (r.status == SB_RUN_OK && r.has_reference) {
                    sb_json_key(j, "baseline_max_pos");
                    sb_json_number(j, r.max_pos);
                    if (max_pos > 0.0 && r.max_pos > 0.0) {
                        sb_json_key(j, "digits_lost");
                        sb_json_number(j, log10(max_pos / r.max_pos));
                    }
                }
                sb_run_result_free(&r);
            }
            sb_scene_free(&b);
        }
    }
}

const sb_case_kind sb_case_kind_extreme = {
    .name = "extreme",
    .sweep = SB_CASE_SWEEP_DT,
    .takes_options = 1,
    .takes_shows = 1,
    .default_repeats = 1,
    .scene_refused = "rejected",
    .id = sb_case_id_at_dt,
    .run = run_extreme,
};
