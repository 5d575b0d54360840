/* stepbench mesh-query A B — do two triangle meshes intersect, and which
 * triangle pairs do. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "json_writer.h"
#include "mesh_io.h"

/* --translate X,Y,Z */
static int parse_translation(const char *value, void *dest, char *message, size_t message_size)
{
    (void)message, (void)message_size;
    double *t = dest;
    char *end = NULL;
    for (int k = 0; k < 3; ++k) {
        t[k] = strtod(k == 0 ? value : end + 1, &end);
        if (!isfinite(t[k]) || (k < 2 && *end != ',') || (k == 2 && *end != '\0'))
            return -1;
    }
    return 0;
}

int sb_cmd_mesh_query(int argc, char **argv)
{
    const char *spec_a = NULL, *spec_b = NULL, *engine = "core", *method = NULL;
    sb_cli_plugins plugins = {0};
    double translate[3] = {0, 0, 0}, rotate = 0.0;
    const char *two_meshes = "needs two meshes A and B";
    const sb_cli_opt opts[] = {
        {.name = "A", .kind = SB_CLI_STRING, .dest = &spec_a, .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED,
         .missing = two_meshes},
        {.name = "B", .kind = SB_CLI_STRING, .dest = &spec_b, .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED,
         .missing = two_meshes},
        {.name = "--engine", .kind = SB_CLI_STRING, .dest = &engine, .value = "E", .help = "default core"},
        {.name = "--method", .kind = SB_CLI_STRING, .dest = &method, .value = "M",
         .help = "default: the engine's first mesh method (core: tree, brute)"},
        {.name = "--translate", .kind = SB_CLI_CUSTOM, .dest = translate, .value = "X,Y,Z",
         .parse = parse_translation, .expected = "X,Y,Z", .help = "move B by this, in metres (after the rotation)"},
        {.name = "--rotate-z", .kind = SB_CLI_NUMBER, .dest = &rotate, .value = "DEGREES", .expected = "degrees",
         .help = "rotate B about the z axis"},
        SB_CLI_PLUGIN_OPTIONS(&plugins),
        {0}};
    const sb_cli_command command = {
        "mesh-query",
        "A and B are OBJ files or generated meshes: uv_sphere:radius=1,slices=32,stacks=16,\n"
        "torus:major=1,minor=0.25,n=48,m=24, blob:radius=1,noise=0.2,seed=1 (parameters\n"
        "optional). B is rotated about z, then translated. Prints as JSON whether they\n"
        "intersect and every intersecting triangle pair (index in A, index in B),\n"
        "sorted, with build and query times. Triangles intersect when they share a\n"
        "point; `tree` finds candidates with the sphere tree (tree against tree) and\n"
        "tests them exactly, `brute` tests every pair (the core's methods). Other\n"
        "engines report the pairs their own mesh collision finds (see stepbench\n"
        "list methods).\n",
        opts, NULL};
    const int parsed = sb_cli_parse(&command, argc, argv);
    if (parsed != SB_CLI_RUN)
        return parsed;
    char err[512];
    sb_host host = {0};
    sb_cli_load_plugins(&plugins, &host);
    const sb_loaded_engine *le = sb_cli_engine(&host, engine);
    if (!le) {
        sb_host_close(&host);
        return SB_EXIT_FAIL;
    }
    if (!le->engine.mesh_pairs || le->engine.mesh_method_count == 0) {
        sb_host_close(&host);
        return sb_cli_fail("engine %s answers no mesh queries", engine);
    }
    if (!method)
        method = le->engine.mesh_methods[0].name;
    sb_mesh a, b;
    if (sb_mesh_from_spec(spec_a, &a, err, sizeof err) != 0) {
        sb_host_close(&host);
        return sb_cli_fail("%s", err);
    }
    if (sb_mesh_from_spec(spec_b, &b, err, sizeof err) != 0) {
        sb_mesh_free(&a);
        sb_host_close(&host);
        return sb_cli_fail("%s", err);
    }
    sb_mesh_transform(&b, rotate * 3.14159265358979323846 / 180.0, translate);
    const sb_mesh_view va = {a.vertex_count, a.triangle_count, a.vertices, a.triangles};
    const sb_mesh_view vb = {b.vertex_count, b.triangle_count, b.vertices, b.triangles};
    sb_pair_output out = sb_host_pair_output();
    const sb_status st = le->engine.mesh_pairs(method, &va, &vb, &out, err, sizeof err);
    if (st != SB_OK) {
        free(out.pairs);
        sb_mesh_free(&a), sb_mesh_free(&b);
        sb_host_close(&host);
        return sb_cli_fail("%s", err);
    }
    sb_pair_list pairs = {out.pairs, out.count, out.capacity};
    const uint64_t t0 = 0, t1 = out.build_ns, t2 = out.build_ns + out.query_ns;
    sb_pair_list_sort(&pairs);
    sb_json j;
    sb_json_begin(&j, stdout);
    sb_json_object(&j);
    sb_json_key(&j, "engine");
    sb_json_string(&j, engine);
    sb_json_key(&j, "method");
    sb_json_string(&j, method);
    sb_json_key(&j, "triangles");
    sb_json_array(&j);
    sb_json_integer(&j, (long long)a.triangle_count);
    sb_json_integer(&j, (long long)b.triangle_count);
    sb_json_end_array(&j);
    sb_json_key(&j, "intersect");
    sb_json_bool(&j, pairs.count > 0);
    sb_json_key(&j, "build_ns");
    sb_json_integer(&j, (long long)(t1 - t0));
    sb_json_key(&j, "query_ns");
    sb_json_integer(&j, (long long)(t2 - t1));
    sb_json_key(&j, "counters");
    sb_json_object(&j);
    for (size_t c = 0; c < out.counter_count && c < 8; ++c) {
        sb_json_key(&j, out.counters[c].name);
        sb_json_number(&j, out.counters[c].value);
    }
    sb_json_end_object(&j);
    sb_json_key(&j, "count");
    sb_json_integer(&j, (long long)pairs.count);
    sb_json_key(&j, "pairs");
    sb_json_array(&j);
    for (size_t k = 0; k < pairs.count; ++k) {
        if (k % 16 == 0)
            sb_json_newline(&j);
        sb_json_array(&j);
        sb_json_integer(&j, pairs.pairs[2 * k]);
        sb_json_integer(&j, pairs.pairs[2 * k + 1]);
        sb_json_end_array(&j);
    }
    sb_json_end_array(&j);
    sb_json_end_object(&j);
    fputc('\n', stdout);
    sb_pair_list_free(&pairs);
    sb_mesh_free(&a), sb_mesh_free(&b);
    sb_host_close(&host);
    return SB_EXIT_OK;
}
