/* The accuracy kind: one run at one dt, timed over the repeats (every
 * repeat's time of the stepping loop, with median, min and max), its error against the closed form or
 * the converged rk4 reference, and the invariants against time of a
 * conservative scene. */
#include "case_common.h"
#include "run_json.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body_measures.h"
#include "case_converged.h"
#include "simulate.h"
#include "stepbench/scene.h"

/* One series of an accuracy record: key and a value per sample. */
static void write_series(sb_json *j, const char *key, const double *values, size_t count)
{
    sb_json_key(j, key);
    sb_json_array(j);
    for (size_t k = 0; k < count; ++k)
        sb_json_number(j, values[k]);
    sb_json_end_array(j);
}

/* The invariants against time for a conservative scene: one more run,
 * untimed, sampled at 41 points (the report's plots). energy_t and
 * energy_rel, (E(t) - E0) / |E0| — for bodies over their energy scale (a
 * chain released at rest has E0 = 0) — omitted when that is 0. A body
 * scene adds body_t with momentum_rel, what it conserves of its angular
 * momentum (free bodies |L|/|L0| - 1 of their spin; a ball joint to the
 * world (L_g - L_g0)/|L0|, along gravity about its anchor: body_measures.h),
 * and joint_gap_series, its joints' largest anchor gap (m). Nothing when
 * the run does not complete. */
static void write_invariant_series(sb_json *j, const sb_engine *e, const char *method, const sb_option *options,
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
    double *values = malloc(sizeof(double) * (r.sample_count ? r.sample_count : 1));
    if (r.status != SB_RUN_OK || !values || r.sample_count == 0) {
        free(values);
        sb_run_result_free(&r);
        return;
    }
    const size_t n = r.sample_count, nb = s->body_count;
    const double e0 = sb_run_sample_energy(s, &r, 0);
    const double scale = nb ? r.energy_scale : fabs(e0);
    if (scale > 0.0) {
        write_series(j, "energy_t", r.t, n);
        for (size_t k = 0; k < n; ++k)
            values[k] = (sb_run_sample_energy(s, &r, k) - e0) / scale;
        write_series(j, "energy_rel", values, n);
    }
    if (nb > 0) {
        write_series(j, "body_t", r.t, n);
        double spin0[3], along0, size0, along, size;
        sb_bodies_spin(s, r.bodies, spin0);
        const double n0 = sqrt(spin0[0] * spin0[0] + spin0[1] * spin0[1] + spin0[2] * spin0[2]);
        const int axial = sb_bodies_axial_momentum(s, r.bodies, &along0, &size0) && size0 > 0.0;
        if ((r.has_momentum && n0 > 0.0) || axial) {
            for (size_t k = 0; k < n; ++k) {
                if (axial) {
                    sb_bodies_axial_momentum(s, r.bodies + k * nb, &along, &size);
                    values[k] = (along - along0) / size0;
                } else {
                    double spin[3];
                    sb_bodies_spin(s, r.bodies + k * nb, spin);
                    values[k] = sqrt(spin[0] * spin[0] + spin[1] * spin[1] + spin[2] * spin[2]) / n0 - 1.0;
                }
            }
            write_series(j, "momentum_rel", values, n);
        }
        if (s->joint_count > 0) {
            for (size_t k = 0; k < n; ++k)
                values[k] = sb_bodies_joint_drift(s, r.bodies + k * nb).anchor_gap;
            write_series(j, "joint_gap_series", values, n);
        }
    }
    free(values);
    sb_run_result_free(&r);
}

/* What an accuracy case keeps between its warm-up, its timed repeats and
 * its record (case_kind.h, sb_case_timing). */
typedef struct accuracy_state {
    const sb_case *c;
    const sb_engine *e;
    const sb_scene *s;
    sb_option options[8];
    size_t option_count;
    double dt;
    int failed;          /* a run could not be made: err says why */
    char err[1024];
    sb_run_result r;     /* the warm-up's: status and errors of the record */
    sb_body_truth truth; /* a body scene's closed form, made once for every repeat */
    int inner;           /* runs per repeat */
    sb_case_times walls; /* the stepping loop's time of one run, per repeat */
} accuracy_state;

static int simulate_once(accuracy_state *a, sb_run_result *r)
{
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = a->dt;
    cfg.samples = 0;
    cfg.options = a->options;
    cfg.option_count = a->option_count;
    cfg.body_truth = a->s->body_count ? &a->truth : NULL;
    return sb_simulate(a->e, a->c->method, a->s, &cfg, r, a->err, sizeof a->err);
}

static void *accuracy_begin(const sb_case_context *cx)
{
    accuracy_state *a = calloc(1, sizeof *a);
    if (!a)
        return NULL;
    a->c = cx->c;
    a->e = cx->engine;
    a->s = cx->scene;
    a->option_count = sb_case_options(cx->c, a->options);
    a->dt = sb_case_whole_step(cx->scene->duration, cx->c->dt);
    if (cx->scene->body_count)
        sb_body_truth_prepare(cx->scene, cx->scene->duration, &a->truth);
    if (sb_case_times_init(&a->walls, cx->c->repeats) != 0) {
        a->failed = 1;
        snprintf(a->err, sizeof a->err, "out of memory for %d repeats", cx->c->repeats);
    } else if (simulate_once(a, &a->r) != 0) {
        a->failed = 1;
    } else {
        a->inner = sb_case_inner_runs(a->r.wall_ns);
        if (a->r.status != SB_RUN_OK) /* a run that ends early is not repeated: its one time is the warm-up's */
            sb_case_times_add(&a->walls, a->r.wall_ns, 1), a->inner = 1;
    }
    return a;
}

static int accuracy_repeat(void *state)
{
    accuracy_state *a = state;
    if (a->failed || a->r.status != SB_RUN_OK || a->walls.count >= a->c->repeats)
        return 0;
    uint64_t total = 0;
    for (int k = 0; k < a->inner; ++k) {
        sb_run_result r;
        if (simulate_once(a, &r) != 0) {
            a->failed = 1;
            return 0;
        }
        total += r.wall_ns;
        const sb_run_status status = r.status;
        sb_run_result_free(&r);
        if (status != a->r.status) {
            a->failed = 1;
            snprintf(a->err, sizeof a->err, "repeat %d ended %s where the warm-up ended %s", a->walls.count + 1,
                     sb_run_status_name(status), sb_run_status_name(a->r.status));
            return 0;
        }
    }
    sb_case_times_add(&a->walls, total, a->inner);
    return a->walls.count < a->c->repeats;
}

static void accuracy_end(void *state, const sb_case_context *cx)
{
    accuracy_state *a = state;
    sb_json *j = cx->j;
    const sb_case *c = cx->c;
    const sb_engine *e = cx->engine;
    const sb_scene *s = cx->scene;
    const double dt = a ? a->dt : 0.0;
    if (!a || a->failed) {
        sb_case_status(j, "failed", a ? a->err : "out of memory");
    } else {
        sb_run_result *r = &a->r;
        sb_case_converged ce = {0};
        if (!r->has_reference && r->status == SB_RUN_OK)
            ce = sb_case_converged_errors(cx->host, e, c->method, a->options, a->option_count, s, dt);
        char detail[256];
        if (sb_case_converged_unstable(&ce, detail, sizeof detail)) {
            sb_case_status(j, "unstable", detail);
        } else {
            sb_case_status(j, sb_run_status_name(r->status), r->detail);
        }
        sb_json_key(j, "dt");
        sb_json_number(j, dt);
        sb_json_key(j, "steps");
        sb_json_integer(j, (long long)r->steps);
        sb_case_times_write(j, "wall_ns", &a->walls);
        sb_json_key(j, "repeats");
        sb_json_integer(j, a->walls.count);
        sb_json_key(j, "inner_runs");
        sb_json_integer(j, a->inner);
        sb_json_key(j, "steps_timed");
        sb_json_integer(j, (long long)r->steps * a->inner * a->walls.count);
        sb_json_key(j, "setup_ns");
        sb_json_integer(j, (long long)r->setup_ns);
        sb_json_key(j, "duration");
        sb_json_number(j, r->duration);
        if (r->has_reference && r->status != SB_RUN_SKIPPED) {
            sb_json_key(j, "reference");
            sb_json_string(j, r->reference);
            sb_json_key(j, "max_pos");
            sb_json_number(j, r->max_pos);
            sb_json_key(j, "rms_pos");
            sb_json_number(j, r->rms_pos);
            sb_json_key(j, "scene_size");
            sb_json_number(j, r->scene_size);
            sb_json_key(j, "energy_drift");
            if (r->has_energy)
                sb_json_number(j, r->energy_drift);
            else
                sb_json_null(j);
        } else if (r->status == SB_RUN_OK) {
            sb_case_converged_write(j, &ce);
            if (ce.ok) {
                sb_json_key(j, "energy_drift");
                if (r->has_energy)
                    sb_json_number(j, r->energy_drift);
                else
                    sb_json_null(j);
            }
        }
        if (s->body_count > 0 && r->status == SB_RUN_OK)
            sb_write_rigid_measures(j, s, r);
        if (r->status == SB_RUN_OK && sb_scene_conserves_energy(s))
            write_invariant_series(j, e, c->method, a->options, a->option_count, s, dt);
    }
    if (a) {
        sb_body_truth_free(&a->truth);
        sb_run_result_free(&a->r);
        sb_case_times_free(&a->walls);
        free(a);
    }
}

static const sb_case_timing accuracy_timing = {accuracy_begin, accuracy_repeat, accuracy_end};

const sb_case_kind sb_case_kind_accuracy = {
    .name = "accuracy",
    .sweep = SB_CASE_SWEEP_DT,
    .takes_options = 1,
    .default_repeats = 1,
    .scene_refused = "failed",
    .id = sb_case_id_at_dt,
    .timing = &accuracy_timing,
};
