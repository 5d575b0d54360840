/* stepbench — reading scenes from JSON.
 *
 * Every field is validated. An error is one line,
 *   FILE: JSON.PATH: what was expected
 * e.g. "chain.json: springs[3].b: expected a particle index in [0, 9], got 12",
 * or, for text that is not JSON, "FILE:LINE:COLUMN: invalid JSON: reason".
 */
#ifndef STEPBENCH_SCENE_LOAD_H
#define STEPBENCH_SCENE_LOAD_H

#include <stddef.h>

#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Reads and validates a scene file. Returns 0 and fills *scene, or
/// non-zero with the one-line message in err (and *scene left empty).
int sb_scene_load(const char *path, sb_scene *scene, char *err, size_t err_size);

/// The same from text in memory; `label` stands for the file name in messages.
int sb_scene_parse(const char *text, size_t length, const char *label, sb_scene *scene,
                   char *err, size_t err_size);

/// Reads a whole file into a NUL-terminated buffer the caller frees.
/// 0, or non-zero with "PATH: cannot open: reason" or "PATH: cannot read:
/// reason" in err.
int sb_read_text_file(const char *path, char **text, size_t *length, char *err, size_t err_size);

#ifdef __cplusplus
}
#endif

#endif
