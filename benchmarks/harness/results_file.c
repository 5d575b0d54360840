/* Reading a results file (results_file.h). */
#define _POSIX_C_SOURCE 200809L
#include "results_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int push(json_t ***list, size_t *count, json_t *item)
{
    json_t **grown = realloc(*list, sizeof **list * (*count + 1));
    if (!grown)
        return -1;
    *list = grown;
    (*list)[(*count)++] = item;
    return 0;
}

json_t *sb_results_find(const sb_results *r, const char *id)
{
    for (size_t k = 0; k < r->case_count; ++k)
        if (strcmp(json_string_value(json_object_get(r->cases[k], "case")), id) == 0)
            return r->cases[k];
    return NULL;
}

int sb_results_load(const char *path, sb_results *out, char *err, size_t err_size)
{
    *out = (sb_results){0};
    err[0] = '\0';
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, err_size, "%s: cannot read: %s", path, strerror(errno));
        return -1;
    }
    char *line = NULL;
    size_t capacity = 0, number = 0;
    ssize_t length;
    int rc = 0;
    while (rc == 0 && (length = getline(&line, &capacity, f)) >= 0) {
        ++number;
        size_t used = (size_t)length;
        while (used > 0 && (line[used - 1] == '\n' || line[used - 1] == '\r' || line[used - 1] == ' '))
            --used;
        if (used == 0)
            continue;
        json_error_t e;
        json_t *j = json_loadb(line, used, JSON_REJECT_DUPLICATES, &e);
        json_t *record = j ? json_object_get(j, "record") : NULL, *id = j ? json_object_get(j, "case") : NULL;
        if (!j) {
            snprintf(err, err_size, "%s:%zu: not a JSON line (%s)", path, number, e.text);
            rc = -1;
        } else if (json_is_string(record) && strcmp(json_string_value(record), "machine") == 0) {
            if ((rc = push(&out->machines, &out->machine_count, j)) != 0)
                json_decref(j);
        } else if (json_is_string(id)) {
            json_t *earlier = sb_results_find(out, json_string_value(id));
            if (earlier) {
                json_object_clear(earlier);
                json_object_update(earlier, j);
                json_decref(j);
            } else if ((rc = push(&out->cases, &out->case_count, j)) != 0) {
                json_decref(j);
            }
        } else {
            snprintf(err, err_size, "%s:%zu: neither a machine record nor a case", path, number);
            json_decref(j);
            rc = -1;
        }
        if (rc != 0 && !err[0])
            snprintf(err, err_size, "%s: out of memory", path);
    }
    free(line);
    fclose(f);
    if (rc == 0 && out->machine_count == 0 && out->case_count == 0) {
        snprintf(err, err_size, "%s: no results", path);
        rc = -1;
    }
    if (rc != 0)
        sb_results_free(out);
    return rc;
}

void sb_results_free(sb_results *r)
{
    for (size_t k = 0; k < r->machine_count; ++k)
        json_decref(r->machines[k]);
    for (size_t k = 0; k < r->case_count; ++k)
        json_decref(r->cases[k]);
    free(r->machines);
    free(r->cases);
    *r = (sb_results){0};
}
