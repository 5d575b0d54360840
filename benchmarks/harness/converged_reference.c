/* The converged rk4 reference: build by step doubling, cache, evaluate. */
#define _POSIX_C_SOURCE 200809L
#include "converged_reference.h"
#include "state_hash.h"

#include <inttypes.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "simulate.h"

#define TABLE_TIMES (SB_REFERENCE_INTERVALS + 1)
#define CACHE_FORMAT "stepbench converged reference 1"
/* Coarsest run: 16 steps per table interval. Finest: 2^26 steps, beyond
 * which round-off in a double-precision sum of steps dominates anyway. */
#define FIRST_STEPS (16 * SB_REFERENCE_INTERVALS)
#define MAX_STEPS (1LL << 26)

/* ---- content hash ---------------------------------------------------- */

typedef struct fnv {
    uint64_t h;
} fnv;

static void fnv_bytes(fnv *f, const void *p, size_t n)
{
    f->h = sb_fnv1a(f->h, p, n);
}

static void fnv_double(fnv *f, double d)
{
    if (d == 0.0)
        d = 0.0; /* -0 and +0 simulate alike */
    fnv_bytes(f, &d, sizeof d);
}

static void fnv_doubles(fnv *f, const double *d, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        fnv_double(f, d[i]);
}

static void fnv_int(fnv *f, int64_t i)
{
    fnv_bytes(f, &i, sizeof i);
}

uint64_t sb_scene_content_hash(const sb_scene *s)
{
    fnv f = {SB_FNV1A_OFFSET};
    fnv_int(&f, s->dim);
    fnv_doubles(&f, s->gravity, 3);
    fnv_double(&f, s->duration);
    fnv_int(&f, (int64_t)s->particle_count);
    for (size_t i = 0; i < s->particle_count; ++i) {
        const sb_particle *p = &s->particles[i];
        fnv_doubles(&f, p->x, 3);
        fnv_doubles(&f, p->v, 3);
        fnv_double(&f, p->mass);
        fnv_double(&f, p->radius);
        fnv_int(&f, p->fixed != 0);
    }
    fnv_int(&f, (int64_t)s->spring_count);
    for (size_t i = 0; i < s->spring_count; ++i) {
        const sb_spring *k = &s->springs[i];
        fnv_int(&f, k->a);
        fnv_int(&f, k->b);
        fnv_double(&f, k->k);
        fnv_double(&f, k->rest);
        fnv_double(&f, k->damping);
    }
    fnv_double(&f, s->drag);
    fnv_int(&f, (int64_t)s->collider_count);
    for (size_t i = 0; i < s->collider_count; ++i) {
        const sb_collider *c = &s->colliders[i];
        fnv_int(&f, c->type);
        fnv_doubles(&f, c->normal, 3);
        fnv_double(&f, c->offset);
        fnv_doubles(&f, c->center, 3);
        fnv_double(&f, c->radius);
        fnv_int(&f, c->inside != 0);
        fnv_doubles(&f, c->min, 3);
        fnv_doubles(&f, c->max, 3);
    }
    fnv_double(&f, s->contact.restitution);
    fnv_double(&f, s->contact.friction);
    fnv_int(&f, s->contact.mode);
    fnv_int(&f, s->contact.pairs != 0);
    /* Bodies and joints only when there are any: the hash of a particle
     * scene, and so its cached table, stays what it was before bodies. */
    if (s->body_count > 0) {
        fnv_int(&f, (int64_t)s->body_count);
        for (size_t i = 0; i < s->body_count; ++i) {
            const sb_body *b = &s->bodies[i];
            fnv_double(&f, b->mass);
            fnv_doubles(&f, b->inertia, 3);
            fnv_doubles(&f, b->inertia_frame, 4);
            fnv_doubles(&f, b->x, 3);
            fnv_doubles(&f, b->q, 4);
            fnv_doubles(&f, b->v, 3);
            fnv_doubles(&f, b->omega, 3);
            fnv_int(&f, b->shape.type); /* no contacts yet, but the next scenes collide it */
            fnv_double(&f, b->shape.radius);
            fnv_doubles(&f, b->shape.half_extents, 3);
            fnv_double(&f, b->shape.half_length);
        }
        fnv_int(&f, (int64_t)s->joint_count);
        for (size_t i = 0; i < s->joint_count; ++i) {
            const sb_joint *jt = &s->joints[i];
            fnv_int(&f, jt->type);
            fnv_int(&f, jt->a);
            fnv_int(&f, jt->b);
            fnv_doubles(&f, jt->anchor, 3);
            fnv_doubles(&f, jt->axis, 3);
        }
    }
    return f.h;
}

/* ---- the cache file -------------------------------------------------- */

static void cache_path(const char *dir, uint64_t hash, char *out, size_t size)
{
    snprintf(out, size, "%s/%016" PRIx64 ".json", dir, hash);
}

/* 0 when the file holds this scene's table for this core build; 1 when
 * it records that the table could not be made (the reason in err).
 * Anything else (missing, stale, damaged): -1, compute it again. */
static int cache_read(const char *path, const sb_engine *core, const sb_scene *s, sb_converged_reference *ref,
                      char *err, size_t err_size)
{
    json_error_t e;
    json_t *root = json_load_file(path, 0, &e);
    if (!root)
        return -1;
    char hash[32];
    snprintf(hash, sizeof hash, "%016" PRIx64, ref->hash);
    const char *format = json_string_value(json_object_get(root, "format"));
    const char *h = json_string_value(json_object_get(root, "hash"));
    const char *version = json_string_value(json_object_get(root, "core_version"));
    json_t *intervals = json_object_get(root, "intervals"), *dof = json_object_get(root, "dof");
    int ok = format && strcmp(format, CACHE_FORMAT) == 0 && h && strcmp(h, hash) == 0 && version &&
             strcmp(version, core->version) == 0 && json_is_integer(intervals) &&
             json_integer_value(intervals) == SB_REFERENCE_INTERVALS && json_is_integer(dof) &&
             (size_t)json_integer_value(dof) == ref->dof &&
             json_number_value(json_object_get(root, "duration")) == s->duration;
    const char *failure = json_string_value(json_object_get(root, "failure"));
    if (ok && failure) {
        snprintf(err, err_size, "%s", failure);
        json_decref(root);
        return 1;
    }
    const size_t n = TABLE_TIMES * ref->dof;
    ok = ok && sb_json_read_doubles(json_object_get(root, "x"), ref->x, n) == 0 &&
         sb_json_read_doubles(json_object_get(root, "v"), ref->v, n) == 0;
    ref->dt = json_number_value(json_object_get(root, "dt"));
    ref->change = json_number_value(json_object_get(root, "change"));
    ref->tolerance = json_number_value(json_object_get(root, "tolerance"));
    ref->steps = json_integer_value(json_object_get(root, "steps"));
    ok = ok && ref->dt > 0.0 && ref->steps > 0 && isfinite(ref->change) && ref->change <= ref->tolerance;
    json_decref(root);
    return ok ? 0 : -1;
}

/* Best effort: a cache that cannot be written costs time, not results.
 * A table that could not be made is recorded too (failure = the reason),
 * so the suite does not spend the attempt again on every case. */
static void cache_write(const char *dir, const char *path, const sb_engine *core, const sb_scene *s,
                        const sb_converged_reference *ref, const char *failure)
{
    if (sb_make_directories(dir) != 0)
        return;
    char hash[32];
    snprintf(hash, sizeof hash, "%016" PRIx64, ref->hash);
    json_t *root = json_object();
    json_object_set_new(root, "format", json_string(CACHE_FORMAT));
    json_object_set_new(root, "hash", json_string(hash));
    json_object_set_new(root, "scene", json_string(s->name ? s->name : ""));
    json_object_set_new(root, "core_version", json_string(core->version));
    json_object_set_new(root, "method", json_string("rk4"));
    json_object_set_new(root, "intervals", json_integer(SB_REFERENCE_INTERVALS));
    json_object_set_new(root, "dof", json_integer((json_int_t)ref->dof));
    json_object_set_new(root, "duration", json_real(ref->duration));
    if (failure) {
        json_object_set_new(root, "failure", json_string(failure));
    } else {
        json_object_set_new(root, "dt", json_real(ref->dt));
        json_object_set_new(root, "steps", json_integer(ref->steps));
        json_object_set_new(root, "change", json_real(ref->change));
        json_object_set_new(root, "tolerance", json_real(ref->tolerance));
        json_object_set_new(root, "x", sb_json_doubles(ref->x, TABLE_TIMES * ref->dof));
        json_object_set_new(root, "v", sb_json_doubles(ref->v, TABLE_TIMES * ref->dof));
    }
    sb_atomic_write_json(path, root); /* a cache: a file not written is computed again */
    json_decref(root);
}

/* ---- building -------------------------------------------------------- */

/* One rk4 run of `steps` steps sampled at the table times. */
static int table_run(const sb_engine *core, const sb_scene *s, int64_t steps, sb_run_result *r, char *err,
                     size_t err_size)
{
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = s->duration / (double)steps;
    cfg.samples = TABLE_TIMES;
    if (sb_simulate(core, "rk4", s, &cfg, r, err, err_size) != 0)
        return -1;
    return 0;
}

static double table_change(const sb_run_result *a, const sb_run_result *b, const sb_scene *s)
{
    double worst = 0.0;
    for (size_t j = 0; j < TABLE_TIMES; ++j) {
        const double e = sb_max_particle_error(a->x + j * a->dof, b->x + j * b->dof, s->particle_count, s->dim);
        if (!(e <= worst))
            worst = e;
    }
    return worst;
}

static int build(const sb_engine *core, const sb_scene *s, sb_converged_reference *ref, char *err, size_t err_size)
{
    ref->tolerance = SB_REFERENCE_TOLERANCE * sb_scene_size(s, NULL, s->duration);
    sb_run_result prev, cur;
    int have_prev = 0;
    double last_change = INFINITY;
    int compared = 0;
    for (int64_t steps = FIRST_STEPS; steps <= MAX_STEPS; steps *= 2) {
        if (table_run(core, s, steps, &cur, err, err_size) != 0) {
            if (have_prev)
                sb_run_result_free(&prev);
            return -1;
        }
        if (cur.status == SB_RUN_FAILED || cur.status == SB_RUN_SKIPPED) {
            snprintf(err, err_size, "core rk4 cannot run the scene: %s", cur.detail);
            sb_run_result_free(&cur);
            if (have_prev)
                sb_run_result_free(&prev);
            return -1;
        }
        if (cur.status != SB_RUN_OK) { /* rk4 beyond its limit: refine and start comparing afresh */
            sb_run_result_free(&cur);
            if (have_prev)
                sb_run_result_free(&prev);
            have_prev = 0;
            continue;
        }
        if (have_prev) {
            const double change = table_change(&cur, &prev, s);
            sb_run_result_free(&prev);
            ++compared;
            if (change < ref->tolerance) {
                memcpy(ref->x, cur.x, sizeof(double) * TABLE_TIMES * ref->dof);
                memcpy(ref->v, cur.v, sizeof(double) * TABLE_TIMES * ref->dof);
                ref->dt = cur.dt;
                ref->steps = steps;
                ref->change = change;
                sb_run_result_free(&cur);
                return 0;
            }
            /* rk4 shrinks the change 16x per halving; when it stops shrinking
             * (round-off, a contact that is not smooth in dt) it never will. */
            if (compared >= 3 && change > 0.5 * last_change) {
                snprintf(err, err_size,
                         "core rk4 stopped converging: halving dt to %.3g s changed positions by %.3g m, "
                         "above %.3g m (1e-10 of the scene size)",
                         cur.dt, change, ref->tolerance);
                sb_run_result_free(&cur);
                return -1;
            }
            last_change = change;
        }
        prev = cur;
        have_prev = 1;
    }
    if (have_prev)
        sb_run_result_free(&prev);
    snprintf(err, err_size, "core rk4 did not converge to 1e-10 of the scene size (%.3g m) within %lld steps",
             ref->tolerance, (long long)MAX_STEPS);
    return -1;
}

int sb_converged_reference_get(const sb_engine *core, const sb_scene *s, const char *cache_dir,
                               sb_converged_reference *ref, char *err, size_t err_size)
{
    memset(ref, 0, sizeof *ref);
    if (!core) {
        snprintf(err, err_size, "the core engine is not loaded, so there is no rk4 reference");
        return -1;
    }
    ref->hash = sb_scene_content_hash(s);
    ref->dof = s->particle_count * (size_t)s->dim;
    ref->duration = s->duration;
    const size_t n = TABLE_TIMES * (ref->dof ? ref->dof : 1);
    ref->x = malloc(sizeof(double) * n);
    ref->v = malloc(sizeof(double) * n);
    if (!ref->x || !ref->v) {
        sb_converged_reference_free(ref);
        snprintf(err, err_size, "out of memory for the reference table of %zu coordinates", ref->dof);
        return -1;
    }
    char path[1100] = "";
    if (cache_dir) {
        cache_path(cache_dir, ref->hash, path, sizeof path);
        const int cached = cache_read(path, core, s, ref, err, err_size);
        if (cached >= 0) {
            ref->cached = 1;
            if (cached == 1)
                sb_converged_reference_free(ref);
            return cached == 0 ? 0 : -1;
        }
    }
    const int rc = build(core, s, ref, err, err_size);
    if (cache_dir)
        cache_write(cache_dir, path, core, s, ref, rc == 0 ? NULL : err);
    if (rc != 0)
        sb_converged_reference_free(ref);
    return rc == 0 ? 0 : -1;
}

/* ---- evaluation ------------------------------------------------------ */

int sb_converged_reference_at(const sb_converged_reference *ref, const sb_engine *core, const sb_scene *s,
                              size_t j, double delta, double *x, char *err, size_t err_size)
{
    const size_t dim = (size_t)s->dim;
    if (j >= TABLE_TIMES || !(delta >= 0.0)) {
        snprintf(err, err_size, "reference asked for table time %zu + %g s", j, delta);
        return -1;
    }
    const double *xj = ref->x + j * ref->dof, *vj = ref->v + j * ref->dof;
    if (delta <= 1e-12 * ref->duration) {
        memcpy(x, xj, sizeof(double) * ref->dof);
        return 0;
    }
    /* The same scene, started from the table state, run for delta. */
    sb_scene from = *s;
    from.particles = malloc(sizeof(sb_particle) * (s->particle_count ? s->particle_count : 1));
    if (!from.particles) {
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    memcpy(from.particles, s->particles, sizeof(sb_particle) * s->particle_count);
    for (size_t i = 0; i < s->particle_count; ++i) {
        for (size_t d = 0; d < dim; ++d) {
            from.particles[i].x[d] = xj[i * dim + d];
            from.particles[i].v[d] = vj[i * dim + d];
        }
    }
    from.duration = delta;
    const double steps = ceil(delta / ref->dt * (1.0 - 1e-12));
    sb_run_config cfg = sb_run_config_default();
    cfg.duration = delta;
    cfg.dt = delta / (steps >= 1.0 ? steps : 1.0);
    cfg.samples = 2;
    sb_run_result r;
    int rc = sb_simulate(core, "rk4", &from, &cfg, &r, err, err_size);
    if (rc == 0 && (r.status != SB_RUN_OK || r.sample_count != 2)) {
        snprintf(err, err_size, "rk4 from the reference table failed: %s", r.detail);
        rc = -1;
    }
    if (rc == 0)
        memcpy(x, r.x + ref->dof, sizeof(double) * ref->dof);
    if (r.t)
        sb_run_result_free(&r);
    free(from.particles);
    return rc == 0 ? 0 : -1;
}

void sb_converged_reference_times(const sb_scene *s, double dt, sb_reference_times *t)
{
    /* The case's step at or after each table time; times that share a
     * step (dt longer than a table interval) keep the first. */
    t->count = 0;
    for (size_t j = 0; j < TABLE_TIMES; ++j) {
        const double tj = s->duration * (double)j / SB_REFERENCE_INTERVALS;
        const int64_t k = (int64_t)ceil(tj / dt - 1e-9);
        if (t->count == 0 || k > t->steps[t->count - 1]) {
            t->steps[t->count] = k;
            t->table_index[t->count++] = j;
        }
    }
}

int sb_converged_reference_errors(const sb_converged_reference *ref, const sb_engine *core, const sb_scene *s,
                                  double dt, const sb_reference_times *t, const sb_run_result *r, double *max_pos,
                                  double *rms_pos, char *err, size_t err_size)
{
    if (r->status != SB_RUN_OK || r->sample_count != t->count) {
        snprintf(err, err_size, "the comparison run ended early: %s", r->detail);
        return -1;
    }
    double *xref = malloc(sizeof(double) * (ref->dof ? ref->dof : 1));
    if (!xref) {
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    double worst = 0.0, sum2 = 0.0;
    for (size_t c = 0; c < t->count; ++c) {
        const size_t j = t->table_index[c];
        const double delta = (double)t->steps[c] * dt - s->duration * (double)j / SB_REFERENCE_INTERVALS;
        if (sb_converged_reference_at(ref, core, s, j, delta > 0.0 ? delta : 0.0, xref, err, err_size) != 0) {
            free(xref);
            return -1;
        }
        const double *x = r->x + c * r->dof;
        const double e = sb_max_particle_error(x, xref, s->particle_count, s->dim);
        worst = e > worst || e != e ? e : worst;
        for (size_t i = 0; i < r->dof; ++i)
            sum2 += (x[i] - xref[i]) * (x[i] - xref[i]);
    }
    free(xref);
    *max_pos = worst;
    *rms_pos = sqrt(sum2 / (double)(t->count * (s->particle_count ? s->particle_count : 1)));
    return 0;
}

int sb_converged_reference_compare(const sb_converged_reference *ref, const sb_engine *core, const sb_engine *engine,
                                   const char *method, const sb_option *options, size_t option_count,
                                   const sb_scene *s, double dt, double *max_pos, double *rms_pos,
                                   size_t *compared, char *err, size_t err_size)
{
    sb_reference_times t;
    sb_converged_reference_times(s, dt, &t);
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = dt;
    /* the run ends at the step at or after the duration, so any dt will do */
    cfg.duration = (double)t.steps[t.count - 1] * dt;
    cfg.options = options;
    cfg.option_count = option_count;
    cfg.sample_steps = t.steps;
    cfg.sample_step_count = t.count;
    sb_run_result r;
    if (sb_simulate(engine, method, s, &cfg, &r, err, err_size) != 0)
        return -1;
    const int rc = sb_converged_reference_errors(ref, core, s, dt, &t, &r, max_pos, rms_pos, err, err_size);
    sb_run_result_free(&r);
    if (rc == 0)
        *compared = t.count;
    return rc;
}

double sb_converged_reference_size(const sb_converged_reference *ref, const sb_scene *s)
{
    sb_extent e;
    sb_extent_init(&e);
    for (size_t j = 0; j < TABLE_TIMES; ++j)
        sb_extent_add(&e, ref->x + j * ref->dof, s->particle_count, s->dim);
    return sb_extent_scene_size(&e, s);
}

void sb_converged_reference_describe(const sb_converged_reference *ref, char *out, size_t size)
{
    snprintf(out, size, "converged: core rk4 at dt = %.3g s (halving changed positions by %.2g m)", ref->dt,
             ref->change);
}

void sb_converged_reference_free(sb_converged_reference *ref)
{
    free(ref->x);
    free(ref->v);
    ref->x = ref->v = NULL;
}
