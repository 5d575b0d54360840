/* Scene defaults, freeing, and the needs a scene puts on an engine. */
#include <stdlib.h>

#include "stepbench/plugin.h"
#include "stepbench/scene.h"

sb_scene sb_scene_default(void)
{
    sb_scene s = {0};
    s.struct_size = (uint32_t)sizeof(sb_scene);
    s.dim = 3;
    s.gravity[1] = -9.81;
    s.duration = 1.0;
    s.samples = 100;
    s.contact.mode = SB_CONTACT_BACKUP;
    s.reference = SB_REFERENCE_AUTO;
    return s;
}

void sb_scene_free(sb_scene *s)
{
    if (!s)
        return;
    free((char *)s->name);
    free(s->particles);
    free(s->springs);
    free(s->colliders);
    free(s->bodies);
    free(s->joints);
    *s = sb_scene_default();
}

uint64_t sb_scene_needs(const sb_scene *s)
{
    uint64_t needs = s->dim == 2 ? SB_CAP_DIM2 : SB_CAP_DIM3;
    for (size_t i = 0; i < s->particle_count; ++i)
        if (s->particles[i].fixed)
            needs |= SB_CAP_PINNED;
    if (s->spring_count)
        needs |= SB_CAP_SPRINGS;
    for (size_t i = 0; i < s->spring_count; ++i)
        if (s->springs[i].damping > 0.0)
            needs |= SB_CAP_SPRING_DAMPING;
    if (s->drag > 0.0)
        needs |= SB_CAP_DRAG;
    for (size_t i = 0; i < s->collider_count; ++i) {
        switch (s->colliders[i].type) {
        case SB_COLLIDER_PLANE: needs |= SB_CAP_PLANE; break;
        case SB_COLLIDER_SPHERE: needs |= SB_CAP_SPHERE_COLLIDER; break;
        case SB_COLLIDER_BOX: needs |= SB_CAP_BOX_COLLIDER; break;
        }
    }
    const int contacts = s->collider_count > 0 || s->contact.pairs;
    if (s->contact.pairs)
        needs |= SB_CAP_SPHERE_CONTACTS;
    if (contacts && s->contact.restitution > 0.0)
        needs |= SB_CAP_RESTITUTION;
    if (contacts && s->contact.friction > 0.0)
        needs |= SB_CAP_FRICTION;
    if (s->body_count)
        needs |= SB_CAP_RIGID_BODIES;
    for (size_t i = 0; i < s->joint_count; ++i)
        needs |= s->joints[i].type == SB_JOINT_HINGE ? SB_CAP_HINGE_JOINTS : SB_CAP_BALL_JOINTS;
    return needs;
}

const char *sb_capability_name(unsigned index)
{
    static const char *const names[SB_CAP_COUNT] = {
        "dim2",   "dim3",           "springs",         "spring_damping", "drag",
        "pinned", "plane_collider", "sphere_collider", "box_collider",   "sphere_contacts",
        "restitution", "friction",  "pair_query", "rigid_bodies", "hinge_joints", "ball_joints"};
    return index < SB_CAP_COUNT ? names[index] : "unknown";
}
