/* Writing a run result as JSON. */
#include "run_json.h"

#include "json_writer.h"
#include "state_hash.h"

void sb_write_run_json(FILE *out, const sb_scene *scene, const sb_engine *e, const char *method,
                       const sb_run_result *r)
{
    sb_json j;
    sb_json_begin(&j, out);
    sb_json_object(&j);
    sb_json_key(&j, "scene");
    sb_json_string(&j, scene->name);
    sb_json_key(&j, "engine");
    sb_json_string(&j, e->name);
    sb_json_key(&j, "engine_version");
    sb_json_string(&j, e->version);
    sb_json_key(&j, "precision");
    sb_json_string(&j, e->precision == SB_PRECISION_FLOAT ? "float" : "double");
    sb_json_key(&j, "method");
    sb_json_string(&j, method);
    sb_json_key(&j, "dt");
    sb_json_number(&j, r->dt);
    sb_json_key(&j, "steps");
    sb_json_integer(&j, (long long)r->steps);
    sb_json_key(&j, "status");
    sb_json_string(&j, sb_run_status_name(r->status));
    sb_json_key(&j, "status_detail");
    sb_json_string(&j, r->detail);
    sb_json_key(&j, "setup_ns");
    sb_json_integer(&j, (long long)r->setup_ns);
    sb_json_key(&j, "wall_ns");
    sb_json_integer(&j, (long long)r->wall_ns);
    sb_json_key(&j, "duration");
    sb_json_number(&j, r->duration);
    sb_json_key(&j, "steps_taken");
    sb_json_integer(&j, (long long)r->steps_taken);
    sb_json_key(&j, "dim");
    sb_json_integer(&j, scene->dim);
    sb_json_key(&j, "reference");
    sb_json_string(&j, r->reference);
    if (r->counter_count > 0) {
        sb_json_key(&j, "counters");
        sb_json_object(&j);
        for (size_t c = 0; c < r->counter_count; ++c) {
            sb_json_key(&j, r->counters[c].name);
            sb_json_number(&j, r->counters[c].value);
        }
        sb_json_end_object(&j);
    }
    if (r->sample_count > 0) {
        /* the last sample's fingerprint: two runs agree bit for bit when these do */
        char hash[17];
        const size_t last = (r->sample_count - 1) * r->dof;
        sb_state_hash_text(sb_state_hash(r->x + last, r->v + last, r->dof), hash);
        sb_json_key(&j, "state_hash");
        sb_json_string(&j, hash);
    }
    sb_json_key(&j, "samples");
    sb_json_array(&j);
    const size_t dim = (size_t)scene->dim, n = scene->particle_count;
    for (size_t s = 0; s < r->sample_count; ++s) {
        sb_json_newline(&j);
        sb_json_object(&j);
        sb_json_key(&j, "t");
        sb_json_number(&j, r->t[s]);
        for (int which = 0; which < 2; ++which) {
            const double *a = (which == 0 ? r->x : r->v) + s * r->dof;
            sb_json_key(&j, which == 0 ? "x" : "v");
            sb_json_array(&j);
            for (size_t i = 0; i < n; ++i) {
                sb_json_array(&j);
                for (size_t d = 0; d < dim; ++d)
                    sb_json_number(&j, a[i * dim + d]);
                sb_json_end_array(&j);
            }
            sb_json_end_array(&j);
        }
        sb_json_end_object(&j);
    }
    sb_json_end_array(&j);
    if (r->has_reference && r->status != SB_RUN_SKIPPED && r->status != SB_RUN_FAILED) {
        sb_json_key(&j, "error");
        sb_json_object(&j);
        sb_json_key(&j, "max_pos");
        sb_json_number(&j, r->max_pos);
        sb_json_key(&j, "rms_pos");
        sb_json_number(&j, r->rms_pos);
        sb_json_key(&j, "energy_drift");
        if (r->has_energy)
            sb_json_number(&j, r->energy_drift);
        else
            sb_json_null(&j);
        sb_json_key(&j, "scene_size");
        sb_json_number(&j, r->scene_size);
        sb_json_end_object(&j);
    }
    sb_json_end_object(&j);
    fputc('\n', out);
}
