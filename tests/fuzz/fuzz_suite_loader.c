/* libFuzzer target: the suite loader, with the core engine loaded (so
 * groups expand into cases) and the shipped scenes. Any bytes must give a
 * suite or a one-line error. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "plugin_host.h"
#include "suite.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static sb_host host;
    static int loaded = 0;
    if (!loaded) {
        sb_host_load_file(&host, STEPBENCH_PLUGIN_DIR "/sb_engine_core.so");
        loaded = 1;
    }
    sb_suite suite;
    char err[1024] = "";
    if (sb_suite_parse((const char *)data, size, "fuzz.json", &host, STEPBENCH_SOURCE_DIR "/benchmarks/scenes", &suite,
                       err, sizeof err) == 0) {
        sb_suite_free(&suite);
    } else if (err[0] == '\0' || strchr(err, '\n')) {
        abort();
    }
    return 0;
}
