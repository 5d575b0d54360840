/* stepbench harness — what the case kinds share (internal to case_*.c). */
#ifndef STEPBENCH_CASE_KINDS_H
#define STEPBENCH_CASE_KINDS_H

#include <stddef.h>

#include "json_writer.h"
#include "plugin_host.h"
#include "suite.h"

/// "status" and "status_detail" of a case's record.
void sb_case_status(sb_json *j, const char *status, const char *detail);

/// dt made to divide the duration: duration / round(duration / dt).
double sb_case_whole_step(double duration, double dt);

/// The case's method options as the ABI takes them (pointing into the case); their count.
size_t sb_case_options(const sb_case *c, sb_option *out);

/// The directory of converged-reference tables (NULL: none, computed in memory).
const char *sb_case_reference_cache(void);

/// Stability and stiffness kinds: the search and its record fields.
void sb_case_stability(sb_json *j, const sb_host *host, const sb_engine *e, const sb_case *c, const sb_scene *s);

/// Extreme kind: one run and its outcome.
void sb_case_extreme(sb_json *j, const sb_engine *e, const sb_case *c, const sb_scene *s);

#endif
