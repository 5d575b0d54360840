/* The table of case kinds: one row per kind, each defined in its own
 * case_<kind>.c. Suite messages list the kinds in this order. */
#include "case_kind.h"

#include <string.h>

const sb_case_kind *const sb_case_kinds[] = {
    &sb_case_kind_accuracy, &sb_case_kind_convergence, &sb_case_kind_self_convergence, &sb_case_kind_stability,
    &sb_case_kind_stand_limit,
    &sb_case_kind_stiffness, &sb_case_kind_pairs, &sb_case_kind_extreme, &sb_case_kind_determinism,
    NULL,
};

const sb_case_kind *sb_case_kind_named(const char *name)
{
    for (const sb_case_kind *const *k = sb_case_kinds; *k; ++k)
        if (strcmp((*k)->name, name) == 0)
            return *k;
    return NULL;
}
