/* Time ratio with a Mann–Whitney interval (ratio_interval.h).
 *
 * Work on log times, where "new is r times old" is a shift by log r. For
 * old x_1..x_m and new y_1..y_n take the m·n differences
 * d_ij = log y_j − log x_i, sorted. The Mann–Whitney statistic
 * U(δ) = #{d_ij < δ} is, when the new sample is the old shifted by δ,
 * distributed as under the null hypothesis whatever the times'
 * distribution. Hence with k such that P(U ≤ k − 1) ≤ α/2,
 *     P(d_(k) ≤ δ ≤ d_(mn+1−k)) ≥ 1 − 2 P(U ≤ k − 1)
 * (Moses 1953; Hollander & Wolfe, Nonparametric Statistical Methods,
 * §4.3), and the Hodges–Lehmann estimate of δ is the median of the d_ij.
 * Exponentiated, both are ratios. No random resampling: the same inputs
 * always give the same interval.
 *
 * The null distribution of U: with c(m, n, u) the number of orderings of
 * m x's and n y's with U = u, c(m, n, u) = c(m − 1, n, u − n) + c(m, n − 1, u)
 * (U counting pairs with y_j < x_i: the largest of all m + n is an x, which
 * beats all n y's, or a y, which beats none), over C(m + n, m) orderings. */
#include "ratio_interval.h"

#include <math.h>
#include <stdlib.h>

static int compare_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

/* P(U <= u) for u = 0 .. m·n into cdf (m·n + 1 entries), by the recurrence
 * over n with a rolling table per m. Counts as doubles: C(m + n, m) stays
 * exact enough (relative 1e-16) far past the sizes used here. */
static int exact_cdf(size_t m, size_t n, double *cdf)
{
    const size_t top = m * n;
    /* table[a][u] = c(a, b, u) for the current b, a = 0..m */
    double *table = calloc((m + 1) * (top + 1), sizeof *table);
    if (!table)
        return -1;
    for (size_t a = 0; a <= m; ++a)
        table[a * (top + 1)] = 1.0; /* b = 0: one ordering, U = 0 */
    for (size_t b = 1; b <= n; ++b)
        for (size_t a = 1; a <= m; ++a) {
            /* c(a, b, u) = c(a - 1, b, u - b) + c(a, b - 1, u); row a - 1 already holds b,
             * row a still holds b - 1 */
            double *row = table + a * (top + 1);
            const double *below = table + (a - 1) * (top + 1);
            for (size_t u = a * b + 1; u-- > 0;)
                row[u] = row[u] + (u >= b ? below[u - b] : 0.0);
        }
    const double *counts = table + m * (top + 1);
    double total = 0.0;
    for (size_t u = 0; u <= top; ++u)
        total += counts[u];
    double running = 0.0;
    for (size_t u = 0; u <= top; ++u) {
        running += counts[u];
        cdf[u] = running / total;
    }
    free(table);
    return 0;
}

int sb_ratio_interval(const double *old_times, size_t m, const double *new_times, size_t n, double level,
                      sb_ratio *out)
{
    *out = (sb_ratio){NAN, NAN, NAN, 0.0};
    if (m == 0 || n == 0)
        return -1;
    for (size_t i = 0; i < m; ++i)
        if (!(old_times[i] > 0.0))
            return -1;
    for (size_t j = 0; j < n; ++j)
        if (!(new_times[j] > 0.0))
            return -1;
    const size_t mn = m * n;
    double *d = malloc(sizeof *d * mn);
    if (!d)
        return -1;
    for (size_t i = 0; i < m; ++i)
        for (size_t j = 0; j < n; ++j)
            d[i * n + j] = log(new_times[j]) - log(old_times[i]);
    qsort(d, mn, sizeof *d, compare_double);
    const double median = mn % 2 ? d[mn / 2] : 0.5 * (d[mn / 2 - 1] + d[mn / 2]);
    const double tail = 0.5 * (1.0 - level);
    size_t k = 1;
    double below = 0.0; /* P(U <= k - 1) */
    if (mn <= 10000) {
        double *cdf = malloc(sizeof *cdf * (mn + 1));
        if (!cdf || exact_cdf(m, n, cdf) != 0) {
            free(cdf), free(d);
            return -1;
        }
        while (k < (mn + 1) / 2 && cdf[k] <= tail)
            ++k;
        below = cdf[k - 1];
        free(cdf);
    } else {
        /* U is close to normal, mean mn/2 and variance mn(m + n + 1)/12:
         * k - 1/2 at z standard deviations below the mean (continuity
         * corrected), z from the tail by bisection on erfc */
        const double sd = sqrt((double)mn * (double)(m + n + 1) / 12.0);
        double lo = 0.0, hi = 40.0;
        for (int it = 0; it < 200; ++it) {
            const double z = 0.5 * (lo + hi);
            if (0.5 * erfc(z / sqrt(2.0)) > tail)
                lo = z;
            else
                hi = z;
        }
        const double kk = floor(0.5 * (double)mn - hi * sd + 0.5);
        k = kk < 1.0 ? 1 : (size_t)kk;
        below = 0.5 * erfc(-(((double)k - 0.5) - 0.5 * (double)mn) / sd / sqrt(2.0));
    }
    *out = (sb_ratio){exp(median), exp(d[k - 1]), exp(d[mn - k]), 1.0 - 2.0 * below};
    free(d);
    return 0;
}

/* The paired ratio (ratio_interval.h). Repeat i of the new case and of
 * the old one ran side by side in one round, so r_i = new_i / old_i has
 * the round's drift divided out. Under "the median ratio is ρ" each r_i
 * lies above ρ with probability 1/2, independently: the number above is
 * Binomial(n, 1/2), and the order statistics give the sign-test interval
 *     P(r_(k) <= ρ <= r_(n+1-k)) = 1 - 2 P(B <= k - 1)
 * (Hollander & Wolfe, §3.6), with the median of the r_i the estimate. */
int sb_paired_ratio_interval(const double *old_times, const double *new_times, size_t n, double level, sb_ratio *out)
{
    *out = (sb_ratio){0};
    if (n == 0)
        return -1;
    double *r = malloc(sizeof *r * n);
    if (!r)
        return -1;
    for (size_t i = 0; i < n; ++i) {
        if (!(old_times[i] > 0.0) || !(new_times[i] > 0.0)) {
            free(r);
            return -1;
        }
        r[i] = new_times[i] / old_times[i];
    }
    qsort(r, n, sizeof *r, compare_double);
    out->estimate = n % 2 ? r[n / 2] : sqrt(r[n / 2 - 1] * r[n / 2]);
    /* P(B <= j) for B ~ Binomial(n, 1/2), accumulated term by term */
    double below = 0.0, term = pow(0.5, (double)n); /* C(n, 0) / 2^n */
    size_t k = 0;
    for (size_t j = 0; 2 * (j + 1) <= n; ++j) {
        below += term;                                /* P(B <= j) */
        term *= (double)(n - j) / (double)(j + 1);    /* C(n, j + 1) / 2^n */
        const double coverage = 1.0 - 2.0 * below;    /* of [r_(j+1), r_(n-j)] */
        if (k == 0 || coverage >= level) {
            k = j + 1;
            out->confidence = coverage;
        }
        if (coverage < level)
            break;
    }
    if (k > 0) {
        out->low = r[k - 1];
        out->high = r[n - k];
    }
    free(r);
    return 0;
}

