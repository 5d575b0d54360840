/* The reference of jointed bodies: Simbody at 1e-12, checked by MuJoCo rk4 (joint_reference.h). */
#define _POSIX_C_SOURCE 200809L
#include "joint_reference.h"

#include <inttypes.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "body_measures.h"
#include "converged_reference.h"
#include "simulate.h"

#define TABLE_TIMES (SB_REFERENCE_INTERVALS + 1)
#define CACHE_FORMAT "stepbench joint reference 1"

/* The points of a run at dt, sampled at its first step at or after each
 * table time below `horizon` (sb_converged_reference_times, cut). */
typedef struct sampled {
    sb_reference_times times;
    size_t dof;
    double *x; /* times.count * dof */
} sampled;

static void cut_times(sb_reference_times *t, size_t horizon)
{
    size_t n = 0;
    while (n < t->count && t->table_index[n] < horizon)
        ++n;
    t->count = n;
}

/* Runs `method` of `e` at dt over the sampled times; the points go to
 * out->x (malloc'd). 0, or non-zero with the reason. */
static int run_sampled(const sb_engine *e, const char *method, const sb_option *options, size_t option_count,
                       const sb_scene *s, double dt, size_t horizon, sampled *out, char *err, size_t err_size)
{
    sb_converged_reference_times(s, dt, &out->times);
    cut_times(&out->times, horizon);
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = dt;
    cfg.duration = (double)out->times.steps[out->times.count - 1] * dt;
    cfg.options = options;
    cfg.option_count = option_count;
    cfg.sample_steps = out->times.steps;
    cfg.sample_step_count = out->times.count; /* a horizon of two table times or more: the run has steps */
    sb_run_result r;
    if (sb_simulate(e, method, s, &cfg, &r, err, err_size) != 0)
        return -1;
    int rc = 0;
    if (r.status != SB_RUN_OK || r.sample_count != out->times.count) {
        snprintf(err, err_size, "%s %s at dt = %.6g s %s: %s", e->name, method, dt, sb_run_status_name(r.status),
                 r.detail[0] ? r.detail : "it ended early");
        rc = -1;
    } else {
        out->dof = r.dof;
        out->x = malloc(sizeof(double) * out->times.count * (r.dof ? r.dof : 1));
        if (!out->x) {
            snprintf(err, err_size, "out of memory");
            rc = -1;
        } else {
            memcpy(out->x, r.x, sizeof(double) * out->times.count * r.dof);
        }
    }
    sb_run_result_free(&r);
    return rc;
}

static const sb_option *reference_option(void)
{
    static char accuracy[32];
    static sb_option option = {"accuracy", accuracy};
    snprintf(accuracy, sizeof accuracy, "%.17g", SB_JOINT_REFERENCE_ACCURACY);
    return &option;
}

/* ---- the cache -------------------------------------------------------- */

static void base_path(const char *dir, uint64_t hash, char *out, size_t size)
{
    snprintf(out, size, "%s/%016" PRIx64 "-joints.json", dir, hash);
}

static void table_path(const char *dir, uint64_t hash, double dt, char *out, size_t size)
{
    uint64_t bits;
    memcpy(&bits, &dt, sizeof bits);
    snprintf(out, size, "%s/%016" PRIx64 "-joints-%016" PRIx64 ".json", dir, hash, bits);
}

static int versions_match(json_t *root, const sb_engine *reference, const sb_engine *checker)
{
    const char *format = json_string_value(json_object_get(root, "format"));
    const char *rv = json_string_value(json_object_get(root, "reference_version"));
    const char *cv = json_string_value(json_object_get(root, "check_version"));
    return format && strcmp(format, CACHE_FORMAT) == 0 && rv && strcmp(rv, reference->version) == 0 &&
           (!checker || (cv && strcmp(cv, checker->version) == 0));
}

static json_t *cache_root(const sb_engine *reference, const sb_engine *checker, const sb_scene *s)
{
    json_t *root = json_object();
    json_object_set_new(root, "format", json_string(CACHE_FORMAT));
    json_object_set_new(root, "scene", json_string(s->name ? s->name : ""));
    json_object_set_new(root, "reference", json_string(SB_JOINT_REFERENCE_ENGINE " " SB_JOINT_REFERENCE_METHOD));
    json_object_set_new(root, "reference_version", json_string(reference->version));
    json_object_set_new(root, "accuracy", json_real(SB_JOINT_REFERENCE_ACCURACY));
    if (checker)
        json_object_set_new(root, "check_version", json_string(checker->version));
    return root;
}

/* The reference's points at dt, from the cache or run (and cached). */
static int reference_at(const sb_engine *reference, const sb_scene *s, uint64_t hash, double dt, size_t horizon,
                        const char *cache_dir, sampled *out, char *err, size_t err_size)
{
    char path[1100] = "";
    memset(out, 0, sizeof *out);
    if (cache_dir) {
        table_path(cache_dir, hash, dt, path, sizeof path);
        json_error_t je;
        json_t *root = json_load_file(path, 0, &je);
        if (root) {
            sb_converged_reference_times(s, dt, &out->times);
            cut_times(&out->times, horizon);
            const size_t dof = (size_t)json_integer_value(json_object_get(root, "dof"));
            const size_t n = out->times.count * dof;
            int ok = versions_match(root, reference, NULL) && json_number_value(json_object_get(root, "dt")) == dt &&
                     (size_t)json_integer_value(json_object_get(root, "horizon")) == horizon && dof > 0;
            if (ok && (out->x = malloc(sizeof(double) * n)) != NULL) {
                ok = sb_json_read_doubles(json_object_get(root, "x"), out->x, n) == 0;
                out->dof = dof;
            }
            json_decref(root);
            if (ok && out->x)
                return 0;
            free(out->x);
            memset(out, 0, sizeof *out);
        }
    }
    if (run_sampled(reference, SB_JOINT_REFERENCE_METHOD, reference_option(), 1, s, dt, horizon, out, err,
                    err_size) != 0)
        return -1;
    if (cache_dir && sb_make_directories(cache_dir) == 0) {
        json_t *root = cache_root(reference, NULL, s);
        json_object_set_new(root, "dt", json_real(dt));
        json_object_set_new(root, "horizon", json_integer((json_int_t)horizon));
        json_object_set_new(root, "dof", json_integer((json_int_t)out->dof));
        json_object_set_new(root, "x", sb_json_doubles(out->x, out->times.count * out->dof));
        sb_atomic_write_json(path, root); /* a cache: a file not written is computed again */
        json_decref(root);
    }
    return 0;
}

/* ---- the check and the horizon ---------------------------------------- */

/* Each point's largest distance between two runs at sample c. */
static double sample_gap(const sampled *a, const sampled *b, size_t c, const sb_scene *s)
{
    return sb_max_particle_error(a->x + c * a->dof, b->x + c * b->dof, a->dof / (size_t)s->dim, s->dim);
}

static int check_read(const char *path, const sb_engine *reference, const sb_engine *checker, sb_joint_reference *ref)
{
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (!root)
        return -1;
    const json_t *h = json_object_get(root, "horizon");
    ref->horizon = (size_t)json_integer_value(h);
    ref->scene_size = json_number_value(json_object_get(root, "scene_size"));
    ref->check_dt = json_number_value(json_object_get(root, "check_dt"));
    ref->check_max = json_number_value(json_object_get(root, "check_max"));
    ref->check_end = json_number_value(json_object_get(root, "check_end"));
    const int ok = versions_match(root, reference, checker) && json_is_integer(h) && ref->horizon >= 1 &&
                   ref->horizon <= TABLE_TIMES &&
                   json_number_value(json_object_get(root, "duration")) == ref->duration &&
                   ref->scene_size > 0.0 && ref->check_dt > 0.0 && isfinite(ref->check_max) &&
                   isfinite(ref->check_end);
    json_decref(root);
    return ok ? 0 : -1;
}

static int check_run(const sb_engine *reference, const sb_engine *checker, const sb_scene *s, const char *cache_dir,
                     sb_joint_reference *ref, char *err, size_t err_size)
{
    /* Both at the table times exactly: the reference at steps of one
     * interval, the check at the largest step <= SB_JOINT_CHECK_DT that
     * divides an interval. */
    const double interval = s->duration / SB_REFERENCE_INTERVALS;
    const double per = ceil(interval / SB_JOINT_CHECK_DT * (1.0 - 1e-12));
    ref->check_dt = interval / per;
    sampled table, check;
    if (reference_at(reference, s, ref->hash, interval, TABLE_TIMES, cache_dir, &table, err, err_size) != 0)
        return -1;
    if (run_sampled(checker, SB_JOINT_CHECK_METHOD, NULL, 0, s, ref->check_dt, TABLE_TIMES, &check, err, err_size) !=
        0) {
        free(table.x);
        return -1;
    }
    /* The scene size first (over every table time), then the horizon
     * against it: the agreement must hold at each time up to it. */
    sb_extent extent;
    sb_extent_init(&extent);
    for (size_t c = 0; c < table.times.count; ++c)
        sb_extent_add(&extent, table.x + c * table.dof, table.dof / (size_t)s->dim, s->dim);
    ref->scene_size = sb_extent_scene_size(&extent, s);
    const double tolerance = SB_JOINT_HORIZON_TOLERANCE * ref->scene_size;
    ref->horizon = 1;
    ref->check_max = 0.0;
    for (size_t c = 1; c < table.times.count; ++c) {
        const double gap = sample_gap(&table, &check, c, s);
        if (!(gap <= tolerance))
            break;
        ref->horizon = c + 1;
        if (gap > ref->check_max)
            ref->check_max = gap;
    }
    ref->check_end = sample_gap(&table, &check, table.times.count - 1, s);
    free(table.x);
    free(check.x);
    return 0;
}

int sb_joint_reference_get(const sb_engine *reference, const sb_engine *checker, const sb_scene *s,
                           const char *cache_dir, sb_joint_reference *ref, char *err, size_t err_size)
{
    memset(ref, 0, sizeof *ref);
    if (!reference || !checker) {
        snprintf(err, err_size, "the reference of jointed bodies is %s checked by %s, and %s is not loaded",
                 SB_JOINT_REFERENCE_ENGINE, SB_JOINT_CHECK_ENGINE,
                 !reference ? SB_JOINT_REFERENCE_ENGINE : SB_JOINT_CHECK_ENGINE);
        return -1;
    }
    ref->hash = sb_scene_content_hash(s);
    ref->duration = s->duration;
    ref->horizon_time = 0.0;
    char path[1100] = "";
    if (cache_dir) {
        base_path(cache_dir, ref->hash, path, sizeof path);
        if (check_read(path, reference, checker, ref) == 0) {
            ref->cached = 1;
            ref->horizon_time = s->duration * (double)(ref->horizon - 1) / SB_REFERENCE_INTERVALS;
            return 0;
        }
    }
    if (check_run(reference, checker, s, cache_dir, ref, err, err_size) != 0)
        return -1;
    ref->horizon_time = s->duration * (double)(ref->horizon - 1) / SB_REFERENCE_INTERVALS;
    if (cache_dir && sb_make_directories(cache_dir) == 0) {
        json_t *root = cache_root(reference, checker, s);
        json_object_set_new(root, "check", json_string(SB_JOINT_CHECK_ENGINE " " SB_JOINT_CHECK_METHOD));
        json_object_set_new(root, "duration", json_real(ref->duration));
        json_object_set_new(root, "scene_size", json_real(ref->scene_size));
        json_object_set_new(root, "horizon", json_integer((json_int_t)ref->horizon));
        json_object_set_new(root, "check_dt", json_real(ref->check_dt));
        json_object_set_new(root, "check_max", json_real(ref->check_max));
        json_object_set_new(root, "check_end", json_real(ref->check_end));
        sb_atomic_write_json(path, root); /* a cache: a file not written is computed again */
        json_decref(root);
    }
    return 0;
}

/* ---- a case against it ------------------------------------------------ */

int sb_joint_reference_compare(const sb_joint_reference *ref, const sb_engine *reference, const sb_engine *engine,
                               const char *method, const sb_option *options, size_t option_count, const sb_scene *s,
                               double dt, const char *cache_dir, double *max_pos, double *rms_pos, size_t *compared,
                               char *err, size_t err_size)
{
    sampled truth, run;
    if (reference_at(reference, s, ref->hash, dt, ref->horizon, cache_dir, &truth, err, err_size) != 0)
        return -1;
    if (run_sampled(engine, method, options, option_count, s, dt, ref->horizon, &run, err, err_size) != 0) {
        free(truth.x);
        return -1;
    }
    double worst = 0.0, sum2 = 0.0;
    const size_t points = run.dof / (size_t)s->dim;
    for (size_t c = 0; c < run.times.count; ++c) {
        const double e = sample_gap(&run, &truth, c, s);
        worst = e > worst || e != e ? e : worst;
        for (size_t i = 0; i < run.dof; ++i) {
            const double d = run.x[c * run.dof + i] - truth.x[c * truth.dof + i];
            sum2 += d * d;
        }
    }
    *max_pos = worst;
    *rms_pos = sqrt(sum2 / (double)(run.times.count * (points ? points : 1)));
    *compared = run.times.count;
    free(truth.x);
    free(run.x);
    return 0;
}

void sb_joint_reference_describe(const sb_joint_reference *ref, char *out, size_t size)
{
    snprintf(out, size, "jointed reference: %s %s at accuracy %.0e (reduced coordinates), to %.4g s of %.4g s",
             SB_JOINT_REFERENCE_ENGINE,
             SB_JOINT_REFERENCE_METHOD, SB_JOINT_REFERENCE_ACCURACY, ref->horizon_time, ref->duration);
}

void sb_joint_reference_check_describe(const sb_joint_reference *ref, char *out, size_t size)
{
    int n = snprintf(out, size, "%s %s at dt = %.3g s: within %.2g m (%.2g of the scene size) to %.4g s",
                     SB_JOINT_CHECK_ENGINE, SB_JOINT_CHECK_METHOD, ref->check_dt, ref->check_max,
                     ref->check_max / ref->scene_size, ref->horizon_time);
    if (ref->horizon < TABLE_TIMES && n > 0 && (size_t)n < size)
        snprintf(out + n, size - (size_t)n, ", where they part by more than %.0e of it; %.2g m at %.4g s",
                 SB_JOINT_HORIZON_TOLERANCE, ref->check_end, ref->duration);
}
