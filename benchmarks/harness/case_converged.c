/* A case against the converged rk4 reference (case_converged.h). */
#include "case_converged.h"

#include <stdio.h>

#include "case_common.h"
#include "converged_reference.h"
#include "reference_check.h"

sb_case_converged sb_case_converged_errors(const sb_host *host, const sb_engine *e, const char *method,
                                           const sb_option *options, size_t option_count, const sb_scene *s,
                                           double dt)
{
    sb_case_converged out = {0};
    const sb_loaded_engine *core = sb_host_find(host, "core");
    sb_converged_reference ref;
    char err[320];
    if (s->reference == SB_REFERENCE_NONE) {
        snprintf(out.reference, sizeof out.reference, "none: the scene turns references off");
        return out;
    }
    if (s->body_count > 0) {
        /* the core has no joints: a jointed scene's reference will be Simbody at accuracy 1e-12 */
        snprintf(out.reference, sizeof out.reference, "none: no closed form, and no converged reference of "
                 "jointed bodies yet");
        return out;
    }
    if (sb_converged_reference_get(core ? &core->engine : NULL, s, sb_case_reference_cache(), &ref, err, sizeof err) !=
        0) {
        snprintf(out.reference, sizeof out.reference, "none: %s", err);
        return out;
    }
    if (sb_converged_reference_compare(&ref, &core->engine, e, method, options, option_count, s, dt, &out.max_pos,
                                       &out.rms_pos, &out.times, err, sizeof err) != 0) {
        snprintf(out.reference, sizeof out.reference, "none: %s", err);
    } else {
        out.ok = 1;
        out.scene_size = sb_converged_reference_size(&ref, s);
        sb_converged_reference_describe(&ref, out.reference, sizeof out.reference);
        const sb_loaded_engine *checker = sb_host_find(host, SB_REFERENCE_CHECK_ENGINE);
        sb_reference_check check;
        sb_reference_check_get(&ref, &core->engine, checker ? &checker->engine : NULL, s, sb_case_reference_cache(),
                               &check);
        snprintf(out.check, sizeof out.check, "%s", check.text);
    }
    sb_converged_reference_free(&ref);
    return out;
}

int sb_case_converged_unstable(const sb_case_converged *ce, char *detail, size_t size)
{
    /* the bound of DESIGN.md §6, as sb_simulate applies it to closed forms */
    if (!ce->ok || ce->max_pos <= 10.0 * ce->scene_size)
        return 0;
    snprintf(detail, size, "position error %.3g m exceeds 10 x the scene size (%.3g m) of the converged reference",
             ce->max_pos, ce->scene_size);
    return 1;
}

void sb_case_converged_write(sb_json *j, const sb_case_converged *ce)
{
    sb_json_key(j, "reference");
    sb_json_string(j, ce->reference);
    if (!ce->ok)
        return;
    sb_json_key(j, "max_pos");
    sb_json_number(j, ce->max_pos);
    sb_json_key(j, "rms_pos");
    sb_json_number(j, ce->rms_pos);
    sb_json_key(j, "scene_size");
    sb_json_number(j, ce->scene_size);
    sb_json_key(j, "reference_times");
    sb_json_integer(j, (long long)ce->times);
    sb_json_key(j, "reference_check");
    sb_json_string(j, ce->check);
}
