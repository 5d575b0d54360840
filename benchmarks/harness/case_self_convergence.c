/* The self_convergence kind: for a scene without a reference (a stack, a
 * pile), each dt's distance to the same engine's run at dt/2 and the
 * order fitted to those distances (convergence.h). It says whether an
 * engine converges at all on a contact scene, and how fast; the
 * closed-form scenes say whether it converges to the right answer. */
#include "case_common.h"

#include <stdio.h>
#include <string.h>

#include "convergence.h"

static void self_convergence_id(const sb_case *c, char *out, size_t size)
{
    snprintf(out, size, "self_convergence|%s|%s|%s|%lldx%d|%.17g", c->scene_name, c->engine, c->method,
             c->base_steps, c->levels, c->horizon);
}

static void run_self_convergence(const sb_case_context *cx)
{
    sb_json *j = cx->j;
    const sb_case *c = cx->c;
    char err[1024];
    sb_sweep sw;
    const int rc = sb_self_convergence_sweep(cx->engine, c->method, cx->scene, c->base_steps, (size_t)c->levels,
                                             c->horizon, &sw, err, sizeof err);
    if (rc != 0) {
        sb_case_status(j, rc > 0 ? "skipped" : "failed", err);
        return;
    }
    sb_case_status(j, "ok", "");
    sb_json_key(j, "horizon");
    sb_json_number(j, c->horizon > 0.0 ? c->horizon : cx->scene->duration);
    sb_sweep_write_json(j, &sw); /* max_pos[k]: the distance from dt[k]'s run to dt[k]/2's */
    sb_sweep_write_wall_ns(j, &sw);
}

const sb_case_kind sb_case_kind_self_convergence = {
    .name = "self_convergence",
    .sweep = SB_CASE_SWEEP_NONE,
    .default_repeats = 1,
    .scene_refused = "failed",
    .id = self_convergence_id,
    .run = run_self_convergence,
};
