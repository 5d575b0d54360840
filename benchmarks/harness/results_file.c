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

/* The id of a baseline twin with its engine's own name: the engine is one
 * |-separated field of the id (suite.c), "|core@base|" -> "|core|". */
static void own_id(const char *id, const char *engine, size_t suffix_at, char *out, size_t size)
{
    char field[80];
    snprintf(field, sizeof field, "|%s|", engine);
    const char *at = strstr(id, field);
    if (!at) {
        snprintf(out, size, "%s", id);
        return;
    }
    snprintf(out, size, "%.*s|%.*s|%s", (int)(at - id), id, (int)suffix_at, engine, at + strlen(field));
}

int sb_results_split_baseline(const sb_results *all, const char *suffix, sb_results *base, sb_results *current,
                              char *err, size_t err_size)
{
    *base = (sb_results){0};
    *current = (sb_results){0};
    int rc = 0;
    for (size_t k = 0; rc == 0 && k < all->machine_count; ++k) {
        rc |= push(&base->machines, &base->machine_count, json_incref(all->machines[k]));
        rc |= push(&current->machines, &current->machine_count, json_incref(all->machines[k]));
    }
    for (size_t k = 0; rc == 0 && k < all->case_count; ++k) {
        json_t *c = all->cases[k];
        const char *engine = json_string_value(json_object_get(c, "engine"));
        const char *at = engine ? strstr(engine, suffix) : NULL;
        if (!at || at[strlen(suffix)] != '\0') {
            rc = push(&current->cases, &current->case_count, json_incref(c));
            continue;
        }
        json_t *twin = json_deep_copy(c);
        char id[1024], name[80];
        own_id(json_string_value(json_object_get(c, "case")), engine, (size_t)(at - engine), id, sizeof id);
        snprintf(name, sizeof name, "%.*s", (int)(at - engine), engine);
        if (!twin || json_object_set_new(twin, "case", json_string(id)) ||
            json_object_set_new(twin, "engine", json_string(name)) ||
            push(&base->cases, &base->case_count, twin)) {
            json_decref(twin);
            rc = -1;
        }
    }
    if (rc == 0 && base->case_count == 0) {
        snprintf(err, err_size, "no case of an engine named NAME%s: not an A/B run (stepbench run --baseline)", suffix);
        rc = -1;
    } else if (rc != 0) {
        snprintf(err, err_size, "out of memory");
    }
    if (rc != 0) {
        sb_results_free(base);
        sb_results_free(current);
    }
    return rc;
}
