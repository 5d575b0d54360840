/* stepbench list engines|methods|scenes [--json] */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "dir_list.h"
#include "json_writer.h"
#include "stepbench/body_reference.h"
#include "stepbench/reference.h"
#include "stepbench/scene_load.h"

static const char *precision_name(sb_precision p) { return p == SB_PRECISION_FLOAT ? "float" : "double"; }

static void json_capabilities(sb_json *j, uint64_t caps)
{
    sb_json_array(j);
    for (unsigned b = 0; b < SB_CAP_COUNT; ++b)
        if (caps & (1ull << b))
            sb_json_string(j, sb_capability_name(b));
    sb_json_end_array(j);
}

static void print_capabilities(uint64_t caps)
{
    int first = 1;
    for (unsigned b = 0; b < SB_CAP_COUNT; ++b) {
        if (caps & (1ull << b)) {
            printf("%s%s", first ? "" : ",", sb_capability_name(b));
            first = 0;
        }
    }
}

static void json_methods(sb_json *j, const sb_engine *e)
{
    sb_json_array(j);
    for (uint32_t m = 0; m < e->method_count; ++m) {
        sb_json_object(j);
        sb_json_key(j, "name");
        sb_json_string(j, e->methods[m].name);
        sb_json_key(j, "description");
        sb_json_string(j, e->methods[m].description);
        sb_json_key(j, "order");
        sb_json_integer(j, e->methods[m].order);
        sb_json_key(j, "capabilities");
        json_capabilities(j, e->methods[m].capabilities);
        sb_json_end_object(j);
    }
    sb_json_end_array(j);
}

static int list_engines(const sb_host *host, int json)
{
    if (json) {
        sb_json j;
        sb_json_begin(&j, stdout);
        sb_json_object(&j);
        sb_json_key(&j, "engines");
        sb_json_array(&j);
        for (size_t i = 0; i < host->count; ++i) {
            const sb_loaded_engine *le = &host->engines[i];
            if (!le->ok)
                continue;
            const sb_engine *e = &le->engine;
            sb_json_object(&j);
            sb_json_key(&j, "name");
            sb_json_string(&j, e->name);
            sb_json_key(&j, "version");
            sb_json_string(&j, e->version);
            sb_json_key(&j, "precision");
            sb_json_string(&j, precision_name(e->precision));
            sb_json_key(&j, "abi");
            sb_json_array(&j);
            sb_json_integer(&j, e->abi_major);
            sb_json_integer(&j, e->abi_minor);
            sb_json_end_array(&j);
            sb_json_key(&j, "dimensions");
            sb_json_array(&j);
            if (e->capabilities & SB_CAP_DIM2)
                sb_json_integer(&j, 2);
            if (e->capabilities & SB_CAP_DIM3)
                sb_json_integer(&j, 3);
            sb_json_end_array(&j);
            sb_json_key(&j, "capabilities");
            json_capabilities(&j, e->capabilities);
            sb_json_key(&j, "methods");
            json_methods(&j, e);
            sb_json_key(&j, "pair_methods");
            sb_json_array(&j);
            for (uint32_t m = 0; e->pairs && m < e->pair_method_count; ++m)
                sb_json_string(&j, e->pair_methods[m].name);
            sb_json_end_array(&j);
            sb_json_key(&j, "path");
            sb_json_string(&j, le->path);
            sb_json_end_object(&j);
        }
        sb_json_end_array(&j);
        sb_json_key(&j, "broken");
        sb_json_array(&j);
        for (size_t i = 0; i < host->count; ++i) {
            if (host->engines[i].ok)
                continue;
            sb_json_object(&j);
            sb_json_key(&j, "path");
            sb_json_string(&j, host->engines[i].path);
            sb_json_key(&j, "error");
            sb_json_string(&j, host->engines[i].error);
            sb_json_end_object(&j);
        }
        sb_json_end_array(&j);
        sb_json_end_object(&j);
        fputc('\n', stdout);
        return SB_EXIT_OK;
    }
    printf("%-10s %-12s %-9s %-5s %s\n", "engine", "version", "precision", "dims", "capabilities");
    for (size_t i = 0; i < host->count; ++i) {
        const sb_loaded_engine *le = &host->engines[i];
        if (!le->ok)
            continue;
        const sb_engine *e = &le->engine;
        printf("%-10s %-12s %-9s %-5s ", e->name, e->version, precision_name(e->precision),
               (e->capabilities & SB_CAP_DIM2) && (e->capabilities & SB_CAP_DIM3) ? "2,3"
               : (e->capabilities & SB_CAP_DIM2)                                 ? "2"
                                                                                 : "3");
        print_capabilities(e->capabilities);
        putchar('\n');
    }
    for (size_t i = 0; i < host->count; ++i)
        if (!host->engines[i].ok)
            fprintf(stderr, "stepbench: %s\n", host->engines[i].error);
    return SB_EXIT_OK;
}

static int list_methods(const sb_host *host, const char *only, int json)
{
    if (only && !sb_cli_engine(host, only))
        return SB_EXIT_FAIL;
    sb_json j;
    if (json) {
        sb_json_begin(&j, stdout);
        sb_json_object(&j);
    } else {
        printf("%-10s %-20s %-5s %s\n", "engine", "method", "order", "description");
    }
    for (size_t i = 0; i < host->count; ++i) {
        const sb_engine *e = &host->engines[i].engine;
        if (!host->engines[i].ok || (only && strcmp(only, e->name) != 0))
            continue;
        if (json) {
            sb_json_key(&j, e->name);
            json_methods(&j, e);
            continue;
        }
        for (uint32_t m = 0; m < e->method_count; ++m)
            printf("%-10s %-20s %-5d %s\n", e->name, e->methods[m].name, e->methods[m].order,
                   e->methods[m].description);
        for (uint32_t m = 0; e->pairs && m < e->pair_method_count; ++m)
            printf("%-10s %-20s %-5s pair query: %s\n", e->name, e->pair_methods[m].name, "-",
                   e->pair_methods[m].description);
    }
    if (json) {
        sb_json_end_object(&j);
        fputc('\n', stdout);
    }
    return SB_EXIT_OK;
}

static int list_scenes(const char *dir, int json)
{
    sb_names files;
    if (sb_list_files(dir, ".json", &files) != 0)
        return sb_cli_fail("%s: cannot open the scene directory", dir);
    sb_json j;
    if (json) {
        sb_json_begin(&j, stdout);
        sb_json_array(&j);
    } else {
        printf("%-20s %-4s %-16s %-14s %s\n", "scene", "dim", "particles/bodies", "springs/joints", "reference");
    }
    int status = SB_EXIT_OK;
    for (size_t i = 0; i < files.count; ++i) {
        char path[1024], err[512];
        snprintf(path, sizeof path, "%s/%s", dir, files.names[i]);
        sb_scene s;
        if (sb_scene_load(path, &s, err, sizeof err) != 0) {
            fprintf(stderr, "stepbench: %s\n", err);
            status = SB_EXIT_FAIL;
            continue;
        }
        sb_reference ref;
        sb_reference_detect(&s, &ref, NULL, 0);
        sb_body_reference body_ref;
        sb_body_reference_detect(&s, s.duration, &body_ref, NULL, 0);
        const char *reference = s.body_count ? sb_body_reference_describe(&body_ref) : sb_reference_describe(&ref);
        if (json) {
            sb_json_object(&j);
            sb_json_key(&j, "name");
            sb_json_string(&j, s.name);
            sb_json_key(&j, "path");
            sb_json_string(&j, path);
            sb_json_key(&j, "dim");
            sb_json_integer(&j, s.dim);
            sb_json_key(&j, "particles");
            sb_json_integer(&j, (long long)s.particle_count);
            sb_json_key(&j, "springs");
            sb_json_integer(&j, (long long)s.spring_count);
            sb_json_key(&j, "bodies");
            sb_json_integer(&j, (long long)s.body_count);
            sb_json_key(&j, "joints");
            sb_json_integer(&j, (long long)s.joint_count);
            sb_json_key(&j, "reference");
            sb_json_string(&j, reference);
            sb_json_end_object(&j);
        } else {
            printf("%-20s %-4d %-16zu %-14zu %s\n", s.name, s.dim, s.particle_count + s.body_count,
                   s.spring_count + s.joint_count, reference);
        }
        sb_body_reference_free(&body_ref);
        sb_scene_free(&s);
    }
    sb_names_free(&files);
    if (json) {
        sb_json_end_array(&j);
        fputc('\n', stdout);
    }
    return status;
}

int sb_cmd_list(int argc, char **argv)
{
    const char *what = NULL, *engine = NULL, *dir = NULL;
    int json = 0;
    sb_cli_plugins plugins = {0};
    const sb_cli_opt opts[] = {
        {.name = "engines|methods|scenes", .kind = SB_CLI_STRING, .dest = &what,
         .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED, .missing = "say what to list: engines, methods or scenes"},
        {.name = "--json", .kind = SB_CLI_FLAG, .dest = &json, .help = "machine-readable output"},
        {.name = "--engine", .kind = SB_CLI_STRING, .dest = &engine, .value = "E",
         .help = "methods: of this engine only"},
        {.name = "--dir", .kind = SB_CLI_STRING, .dest = &dir, .value = "DIR",
         .help = "scenes: the scenes in DIR instead of the shipped ones"},
        SB_CLI_PLUGIN_OPTIONS(&plugins),
        {0}};
    const sb_cli_command command = {
        "list",
        "  engines   each loaded engine: version, precision, dimensions, capabilities;\n"
        "            plugins that failed to load are listed with the reason\n"
        "  methods   each engine's methods with what they map to\n"
        "  scenes    the shipped scenes and their references\n",
        opts, NULL};
    const int parsed = sb_cli_parse(&command, argc, argv);
    if (parsed != SB_CLI_RUN)
        return parsed;
    if (strcmp(what, "scenes") == 0)
        return list_scenes(dir ? dir : sb_cli_scenes_dir(), json);
    if (strcmp(what, "engines") != 0 && strcmp(what, "methods") != 0)
        return sb_cli_usage("list", "cannot list \"%s\"; expected engines, methods or scenes", what);
    sb_host host = {0};
    sb_cli_load_plugins(&plugins, &host);
    const int rc = strcmp(what, "engines") == 0 ? list_engines(&host, json)
                                                : list_methods(&host, engine, json);
    sb_host_close(&host);
    return rc;
}
