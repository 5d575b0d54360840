// Box2D 2.4 rigid bodies, revolute joints and contacts (method revolute_joint): the
// part of the adapter that maps a scene's sb_body, sb_joint and planes, apart from
// the particle mapping in box2d_adapter.cpp.
#pragma once

#include <cstddef>

extern "C" {
#include "stepbench/plugin.h"
}

struct Box2dBodies;  // one b2World of the scene's bodies and joints

/// The scene's body count, 0 for a host older than ABI 1.3 (its scene
/// struct stops before the bodies).
size_t box2d_scene_body_count(const sb_scene *scene);

/// Builds the world of `scene`'s bodies and joints; on failure returns
/// non-SB_OK with one line in err and leaves *out NULL.
sb_status box2d_bodies_create(const sb_scene *scene, const sb_option *options, size_t option_count,
                              Box2dBodies **out, char *err, size_t err_size);
sb_status box2d_bodies_step(Box2dBodies *w, double h, char *err, size_t err_size);
/// The scene's body_count states, in scene order.
sb_status box2d_bodies_read(const Box2dBodies *w, sb_body_state *out);
void box2d_bodies_destroy(Box2dBodies *w);
