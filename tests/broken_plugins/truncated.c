/* Claims a descriptor shorter than ABI 1.0's. */
#include <stddef.h>

#include "fake_engine.h"

static sb_engine engine = FAKE_ENGINE("truncated");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    engine.struct_size = (uint32_t)offsetof(sb_engine, create);
    return &engine;
}
