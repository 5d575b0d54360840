/* stepbench mesh-query A B — do two triangle meshes intersect, and which
 * triangle pairs do. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "json_writer.h"
#include "mesh_io.h"

static const char help[] =
    "usage: stepbench mesh-query A B [--engine core] [--method tree|brute]\n"
    "                            [--translate X,Y,Z] [--rotate-z DEGREES]\n"
    "\n"
    "A and B are OBJ files or generated meshes: uv_sphere:radius=1,slices=32,stacks=16,\n"
    "torus:major=1,minor=0.25,n=48,m=24, blob:radius=1,noise=0.2,seed=1 (parameters\n"
    "optional). B is rotated about z, then translated. Prints as JSON whether they\n"
    "intersect and every intersecting triangle pair (index in A, index in B),\n"
    "sorted, with build and query times. Triangles intersect when they share a\n"
    "point; `tree` finds candidates with the sphere tree (tree against tree) and\n"
    "tests them exactly, `brute` tests every pair. Only the core answers mesh\n"
    "queries so far.\n";

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000ull + (uint64_t)ts.tv_nsec;
}

int sb_cmd_mesh_query(int argc, char **argv)
{
    const char *spec_a = NULL, *spec_b = NULL, *engine = "core", *method = "tree";
    double translate[3] = {0, 0, 0}, rotate = 0.0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(help, stdout);
            return SB_EXIT_OK;
        }
        if (a[0] == '-' && a[1] == '-') {
            if (strcmp(a, "--engine") && strcmp(a, "--method") && strcmp(a, "--translate") && strcmp(a, "--rotate-z"))
                return sb_cli_usage("mesh-query", "unknown option %s", a);
            if (i + 1 >= argc)
                return sb_cli_usage("mesh-query", "%s needs a value", a);
            const char *v = argv[++i];
            if (strcmp(a, "--engine") == 0) {
                engine = v;
            } else if (strcmp(a, "--method") == 0) {
                method = v;
            } else if (strcmp(a, "--translate") == 0) {
                char *end = NULL;
                for (int k = 0; k < 3; ++k) {
                    translate[k] = strtod(k == 0 ? v : end + 1, &end);
                    if (!isfinite(translate[k]) || (k < 2 && *end != ',') || (k == 2 && *end != '\0'))
                        return sb_cli_usage("mesh-query", "--translate: expected X,Y,Z, got \"%s\"", v);
                }
            } else {
                char *end = NULL;
                rotate = strtod(v, &end);
                if (!*v || *end || !isfinite(rotate))
                    return sb_cli_usage("mesh-query", "--rotate-z: expected degrees, got \"%s\"", v);
            }
            continue;
        }
        if (!spec_a)
            spec_a = a;
        else if (!spec_b)
            spec_b = a;
        else
            return sb_cli_usage("mesh-query", "unexpected argument \"%s\"", a);
    }
    if (!spec_a || !spec_b)
        return sb_cli_usage("mesh-query", "needs two meshes A and B");
    if (strcmp(engine, "core") != 0)
        return sb_cli_fail("engine %s answers no mesh queries (only core does so far)", engine);
    const int tree = strcmp(method, "tree") == 0;
    if (!tree && strcmp(method, "brute") != 0)
        return sb_cli_usage("mesh-query", "--method: expected tree or brute, got \"%s\"", method);
    char err[512];
    sb_mesh a, b;
    if (sb_mesh_from_spec(spec_a, &a, err, sizeof err) != 0)
        return sb_cli_fail("%s", err);
    if (sb_mesh_from_spec(spec_b, &b, err, sizeof err) != 0) {
        sb_mesh_free(&a);
        return sb_cli_fail("%s", err);
    }
    sb_mesh_transform(&b, rotate * 3.14159265358979323846 / 180.0, translate);
    sb_pair_list pairs = {0};
    sb_mesh_tree ta, tb;
    double candidates = (double)a.triangle_count * (double)b.triangle_count;
    int rc = 0;
    const uint64_t t0 = now_ns();
    if (tree)
        rc = sb_mesh_tree_build(&ta, &a) || sb_mesh_tree_build(&tb, &b);
    const uint64_t t1 = now_ns();
    if (rc == 0)
        rc = tree ? sb_mesh_intersections(&ta, &tb, &pairs, &candidates) : sb_mesh_intersections_brute(&a, &b, &pairs);
    const uint64_t t2 = now_ns();
    if (tree) {
        sb_mesh_tree_free(&ta);
        sb_mesh_tree_free(&tb);
    }
    if (rc != 0) {
        sb_pair_list_free(&pairs);
        sb_mesh_free(&a), sb_mesh_free(&b);
        return sb_cli_fail("out of memory in the mesh query");
    }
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
    sb_json_key(&j, "exact_tests");
    sb_json_number(&j, candidates);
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
    return SB_EXIT_OK;
}
