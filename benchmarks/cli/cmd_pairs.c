/* stepbench pairs SCENE — the exact overlapping pairs of a sphere set. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "cli.h"
#include "json_writer.h"
#include "stepbench/scene_load.h"

static int compare_pairs(const void *a, const void *b)
{
    const uint32_t *p = a, *q = b;
    if (p[0] != q[0])
        return p[0] < q[0] ? -1 : 1;
    return p[1] < q[1] ? -1 : (p[1] > q[1] ? 1 : 0);
}

static int compare_u64(const void *a, const void *b)
{
    const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static void write_result(FILE *f, const sb_scene *scene, const char *engine, const char *method, long long repeat,
                         const sb_pair_output *o, uint64_t build_ns, uint64_t query_ns, const char *skipped)
{
    sb_json j;
    sb_json_begin(&j, f);
    sb_json_object(&j);
    sb_json_key(&j, "status");
    sb_json_string(&j, skipped ? "skipped" : "ok");
    sb_json_key(&j, "status_detail");
    sb_json_string(&j, skipped ? skipped : "");
    sb_json_key(&j, "n");
    sb_json_integer(&j, (long long)scene->particle_count);
    sb_json_key(&j, "dim");
    sb_json_integer(&j, scene->dim);
    sb_json_key(&j, "engine");
    sb_json_string(&j, engine);
    sb_json_key(&j, "method");
    sb_json_string(&j, method);
    sb_json_key(&j, "repeat");
    sb_json_integer(&j, repeat);
    sb_json_key(&j, "build_ns");
    sb_json_integer(&j, (long long)build_ns);
    sb_json_key(&j, "query_ns");
    sb_json_integer(&j, (long long)query_ns);
    sb_json_key(&j, "count");
    sb_json_integer(&j, (long long)o->count);
    sb_json_key(&j, "counters");
    sb_json_object(&j);
    for (size_t c = 0; c < o->counter_count && c < 8; ++c) {
        sb_json_key(&j, o->counters[c].name);
        sb_json_number(&j, o->counters[c].value);
    }
    sb_json_end_object(&j);
    sb_json_key(&j, "pairs");
    sb_json_array(&j);
    for (size_t k = 0; k < o->count; ++k) {
        if (k % 16 == 0)
            sb_json_newline(&j);
        sb_json_array(&j);
        sb_json_integer(&j, o->pairs[2 * k]);
        sb_json_integer(&j, o->pairs[2 * k + 1]);
        sb_json_end_array(&j);
    }
    sb_json_end_array(&j);
    sb_json_end_object(&j);
    fputc('\n', f);
}

int sb_cmd_pairs(int argc, char **argv)
{
    const char *scene_path = NULL, *engine_name = "core", *method = NULL, *out_path = NULL;
    long long repeat = 1;
    sb_cli_plugins plugins = {0};
    const sb_cli_opt opts[] = {
        {.name = "SCENE", .kind = SB_CLI_STRING, .dest = &scene_path, .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED},
        {.name = "--engine", .kind = SB_CLI_STRING, .dest = &engine_name, .value = "E", .help = "default core"},
        {.name = "--method", .kind = SB_CLI_STRING, .dest = &method, .value = "M",
         .help = "default the engine's first pair method (core: sphere_tree; brute)"},
        {.name = "--repeat", .kind = SB_CLI_INTEGER, .dest = &repeat, .value = "R", .min = 1, .max = 1000000,
         .help = "runs to take the median times over (default 1)"},
        SB_CLI_OUT_OPTION(&out_path),
        SB_CLI_PLUGIN_OPTIONS(&plugins),
        {0}};
    const sb_cli_command command = {
        "pairs",
        "Reads the particles (centres and radii) of SCENE (a file or a generator such\n"
        "as sphere_cloud) and prints, as JSON, every pair i < j, sorted, with\n"
        "|c_i - c_j| < r_i + r_j (touching is not overlapping), found by the engine's\n"
        "pair method, with the build and query times (medians over R runs).\n",
        opts, NULL};
    sb_cli_session session;
    const int started = sb_cli_start(&command, argc, argv, &scene_path, &plugins, &engine_name, &session);
    if (started != SB_CLI_RUN)
        return started;
    char err[1024];
    int rc = SB_EXIT_OK;
    if (rc == SB_EXIT_OK && (!session.engine->engine.pairs || session.engine->engine.pair_method_count == 0))
        rc = sb_cli_fail("engine %s has no pair queries", engine_name);
    if (rc == SB_EXIT_OK && !method)
        method = session.engine->engine.pair_methods[0].name;
    const size_t n = session.scene.particle_count, dim = (size_t)session.scene.dim;
    double *centers = malloc(sizeof(double) * (n * dim + 1)), *radii = malloc(sizeof(double) * (n + 1));
    uint64_t *build = malloc(sizeof(uint64_t) * (size_t)repeat), *query = malloc(sizeof(uint64_t) * (size_t)repeat);
    sb_pair_output out = sb_host_pair_output();
    if (rc == SB_EXIT_OK && (!centers || !radii || !build || !query))
        rc = sb_cli_fail("out of memory for %zu spheres", n);
    for (size_t i = 0; rc == SB_EXIT_OK && i < n; ++i) {
        for (size_t d = 0; d < dim; ++d)
            centers[i * dim + d] = session.scene.particles[i].x[d];
        radii[i] = session.scene.particles[i].radius;
    }
    int skipped = 0;
    for (long long k = 0; rc == SB_EXIT_OK && !skipped && k < repeat; ++k) {
        out.count = 0;
        const sb_status st = session.engine->engine.pairs(method, n, session.scene.dim, centers, radii, &out, err, sizeof err);
        if (st == SB_ERR_UNSUPPORTED) {
            /* a set the method cannot take: a skip with its reason, as in simulate */
            skipped = 1;
            fprintf(stderr, "stepbench: skipped: %s\n", err);
            out.count = 0;
            build[0] = query[0] = 0;
            repeat = 1;
        } else if (st != SB_OK) {
            rc = sb_cli_fail("%s", err);
        } else {
            build[k] = out.build_ns;
            query[k] = out.query_ns;
        }
    }
    if (rc == SB_EXIT_OK) {
        if (out.count) /* a skipped query has no array */
            qsort(out.pairs, out.count, 2 * sizeof(uint32_t), compare_pairs);
        qsort(build, (size_t)repeat, sizeof(uint64_t), compare_u64);
        qsort(query, (size_t)repeat, sizeof(uint64_t), compare_u64);
        const uint64_t b = build[repeat / 2], q = query[repeat / 2];
        if (out_path) {
            sb_atomic_file af;
            if (sb_atomic_open(&af, out_path, err, sizeof err) != 0) {
                rc = sb_cli_fail("%s", err);
            } else {
                write_result(af.f, &session.scene, engine_name, method, repeat, &out, b, q, skipped ? err : NULL);
                if (sb_atomic_commit(&af, err, sizeof err) != 0)
                    rc = sb_cli_fail("%s", err);
            }
        } else {
            write_result(stdout, &session.scene, engine_name, method, repeat, &out, b, q, skipped ? err : NULL);
        }
    }
    free(out.pairs);
    free(centers), free(radii), free(build), free(query);
    sb_cli_close(&session);
    return rc;
}
