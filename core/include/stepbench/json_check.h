/* stepbench — validating JSON input (scenes, suites, results files) with
 * one wording for every refusal:
 *
 *   FILE: JSON.PATH: expected ..., got ...
 *   FILE:LINE:COLUMN: invalid JSON: ...
 *
 * The project's own loaders share it; it is not part of the plugin ABI.
 */
#ifndef STEPBENCH_JSON_CHECK_H
#define STEPBENCH_JSON_CHECK_H

#include <jansson.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Where a loader writes its one-line refusal.
typedef struct sb_json_check {
    const char *label; ///< the file (or the text's name) messages begin with
    char *err;
    size_t err_size;
} sb_json_check;

/// Longest JSON path a message names ("springs[3].b").
#define SB_JSON_PATH_MAX 256

/// Parses text, duplicate keys refused. NULL on failure, with
/// "LABEL:LINE:COLUMN: invalid JSON: REASON" (NaN, Infinity and overflowing
/// numbers named as such) in the check's err.
json_t *sb_json_parse(const sb_json_check *c, const char *text, size_t length);

/// "an object", "an array", "a string", "an integer", "a number", "a boolean", "null".
const char *sb_json_type_name(const json_t *j);

/// Writes "LABEL: PATH: MESSAGE" ("LABEL: MESSAGE" for an empty or NULL
/// path), control characters escaped; returns -1.
int sb_json_fail(const sb_json_check *c, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/// Refuses a key of `obj` that is not in the NULL-terminated `allowed`:
/// "PATH.KEY: unknown field; expected one of A, B, C". 0 or -1.
int sb_json_check_keys(const sb_json_check *c, json_t *obj, const char *path, const char *const *allowed);

/// "PARENT.KEY" (or "KEY" under the root) and "PARENT[I]", at most SB_JSON_PATH_MAX.
void sb_json_path_key(char *out, const char *parent, const char *key);
void sb_json_path_index(char *out, const char *parent, size_t index);

#ifdef __cplusplus
}
#endif

#endif
