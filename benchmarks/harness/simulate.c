/* Running one scene on one engine: stepping, timing, sampling, error. */
#define _POSIX_C_SOURCE 200809L
#include "simulate.h"

#include "plugin_host.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* Factor of the scene size beyond which a run is unbounded (DESIGN.md §6). */
#define SB_UNBOUNDED_FACTOR 10.0

sb_run_config sb_run_config_default(void)
{
    sb_run_config c = {0};
    c.samples = -1;
    c.check_interval = 256;
    return c;
}

const char *sb_run_status_name(sb_run_status s)
{
    switch (s) {
    case SB_RUN_OK: return "ok";
    case SB_RUN_DIVERGED: return "diverged";
    case SB_RUN_UNSTABLE: return "unstable";
    case SB_RUN_SKIPPED: return "skipped";
    case SB_RUN_FAILED: return "failed";
    }
    return "unknown";
}

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000ull + (uint64_t)ts.tv_nsec;
}

double sb_worst_particle_error(const double *x, const double *xref, size_t particles, int dim, size_t *which)
{
    double worst = 0.0;
    size_t at = 0;
    for (size_t i = 0; i < particles; ++i) {
        double e2 = 0.0;
        for (int d = 0; d < dim; ++d) {
            const double e = x[i * (size_t)dim + (size_t)d] - xref[i * (size_t)dim + (size_t)d];
            e2 += e * e;
        }
        /* NaN must count as the worst error, which fmax would drop. */
        if (!(e2 <= worst * worst)) {
            worst = sqrt(e2);
            at = i;
        }
    }
    if (which)
        *which = at;
    return worst;
}

double sb_max_particle_error(const double *x, const double *xref, size_t particles, int dim)
{
    return sb_worst_particle_error(x, xref, particles, dim, NULL);
}

void sb_extent_init(sb_extent *e)
{
    for (int d = 0; d < 3; ++d) {
        e->lo[d] = INFINITY;
        e->hi[d] = -INFINITY;
    }
}

void sb_extent_add(sb_extent *e, const double *x, size_t particles, int dim)
{
    for (size_t i = 0; i < particles; ++i) {
        for (int d = 0; d < dim; ++d) {
            const double c = x[i * (size_t)dim + (size_t)d];
            e->lo[d] = c < e->lo[d] ? c : e->lo[d];
            e->hi[d] = c > e->hi[d] ? c : e->hi[d];
        }
    }
}

double sb_extent_scene_size(const sb_extent *e, const sb_scene *s)
{
    double size = 0.0;
    for (int d = 0; d < s->dim; ++d)
        if (e->hi[d] >= e->lo[d])
            size += (e->hi[d] - e->lo[d]) * (e->hi[d] - e->lo[d]);
    size = sqrt(size);
    for (size_t k = 0; k < s->spring_count; ++k)
        size = s->springs[k].rest > size ? s->springs[k].rest : size;
    return size > 1e-3 ? size : 1e-3;
}

double sb_scene_size(const sb_scene *s, const sb_reference *ref, double duration)
{
    const size_t dim = (size_t)s->dim, dof = s->particle_count * dim;
    double *x = malloc(sizeof(double) * (dof ? dof : 1)), *v = malloc(sizeof(double) * (dof ? dof : 1));
    sb_extent e;
    sb_extent_init(&e);
    if (x && v && ref && ref->form != SB_FORM_NONE) {
        for (int k = 0; k < 1001; ++k) {
            sb_reference_eval(ref, duration * (double)k / 1000.0, x, v);
            sb_extent_add(&e, x, s->particle_count, s->dim);
        }
    } else {
        for (size_t i = 0; i < s->particle_count; ++i)
            sb_extent_add(&e, s->particles[i].x, 1, s->dim);
    }
    free(x);
    free(v);
    return sb_extent_scene_size(&e, s);
}

double sb_free_flight_size(const sb_scene *s, double duration)
{
    /* x0 + v0 t + g t^2 / 2 is a parabola per coordinate: its extent over
     * [0, duration] is that of its ends and its vertex, if inside. */
    sb_extent e;
    sb_extent_init(&e);
    for (size_t i = 0; i < s->particle_count; ++i) {
        const sb_particle *p = &s->particles[i];
        sb_extent_add(&e, p->x, 1, s->dim);
        if (p->fixed)
            continue;
        double at_end[3] = {0, 0, 0};
        for (int d = 0; d < s->dim; ++d) {
            const double g = s->gravity[d], v = p->v[d];
            at_end[d] = p->x[d] + v * duration + 0.5 * g * duration * duration;
            const double vertex_t = g != 0.0 ? -v / g : -1.0;
            if (vertex_t > 0.0 && vertex_t < duration) {
                double at_vertex[3];
                memcpy(at_vertex, p->x, sizeof at_vertex);
                at_vertex[d] = p->x[d] + v * vertex_t + 0.5 * g * vertex_t * vertex_t;
                sb_extent_add(&e, at_vertex, 1, s->dim);
            }
        }
        sb_extent_add(&e, at_end, 1, s->dim);
    }
    return sb_extent_scene_size(&e, s);
}

static int all_finite(const double *a, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(a[i]))
            return 0;
    return 1;
}

static void missing_capabilities(uint64_t missing, char *out, size_t size)
{
    out[0] = '\0';
    for (unsigned b = 0; b < SB_CAP_COUNT; ++b) {
        if (missing & (1ull << b)) {
            if (out[0])
                strncat(out, ", ", size - strlen(out) - 1);
            strncat(out, sb_capability_name(b), size - strlen(out) - 1);
        }
    }
}

/* The bound of DESIGN.md §6, one for every run: against the closed form
 * when the scene has one, else against where each particle started. */
typedef struct checker {
    const sb_scene *scene;
    const sb_reference *ref; /* NULL: no closed form, distance from the start */
    double bound;            /* m */
    double *xref, *vref;     /* the closed form at t, or the start (x(0)) */
} checker;

/* 0: fine; 1: non-finite; 2: beyond the bound. *error gets the distance
 * and *particle the particle it is the largest for. */
static int check_state(const checker *c, const double *x, const double *v, size_t dof, double t,
                       double *error, size_t *particle)
{
    if (!all_finite(x, dof) || !all_finite(v, dof))
        return 1;
    if (c->ref)
        sb_reference_eval(c->ref, t, c->xref, c->vref);
    *error = sb_worst_particle_error(x, c->xref, c->scene->particle_count, c->scene->dim, particle);
    return *error > c->bound ? 2 : 0;
}

/* Re-runs from the start, checking every step, to find the first step in
 * (0, limit] at which the check fails. Engines are deterministic, so this
 * reproduces the timed run without slowing it. Returns the step, or 0. */
static int64_t replay_first_failure(const sb_engine *e, const char *method, const sb_scene *scene,
                                    const sb_run_config *cfg, const checker *c, int64_t limit,
                                    size_t dof, double *error, size_t *particle)
{
    sb_instance *inst = NULL;
    char err[256];
    double *x = malloc(sizeof(double) * (dof ? dof : 1)), *v = malloc(sizeof(double) * (dof ? dof : 1));
    if (!x || !v ||
        e->create(scene, method, cfg->options, cfg->option_count, &inst, err, sizeof err) != SB_OK) {
        free(x), free(v);
        return 0;
    }
    int64_t found = 0;
    for (int64_t k = 1; k <= limit; ++k) {
        if (e->step(inst, cfg->dt, err, sizeof err) != SB_OK)
            break;
        e->read_state(inst, x, v);
        if (check_state(c, x, v, dof, (double)k * cfg->dt, error, particle) != 0) {
            found = k;
            break;
        }
    }
    e->destroy(inst);
    free(x), free(v);
    return found;
}

/* The step of sample i: the configured list, or spread evenly over the run. */
static int64_t sample_step_of(const sb_run_config *cfg, int64_t i, int64_t samples, int64_t steps)
{
    if (cfg->sample_steps)
        return cfg->sample_steps[i];
    return (int64_t)llround((double)i * (double)steps / (double)(samples - 1));
}

void sb_run_result_free(sb_run_result *r)
{
    free(r->t);
    free(r->x);
    free(r->v);
    r->t = r->x = r->v = NULL;
    r->sample_count = 0;
}

int sb_simulate(const sb_engine *e, const char *method, const sb_scene *scene,
                const sb_run_config *cfg, sb_run_result *r, char *err, size_t err_size)
{
    memset(r, 0, sizeof *r);
    const double dt = cfg->dt;
    const double duration = cfg->duration > 0.0 ? cfg->duration : scene->duration;
    if (!(dt > 0.0) || !isfinite(dt)) {
        snprintf(err, err_size, "dt must be a finite number > 0, got %g", dt);
        return -1;
    }
    const double ratio = duration / dt;
    const double steps_d = nearbyint(ratio);
    if (!(steps_d >= 1.0) || fabs(ratio - steps_d) > 1e-9 * steps_d || steps_d > 9e15) {
        snprintf(err, err_size,
                 "duration %.17g s is not a whole number of steps of dt %.17g s (%.17g steps)",
                 duration, dt, ratio);
        return -1;
    }
    const int64_t steps = (int64_t)steps_d;
    int64_t samples = cfg->samples >= 0 ? cfg->samples : scene->samples;
    if (cfg->sample_steps) {
        samples = (int64_t)cfg->sample_step_count;
        for (size_t i = 0; i < cfg->sample_step_count; ++i) {
            if (cfg->sample_steps[i] < 0 || cfg->sample_steps[i] > steps ||
                (i > 0 && cfg->sample_steps[i] <= cfg->sample_steps[i - 1])) {
                snprintf(err, err_size, "sample step %lld (index %zu) is not increasing within [0, %lld]",
                         (long long)cfg->sample_steps[i], i, (long long)steps);
                return -1;
            }
        }
    } else if (samples == 1) {
        snprintf(err, err_size, "samples must be 0 or at least 2 (both ends included), got 1");
        return -1;
    } else if (samples > steps + 1) {
        samples = steps + 1; /* a sample at every step is all there is */
    }
    r->steps = steps;
    r->dt = dt;
    r->duration = duration;

    const size_t dim = (size_t)scene->dim, dof = scene->particle_count * dim;
    r->dof = dof;

    /* Can this engine and method express the scene? */
    const sb_method *m = sb_engine_find_method(e, method);
    if (!m && e->method_count == 0) {
        /* a collision-only engine (FCL): nothing to step, which is a skip */
        r->status = SB_RUN_SKIPPED;
        snprintf(r->detail, sizeof r->detail, "engine %s has no stepping methods: it answers collision queries only",
                 e->name);
        return 0;
    }
    if (!m) {
        snprintf(err, err_size, "engine %s has no method \"%s\" (see: stepbench list methods --engine %s)",
                 e->name, method, e->name);
        return -1;
    }
    const uint64_t missing = sb_scene_needs(scene) & ~(e->capabilities & m->capabilities);
    if (missing) {
        char names[256];
        missing_capabilities(missing, names, sizeof names);
        r->status = SB_RUN_SKIPPED;
        /* a dimension the engine lacks is the reason a reader looks for first */
        const char *only = (missing & SB_CAP_DIM3) && (e->capabilities & SB_CAP_DIM2) ? " (a 2-D engine)"
                           : (missing & SB_CAP_DIM2) && (e->capabilities & SB_CAP_DIM3) ? " (a 3-D engine)"
                                                                                          : "";
        snprintf(r->detail, sizeof r->detail, "engine %s, method %s cannot express: %s%s", e->name,
                 method, names, only);
        return 0;
    }

    if (scene->body_count > 0) {
        /* Engines step bodies and report them (ABI 1.3 read_bodies); the
         * samples, references and bounds of rigid bodies come next (issue 23). */
        r->status = SB_RUN_SKIPPED;
        snprintf(r->detail, sizeof r->detail, "the harness does not measure rigid bodies yet: engine %s steps them "
                 "through the plugin ABI, but no kind samples or judges them", e->name);
        return 0;
    }
    const double sample_bytes = (double)samples * (2.0 * (double)dof + 1.0) * 8.0;
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0 && sample_bytes > 0.5 * (double)pages * (double)page) {
        snprintf(err, err_size, "%lld samples of %zu particles need %.3g GiB; ask for fewer samples",
                 (long long)samples, scene->particle_count, sample_bytes / 1073741824.0);
        return -1;
    }
    const size_t nvec = dof ? dof : 1;
    double *x = malloc(sizeof(double) * nvec), *v = malloc(sizeof(double) * nvec);
    double *xref = malloc(sizeof(double) * nvec), *vref = malloc(sizeof(double) * nvec);
    r->t = malloc(sizeof(double) * (size_t)(samples ? samples : 1));
    r->x = malloc(sizeof(double) * nvec * (size_t)(samples ? samples : 1));
    r->v = malloc(sizeof(double) * nvec * (size_t)(samples ? samples : 1));
    if (!x || !v || !xref || !vref || !r->t || !r->x || !r->v) {
        free(x), free(v), free(xref), free(vref);
        sb_run_result_free(r);
        snprintf(err, err_size, "out of memory for %zu coordinates", dof);
        return -1;
    }

    sb_reference ref;
    const int has_ref = sb_reference_detect(scene, &ref, NULL, 0) != SB_FORM_NONE;
    r->has_reference = has_ref;
    snprintf(r->reference, sizeof r->reference, "%s", has_ref ? sb_reference_describe(&ref) : "none");
    r->scene_size = sb_scene_size(scene, has_ref ? &ref : NULL, duration);
    /* Without a closed form the bound is 10 x the free-flight size from the
     * start (xref holds x(0), read below): a particle thrown off to 1e25 m
     * while the rest settle is unstable, not ok. */
    r->bound_size = has_ref ? r->scene_size : sb_free_flight_size(scene, duration);
    checker chk = {scene, has_ref ? &ref : NULL, SB_UNBOUNDED_FACTOR * r->bound_size, xref, vref};
    const int track_energy = sb_scene_conserves_energy(scene);

    sb_instance *inst = NULL;
    char eerr[512] = "";
    uint64_t t0 = now_ns();
    sb_status st = e->create(scene, method, cfg->options, cfg->option_count, &inst, eerr, sizeof eerr);
    r->setup_ns = now_ns() - t0;
    if (st != SB_OK) {
        /* An engine that finds at create time that it cannot express the
         * scene (a limit no capability bit names) skips it with its reason. */
        r->status = st == SB_ERR_UNSUPPORTED ? SB_RUN_SKIPPED : SB_RUN_FAILED;
        snprintf(r->detail, sizeof r->detail, "%s%s", st == SB_ERR_UNSUPPORTED ? "" : "create failed: ",
                 eerr[0] ? eerr : "no reason given");
        free(x), free(v), free(xref), free(vref);
        return 0;
    }

    double err_sum2 = 0.0;
    size_t err_count = 0;
    double e0 = 0.0;
    int64_t next_sample = 0; /* index of the next sample */
    const int64_t interval = cfg->check_interval > 0 ? cfg->check_interval : 256;
    int64_t k = 0;
    for (;;) {
        /* Checkpoint at step k: read, check, sample. */
        e->read_state(inst, x, v);
        if (k == 0 && !has_ref)
            memcpy(xref, x, sizeof(double) * dof); /* the start each particle is measured from */
        double error = 0.0;
        size_t particle = 0;
        const double t = (double)k * dt;
        const int bad = check_state(&chk, x, v, dof, t, &error, &particle);
        if (k == 0)
            e0 = sb_scene_energy(scene, x, v);
        if (bad) {
            double xe = 0.0;
            size_t xp = 0;
            const int64_t first = replay_first_failure(e, method, scene, cfg, &chk, k, dof, &xe, &xp);
            const int64_t at = first ? first : k;
            if (first)
                error = xe, particle = xp;
            if (bad == 1) {
                r->status = SB_RUN_DIVERGED;
                snprintf(r->detail, sizeof r->detail, "state became non-finite at step %lld (t = %.9g s)",
                         (long long)at, (double)at * dt);
            } else if (has_ref) {
                r->status = SB_RUN_UNSTABLE;
                snprintf(r->detail, sizeof r->detail,
                         "position error %.3g m of particle %zu exceeds %g x the scene size (%.3g m) at step %lld "
                         "(t = %.9g s)",
                         error, particle, SB_UNBOUNDED_FACTOR, r->bound_size, (long long)at, (double)at * dt);
            } else {
                r->status = SB_RUN_UNSTABLE;
                snprintf(r->detail, sizeof r->detail,
                         "particle %zu is %.3g m from its start, beyond %g x the scene's free-flight size "
                         "(%.3g m), at step %lld (t = %.9g s)",
                         particle, error, SB_UNBOUNDED_FACTOR, r->bound_size, (long long)at, (double)at * dt);
            }
            r->steps_taken = at;
            break;
        }
        const int64_t sample_step = next_sample < samples ? sample_step_of(cfg, next_sample, samples, steps) : -1;
        const int is_sample = sample_step == k;
        if (is_sample) {
            const size_t s = r->sample_count++;
            r->t[s] = t;
            memcpy(r->x + s * dof, x, sizeof(double) * dof);
            memcpy(r->v + s * dof, v, sizeof(double) * dof);
            next_sample++;
        }
        if (has_ref && (is_sample || k == steps)) {
            r->max_pos = error > r->max_pos ? error : r->max_pos;
            sb_reference_eval(&ref, t, xref, vref);
            for (size_t i = 0; i < dof; ++i)
                err_sum2 += (x[i] - xref[i]) * (x[i] - xref[i]);
            err_count += scene->particle_count;
        }
        if (track_energy && (is_sample || k == steps) && e0 != 0.0) {
            const double drift = fabs(sb_scene_energy(scene, x, v) - e0) / fabs(e0);
            r->energy_drift = drift > r->energy_drift ? drift : r->energy_drift;
            r->has_energy = 1;
        }
        if (k == steps) {
            r->steps_taken = steps;
            break;
        }
        /* Step, timed, up to the next checkpoint. */
        int64_t stop = k + interval;
        const int64_t following = next_sample < samples ? sample_step_of(cfg, next_sample, samples, steps) : steps;
        stop = following < stop ? following : stop;
        stop = steps < stop ? steps : stop;
        t0 = now_ns();
        for (; k < stop; ++k) {
            st = e->step(inst, dt, eerr, sizeof eerr);
            if (st != SB_OK)
                break;
        }
        r->wall_ns += now_ns() - t0;
        if (st != SB_OK) {
            r->status = SB_RUN_FAILED;
            snprintf(r->detail, sizeof r->detail, "step %lld failed: %s", (long long)k + 1,
                     eerr[0] ? eerr : "no reason given");
            r->steps_taken = k;
            break;
        }
    }
    if (err_count > 0)
        r->rms_pos = sqrt(err_sum2 / (double)err_count);
    if (e->counters) {
        r->counter_count = e->counters(inst, r->counters, 16);
        if (r->counter_count > 16)
            r->counter_count = 16;
    }
    e->destroy(inst);
    free(x), free(v), free(xref), free(vref);
    return 0;
}
