/* Exports a function, but not the entry symbol. */
#include "fake_engine.h"

static sb_engine engine = FAKE_ENGINE("no_entry");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry_misspelt(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    return &engine;
}
