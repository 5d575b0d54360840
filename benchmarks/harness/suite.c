/* Reading, validating and expanding suite files. */
#define _POSIX_C_SOURCE 200809L
#include "suite.h"

#include "case_kind.h"
#include "stepbench/json_check.h"
#include "stepbench/scene_load.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The project's adapters (STEPBENCH_ADAPTERS, from CMake): a suite may
 * name one this machine did not build. */
static int engine_is_known(const char *name) { return sb_name_in_list(STEPBENCH_ADAPTERS, name); }

/* "accuracy and extreme": the kinds whose groups take a key. */
static void kinds_taking(int options, char *out, size_t size)
{
    const sb_case_kind *taking[16];
    size_t n = 0;
    for (const sb_case_kind *const *k = sb_case_kinds; *k && n < 16; ++k)
        if (options ? (*k)->takes_options : (*k)->takes_shows)
            taking[n++] = *k;
    out[0] = '\0';
    for (size_t i = 0; i < n; ++i) {
        const size_t used = strlen(out);
        snprintf(out + used, size - used, "%s%s", i == 0 ? "" : (i + 1 == n ? " and " : ", "), taking[i]->name);
    }
}

/* Whether `m` steps what a scene holds (content 1: rigid bodies, 0:
 * particles, -1: unknown, anything goes; plugin_host.h). */
static int method_steps_content(const sb_method *m, int content)
{
    return content < 0 || (content ? (m->capabilities & SB_CAP_RIGID_BODIES) != 0 : sb_method_steps_particles(m));
}

static int push_case(sb_suite *s, size_t *cap, const sb_case *k)
{
    for (size_t i = 0; i < s->count; ++i)
        if (strcmp(s->cases[i].id, k->id) == 0)
            return 0; /* the same case twice: once is enough */
    if (s->count == *cap) {
        *cap = *cap ? 2 * *cap : 64;
        sb_case *p = realloc(s->cases, sizeof(sb_case) * *cap);
        if (!p)
            return -1;
        s->cases = p;
    }
    s->cases[s->count++] = *k;
    return 0;
}

/* A positive number at o[key] (or the default when absent and allowed). */
static int positive(const sb_json_check *c, json_t *o, const char *path, const char *key, int required, double def, double *out)
{
    char p[256];
    snprintf(p, sizeof p, "%s.%s", path, key);
    json_t *j = json_object_get(o, key);
    if (!j) {
        if (required)
            return sb_json_fail(c, p, "missing; expected a number > 0");
        *out = def;
        return 0;
    }
    if (!json_is_number(j) || !(json_number_value(j) > 0.0) || !isfinite(json_number_value(j)))
        return json_is_number(j) ? sb_json_fail(c, p, "expected a number > 0, got %g", json_number_value(j))
                                 : sb_json_fail(c, p, "expected a number > 0, got %s", sb_json_type_name(j));
    *out = json_number_value(j);
    return 0;
}

static int integer(const sb_json_check *c, json_t *o, const char *path, const char *key, long long lo, long long hi, long long def,
                   long long *out)
{
    char p[256];
    snprintf(p, sizeof p, "%s.%s", path, key);
    json_t *j = json_object_get(o, key);
    if (!j) {
        *out = def;
        return 0;
    }
    if (!json_is_integer(j) || json_integer_value(j) < lo || json_integer_value(j) > hi)
        return json_is_integer(j) ? sb_json_fail(c, p, "expected an integer in [%lld, %lld], got %lld", lo, hi,
                                         (long long)json_integer_value(j))
                                  : sb_json_fail(c, p, "expected an integer in [%lld, %lld], got %s", lo, hi, sb_json_type_name(j));
    *out = json_integer_value(j);
    return 0;
}

/* A sweep: the dt list of an accuracy group or the k list of a stiffness
 * group, [v, ...] or a geometric {"from", "to", "count"}. */
/* Whether a baseline build's twin engine has the case's method too (an
 * older build may lack a newer method: then it has no twin case). */
static int twin_has_method(const sb_engine *twin, const sb_case *k)
{
    const uint32_t count = k->kind->sphere_sets ? twin->pair_method_count : twin->method_count;
    const sb_method *list = k->kind->sphere_sets ? twin->pair_methods : twin->methods;
    if (count == 0)
        return strcmp(k->method, "none") == 0;
    for (uint32_t m = 0; m < count; ++m)
        if (strcmp(list[m].name, k->method) == 0)
            return 1;
    return 0;
}

/* The cases of one scene, engine and method: one per value of the kind's
 * sweep (dt or k), or one; ids from the kind's row. With a baseline build
 * loaded (`run --baseline`), each case is followed by its twin on
 * ENGINE@base, so the two join one timing set side by side. */
static int push_sweep(const sb_json_check *c, const char *path, const sb_host *host, sb_suite *s, size_t *cap,
                      sb_case *k, const double *values, size_t count)
{
    char twin_name[sizeof k->engine];
    snprintf(twin_name, sizeof twin_name, "%s%s", k->engine, SB_BASELINE_SUFFIX);
    const sb_loaded_engine *twin = strstr(k->engine, SB_BASELINE_SUFFIX) ? NULL : sb_host_find(host, twin_name);
    const int with_twin = twin && twin_has_method(&twin->engine, k);
    const size_t cases = k->kind->sweep == SB_CASE_SWEEP_NONE ? 1 : count;
    for (size_t d = 0; d < cases; ++d) {
        if (k->kind->sweep == SB_CASE_SWEEP_DT)
            k->dt = values[d];
        else if (k->kind->sweep == SB_CASE_SWEEP_K)
            k->stiffness = values[d];
        k->kind->id(k, k->id, sizeof k->id);
        if (push_case(s, cap, k))
            return sb_json_fail(c, path, "out of memory");
        if (with_twin) {
            sb_case t = *k;
            snprintf(t.engine, sizeof t.engine, "%s", twin_name);
            t.kind->id(&t, t.id, sizeof t.id);
            if (push_case(s, cap, &t))
                return sb_json_fail(c, path, "out of memory");
        }
    }
    return 0;
}

static int sweep_list(const sb_json_check *c, json_t *g, const char *path, const char *key, double *dts, size_t *count)
{
    char p[256];
    snprintf(p, sizeof p, "%s.%s", path, key);
    json_t *j = json_object_get(g, key);
    const char *noun = strcmp(key, "dt") == 0 ? "steps" : "stiffnesses";
    if (!j)
        return sb_json_fail(c, p, "missing; expected a list of %s or {\"from\", \"to\", \"count\"}", noun);
    if (json_is_array(j)) {
        if (json_array_size(j) == 0 || json_array_size(j) > 64)
            return sb_json_fail(c, p, "expected 1 to 64 %s, got %zu", noun, json_array_size(j));
        for (size_t i = 0; i < json_array_size(j); ++i) {
            json_t *e = json_array_get(j, i);
            if (!json_is_number(e) || !(json_number_value(e) > 0.0) || !isfinite(json_number_value(e))) {
                char pi[300];
                snprintf(pi, sizeof pi, "%s[%zu]", p, i);
                return sb_json_fail(c, pi, "expected a number > 0, got %s", sb_json_type_name(e));
            }
            dts[i] = json_number_value(e);
        }
        *count = json_array_size(j);
        return 0;
    }
    if (!json_is_object(j))
        return sb_json_fail(c, p, "expected a list of %s or {\"from\", \"to\", \"count\"}, got %s", noun, sb_json_type_name(j));
    static const char *const keys[] = {"from", "to", "count", NULL};
    double from, to;
    long long n;
    if (sb_json_check_keys(c, j, p, keys) || positive(c, j, p, "from", 1, 0, &from) || positive(c, j, p, "to", 1, 0, &to) ||
        integer(c, j, p, "count", 2, 64, 5, &n))
        return -1;
    for (long long k = 0; k < n; ++k)
        dts[k] = from * pow(to / from, (double)k / (double)(n - 1));
    *count = (size_t)n;
    return 0;
}

/* Where a suite's scene entry is: a name (no '/', not ending in ".json")
 * is scenes_dir/NAME.json; anything else is a file, relative to the suite
 * file's directory unless absolute, so users keep their own scenes beside
 * their own suite whatever directory they run it from. */
static void scene_path(const char *suite_path, const char *scenes_dir, const char *entry, char *out, size_t size)
{
    const size_t length = strlen(entry);
    const int is_file = strchr(entry, '/') || (length > 5 && strcmp(entry + length - 5, ".json") == 0);
    const char *slash = strrchr(suite_path, '/');
    if (!is_file)
        snprintf(out, size, "%s/%s.json", scenes_dir, entry);
    else if (entry[0] == '/' || !slash)
        snprintf(out, size, "%s", entry);
    else
        snprintf(out, size, "%.*s/%s", (int)(slash - suite_path), suite_path, entry);
}

static int expand_group(const sb_json_check *c, json_t *g, size_t index, const sb_host *host, const char *scenes_dir, sb_suite *s,
                        size_t *cap)
{
    char path[64];
    snprintf(path, sizeof path, "groups[%zu]", index);
    if (!json_is_object(g))
        return sb_json_fail(c, path, "expected an object, got %s", sb_json_type_name(g));
    static const char *const keys[] = {"kind", "scenes", "engines", "dt", "repeats", "base_steps", "levels",
                                       "dt_max", "n", "dim", "k", "shows", "baseline", "options", "horizon", NULL};
    json_t *jk = json_object_get(g, "kind");
    char p[256], kind_list[256] = "";
    snprintf(p, sizeof p, "%s.kind", path);
    for (const sb_case_kind *const *k = sb_case_kinds; *k; ++k) {
        const size_t used = strlen(kind_list);
        snprintf(kind_list + used, sizeof kind_list - used, "%s\"%s\"", used ? ", " : "", (*k)->name);
    }
    if (!json_is_string(jk))
        return sb_json_fail(c, p, "expected one of %s, got %s", kind_list, jk ? sb_json_type_name(jk) : "nothing");
    const sb_case_kind *kind = sb_case_kind_named(json_string_value(jk));
    if (!kind)
        return sb_json_fail(c, p, "expected one of %s, got \"%s\"", kind_list, json_string_value(jk));
    if (sb_json_check_keys(c, g, path, keys))
        return -1;
    long long repeats, base_steps, levels, dim;
    double dt_max, horizon, dts[64];
    size_t dt_count = 0;
    if (integer(c, g, path, "repeats", 1, 1000, kind->default_repeats, &repeats) ||
        integer(c, g, path, "base_steps", 1, 100000000, 100, &base_steps) ||
        integer(c, g, path, "levels", 4, 32, 12, &levels) || positive(c, g, path, "dt_max", 0, 1.0, &dt_max) ||
        integer(c, g, path, "dim", 2, 3, 3, &dim) || positive(c, g, path, "horizon", 0, 0.0, &horizon))
        return -1;
    if (json_object_get(g, "horizon") && kind != &sb_case_kind_self_convergence) {
        snprintf(p, sizeof p, "%s.horizon", path);
        return sb_json_fail(c, p, "only self_convergence groups take it");
    }
    if (kind->sweep == SB_CASE_SWEEP_DT && sweep_list(c, g, path, "dt", dts, &dt_count))
        return -1;
    /* method options: {"name": "value" or number}, passed to the engine */
    size_t option_count = 0;
    char option_name[8][32], option_value[8][64];
    json_t *opts = json_object_get(g, "options");
    snprintf(p, sizeof p, "%s.options", path);
    char taking[128];
    kinds_taking(1, taking, sizeof taking);
    if (opts && !kind->takes_options)
        return sb_json_fail(c, p, "only %s groups take options", taking);
    if (opts && !json_is_object(opts))
        return sb_json_fail(c, p, "expected an object of option: value, got %s", sb_json_type_name(opts));
    if (opts && json_object_size(opts) > 8)
        return sb_json_fail(c, p, "expected at most 8 options, got %zu", json_object_size(opts));
    const char *oname;
    json_t *ovalue;
    json_object_foreach(opts, oname, ovalue) {
        char po[320];
        snprintf(po, sizeof po, "%s.%s", p, oname);
        if (strlen(oname) == 0 || strlen(oname) >= sizeof option_name[0])
            return sb_json_fail(c, po, "expected an option name of 1 to %zu characters", sizeof option_name[0] - 1);
        if (json_is_string(ovalue) && strlen(json_string_value(ovalue)) < sizeof option_value[0])
            snprintf(option_value[option_count], sizeof option_value[0], "%s", json_string_value(ovalue));
        else if (json_is_number(ovalue))
            snprintf(option_value[option_count], sizeof option_value[0], "%.17g", json_number_value(ovalue));
        else
            return sb_json_fail(c, po, "expected a string (under %zu characters) or a number, got %s", sizeof option_value[0],
                        sb_json_type_name(ovalue));
        snprintf(option_name[option_count], sizeof option_name[0], "%s", oname);
        ++option_count;
    }
    char shows[512] = "", baseline[256] = "";
    for (int t = 0; t < 2; ++t) {
        const char *key = t ? "baseline" : "shows";
        json_t *v = json_object_get(g, key);
        snprintf(p, sizeof p, "%s.%s", path, key);
        kinds_taking(0, taking, sizeof taking);
        if (v && !kind->takes_shows)
            return sb_json_fail(c, p, "only %s groups take it", taking);
        if (v && !json_is_string(v))
            return sb_json_fail(c, p, "expected a string, got %s", sb_json_type_name(v));
        if (v && !t)
            snprintf(shows, sizeof shows, "%s", json_string_value(v));
        if (v && t) {
            const char *name = json_string_value(v);
            scene_path(c->label, scenes_dir, name, baseline, sizeof baseline);
            if (access(baseline, R_OK) != 0)
                return sb_json_fail(c, p, "no scene \"%s\" (looked for %s)", name, baseline);
        }
    }
    if (kind->sweep == SB_CASE_SWEEP_K && sweep_list(c, g, path, "k", dts, &dt_count))
        return -1;
    /* scenes (or sizes, for pairs) */
    json_t *items = json_object_get(g, kind->sphere_sets ? "n" : "scenes");
    snprintf(p, sizeof p, "%s.%s", path, kind->sphere_sets ? "n" : "scenes");
    if (!json_is_array(items) || json_array_size(items) == 0)
        return sb_json_fail(c, p, "expected a non-empty list of %s, got %s", kind->sphere_sets ? "sizes" : "scene names",
                    items ? sb_json_type_name(items) : "nothing");
    /* engines: {"engine": ["method", ...] or ["*"]} */
    json_t *engines = json_object_get(g, "engines");
    char pe[256];
    snprintf(pe, sizeof pe, "%s.engines", path);
    if (!json_is_object(engines) || json_object_size(engines) == 0)
        return sb_json_fail(c, pe, "expected an object of engine: [methods], got %s", engines ? sb_json_type_name(engines) : "nothing");
    for (size_t it = 0; it < json_array_size(items); ++it) {
        json_t *item = json_array_get(items, it);
        char pi[300];
        snprintf(pi, sizeof pi, "%s[%zu]", p, it);
        sb_case k;
        memset(&k, 0, sizeof k);
        k.kind = kind;
        k.group = (int)index;
        k.repeats = (int)repeats;
        k.base_steps = base_steps;
        k.levels = (int)levels;
        k.dt_max = dt_max;
        k.horizon = horizon;
        k.dim = (int)dim;
        k.option_count = option_count;
        memcpy(k.option_name, option_name, sizeof option_name);
        memcpy(k.option_value, option_value, sizeof option_value);
        snprintf(k.shows, sizeof k.shows, "%s", shows);
        snprintf(k.baseline, sizeof k.baseline, "%s", baseline);
        if (kind->sphere_sets) {
            if (!json_is_integer(item) || json_integer_value(item) < 1 || json_integer_value(item) > 100000000)
                return sb_json_fail(c, pi, "expected a number of spheres in [1, 100000000], got %s", sb_json_type_name(item));
            k.n = json_integer_value(item);
        } else {
            if (!json_is_string(item) || !*json_string_value(item))
                return sb_json_fail(c, pi, "expected a scene name, got %s", sb_json_type_name(item));
            const char *name = json_string_value(item);
            snprintf(k.scene_name, sizeof k.scene_name, "%s", name);
            scene_path(c->label, scenes_dir, name, k.scene, sizeof k.scene);
            FILE *f = fopen(k.scene, "rb");
            if (!f)
                return sb_json_fail(c, pi, "no scene \"%s\" (looked for %s)", name, k.scene);
            fclose(f);
        }
        /* ["*"] takes the methods that step what the scene holds: rigid
         * bodies, or particles (method_steps_content) */
        int scene_content = -1; /* -1 unknown (the worker reports a scene that does not load), 0 particles, 1 bodies */
        if (!kind->sphere_sets) {
            sb_scene sc;
            char ignored[256];
            if (sb_scene_load(k.scene, &sc, ignored, sizeof ignored) == 0) {
                scene_content = sc.body_count > 0;
                sb_scene_free(&sc);
            }
        }
        const char *engine;
        json_t *methods;
        json_object_foreach(engines, engine, methods) {
            char pm[320];
            snprintf(pm, sizeof pm, "%s.%s", pe, engine);
            const sb_loaded_engine *le = sb_host_find(host, engine);
            if (!le && !engine_is_known(engine))
                return sb_json_fail(c, pm, "engine \"%s\" is not loaded", engine);
            if (!json_is_array(methods) || json_array_size(methods) == 0)
                return sb_json_fail(c, pm, "expected a non-empty list of methods (or [\"*\"]), got %s", sb_json_type_name(methods));
            if (!le) {
                /* an adapter of this project that this machine did not build:
                 * its cases are kept, and the worker records them as skipped */
                for (size_t mi = 0; mi < json_array_size(methods); ++mi) {
                    json_t *jm = json_array_get(methods, mi);
                    char pmi[340];
                    snprintf(pmi, sizeof pmi, "%s[%zu]", pm, mi);
                    if (!json_is_string(jm))
                        return sb_json_fail(c, pmi, "expected a method name, got %s", sb_json_type_name(jm));
                    snprintf(k.engine, sizeof k.engine, "%s", engine);
                    snprintf(k.method, sizeof k.method, "%s", json_string_value(jm));
                    if (push_sweep(c, pmi, host, s, cap, &k, dts, dt_count))
                        return -1;
                }
                continue;
            }
            const sb_engine *e = &le->engine;
            const uint32_t count = kind->sphere_sets ? e->pair_method_count : e->method_count;
            const sb_method *list = kind->sphere_sets ? e->pair_methods : e->methods;
            for (size_t mi = 0; mi < json_array_size(methods); ++mi) {
                json_t *jm = json_array_get(methods, mi);
                char pmi[340];
                snprintf(pmi, sizeof pmi, "%s[%zu]", pm, mi);
                if (!json_is_string(jm))
                    return sb_json_fail(c, pmi, "expected a method name, got %s", sb_json_type_name(jm));
                const char *want = json_string_value(jm);
                const int every = strcmp(want, "*") == 0;
                int found = 0;
                uint32_t left_out = 0;
                for (uint32_t m = 0; m < count; ++m) {
                    if (!every && strcmp(want, list[m].name) != 0)
                        continue;
                    if (every && !method_steps_content(&list[m], scene_content)) {
                        ++left_out;
                        continue;
                    }
                    found = 1;
                    snprintf(k.engine, sizeof k.engine, "%s", engine);
                    snprintf(k.method, sizeof k.method, "%s", list[m].name);
                    if (push_sweep(c, pmi, host, s, cap, &k, dts, dt_count))
                        return -1;
                }
                if (!found && left_out > 0) {
                    /* no method steps this content: one case, skipped with the reason */
                    found = 1;
                    snprintf(k.engine, sizeof k.engine, "%s", engine);
                    snprintf(k.method, sizeof k.method, "%s", list[0].name);
                    if (push_sweep(c, pmi, host, s, cap, &k, dts, dt_count))
                        return -1;
                }
                if (!found && count == 0 && strcmp(want, "*") == 0) {
                    /* an engine without methods of this kind (FCL steps
                     * nothing): one case that the worker records as skipped */
                    found = 1;
                    snprintf(k.engine, sizeof k.engine, "%s", engine);
                    snprintf(k.method, sizeof k.method, "none");
                    if (push_sweep(c, pmi, host, s, cap, &k, dts, dt_count))
                        return -1;
                }
                if (!found)
                    return sb_json_fail(c, pmi, "engine %s has no %smethod \"%s\"", engine, kind->sphere_sets ? "pair " : "",
                                want);
            }
        }
    }
    return 0;
}

int sb_suite_load(const char *path, const sb_host *host, const char *scenes_dir, sb_suite *s, char *err,
                  size_t err_size)
{
    memset(s, 0, sizeof *s);
    char *text;
    size_t length;
    if (sb_read_text_file(path, &text, &length, err, err_size) != 0)
        return -1;
    const int rc = sb_suite_parse(text, length, path, host, scenes_dir, s, err, err_size);
    free(text);
    return rc;
}

int sb_suite_parse(const char *text, size_t length, const char *path, const sb_host *host, const char *scenes_dir,
                   sb_suite *s, char *err, size_t err_size)
{
    memset(s, 0, sizeof *s);
    const sb_json_check c = {path, err, err_size};
    json_t *root = sb_json_parse(&c, text, length);
    if (!root)
        return -1;
    int rc = 0;
    static const char *const keys[] = {"name", "description", "groups", NULL};
    if (!json_is_object(root)) {
        rc = sb_json_fail(&c, NULL, "expected a JSON object at the top level, got %s", sb_json_type_name(root));
    } else if (sb_json_check_keys(&c, root, "", keys)) {
        rc = -1;
    }
    json_t *name = rc ? NULL : json_object_get(root, "name");
    if (!rc && name && !json_is_string(name))
        rc = sb_json_fail(&c, "name", "expected a string, got %s", sb_json_type_name(name));
    if (!rc) {
        const char *base = strrchr(path, '/');
        snprintf(s->name, sizeof s->name, "%s", name ? json_string_value(name) : (base ? base + 1 : path));
    }
    json_t *groups = rc ? NULL : json_object_get(root, "groups");
    if (!rc && (!json_is_array(groups) || json_array_size(groups) == 0))
        rc = sb_json_fail(&c, "groups", "expected a non-empty list of case groups, got %s", groups ? sb_json_type_name(groups) : "nothing");
    size_t cap = 0;
    for (size_t g = 0; !rc && g < json_array_size(groups); ++g)
        rc = expand_group(&c, json_array_get(groups, g), g, host, scenes_dir, s, &cap);
    json_decref(root);
    if (rc)
        sb_suite_free(s);
    return rc;
}

void sb_suite_free(sb_suite *s)
{
    free(s->cases);
    memset(s, 0, sizeof *s);
}
