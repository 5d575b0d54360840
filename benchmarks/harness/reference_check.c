/* The converged reference checked by Simbody (reference_check.h). */
#define _POSIX_C_SOURCE 200809L
#include "reference_check.h"

#include <inttypes.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "atomic_file.h"

static void describe(sb_reference_check *out)
{
    snprintf(out->text, sizeof out->text,
             "%s %s (error-controlled to %.0e): within %.2g of the scene size (%.2g m)", SB_REFERENCE_CHECK_ENGINE,
             SB_REFERENCE_CHECK_METHOD, SB_REFERENCE_CHECK_ACCURACY, out->relative, out->max_pos);
}

static void check_path(const char *dir, uint64_t hash, char *out, size_t size)
{
    snprintf(out, size, "%s/%016" PRIx64 "-check.json", dir, hash);
}

/* 0 when the file holds a check of this table by this engine version. */
static int cache_read(const char *path, const sb_converged_reference *ref, const sb_engine *checker,
                      sb_reference_check *out)
{
    json_error_t e;
    json_t *root = json_load_file(path, 0, &e);
    if (!root)
        return -1;
    json_t *version = json_object_get(root, "version"), *dt = json_object_get(root, "table_dt");
    json_t *max_pos = json_object_get(root, "max_pos"), *relative = json_object_get(root, "relative");
    json_t *failure = json_object_get(root, "failure");
    int rc = -1;
    if (json_is_string(version) && strcmp(json_string_value(version), checker->version) == 0 && json_is_number(dt) &&
        json_number_value(dt) == ref->dt) {
        if (json_is_string(failure)) {
            snprintf(out->text, sizeof out->text, "%s", json_string_value(failure));
            rc = 0;
        } else if (json_is_number(max_pos) && json_is_number(relative)) {
            out->ok = 1;
            out->max_pos = json_number_value(max_pos);
            out->relative = json_number_value(relative);
            describe(out);
            rc = 0;
        }
    }
    json_decref(root);
    return rc;
}

static void cache_write(const char *path, const sb_converged_reference *ref, const sb_engine *checker,
                        const sb_reference_check *out)
{
    json_t *root = json_object();
    json_object_set_new(root, "engine", json_string(SB_REFERENCE_CHECK_ENGINE));
    json_object_set_new(root, "version", json_string(checker->version));
    json_object_set_new(root, "method", json_string(SB_REFERENCE_CHECK_METHOD));
    json_object_set_new(root, "accuracy", json_real(SB_REFERENCE_CHECK_ACCURACY));
    json_object_set_new(root, "table_dt", json_real(ref->dt));
    if (out->ok) {
        json_object_set_new(root, "max_pos", json_real(out->max_pos));
        json_object_set_new(root, "relative", json_real(out->relative));
    } else {
        json_object_set_new(root, "failure", json_string(out->text));
    }
    sb_atomic_write_json(path, root); /* a cache: a file not written is computed again */
    json_decref(root);
}

void sb_reference_check_get(const sb_converged_reference *ref, const sb_engine *core, const sb_engine *checker,
                            const sb_scene *scene, const char *cache_dir, sb_reference_check *out)
{
    memset(out, 0, sizeof *out);
    if (!checker) {
        snprintf(out->text, sizeof out->text, "not checked: engine %s is not loaded", SB_REFERENCE_CHECK_ENGINE);
        return;
    }
    if (scene->particle_count > SB_REFERENCE_CHECK_MAX_PARTICLES) {
        snprintf(out->text, sizeof out->text,
                 "not checked: %zu particles, above the %d a check by %s takes in minutes", scene->particle_count,
                 SB_REFERENCE_CHECK_MAX_PARTICLES, SB_REFERENCE_CHECK_ENGINE);
        return;
    }
    char path[1100] = "";
    if (cache_dir) {
        check_path(cache_dir, ref->hash, path, sizeof path);
        if (cache_read(path, ref, checker, out) == 0)
            return;
    }
    char accuracy[32], err[320];
    snprintf(accuracy, sizeof accuracy, "%.17g", SB_REFERENCE_CHECK_ACCURACY);
    const sb_option option = {"accuracy", accuracy};
    double rms = 0.0;
    size_t compared = 0;
    /* the table's own interval: every table time ends a call */
    const double interval = ref->duration / SB_REFERENCE_INTERVALS;
    if (sb_converged_reference_compare(ref, core, checker, SB_REFERENCE_CHECK_METHOD, &option, 1, scene, interval,
                                       &out->max_pos, &rms, &compared, err, sizeof err) != 0) {
        const char *inexpressible = strstr(err, "cannot express: ");
        if (inexpressible) /* a scene Simbody's adapter cannot build: no failure, and said plainly */
            snprintf(out->text, sizeof out->text, "not checked: %s cannot express %s", SB_REFERENCE_CHECK_ENGINE,
                     inexpressible + strlen("cannot express: "));
        else
            snprintf(out->text, sizeof out->text, "not checked: %s %s failed: %s", SB_REFERENCE_CHECK_ENGINE,
                     SB_REFERENCE_CHECK_METHOD, err);
    } else {
        out->ok = 1;
        out->relative = out->max_pos / sb_converged_reference_size(ref, scene);
        describe(out);
    }
    if (cache_dir)
        cache_write(path, ref, checker, out);
}
