/* Reading a scene's rigid bodies and joints (the scene format's "bodies"
 * and "joints"; core/README.md has the format). Internal to the core. */
#ifndef STEPBENCH_BODY_LOAD_H
#define STEPBENCH_BODY_LOAD_H

#include "scene_fields.h"
#include "stepbench/scene.h"

/* Reads root["bodies"] into s->bodies (absent: none). */
int read_bodies(loader *L, json_t *arr, sb_scene *s);

/* Reads root["joints"] into s->joints (absent: none); after read_bodies. */
int read_joints(loader *L, json_t *arr, sb_scene *s);

/* The principal moments of a uniform shape of mass m about its centre, in
 * the body axes (2-D: I[2] the moment about z, I[0] = I[1] = I[2] / 2). */
void sb_shape_inertia(const sb_shape *shape, int dim, double m, double I[3]);

#endif
