/* Writes to stdout on purpose (create prints a line), for the conformance
 * check's silence line: stdout carries the harness's results. */
#include "fake_engine.h"

static sb_status create_chatty(const sb_scene *scene, const char *method, const sb_option *options, size_t count,
                               sb_instance **out, char *err, size_t err_size)
{
    printf("chatty: creating an instance\n");
    return fake_create(scene, method, options, count, out, err, err_size);
}

static sb_engine engine = FAKE_ENGINE("chatty");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    engine.create = create_chatty;
    return &engine;
}
