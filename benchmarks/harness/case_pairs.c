/* The pairs kind: build and query time of an engine's pair method on a
 * uniform sphere cloud of n spheres, every repeat's and their medians. */
#include "case_common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/scene_load.h"

static void pairs_id(const sb_case *c, char *out, size_t size)
{
    snprintf(out, size, "pairs|%dd|%s|%s|n=%lld", c->dim, c->engine, c->method, c->n);
}

/* What a pairs case keeps between its warm-up, its timed repeats and its
 * record (case_kind.h, sb_case_timing). */
typedef struct pairs_state {
    const sb_case *c;
    const sb_engine *e;
    double *centers, *radii;
    sb_pair_output po;
    sb_status st;       /* of the last query; anything but SB_OK ends the case */
    char err[1024];
    int inner;          /* queries per repeat */
    sb_case_times build, query;
} pairs_state;

static sb_status query_once(pairs_state *p, uint64_t *build_ns, uint64_t *query_ns)
{
    p->po.count = 0;
    p->st = p->e->pairs(p->c->method, (size_t)p->c->n, p->c->dim, p->centers, p->radii, &p->po, p->err, sizeof p->err);
    *build_ns += p->po.build_ns;
    *query_ns += p->po.query_ns;
    return p->st;
}

static void *pairs_begin(const sb_case_context *cx)
{
    const sb_case *c = cx->c;
    pairs_state *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->c = c;
    p->e = cx->engine;
    p->po = sb_host_pair_output();
    p->st = SB_ERR_INTERNAL;
    char json[256];
    snprintf(json, sizeof json,
             "{\"dim\": %d, \"duration\": 1, \"generator\": \"sphere_cloud\", \"params\": {\"n\": %lld}}", c->dim, c->n);
    sb_scene s;
    if (!p->e->pairs) {
        snprintf(p->err, sizeof p->err, "engine %s answers no pair queries", c->engine);
        return p;
    }
    if (sb_scene_parse(json, strlen(json), "pairs", &s, p->err, sizeof p->err) != 0)
        return p;
    p->centers = malloc(sizeof(double) * (size_t)c->n * (size_t)c->dim);
    p->radii = malloc(sizeof(double) * (size_t)c->n);
    if (!p->centers || !p->radii || sb_case_times_init(&p->build, c->repeats) || sb_case_times_init(&p->query, c->repeats)) {
        snprintf(p->err, sizeof p->err, "out of memory for %lld spheres", c->n);
        sb_scene_free(&s);
        return p;
    }
    for (long long i = 0; i < c->n; ++i) {
        for (int d = 0; d < c->dim; ++d)
            p->centers[i * c->dim + d] = s.particles[i].x[d];
        p->radii[i] = s.particles[i].radius;
    }
    sb_scene_free(&s);
    uint64_t build = 0, query = 0;
    if (query_once(p, &build, &query) == SB_OK)
        p->inner = sb_case_inner_runs(build + query);
    return p;
}

static int pairs_repeat(void *state)
{
    pairs_state *p = state;
    if (p->st != SB_OK || p->query.count >= p->c->repeats)
        return 0;
    uint64_t build = 0, query = 0;
    for (int k = 0; k < p->inner; ++k)
        if (query_once(p, &build, &query) != SB_OK)
            return 0;
    sb_case_times_add(&p->build, build, p->inner);
    sb_case_times_add(&p->query, query, p->inner);
    return p->query.count < p->c->repeats;
}

static void pairs_end(void *state, const sb_case_context *cx)
{
    pairs_state *p = state;
    sb_json *j = cx->j;
    sb_json_key(j, "n");
    sb_json_integer(j, cx->c->n);
    sb_json_key(j, "dim");
    sb_json_integer(j, cx->c->dim);
    if (!p) {
        sb_case_status(j, "failed", "out of memory");
        return;
    }
    if (p->st != SB_OK) {
        sb_case_status(j, p->st == SB_ERR_UNSUPPORTED ? "skipped" : "failed", p->err);
    } else {
        sb_case_status(j, "ok", "");
        sb_case_times_write(j, "build_ns", &p->build);
        sb_case_times_write(j, "query_ns", &p->query);
        sb_json_key(j, "pairs");
        sb_json_integer(j, (long long)p->po.count);
        sb_json_key(j, "repeats");
        sb_json_integer(j, p->query.count);
        sb_json_key(j, "inner_runs");
        sb_json_integer(j, p->inner);
    }
    free(p->centers), free(p->radii), free(p->po.pairs);
    sb_case_times_free(&p->build), sb_case_times_free(&p->query);
    free(p);
}

static const sb_case_timing pairs_timing = {pairs_begin, pairs_repeat, pairs_end};

const sb_case_kind sb_case_kind_pairs = {
    .name = "pairs",
    .sweep = SB_CASE_SWEEP_NONE,
    .sphere_sets = 1,
    .default_repeats = 3,
    .scene_refused = "failed",
    .id = pairs_id,
    .timing = &pairs_timing,
};
