/* Non-deterministic on purpose: create() nudges every velocity by
 * 1e-12 m/s times a number read from the clock, so two runs in two
 * processes start (and end) a few ulps apart, while each run alone is
 * still an ordinary, stable symplectic Euler run. */
#define _POSIX_C_SOURCE 200809L
#include <time.h>

#include "fake_engine.h"

static sb_status create_nudged(const sb_scene *scene, const char *method, const sb_option *options, size_t count,
                               sb_instance **out, char *err, size_t err_size)
{
    const sb_status st = fake_create(scene, method, options, count, out, err, err_size);
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    const double nudge = 1e-12 * (double)(1 + now.tv_nsec % 1000003);
    const size_t dof = scene->particle_count * (size_t)scene->dim;
    for (size_t i = 0; st == SB_OK && i < dof; ++i)
        (*out)->v[i] += nudge;
    return st;
}

static sb_engine engine = FAKE_ENGINE("nondeterministic");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    engine.create = create_nudged;
    return &engine;
}
