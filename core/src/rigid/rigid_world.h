/* A scene's free rigid bodies stepped by one of the core's rigid-body
 * steppers: what the core plugin runs for a scene with bodies (internal). */
#ifndef STEPBENCH_RIGID_WORLD_H
#define STEPBENCH_RIGID_WORLD_H

#include <stddef.h>

#include "stepbench/plugin.h"
#include "stepbench/rigid_body.h"

typedef struct sb_rigid_world sb_rigid_world;

/* NULL with a one-line reason in err when the scene is not one the core's
 * rigid bodies can run (*unsupported = 1: joints, particles, springs,
 * colliders or drag beside the bodies) or memory runs out. A NULL stepper
 * is the sequential-impulse step of spheres in contact (sphere_contacts.h),
 * which takes plane colliders and sphere pairs and refuses the rest. */
sb_rigid_world *sb_rigid_world_create(const sb_scene *scene, const sb_rigid_stepper_info *stepper, int *unsupported,
                                      char *err, size_t err_size);
void sb_rigid_world_step(sb_rigid_world *world, double h);
/* Each body's state in the scene's frames (plugin.h's sb_body_state). */
void sb_rigid_world_read(const sb_rigid_world *world, sb_body_state *out);
void sb_rigid_world_destroy(sb_rigid_world *world);

#endif
