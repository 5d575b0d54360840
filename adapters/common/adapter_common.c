/* Shared adapter helpers. */
#define _POSIX_C_SOURCE 200809L
#include "adapter_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stepbench/forces.h"
#include "stepbench/text_number.h"

void sb_adapter_scene_forces(const sb_scene *s, const double *x, const double *v, double *force)
{
    const size_t dim = (size_t)s->dim, dof = s->particle_count * dim;
    for (size_t i = 0; i < dof; ++i)
        force[i] = 0.0;
    if (s->drag > 0.0)
        for (size_t i = 0; i < s->particle_count; ++i)
            for (size_t d = 0; d < dim && !s->particles[i].fixed; ++d)
                force[i * dim + d] = -s->drag * v[i * dim + d];
    for (size_t k = 0; k < s->spring_count; ++k) {
        const sb_spring *sp = &s->springs[k];
        double f[3];
        sb_spring_force(sp, s->dim, x + sp->a * dim, x + sp->b * dim, v + sp->a * dim, v + sp->b * dim, f);
        for (size_t d = 0; d < dim; ++d) {
            if (!s->particles[sp->a].fixed)
                force[sp->a * dim + d] += f[d];
            if (!s->particles[sp->b].fixed)
                force[sp->b * dim + d] -= f[d];
        }
    }
}

int sb_adapter_option_positive(const sb_option *o, double *out, char *err, size_t err_size)
{
    if (sb_text_to_number(o->value, 1, out) != 0) {
        snprintf(err, err_size, "option %s: expected a finite number > 0, got \"%s\"", o->name, o->value);
        return -1;
    }
    return 0;
}

int sb_adapter_option_count(const sb_option *o, int *out, char *err, size_t err_size)
{
    long long x;
    if (sb_text_to_integer(o->value, 1, 1000000, &x) != 0) {
        snprintf(err, err_size, "option %s: expected an integer in [1, 1000000], got \"%s\"", o->name, o->value);
        return -1;
    }
    *out = (int)x;
    return 0;
}

int sb_adapter_option_on_off(const sb_option *o, int *out, char *err, size_t err_size)
{
    if (strcmp(o->value, "on") != 0 && strcmp(o->value, "off") != 0) {
        snprintf(err, err_size, "option %s: expected on or off, got \"%s\"", o->name, o->value);
        return -1;
    }
    *out = o->value[1] == 'n';
    return 0;
}

int sb_adapter_spheres_overlap(const double *c, const double *r, int dim, uint32_t i, uint32_t j)
{
    double d2 = 0.0;
    for (int k = 0; k < dim; ++k)
        d2 += (c[i * (size_t)dim + (size_t)k] - c[j * (size_t)dim + (size_t)k]) *
              (c[i * (size_t)dim + (size_t)k] - c[j * (size_t)dim + (size_t)k]);
    const double reach = r[i] + r[j];
    return d2 < reach * reach;
}

int sb_adapter_push_pair(sb_pair_output *out, uint32_t i, uint32_t j)
{
    if (out->count == out->capacity && out->grow(out, out->capacity ? 2 * out->capacity : 1024) != 0)
        return -1;
    out->pairs[2 * out->count] = i < j ? i : j;
    out->pairs[2 * out->count + 1] = i < j ? j : i;
    out->count++;
    return 0;
}

uint64_t sb_adapter_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000ull + (uint64_t)ts.tv_nsec;
}

sb_status sb_adapter_pairs_done(sb_pair_output *out, size_t n, int failed, uint64_t t0, uint64_t t1, uint64_t t2,
                                double candidates, char *err, size_t err_size)
{
    if (failed) {
        snprintf(err, err_size, "out of memory for the pairs of %zu spheres", n);
        return SB_ERR_NOMEM;
    }
    out->build_ns = t1 - t0;
    out->query_ns = t2 - t1;
    out->counter_count = 1;
    out->counters[0].name = "candidates";
    out->counters[0].value = candidates;
    return SB_OK;
}
