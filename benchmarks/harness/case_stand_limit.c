/* The stand_limit kind: the largest dt at which a stack still stands (a
 * stability limit for contact). From dt_max the step is halved until the
 * scene stands at the end of its run (contact_measures.h's judgement:
 * every body within its smallest half extent of its start), then bisected
 * to 1 % between the largest step that stood and the smallest that fell.
 * Standing need not be monotone in dt: the record is the limit that
 * search finds, with the drift on either side of it. */
#include "case_common.h"

#include <stdio.h>
#include <string.h>

#include "simulate.h"

#define STAND_FLOOR_HALVINGS 10 /* dt_max / 1024: below it the case gives up */

typedef struct stand_trial {
    int outcome;         /* 1 stands, 0 falls (or diverged, or a step failed), -1 could not run */
    double dt, drift;
    char why[512];
} stand_trial;

static stand_trial try_dt(const sb_case_context *cx, double dt)
{
    stand_trial t = {-1, sb_case_whole_step(cx->scene->duration, dt), 0.0, ""};
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = t.dt;
    cfg.samples = 2;
    sb_option options[8];
    cfg.option_count = sb_case_options(cx->c, options);
    cfg.options = options;
    sb_run_result r;
    if (sb_simulate(cx->engine, cx->c->method, cx->scene, &cfg, &r, t.why, sizeof t.why) != 0)
        return t;
    if (r.status == SB_RUN_SKIPPED || (r.status == SB_RUN_FAILED && strncmp(r.detail, "step ", 5) != 0)) {
        snprintf(t.why, sizeof t.why, "%s", r.detail);
    } else {
        t.outcome = r.status == SB_RUN_OK && r.has_contact && r.contact.stand.stands;
        t.drift = r.has_contact ? r.contact.stand.drift : -1.0;
        snprintf(t.why, sizeof t.why, "%s", r.status == SB_RUN_OK ? "" : r.detail);
    }
    sb_run_result_free(&r);
    return t;
}

static void write_trial(sb_json *j, const char *dt_key, const char *drift_key, const stand_trial *t)
{
    sb_json_key(j, dt_key);
    sb_json_number(j, t->dt);
    sb_json_key(j, drift_key);
    if (t->drift >= 0.0)
        sb_json_number(j, t->drift);
    else
        sb_json_null(j); /* it diverged or a step failed: no judgement to record */
}

static void run_stand_limit(const sb_case_context *cx)
{
    sb_json *j = cx->j;
    if (!sb_scene_has_body_contacts(cx->scene)) {
        sb_case_status(j, "failed", "the scene has no bodies in contact: nothing stands or falls");
        return;
    }
    stand_trial hi = try_dt(cx, cx->c->dt_max), lo = hi;
    if (hi.outcome < 0) {
        sb_case_status(j, "skipped", hi.why);
        return;
    }
    if (hi.outcome == 1) {
        sb_case_status(j, "ok", "stands at dt_max: the limit is above it");
        sb_json_key(j, "limit_dt");
        sb_json_null(j);
        write_trial(j, "stands_at", "drift", &hi);
        return;
    }
    int runs = 1, halvings = 0;
    for (;;) {
        lo = try_dt(cx, 0.5 * hi.dt);
        ++runs;
        if (lo.outcome != 0 || ++halvings >= STAND_FLOOR_HALVINGS)
            break;
        hi = lo;
    }
    if (lo.outcome != 1) {
        sb_case_status(j, lo.outcome < 0 ? "failed" : "ok", lo.outcome < 0 ? lo.why : "falls at every dt tried");
        sb_json_key(j, "limit_dt");
        sb_json_null(j);
        write_trial(j, "falls_down_to", "drift", &lo);
        return;
    }
    while (hi.dt - lo.dt > 0.01 * lo.dt) {
        const stand_trial mid = try_dt(cx, 0.5 * (lo.dt + hi.dt));
        ++runs;
        if (mid.outcome < 0) {
            sb_case_status(j, "failed", mid.why);
            return;
        }
        if (mid.dt <= lo.dt || mid.dt >= hi.dt)
            break; /* whole steps of the duration: no dt left between them */
        if (mid.outcome)
            lo = mid;
        else
            hi = mid;
    }
    sb_case_status(j, "ok", "");
    write_trial(j, "limit_dt", "drift", &lo);
    write_trial(j, "falls_dt", "falls_drift", &hi);
    sb_json_key(j, "runs");
    sb_json_integer(j, runs);
}

static void stand_limit_id(const sb_case *c, char *out, size_t size)
{
    snprintf(out, size, "stand_limit|%s|%s|%s|max=%.6g", c->scene_name, c->engine, c->method, c->dt_max);
}

const sb_case_kind sb_case_kind_stand_limit = {
    .name = "stand_limit",
    .sweep = SB_CASE_SWEEP_NONE,
    .takes_options = 1,
    .default_repeats = 1,
    .scene_refused = "failed",
    .id = stand_limit_id,
    .run = run_stand_limit,
};
