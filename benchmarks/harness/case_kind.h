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
    /// Runs the case and writes its status and figures.
    void (*run)(const sb_case_context *cx);
};

/// Every kind, in the order suite messages list them; NULL-terminated.
extern const sb_case_kind *const sb_case_kinds[];

/// The kind of that name, or NULL.
const sb_case_kind *sb_case_kind_named(const char *name);

extern const sb_case_kind sb_case_kind_accuracy, sb_case_kind_convergence, sb_case_kind_stability,
    sb_case_kind_stiffness, sb_case_kind_pairs, sb_case_kind_extreme;

#ifdef __cplusplus
}
#endif

#endif
