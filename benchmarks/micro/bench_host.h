// The engine plugins of the build, loaded once, for the benchmarks that
// reach engines through the plugin ABI as the stepbench command does.
#pragma once

extern "C" {
#include "plugin_host.h"
}

inline const sb_host &bench_host()
{
    static sb_host h = [] {
        sb_host loaded{};
        sb_host_load_dir(&loaded, STEPBENCH_PLUGIN_DIR);
        return loaded;
    }();
    return h;
}
