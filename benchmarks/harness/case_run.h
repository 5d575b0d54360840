/* stepbench harness — running one suite case and writing its JSON line. */
#ifndef STEPBENCH_CASE_RUN_H
#define STEPBENCH_CASE_RUN_H

#include <stdio.h>

#include "suite.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Runs the case in this process and writes one JSON object (no newline)
/// to out: {"case", "kind", "scene", "engine", "engine_version",
/// "precision", "method", "status", "status_detail", ...the kind's
/// figures}. Returns 0 when a line was written (any status).
int sb_run_case(const sb_case *c, const sb_host *host, FILE *out);

/// Where accuracy cases keep converged references (converged_reference.h);
/// NULL (the default): computed in memory for every case.
void sb_case_set_reference_cache(const char *dir);

/// The machine record, the first line of a results file (no newline).
void sb_write_machine_record(FILE *out, const sb_host *host, const char *suite, const char *source_dir, int jobs);

#ifdef __cplusplus
}
#endif

#endif
