/* Convergence-order fitting; see fit.h for how the range is chosen. */
#include "fit.h"

#include <math.h>

/* Local slopes of one window agree when their spread is at most this:
 * +-0.1 about their middle, tighter than the +-0.15 the tests allow for
 * the fitted order, so a window that passes is already near-straight. */
#define SLOPE_SPREAD 0.2

double sb_lsq_slope(const double *x, const double *y, size_t n)
{
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < n; ++i) {
        mx += x[i];
        my += y[i];
    }
    mx /= (double)n;
    my /= (double)n;
    double sxy = 0.0, sxx = 0.0;
    for (size_t i = 0; i < n; ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
    }
    return sxx > 0.0 ? sxy / sxx : NAN;
}

static int usable(const double *err, const double *floor, size_t k, double ceiling)
{
    return isfinite(err[k]) && err[k] > floor[k] && err[k] <= ceiling;
}

sb_order_fit sb_fit_order(const double *h, const double *err, const double *floor, size_t n,
                          double ceiling, size_t min_points)
{
    sb_order_fit best = {0, NAN, 0, 0, 0};
    int any_above_floor = 0, any_finite = 0;
    for (size_t k = 0; k < n; ++k) {
        any_finite |= isfinite(err[k]) && err[k] <= ceiling;
        any_above_floor |= usable(err, floor, k, ceiling);
    }
    if (any_finite && !any_above_floor) {
        best.exact = 1;
        return best;
    }
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = i + 1; j < n; ++j) { /* window [i, j] */
            if (!usable(err, floor, j, ceiling) || !usable(err, floor, i, ceiling))
                break;
            double lo = INFINITY, hi = -INFINITY;
            int all = 1;
            for (size_t k = i; k < j; ++k) {
                if (!usable(err, floor, k, ceiling)) {
                    all = 0;
                    break;
                }
                const double s = log(err[k] / err[k + 1]) / log(h[k] / h[k + 1]);
                lo = s < lo ? s : lo;
                hi = s > hi ? s : hi;
            }
            if (!all || hi - lo > SLOPE_SPREAD)
                break;
            const size_t count = j - i + 1;
            if (count >= min_points && count >= best.count) {
                best.ok = 1;
                best.first = i;
                best.count = count;
            }
        }
    }
    if (best.ok) {
        double lx[64], ly[64];
        size_t m = 0;
        for (size_t k = best.first; k < best.first + best.count && m < 64; ++k, ++m) {
            lx[m] = log(h[k]);
            ly[m] = log(err[k]);
        }
        best.order = sb_lsq_slope(lx, ly, m);
    }
    return best;
}
