/* create() always refuses, with a message. */
#include "fake_engine.h"

static sb_status refuse(const sb_scene *scene, const char *method, const sb_option *options, size_t count,
                        sb_instance **out, char *err, size_t err_size)
{
    (void)scene, (void)method, (void)options, (void)count;
    *out = NULL;
    snprintf(err, err_size, "create_error refuses every scene (test plugin)");
    return SB_ERR_INVALID;
}

static sb_engine engine = FAKE_ENGINE("create_error");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    engine.create = refuse;
    return &engine;
}
