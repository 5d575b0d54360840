/* step() never returns once called a third time. */
#define _POSIX_C_SOURCE 200809L
#include <time.h>

#include "fake_engine.h"

static sb_status hang(sb_instance *inst, double h, char *err, size_t err_size)
{
    while (inst->steps == 2) {
        struct timespec t = {1, 0};
        nanosleep(&t, NULL);
    }
    return fake_step(inst, h, err, err_size);
}

static sb_engine engine = FAKE_ENGINE("hang_step");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    engine.step = hang;
    return &engine;
}
