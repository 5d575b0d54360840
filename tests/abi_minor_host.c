/* A host compiled with SB_ABI_MINOR=7 (see CMakeLists.txt), i.e. newer
 * than the core plugin's 1.0: it must still load the plugin, because minor
 * versions only append fields, and run a step through it. */
#include <math.h>
#include <stdio.h>

#include "plugin_host.h"

int main(int argc, char **argv)
{
    if (argc != 2 || SB_ABI_MINOR != 7) {
        fprintf(stderr, "usage: abi_minor_host PLUGIN (built with SB_ABI_MINOR=7)\n");
        return 2;
    }
    sb_host host = {0};
    sb_host_load_file(&host, argv[1]);
    if (host.count != 1 || !host.engines[0].ok) {
        fprintf(stderr, "FAIL: not loaded: %s\n", host.count ? host.engines[0].error : "?");
        return 1;
    }
    const sb_engine *e = &host.engines[0].engine;
    /* Free fall from y = 2 with RK4 is exact for constant gravity. */
    sb_particle p = {{0, 2, 0}, {0, 0, 0}, 1.0, 0.0, 0};
    sb_scene s = sb_scene_default();
    s.particle_count = 1;
    s.particles = &p;
    sb_instance *inst = NULL;
    char err[256];
    if (e->create(&s, "rk4", NULL, 0, &inst, err, sizeof err) != SB_OK) {
        fprintf(stderr, "FAIL: create: %s\n", err);
        return 1;
    }
    for (int k = 0; k < 100; ++k)
        e->step(inst, 0.01, err, sizeof err);
    double x[3], v[3];
    e->read_state(inst, x, v);
    e->destroy(inst);
    const double expect = 2.0 - 0.5 * 9.81 * 1.0 * 1.0;
    printf("host ABI %d.%d loaded plugin ABI %u.%u: y(1 s) = %.15g (closed form %.15g)\n",
           SB_ABI_MAJOR, SB_ABI_MINOR, e->abi_major, e->abi_minor, x[1], expect);
    sb_host_close(&host);
    /* 1e-12: 100 steps of round-off on numbers of order 1 */
    return fabs(x[1] - expect) < 1e-12 ? 0 : 1;
}
