/* step() fails on its fifth call. */
#include "fake_engine.h"

static sb_status fail_fifth(sb_instance *inst, double h, char *err, size_t err_size)
{
    if (inst->steps == 4) {
        snprintf(err, err_size, "step_error fails its fifth step (test plugin)");
        return SB_ERR_NUMERIC;
    }
    return fake_step(inst, h, err, err_size);
}

static sb_engine engine = FAKE_ENGINE("step_error");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    engine.step = fail_fifth;
    return &engine;
}
