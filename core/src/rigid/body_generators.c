/* Rigid-body scene generators: a pyramid of boxes and a rain of boxes
 * (body_generators.h). Deterministic for a seed on every IEEE-754 machine:
 * integer arithmetic, +, -, *, / and sqrt only. */
#include "body_generators.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body_load.h"
#include "../splitmix.h"

sb_pyramid_params sb_pyramid_params_default(void)
{
    return (sb_pyramid_params){.base = 10, .side = 1.0, .gap = 0.0, .mass = 1.0};
}

sb_box_rain_params sb_box_rain_params_default(void)
{
    return (sb_box_rain_params){.n = 100, .seed = 1, .side = 0.2, .width = 2.0, .height = 1.0, .mass = 1.0};
}

/* n bodies, each a box of that side and mass at rest, unturned. */
static int alloc_boxes(sb_scene *s, size_t n, double side, double mass, char *err, size_t err_size)
{
    s->bodies = calloc(n, sizeof *s->bodies);
    if (!s->bodies) {
        snprintf(err, err_size, "out of memory for %zu bodies", n);
        return -1;
    }
    s->body_count = n;
    for (size_t i = 0; i < n; ++i) {
        sb_body *b = &s->bodies[i];
        b->mass = mass;
        b->shape.type = SB_SHAPE_BOX;
        for (int d = 0; d < s->dim; ++d)
            b->shape.half_extents[d] = 0.5 * side;
        sb_shape_inertia(&b->shape, s->dim, mass, b->inertia);
        b->inertia_frame[0] = 1.0;
        b->q[0] = 1.0;
    }
    return 0;
}

int sb_generate_pyramid(const sb_pyramid_params *p, sb_scene *s, char *err, size_t err_size)
{
    if (p->base < 1 || p->base > 1000) {
        snprintf(err, err_size, "base: expected 1 to 1000 boxes, got %lld", p->base);
        return -1;
    }
    const size_t base = (size_t)p->base;
    if (alloc_boxes(s, base * (base + 1) / 2, p->side, p->mass, err, err_size))
        return -1;
    const double pitch = p->side + p->gap;
    size_t i = 0;
    for (size_t row = 0; row < base; ++row) {
        const size_t count = base - row;
        for (size_t k = 0; k < count; ++k, ++i) {
            s->bodies[i].x[0] = ((double)k - 0.5 * (double)(count - 1)) * pitch;
            s->bodies[i].x[1] = 0.5 * p->side + (double)row * p->side;
        }
    }
    return 0;
}

/* Uniform in [-1, 1). */
static double uniform_signed(uint64_t *state)
{
    return 2.0 * sb_uniform01(state) - 1.0;
}

int sb_generate_box_rain(const sb_box_rain_params *p, sb_scene *s, char *err, size_t err_size)
{
    const double pitch = 1.8 * p->side;
    if (p->n < 1 || p->n > 1000000) {
        snprintf(err, err_size, "n: expected 1 to 1000000 boxes, got %lld", p->n);
        return -1;
    }
    if (p->width < pitch) {
        snprintf(err, err_size, "width: expected at least 1.8 side = %g m, got %g m", pitch, p->width);
        return -1;
    }
    if (alloc_boxes(s, (size_t)p->n, p->side, p->mass, err, err_size))
        return -1;
    const size_t across = (size_t)(p->width / pitch);  /* boxes along a side of a layer */
    const size_t per_layer = s->dim == 3 ? across * across : across;
    const double first = -0.5 * (double)(across - 1) * pitch;
    uint64_t state = (uint64_t)p->seed;
    for (size_t i = 0; i < (size_t)p->n; ++i) {
        sb_body *b = &s->bodies[i];
        const size_t layer = i / per_layer, in_layer = i % per_layer;
        b->x[0] = first + (double)(in_layer % across) * pitch;
        b->x[1] = p->height + (double)layer * pitch;
        if (s->dim == 3)
            b->x[2] = first + (double)(in_layer / across) * pitch;
        /* an orientation from four (2-D: two) uniform numbers made unit */
        double q[4] = {uniform_signed(&state), 0.0, 0.0, uniform_signed(&state)};
        if (s->dim == 3) {
            q[1] = uniform_signed(&state);
            q[2] = uniform_signed(&state);
        }
        const double norm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        for (int c = 0; c < 4; ++c)
            b->q[c] = norm > 1e-3 ? q[c] / norm : (c == 0);
    }
    return 0;
}
