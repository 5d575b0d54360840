/* The scene's bodies as the rigid steppers see them.
 *
 * The steppers keep each body in its principal frame (diagonal inertia,
 * body-frame omega). A scene's body frame may differ from it by the
 * rotation f = inertia_frame (principal axes in body coordinates), so
 *   q_principal = q_body f,     omega_principal = q_principal^-1 omega_world q_principal,
 * and back for the read-back: q_body = q_principal f^-1, omega_world =
 * q_principal omega_principal q_principal^-1.
 */
#include "rigid_world.h"

#include <stdio.h>
#include <stdlib.h>

#include "stepbench/quaternion.h"

struct sb_rigid_world {
    const sb_scene *scene;
    const sb_rigid_stepper_info *stepper;
    size_t count;
    sb_rigid_body *bodies;
};

sb_rigid_world *sb_rigid_world_create(const sb_scene *s, const sb_rigid_stepper_info *stepper, int *unsupported,
                                      char *err, size_t err_size)
{
    *unsupported = 1;
    const char *beside = s->joint_count ? "joints" : s->particle_count ? "particles" : s->spring_count ? "springs"
                         : s->collider_count ? "colliders" : s->drag > 0.0 ? "drag" : NULL;
    if (beside) {
        snprintf(err, err_size, "the core's rigid bodies are free bodies under gravity: no %s beside them yet", beside);
        return NULL;
    }
    *unsupported = 0;
    sb_rigid_world *w = calloc(1, sizeof *w);
    if (w)
        w->bodies = calloc(s->body_count ? s->body_count : 1, sizeof(sb_rigid_body));
    if (!w || !w->bodies) {
        free(w);
        snprintf(err, err_size, "out of memory for %zu bodies", s->body_count);
        return NULL;
    }
    w->scene = s;
    w->stepper = stepper;
    w->count = s->body_count;
    for (size_t i = 0; i < w->count; ++i) {
        const sb_body *b = &s->bodies[i];
        sb_rigid_body *r = &w->bodies[i];
        r->mass = b->mass;
        for (int d = 0; d < 3; ++d) {
            r->inertia[d] = b->inertia[d];
            r->state.x[d] = b->x[d];
            r->state.v[d] = b->v[d];
        }
        sb_quat_mul(b->q, b->inertia_frame, r->state.q);
        sb_quat_rotate_inverse(r->state.q, b->omega, r->state.omega);
    }
    return w;
}

void sb_rigid_world_step(sb_rigid_world *w, double h)
{
    w->stepper->step(w->bodies, w->count, w->scene->gravity, h);
}

void sb_rigid_world_read(const sb_rigid_world *w, sb_body_state *out)
{
    for (size_t i = 0; i < w->count; ++i) {
        const sb_rigid_state *s = &w->bodies[i].state;
        const double *f = w->scene->bodies[i].inertia_frame;
        const double f_inverse[4] = {f[0], -f[1], -f[2], -f[3]};
        for (int d = 0; d < 3; ++d) {
            out[i].x[d] = s->x[d];
            out[i].v[d] = s->v[d];
        }
        sb_quat_mul(s->q, f_inverse, out[i].q);
        sb_quat_rotate(s->q, s->omega, out[i].omega);
    }
}

void sb_rigid_world_destroy(sb_rigid_world *w)
{
    if (!w)
        return;
    free(w->bodies);
    free(w);
}
