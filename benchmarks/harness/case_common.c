/* What every case kind uses (case_common.h). */
#include "case_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_run.h"

static const char *reference_cache_dir = NULL;

void sb_case_set_reference_cache(const char *dir)
{
    reference_cache_dir = dir;
}

const char *sb_case_reference_cache(void)
{
    return reference_cache_dir;
}

void sb_case_status(sb_json *j, const char *s, const char *detail)
{
    sb_json_key(j, "status");
    sb_json_string(j, s);
    sb_json_key(j, "status_detail");
    sb_json_string(j, detail ? detail : "");
}

double sb_case_whole_step(double duration, double dt)
{
    const double steps = fmax(1.0, nearbyint(duration / dt));
    return duration / steps;
}

size_t sb_case_options(const sb_case *c, sb_option *out)
{
    for (size_t i = 0; i < c->option_count; ++i)
        out[i] = (sb_option){c->option_name[i], c->option_value[i]};
    return c->option_count;
}

void sb_case_id_at_dt(const sb_case *c, char *out, size_t size)
{
    int used = snprintf(out, size, "%s|%s|%s|%s|dt=%.6g", c->kind->name, c->scene_name, c->engine, c->method, c->dt);
    for (size_t i = 0; i < c->option_count && used >= 0 && (size_t)used < size; ++i)
        used += snprintf(out + used, size - (size_t)used, "|%s=%s", c->option_name[i], c->option_value[i]);
}

static int compare_u64(const void *a, const void *b)
{
    const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

void sb_case_sort_times(uint64_t *ns, size_t count)
{
    qsort(ns, count, sizeof *ns, compare_u64);
}

int sb_case_inner_runs(uint64_t warmup_ns)
{
    if (warmup_ns >= SB_CASE_MIN_TIMED_NS)
        return 1;
    const uint64_t needed = (SB_CASE_MIN_TIMED_NS + warmup_ns - 1) / (warmup_ns ? warmup_ns : 1);
    return needed > SB_CASE_MAX_INNER_RUNS ? SB_CASE_MAX_INNER_RUNS : (int)needed;
}

int sb_case_times_init(sb_case_times *t, int repeats)
{
    t->count = 0;
    t->capacity = repeats > 0 ? repeats : 1;
    t->ns = malloc(sizeof *t->ns * (size_t)t->capacity);
    return t->ns ? 0 : -1;
}

void sb_case_times_add(sb_case_times *t, uint64_t total_ns, int inner)
{
    if (t->ns && t->count < t->capacity)
        t->ns[t->count++] = (total_ns + (uint64_t)inner / 2) / (uint64_t)(inner > 0 ? inner : 1);
}

void sb_case_times_write(sb_json *j, const char *key, const sb_case_times *t)
{
    const size_t n = (size_t)t->count;
    uint64_t *sorted = malloc(sizeof *sorted * (n ? n : 1));
    if (!sorted || n == 0) {
        free(sorted);
        return;
    }
    memcpy(sorted, t->ns, sizeof *sorted * n);
    sb_case_sort_times(sorted, n);
    char name[64];
    sb_json_key(j, key);
    sb_json_integer(j, (long long)sorted[n / 2]);
    snprintf(name, sizeof name, "%s_min", key);
    sb_json_key(j, name);
    sb_json_integer(j, (long long)sorted[0]);
    snprintf(name, sizeof name, "%s_max", key);
    sb_json_key(j, name);
    sb_json_integer(j, (long long)sorted[n - 1]);
    snprintf(name, sizeof name, "%s_repeats", key);
    sb_json_key(j, name);
    sb_json_array(j);
    for (size_t k = 0; k < n; ++k)
        sb_json_integer(j, (long long)t->ns[k]);
    sb_json_end_array(j);
    free(sorted);
}

void sb_case_times_free(sb_case_times *t)
{
    free(t->ns);
    t->ns = NULL;
    t->count = t->capacity = 0;
}
