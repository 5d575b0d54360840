/* Running one scene on one engine: stepping, timing, sampling, error. */
#define _POSIX_C_SOURCE 200809L
#include "simulate.h"

#include "body_measures.h"
#include "plugin_host.h"
#include "stepbench/body_reference.h"
#include "stepbench/quaternion.h"
#include "stepbench/rigid_body.h"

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

/* The extent of x0 + v0 t + g t^2 / 2 over [0, duration]: a parabola per
 * coordinate, so its ends and its vertex, if inside. */
static void add_free_flight(sb_extent *e, const double x0[3], const double v0[3], const sb_scene *s, double duration)
{
    sb_extent_add(e, x0, 1, s->dim);
    double at_end[3] = {0, 0, 0};
    for (int d = 0; d < s->dim; ++d) {
        const double g = s->gravity[d], v = v0[d];
        at_end[d] = x0[d] + v * duration + 0.5 * g * duration * duration;
        const double vertex_t = g != 0.0 ? -v / g : -1.0;
        if (vertex_t > 0.0 && vertex_t < duration) {
            double at_vertex[3] = {x0[0], x0[1], x0[2]};
            at_vertex[d] = x0[d] + v * vertex_t + 0.5 * g * vertex_t * vertex_t;
            sb_extent_add(e, at_vertex, 1, s->dim);
        }
    }
    sb_extent_add(e, at_end, 1, s->dim);
}

/* Each body's start as plugin.h's state. */
static void body_starts(const sb_scene *s, sb_body_state *out)
{
    for (size_t i = 0; i < s->body_count; ++i)
        out[i] = sb_body_start(&s->bodies[i]);
}

double sb_free_flight_size(const sb_scene *s, double duration)
{
    sb_extent e;
    sb_extent_init(&e);
    for (size_t i = 0; i < s->particle_count; ++i) {
        const sb_particle *p = &s->particles[i];
        if (p->fixed)
            sb_extent_add(&e, p->x, 1, s->dim);
        else
            add_free_flight(&e, p->x, p->v, s, duration);
    }
    /* a body's points (its centre and axis tips) thrown with their start velocities */
    const size_t dim = (size_t)s->dim, points = s->body_count * (1 + dim);
    sb_body_state *st = malloc(sizeof *st * (s->body_count ? s->body_count : 1));
    double *x = malloc(sizeof(double) * dim * (points ? points : 1)), *v = malloc(sizeof(double) * dim * (points ? points : 1));
    if (st && x && v) {
        body_starts(s, st);
        sb_body_points(s, st, x, v);
        for (size_t k = 0; k < points; ++k) {
            double xk[3] = {0, 0, 0}, vk[3] = {0, 0, 0};
            memcpy(xk, x + k * dim, sizeof(double) * dim);
            memcpy(vk, v + k * dim, sizeof(double) * dim);
            add_free_flight(&e, xk, vk, s, duration);
        }
    }
    free(st), free(x), free(v);
    return sb_extent_scene_size(&e, s);
}

void sb_body_truth_prepare(const sb_scene *s, double duration, sb_body_truth *truth)
{
    memset(truth, 0, sizeof *truth);
    if (sb_body_reference_detect(s, duration, &truth->ref, NULL, 0) == SB_BODY_FORM_NONE)
        return;
    /* the extent of the closed form's points over the run, 1001 times */
    const size_t dim = (size_t)s->dim, points = sb_scene_point_count(s);
    double *x = malloc(sizeof(double) * dim * points), *v = malloc(sizeof(double) * dim * points);
    sb_body_state *st = malloc(sizeof *st * s->body_count);
    if (!x || !v || !st) {
        free(x), free(v), free(st);
        sb_body_reference_free(&truth->ref);
        return;
    }
    sb_extent e;
    sb_extent_init(&e);
    for (int k = 0; k < 1001; ++k) {
        sb_body_reference_eval(&truth->ref, duration * (double)k / 1000.0, st);
        sb_body_points(s, st, x + s->particle_count * dim, v + s->particle_count * dim);
        sb_extent_add(&e, x, points, s->dim);
    }
    free(x), free(v), free(st);
    truth->scene_size = sb_extent_scene_size(&e, s);
    truth->has = 1;
}

void sb_body_truth_free(sb_body_truth *truth)
{
    if (truth->has)
        sb_body_reference_free(&truth->ref);
    truth->has = 0;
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

/* What a run reads: the particles (read_state) and the bodies (read_bodies,
 * ABI 1.3) turned into the points body_measures.h follows. */
typedef struct observer {
    const sb_engine *engine;
    const sb_scene *scene;
    sb_body_state *bodies;  /* body_count: the last read-back */
} observer;

static void read_points(const observer *o, sb_instance *inst, double *x, double *v)
{
    const sb_scene *s = o->scene;
    const size_t particles = s->particle_count * (size_t)s->dim;
    if (s->particle_count)
        o->engine->read_state(inst, x, v);
    if (s->body_count) {
        o->engine->read_bodies(inst, o->bodies);
        sb_body_points(s, o->bodies, x + particles, v + particles);
    }
}

/* The bound of DESIGN.md §6, one for every run: against the closed form
 * when the scene has one, else against where each point started. */
typedef struct checker {
    const sb_scene *scene;
    const sb_reference *ref;            /* particles' closed form, or NULL */
    const sb_body_reference *body_ref;  /* bodies' closed form, or NULL */
    sb_body_state *ref_bodies;          /* body_count: the bodies' closed form at t */
    double bound;                       /* m */
    double *xref, *vref;                /* the closed form's points at t, or the start (x(0)) */
    /* bodies: a rotation that runs away keeps its axis tips within 2 m
     * (q stays unit), so the bound on them is the energy's growth */
    const sb_body_state *bodies;        /* the observer's last read-back */
    double energy0, energy_bound;       /* J; energy_bound 0: not checked */
} checker;

/* The closed form's points at t into c->xref, c->vref. */
static void reference_points(const checker *c, double t)
{
    if (c->ref)
        sb_reference_eval(c->ref, t, c->xref, c->vref);
    if (c->body_ref) {
        const size_t particles = c->scene->particle_count * (size_t)c->scene->dim;
        sb_body_reference_eval(c->body_ref, t, c->ref_bodies);
        sb_body_points(c->scene, c->ref_bodies, c->xref + particles, c->vref + particles);
    }
}

/* 0: fine; 1: non-finite; 2: beyond the bound; 3: the bodies' energy grew
 * beyond its bound. *error gets the distance (3: the energy) and *point
 * the point it is the largest for. */
static int check_state(const checker *c, const double *x, const double *v, size_t dof, double t,
                       double *error, size_t *point)
{
    if (!all_finite(x, dof) || !all_finite(v, dof))
        return 1;
    if (c->ref || c->body_ref)
        reference_points(c, t);
    *error = sb_worst_particle_error(x, c->xref, sb_scene_point_count(c->scene), c->scene->dim, point);
    if (*error > c->bound)
        return 2;
    if (c->energy_bound > 0.0) {
        const double energy = sb_bodies_energy(c->scene, c->bodies);
        if (!(energy - c->energy0 <= c->energy_bound)) {
            *error = energy;
            return 3;
        }
    }
    return 0;
}

/* Re-runs from the start, checking every step, to find the first step in
 * (0, limit] at which the check fails. Engines are deterministic, so this
 * reproduces the timed run without slowing it. Returns the step, or 0. */
static int64_t replay_first_failure(const observer *o, const char *method, const sb_run_config *cfg,
                                    const checker *c, int64_t limit, size_t dof, double *error, size_t *point)
{
    const sb_engine *e = o->engine;
    sb_instance *inst = NULL;
    char err[256];
    double *x = malloc(sizeof(double) * (dof ? dof : 1)), *v = malloc(sizeof(double) * (dof ? dof : 1));
    if (!x || !v ||
        e->create(o->scene, method, cfg->options, cfg->option_count, &inst, err, sizeof err) != SB_OK) {
        free(x), free(v);
        return 0;
    }
    int64_t found = 0;
    for (int64_t k = 1; k <= limit; ++k) {
        if (e->step(inst, cfg->dt, err, sizeof err) != SB_OK)
            break;
        read_points(o, inst, x, v);
        if (check_state(c, x, v, dof, (double)k * cfg->dt, error, point) != 0) {
            found = k;
            break;
        }
    }
    e->destroy(inst);
    free(x), free(v);
    return found;
}

/* Where a point of a run is: "particle 3", or "body 2's centre" /
 * "body 2's y axis tip". */
static void describe_point(const sb_scene *s, size_t point, char *out, size_t size)
{
    if (point < s->particle_count) {
        snprintf(out, size, "particle %zu", point);
        return;
    }
    const size_t per_body = 1 + (size_t)s->dim, k = point - s->particle_count;
    static const char *const tips[] = {"centre", "x axis tip", "y axis tip", "z axis tip"};
    snprintf(out, size, "body %zu's %s", k / per_body, tips[k % per_body]);
}

/* The step of sample i: the configured list, or spread evenly over the run. */
static int64_t sample_step_of(const sb_run_config *cfg, int64_t i, int64_t samples, int64_t steps)
{
    if (cfg->sample_steps)
        return cfg->sample_steps[i];
    return (int64_t)llround((double)i * (double)steps / (double)(samples - 1));
}

double sb_run_sample_energy(const sb_scene *s, const sb_run_result *r, size_t k)
{
    const double particles = sb_scene_energy(s, r->x + k * r->dof, r->v + k * r->dof);
    return s->body_count ? particles + sb_bodies_energy(s, r->bodies + k * s->body_count) : particles;
}

void sb_run_result_free(sb_run_result *r)
{
    free(r->t);
    free(r->x);
    free(r->v);
    free(r->bodies);
    r->t = r->x = r->v = NULL;
    r->bodies = NULL;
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

    const size_t dim = (size_t)scene->dim, dof = sb_scene_point_count(scene) * dim;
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

    if (scene->body_count > 0 && !e->read_bodies) {
        r->status = SB_RUN_SKIPPED;
        snprintf(r->detail, sizeof r->detail, "engine %s claims rigid bodies but cannot read them back (no read_bodies)",
                 e->name);
        return 0;
    }
    const double sample_bytes = (double)samples * (2.0 * (double)dof + 1.0) * 8.0;
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0 && sample_bytes > 0.5 * (double)pages * (double)page) {
        snprintf(err, err_size, "%lld samples of %zu particles need %.3g GiB; ask for fewer samples",
                 (long long)samples, scene->particle_count, sample_bytes / 1073741824.0);
        return -1;
    }
    const size_t nvec = dof ? dof : 1, nbody = scene->body_count ? scene->body_count : 1;
    double *x = malloc(sizeof(double) * nvec), *v = malloc(sizeof(double) * nvec);
    double *xref = malloc(sizeof(double) * nvec), *vref = malloc(sizeof(double) * nvec);
    sb_body_state *bodies = malloc(sizeof *bodies * nbody), *ref_bodies = malloc(sizeof *ref_bodies * nbody);
    r->t = malloc(sizeof(double) * (size_t)(samples ? samples : 1));
    r->x = malloc(sizeof(double) * nvec * (size_t)(samples ? samples : 1));
    r->v = malloc(sizeof(double) * nvec * (size_t)(samples ? samples : 1));
    r->body_count = scene->body_count;
    r->bodies = malloc(sizeof(sb_body_state) * nbody * (size_t)(samples ? samples : 1));
    if (!x || !v || !xref || !vref || !bodies || !ref_bodies || !r->t || !r->x || !r->v || !r->bodies) {
        free(x), free(v), free(xref), free(vref), free(bodies), free(ref_bodies);
        sb_run_result_free(r);
        snprintf(err, err_size, "out of memory for %zu coordinates", dof);
        return -1;
    }
    const observer obs = {e, scene, bodies};

    /* The closed form: the bodies' (body_reference.h) in a scene with
     * bodies, else the particles' (reference.h). */
    sb_reference ref;
    sb_body_truth own_truth = {0};
    const sb_body_truth *truth = cfg->body_truth;
    if (scene->body_count > 0 && !truth) {
        sb_body_truth_prepare(scene, duration, &own_truth);
        truth = &own_truth;
    }
    const int has_body_ref = truth && truth->has;
    const sb_body_reference *body_ref = has_body_ref ? &truth->ref : NULL;
    const int has_particle_ref = scene->body_count == 0 && sb_reference_detect(scene, &ref, NULL, 0) != SB_FORM_NONE;
    const int has_ref = has_body_ref || has_particle_ref;
    r->has_reference = has_ref;
    snprintf(r->reference, sizeof r->reference, "%s",
             has_body_ref ? sb_body_reference_describe(body_ref) : has_particle_ref ? sb_reference_describe(&ref)
                                                                                      : "none");
    checker chk = {scene, has_particle_ref ? &ref : NULL, body_ref, ref_bodies, 0.0, xref, vref, NULL, 0.0, 0.0};
    if (has_body_ref) {
        r->scene_size = truth->scene_size;
    } else {
        r->scene_size = sb_scene_size(scene, has_particle_ref ? &ref : NULL, duration);
    }
    /* Without a closed form the bound is 10 x the free-flight size from the
     * start (xref holds x(0), read below): a particle thrown off to 1e25 m
     * while the rest settle is unstable, not ok. */
    r->bound_size = has_ref ? r->scene_size : sb_free_flight_size(scene, duration);
    chk.bound = SB_UNBOUNDED_FACTOR * r->bound_size;
    if (scene->body_count > 0) {
        body_starts(scene, ref_bodies);
        chk.bodies = bodies;
        chk.energy0 = sb_bodies_energy(scene, ref_bodies);
        r->energy_scale = sb_bodies_energy_scale(scene, ref_bodies);
        chk.energy_bound = SB_UNBOUNDED_FACTOR * r->energy_scale;
    }
    const int track_energy = sb_scene_conserves_energy(scene);
    /* the flip of body 0 about its intermediate axis, where the closed form has one */
    int flip_axis = -1;
    r->first_flip = r->reference_flip = -1.0;
    if (has_body_ref && body_ref->form == SB_BODY_FORM_TORQUE_FREE && body_ref->rotors[0].kind == 2) {
        flip_axis = sb_torque_free_flip_axis(&body_ref->rotors[0].tf);
        r->reference_flip = sb_torque_free_first_flip(&body_ref->rotors[0].tf);
    }
    double spin0[3] = {0, 0, 0}, last_flip_w = 0.0, last_flip_t = 0.0, along0 = 0.0, along_scale = 0.0;
    /* contacts exert torques: only free bodies without them keep their spin */
    r->has_momentum = scene->body_count > 0 && scene->joint_count == 0 && !sb_scene_has_body_contacts(scene);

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
        free(x), free(v), free(xref), free(vref), free(bodies), free(ref_bodies);
        sb_body_truth_free(&own_truth);
        return 0;
    }

    double err_sum2 = 0.0;
    size_t err_count = 0;
    double e0 = 0.0;
    int64_t next_sample = 0; /* index of the next sample */
    int64_t interval = cfg->check_interval > 0 ? cfg->check_interval : 256;
    if (flip_axis >= 0 && interval > 16)
        interval = 16; /* the flip is read at checkpoints: every 16 steps keeps its interpolation to ~1e-5 s */
    int64_t k = 0;
    for (;;) {
        /* Checkpoint at step k: read, check, sample. */
        read_points(&obs, inst, x, v);
        if (k == 0 && !has_ref)
            memcpy(xref, x, sizeof(double) * dof); /* the start each point is measured from */
        double error = 0.0;
        size_t particle = 0;
        const double t = (double)k * dt;
        const int bad = check_state(&chk, x, v, dof, t, &error, &particle);
        if (k == 0) {
            e0 = sb_scene_energy(scene, x, v) + (scene->body_count ? sb_bodies_energy(scene, bodies) : 0.0);
            if (scene->body_count) {
                sb_bodies_spin(scene, bodies, spin0);
                r->has_axial_momentum = sb_bodies_axial_momentum(scene, bodies, &along0, &along_scale) &&
                                        along_scale > 0.0;
            }
        }
        if (flip_axis >= 0 && !bad) {
            /* the first sign change of w on the flip axis, interpolated between checkpoints */
            const double w = sb_rigid_from_body_state(&scene->bodies[0], &bodies[0]).state.omega[flip_axis];
            if (k > 0 && r->first_flip < 0.0 && last_flip_w > 0.0 && w <= 0.0)
                r->first_flip = last_flip_t + (t - last_flip_t) * last_flip_w / (last_flip_w - w);
            last_flip_w = w;
            last_flip_t = t;
        }
        if (bad) {
            double xe = 0.0;
            size_t xp = 0;
            const int64_t first = replay_first_failure(&obs, method, cfg, &chk, k, dof, &xe, &xp);
            const int64_t at = first ? first : k;
            if (first)
                error = xe, particle = xp;
            if (bad == 3) {
                r->status = SB_RUN_UNSTABLE;
                snprintf(r->detail, sizeof r->detail,
                         "the bodies' energy grew from %.6g J to %.3g J, beyond %g x the scene's energy scale "
                         "(%.3g J), at step %lld (t = %.9g s)",
                         chk.energy0, error, SB_UNBOUNDED_FACTOR, r->energy_scale, (long long)at, (double)at * dt);
            } else if (bad == 1) {
                r->status = SB_RUN_DIVERGED;
                snprintf(r->detail, sizeof r->detail, "state became non-finite at step %lld (t = %.9g s)",
                         (long long)at, (double)at * dt);
            } else if (has_ref) {
                char where[64];
                describe_point(scene, particle, where, sizeof where);
                r->status = SB_RUN_UNSTABLE;
                snprintf(r->detail, sizeof r->detail,
                         "position error %.3g m of %s exceeds %g x the scene size (%.3g m) at step %lld "
                         "(t = %.9g s)",
                         error, where, SB_UNBOUNDED_FACTOR, r->bound_size, (long long)at, (double)at * dt);
            } else {
                char where[64];
                describe_point(scene, particle, where, sizeof where);
                r->status = SB_RUN_UNSTABLE;
                snprintf(r->detail, sizeof r->detail,
                         "%s is %.3g m from its start, beyond %g x the scene's free-flight size "
                         "(%.3g m), at step %lld (t = %.9g s)",
                         where, error, SB_UNBOUNDED_FACTOR, r->bound_size, (long long)at, (double)at * dt);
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
            memcpy(r->bodies + s * scene->body_count, bodies, sizeof(sb_body_state) * scene->body_count);
            next_sample++;
        }
        if (has_ref && (is_sample || k == steps)) {
            r->max_pos = error > r->max_pos ? error : r->max_pos;
            reference_points(&chk, t);
            for (size_t i = 0; i < dof; ++i)
                err_sum2 += (x[i] - xref[i]) * (x[i] - xref[i]);
            err_count += sb_scene_point_count(scene);
            for (size_t b = 0; b < (has_body_ref ? scene->body_count : 0); ++b) {
                const double angle = sb_quat_angle_between(bodies[b].q, ref_bodies[b].q);
                r->max_angle = angle > r->max_angle ? angle : r->max_angle;
            }
        }
        if (track_energy && (is_sample || k == steps) && (scene->body_count ? r->energy_scale > 0.0 : e0 != 0.0)) {
            const double energy = sb_scene_energy(scene, x, v) + (scene->body_count ? sb_bodies_energy(scene, bodies) : 0.0);
            const double drift = fabs(energy - e0) / (scene->body_count ? r->energy_scale : fabs(e0));
            r->energy_drift = drift > r->energy_drift ? drift : r->energy_drift;
            r->has_energy = 1;
        }
        if (scene->body_count && (is_sample || k == steps)) {
            const sb_joint_drift jd = sb_bodies_joint_drift(scene, bodies);
            r->joint_gap = jd.anchor_gap > r->joint_gap ? jd.anchor_gap : r->joint_gap;
            r->joint_axis_angle = jd.axis_angle > r->joint_axis_angle ? jd.axis_angle : r->joint_axis_angle;
            if (r->has_momentum) {
                double spin[3];
                sb_bodies_spin(scene, bodies, spin);
                const double n0 = sqrt(spin0[0] * spin0[0] + spin0[1] * spin0[1] + spin0[2] * spin0[2]);
                const double n = sqrt(spin[0] * spin[0] + spin[1] * spin[1] + spin[2] * spin[2]);
                const double drift = n0 > 0.0 ? fabs(n / n0 - 1.0) : n, turn = n0 > 0.0 ? sb_vector_angle(spin0, spin) : 0.0;
                r->momentum_drift = drift > r->momentum_drift ? drift : r->momentum_drift;
                r->momentum_angle = turn > r->momentum_angle ? turn : r->momentum_angle;
            }
            double along, size;
            if (r->has_axial_momentum && sb_bodies_axial_momentum(scene, bodies, &along, &size)) {
                const double drift = fabs(along - along0) / along_scale;
                r->axial_momentum_drift = drift > r->axial_momentum_drift ? drift : r->axial_momentum_drift;
            }
        }
        if (k == steps) {
            r->steps_taken = steps;
            if (sb_scene_has_body_contacts(scene)) {
                r->has_contact = 1;
                r->contact = sb_contact_outcome_of(scene, bodies, t);
                /* a box or ball from rest at one acceleration all along: its closed form's */
                if (has_body_ref && isinf(body_ref->t1) && scene->bodies[0].v[0] == 0.0 &&
                    scene->bodies[0].v[1] == 0.0 && scene->bodies[0].v[2] == 0.0 &&
                    (body_ref->form == SB_BODY_FORM_BOX_ON_PLANE || body_ref->form == SB_BODY_FORM_SPHERE_ON_PLANE))
                    r->contact.reference_acceleration = sqrt(body_ref->a1[0] * body_ref->a1[0] +
                                                             body_ref->a1[1] * body_ref->a1[1] +
                                                             body_ref->a1[2] * body_ref->a1[2]);
            }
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
    free(x), free(v), free(xref), free(vref), free(bodies), free(ref_bodies);
    sb_body_truth_free(&own_truth);
    return 0;
}
