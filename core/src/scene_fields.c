/* The scene loader's field readers (scene_fields.h). */
#include "scene_fields.h"

#include <math.h>
#include <string.h>

static const char *range_text(range r)
{
    switch (r) {
    case ANY: return "a finite number";
    case POSITIVE: return "a number > 0";
    case NONNEGATIVE: return "a number >= 0";
    case UNIT: return "a number in [0, 1]";
    case BELOW_ONE: return "a number in [0, 1)";
    }
    return "a number";
}

static int in_range(double x, range r)
{
    if (!isfinite(x))
        return 0;
    switch (r) {
    case ANY: return 1;
    case POSITIVE: return x > 0.0;
    case NONNEGATIVE: return x >= 0.0;
    case UNIT: return x >= 0.0 && x <= 1.0;
    case BELOW_ONE: return x >= 0.0 && x < 1.0;
    }
    return 0;
}

/* A number at obj[key]; *out keeps its default when the key is absent
 * and not required. */
int field_number(loader *L, json_t *obj, const char *parent, const char *key, range r,
                       int required, double *out)
{
    char p[SB_JSON_PATH_MAX];
    sb_json_path_key(p, parent, key);
    json_t *j = json_object_get(obj, key);
    if (!j) {
        if (required)
            return sb_json_fail(&L->check, p, "missing; expected %s", range_text(r));
        return 0;
    }
    if (!json_is_number(j))
        return sb_json_fail(&L->check, p, "expected %s, got %s", range_text(r), sb_json_type_name(j));
    const double x = json_number_value(j);
    if (!in_range(x, r))
        return sb_json_fail(&L->check, p, "expected %s, got %g", range_text(r), x);
    *out = x;
    return 0;
}

int field_integer(loader *L, json_t *obj, const char *parent, const char *key,
                        long long lo, long long hi, int required, long long *out)
{
    char p[SB_JSON_PATH_MAX];
    sb_json_path_key(p, parent, key);
    json_t *j = json_object_get(obj, key);
    if (!j) {
        if (required)
            return sb_json_fail(&L->check, p, "missing; expected an integer in [%lld, %lld]", lo, hi);
        return 0;
    }
    if (!json_is_integer(j))
        return sb_json_fail(&L->check, p, "expected an integer in [%lld, %lld], got %s", lo, hi, sb_json_type_name(j));
    const long long x = (long long)json_integer_value(j);
    if (x < lo || x > hi)
        return sb_json_fail(&L->check, p, "expected an integer in [%lld, %lld], got %lld", lo, hi, x);
    *out = x;
    return 0;
}

int field_bool(loader *L, json_t *obj, const char *parent, const char *key, int *out)
{
    char p[SB_JSON_PATH_MAX];
    sb_json_path_key(p, parent, key);
    json_t *j = json_object_get(obj, key);
    if (!j)
        return 0;
    if (!json_is_boolean(j))
        return sb_json_fail(&L->check, p, "expected true or false, got %s", sb_json_type_name(j));
    *out = json_is_true(j);
    return 0;
}

/* A string that must be one of `choices`; *out gets its index. */
int field_enum(loader *L, json_t *obj, const char *parent, const char *key,
                     const char *const *choices, int required, int *out)
{
    char p[SB_JSON_PATH_MAX], list[256] = "";
    sb_json_path_key(p, parent, key);
    for (const char *const *c = choices; *c; ++c) {
        if (c != choices)
            strncat(list, ", ", sizeof list - strlen(list) - 1);
        strncat(list, "\"", sizeof list - strlen(list) - 1);
        strncat(list, *c, sizeof list - strlen(list) - 1);
        strncat(list, "\"", sizeof list - strlen(list) - 1);
    }
    json_t *j = json_object_get(obj, key);
    if (!j) {
        if (required)
            return sb_json_fail(&L->check, p, "missing; expected one of %s", list);
        return 0;
    }
    if (!json_is_string(j))
        return sb_json_fail(&L->check, p, "expected one of %s, got %s", list, sb_json_type_name(j));
    for (int i = 0; choices[i]; ++i) {
        if (strcmp(json_string_value(j), choices[i]) == 0) {
            *out = i;
            return 0;
        }
    }
    return sb_json_fail(&L->check, p, "expected one of %s, got \"%s\"", list, json_string_value(j));
}

/* A vector of L->dim numbers; in 2-D a third component is allowed if zero. */
int finite_numbers(loader *L, json_t *array, const char *path, double *out)
{
    for (size_t i = 0; i < json_array_size(array); ++i) {
        char pi[SB_JSON_PATH_MAX];
        sb_json_path_index(pi, path, i);
        json_t *e = json_array_get(array, i);
        if (!json_is_number(e))
            return sb_json_fail(&L->check, pi, "expected a finite number, got %s", sb_json_type_name(e));
        out[i] = json_number_value(e);
        if (!isfinite(out[i]))
            return sb_json_fail(&L->check, pi, "expected a finite number, got %g", out[i]);
    }
    return 0;
}

int field_vector(loader *L, json_t *obj, const char *parent, const char *key,
                       int required, double out[3])
{
    char p[SB_JSON_PATH_MAX];
    sb_json_path_key(p, parent, key);
    json_t *j = json_object_get(obj, key);
    const char *expect = L->dim == 2 ? "an array of 2 numbers" : "an array of 3 numbers";
    if (!j) {
        if (required)
            return sb_json_fail(&L->check, p, "missing; expected %s", expect);
        return 0;
    }
    if (!json_is_array(j))
        return sb_json_fail(&L->check, p, "expected %s, got %s", expect, sb_json_type_name(j));
    const size_t len = json_array_size(j);
    if (!(len == (size_t)L->dim || (L->dim == 2 && len == 3)))
        return sb_json_fail(&L->check, p, "expected %s, got an array of %zu", expect, len);
    double v[3] = {0, 0, 0};
    if (finite_numbers(L, j, p, v))
        return -1;
    if (L->dim == 2 && v[2] != 0.0) {
        char pz[SB_JSON_PATH_MAX];
        sb_json_path_index(pz, p, 2);
        return sb_json_fail(&L->check, pz, "a 2-D scene needs z = 0, got %g", v[2]);
    }
    memcpy(out, v, sizeof v);
    return 0;
}

int field_numbers(loader *L, json_t *obj, const char *parent, const char *key, size_t n, int required, double *out)
{
    char p[SB_JSON_PATH_MAX];
    sb_json_path_key(p, parent, key);
    json_t *j = json_object_get(obj, key);
    if (!j)
        return required ? sb_json_fail(&L->check, p, "missing; expected an array of %zu numbers", n) : 0;
    if (!json_is_array(j))
        return sb_json_fail(&L->check, p, "expected an array of %zu numbers, got %s", n, sb_json_type_name(j));
    if (json_array_size(j) != n)
        return sb_json_fail(&L->check, p, "expected an array of %zu numbers, got an array of %zu", n,
                            json_array_size(j));
    return finite_numbers(L, j, p, out);
}

json_t *field_object(loader *L, json_t *obj, const char *parent, const char *key, int *rc)
{
    char p[SB_JSON_PATH_MAX];
    sb_json_path_key(p, parent, key);
    json_t *j = json_object_get(obj, key);
    *rc = 0;
    if (j && !json_is_object(j)) {
        *rc = sb_json_fail(&L->check, p, "expected an object, got %s", sb_json_type_name(j));
        return NULL;
    }
    return j;
}

json_t *field_array(loader *L, json_t *obj, const char *key, int required, int *rc)
{
    json_t *j = json_object_get(obj, key);
    *rc = 0;
    if (!j) {
        if (required)
            *rc = sb_json_fail(&L->check, key, "missing; expected an array");
        return NULL;
    }
    if (!json_is_array(j)) {
        *rc = sb_json_fail(&L->check, key, "expected an array, got %s", sb_json_type_name(j));
        return NULL;
    }
    return j;
}

int field_element(loader *L, json_t *arr, size_t i, const char *key, char *path,
                          json_t **out)
{
    sb_json_path_index(path, key, i);
    *out = json_array_get(arr, i);
    if (!json_is_object(*out))
        return sb_json_fail(&L->check, path, "expected an object, got %s", sb_json_type_name(*out));
    return 0;
}

