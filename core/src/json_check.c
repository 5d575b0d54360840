/* Validating JSON input with one wording for every refusal (json_check.h). */
#include "stepbench/json_check.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "stepbench/one_line.h"

/* jansson reads NaN/Infinity as bad tokens and 1e999 as an overflow; say
 * plainly that numbers must be finite. */
static const char *parse_reason(const json_error_t *e, const char *text, size_t length)
{
    static const char *const not_finite = "NaN and Infinity are not numbers in JSON (numbers must be finite)";
    if (strstr(e->text, "real number overflow"))
        return "number out of range (numbers must be finite doubles)";
    static const char *const tokens[] = {"'NaN'", "'nan'", "'Inf", "'inf", "'-Inf", "'-inf"};
    for (size_t k = 0; k < sizeof tokens / sizeof tokens[0]; ++k) {
        char near[32];
        snprintf(near, sizeof near, "invalid token near %s", tokens[k]);
        if (strstr(e->text, near))
            return not_finite;
    }
    if (strstr(e->text, "invalid token near '-'") && e->position > 0) {
        /* "-Infinity": jansson stops at the sign */
        const size_t position = (size_t)e->position;
        for (size_t at = position > 2 ? position - 2 : 0; at < position + 1 && at + 4 <= length; ++at)
            if (text[at] == '-' && (strncasecmp(text + at + 1, "inf", 3) == 0 || strncasecmp(text + at + 1, "nan", 3) == 0))
                return not_finite;
    }
    return e->text;
}

json_t *sb_json_parse(const sb_json_check *c, const char *text, size_t length)
{
    json_error_t e;
    json_t *root = json_loadb(text, length, JSON_REJECT_DUPLICATES, &e);
    if (!root) {
        snprintf(c->err, c->err_size, "%s:%d:%d: invalid JSON: %s", c->label, e.line, e.column,
                 parse_reason(&e, text, length));
        sb_one_line(c->err, c->err_size);
    }
    return root;
}

const char *sb_json_type_name(const json_t *j)
{
    switch (json_typeof(j)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_INTEGER: return "an integer";
    case JSON_REAL: return "a number";
    case JSON_TRUE:
    case JSON_FALSE: return "a boolean";
    case JSON_NULL: return "null";
    }
    return "a value";
}

int sb_json_fail(const sb_json_check *c, const char *path, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (path && *path)
        snprintf(c->err, c->err_size, "%s: %s: %s", c->label, path, msg);
    else
        snprintf(c->err, c->err_size, "%s: %s", c->label, msg);
    sb_one_line(c->err, c->err_size); /* keys and values quote the input */
    return -1;
}

int sb_json_check_keys(const sb_json_check *c, json_t *obj, const char *path, const char *const *allowed)
{
    const char *key;
    json_t *value;
    json_object_foreach(obj, key, value) {
        int known = 0;
        for (const char *const *a = allowed; *a && !known; ++a)
            known = strcmp(key, *a) == 0;
        if (known)
            continue;
        char list[256] = "", p[SB_JSON_PATH_MAX];
        for (const char *const *a = allowed; *a; ++a) {
            if (a != allowed)
                strncat(list, ", ", sizeof list - strlen(list) - 1);
            strncat(list, *a, sizeof list - strlen(list) - 1);
        }
        sb_json_path_key(p, path, key);
        return sb_json_fail(c, p, "unknown field; expected one of %s", list);
    }
    return 0;
}

void sb_json_path_key(char *out, const char *parent, const char *key)
{
    if (parent && *parent)
        snprintf(out, SB_JSON_PATH_MAX, "%s.%s", parent, key);
    else
        snprintf(out, SB_JSON_PATH_MAX, "%s", key);
}

void sb_json_path_index(char *out, const char *parent, size_t index)
{
    snprintf(out, SB_JSON_PATH_MAX, "%s[%zu]", parent, index);
}
