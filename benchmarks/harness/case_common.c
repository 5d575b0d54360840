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
