/* One suite case in a worker process: the common header of its record,
 * its scene and engine, then its kind's row (case_kind.h) does the rest. */
#include "case_run.h"

#include "case_common.h"

#include <stdio.h>
#include "stepbench/scene_load.h"

static void header(sb_json *j, const sb_case *c, const sb_engine *e, const char *scene_name)
{
    sb_json_key(j, "case");
    sb_json_string(j, c->id);
    sb_json_key(j, "kind");
    sb_json_string(j, c->kind->name);
    sb_json_key(j, "scene");
    sb_json_string(j, scene_name);
    sb_json_key(j, "engine");
    sb_json_string(j, c->engine);
    sb_json_key(j, "engine_version");
    sb_json_string(j, e ? e->version : "");
    sb_json_key(j, "precision");
    sb_json_string(j, e && e->precision == SB_PRECISION_FLOAT ? "float" : "double");
    sb_json_key(j, "method");
    sb_json_string(j, c->method);
    if (c->option_count) {
        sb_json_key(j, "options");
        sb_json_object(j);
        for (size_t i = 0; i < c->option_count; ++i) {
            sb_json_key(j, c->option_name[i]);
            sb_json_string(j, c->option_value[i]);
        }
        sb_json_end_object(j);
    }
}

/* The suite named an adapter this machine did not build (suite.c keeps
 * such cases): a skip with the reason. */
static void engine_not_loaded(sb_json *j, const sb_case *c)
{
    char reason[200];
    snprintf(reason, sizeof reason,
             "engine %s is not loaded: this machine did not build its adapter (see the configure output)", c->engine);
    sb_case_status(j, "skipped", reason);
}

/* A suite's ["*"] for an engine with no methods of the kind (FCL steps
 * nothing) is one case, recorded as skipped with the reason. */
static void skip_engine_without_methods(sb_json *j, const sb_case *c)
{
    char reason[160];
    if (c->kind->sphere_sets)
        snprintf(reason, sizeof reason, "engine %s answers no pair queries", c->engine);
    else
        snprintf(reason, sizeof reason, "engine %s has no stepping methods: it answers collision queries only",
                 c->engine);
    sb_case_status(j, "skipped", reason);
}

int sb_run_case(const sb_case *c, const sb_host *host, FILE *out)
{
    sb_json j;
    sb_json_begin(&j, out);
    sb_json_object(&j);
    const sb_loaded_engine *le = sb_host_find(host, c->engine);
    const sb_engine *e = le ? &le->engine : NULL;
    sb_case_context cx = {&j, host, e, c, NULL};
    sb_scene s;
    char err[1024] = "";
    if (c->kind->sphere_sets) {
        header(&j, c, e, "sphere_cloud");
    } else if (sb_scene_load(c->scene, &s, err, sizeof err) != 0) {
        header(&j, c, e, c->scene_name);
        sb_case_status(&j, c->kind->scene_refused, err);
        sb_json_end_object(&j);
        return 0;
    } else {
        header(&j, c, e, s.name);
        cx.scene = &s;
    }
    if (!e)
        engine_not_loaded(&j, c);
    else if ((c->kind->sphere_sets ? e->pair_method_count : e->method_count) == 0)
        skip_engine_without_methods(&j, c);
    else
        c->kind->run(&cx);
    if (cx.scene)
        sb_scene_free(&s);
    sb_json_end_object(&j);
    return 0;
}
