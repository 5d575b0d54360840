/* stepbench harness — convergence-order fitting.
 *
 * The order is the least-squares slope of log error against log dt over the
 * asymptotic range. That range is found from the data, not from the
 * expected order: the longest run of consecutive dt values (at least
 * `min_points`) whose local slopes log(e_k/e_k+1)/log(h_k/h_k+1) agree to
 * within +-0.1, among points whose error lies between the round-off floor
 * and a ceiling past which the error is not small. Ties go to the finer dt.
 */
#ifndef STEPBENCH_FIT_H
#define STEPBENCH_FIT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Least-squares slope of y against x.
double sb_lsq_slope(const double *x, const double *y, size_t n);

typedef struct sb_order_fit {
    int ok;            ///< an asymptotic range of >= min_points was found
    double order;      ///< fitted slope
    size_t first;      ///< index of the first point used
    size_t count;      ///< points used
    int exact;         ///< every usable error was at the round-off floor
} sb_order_fit;

/// h[] strictly decreasing; err[k] the error at h[k]; floor[k] the
/// round-off floor for that run; errors above `ceiling` are not asymptotic.
sb_order_fit sb_fit_order(const double *h, const double *err, const double *floor, size_t n,
                          double ceiling, size_t min_points);

#ifdef __cplusplus
}
#endif

#endif
