/* Suite cases in a worker process, one or a timing set: the common header
 * of each record, its scene and engine, then its kind's row (case_kind.h)
 * does the rest — a timed kind in three parts, round-robin over the set. */
#include "case_run.h"

#include "case_common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* Whether the engine has methods of the case's kind (stepping, or pairs). */
static int has_methods(const sb_case *c, const sb_engine *e)
{
    return (c->kind->sphere_sets ? e->pair_method_count : e->method_count) > 0;
}

/* One case of a set, from its scene's loading to its record. */
typedef struct case_slot {
    sb_case_context cx;
    sb_scene scene;
    char scene_name[256];
    char refused[1024];   /* why the scene did not load ("" when it did) */
    void *timed;          /* the kind's state between begin and end */
    int active;           /* still taking timed repeats */
} case_slot;

static void slot_open(case_slot *slot, const sb_case *c, const sb_host *host)
{
    const sb_loaded_engine *le = sb_host_find(host, c->engine);
    slot->cx = (sb_case_context){NULL, host, le ? &le->engine : NULL, c, NULL};
    snprintf(slot->scene_name, sizeof slot->scene_name, "%s", c->kind->sphere_sets ? "sphere_cloud" : c->scene_name);
    if (!c->kind->sphere_sets) {
        if (sb_scene_load(c->scene, &slot->scene, slot->refused, sizeof slot->refused) != 0) {
            if (!slot->refused[0])
                snprintf(slot->refused, sizeof slot->refused, "scene %s did not load", c->scene);
            return;
        }
        slot->cx.scene = &slot->scene;
        snprintf(slot->scene_name, sizeof slot->scene_name, "%s", slot->scene.name);
    }
    const sb_engine *e = slot->cx.engine;
    if (e && has_methods(c, e) && c->kind->timing) {
        slot->timed = c->kind->timing->begin(&slot->cx);
        slot->active = slot->timed != NULL; /* NULL (out of memory): its end says so */
    }
}

/* Writes the slot's record, one line, and frees it. */
static void slot_close(case_slot *slot, FILE *out)
{
    const sb_case *c = slot->cx.c;
    const sb_engine *e = slot->cx.engine;
    sb_json j;
    sb_json_begin(&j, out);
    sb_json_object(&j);
    slot->cx.j = &j;
    header(&j, c, e, slot->scene_name);
    if (slot->refused[0])
        sb_case_status(&j, c->kind->scene_refused, slot->refused);
    else if (!e)
        engine_not_loaded(&j, c);
    else if (!has_methods(c, e))
        skip_engine_without_methods(&j, c);
    else if (c->kind->timing)
        c->kind->timing->end(slot->timed, &slot->cx);
    else
        c->kind->run(&slot->cx);
    sb_json_end_object(&j);
    fputc('\n', out);
    fflush(out);
    if (slot->cx.scene)
        sb_scene_free(&slot->scene);
}

int sb_run_case_set(const sb_case *const *cases, size_t count, const sb_host *host, FILE *out)
{
    case_slot *slots = calloc(count ? count : 1, sizeof *slots);
    if (!slots)
        return -1;
    for (size_t i = 0; i < count; ++i)
        slot_open(&slots[i], cases[i], host);
    /* Round-robin: repeat r of every case before repeat r + 1 of any,
     * forwards in even rounds and backwards in odd ones (A B, B A, ...),
     * so a drift of the machine that is steady over a round falls on
     * neighbours alike -- such as a case and its baseline twin, which the
     * suite puts side by side. */
    for (int any = 1, round = 0; any; ++round) {
        any = 0;
        for (size_t n = 0; n < count; ++n) {
            const size_t i = round % 2 ? count - 1 - n : n;
            if (slots[i].active) {
                slots[i].active = cases[i]->kind->timing->repeat(slots[i].timed);
                any |= slots[i].active;
            }
        }
    }
    for (size_t i = 0; i < count; ++i)
        slot_close(&slots[i], out);
    free(slots);
    return 0;
}

int sb_run_case(const sb_case *c, const sb_host *host, FILE *out)
{
    return sb_run_case_set(&c, 1, host, out);
}

int sb_case_same_timing_set(const sb_case *a, const sb_case *b)
{
    return a->kind == b->kind && a->kind->timing && a->group == b->group && strcmp(a->scene, b->scene) == 0 &&
           a->dt == b->dt && a->n == b->n && a->dim == b->dim;
}
