/* A minimal engine for the broken-plugin tests: one free particle under
 * gravity, stepped by symplectic Euler. Each test plugin breaks one thing. */
#ifndef STEPBENCH_FAKE_ENGINE_H
#define STEPBENCH_FAKE_ENGINE_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/plugin.h"

struct sb_instance {
    const sb_scene *scene;
    double *x, *v;
    long steps;
};

static const sb_method fake_methods[] = {{"only", "the one method of a test plugin", 1, SB_CAP_DIM2 | SB_CAP_DIM3}};

static sb_status fake_create(const sb_scene *scene, const char *method, const sb_option *options, size_t count,
                             sb_instance **out, char *err, size_t err_size)
{
    (void)method, (void)options, (void)count, (void)err, (void)err_size;
    sb_instance *inst = calloc(1, sizeof *inst);
    const size_t dof = scene->particle_count * (size_t)scene->dim;
    inst->scene = scene;
    inst->x = calloc(dof, sizeof(double));
    inst->v = calloc(dof, sizeof(double));
    for (size_t i = 0; i < dof; ++i) {
        inst->x[i] = scene->particles[i / (size_t)scene->dim].x[i % (size_t)scene->dim];
        inst->v[i] = scene->particles[i / (size_t)scene->dim].v[i % (size_t)scene->dim];
    }
    *out = inst;
    return SB_OK;
}

static sb_status fake_step(sb_instance *inst, double h, char *err, size_t err_size)
{
    (void)err, (void)err_size;
    const size_t dim = (size_t)inst->scene->dim, dof = inst->scene->particle_count * dim;
    for (size_t i = 0; i < dof; ++i) {
        inst->v[i] += h * inst->scene->gravity[i % dim];
        inst->x[i] += h * inst->v[i];
    }
    inst->steps++;
    return SB_OK;
}

static sb_status fake_read_state(sb_instance *inst, double *x, double *v)
{
    const size_t dof = inst->scene->particle_count * (size_t)inst->scene->dim;
    if (x)
        memcpy(x, inst->x, dof * sizeof(double));
    if (v)
        memcpy(v, inst->v, dof * sizeof(double));
    return SB_OK;
}

static void fake_destroy(sb_instance *inst)
{
    if (!inst)
        return;
    free(inst->x);
    free(inst->v);
    free(inst);
}

#define FAKE_ENGINE(name)                                                                              \
    {SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), name, "0-test", SB_PRECISION_DOUBLE,    \
     SB_CAP_DIM2 | SB_CAP_DIM3, 1, fake_methods, fake_create, fake_step, fake_read_state, fake_destroy, \
     NULL, 0, NULL, NULL, 0, NULL, NULL, NULL}

#endif
