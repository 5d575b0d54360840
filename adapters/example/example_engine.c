/* An outside engine as a stepbench plugin: the smallest useful one.
 *
 * Particles under gravity and the scene's springs (pinned ones stay put), stepped by symplectic
 * Euler:  v += h a(x, v);  x += h v  (first order, energy bounded).
 * Built against the installed SDK alone (CMakeLists.txt beside this file);
 * adapters/README.md, "Writing a plugin", explains every field. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stepbench/plugin.h>

struct sb_instance {
    const sb_scene *scene; /* the host keeps it alive until destroy */
    double *x, *v, *f;     /* particle_count * dim each */
};

static const uint64_t kCaps = SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_PINNED;
static const sb_method kMethods[] = {
    {"symplectic_euler", "v += h a(x, v); x += h v", 1, kCaps},
};

static void destroy(sb_instance *s)
{
    if (s) {
        free(s->x), free(s->v), free(s->f);
        free(s);
    }
}

static sb_status create(const sb_scene *scene, const char *method, const sb_option *options, size_t option_count,
                        sb_instance **out, char *err, size_t err_size)
{
    (void)options;
    *out = NULL;
    if (strcmp(method, kMethods[0].name) != 0 || option_count > 0) {
        snprintf(err, err_size, "example: no method \"%s\" with options (it has symplectic_euler alone)", method);
        return SB_ERR_INVALID;
    }
    /* Refuse what it cannot express, by name: the harness would skip such a
     * scene, but a plugin must not silently simulate a different one. */
    const char *lacking = scene->drag > 0                          ? "drag"
                          : scene->collider_count > 0              ? "colliders"
                          : scene->contact.pairs                   ? "sphere contacts"
                          : scene->dim != 2 && scene->dim != 3     ? "this dimension"
                                                                   : NULL;
    if (lacking) {
        snprintf(err, err_size, "example: cannot express %s", lacking);
        return SB_ERR_UNSUPPORTED;
    }
    const size_t dim = (size_t)scene->dim, n = scene->particle_count * dim;
    sb_instance *s = calloc(1, sizeof *s);
    if (!s || !(s->x = calloc(n + 1, sizeof(double))) || !(s->v = calloc(n + 1, sizeof(double))) ||
        !(s->f = calloc(n + 1, sizeof(double)))) {
        destroy(s);
        snprintf(err, err_size, "example: out of memory");
        return SB_ERR_NOMEM;
    }
    s->scene = scene;
    for (size_t i = 0; i < n; ++i) {
        s->x[i] = scene->particles[i / dim].x[i % dim];
        s->v[i] = scene->particles[i / dim].fixed ? 0 : scene->particles[i / dim].v[i % dim];
    }
    *out = s;
    return SB_OK;
}

/* Spring force on a: -(k (|d| - rest) + c v_rel . d^) d^, d = x_a - x_b; b gets the opposite. */
static void add_spring(const sb_spring *sp, size_t dim, const double *x, const double *v, double *f)
{
    double d[3] = {0}, len = 0, rate = 0;
    for (size_t k = 0; k < dim; ++k) {
        d[k] = x[sp->a * dim + k] - x[sp->b * dim + k];
        len += d[k] * d[k];
    }
    len = sqrt(len);
    if (len == 0)
        return;
    for (size_t k = 0; k < dim; ++k)
        rate += (v[sp->a * dim + k] - v[sp->b * dim + k]) * d[k] / len;
    const double magnitude = sp->k * (len - sp->rest) + sp->damping * rate;
    for (size_t k = 0; k < dim; ++k) {
        f[sp->a * dim + k] -= magnitude * d[k] / len;
        f[sp->b * dim + k] += magnitude * d[k] / len;
    }
}

static sb_status step(sb_instance *s, double h, char *err, size_t err_size)
{
    const sb_scene *sc = s->scene;
    const size_t dim = (size_t)sc->dim, n = sc->particle_count * dim;
    memset(s->f, 0, n * sizeof(double));
    for (size_t i = 0; i < sc->spring_count; ++i)
        add_spring(&sc->springs[i], dim, s->x, s->v, s->f);
    for (size_t i = 0; i < n; ++i) {
        if (sc->particles[i / dim].fixed)
            continue; /* its velocity stays the zero create() gave it */
        s->v[i] += h * (sc->gravity[i % dim] + s->f[i] / sc->particles[i / dim].mass);
        s->x[i] += h * s->v[i];
        if (!isfinite(s->x[i])) {
            snprintf(err, err_size, "example: non-finite position after a step of %g s", h);
            return SB_ERR_NUMERIC;
        }
    }
    return SB_OK;
}

static sb_status read_state(sb_instance *s, double *x, double *v)
{
    const size_t n = s->scene->particle_count * (size_t)s->scene->dim;
    if (x)
        memcpy(x, s->x, n * sizeof(double));
    if (v)
        memcpy(v, s->v, n * sizeof(double));
    return SB_OK;
}

static const sb_engine kEngine = {
    .abi_major = SB_ABI_MAJOR, .abi_minor = SB_ABI_MINOR, .struct_size = sizeof(sb_engine),
    .name = "example", .version = "1.0", .precision = SB_PRECISION_DOUBLE, .capabilities = kCaps,
    .method_count = 1, .methods = kMethods,
    .create = create, .step = step, .read_state = read_state, .destroy = destroy,
};

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t host_abi_major, uint32_t host_abi_minor)
{
    (void)host_abi_minor; /* a newer or older minor reads what it knows (struct_size) */
    return host_abi_major == SB_ABI_MAJOR ? &kEngine : NULL;
}
