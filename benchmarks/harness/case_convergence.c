/* The convergence kind: a dt sweep halving from duration / base_steps and
 * the order fitted to its errors (convergence.h). */
#include "case_common.h"

#include <stdio.h>
#include <string.h>

#include "convergence.h"

static void convergence_id(const sb_case *c, char *out, size_t size)
{
    snprintf(out, size, "convergence|%s|%s|%s|%lldx%d", c->scene_name, c->engine, c->method, c->base_steps, c->levels);
}

static void run_convergence(const sb_case_context *cx)
{
    sb_json *j = cx->j;
    const sb_case *c = cx->c;
    char err[1024];
    sb_sweep sw;
    if (sb_convergence_sweep(cx->engine, c->method, cx->scene, c->base_steps, (size_t)c->levels, &sw, err,
                             sizeof err) != 0) {
        sb_case_status(j, strstr(err, "cannot express") ? "skipped" : "failed", err);
        return;
    }
    const sb_method *m = sb_engine_find_method(cx->engine, c->method);
    sb_case_status(j, "ok", "");
    sb_json_key(j, "theoretical_order");
    sb_json_integer(j, m ? m->order : 0);
    sb_sweep_write_json(j, &sw);
    sb_sweep_write_wall_ns(j, &sw);
}

const sb_case_kind sb_case_kind_convergence = {
    .name = "convergence",
    .sweep = SB_CASE_SWEEP_NONE,
    .default_repeats = 1,
    .scene_refused = "failed",
    .id = convergence_id,
    .run = run_convergence,
};
