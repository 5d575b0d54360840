/* Internal: generators of rigid-body scenes (the scene format's
 * "generator": "pyramid" | "box_rain"), for the cost of contact against
 * the number of bodies. The loader parses "params" into these structs and
 * the generator fills the scene's bodies; the scene file gives the rest
 * (gravity, duration, colliders, contact). */
#ifndef STEPBENCH_BODY_GENERATORS_H
#define STEPBENCH_BODY_GENERATORS_H

#include <stddef.h>

#include "stepbench/scene.h"

/// A pyramid of equal cubes (2-D: squares) in the x-y plane standing on
/// y = 0: `base` boxes in the bottom row, one fewer in each row above,
/// base (base + 1) / 2 in all, each row centred on x = 0 and resting on
/// the one below; neighbours in a row `gap` apart.
typedef struct sb_pyramid_params {
    long long base;  ///< boxes in the bottom row, [1, 1000]; default 10
    double side;     ///< m, > 0; default 1 (Box2D's benchmark boxes)
    double gap;      ///< m between neighbours in a row, >= 0; default 0
    double mass;     ///< kg per box, > 0; default 1
} sb_pyramid_params;

/// n equal cubes (2-D: squares) on a lattice 1.8 side apart (more than a
/// turned cube's diagonal, sqrt(3) side: no two touch) over a square
/// (2-D: a segment) `width` wide centred on the y axis, layer above layer
/// from y = height, each turned by a seeded random orientation, at rest:
/// dropped into whatever the scene's colliders make (a floor and walls).
typedef struct sb_box_rain_params {
    long long n;     ///< boxes, [1, 1000000]; default 100
    long long seed;  ///< default 1
    double side;     ///< m, > 0; default 0.2
    double width;    ///< m, >= 1.8 side; default 2
    double height;   ///< m, the lowest layer's centres; default 1
    double mass;     ///< kg per box, > 0; default 1
} sb_box_rain_params;

sb_pyramid_params sb_pyramid_params_default(void);
sb_box_rain_params sb_box_rain_params_default(void);

/// Fill scene->bodies (none before); 0, or -1 with a message.
int sb_generate_pyramid(const sb_pyramid_params *p, sb_scene *scene, char *err, size_t err_size);
int sb_generate_box_rain(const sb_box_rain_params *p, sb_scene *scene, char *err, size_t err_size);

#endif
