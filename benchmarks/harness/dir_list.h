/* stepbench harness — the files of a directory with a given suffix, sorted. */
#ifndef STEPBENCH_DIR_LIST_H
#define STEPBENCH_DIR_LIST_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_names {
    char **names;  ///< file names (not paths), sorted
    size_t count;
} sb_names;

/// 0 with the list (possibly empty), or -1 when the directory cannot be opened.
int sb_list_files(const char *dir, const char *suffix, sb_names *out);
void sb_names_free(sb_names *names);

#ifdef __cplusplus
}
#endif

#endif
