/* stepbench harness — the time ratio of two sets of repeats with a
 * distribution-free confidence interval: the Hodges–Lehmann estimate and
 * the Mann–Whitney (Moses) interval, on log times. */
#ifndef STEPBENCH_RATIO_INTERVAL_H
#define STEPBENCH_RATIO_INTERVAL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_ratio {
    double estimate;    ///< new / old: the median of all m·n pairwise ratios new_j / old_i
    double low, high;   ///< the interval: the k-th smallest and k-th largest pairwise ratio
    double confidence;  ///< its exact coverage under the Mann–Whitney null distribution (0: no interval)
} sb_ratio;

/// The ratio of `new_times` (n of them) to `old_times` (m), all > 0. The
/// interval aims at `level` (0.95): k is the largest with P(U < k) <= (1 -
/// level) / 2; when even k = 1 (the whole range of pairwise ratios) is
/// short of it (3 repeats against 3 give at most 90 %), k = 1 and
/// `confidence` says what it is. Exact null distribution of U up to m·n =
/// 10 000, its normal approximation beyond. 0, or -1 when a count is 0, a
/// time is not > 0, or memory runs out.
int sb_ratio_interval(const double *old_times, size_t m, const double *new_times, size_t n, double level,
                      sb_ratio *out);

/// The ratio of two cases timed side by side, repeat i of each in the same
/// round (an A/B run): the median of the n paired ratios new_i / old_i,
/// and the sign-test interval of order statistics around it, aiming at
/// `level` (k the largest with coverage 1 - 2 P(B <= k - 1) >= level, B ~
/// Binomial(n, 1/2); the whole range, with its coverage, when even that is
/// short: 3 pairs give 75 %, 5 pairs 93.8 %). A drift of the machine
/// between rounds cancels in each pair, which no unpaired interval can use.
/// 0, or -1 when n is 0, a time is not > 0, or memory runs out.
int sb_paired_ratio_interval(const double *old_times, const double *new_times, size_t n, double level,
                             sb_ratio *out);

#ifdef __cplusplus
}
#endif

#endif
