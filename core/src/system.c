/* The particle system: state arrays and the force accumulation that makes
 * f(X, t) = (v, F/m). Each force term runs only when the scene has it
 * ("leave out what a scene does not need"): no spring loop without springs,
 * no drag term without drag, and pinned particles get no force work. */
#include "stepbench/system.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/forces.h"

struct sb_system {
    int dim;
    size_t n, dof;
    double *x, *v;
    double *inv_mass;      /* 0 for pinned particles */
    size_t *pinned;        /* indices of pinned particles */
    size_t pinned_count;
    double gravity[3];
    double drag;           /* N s/m, same for every particle */
    sb_spring *springs;
    size_t spring_count;
    double t;
    unsigned long long force_evals;
};

sb_system *sb_system_create(const sb_scene *scene, char *err, size_t err_size)
{
    sb_system *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, err_size, "out of memory creating the particle system");
        return NULL;
    }
    s->dim = scene->dim;
    s->n = scene->particle_count;
    s->dof = s->n * (size_t)s->dim;
    size_t n_alloc = s->n ? s->n : 1;
    s->x = malloc(sizeof(double) * (s->dof ? s->dof : 1));
    s->v = malloc(sizeof(double) * (s->dof ? s->dof : 1));
    s->inv_mass = malloc(sizeof(double) * n_alloc);
    s->pinned = malloc(sizeof(size_t) * n_alloc);
    s->springs = malloc(sizeof(sb_spring) * (scene->spring_count ? scene->spring_count : 1));
    if (!s->x || !s->v || !s->inv_mass || !s->pinned || !s->springs) {
        sb_system_destroy(s);
        snprintf(err, err_size, "out of memory creating the particle system (%zu particles)",
                 scene->particle_count);
        return NULL;
    }
    for (size_t i = 0; i < s->n; ++i) {
        const sb_particle *p = &scene->particles[i];
        for (int d = 0; d < s->dim; ++d) {
            s->x[i * (size_t)s->dim + (size_t)d] = p->x[d];
            s->v[i * (size_t)s->dim + (size_t)d] = p->fixed ? 0.0 : p->v[d];
        }
        s->inv_mass[i] = p->fixed ? 0.0 : 1.0 / p->mass;
        if (p->fixed)
            s->pinned[s->pinned_count++] = i;
    }
    memcpy(s->gravity, scene->gravity, sizeof s->gravity);
    s->drag = scene->drag;
    /* A spring between two pinned particles moves nothing: leave it out. */
    for (size_t k = 0; k < scene->spring_count; ++k) {
        const sb_spring *sp = &scene->springs[k];
        if (!(scene->particles[sp->a].fixed && scene->particles[sp->b].fixed))
            s->springs[s->spring_count++] = *sp;
    }
    return s;
}

void sb_system_destroy(sb_system *s)
{
    if (!s)
        return;
    free(s->x);
    free(s->v);
    free(s->inv_mass);
    free(s->pinned);
    free(s->springs);
    free(s);
}

int sb_system_dim(const sb_system *s) { return s->dim; }
size_t sb_system_particle_count(const sb_system *s) { return s->n; }
size_t sb_system_dof(const sb_system *s) { return s->dof; }
double *sb_system_positions(sb_system *s) { return s->x; }
double *sb_system_velocities(sb_system *s) { return s->v; }
double sb_system_time(const sb_system *s) { return s->t; }
void sb_system_set_time(sb_system *s, double t) { s->t = t; }
unsigned long long sb_system_force_evals(const sb_system *s) { return s->force_evals; }

void sb_system_accel(const sb_system *s, const double *x, const double *v, double t, double *a)
{
    (void)t; /* no force in the model depends on time explicitly */
    const size_t dim = (size_t)s->dim;
    ((sb_system *)s)->force_evals++;

    /* Gravity: a = g for every free particle. */
    for (size_t i = 0; i < s->n; ++i)
        for (size_t d = 0; d < dim; ++d)
            a[i * dim + d] = s->gravity[d];
    for (size_t p = 0; p < s->pinned_count; ++p)
        for (size_t d = 0; d < dim; ++d)
            a[s->pinned[p] * dim + d] = 0.0;

    /* Linear drag: F = -c v, so a -= (c / m) v. Pinned: inv_mass = 0. */
    if (s->drag > 0.0) {
        for (size_t i = 0; i < s->n; ++i) {
            const double c_over_m = s->drag * s->inv_mass[i];
            for (size_t d = 0; d < dim; ++d)
                a[i * dim + d] -= c_over_m * v[i * dim + d];
        }
    }

    /* Springs: F on a from sb_spring_force, -F on b; pinned ends ignore it. */
    for (size_t k = 0; k < s->spring_count; ++k) {
        const sb_spring *sp = &s->springs[k];
        const size_t ia = sp->a * dim, ib = sp->b * dim;
        double f[3];
        sb_spring_force(sp, s->dim, x + ia, x + ib, v + ia, v + ib, f);
        const double wa = s->inv_mass[sp->a], wb = s->inv_mass[sp->b];
        for (size_t d = 0; d < dim; ++d) {
            a[ia + d] += wa * f[d];
            a[ib + d] -= wb * f[d];
        }
    }
}
