/* Rigid spheres in contact with the scene's planes and each other, stepped
 * by sequential impulses (sphere_contacts.c; internal). */
#ifndef STEPBENCH_SPHERE_CONTACTS_H
#define STEPBENCH_SPHERE_CONTACTS_H

#include <stddef.h>

#include "stepbench/plugin.h"
#include "stepbench/rigid_body.h"

/* The method's name and one-line description, as `list methods` shows them. */
#define SB_SEQUENTIAL_IMPULSES "sequential_impulses"
#define SB_SEQUENTIAL_IMPULSES_DESCRIPTION                                                                        \
    "rigid spheres on planes and each other: semi-implicit Euler, contacts as impulses with restitution and "    \
    "Coulomb cone friction, pair by pair in passes (binary collisions), then penetration projected out"

typedef struct sb_sphere_contacts sb_sphere_contacts;

/* NULL with a one-line reason in err: *unsupported = 1 when the scene holds
 * what the method cannot express (a body that is a box or a capsule (a body with no shape
 * collides with nothing), a collider
 * that is not a plane, particles, springs, joints, drag), 0 when memory
 * runs out. */
sb_sphere_contacts *sb_sphere_contacts_create(const sb_scene *scene, int *unsupported, char *err, size_t err_size);
/* Advances the bodies (principal frames, rigid_body.h) by h. */
void sb_sphere_contacts_step(sb_sphere_contacts *c, sb_rigid_body *bodies, double h);
void sb_sphere_contacts_destroy(sb_sphere_contacts *c);

#endif
