/* step() crashes the process (a null write) on its third call. */
#include <signal.h>

#include "fake_engine.h"

static sb_status crash(sb_instance *inst, double h, char *err, size_t err_size)
{
    if (inst->steps == 2)
        raise(SIGSEGV); /* what a null dereference does, without undefined behaviour */
    return fake_step(inst, h, err, err_size);
}

static sb_engine engine = FAKE_ENGINE("crash_step");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    engine.step = crash;
    return &engine;
}
