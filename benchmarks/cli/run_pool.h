/* stepbench run — the worker pool: the cases to run, grouped into timing
 * sets (sb_case_same_timing_set), each set in its own worker process,
 * `jobs` at a time, every record appended to the results file as it
 * arrives. */
#ifndef STEPBENCH_RUN_POOL_H
#define STEPBENCH_RUN_POOL_H

#include <stddef.h>

#include "plugin_host.h"
#include "suite.h"

/// Runs the suite's cases `todo` and appends one line per case to `fd`. A
/// worker past `timeout` seconds per case of its set is killed. A worker
/// that dies or is killed while timing a set of several cases has its
/// cases without a record run again one at a time; a single case's worker
/// that does is recorded as "crashed" or "timeout". Progress goes to
/// stderr. 0, or -1 when a write or a fork failed.
int sb_run_pool(const sb_suite *suite, const size_t *todo, size_t todo_count, const sb_host *host, int fd,
                long long jobs, long long timeout);

/// Writes all of text to fd and syncs it; 0, or -1.
int sb_append_line(int fd, const char *text, size_t length);

#endif
