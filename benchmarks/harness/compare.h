/* stepbench harness — two results files compared case by case: time
 * ratios with their intervals (ratio_interval.h), status changes, error
 * changes, and how the machines differ. `stepbench compare` prints it. */
#ifndef STEPBENCH_COMPARE_H
#define STEPBENCH_COMPARE_H

#include <stddef.h>

#include "ratio_interval.h"
#include "results_file.h"

#ifdef __cplusplus
extern "C" {
#endif

/// What the interval says about a timed case.
typedef enum sb_time_verdict {
    SB_TIME_SAME,        ///< the interval holds 1: no change the repeats can tell from noise
    SB_TIME_SLOWER,      ///< the whole interval above 1
    SB_TIME_FASTER,      ///< the whole interval below 1
    SB_TIME_NO_VERDICT   ///< too few repeats for an interval of SB_VERDICT_CONFIDENCE (1 against any, 2 against 2)
} sb_time_verdict;

/// The least confidence an interval needs to call a case slower or faster.
#define SB_VERDICT_CONFIDENCE 0.8

typedef struct sb_compared_case {
    const char *id, *kind;
    const char *old_status, *new_status; ///< NULL: the case is not in that file
    int timed;                           ///< ok in both, with times: the fields below hold
    double old_ns, new_ns;               ///< the medians of the repeats
    size_t old_repeats, new_repeats;
    sb_ratio ratio;                      ///< new / old
    int paired;                          ///< ratio from repeats paired by round (an A/B run), not all pairs
    sb_time_verdict verdict;
    char status_change[384];             ///< "" or what changed: status, presence, stability limit
    char error_change[256];              ///< "" or what changed: max error, fitted order, pair count
} sb_compared_case;

typedef struct sb_comparison {
    sb_compared_case *cases;             ///< every id of either file: NEW's order, then those only in OLD
    size_t count;
    char machine_differences[1024];      ///< "" or "cpu (\"A\" / \"B\"); cores (2 / 4); ..."
    double level;                        ///< the confidence aimed at
    int paired;                          ///< an A/B run: each case's repeats paired with its twin's, round by round
    size_t timed, slower, faster, status_changes, error_changes, only_old, only_new;
    double geomean_ratio;                ///< of the timed cases' ratios (NaN when none)
} sb_comparison;

/// Compares; the comparison points into both results, which must outlive
/// it. `paired`: the two are the builds of one A/B run (results_file.h), so
/// repeat i of a case and of its twin ran in the same round and each
/// case's ratio is the paired one (sb_paired_ratio_interval; the unpaired
/// when the repeat counts differ). 0, or -1 when out of memory.
int sb_compare(const sb_results *old_results, const sb_results *new_results, double level, int paired,
               sb_comparison *out);
void sb_comparison_free(sb_comparison *c);

#ifdef __cplusplus
}
#endif

#endif
