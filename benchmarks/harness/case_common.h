/* stepbench harness — what every case kind uses (case_<kind>.c). */
#ifndef STEPBENCH_CASE_COMMON_H
#define STEPBENCH_CASE_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "case_kind.h"
#include "json_writer.h"

#ifdef __cplusplus
extern "C" {
#endif

/// "status" and "status_detail" of a case's record.
void sb_case_status(sb_json *j, const char *status, const char *detail);

/// dt made to divide the duration: duration / round(duration / dt).
double sb_case_whole_step(double duration, double dt);

/// The case's method options as the ABI takes them (pointing into the case); their count.
size_t sb_case_options(const sb_case *c, sb_option *out);

/// The id of a case at one dt: "KIND|SCENE|ENGINE|METHOD|dt=DT", then
/// "|NAME=VALUE" for each method option.
void sb_case_id_at_dt(const sb_case *c, char *out, size_t size);

/// Sorts `count` times ascending (for the median, min and max).
void sb_case_sort_times(uint64_t *ns, size_t count);

/// A timed loop shorter than this is run several times back to back in
/// each repeat (its inner runs), so that no figure rests on a handful of
/// timer ticks or on whether one interrupt fell inside it.
#define SB_CASE_MIN_TIMED_NS 5000000ull
#define SB_CASE_MAX_INNER_RUNS 10000

/// Inner runs per repeat for a loop whose untimed warm-up took `warmup_ns`:
/// enough for SB_CASE_MIN_TIMED_NS, at least 1, at most SB_CASE_MAX_INNER_RUNS.
int sb_case_inner_runs(uint64_t warmup_ns);

/// One figure of a case over its repeats, in the order they ran: the time
/// of one run in each (the repeat's total over its inner runs).
typedef struct sb_case_times {
    uint64_t *ns;
    int count, capacity;
} sb_case_times;

/// Room for `repeats` times; -1 when out of memory.
int sb_case_times_init(sb_case_times *t, int repeats);
/// Adds a repeat that took `total_ns` for `inner` runs.
void sb_case_times_add(sb_case_times *t, uint64_t total_ns, int inner);
/// Writes KEY (the median), KEY_min, KEY_max and KEY_repeats (every
/// repeat's time, in the order run), all in ns.
void sb_case_times_write(sb_json *j, const char *key, const sb_case_times *t);
void sb_case_times_free(sb_case_times *t);

/// The directory of converged-reference tables (NULL: none, computed in memory).
const char *sb_case_reference_cache(void);

#ifdef __cplusplus
}
#endif

#endif
