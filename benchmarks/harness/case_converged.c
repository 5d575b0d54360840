/* A case against the converged rk4 reference (case_converged.h). */
#include "case_converged.h"

#include <stdio.h>

#include "case_common.h"
#include "converged_reference.h"
#include "joint_reference.h"
#include "reference_check.h"

/* A body scene without a closed form: against Simbody, where it has joints
 * (joint_reference.h). */
static sb_case_converged jointed_errors(const sb_host *host, const sb_engine *e, const char *method,
                                        const sb_option *options, size_t option_count, const sb_scene *s, double dt)
{
    sb_case_converged out = {0};
    if (s->joint_count == 0) {
        snprintf(out.reference, sizeof out.reference,
                 "none: free bodies without a closed form have no reference (the core's rk4 table follows particles)");
        return out;
    }
    const sb_loaded_engine *reference = sb_host_find(host, SB_JOINT_REFERENCE_ENGINE);
    const sb_loaded_engine *checker = sb_host_find(host, SB_JOINT_CHECK_ENGINE);
    sb_joint_reference ref;
    char err[320];
    if (sb_joint_reference_get(reference ? &reference->engine : NULL, checker ? &checker->engine : NULL, s,
                               sb_case_reference_cache(), &ref, err, sizeof err) != 0) {
        snprintf(out.reference, sizeof out.reference, "none: %s", err);
        return out;
    }
    if (ref.horizon < 2) {
        snprintf(out.reference, sizeof out.reference,
                 "none: %s %s and %s %s part by more than %.0e of the scene size before %.4g s",
                 SB_JOINT_REFERENCE_ENGINE, SB_JOINT_REFERENCE_METHOD, SB_JOINT_CHECK_ENGINE, SB_JOINT_CHECK_METHOD,
                 SB_JOINT_HORIZON_TOLERANCE, s->duration / SB_REFERENCE_INTERVALS);
        return out;
    }
    if (sb_joint_reference_compare(&ref, &reference->engine, e, method, options, option_count, s, dt,
                                   sb_case_reference_cache(), &out.max_pos, &out.rms_pos, &out.times, err,
                                   sizeof err) != 0) {
        snprintf(out.reference, sizeof out.reference, "none: %s", err);
        return out;
    }
    out.ok = 1;
    out.scene_size = ref.scene_size;
    sb_joint_reference_describe(&ref, out.reference, sizeof out.reference);
    sb_joint_reference_check_describe(&ref, out.check, sizeof out.check);
    return out;
}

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
    if (s->body_count > 0)
        return jointed_errors(host, e, method, options, option_count, s, dt);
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
