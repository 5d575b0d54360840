/* Writing a run result as JSON. */
#include <math.h>
#include "run_json.h"

#include "json_writer.h"
#include "state_hash.h"

void sb_write_body_states(sb_json *j, const sb_body_state *states, size_t count)
{
    sb_json_key(j, "bodies");
    sb_json_array(j);
    for (size_t b = 0; b < count; ++b) {
        const sb_body_state *st = &states[b];
        const struct { const char *key; const double *a; int n; } parts[] = {
            {"x", st->x, 3}, {"q", st->q, 4}, {"v", st->v, 3}, {"omega", st->omega, 3}};
        sb_json_object(j);
        for (size_t p = 0; p < sizeof parts / sizeof parts[0]; ++p) {
            sb_json_key(j, parts[p].key);
            sb_json_array(j);
            for (int d = 0; d < parts[p].n; ++d)
                sb_json_number(j, parts[p].a[d]);
            sb_json_end_array(j);
        }
        sb_json_end_object(j);
    }
    sb_json_end_array(j);
}

static void number_or_null(sb_json *j, const char *key, int known, double value)
{
    sb_json_key(j, key);
    if (known)
        sb_json_number(j, value);
    else
        sb_json_null(j);
}

void sb_write_rigid_measures(sb_json *j, const sb_scene *scene, const sb_run_result *r)
{
    sb_json_key(j, "rigid");
    sb_json_object(j);
    number_or_null(j, "orientation_error", r->has_reference, r->max_angle);
    number_or_null(j, "energy_drift", r->has_energy, r->energy_drift);
    number_or_null(j, "energy_scale", r->energy_scale > 0.0, r->energy_scale);
    number_or_null(j, "momentum_drift", r->has_momentum, r->momentum_drift);
    number_or_null(j, "momentum_angle", r->has_momentum, r->momentum_angle);
    number_or_null(j, "axial_momentum_drift", r->has_axial_momentum, r->axial_momentum_drift);
    number_or_null(j, "joint_gap", scene->joint_count > 0, r->joint_gap);
    number_or_null(j, "joint_axis_angle", scene->joint_count > 0, r->joint_axis_angle);
    number_or_null(j, "first_flip", r->reference_flip >= 0.0 && r->first_flip >= 0.0, r->first_flip);
    number_or_null(j, "reference_flip", r->reference_flip >= 0.0, r->reference_flip);
    if (r->has_contact) {
        const sb_contact_outcome *c = &r->contact;
        sb_json_key(j, "contact");
        sb_json_object(j);
        sb_json_key(j, "bodies");
        sb_json_integer(j, (long long)scene->body_count);
        sb_json_key(j, "stands");
        sb_json_bool(j, c->stand.stands);
        number_or_null(j, "drift", 1, c->stand.drift);
        sb_json_key(j, "drift_body");
        sb_json_integer(j, (long long)c->stand.which);
        number_or_null(j, "creep", c->has_creep, c->creep.distance);
        number_or_null(j, "creep_speed", c->has_creep, c->creep.speed);
        number_or_null(j, "slide_acceleration", c->has_creep, c->slide_acceleration);
        number_or_null(j, "reference_acceleration", !isnan(c->reference_acceleration), c->reference_acceleration);
        number_or_null(j, "path_angle", c->has_creep && !isnan(c->path_angle), c->path_angle);
        number_or_null(j, "end_speed", 1, c->end_speed);
        number_or_null(j, "end_kinetic", 1, c->end_kinetic);
        sb_json_key(j, "end_velocities"); /* the first SB_CONTACT_END_BODIES bodies' */
        sb_json_array(j);
        for (size_t i = 0; i < c->end_count; ++i) {
            sb_json_array(j);
            for (int d = 0; d < scene->dim; ++d)
                sb_json_number(j, c->end_v[i][d]);
            sb_json_end_array(j);
        }
        sb_json_end_array(j);
        sb_json_end_object(j);
    }
    sb_json_end_object(j);
}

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
        if (r->body_count > 0)
            sb_write_body_states(&j, r->bodies + s * r->body_count, r->body_count);
        sb_json_end_object(&j);
    }
    sb_json_end_array(&j);
    if (r->body_count > 0 && r->status != SB_RUN_SKIPPED && r->status != SB_RUN_FAILED)
        sb_write_rigid_measures(&j, scene, r);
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
