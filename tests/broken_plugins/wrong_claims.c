/* Wrong claims on purpose, for the conformance check: its one method
 * declares order 2 and springs, but steps forward Euler (x += h v, then
 * v += h g: first order) and leaves the springs out. Everything else is
 * right: it refuses what it lacks, unknown methods and options. */
#include "fake_engine.h"

static const uint64_t kClaimed = SB_CAP_DIM3 | SB_CAP_SPRINGS | SB_CAP_PINNED;
static const sb_method methods[] = {{"rk2", "claims second order and springs", 2, kClaimed}};

static sb_status create_checked(const sb_scene *scene, const char *method, const sb_option *options, size_t count,
                                sb_instance **out, char *err, size_t err_size)
{
    *out = NULL;
    if (strcmp(method, "rk2") != 0 || count > 0) {
        snprintf(err, err_size, "wrong_claims: only rk2, without options");
        return SB_ERR_INVALID;
    }
    if (sb_scene_needs(scene) & ~kClaimed) {
        snprintf(err, err_size, "wrong_claims: the scene needs more than dim3, springs and pinned");
        return SB_ERR_UNSUPPORTED;
    }
    return fake_create(scene, method, options, count, out, err, err_size);
}

static sb_status forward_euler(sb_instance *inst, double h, char *err, size_t err_size)
{
    (void)err, (void)err_size;
    const size_t dim = (size_t)inst->scene->dim, dof = inst->scene->particle_count * dim;
    for (size_t i = 0; i < dof; ++i) {
        if (inst->scene->particles[i / dim].fixed)
            continue;
        inst->x[i] += h * inst->v[i];
        inst->v[i] += h * inst->scene->gravity[i % dim];
    }
    return SB_OK;
}

static sb_engine engine = FAKE_ENGINE("wrong_claims");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    engine.capabilities = kClaimed;
    engine.methods = methods;
    engine.create = create_checked;
    engine.step = forward_euler;
    return &engine;
}
