/* stepbench harness — benchmark suites: a JSON file of case groups, each
 * a kind (case_kind.h) over scenes x engines x methods x a dt or k sweep
 * (or sphere-set sizes), expanded into single cases with stable ids so a
 * results file can be resumed. */
#ifndef STEPBENCH_SUITE_H
#define STEPBENCH_SUITE_H

#include <stddef.h>

#include "plugin_host.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A kind of case (accuracy, convergence, stability, stiffness, pairs,
/// extreme): its row in the table of case_kind.h.
typedef struct sb_case_kind sb_case_kind;

typedef struct sb_case {
    const sb_case_kind *kind;
    int group;             ///< index of its group in the suite file
    char id[512];          ///< unique in the suite: kind|scene|engine|method|dt or n
    char scene[512];       ///< scene file (path), or "" for pairs
    char scene_name[256];  ///< the scene as the suite names it (in the id: portable)
    char engine[64];
    char method[64];
    double dt;             ///< accuracy
    int repeats;           ///< accuracy, pairs: timed repeats (each a median's sample)
    long long base_steps;  ///< convergence: steps at the coarsest dt
    int levels;            ///< convergence: dt values, each half the previous
    double dt_max;         ///< stability, stiffness: the largest dt tried
    double horizon;        ///< self_convergence: simulated seconds (0: the scene's duration)
    double stiffness;      ///< stiffness: k given to every spring, N/m
    size_t option_count;   ///< accuracy, extreme: method options ("options" of the group)
    char option_name[8][32];
    char option_value[8][64];
    char shows[512];       ///< extreme: what the case tests, one sentence
    char baseline[256];    ///< extreme: the ordinary scene it is compared with ("" for none)
    long long n;           ///< pairs: spheres
    int dim;               ///< pairs: 2 or 3
} sb_case;

typedef struct sb_suite {
    char name[128];
    sb_case *cases;
    size_t count;
} sb_suite;

/// Reads and validates a suite file and expands it against the loaded
/// engines (a method list of ["*"] means every method of the engine; a
/// listed engine that is not loaded is an error). Scene names resolve to
/// `scenes_dir`/NAME.json; an entry with a '/' or ending in ".json" is a
/// file, relative to the suite file's directory unless absolute. 0, or a one-line
/// message "FILE: json.path: expected ..." in err.
int sb_suite_load(const char *path, const sb_host *host, const char *scenes_dir, sb_suite *suite, char *err,
                  size_t err_size);
/// The same from text in memory; `label` names it in messages.
int sb_suite_parse(const char *text, size_t length, const char *label, const sb_host *host, const char *scenes_dir,
                   sb_suite *suite, char *err, size_t err_size);
void sb_suite_free(sb_suite *suite);

#ifdef __cplusplus
}
#endif

#endif
