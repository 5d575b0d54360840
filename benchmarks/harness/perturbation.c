/* How a perturbation of the start grows (perturbation.h). */
#include "perturbation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "body_measures.h"
#include "simulate.h"
#include "stability_theory.h"
#include "stepbench/quaternion.h"
#include "state_hash.h"
#include "stepbench/reference.h"

sb_particle *sb_perturbed_particles(const sb_scene *s, double delta)
{
    sb_particle *p = malloc(sizeof(sb_particle) * (s->particle_count + 1));
    if (!p)
        return NULL;
    if (s->particle_count) /* a body scene has none, and its particles pointer may be NULL */
        memcpy(p, s->particles, sizeof(sb_particle) * s->particle_count);
    for (size_t i = 0; i < s->particle_count; ++i) {
        if (p[i].fixed)
            continue;
        for (int d = 0; d < s->dim; ++d)
            if (!sb_scene_axis_is_flat(s, d))
                p[i].x[d] += delta * (0.5 + 0.5 * sin(1.0 + 3.0 * (double)i + (double)d));
    }
    return p;
}

sb_body *sb_perturbed_bodies(const sb_scene *s, double delta)
{
    sb_body *b = malloc(sizeof(sb_body) * (s->body_count + 1));
    if (!b)
        return NULL;
    if (s->body_count)
        memcpy(b, s->bodies, sizeof(sb_body) * s->body_count);
    for (size_t i = 0; i < s->body_count; ++i) {
        /* a turn of delta / arm: the axis tips the harness follows move by delta */
        double axis[3] = {0.0, 0.0, 1.0};
        if (s->dim == 3)
            for (int d = 0; d < 3; ++d)
                axis[d] = 0.5 + 0.5 * sin(1.0 + 3.0 * (double)i + (double)d);
        const double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
        const double half = 0.5 * delta / SB_BODY_ARM;
        const double turn[4] = {cos(half), sin(half) * axis[0] / n, sin(half) * axis[1] / n, sin(half) * axis[2] / n};
        double q[4];
        sb_quat_mul(turn, s->bodies[i].q, q);
        memcpy(b[i].q, q, sizeof q);
    }
    return b;
}

size_t sb_growth_sample_steps(int64_t steps, int64_t *out)
{
    if (steps + 1 <= SB_GROWTH_SAMPLES) {
        for (int64_t k = 0; k <= steps; ++k)
            out[k] = k;
        return (size_t)steps + 1;
    }
    /* Stretch i = [i, i + 1) * steps / (N - 1) for the N - 2 inner samples;
     * a fixed hash picks the step inside it, so every run of the same
     * length samples the same steps (the two runs compared must). */
    const size_t n = SB_GROWTH_SAMPLES;
    out[0] = 0;
    for (size_t i = 1; i + 1 < n; ++i) {
        const double lo = (double)i * (double)steps / (double)(n - 1);
        const double width = (double)steps / (double)(n - 1);
        const uint64_t h = sb_fnv1a(SB_FNV1A_OFFSET, &i, sizeof i);
        const double u = (double)(h >> 11) / 9007199254740992.0; /* [0, 1) */
        int64_t k = (int64_t)floor(lo + u * width);
        if (k <= out[i - 1])
            k = out[i - 1] + 1;
        out[i] = k;
    }
    out[n - 1] = steps > out[n - 2] ? steps : out[n - 2] + 1;
    return n;
}

/* Largest of a[from, to). */
static double envelope(const double *a, size_t from, size_t to)
{
    double m = 0.0;
    for (size_t k = from; k < to; ++k)
        m = a[k] > m || a[k] != a[k] ? a[k] : m;
    return m;
}

static sb_growth growth_of_distances(const double *delta, size_t n, const int64_t *steps)
{
    sb_growth g = {0.0, 0.0, 0.0, 1.0};
    if (n < 3)
        return g;
    g.apart = envelope(delta, 0, n);
    const size_t third = n / 3;
    const double first = envelope(delta, 0, third), last = envelope(delta, n - third, n);
    g.span_steps = 0.5 * (double)(steps[n - third] + steps[n - 1]) - 0.5 * (double)(steps[0] + steps[third - 1]);
    if (first > 0.0 && last > 0.0 && isfinite(first) && isfinite(last)) {
        g.growth = log(last / first);
    } else if (!(last <= first)) {
        g.growth = INFINITY; /* from nothing (or a NaN) to something: growth without measure */
    } else if (first > 0.0) {
        g.growth = -INFINITY; /* decayed below what a double holds */
    }
    g.per_step = g.span_steps > 0.0 ? exp(g.growth / g.span_steps) : 1.0;
    return g;
}

sb_growth sb_growth_of(const double *xa, const double *xb, size_t samples, size_t dof, const sb_scene *s,
                       const int64_t *steps)
{
    double *delta = malloc(sizeof(double) * (samples ? samples : 1));
    sb_growth g = {INFINITY, INFINITY, 0.0, INFINITY};
    if (!delta)
        return g;
    for (size_t k = 0; k < samples; ++k)
        delta[k] = sb_max_particle_error(xa + k * dof, xb + k * dof, sb_scene_point_count(s), s->dim);
    g = growth_of_distances(delta, samples, steps);
    free(delta);
    return g;
}

/* The same for rigid bodies: their closed forms' points (body_measures.h). */
static int body_growth_of_closed_form(const sb_scene *s, const sb_scene *near, double dt, const int64_t *steps,
                                      size_t samples, sb_growth *own)
{
    const double duration = samples ? (double)steps[samples - 1] * dt : 0.0;
    sb_body_truth a, b;
    sb_body_truth_prepare(s, duration, &a);
    sb_body_truth_prepare(near, duration, &b);
    const size_t points = sb_scene_point_count(s), dof = points * (size_t)s->dim;
    double *xa = malloc(sizeof(double) * dof), *xb = malloc(sizeof(double) * dof), *v = malloc(sizeof(double) * dof);
    sb_body_state *st = malloc(sizeof *st * s->body_count);
    double *delta = malloc(sizeof(double) * (samples ? samples : 1));
    int rc = a.has && b.has && xa && xb && v && st && delta ? 0 : -1;
    for (size_t k = 0; rc == 0 && k < samples; ++k) {
        const double t = (double)steps[k] * dt;
        sb_body_reference_eval(&a.ref, t, st);
        sb_body_points(s, st, xa, v);
        sb_body_reference_eval(&b.ref, t, st);
        sb_body_points(near, st, xb, v);
        delta[k] = sb_max_particle_error(xa, xb, points, s->dim);
    }
    if (rc == 0)
        *own = growth_of_distances(delta, samples, steps);
    sb_body_truth_free(&a);
    sb_body_truth_free(&b);
    free(xa), free(xb), free(v), free(st), free(delta);
    return rc;
}

int sb_growth_of_closed_form(const sb_scene *s, const sb_scene *near, double dt, const int64_t *steps,
                             size_t samples, sb_growth *own)
{
    if (s->body_count > 0)
        return body_growth_of_closed_form(s, near, dt, steps, samples, own);
    sb_reference a, b;
    if (sb_reference_detect(s, &a, NULL, 0) == SB_FORM_NONE || sb_reference_detect(near, &b, NULL, 0) == SB_FORM_NONE)
        return -1;
    const size_t dof = s->particle_count * (size_t)s->dim, n = dof ? dof : 1;
    double *xa = malloc(sizeof(double) * n), *xb = malloc(sizeof(double) * n);
    double *va = malloc(sizeof(double) * n), *delta = malloc(sizeof(double) * (samples ? samples : 1));
    int rc = xa && xb && va && delta ? 0 : -1;
    for (size_t k = 0; rc == 0 && k < samples; ++k) {
        const double t = (double)steps[k] * dt;
        sb_reference_eval(&a, t, xa, va);
        sb_reference_eval(&b, t, xb, va);
        delta[k] = sb_max_particle_error(xa, xb, s->particle_count, s->dim);
    }
    if (rc == 0)
        *own = growth_of_distances(delta, samples, steps);
    free(xa), free(xb), free(va), free(delta);
    return rc;
}
