/* The scene loader's field readers (internal to the core): each reads one
 * JSON field, checks its type and range, and on failure writes the one-line
 * "FILE: JSON.PATH: expected ..., got ..." and returns -1. Shared by the
 * particle scene (scene_load.c) and the rigid bodies (rigid/body_load.c).
 */
#ifndef STEPBENCH_SCENE_FIELDS_H
#define STEPBENCH_SCENE_FIELDS_H

#include <jansson.h>

#include "stepbench/json_check.h"

typedef struct loader {
    sb_json_check check; /* the file named in messages, where they go */
    int dim;
} loader;

typedef enum range { ANY, POSITIVE, NONNEGATIVE, UNIT, BELOW_ONE } range;

/* A number at obj[key]; *out keeps its default when the key is absent and
 * not required. */
int field_number(loader *L, json_t *obj, const char *parent, const char *key, range r, int required, double *out);
int field_integer(loader *L, json_t *obj, const char *parent, const char *key, long long lo, long long hi,
                  int required, long long *out);
int field_bool(loader *L, json_t *obj, const char *parent, const char *key, int *out);
/* A string that must be one of `choices` (NULL-terminated); *out gets its index. */
int field_enum(loader *L, json_t *obj, const char *parent, const char *key, const char *const *choices,
               int required, int *out);
/* A vector of L->dim numbers; in 2-D a third component is allowed if zero. */
int field_vector(loader *L, json_t *obj, const char *parent, const char *key, int required, double out[3]);
/* Exactly n finite numbers at obj[key], in any dimension (quaternions, moments). */
int field_numbers(loader *L, json_t *obj, const char *parent, const char *key, size_t n, int required, double *out);
/* Every element of `array` (at `path`) a finite number, into out. */
int finite_numbers(loader *L, json_t *array, const char *path, double *out);
/* obj[key] if it is an object (NULL when absent; *rc = -1 when not an object). */
json_t *field_object(loader *L, json_t *obj, const char *parent, const char *key, int *rc);
/* root[key] if it is an array (NULL when absent; *rc = -1 when required and absent, or not an array). */
json_t *field_array(loader *L, json_t *obj, const char *key, int required, int *rc);
/* arr[i], which must be an object; path gets "key[i]". */
int field_element(loader *L, json_t *arr, size_t i, const char *key, char *path, json_t **out);

#endif
