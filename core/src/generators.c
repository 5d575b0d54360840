/* Scene generators: chain, cloth and sphere_cloud. */
#include "generators.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pi.h"
#include "splitmix.h"

sb_chain_params sb_chain_params_default(void)
{
    sb_chain_params p = {10, 1.0, -1.0, 100.0, 0.0, 1.0, 0.0, -1, -1.0};
    return p;
}

sb_cloth_params sb_cloth_params_default(void)
{
    sb_cloth_params p = {16, 0.1, 1000.0, -1.0, 0.0, 0.01, 1.0, 0.0};
    return p;
}

sb_cloud_params sb_cloud_params_default(void)
{
    sb_cloud_params p = {1000, 1, SB_CLOUD_UNIFORM, 0.5, 0.0, 4.0, 0, 1.0};
    return p;
}

int sb_scene_fits_memory(size_t particles, size_t springs, char *err, size_t err_size)
{
    /* The scene arrays plus, per coordinate, the state and the scratch
     * vectors of the most demanding stepper (about 16 doubles), so a scene
     * that loads can also be simulated. */
    const double bytes = (double)particles * ((double)sizeof(sb_particle) + 16.0 * 3 * 8)
                         + (double)springs * (double)sizeof(sb_spring);
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    const double have = pages > 0 && page > 0 ? (double)pages * (double)page : 0.0;
    /* STEPBENCH_MEMORY_LIMIT (bytes) lowers the bound, so fuzzing and
     * tests can hold scenes to what their process may allocate. */
    const char *limit_text = getenv("STEPBENCH_MEMORY_LIMIT");
    char *end = NULL;
    const double limit = limit_text ? strtod(limit_text, &end) : 0.0;
    if (limit_text && end != limit_text && *end == '\0' && limit > 0.0 && (have <= 0.0 || limit < have)) {
        if (bytes > limit) {
            snprintf(err, err_size,
                     "%zu particles and %zu springs need about %.3g GiB, more than the %.3g GiB "
                     "STEPBENCH_MEMORY_LIMIT allows",
                     particles, springs, bytes / 1073741824.0, limit / 1073741824.0);
            return -1;
        }
        return 0;
    }
    if (have > 0.0 && bytes > have) {
        snprintf(err, err_size,
                 "%zu particles and %zu springs need about %.3g GiB, more than this machine's "
                 "%.3g GiB of memory",
                 particles, springs, bytes / 1073741824.0, have / 1073741824.0);
        return -1;
    }
    return 0;
}

static int alloc_scene(sb_scene *scene, size_t particles, size_t springs, char *err,
                       size_t err_size)
{
    if (sb_scene_fits_memory(particles, springs, err, err_size) != 0)
        return -1;
    scene->particles = calloc(particles ? particles : 1, sizeof(sb_particle));
    scene->springs = calloc(springs ? springs : 1, sizeof(sb_spring));
    if (!scene->particles || !scene->springs) {
        free(scene->particles);
        free(scene->springs);
        scene->particles = NULL;
        scene->springs = NULL;
        snprintf(err, err_size, "out of memory for %zu particles", particles);
        return -1;
    }
    scene->particle_count = particles;
    scene->spring_count = springs;
    return 0;
}

static double distance(const sb_particle *a, const sb_particle *b)
{
    double s = 0.0;
    for (int d = 0; d < 3; ++d)
        s += (a->x[d] - b->x[d]) * (a->x[d] - b->x[d]);
    return sqrt(s);
}

int sb_generate_chain(const sb_chain_params *p, sb_scene *scene, char *err, size_t err_size)
{
    const size_t n = (size_t)p->n;
    if (alloc_scene(scene, n, n - 1, err, err_size) != 0)
        return -1;
    for (size_t i = 0; i < n; ++i) {
        sb_particle *q = &scene->particles[i];
        q->x[0] = (double)i * p->spacing;
        q->mass = p->mass;
        q->radius = p->radius;
        q->fixed = i == 0;
    }
    for (size_t i = 0; i + 1 < n; ++i) {
        sb_spring *s = &scene->springs[i];
        s->a = (uint32_t)i;
        s->b = (uint32_t)(i + 1);
        s->k = (long long)i == p->stiff_link ? p->stiff_k : p->k;
        s->rest = p->rest >= 0.0 ? p->rest : p->spacing;
        s->damping = p->damping;
    }
    return 0;
}

int sb_generate_cloth(const sb_cloth_params *p, sb_scene *scene, char *err, size_t err_size)
{
    const size_t n = (size_t)p->n;
    /* structural: 2 n (n-1); shear: 2 (n-1)^2 */
    const size_t springs = 2 * n * (n - 1) + 2 * (n - 1) * (n - 1);
    if (alloc_scene(scene, n * n, springs, err, err_size) != 0)
        return -1;
    for (size_t r = 0; r < n; ++r) {
        for (size_t c = 0; c < n; ++c) {
            sb_particle *q = &scene->particles[r * n + c];
            q->x[0] = (double)c * p->spacing;
            if (scene->dim == 3) {
                q->x[1] = p->height;
                q->x[2] = (double)r * p->spacing;
            } else {
                q->x[1] = p->height - (double)r * p->spacing;
            }
            q->mass = p->mass;
            q->radius = p->radius;
            q->fixed = r == 0 && (c == 0 || c == n - 1);
        }
    }
    size_t k = 0;
    const double shear_k = p->shear_k >= 0.0 ? p->shear_k : p->k;
#define ADD_SPRING(ia, ib, stiffness)                                                  \
    do {                                                                               \
        sb_spring *s = &scene->springs[k++];                                           \
        s->a = (uint32_t)(ia);                                                         \
        s->b = (uint32_t)(ib);                                                         \
        s->k = (stiffness);                                                            \
        s->rest = distance(&scene->particles[s->a], &scene->particles[s->b]);          \
        s->damping = p->damping;                                                       \
    } while (0)
    for (size_t r = 0; r < n; ++r) {
        for (size_t c = 0; c < n; ++c) {
            const size_t i = r * n + c;
            if (c + 1 < n)
                ADD_SPRING(i, i + 1, p->k);
            if (r + 1 < n)
                ADD_SPRING(i, i + n, p->k);
            if (r + 1 < n && c + 1 < n) {
                ADD_SPRING(i, i + n + 1, shear_k);
                ADD_SPRING(i + 1, i + n, shear_k);
            }
        }
    }
#undef ADD_SPRING
    return 0;
}

/* Approximately standard normal: Irwin–Hall sum of 12 uniforms minus 6
 * (mean 0, variance 1, support [-6, 6]); no transcendental functions, so
 * the result does not depend on the machine's libm. */
static double normal01(uint64_t *state)
{
    double s = 0.0;
    for (int i = 0; i < 12; ++i)
        s += sb_uniform01(state);
    return s - 6.0;
}

/* Cube root by Newton's method on the mantissa: frexp/ldexp are exact and
 * the iteration uses only + - * /, so every IEEE machine gets the same bits
 * (libm's cbrt is not required to be correctly rounded). */
static double portable_cbrt(double y)
{
    int e;
    double m = frexp(y, &e);
    while (((e % 3) + 3) % 3 != 0) {
        m *= 2.0;
        e -= 1;
    }
    double x = 1.0;
    for (int i = 0; i < 60; ++i)
        x -= (x * x * x - m) / (3.0 * x * x);
    return ldexp(x, e / 3);
}

static double root_dim(double y, int dim) { return dim == 2 ? sqrt(y) : portable_cbrt(y); }

int sb_generate_cloud(const sb_cloud_params *p, sb_scene *scene, char *err, size_t err_size)
{
    const size_t n = (size_t)p->n;
    if (alloc_scene(scene, n, 0, err, err_size) != 0)
        return -1;
    scene->spring_count = 0;
    const int dim = scene->dim;
    /* Two spheres overlap when their centres are closer than r_i + r_j ~ 2r,
     * so each has (n - 1) V(2r) / L^dim partners on average in a cube of
     * side L (boundary effects ignored): L^dim = (n - 1) V(2r) / neighbours. */
    const double reach = 2.0 * p->radius;
    const double ball = dim == 2 ? SB_PI * reach * reach : 4.0 / 3.0 * SB_PI * reach * reach * reach;
    const double others = n > 1 ? (double)(n - 1) : 1.0;
    const double side = root_dim(others * ball / p->neighbours, dim);

    uint64_t state = (uint64_t)p->seed;
    size_t clusters = (size_t)(p->clusters > 0 ? p->clusters : (p->n / 1000 > 1 ? p->n / 1000 : 1));
    double *centres = NULL;
    double spread = 0.0;
    if (p->distribution == SB_CLOUD_CLUSTERED) {
        centres = malloc(sizeof(double) * 3 * clusters);
        if (!centres) {
            snprintf(err, err_size, "out of memory for %zu cluster centres", clusters);
            return -1;
        }
        for (size_t c = 0; c < clusters; ++c)
            for (int d = 0; d < 3; ++d)
                centres[3 * c + (size_t)d] = d < dim ? side * sb_uniform01(&state) : 0.0;
        /* Each cluster's standard deviation: a tenth of the spacing the
         * clusters would have on a regular grid, so clusters are dense
         * (about 8x the uniform pair count in 2-D, 20x in 3-D). */
        spread = side / (10.0 * root_dim((double)clusters, dim));
    }
    for (size_t i = 0; i < n; ++i) {
        sb_particle *q = &scene->particles[i];
        if (centres) {
            const size_t c = (size_t)(sb_splitmix64(&state) % clusters);
            for (int d = 0; d < dim; ++d)
                q->x[d] = centres[3 * c + (size_t)d] + spread * normal01(&state);
        } else {
            for (int d = 0; d < dim; ++d)
                q->x[d] = side * sb_uniform01(&state);
        }
        q->radius = p->radius * (1.0 + p->radius_spread * (2.0 * sb_uniform01(&state) - 1.0));
        q->mass = p->mass;
    }
    free(centres);
    return 0;
}
