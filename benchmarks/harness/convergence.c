/* A dt sweep on a scene with a reference, and its fitted order. */
#include "convergence.h"

#include "body_measures.h"
#include "stepbench/body_reference.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "simulate.h"

/* Round-off floor of a run of n steps. In double precision: each step
 * rounds at relative DBL_EPSILON and the errors add up at worst linearly
 * in n; the factor 100 covers the few operations per step and the size of
 * the state relative to the scene. That worst case would put every float
 * run (Box2D: FLT_EPSILON = 1.2e-7) under the floor after a few thousand
 * steps, yet its measured errors stay first order far beyond; the
 * per-step roundings of the stored float state have random signs, so for
 * float the floor is the random walk 10 FLT_EPSILON sqrt(n) size. Errors
 * below the floor say nothing about the method's order. */
static double roundoff_floor(double steps, double size, sb_precision precision)
{
    if (precision == SB_PRECISION_FLOAT)
        return 10.0 * (double)FLT_EPSILON * sqrt(steps) * size;
    return 100.0 * DBL_EPSILON * steps * size;
}

/* Errors above this fraction of how far the reference solution moves are
 * not small, so the method is not yet in its asymptotic range. (The scene
 * size, which includes where an anchor sits, would let through a strongly
 * damped oscillation whose error is its whole amplitude.) */
#define ASYMPTOTIC_CEILING 0.1

/* The largest displacement of any particle from its start along the
 * reference trajectory, sampled 1001 times over the duration. */
static double reference_motion(const sb_scene *s, const sb_reference *ref)
{
    const size_t dim = (size_t)s->dim, dof = s->particle_count * dim;
    double *x = malloc(sizeof(double) * (dof ? dof : 1)), *v = malloc(sizeof(double) * (dof ? dof : 1));
    double worst = 0.0;
    for (int k = 0; x && v && k <= 1000; ++k) {
        sb_reference_eval(ref, s->duration * k / 1000.0, x, v);
        for (size_t i = 0; i < s->particle_count; ++i) {
            double d2 = 0.0;
            for (size_t d = 0; d < dim; ++d)
                d2 += (x[i * dim + d] - s->particles[i].x[d]) * (x[i * dim + d] - s->particles[i].x[d]);
            worst = sqrt(d2) > worst ? sqrt(d2) : worst;
        }
    }
    free(x);
    free(v);
    return worst;
}

/* The same for a body scene: the largest displacement of a point it
 * follows (centres and axis tips, body_measures.h) from its start. */
static double body_reference_motion(const sb_scene *s, const sb_body_reference *ref)
{
    const size_t dim = (size_t)s->dim, points = sb_scene_point_count(s), n = s->body_count;
    double *x0 = malloc(sizeof(double) * dim * points), *x = malloc(sizeof(double) * dim * points);
    double *v = malloc(sizeof(double) * dim * points);
    sb_body_state *st = malloc(sizeof *st * n);
    double worst = 0.0;
    for (int k = 0; x0 && x && v && st && k <= 1000; ++k) {
        sb_body_reference_eval(ref, s->duration * k / 1000.0, st);
        sb_body_points(s, st, k == 0 ? x0 : x, v);
        if (k > 0)
            worst = fmax(worst, sb_max_particle_error(x, x0, points, s->dim));
    }
    free(x0), free(x), free(v), free(st);
    return worst;
}

/* Errors this small, relative to the scene, that no longer fit an order:
 * a method at its round-off or under its own error control. */
#define SETTLED_ERROR 1e-6

/* The sweep of both entry points; with min_fit_points > 0 it stops at the
 * first level whose fit is exact, or ends at that level with at least
 * min_fit_points asymptotic points, or whose three newest errors are all
 * below SETTLED_ERROR of the scene size. */
static int sweep(const sb_engine *e, const char *method, const sb_scene *scene, long long base_steps,
                 size_t levels, size_t min_fit_points, sb_sweep *out, char *err, size_t err_size)
{
    memset(out, 0, sizeof *out);
    if (levels < 2 || levels > SB_SWEEP_MAX || base_steps < 1) {
        snprintf(err, err_size, "a sweep needs 2 to %d levels and base_steps >= 1", SB_SWEEP_MAX);
        return -1;
    }
    sb_reference ref;
    char why[256];
    double motion = 0.0;
    if (scene->body_count > 0) {
        sb_body_reference body_ref;
        if (sb_body_reference_detect(scene, scene->duration, &body_ref, why, sizeof why) == SB_BODY_FORM_NONE) {
            snprintf(err, err_size, "scene %s has no closed-form reference (%s)", scene->name, why);
            return -1;
        }
        motion = body_reference_motion(scene, &body_ref);
        sb_body_reference_free(&body_ref);
    } else if (sb_reference_detect(scene, &ref, why, sizeof why) == SB_FORM_NONE) {
        snprintf(err, err_size, "scene %s has no closed-form reference (%s)", scene->name, why);
        return -1;
    } else {
        motion = reference_motion(scene, &ref);
    }
    for (size_t k = 0; k < levels; ++k) {
        const double steps = (double)base_steps * ldexp(1.0, (int)k);
        sb_run_config cfg = sb_run_config_default();
        cfg.dt = scene->duration / steps;
        cfg.samples = scene->samples;
        sb_run_result r;
        if (sb_simulate(e, method, scene, &cfg, &r, err, err_size) != 0)
            return -1;
        if (r.status == SB_RUN_SKIPPED || r.status == SB_RUN_FAILED) {
            snprintf(err, err_size, "%s", r.detail);
            sb_run_result_free(&r);
            return -1;
        }
        out->dt[k] = cfg.dt;
        out->max_pos[k] = r.status == SB_RUN_OK ? r.max_pos : NAN;
        out->floor[k] = roundoff_floor(steps, r.scene_size, e->precision);
        out->wall_ns[k] = (double)r.wall_ns;
        out->scene_size = r.scene_size;
        out->count = k + 1;
        sb_run_result_free(&r);
        out->fit = sb_fit_order(out->dt, out->max_pos, out->floor, out->count,
                                ASYMPTOTIC_CEILING * (motion > 0.0 ? motion : out->scene_size), 4);
        if (!min_fit_points)
            continue;
        int settled = k >= 2;
        for (size_t i = k >= 2 ? k - 2 : 0; i <= k && settled; ++i)
            settled = out->max_pos[i] <= SETTLED_ERROR * out->scene_size;
        if (settled || (out->count >= min_fit_points &&
                        (out->fit.exact || (out->fit.ok && out->fit.count >= min_fit_points &&
                                            out->fit.first + out->fit.count == out->count))))
            break;
    }
    return 0;
}

int sb_convergence_sweep(const sb_engine *e, const char *method, const sb_scene *scene,
                         long long base_steps, size_t levels, sb_sweep *out, char *err,
                         size_t err_size)
{
    return sweep(e, method, scene, base_steps, levels, 0, out, err, err_size);
}

int sb_convergence_sweep_until_fitted(const sb_engine *e, const char *method, const sb_scene *scene,
                                      long long base_steps, size_t max_levels, size_t min_fit_points,
                                      sb_sweep *out, char *err, size_t err_size)
{
    return sweep(e, method, scene, base_steps, max_levels, min_fit_points, out, err, err_size);
}

int sb_self_convergence_sweep(const sb_engine *e, const char *method, const sb_scene *scene, long long base_steps,
                              size_t levels, double horizon, sb_sweep *out, char *err, size_t err_size)
{
    memset(out, 0, sizeof *out);
    if (levels < 2 || levels + 1 > SB_SWEEP_MAX || base_steps < 1 || !(horizon >= 0.0)) {
        snprintf(err, err_size, "a self-convergence sweep needs 2 to %d levels, base_steps >= 1 and a horizon >= 0",
                 SB_SWEEP_MAX - 1);
        return -1;
    }
    const double T = horizon > 0.0 ? horizon : scene->duration;
    const size_t points = sb_scene_point_count(scene), dof = points * (size_t)scene->dim;
    double *previous = malloc(sizeof(double) * (dof ? dof : 1)), *start = malloc(sizeof(double) * (dof ? dof : 1));
    if (!previous || !start) {
        free(previous), free(start);
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    double motion = 0.0;
    int rc = 0;
    for (size_t k = 0; k <= levels && rc == 0; ++k) {
        const double steps = (double)base_steps * ldexp(1.0, (int)k);
        sb_run_config cfg = sb_run_config_default();
        cfg.dt = T / steps;
        cfg.duration = T;
        cfg.samples = 2; /* the start and the end */
        sb_run_result r;
        if (sb_simulate(e, method, scene, &cfg, &r, err, err_size) != 0)
            rc = -1;
        else if (r.status == SB_RUN_SKIPPED || r.status == SB_RUN_FAILED) {
            snprintf(err, err_size, "%s", r.detail);
            rc = r.status == SB_RUN_SKIPPED ? 1 : -1;
        } else {
            const int ended = r.status == SB_RUN_OK && r.sample_count == 2;
            const double *end = r.x + dof;
            if (k > 0) {
                out->max_pos[k - 1] = ended && !isnan(out->max_pos[k - 1])
                                          ? sb_max_particle_error(previous, end, points, scene->dim)
                                          : NAN;
                out->count = k;
            }
            if (k < levels) {
                out->dt[k] = cfg.dt;
                out->floor[k] = roundoff_floor(steps, r.scene_size, e->precision);
                out->wall_ns[k] = (double)r.wall_ns;
                out->max_pos[k] = ended ? 0.0 : NAN;
            }
            if (ended) {
                memcpy(previous, end, sizeof(double) * dof);
                memcpy(start, r.x, sizeof(double) * dof);
                motion = sb_max_particle_error(end, start, points, scene->dim);
            }
            out->scene_size = r.scene_size;
        }
        sb_run_result_free(&r);
    }
    free(previous), free(start);
    if (rc == 0)
        out->fit = sb_fit_order(out->dt, out->max_pos, out->floor, out->count,
                                ASYMPTOTIC_CEILING * (motion > 0.0 ? motion : out->scene_size), 4);
    return rc;
}

void sb_sweep_write_json(sb_json *j, const sb_sweep *sw)
{
    sb_json_key(j, "measured_order");
    if (sw->fit.ok)
        sb_json_number(j, sw->fit.order);
    else
        sb_json_null(j);
    sb_json_key(j, "exact");
    sb_json_bool(j, sw->fit.exact);
    sb_json_key(j, "fit_first");
    sb_json_integer(j, (long long)sw->fit.first);
    sb_json_key(j, "fit_count");
    sb_json_integer(j, (long long)sw->fit.count);
    sb_json_key(j, "dt");
    sb_json_array(j);
    for (size_t k = 0; k < sw->count; ++k)
        sb_json_number(j, sw->dt[k]);
    sb_json_end_array(j);
    sb_json_key(j, "max_pos");
    sb_json_array(j);
    for (size_t k = 0; k < sw->count; ++k)
        sb_json_number(j, sw->max_pos[k]);
    sb_json_end_array(j);
}

void sb_sweep_write_wall_ns(sb_json *j, const sb_sweep *sw)
{
    sb_json_key(j, "wall_ns");
    sb_json_array(j);
    for (size_t k = 0; k < sw->count; ++k)
        sb_json_number(j, sw->wall_ns[k]);
    sb_json_end_array(j);
}
