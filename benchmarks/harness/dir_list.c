/* Sorted directory listings. */
#define _POSIX_C_SOURCE 200809L
#include "dir_list.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

static int compare_names(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

int sb_list_files(const char *dir, const char *suffix, sb_names *out)
{
    out->names = NULL;
    out->count = 0;
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    size_t capacity = 0;
    const size_t suffix_len = strlen(suffix);
    struct dirent *ent;
    while ((ent = readdir(d)) != NULL) {
        const size_t len = strlen(ent->d_name);
        if (len <= suffix_len || strcmp(ent->d_name + len - suffix_len, suffix) != 0)
            continue;
        if (out->count == capacity) {
            capacity = capacity ? 2 * capacity : 16;
            char **grown = realloc(out->names, capacity * sizeof *grown);
            if (!grown)
                break;
            out->names = grown;
        }
        char *copy = strdup(ent->d_name);
        if (copy)
            out->names[out->count++] = copy;
    }
    closedir(d);
    if (out->count)
        qsort(out->names, out->count, sizeof out->names[0], compare_names);
    return 0;
}

void sb_names_free(sb_names *n)
{
    for (size_t i = 0; i < n->count; ++i)
        free(n->names[i]);
    free(n->names);
    n->names = NULL;
    n->count = 0;
}
