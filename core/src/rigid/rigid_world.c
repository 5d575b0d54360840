/* The scene's bodies as the rigid steppers see them: each body in its
 * principal frame (diagonal inertia, body-frame omega), turned from and to
 * the scene's frames as rigid_body.h's sb_rigid_from_body_state says. */
#include "rigid_world.h"

#include "sphere_contacts.h"

#include <stdio.h>
#include <stdlib.h>


struct sb_rigid_world {
    const sb_scene *scene;
    const sb_rigid_stepper_info *stepper;
    size_t count;
    sb_rigid_body *bodies;
    sb_sphere_contacts *contacts; /* stepper NULL: the sequential-impulse step */
};

sb_rigid_world *sb_rigid_world_create(const sb_scene *s, const sb_rigid_stepper_info *stepper, int *unsupported,
                                      char *err, size_t err_size)
{
    sb_sphere_contacts *contacts = NULL;
    if (!stepper && !(contacts = sb_sphere_contacts_create(s, unsupported, err, err_size)))
        return NULL;
    *unsupported = 1;
    const char *beside = contacts ? NULL
                         : s->joint_count ? "joints" : s->particle_count ? "particles" : s->spring_count ? "springs"
                         : s->collider_count ? "colliders" : s->contact.pairs ? "sphere contacts"
                         : s->drag > 0.0 ? "drag" : NULL;
    if (beside) {
        snprintf(err, err_size, "the core's rigid bodies are free bodies under gravity: no %s beside them yet", beside);
        return NULL;
    }
    *unsupported = 0;
    sb_rigid_world *w = calloc(1, sizeof *w);
    if (w)
        w->bodies = calloc(s->body_count ? s->body_count : 1, sizeof(sb_rigid_body));
    if (!w || !w->bodies) {
        sb_sphere_contacts_destroy(contacts);
        free(w);
        snprintf(err, err_size, "out of memory for %zu bodies", s->body_count);
        return NULL;
    }
    w->scene = s;
    w->stepper = stepper;
    w->contacts = contacts;
    w->count = s->body_count;
    for (size_t i = 0; i < w->count; ++i) {
        const sb_body *b = &s->bodies[i];
        const sb_body_state start = sb_body_start(b);
        w->bodies[i] = sb_rigid_from_body_state(b, &start);
    }
    return w;
}

void sb_rigid_world_step(sb_rigid_world *w, double h)
{
    if (w->contacts)
        sb_sphere_contacts_step(w->contacts, w->bodies, h);
    else
        w->stepper->step(w->bodies, w->count, w->scene->gravity, h);
}

void sb_rigid_world_read(const sb_rigid_world *w, sb_body_state *out)
{
    for (size_t i = 0; i < w->count; ++i)
        out[i] = sb_rigid_to_body_state(&w->scene->bodies[i], &w->bodies[i]);
}

void sb_rigid_world_destroy(sb_rigid_world *w)
{
    if (!w)
        return;
    sb_sphere_contacts_destroy(w->contacts);
    free(w->bodies);
    free(w);
}
