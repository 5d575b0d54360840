/* stepbench harness — reading a results file of `stepbench run`: its
 * machine records and its case records by id. */
#ifndef STEPBENCH_RESULTS_FILE_H
#define STEPBENCH_RESULTS_FILE_H

#include <jansson.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_results {
    json_t **machines;  ///< {"record": "machine", ...}, in file order (several when shards were merged)
    size_t machine_count;
    json_t **cases;     ///< one per case id, in the order first seen; a later line for an id replaces it
    size_t case_count;
} sb_results;

/// Reads every line of `path`. 0, or -1 with one line in err: "PATH: cannot
/// read: …", "PATH:LINE: not a JSON line (…)", "PATH:LINE: neither a
/// machine record nor a case", "PATH: no results".
int sb_results_load(const char *path, sb_results *out, char *err, size_t err_size);
/// The case of that id, or NULL.
json_t *sb_results_find(const sb_results *r, const char *id);
void sb_results_free(sb_results *r);

/// One A/B results file (`stepbench run --baseline`) as two: `base` holds
/// the cases of engines NAME + suffix, renamed NAME (in their id too), and
/// `current` every other case; both share the machine records. 0, or -1
/// with one line in err (no baseline case: not an A/B run; out of memory).
int sb_results_split_baseline(const sb_results *all, const char *suffix, sb_results *base, sb_results *current,
                              char *err, size_t err_size);

#ifdef __cplusplus
}
#endif

#endif
