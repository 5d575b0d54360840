/* stepbench harness — does a plugin do what its descriptor says?
 *
 * `stepbench conformance PLUGIN` runs these checks on one loaded engine and
 * prints a line per check (cmd_conformance.c adds the two that need a
 * process of their own: nothing on stdout, destroy without leaks).
 *
 *   descriptor     names, versions, unique methods, method capabilities
 *                  within the engine's
 *   bad arguments  an unknown method or option: SB_ERR_INVALID and a message
 *   refuses        a probe scene needing what the method lacks:
 *                  SB_ERR_UNSUPPORTED and a message
 *   handles        a probe scene of each capability it claims: created,
 *                  stepped, finite
 *   order: SCENE   the declared order against the one fitted on each shipped
 *                  closed-form scene it can express (a method that ignores
 *                  what the scene holds does not converge to its closed form)
 *   precision      the initial state read back at once: exact in double,
 *                  rounded to float's 24 bits in float
 *   read_state     particle_count * dim numbers in each array, nothing past
 *                  them, either pointer may be NULL
 *   repeat         two runs bit-identical, one after the other and interleaved
 *                  (reported, not a failure: determinism is not promised)
 *   pairs          each pair method's pairs equal to brute force, i < j, once
 */
#ifndef STEPBENCH_CONFORMANCE_H
#define STEPBENCH_CONFORMANCE_H

#include <stddef.h>

#include "plugin_host.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sb_check_result {
    SB_CHECK_PASS = 0,
    SB_CHECK_FAIL = 1,
    SB_CHECK_NOTE = 2,  ///< reported, not a failure
    SB_CHECK_SKIP = 3   ///< could not be checked, with the reason
} sb_check_result;

typedef struct sb_check_line {
    char check[48];
    char method[48];      ///< "" for an engine-wide check
    sb_check_result result;
    char figure[400];     ///< what was measured, or why it failed
} sb_check_line;

typedef struct sb_conformance {
    sb_check_line *lines;
    size_t count, capacity;
} sb_conformance;

typedef struct sb_conformance_options {
    const char *scenes_dir; ///< the shipped closed-form scenes
    const char *method;     ///< NULL: every method
    size_t levels;          ///< dt levels of each order sweep (from duration / 50)
} sb_conformance_options;

/// Runs every check on `engine`, appending its lines to *out.
void sb_conformance_run(const sb_engine *engine, const sb_conformance_options *options, sb_conformance *out);

/// Appends one line (the command adds its own checks this way).
void sb_conformance_add(sb_conformance *c, const char *check, const char *method, sb_check_result result,
                        const char *fmt, ...) __attribute__((format(printf, 5, 6)));

/// Creates, steps, reads and destroys an instance of every method twice and
/// runs every pair method once: what the leak check runs under valgrind.
void sb_conformance_lifecycle(const sb_engine *engine);

const char *sb_check_result_name(sb_check_result result);
void sb_conformance_free(sb_conformance *c);

#ifdef __cplusplus
}
#endif

#endif
