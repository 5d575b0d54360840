/* The stability and stiffness kinds: the largest bounded dt, bracketed
 * and bisected to 1 %, with the linear theory beside it. */
#define _POSIX_C_SOURCE 200809L
#include "case_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "converged_reference.h"
#include "simulate.h"
#include "stability_theory.h"
#include "stepbench/reference.h"

/* The linear theory beside a measured limit: "theory" is "limit" (with
 * theory_dt), "unconditional", "never" or null, and theory_basis says why. */
static void write_theory(sb_json *j, const sb_case *c, const sb_scene *s)
{
    sb_linear_rates rates;
    char err[256];
    sb_json_key(j, "theory");
    if (sb_linear_rates_of(s, &rates, err, sizeof err) != 0) {
        sb_json_null(j);
        sb_json_key(j, "theory_basis");
        sb_json_string(j, err);
        return;
    }
    const sb_stability_theory t = sb_stability_theory_for(c->engine, c->method, &rates);
    static const char *const names[] = {NULL, "limit", "unconditional", "never"};
    if (names[t.kind])
        sb_json_string(j, names[t.kind]);
    else
        sb_json_null(j);
    if (t.kind == SB_THEORY_LIMIT) {
        sb_json_key(j, "theory_dt");
        sb_json_number(j, t.limit_dt);
    }
    sb_json_key(j, "theory_basis");
    sb_json_string(j, t.basis);
    sb_json_key(j, "omega_max");
    sb_json_number(j, rates.omega_max);
    sb_json_key(j, "modal_damping");
    sb_json_number(j, rates.modal_damping);
    sb_linear_rates_free(&rates);
}

/* For a scene without a closed form: the converged rk4 table the bound is
 * checked against over the scene's duration (NULL ref: finiteness only). */
typedef struct converged_bound {
    const sb_converged_reference *ref;
    const sb_engine *core;
    double bound;  /* 10 x the scene size of the table */
} converged_bound;

/* Samples a run keeps for the perturbation test (closed-form scenes; on a
 * converged table the table's times are used). */
#define GROWTH_SAMPLES 41
/* The perturbation, and how far it may grow: 1e-9 of the scene size on
 * every coordinate the motion can reach; a stable run keeps two such
 * neighbours within a few times that (the difference follows the linear
 * dynamics, which decay or oscillate), an unstable one multiplies it by
 * its growth per step until a nonlinearity caps both runs — then they are
 * O(the scene size) apart. 1e-3 of the scene size is a 1e6-fold growth. */
#define PERTURBATION 1e-9
#define GROWN 1e-3

/* A copy of the scene with every free particle moved by `delta` along the
 * axes its motion can reach (signs varying so no mode is missed); the
 * particles array is the copy's own. NULL when out of memory. */
static sb_particle *perturbed_particles(const sb_scene *s, double delta)
{
    sb_particle *p = malloc(sizeof(sb_particle) * (s->particle_count + 1));
    if (!p)
        return NULL;
    memcpy(p, s->particles, sizeof(sb_particle) * s->particle_count);
    for (size_t i = 0; i < s->particle_count; ++i) {
        if (p[i].fixed)
            continue;
        for (int d = 0; d < s->dim; ++d)
            if (!sb_scene_axis_is_flat(s, d))
                p[i].x[d] += delta * (0.5 + 0.5 * sin(1.0 + 3.0 * (double)i + (double)d));
    }
    return p;
}

/* Bounded by DESIGN.md §6 over max(duration, 2000 steps): 1 yes, 0 no,
 * -1 when the case cannot run (why says so). A step that fails part-way
 * (an implicit solve not converging at a large dt) means the method cannot
 * take that step: not bounded, and the first such reason is kept in
 * step_failure so the record says the limit was set by it. A run that
 * stays inside the bound while a 1e-9 perturbation of it grows a
 * million-fold is not stable but capped: 0, and *capped says by how much
 * it grew (relative to the scene size). */
static int bounded(const sb_engine *e, const char *method, const sb_scene *s, double dt, const converged_bound *cb,
                   int growth_test, char *why, size_t why_size, char *step_failure, size_t step_failure_size,
                   double *capped)
{
    *capped = 0.0;
    const double steps = fmax(2000.0, ceil(s->duration / dt));
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = dt;
    cfg.duration = steps * dt;
    cfg.samples = GROWTH_SAMPLES;
    /* against a converged table: the same run, sampled where it meets the
     * table (all within the scene's duration, so within this run) */
    sb_reference_times times;
    if (cb->ref) {
        sb_converged_reference_times(s, dt, &times);
        cfg.sample_steps = times.steps;
        cfg.sample_step_count = times.count;
    }
    sb_run_result r;
    char err[256];
    if (sb_simulate(e, method, s, &cfg, &r, err, sizeof err) != 0) {
        snprintf(why, why_size, "%s", err);
        return -1;
    }
    const sb_run_status status = r.status;
    int verdict = status == SB_RUN_OK;
    if (status == SB_RUN_FAILED && strncmp(r.detail, "step ", 5) == 0) {
        if (!*step_failure)
            snprintf(step_failure, step_failure_size, "at dt = %.6g s: %s", dt, r.detail);
    } else if (status == SB_RUN_SKIPPED || status == SB_RUN_FAILED) {
        snprintf(why, why_size, "%s", r.detail);
        verdict = -1;
    }
    if (verdict == 1 && cb->ref) {
        /* finite throughout; and within the bound of the reference? */
        double max_pos = 0.0, rms_pos = 0.0;
        if (sb_converged_reference_errors(cb->ref, cb->core, s, dt, &times, &r, &max_pos, &rms_pos, err, sizeof err) !=
            0) {
            snprintf(why, why_size, "comparison with the converged reference at dt = %.6g s: %s", dt, err);
            verdict = -1;
        } else {
            verdict = max_pos <= cb->bound;
        }
    }
    if (verdict == 1 && growth_test) {
        /* the same run from a neighbouring start: does the difference grow? */
        const double size = r.scene_size > 0.0 ? r.scene_size : 1.0;
        sb_scene near = *s;
        near.particles = perturbed_particles(s, PERTURBATION * size);
        sb_run_result q;
        if (!near.particles) {
            snprintf(why, why_size, "out of memory for the perturbed scene");
            verdict = -1;
        } else if (sb_simulate(e, method, &near, &cfg, &q, err, sizeof err) != 0) {
            snprintf(why, why_size, "%s", err);
            verdict = -1;
        } else {
            double apart = q.status == SB_RUN_OK ? 0.0 : INFINITY;
            for (size_t k = 0; k < r.sample_count && k < q.sample_count && isfinite(apart); ++k)
                apart = fmax(apart, sb_max_particle_error(r.x + k * r.dof, q.x + k * q.dof, s->particle_count, s->dim));
            if (!(apart <= GROWN * size)) {
                *capped = apart / size;
                verdict = 0;
            }
            sb_run_result_free(&q);
        }
        free(near.particles);
    }
    sb_run_result_free(&r);
    return verdict;
}

/* One limit search: what every trial run needs, and what the trials
 * found along the way. */
typedef struct search {
    const sb_engine *e;
    const char *method;
    const sb_scene *s;
    const converged_bound *cb;
    int growth_test;             /* the perturbation test applies to this scene */
    char why[512];               /* why a trial could not run */
    char step_failure[512];      /* the first step that failed, if any */
    double capped_dt;            /* the largest dt the bound alone accepted while its perturbation grew */
    double capped_growth;        /* and how far it grew, relative to the scene size */
} search;

/* One trial at dt: bounded() of the case, the capped evidence kept. */
static int try_dt(search *sr, double dt)
{
    double capped = 0.0;
    const int b = bounded(sr->e, sr->method, sr->s, dt, sr->cb, sr->growth_test, sr->why, sizeof sr->why,
                          sr->step_failure, sizeof sr->step_failure, &capped);
    if (capped > 0.0 && dt > sr->capped_dt) {
        sr->capped_dt = dt;
        sr->capped_growth = capped;
    }
    return b;
}

/* The largest stable dt of a case (stability and stiffness kinds): from
 * dt_max down by halves until a run stays bounded, then bisected to 1 %. */
static void search_limit(sb_json *j, const sb_host *host, const sb_engine *e, const sb_case *c, const sb_scene *s)
{
    char err[512], criterion[640];
    /* The bound of DESIGN.md §6: against the closed form (sb_simulate checks
     * it), else against the converged reference over the scene's duration,
     * else finiteness alone, and the criterion says which. */
    sb_reference closed;
    sb_converged_reference table;
    converged_bound cb = {NULL, NULL, 0.0};
    const int closed_form = sb_reference_detect(s, &closed, NULL, 0) != SB_FORM_NONE;
    if (closed_form) {
        snprintf(criterion, sizeof criterion, "finite and within 10 x the scene size of the closed form");
    } else if (s->reference == SB_REFERENCE_NONE) {
        snprintf(criterion, sizeof criterion, "finite (the scene turns references off: divergence only)");
    } else {
        const sb_loaded_engine *core = sb_host_find(host, "core");
        if (sb_converged_reference_get(core ? &core->engine : NULL, s, sb_case_reference_cache(), &table, err, sizeof err) == 0) {
            cb = (converged_bound){&table, &core->engine, 10.0 * sb_converged_reference_size(&table, s)};
            snprintf(criterion, sizeof criterion,
                     "finite, and within 10 x the scene size (%.3g m) of the converged rk4 reference over the "
                     "scene's duration",
                     cb.bound / 10.0);
        } else {
            snprintf(criterion, sizeof criterion, "finite (no closed form, no converged reference: %s)", err);
        }
    }
    /* The perturbation test tells a capped growth from a stable run only
     * where the scene's own motion does not amplify a perturbation: a
     * closed form (linear or smooth motion), or a converged table whose rk4
     * run keeps a perturbed neighbour close. A folding cloth amplifies it
     * physically; there the bound alone decides, and the criterion says so. */
    search sr = {e, c->method, s, &cb, closed_form, "", "", 0.0, 0.0};
    if (!closed_form && cb.ref) {
        const converged_bound none = {NULL, NULL, 0.0};
        const sb_loaded_engine *core = sb_host_find(host, "core");
        search reference = {core ? &core->engine : NULL, "rk4", s, &none, 1, "", "", 0.0, 0.0};
        sr.growth_test = core && try_dt(&reference, cb.ref->dt) == 1;
    }
    strncat(criterion,
            sr.growth_test ? "; and a 1e-9 perturbation of the start grows less than a million-fold"
                           : "; no perturbation test (the scene's own motion amplifies perturbations)",
            sizeof criterion - strlen(criterion) - 1);
    double hi = sb_case_whole_step(s->duration, c->dt_max), lo = 0.0;
    int b = try_dt(&sr, hi);
    if (b < 0) {
        sb_case_status(j, strstr(sr.why, "cannot express") ? "skipped" : "failed", sr.why);
    } else if (b == 1) {
        sb_case_status(j, "ok", "bounded at dt_max: the limit is above it");
        sb_json_key(j, "limit_dt");
        sb_json_null(j);
        sb_json_key(j, "bounded_at");
        sb_json_number(j, hi);
        write_theory(j, c, s);
    } else {
        int runs = 1;
        for (lo = hi / 2.0; lo > 1e-9; lo /= 2.0, ++runs) {
            b = try_dt(&sr, lo);
            if (b != 0)
                break;
            hi = lo;
        }
        while (b == 1 && (hi - lo) > 0.01 * lo) {
            const double mid = 0.5 * (lo + hi);
            const int bm = try_dt(&sr, mid);
            ++runs;
            if (bm < 0) {
                b = -1;
                break;
            }
            if (bm)
                lo = mid;
            else
                hi = mid;
        }
        if (b != 1) {
            sb_case_status(j, "failed", b < 0 ? sr.why : "not bounded down to dt = 1e-9 s");
        } else {
            sb_case_status(j, "ok", "");
            sb_json_key(j, "limit_dt");
            sb_json_number(j, lo);
            sb_json_key(j, "unbounded_dt");
            sb_json_number(j, hi);
            sb_json_key(j, "criterion");
            sb_json_string(j, criterion);
            sb_json_key(j, "runs");
            sb_json_integer(j, runs);
            if (*sr.step_failure) {
                sb_json_key(j, "step_failure");  /* the limit is where steps stop succeeding */
                sb_json_string(j, sr.step_failure);
            }
            if (sr.capped_dt > 0.0) {
                /* the evidence: inside the bound, but not stable */
                sb_json_key(j, "capped_dt");
                sb_json_number(j, sr.capped_dt);
                sb_json_key(j, "capped_growth");
                sb_json_number(j, sr.capped_growth / PERTURBATION);
            }
            write_theory(j, c, s);
        }
    }
    if (cb.ref)
        sb_converged_reference_free(&table);
}

static void stability_id(const sb_case *c, char *out, size_t size)
{
    snprintf(out, size, "stability|%s|%s|%s|max=%.6g", c->scene_name, c->engine, c->method, c->dt_max);
}

static void run_stability(const sb_case_context *cx)
{
    search_limit(cx->j, cx->host, cx->engine, cx->c, cx->scene);
}

const sb_case_kind sb_case_kind_stability = {
    .name = "stability",
    .sweep = SB_CASE_SWEEP_NONE,
    .default_repeats = 1,
    .scene_refused = "failed",
    .id = stability_id,
    .run = run_stability,
};

/* The stiffness kind: the same search with every spring's k set to one
 * value of the group's sweep. */
static void stiffness_id(const sb_case *c, char *out, size_t size)
{
    snprintf(out, size, "stiffness|%s|%s|%s|k=%.6g|max=%.6g", c->scene_name, c->engine, c->method, c->stiffness,
             c->dt_max);
}

static void run_stiffness(const sb_case_context *cx)
{
    sb_scene *s = cx->scene;
    if (s->spring_count == 0) {
        sb_case_status(cx->j, "failed", "the scene has no springs for the stiffness sweep");
        return;
    }
    for (size_t i = 0; i < s->spring_count; ++i)
        s->springs[i].k = cx->c->stiffness;
    sb_json_key(cx->j, "k");
    sb_json_number(cx->j, cx->c->stiffness);
    search_limit(cx->j, cx->host, cx->engine, cx->c, s);
}

const sb_case_kind sb_case_kind_stiffness = {
    .name = "stiffness",
    .sweep = SB_CASE_SWEEP_K,
    .default_repeats = 1,
    .scene_refused = "failed",
    .id = stiffness_id,
    .run = run_stiffness,
};
