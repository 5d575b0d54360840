/* stepbench harness — a small streaming JSON writer (output only; input
 * goes through jansson). Numbers are written with 17 significant digits so
 * they read back bit-identical; non-finite numbers become null. */
#ifndef STEPBENCH_JSON_WRITER_H
#define STEPBENCH_JSON_WRITER_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_json {
    FILE *out;
    int depth;
    int first[32];   /* no element written yet at this depth */
} sb_json;

void sb_json_begin(sb_json *j, FILE *out);
void sb_json_object(sb_json *j);       ///< { as a value
void sb_json_array(sb_json *j);        ///< [ as a value
void sb_json_end_object(sb_json *j);
void sb_json_end_array(sb_json *j);
void sb_json_key(sb_json *j, const char *key);
void sb_json_string(sb_json *j, const char *s);
void sb_json_number(sb_json *j, double x);
void sb_json_integer(sb_json *j, long long x);
void sb_json_bool(sb_json *j, int b);
void sb_json_null(sb_json *j);
/// Starts a new line before the next element (for readable long arrays).
void sb_json_newline(sb_json *j);

#ifdef __cplusplus
}
#endif

#endif
