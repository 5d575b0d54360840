/* Chipmunk2D rigid bodies, pivot joints and contacts (method pivot_joint): the
 * part of the adapter that maps a scene's sb_body, sb_joint and planes, apart from the
 * particle mapping in chipmunk_adapter.c. */
#ifndef SB_CHIPMUNK_BODIES_H
#define SB_CHIPMUNK_BODIES_H

#include <stddef.h>

#include "stepbench/plugin.h"

typedef struct chipmunk_bodies chipmunk_bodies; /* one cpSpace of the scene's bodies and joints */

/* The scene's body count, 0 for a host older than ABI 1.3. */
size_t chipmunk_scene_body_count(const sb_scene *scene);

/* `space` is a new cpSpace the world takes over (freed by destroy, also on failure). */
sb_status chipmunk_bodies_create(const sb_scene *scene, void *space, const sb_option *options,
                                 size_t option_count, chipmunk_bodies **out, char *err, size_t err_size);
sb_status chipmunk_bodies_step(chipmunk_bodies *w, double h, char *err, size_t err_size);
sb_status chipmunk_bodies_read(const chipmunk_bodies *w, sb_body_state *out);
void chipmunk_bodies_destroy(chipmunk_bodies *w);

#endif
