/* How a perturbation of the start grows (perturbation.h). */
#include "perturbation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stability_theory.h"
#include "state_hash.h"
#include "stepbench/reference.h"

sb_particle *sb_perturbed_particles(const sb_scene *s, double delta)
{
    sb_particle *p = malloc(sizeof(sb_particle) * (s->particle_count + 1));
    if (!p)
        return NULL;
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
        delta[k] = sb_max_particle_error(xa + k * dof, xb + k * dof, s->particle_count, s->dim);
    g = growth_of_distances(delta, samples, steps);
    free(delta);
    return g;
}

int sb_growth_of_closed_form(const sb_scene *s, const sb_scene *near, double dt, const int64_t *steps,
                             size_t samples, sb_growth *own)
{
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
