/* Two results files compared case by case (compare.h). */
#include "compare.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The per-repeat times of a timed case, in ns: an accuracy case's
 * wall_ns_repeats, a pairs case's build + query per repeat. A record from
 * before every repeat was kept has its median, min and max, which are
 * every repeat when there were at most 3; otherwise its median alone.
 * 0 when the case is not timed (or not ok). */
static size_t times_of(json_t *c, double **out)
{
    *out = NULL;
    const char *kind = json_string_value(json_object_get(c, "kind"));
    const char *status = json_string_value(json_object_get(c, "status"));
    if (!kind || !status || strcmp(status, "ok") != 0)
        return 0;
    const int pairs = strcmp(kind, "pairs") == 0;
    if (!pairs && strcmp(kind, "accuracy") != 0)
        return 0;
    const char *keys[2] = {pairs ? "build_ns" : "wall_ns", pairs ? "query_ns" : NULL};
    json_t *lists[2] = {NULL, NULL};
    size_t n = 0;
    for (int k = 0; k < 2 && keys[k]; ++k) {
        char name[32];
        snprintf(name, sizeof name, "%s_repeats", keys[k]);
        lists[k] = json_object_get(c, name);
        n = k == 0 ? json_array_size(lists[0]) : (json_array_size(lists[k]) == n ? n : 0);
        if (!json_is_number(json_object_get(c, keys[k])))
            return 0;
    }
    const long long repeats = json_integer_value(json_object_get(c, "repeats"));
    json_t *fastest = json_object_get(c, "wall_ns_min"), *slowest = json_object_get(c, "wall_ns_max");
    if (n == 0 && !pairs && json_is_number(fastest) && json_is_number(slowest) && (repeats == 2 || repeats == 3)) {
        double *t = malloc(sizeof *t * 3);
        if (!t)
            return 0;
        t[0] = json_number_value(fastest);
        t[1] = json_number_value(slowest);
        t[2] = json_number_value(json_object_get(c, "wall_ns")); /* the third, for 3 */
        *out = t;
        return (size_t)repeats;
    }
    if (n == 0)
        n = 1; /* the median alone */
    double *t = malloc(sizeof *t * n);
    if (!t)
        return 0;
    for (size_t i = 0; i < n; ++i) {
        t[i] = 0.0;
        for (int k = 0; k < 2 && keys[k]; ++k)
            t[i] += json_array_size(lists[k]) ? json_number_value(json_array_get(lists[k], i))
                                              : json_number_value(json_object_get(c, keys[k]));
    }
    *out = t;
    return n;
}

static double median_of(json_t *c)
{
    const char *kind = json_string_value(json_object_get(c, "kind"));
    if (kind && strcmp(kind, "pairs") == 0)
        return json_number_value(json_object_get(c, "build_ns")) + json_number_value(json_object_get(c, "query_ns"));
    return json_number_value(json_object_get(c, "wall_ns"));
}

static void time_case(sb_compared_case *cc, json_t *o, json_t *n, double level, int paired)
{
    double *a = NULL, *b = NULL;
    const size_t m = times_of(o, &a), k = times_of(n, &b);
    cc->paired = paired && m == k;
    if (m && k &&
            (cc->paired ? sb_paired_ratio_interval(a, b, m, level, &cc->ratio)
                    : sb_ratio_interval(a, m, b, k, level, &cc->ratio)) == 0) {
        cc->timed = 1;
        cc->old_ns = median_of(o);
        cc->new_ns = median_of(n);
        cc->old_repeats = m;
        cc->new_repeats = k;
        if (cc->ratio.confidence < SB_VERDICT_CONFIDENCE)
            cc->verdict = SB_TIME_NO_VERDICT;
        else if (cc->ratio.low > 1.0)
            cc->verdict = SB_TIME_SLOWER;
        else if (cc->ratio.high < 1.0)
            cc->verdict = SB_TIME_FASTER;
        else
            cc->verdict = SB_TIME_SAME;
    }
    free(a), free(b);
}

/* A number both records hold that differs between them: "NAME A → B UNIT". */
static int number_change(json_t *o, json_t *n, const char *key, const char *name, const char *format,
                         const char *unit, char *out, size_t size)
{
    json_t *a = json_object_get(o, key), *b = json_object_get(n, key);
    if (!json_is_number(a) || !json_is_number(b) || json_number_value(a) == json_number_value(b))
        return 0;
    const double x = json_number_value(a), y = json_number_value(b);
    char from[32], to[32];
    snprintf(from, sizeof from, format, x);
    snprintf(to, sizeof to, format, y);
    const int used = snprintf(out, size, "%s %s → %s%s", name, from, to, unit);
    if (x != 0.0 && used > 0 && (size_t)used < size)
        snprintf(out + used, size - (size_t)used, " (%+.3g %%)", 100.0 * (y - x) / fabs(x));
    return 1;
}

static void status_change(sb_compared_case *cc, json_t *o, json_t *n)
{
    const char *detail = n ? json_string_value(json_object_get(n, "status_detail")) : NULL;
    if (!n)
        snprintf(cc->status_change, sizeof cc->status_change, "not in NEW (was %s)", cc->old_status);
    else if (!o && strcmp(cc->new_status, "ok") != 0)
        snprintf(cc->status_change, sizeof cc->status_change, "new case, %s%s%s", cc->new_status,
                 detail && *detail ? ": " : "", detail ? detail : "");
    else if (o && strcmp(cc->old_status, cc->new_status) != 0)
        snprintf(cc->status_change, sizeof cc->status_change, "%s → %s%s%s", cc->old_status, cc->new_status,
                 detail && *detail ? ": " : "", detail ? detail : "");
    else if (o && (strcmp(cc->kind, "stability") == 0 || strcmp(cc->kind, "stiffness") == 0))
        number_change(o, n, "limit_dt", "largest stable dt", "%.6g", " s", cc->status_change,
                      sizeof cc->status_change);
}

static void error_change(sb_compared_case *cc, json_t *o, json_t *n)
{
    if (!o || !n)
        return;
    char *out = cc->error_change;
    const size_t size = sizeof cc->error_change;
    if (strcmp(cc->kind, "convergence") == 0)
        number_change(o, n, "measured_order", "fitted order", "%.4g", "", out, size);
    else if (strcmp(cc->kind, "pairs") == 0)
        number_change(o, n, "pairs", "pairs", "%.0f", "", out, size);
    else
        number_change(o, n, "max_pos", "max error", "%.4g", " m", out, size);
}

static void compare_case(sb_compared_case *cc, json_t *o, json_t *n, double level, int paired)
{
    json_t *either = n ? n : o;
    cc->id = json_string_value(json_object_get(either, "case"));
    cc->kind = json_string_value(json_object_get(either, "kind"));
    if (!cc->kind)
        cc->kind = "?";
    cc->old_status = o ? json_string_value(json_object_get(o, "status")) : NULL;
    cc->new_status = n ? json_string_value(json_object_get(n, "status")) : NULL;
    if (o && !cc->old_status)
        cc->old_status = "?";
    if (n && !cc->new_status)
        cc->new_status = "?";
    if (o && n)
        time_case(cc, o, n, level, paired);
    status_change(cc, o, n);
    error_change(cc, o, n);
}

/* The machine fields that make timings comparable, and the engines. */
static void machine_differences(const sb_results *a, const sb_results *b, char *out, size_t size)
{
    out[0] = '\0';
    size_t used = 0;
#define SAY(...)                                                                          \
    do {                                                                                  \
        if (used < size)                                                                  \
            used += (size_t)snprintf(out + used, size - used, "%s", used ? "; " : "");  \
        if (used < size)                                                                  \
            used += (size_t)snprintf(out + used, size - used, __VA_ARGS__);              \
    } while (0)
    if (!a->machine_count || !b->machine_count) {
        SAY("%s has no machine record", a->machine_count ? "NEW" : "OLD");
        return;
    }
    if (a->machine_count > 1 || b->machine_count > 1)
        SAY("%zu machine records in OLD, %zu in NEW (merged shards): only the first of each is compared",
            a->machine_count, b->machine_count);
    json_t *ma = a->machines[0], *mb = b->machines[0];
    static const char *const fields[] = {"cpu", "cores", "memory_bytes", "kernel", "compiler", "jobs", NULL};
    for (const char *const *f = fields; *f; ++f) {
        json_t *x = json_object_get(ma, *f), *y = json_object_get(mb, *f);
        if (json_equal(x, y) || (!x && !y))
            continue;
        char *sx = x ? json_dumps(x, JSON_ENCODE_ANY) : NULL, *sy = y ? json_dumps(y, JSON_ENCODE_ANY) : NULL;
        SAY("%s (%s / %s)", *f, sx ? sx : "none", sy ? sy : "none");
        free(sx), free(sy);
    }
    json_t *ea = json_object_get(ma, "engines"), *eb = json_object_get(mb, "engines");
    for (int pass = 0; pass < 2; ++pass) {
        json_t *from = pass ? eb : ea, *to = pass ? ea : eb;
        size_t i, j;
        json_t *e, *f;
        json_array_foreach(from, i, e) {
            const char *name = json_string_value(json_object_get(e, "name"));
            json_t *match = NULL;
            json_array_foreach(to, j, f) {
                const char *other = json_string_value(json_object_get(f, "name"));
                if (name && other && strcmp(name, other) == 0)
                    match = f;
            }
            if (!name)
                continue;
            if (!match) {
                SAY("engine %s only in %s", name, pass ? "NEW" : "OLD");
            } else if (!pass && !json_equal(e, match)) {
                SAY("engine %s %s %s / %s %s", name, json_string_value(json_object_get(e, "version")),
                    json_string_value(json_object_get(e, "precision")),
                    json_string_value(json_object_get(match, "version")),
                    json_string_value(json_object_get(match, "precision")));
            }
        }
    }
#undef SAY
}

int sb_compare(const sb_results *old_results, const sb_results *new_results, double level, int paired,
               sb_comparison *out)
{
    *out = (sb_comparison){0};
    out->level = level;
    out->paired = paired;
    out->geomean_ratio = NAN;
    const size_t most = old_results->case_count + new_results->case_count;
    out->cases = calloc(most ? most : 1, sizeof *out->cases);
    if (!out->cases)
        return -1;
    for (size_t k = 0; k < new_results->case_count; ++k) {
        json_t *n = new_results->cases[k];
        compare_case(&out->cases[out->count++], sb_results_find(old_results, json_string_value(json_object_get(n, "case"))),
                     n, level, paired);
    }
    for (size_t k = 0; k < old_results->case_count; ++k) {
        json_t *o = old_results->cases[k];
        if (!sb_results_find(new_results, json_string_value(json_object_get(o, "case"))))
            compare_case(&out->cases[out->count++], o, NULL, level, paired);
    }
    double log_sum = 0.0;
    for (size_t k = 0; k < out->count; ++k) {
        const sb_compared_case *cc = &out->cases[k];
        if (cc->timed) {
            ++out->timed;
            log_sum += log(cc->ratio.estimate);
            out->slower += cc->verdict == SB_TIME_SLOWER;
            out->faster += cc->verdict == SB_TIME_FASTER;
        }
        out->only_old += cc->new_status == NULL;
        out->only_new += cc->old_status == NULL;
        out->status_changes += cc->status_change[0] != '\0';
        out->error_changes += cc->error_change[0] != '\0';
    }
    if (out->timed)
        out->geomean_ratio = exp(log_sum / (double)out->timed);
    machine_differences(old_results, new_results, out->machine_differences, sizeof out->machine_differences);
    return 0;
}

void sb_comparison_free(sb_comparison *c)
{
    free(c->cases);
    *c = (sb_comparison){0};
}
