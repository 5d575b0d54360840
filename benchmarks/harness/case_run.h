/* stepbench harness — running one suite case and writing its JSON line. */
#ifndef STEPBENCH_CASE_RUN_H
#define STEPBENCH_CASE_RUN_H

#include <stdio.h>

#include "suite.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Runs the case in this process and writes its record to out, one JSON
/// line: {"case", "kind", "scene", "engine", "engine_version",
/// "precision", "method", "status", "status_detail", ...the kind's
/// figures}. Returns 0 when a line was written (any status).
int sb_run_case(const sb_case *c, const sb_host *host, FILE *out);

/// Runs a timing set (cases for which sb_case_same_timing_set holds) in
/// this process, its timed repeats round-robin (case_kind.h,
/// sb_case_timing), and writes one line per case, in the order given.
/// Returns 0 when the lines were written.
int sb_run_case_set(const sb_case *const *cases, size_t count, const sb_host *host, FILE *out);

/// Whether two cases are timed together: the same timed kind, group and
/// scene at the same dt (or the same sphere set) — the engines and methods
/// a report compares at one point.
int sb_case_same_timing_set(const sb_case *a, const sb_case *b);

/// Where accuracy cases keep converged references (converged_reference.h);
/// NULL (the default): computed in memory for every case.
void sb_case_set_reference_cache(const char *dir);

/// The machine record, the first line of a results file (no newline);
/// `commit` is the source commit the command was built from.
void sb_write_machine_record(FILE *out, const sb_host *host, const char *suite, const char *commit, int jobs);

#ifdef __cplusplus
}
#endif

#endif
