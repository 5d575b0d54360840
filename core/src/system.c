/* The particle system: state arrays and the force accumulation that makes
 * f(X, t) = (v, F/m). Each force term runs only when the scene has it
 * ("leave out what a scene does not need"): no spring loop without springs,
 * no drag term without drag, and pinned particles get no force work. */
#include "stepbench/system.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/block_matrix.h"
#include "stepbench/forces.h"

struct sb_system {
    int dim;
    size_t n, dof;
    double *x, *v;
    double *inv_mass;      /* 0 for pinned particles */
    double *mass_dof;      /* mass per coordinate */
    unsigned char *fixed;  /* per particle */
    int clamp_compressed;  /* definiteness fix in the implicit matrix */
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
    s->mass_dof = malloc(sizeof(double) * (s->dof ? s->dof : 1));
    s->fixed = calloc(n_alloc, 1);
    s->clamp_compressed = 1;
    if (!s->x || !s->v || !s->inv_mass || !s->pinned || !s->springs || !s->mass_dof || !s->fixed) {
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
        s->fixed[i] = p->fixed ? 1 : 0;
        for (int d = 0; d < s->dim; ++d)
            s->mass_dof[i * (size_t)s->dim + (size_t)d] = p->mass;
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
    free(s->mass_dof);
    free(s->fixed);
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

const double *sb_system_mass_per_dof(const sb_system *s) { return s->mass_dof; }
const unsigned char *sb_system_fixed(const sb_system *s) { return s->fixed; }
size_t sb_system_matrix_blocks(const sb_system *s) { return s->spring_count; }
void sb_system_set_clamp_compressed(sb_system *s, int on) { s->clamp_compressed = on; }

/* A = M - ck K - cd D. Per spring, with Ks = dFa/dxa and Dv = dFa/dva:
 * dFa/dxb = -Ks, dFb/dxb = Ks, dFb/dxa = -Ks (likewise Dv), so
 *     A_aa += -ck Ks - cd Dv,   A_bb += the same,   A_ab = A_ba = ck Ks + cd Dv.
 * Drag adds cd c I to every free diagonal block (D = -c I). */
size_t sb_system_assemble(const sb_system *s, const double *x, const double *v, double ck,
                          double cd, sb_block_matrix *A)
{
    (void)v; /* the blocks depend on positions only (damping's dF/dx is left out) */
    const size_t dim = (size_t)s->dim, bb = dim * dim;
    size_t clamped = 0;
    A->constrained = s->fixed;
    for (size_t i = 0; i < s->n; ++i) {
        double *D = A->diag + i * bb;
        for (size_t r = 0; r < dim; ++r)
            for (size_t c = 0; c < dim; ++c)
                D[r * dim + c] = r == c ? (s->fixed[i] ? 1.0 : s->mass_dof[i * dim] + cd * s->drag) : 0.0;
    }
    for (size_t k = 0; k < s->spring_count; ++k) {
        const sb_spring *sp = &s->springs[k];
        double ks[9], dv[9];
        clamped += (size_t)sb_spring_implicit_blocks(sp, s->dim, x + sp->a * dim, x + sp->b * dim,
                                                     s->clamp_compressed, ks, dv);
        double *O = A->off + k * bb;
        const int fa = s->fixed[sp->a], fb = s->fixed[sp->b];
        A->row[k] = sp->a;
        A->col[k] = sp->b;
        for (size_t e = 0; e < bb; ++e) {
            const double block = ck * ks[e] + cd * dv[e];
            O[e] = fa || fb ? 0.0 : block;
            if (!fa)
                A->diag[sp->a * bb + e] -= block;
            if (!fb)
                A->diag[sp->b * bb + e] -= block;
        }
    }
    return clamped;
}

void sb_system_stiffness_times(const sb_system *s, const double *x, const double *in, double *out)
{
    const size_t dim = (size_t)s->dim;
    for (size_t i = 0; i < s->dof; ++i)
        out[i] = 0.0;
    for (size_t k = 0; k < s->spring_count; ++k) {
        const sb_spring *sp = &s->springs[k];
        double ks[9], dv[9];
        sb_spring_implicit_blocks(sp, s->dim, x + sp->a * dim, x + sp->b * dim, s->clamp_compressed,
                                  ks, dv);
        const size_t a = sp->a * dim, b = sp->b * dim;
        for (size_t r = 0; r < dim; ++r) {
            double f = 0.0; /* Ks (in_a - in_b): force on a */
            for (size_t c = 0; c < dim; ++c)
                f += ks[r * dim + c] * (in[a + c] - in[b + c]);
            if (!s->fixed[sp->a])
                out[a + r] += f;
            if (!s->fixed[sp->b])
                out[b + r] -= f;
        }
    }
}

double sb_system_force_magnitude(const sb_system *s, const double *x, const double *v)
{
    const size_t dim = (size_t)s->dim;
    double g = 0.0;
    for (size_t d = 0; d < dim; ++d)
        g += s->gravity[d] * s->gravity[d];
    g = sqrt(g);
    double total = 0.0;
    /* Per particle: gravity and drag; springs are added per spring below,
     * as (k max(l, L) + c |w|)^2 twice (once per end), which bounds their
     * share of the per-particle sums well enough for a scale. */
    for (size_t i = 0; i < s->n; ++i) {
        if (s->fixed[i])
            continue;
        double speed = 0.0;
        for (size_t d = 0; d < dim; ++d)
            speed += v[i * dim + d] * v[i * dim + d];
        const double term = s->mass_dof[i * dim] * g + s->drag * sqrt(speed);
        total += term * term;
    }
    for (size_t k = 0; k < s->spring_count; ++k) {
        const sb_spring *sp = &s->springs[k];
        double l2 = 0.0, w2 = 0.0;
        for (size_t d = 0; d < dim; ++d) {
            const double dx = x[sp->a * dim + d] - x[sp->b * dim + d];
            const double dw = v[sp->a * dim + d] - v[sp->b * dim + d];
            l2 += dx * dx;
            w2 += dw * dw;
        }
        const double l = sqrt(l2);
        const double term = sp->k * (l > sp->rest ? l : sp->rest) + sp->damping * sqrt(w2);
        total += 2.0 * term * term;
    }
    return sqrt(total);
}
