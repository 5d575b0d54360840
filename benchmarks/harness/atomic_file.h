/* stepbench harness — output files that appear whole or not at all:
 * written to a temporary name in the same directory, then renamed. */
#ifndef STEPBENCH_ATOMIC_FILE_H
#define STEPBENCH_ATOMIC_FILE_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_atomic_file {
    FILE *f;
    char final_path[1024];
    char temp_path[1100];
} sb_atomic_file;

/// 0 and an open stream, or non-zero with a one-line message.
int sb_atomic_open(sb_atomic_file *af, const char *path, char *err, size_t err_size);
/// Flushes, closes and renames; on any failure removes the temporary file.
int sb_atomic_commit(sb_atomic_file *af, char *err, size_t err_size);
/// Closes and removes the temporary file.
void sb_atomic_abort(sb_atomic_file *af);

/// Writes a jansson value (a json_t *) to path, compact with every double
/// exact (17 digits), whole or not at all. 0 on success.
int sb_atomic_write_json(const char *path, const void *json);

/// The cache files' arrays of doubles: a new jansson array (a json_t *) of
/// d[0 .. n), and its reading back: 0 when `array` holds exactly n finite
/// numbers (written to out), else -1.
void *sb_json_doubles(const double *d, size_t n);
int sb_json_read_doubles(const void *array, double *out, size_t n);

/// mkdir -p: `dir` and every missing parent. 0 when it exists afterwards.
int sb_make_directories(const char *dir);

#ifdef __cplusplus
}
#endif

#endif
