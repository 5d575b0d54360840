/* The pairs kind: build and query time of an engine's pair method on a
 * uniform sphere cloud of n spheres, medians over the repeats. */
#include "case_common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/scene_load.h"

static void pairs_id(const sb_case *c, char *out, size_t size)
{
    snprintf(out, size, "pairs|%dd|%s|%s|n=%lld", c->dim, c->engine, c->method, c->n);
}

static void run_pairs(const sb_case_context *cx)
{
    sb_json *j = cx->j;
    const sb_case *c = cx->c;
    const sb_engine *e = cx->engine;
    char err[1024] = "";
    sb_json_key(j, "n");
    sb_json_integer(j, c->n);
    sb_json_key(j, "dim");
    sb_json_integer(j, c->dim);
    char json[256];
    snprintf(json, sizeof json,
             "{\"dim\": %d, \"duration\": 1, \"generator\": \"sphere_cloud\", \"params\": {\"n\": %lld}}", c->dim, c->n);
    sb_scene s;
    if (!e->pairs || sb_scene_parse(json, strlen(json), "pairs", &s, err, sizeof err) != 0) {
        sb_case_status(j, "failed", err);
        return;
    }
    double *centers = malloc(sizeof(double) * (size_t)c->n * (size_t)c->dim), *radii = malloc(sizeof(double) * (size_t)c->n);
    for (long long i = 0; centers && radii && i < c->n; ++i) {
        for (int d = 0; d < c->dim; ++d)
            centers[i * c->dim + d] = s.particles[i].x[d];
        radii[i] = s.particles[i].radius;
    }
    sb_scene_free(&s);
    uint64_t build[1000], query[1000];
    sb_pair_output po = sb_host_pair_output();
    sb_status st = SB_OK;
    for (int r = 0; r < c->repeats && st == SB_OK; ++r) {
        po.count = 0;
        st = e->pairs(c->method, (size_t)c->n, c->dim, centers, radii, &po, err, sizeof err);
        build[r] = po.build_ns;
        query[r] = po.query_ns;
    }
    free(centers), free(radii);
    if (st != SB_OK) {
        sb_case_status(j, st == SB_ERR_UNSUPPORTED ? "skipped" : "failed", err);
    } else {
        sb_case_sort_times(build, (size_t)c->repeats);
        sb_case_sort_times(query, (size_t)c->repeats);
        sb_case_status(j, "ok", "");
        sb_json_key(j, "build_ns");
        sb_json_integer(j, (long long)build[c->repeats / 2]);
        sb_json_key(j, "query_ns");
        sb_json_integer(j, (long long)query[c->repeats / 2]);
        sb_json_key(j, "pairs");
        sb_json_integer(j, (long long)po.count);
        sb_json_key(j, "repeats");
        sb_json_integer(j, c->repeats);
    }
    free(po.pairs);
}

const sb_case_kind sb_case_kind_pairs = {
    .name = "pairs",
    .sweep = SB_CASE_SWEEP_NONE,
    .sphere_sets = 1,
    .default_repeats = 3,
    .scene_refused = "failed",
    .id = pairs_id,
    .run = run_pairs,
};
