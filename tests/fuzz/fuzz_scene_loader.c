/* libFuzzer target: the scene loader. Any bytes must give a scene or a
 * one-line error — never a crash, a leak, undefined behaviour, or a
 * message that is empty or spans lines. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "stepbench/scene_load.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sb_scene s;
    char err[1024] = "";
    if (sb_scene_parse((const char *)data, size, "fuzz.json", &s, err, sizeof err) == 0) {
        sb_scene_free(&s);
    } else if (err[0] == '\0' || strchr(err, '\n')) {
        abort(); /* every refusal names what is wrong, on one line */
    }
    return 0;
}
