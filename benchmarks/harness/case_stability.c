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
#include "perturbation.h"
#include "stability_theory.h"
#include "stepbench/reference.h"

/* The linear theory beside a measured limit: "theory" is "limit" (with
 * theory_dt), "unconditional", "never" or null, and theory_basis says why. */
static void write_theory(sb_json *j, const sb_case *c, const sb_scene *s)
{
    sb_linear_rates rates;
    char err[256];
    sb_json_key(j, "theory");
    if (s->body_count > 0) {
        /* A rotation's equations are nonlinear in the state (Euler's
         * gyroscopic term, a pendulum's sin θ): a linearisation at the start
         * holds for small motions only (the 170° pendulum's small-angle
         * 2/ω0 is not its limit), so none is claimed. */
        sb_json_null(j);
        sb_json_key(j, "theory_basis");
        sb_json_string(j, "none: rigid-body rotation is nonlinear (a linearisation at the start holds for small "
                          "motions only); the limit is measured");
        return;
    }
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

/* What the perturbation tests found at one trial dt. */
typedef struct trial_growth {
    int measured;       /* the run stayed inside the bound, so its perturbation was run */
    double delta0;      /* m: the perturbation (a fraction of the scene size, by precision) */
    sb_growth run, own; /* δ(t) of the case, and of the scene's exact dynamics */
    int own_known;      /* own holds the scene's own growth */
    int rate_tested;    /* the growth-rate test applied (the scene's own growth was small) */
} trial_growth;

/* How the growth-rate test knows the scene's own growth (perturbation.h). */
#define OWN_FROM_CLOSED_FORM NAN /* the closed form of the perturbed scene, over the whole run */
#define NO_RATE_TEST INFINITY    /* the million-fold test alone */

/* Runs the case from its start and from the perturbed start, sampled at
 * the growth steps of its first `window` steps (perturbation.h), and judges
 * δ(t): 1 stable, 0 not (million-fold, or growing beyond the scene's own),
 * -1 the runs could not be made (why says so). `main` is the case's run
 * when it was sampled at those steps already, else NULL and it is run
 * here. own_rate: the scene's own G a second (the converged reference's
 * rk4 run), OWN_FROM_CLOSED_FORM or NO_RATE_TEST. */
static int growth_verdict(const sb_engine *e, const char *method, const sb_scene *s, const sb_run_config *cfg,
                          const sb_run_result *main, double size, double own_rate, trial_growth *tg, char *why,
                          size_t why_size)
{
    char err[256];
    sb_run_result mine = {0}, q;
    if (!main) {
        if (sb_simulate(e, method, s, cfg, &mine, err, sizeof err) != 0) {
            snprintf(why, why_size, "%s", err);
            return -1;
        }
        main = &mine;
    }
    const int in_float = e->precision == SB_PRECISION_FLOAT;
    const double delta0 = (in_float ? SB_PERTURBATION_FLOAT : SB_PERTURBATION) * size;
    const double grown = (in_float ? SB_PERTURBATION_GROWN_FLOAT : SB_PERTURBATION_GROWN) * size;
    sb_scene near = *s;
    near.particles = sb_perturbed_particles(s, delta0);
    near.bodies = s->body_count ? sb_perturbed_bodies(s, delta0) : s->bodies;
    int verdict = 1;
    if (!near.particles || (s->body_count && !near.bodies)) {
        snprintf(why, why_size, "out of memory for the perturbed scene");
        verdict = -1;
    } else if (sb_simulate(e, method, &near, cfg, &q, err, sizeof err) != 0) {
        snprintf(why, why_size, "%s", err);
        verdict = -1;
    } else {
        tg->measured = 1;
        tg->delta0 = delta0;
        const int both = main->status == SB_RUN_OK && q.status == SB_RUN_OK && main->sample_count == q.sample_count;
        tg->run = both ? sb_growth_of(main->x, q.x, q.sample_count, q.dof, s, cfg->sample_steps)
                       : (sb_growth){INFINITY, INFINITY, 0.0, INFINITY};
        if (isnan(own_rate)) {
            tg->own_known = sb_growth_of_closed_form(s, &near, cfg->dt, cfg->sample_steps, cfg->sample_step_count,
                                                     &tg->own) == 0;
        } else if (own_rate < NO_RATE_TEST) { /* -inf too: the reference's perturbation decayed to nothing */
            tg->own_known = 1;
            tg->own = tg->run;
            tg->own.growth = own_rate * tg->run.span_steps * cfg->dt;
            tg->own.per_step = exp(own_rate * cfg->dt);
        }
        /* The rate test needs dynamics that keep a neighbour close: where
         * the scene's own motion grows a perturbation (a chaotic swing),
         * how much faster an inaccurate run's grows is no sign of
         * instability, and the million-fold test decides alone. */
        tg->rate_tested = tg->own_known && tg->own.growth <= SB_GROWTH_EXCESS;
        const double own = tg->own.growth > 0.0 ? tg->own.growth : 0.0;
        if (!(tg->run.apart <= grown) ||
            (tg->rate_tested && !(tg->run.growth - own <= SB_GROWTH_EXCESS)))
            verdict = 0;
        sb_run_result_free(&q);
    }
    free(near.particles);
    if (s->body_count)
        free(near.bodies);
    if (main == &mine)
        sb_run_result_free(&mine);
    return verdict;
}

/* The sorted union of two increasing step lists; its count. */
static size_t merge_steps(const int64_t *a, size_t na, const int64_t *b, size_t nb, int64_t *out)
{
    size_t i = 0, j = 0, n = 0;
    while (i < na || j < nb) {
        const int64_t next = j >= nb || (i < na && a[i] <= b[j]) ? a[i] : b[j];
        i += i < na && a[i] == next;
        j += j < nb && b[j] == next;
        out[n++] = next;
    }
    return n;
}

/* A copy of run r (sampled at `all`) holding only its samples at `want`
 * (a subset of `all`, both increasing): what one run sampled for two
 * purposes gives each. 0, or -1 when out of memory. */
static int pick_samples(const sb_run_result *r, const int64_t *all, const int64_t *want, size_t n_want,
                        sb_run_result *view)
{
    *view = *r;
    view->sample_count = 0;
    view->t = malloc(sizeof(double) * (n_want ? n_want : 1));
    view->x = malloc(sizeof(double) * (r->dof ? r->dof : 1) * (n_want ? n_want : 1));
    view->v = malloc(sizeof(double) * (r->dof ? r->dof : 1) * (n_want ? n_want : 1));
    view->bodies = malloc(sizeof(sb_body_state) * (r->body_count ? r->body_count : 1) * (n_want ? n_want : 1));
    if (!view->t || !view->x || !view->v || !view->bodies) {
        sb_run_result_free(view);
        return -1;
    }
    for (size_t k = 0, w = 0; k < r->sample_count && w < n_want; ++k) {
        if (all[k] != want[w])
            continue;
        view->t[w] = r->t[k];
        memcpy(view->x + w * r->dof, r->x + k * r->dof, sizeof(double) * r->dof);
        memcpy(view->v + w * r->dof, r->v + k * r->dof, sizeof(double) * r->dof);
        memcpy(view->bodies + w * r->body_count, r->bodies + k * r->body_count, sizeof(sb_body_state) * r->body_count);
        view->sample_count = ++w;
    }
    return 0;
}

/* Bounded by DESIGN.md §6 over max(duration, 2000 steps): 1 yes, 0 no,
 * -1 when the case cannot run (why says so). A step that fails part-way
 * (an implicit solve not converging at a large dt) means the method cannot
 * take that step: not bounded, and the first such reason is kept in
 * step_failure so the record says the limit was set by it. A run that
 * stays inside the bound while a small perturbation of it grows (a
 * million-fold, or faster than the scene's own, perturbation.h) is not
 * stable but capped: 0, with the evidence in *tg. The perturbation is
 * followed over the whole run where a closed form gives the scene's own
 * growth at every time, else over the scene's duration, where the
 * converged reference measured it. */
static int bounded(const sb_engine *e, const char *method, const sb_scene *s, double dt, const converged_bound *cb,
                   int growth_test, double own_rate, char *why, size_t why_size, char *step_failure,
                   size_t step_failure_size, trial_growth *tg)
{
    memset(tg, 0, sizeof *tg);
    const double steps = fmax(2000.0, ceil(s->duration / dt));
    const double window = isnan(own_rate) ? steps : fmin(steps, fmax(1.0, floor(s->duration / dt + 1e-9)));
    int64_t growth_steps[SB_GROWTH_SAMPLES];
    sb_run_config bound_cfg = sb_run_config_default(), growth_cfg;
    bound_cfg.dt = dt;
    bound_cfg.duration = steps * dt;
    growth_cfg = bound_cfg;
    growth_cfg.duration = window * dt;
    growth_cfg.sample_steps = growth_steps;
    growth_cfg.sample_step_count = sb_growth_sample_steps((int64_t)window, growth_steps);
    /* When the growth test spans the whole run, the bound's run is its main
     * run too: sampled at the growth steps and, against a converged table,
     * where it meets the table (all within the scene's duration) as well. */
    const int shared = window == steps;
    sb_reference_times times;
    int64_t merged[SB_GROWTH_SAMPLES + SB_REFERENCE_INTERVALS + 1];
    bound_cfg.sample_steps = growth_steps;
    bound_cfg.sample_step_count = shared ? growth_cfg.sample_step_count : 0;
    if (cb->ref) {
        sb_converged_reference_times(s, dt, &times);
        bound_cfg.sample_step_count = merge_steps(times.steps, times.count, growth_steps,
                                                  bound_cfg.sample_step_count, merged);
        bound_cfg.sample_steps = merged;
    }
    if (bound_cfg.sample_step_count == 0)
        bound_cfg.sample_steps = NULL, bound_cfg.samples = 0;
    sb_run_result r, table_view = {0}, growth_view = {0};
    char err[256];
    if (sb_simulate(e, method, s, &bound_cfg, &r, err, sizeof err) != 0) {
        snprintf(why, why_size, "%s", err);
        return -1;
    }
    if ((cb->ref && pick_samples(&r, bound_cfg.sample_steps, times.steps, times.count, &table_view) != 0) ||
        (shared && pick_samples(&r, bound_cfg.sample_steps, growth_steps, growth_cfg.sample_step_count,
                                &growth_view) != 0)) {
        sb_run_result_free(&r);
        sb_run_result_free(&table_view);
        snprintf(why, why_size, "out of memory for the samples of a run");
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
        if (sb_converged_reference_errors(cb->ref, cb->core, s, dt, &times, &table_view, &max_pos, &rms_pos, err,
                                          sizeof err) != 0) {
            snprintf(why, why_size, "comparison with the converged reference at dt = %.6g s: %s", dt, err);
            verdict = -1;
        } else {
            verdict = max_pos <= cb->bound;
        }
    }
    if (verdict == 1 && growth_test)
        verdict = growth_verdict(e, method, s, &growth_cfg, shared ? &growth_view : NULL,
                                 r.scene_size > 0.0 ? r.scene_size : 1.0, own_rate, tg, why, why_size);
    sb_run_result_free(&r);
    sb_run_result_free(&table_view);
    sb_run_result_free(&growth_view);
    return verdict;
}

/* One limit search: what every trial run needs, and what the trials
 * found along the way. */
typedef struct search {
    const sb_engine *e;
    const char *method;
    const sb_scene *s;
    const converged_bound *cb;
    int growth_test;             /* the perturbation tests apply to this scene */
    double own_rate;             /* the scene's own growth G a second (NAN: from the closed form; INFINITY: none) */
    char why[512];               /* why a trial could not run */
    char step_failure[512];      /* the first step that failed, if any */
    double capped_dt;            /* the largest dt the bound alone accepted while its perturbation grew */
    double capped_growth;        /* and how far it grew, relative to its start */
    trial_growth last;           /* the perturbation tests of the last trial */
} search;

static search search_of(const sb_engine *e, const char *method, const sb_scene *s, const converged_bound *cb,
                        int growth_test, double own_rate)
{
    search sr;
    memset(&sr, 0, sizeof sr);
    sr.e = e, sr.method = method, sr.s = s, sr.cb = cb, sr.growth_test = growth_test, sr.own_rate = own_rate;
    return sr;
}

/* One trial at dt: bounded() of the case, the capped evidence kept. */
static int try_dt(search *sr, double dt)
{
    const int b = bounded(sr->e, sr->method, sr->s, dt, sr->cb, sr->growth_test, sr->own_rate, sr->why, sizeof sr->why,
                          sr->step_failure, sizeof sr->step_failure, &sr->last);
    if (b == 0 && sr->last.measured && dt > sr->capped_dt) {
        sr->capped_dt = dt;
        sr->capped_growth = sr->last.run.apart / sr->last.delta0;
    }
    return b;
}

/* The growth figures of a trial for the record: the growth a step of δ(t)
 * at that dt, and the scene's own. */
static void write_growth(sb_json *j, const char *key, const char *own_key, const trial_growth *tg)
{
    sb_json_key(j, key);
    if (tg->measured && isfinite(tg->run.per_step)) /* 0: δ decayed to nothing */
        sb_json_number(j, tg->run.per_step);
    else
        sb_json_null(j);
    if (own_key) {
        sb_json_key(j, own_key);
        if (tg->measured && tg->own_known && isfinite(tg->own.per_step))
            sb_json_number(j, tg->own.per_step);
        else
            sb_json_null(j);
    }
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
    sb_body_truth body_closed;
    sb_body_truth_prepare(s, s->duration, &body_closed);
    const int closed_form = body_closed.has || sb_reference_detect(s, &closed, NULL, 0) != SB_FORM_NONE;
    sb_body_truth_free(&body_closed);
    if (closed_form) {
        snprintf(criterion, sizeof criterion, "finite and within 10 x the scene size of the closed form");
    } else if (s->reference == SB_REFERENCE_NONE) {
        snprintf(criterion, sizeof criterion,
                 "finite, and every particle within 10 x the free-flight size of its start (the scene turns "
                 "references off)");
    } else {
        const sb_loaded_engine *core = sb_host_find(host, "core");
        if (sb_converged_reference_get(core ? &core->engine : NULL, s, sb_case_reference_cache(), &table, err, sizeof err) == 0) {
            cb = (converged_bound){&table, &core->engine, 10.0 * sb_converged_reference_size(&table, s)};
            snprintf(criterion, sizeof criterion,
                     "finite, and within 10 x the scene size (%.3g m) of the converged rk4 reference over the "
                     "scene's duration",
                     cb.bound / 10.0);
        } else {
            snprintf(criterion, sizeof criterion,
                     "finite, and every particle within 10 x the free-flight size of its start (no closed form, "
                     "no converged reference: %s)",
                     err);
        }
    }
    /* The perturbation tests tell a capped growth from a stable run only
     * where the scene's own motion does not amplify a perturbation
     * (perturbation.h): a closed form (linear or smooth motion, its own
     * growth known exactly), or a converged table whose rk4 run keeps a
     * perturbed neighbour within the million-fold test over the scene's
     * duration — its own growth G a second then measured by that run (the
     * reference run itself judged by the million-fold test alone). A
     * folding cloth amplifies it physically; there the bound alone
     * decides, and the criterion says so. */
    search sr = search_of(e, c->method, s, &cb, closed_form, OWN_FROM_CLOSED_FORM);
    double own_growth = 0.0; /* the converged reference's G over the scene's duration */
    if (!closed_form && cb.ref) {
        const converged_bound none = {NULL, NULL, 0.0};
        const sb_loaded_engine *core = sb_host_find(host, "core");
        search reference = search_of(core ? &core->engine : NULL, "rk4", s, &none, 1, NO_RATE_TEST);
        sr.growth_test = core && try_dt(&reference, cb.ref->dt) == 1;
        if (sr.growth_test && reference.last.run.span_steps > 0.0) {
            own_growth = reference.last.run.growth;
            sr.own_rate = own_growth / (reference.last.run.span_steps * cb.ref->dt);
        } else if (sr.growth_test) {
            sr.own_rate = NO_RATE_TEST; /* too few steps to measure a rate */
        }
    }
    char tests[400];
    if (s->joint_count > 0)
        sr.growth_test = 0;
    if (s->joint_count > 0)
        snprintf(tests, sizeof tests, "; no perturbation test (a jointed scene's start cannot be moved without "
                                      "breaking its joints)");
    else if (!sr.growth_test)
        snprintf(tests, sizeof tests, "; no perturbation test (the scene's own motion amplifies perturbations)");
    else if (closed_form)
        snprintf(tests, sizeof tests, "; and a perturbation of the start (1e-9 of the scene size, 1e-4 in float) "
                                      "grows less than a million-fold (1000-fold in float), and from the first third "
                                      "of the run to the last less than 1.5 x more than the closed form's");
    else if (sr.own_rate < NO_RATE_TEST && own_growth <= SB_GROWTH_EXCESS)
        snprintf(tests, sizeof tests, "; and a perturbation of the start (1e-9 of the scene size, 1e-4 in float) "
                                      "grows less than a million-fold (1000-fold in float), and from the first third "
                                      "of the scene's duration to the last less than 1.5 x more than the reference's");
    else
        snprintf(tests, sizeof tests, "; and a perturbation of the start (1e-9 of the scene size, 1e-4 in float) "
                                      "grows less than a million-fold (1000-fold in float) over the scene's duration "
                                      "(no growth-rate test: the scene's own motion grows it %.3g x)", exp(own_growth));
    strncat(criterion, tests, sizeof criterion - strlen(criterion) - 1);
    trial_growth at_lo = {0}, at_hi = {0}; /* the perturbation tests at the limit and just past it */
    double hi = sb_case_whole_step(s->duration, c->dt_max), lo = 0.0;
    int b = try_dt(&sr, hi);
    at_hi = sr.last;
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
            at_hi = sr.last;
        }
        at_lo = sr.last;
        while (b == 1 && (hi - lo) > 0.01 * lo) {
            const double mid = 0.5 * (lo + hi);
            const int bm = try_dt(&sr, mid);
            ++runs;
            if (bm < 0) {
                b = -1;
                break;
            }
            if (bm)
                lo = mid, at_lo = sr.last;
            else
                hi = mid, at_hi = sr.last;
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
                sb_json_number(j, sr.capped_growth);
            }
            if (sr.growth_test) {
                /* how fast δ(t) grew a step at the limit and just past it,
                 * beside the scene's own: the evidence for a limit the
                 * theory does not predict */
                write_growth(j, "growth_per_step", "own_growth_per_step", &at_lo);
                write_growth(j, "unbounded_growth_per_step", NULL, &at_hi);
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
