/* stepbench harness — what every case kind uses (case_<kind>.c). */
#ifndef STEPBENCH_CASE_COMMON_H
#define STEPBENCH_CASE_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "case_kind.h"
#include "json_writer.h"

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

/// The directory of converged-reference tables (NULL: none, computed in memory).
const char *sb_case_reference_cache(void);

#endif
