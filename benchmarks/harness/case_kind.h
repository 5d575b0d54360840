/* stepbench harness — a kind of suite case (accuracy, stability, ...) as
 * one row: what its suite group takes, how its cases are named, and how one
 * case runs. Each kind is one file, case_<kind>.c, defining its row; the
 * table in case_kinds.c lists the rows. The suite expands groups and the
 * worker runs cases through the row alone. */
#ifndef STEPBENCH_CASE_KIND_H
#define STEPBENCH_CASE_KIND_H

#include <stddef.h>

#include "json_writer.h"
#include "plugin_host.h"
#include "suite.h"

#ifdef __cplusplus
extern "C" {
#endif

/// What one case of a group stands for besides scene, engine and method.
typedef enum sb_case_sweep {
    SB_CASE_SWEEP_NONE, ///< one case per scene, engine and method
    SB_CASE_SWEEP_DT,   ///< one per value of the group's "dt" list (sb_case.dt)
    SB_CASE_SWEEP_K     ///< one per value of the group's "k" list (sb_case.stiffness)
} sb_case_sweep;

/// What the kind's run sees. `scene` is the case's loaded scene (NULL for
/// sphere-set kinds); the common header (case, kind, scene, engine, method,
/// options) is already written, the kind writes status and its figures.
typedef struct sb_case_context {
    sb_json *j;
    const sb_host *host;
    const sb_engine *engine; ///< loaded: a case without its engine never reaches the kind
    const sb_case *c;
    sb_scene *scene;         ///< the kind may change it (the stiffness sweep sets k)
} sb_case_context;

/// How a kind whose figure is a time runs a case, in three parts, so that
/// a worker can time a set of cases round-robin (sb_run_case_set): every
/// case of the set begins (loads, runs once untimed), then repeat r of
/// each case runs before repeat r + 1 of any, then each case ends (writes
/// its record). Drift on a shared machine then spreads over all the
/// methods compared instead of favouring whoever ran first.
typedef struct sb_case_timing {
    /// Prepares the case and runs it once untimed (the warm-up, which also
    /// decides the inner runs, case_common.h). Never NULL: a case that
    /// failed keeps its failure in the state for `end`.
    void *(*begin)(const sb_case_context *cx);
    /// One timed repeat; 0 when the case takes no more (it failed or
    /// ended early).
    int (*repeat)(void *state);
    /// Writes the case's status and figures to cx->j and frees the state.
    void (*end)(void *state, const sb_case_context *cx);
} sb_case_timing;

struct sb_case_kind {
    const char *name;              ///< in suite files, case ids and records: "accuracy"
    sb_case_sweep sweep;
    int sphere_sets;               ///< cases are sphere clouds of the group's sizes "n" and pair methods
    int takes_options;             ///< the group may give method "options"
    int takes_shows;               ///< the group may give "shows" and "baseline"
    int default_repeats;           ///< "repeats" when the group gives none
    const char *scene_refused;     ///< the status of a case whose scene does not load
    /// The case's id, unique in the suite and stable across runs (--resume matches it).
    void (*id)(const sb_case *c, char *out, size_t size);
    /// Runs the case and writes its status and figures (kinds without `timing`).
    void (*run)(const sb_case_context *cx);
    /// Kinds that time their cases (accuracy, pairs) give this instead of `run`.
    const sb_case_timing *timing;
};

/// Every kind, in the order suite messages list them; NULL-terminated.
extern const sb_case_kind *const sb_case_kinds[];

/// The kind of that name, or NULL.
const sb_case_kind *sb_case_kind_named(const char *name);

extern const sb_case_kind sb_case_kind_accuracy, sb_case_kind_convergence, sb_case_kind_self_convergence,
    sb_case_kind_stability, sb_case_kind_stand_limit,
    sb_case_kind_stiffness, sb_case_kind_pairs, sb_case_kind_extreme, sb_case_kind_determinism;

#ifdef __cplusplus
}
#endif

#endif
