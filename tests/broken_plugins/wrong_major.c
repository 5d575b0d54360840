/* Built for a future ABI major version: the host must refuse it. */
#include "fake_engine.h"

static sb_engine engine = FAKE_ENGINE("wrong_major");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    engine.abi_major = SB_ABI_MAJOR + 1;
    engine.abi_minor = 0;
    return &engine;
}
