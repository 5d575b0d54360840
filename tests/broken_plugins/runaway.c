/* A blow-up that stays finite: every particle holds still at its start
 * except the last, which from step 10 on is thrown 1e20 m away along x and
 * kept there. No NaN ever appears, so only the distance bound of
 * DESIGN.md §6 can tell this run from a settled one (issue 22: rapier's
 * one particle at 6.3e25 m was recorded "ok"). */
#include "fake_engine.h"

static sb_status step_runaway(sb_instance *inst, double h, char *err, size_t err_size)
{
    (void)h, (void)err, (void)err_size;
    const size_t dim = (size_t)inst->scene->dim, last = inst->scene->particle_count - 1;
    if (++inst->steps >= 10)
        inst->x[last * dim] = 1e20;
    return SB_OK;
}

/* It claims springs (it ignores them) so that a scene without a closed
 * form, two particles on a spring, is one it runs. */
#define RUNAWAY_CAPS (SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING)
static const sb_method runaway_methods[] = {{"only", "holds every particle but the last, which it throws away", 1,
                                             RUNAWAY_CAPS}};
static sb_engine engine = FAKE_ENGINE("runaway");

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t major, uint32_t minor)
{
    (void)major, (void)minor;
    engine.capabilities = RUNAWAY_CAPS;
    engine.methods = runaway_methods;
    engine.step = step_runaway;
    return &engine;
}
