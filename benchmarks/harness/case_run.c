/* One suite case: the dispatch, and the accuracy, convergence and pairs
 * kinds; stability and stiffness in case_stability.c, extreme in
 * case_extreme.c. */
#define _POSIX_C_SOURCE 200809L
#include "case_run.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

#include "case_kinds.h"
#include "convergence.h"
#include "converged_reference.h"
#include "json_writer.h"
#include "simulate.h"
#include "stepbench/reference.h"
#include "stepbench/scene_load.h"

static const char *reference_cache_dir = NULL;

void sb_case_set_reference_cache(const char *dir)
{
    reference_cache_dir = dir;
}

const char *sb_case_reference_cache(void)
{
    return reference_cache_dir;
}

/* Errors of an accuracy case on a scene without a closed form, against the
 * converged rk4 table (converged_reference.h); `reference` says which, or
 * why there is none. */
typedef struct converged_errors {
    int ok;
    char reference[384];
    double max_pos, rms_pos, scene_size;
    size_t times;
} converged_errors;

static converged_errors measure_converged(const sb_host *host, const sb_engine *e, const char *method,
                                          const sb_option *options, size_t option_count, const sb_scene *s, double dt)
{
    converged_errors out = {0};
    const sb_loaded_engine *core = sb_host_find(host, "core");
    sb_converged_reference ref;
    char err[320];
    if (s->reference == SB_REFERENCE_NONE) {
        snprintf(out.reference, sizeof out.reference, "none: the scene turns references off");
        return out;
    }
    if (sb_converged_reference_get(core ? &core->engine : NULL, s, reference_cache_dir, &ref, err, sizeof err) != 0) {
        snprintf(out.reference, sizeof out.reference, "none: %s", err);
        return out;
    }
    if (sb_converged_reference_compare(&ref, &core->engine, e, method, options, option_count, s, dt, &out.max_pos, &out.rms_pos,
                                       &out.times, err, sizeof err) != 0) {
        snprintf(out.reference, sizeof out.reference, "none: %s", err);
    } else {
        out.ok = 1;
        out.scene_size = sb_converged_reference_size(&ref, s);
        sb_converged_reference_describe(&ref, out.reference, sizeof out.reference);
    }
    sb_converged_reference_free(&ref);
    return out;
}

static int compare_u64(const void *a, const void *b)
{
    const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static void header(sb_json *j, const sb_case *c, const sb_engine *e, const char *scene_name)
{
    sb_json_key(j, "case");
    sb_json_string(j, c->id);
    sb_json_key(j, "kind");
    sb_json_string(j, sb_case_kind_name(c->kind));
    sb_json_key(j, "scene");
    sb_json_string(j, scene_name);
    sb_json_key(j, "engine");
    sb_json_string(j, c->engine);
    sb_json_key(j, "engine_version");
    sb_json_string(j, e ? e->version : "");
    sb_json_key(j, "precision");
    sb_json_string(j, e && e->precision == SB_PRECISION_FLOAT ? "float" : "double");
    sb_json_key(j, "method");
    sb_json_string(j, c->method);
    if (c->option_count) {
        sb_json_key(j, "options");
        sb_json_object(j);
        for (size_t i = 0; i < c->option_count; ++i) {
            sb_json_key(j, c->option_name[i]);
            sb_json_string(j, c->option_value[i]);
        }
        sb_json_end_object(j);
    }
}

void sb_case_status(sb_json *j, const char *s, const char *detail)
{
    sb_json_key(j, "status");
    sb_json_string(j, s);
    sb_json_key(j, "status_detail");
    sb_json_string(j, detail ? detail : "");
}

/* dt made to divide the duration: duration / round(duration / dt). */
double sb_case_whole_step(double duration, double dt)
{
    const double steps = fmax(1.0, nearbyint(duration / dt));
    return duration / steps;
}

/* Energy against time for a conservative scene: one more run, untimed,
 * sampled at 41 points, (E(t) - E0) / |E0| at each — the report's energy
 * plot. Omitted when E0 = 0 (no scale) or the run does not complete. */
static void write_energy_series(sb_json *j, const sb_engine *e, const char *method, const sb_option *options,
                                size_t option_count, const sb_scene *s, double dt)
{
    sb_run_config cfg = sb_run_config_default();
    cfg.dt = dt;
    cfg.options = options;
    cfg.option_count = option_count;
    cfg.samples = 41;
    sb_run_result r;
    char err[256];
    if (sb_simulate(e, method, s, &cfg, &r, err, sizeof err) != 0)
        return;
    const double e0 = r.sample_count ? sb_scene_energy(s, r.x, r.v) : 0.0;
    if (r.status == SB_RUN_OK && e0 != 0.0) {
        sb_json_key(j, "energy_t");
        sb_json_array(j);
        for (size_t k = 0; k < r.sample_count; ++k)
            sb_json_number(j, r.t[k]);
        sb_json_end_array(j);
        sb_json_key(j, "energy_rel");
        sb_json_array(j);
        for (size_t k = 0; k < r.sample_count; ++k)
            sb_json_number(j, (sb_scene_energy(s, r.x + k * r.dof, r.v + k * r.dof) - e0) / fabs(e0));
        sb_json_end_array(j);
    }
    sb_run_result_free(&r);
}

/* The case's method options as the ABI takes them (pointing into the case). */
size_t sb_case_options(const sb_case *c, sb_option *out)
{
    for (size_t i = 0; i < c->option_count; ++i)
        out[i] = (sb_option){c->option_name[i], c->option_value[i]};
    return c->option_count;
}

int sb_run_case(const sb_case *c, const sb_host *host, FILE *out)
{
    sb_json j;
    sb_json_begin(&j, out);
    sb_json_object(&j);
    const sb_loaded_engine *le = sb_host_find(host, c->engine);
    const sb_engine *e = le ? &le->engine : NULL;
    char err[1024] = "";
    if (c->kind == SB_CASE_PAIRS) {
        header(&j, c, e, "sphere_cloud");
        sb_json_key(&j, "n");
        sb_json_integer(&j, c->n);
        sb_json_key(&j, "dim");
        sb_json_integer(&j, c->dim);
        char json[256];
        snprintf(json, sizeof json,
                 "{\"dim\": %d, \"duration\": 1, \"generator\": \"sphere_cloud\", \"params\": {\"n\": %lld}}", c->dim, c->n);
        sb_scene s;
        if (!e || !e->pairs || sb_scene_parse(json, strlen(json), "pairs", &s, err, sizeof err) != 0) {
            sb_case_status(&j, "failed", e ? err : "engine not loaded");
            sb_json_end_object(&j);
            return 0;
        }
        double *centers = malloc(sizeof(double) * (size_t)c->n * (size_t)c->dim), *radii = malloc(sizeof(double) * (size_t)c->n);
        for (long long i = 0; centers && radii && i < c->n; ++i) {
            for (int d = 0; d < c->dim; ++d)
                centers[i * c->dim + d] = s.particles[i].x[d];
            radii[i] = s.particles[i].radius;
        }
        sb_scene_free(&s);
        uint64_t build[1000], query[1000];
        sb_pair_output po = sb_host_pair_output();
        sb_status st = SB_OK;
        for (int r = 0; r < c->repeats && st == SB_OK; ++r) {
            po.count = 0;
            st = e->pairs(c->method, (size_t)c->n, c->dim, centers, radii, &po, err, sizeof err);
            build[r] = po.build_ns;
            query[r] = po.query_ns;
        }
        free(centers), free(radii);
        if (st != SB_OK) {
            sb_case_status(&j, st == SB_ERR_UNSUPPORTED ? "skipped" : "failed", err);
        } else {
            qsort(build, (size_t)c->repeats, sizeof(uint64_t), compare_u64);
            qsort(query, (size_t)c->repeats, sizeof(uint64_t), compare_u64);
            sb_case_status(&j, "ok", "");
            sb_json_key(&j, "build_ns");
            sb_json_integer(&j, (long long)build[c->repeats / 2]);
            sb_json_key(&j, "query_ns");
            sb_json_integer(&j, (long long)query[c->repeats / 2]);
            sb_json_key(&j, "pairs");
            sb_json_integer(&j, (long long)po.count);
            sb_json_key(&j, "repeats");
            sb_json_integer(&j, c->repeats);
        }
        free(po.pairs);
        sb_json_end_object(&j);
        return 0;
    }
    sb_scene s;
    if (sb_scene_load(c->scene, &s, err, sizeof err) != 0) {
        header(&j, c, e, c->scene_name);
        sb_case_status(&j, c->kind == SB_CASE_EXTREME ? "rejected" : "failed", err);
        sb_json_end_object(&j);
        return 0;
    }
    header(&j, c, e, s.name);
    if (!e) {
        sb_case_status(&j, "failed", "engine not loaded");
    } else if (c->kind == SB_CASE_ACCURACY) {
        const double dt = sb_case_whole_step(s.duration, c->dt);
        uint64_t walls[1000];
        sb_run_result r;
        int rc = 0, runs = 0;
        sb_option options[8];
        const size_t option_count = sb_case_options(c, options);
        for (int k = 0; k < c->repeats && rc == 0; ++k) {
            sb_run_config cfg = sb_run_config_default();
            cfg.dt = dt;
            cfg.samples = 0;
            cfg.options = options;
            cfg.option_count = option_count;
            if (k > 0)
                sb_run_result_free(&r);
            rc = sb_simulate(e, c->method, &s, &cfg, &r, err, sizeof err);
            if (rc == 0)
                walls[runs++] = r.wall_ns;
            if (rc == 0 && r.status != SB_RUN_OK)
                break; /* no point timing a run that ends early */
        }
        if (rc != 0) {
            sb_case_status(&j, "failed", err);
        } else {
            qsort(walls, (size_t)runs, sizeof(uint64_t), compare_u64);
            converged_errors ce = {0};
            if (!r.has_reference && r.status == SB_RUN_OK)
                ce = measure_converged(host, e, c->method, options, option_count, &s, dt);
            if (ce.ok && !(ce.max_pos <= 10.0 * ce.scene_size)) {
                /* the bound of DESIGN.md §6, as sb_simulate applies it to closed forms */
                char detail[256];
                snprintf(detail, sizeof detail,
                         "position error %.3g m exceeds 10 x the scene size (%.3g m) of the converged reference",
                         ce.max_pos, ce.scene_size);
                sb_case_status(&j, "unstable", detail);
            } else {
                sb_case_status(&j, sb_run_status_name(r.status), r.detail);
            }
            sb_json_key(&j, "dt");
            sb_json_number(&j, dt);
            sb_json_key(&j, "steps");
            sb_json_integer(&j, (long long)r.steps);
            sb_json_key(&j, "wall_ns");
            sb_json_integer(&j, (long long)walls[runs / 2]);
            sb_json_key(&j, "wall_ns_min");
            sb_json_integer(&j, (long long)walls[0]);
            sb_json_key(&j, "wall_ns_max");
            sb_json_integer(&j, (long long)walls[runs - 1]);
            sb_json_key(&j, "repeats");
            sb_json_integer(&j, runs);
            sb_json_key(&j, "setup_ns");
            sb_json_integer(&j, (long long)r.setup_ns);
            sb_json_key(&j, "duration");
            sb_json_number(&j, r.duration);
            if (r.has_reference && r.status != SB_RUN_SKIPPED) {
                sb_json_key(&j, "reference");
                sb_json_string(&j, r.reference);
                sb_json_key(&j, "max_pos");
                sb_json_number(&j, r.max_pos);
                sb_json_key(&j, "rms_pos");
                sb_json_number(&j, r.rms_pos);
                sb_json_key(&j, "energy_drift");
                if (r.has_energy)
                    sb_json_number(&j, r.energy_drift);
                else
                    sb_json_null(&j);
            } else if (r.status == SB_RUN_OK) {
                sb_json_key(&j, "reference");
                sb_json_string(&j, ce.reference);
                if (ce.ok) {
                    sb_json_key(&j, "max_pos");
                    sb_json_number(&j, ce.max_pos);
                    sb_json_key(&j, "rms_pos");
                    sb_json_number(&j, ce.rms_pos);
                    sb_json_key(&j, "reference_times");
                    sb_json_integer(&j, (long long)ce.times);
                    sb_json_key(&j, "energy_drift");
                    if (r.has_energy)
                        sb_json_number(&j, r.energy_drift);
                    else
                        sb_json_null(&j);
                }
            }
            if (r.status == SB_RUN_OK && sb_scene_conserves_energy(&s))
                write_energy_series(&j, e, c->method, options, option_count, &s, dt);
            sb_run_result_free(&r);
        }
    } else if (c->kind == SB_CASE_CONVERGENCE) {
        sb_sweep sw;
        if (sb_convergence_sweep(e, c->method, &s, c->base_steps, (size_t)c->levels, &sw, err, sizeof err) != 0) {
            sb_case_status(&j, strstr(err, "cannot express") ? "skipped" : "failed", err);
        } else {
            const sb_method *m = sb_engine_find_method(e, c->method);
            sb_case_status(&j, "ok", "");
            sb_json_key(&j, "theoretical_order");
            sb_json_integer(&j, m ? m->order : 0);
            sb_json_key(&j, "measured_order");
            if (sw.fit.ok)
                sb_json_number(&j, sw.fit.order);
            else
                sb_json_null(&j);
            sb_json_key(&j, "exact");
            sb_json_bool(&j, sw.fit.exact);
            sb_json_key(&j, "fit_first");
            sb_json_integer(&j, (long long)sw.fit.first);
            sb_json_key(&j, "fit_count");
            sb_json_integer(&j, (long long)sw.fit.count);
            sb_json_key(&j, "dt");
            sb_json_array(&j);
            for (size_t k = 0; k < sw.count; ++k)
                sb_json_number(&j, sw.dt[k]);
            sb_json_end_array(&j);
            sb_json_key(&j, "max_pos");
            sb_json_array(&j);
            for (size_t k = 0; k < sw.count; ++k)
                sb_json_number(&j, sw.max_pos[k]);
            sb_json_end_array(&j);
            sb_json_key(&j, "wall_ns");
            sb_json_array(&j);
            for (size_t k = 0; k < sw.count; ++k)
                sb_json_number(&j, sw.wall_ns[k]);
            sb_json_end_array(&j);
        }
    } else if (c->kind == SB_CASE_EXTREME) {
        sb_case_extreme(&j, e, c, &s);
    } else if (c->kind == SB_CASE_STIFFNESS) {
        if (s.spring_count == 0) {
            sb_case_status(&j, "failed", "the scene has no springs for the stiffness sweep");
        } else {
            for (size_t i = 0; i < s.spring_count; ++i)
                s.springs[i].k = c->stiffness;
            sb_json_key(&j, "k");
            sb_json_number(&j, c->stiffness);
            sb_case_stability(&j, host, e, c, &s);
        }
    } else {
        sb_case_stability(&j, host, e, c, &s);
    }
    sb_scene_free(&s);
    sb_json_end_object(&j);
    return 0;
}

void sb_write_machine_record(FILE *out, const sb_host *host, const char *suite, const char *source_dir, int jobs)
{
    char cpu[256] = "unknown", commit[64] = "unknown", line[512];
    FILE *f = fopen("/proc/cpuinfo", "r");
    while (f && fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) == 0) {
            const char *colon = strchr(line, ':');
            snprintf(cpu, sizeof cpu, "%s", colon ? colon + 2 : line);
            cpu[strcspn(cpu, "\n")] = '\0';
            break;
        }
    }
    if (f)
        fclose(f);
    char command[1200];
    snprintf(command, sizeof command, "git -C '%s' rev-parse HEAD 2>/dev/null", source_dir);
    FILE *g = popen(command, "r");
    if (g) {
        if (fgets(commit, sizeof commit, g))
            commit[strcspn(commit, "\n")] = '\0';
        pclose(g);
    }
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    char date[64];
    const time_t now = time(NULL);
    strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", gmtime(&now));
    struct utsname u;
    uname(&u);
    sb_json j;
    sb_json_begin(&j, out);
    sb_json_object(&j);
    sb_json_key(&j, "record");
    sb_json_string(&j, "machine");
    sb_json_key(&j, "suite");
    sb_json_string(&j, suite);
    sb_json_key(&j, "jobs");  /* cases at once: above 1, timings shared the cores */
    sb_json_integer(&j, jobs);
    sb_json_key(&j, "cpu");
    sb_json_string(&j, cpu);
    sb_json_key(&j, "cores");
    sb_json_integer(&j, sysconf(_SC_NPROCESSORS_ONLN));
    sb_json_key(&j, "memory_bytes");
    sb_json_number(&j, (double)pages * (double)page);
    sb_json_key(&j, "kernel");
    sb_json_string(&j, u.release);
#ifdef __VERSION__
    sb_json_key(&j, "compiler");
    sb_json_string(&j, "gcc " __VERSION__);
#endif
    sb_json_key(&j, "commit");
    sb_json_string(&j, commit);
    sb_json_key(&j, "date");
    sb_json_string(&j, date);
    sb_json_key(&j, "engines");
    sb_json_array(&j);
    for (size_t i = 0; i < host->count; ++i) {
        if (!host->engines[i].ok)
            continue;
        sb_json_object(&j);
        sb_json_key(&j, "name");
        sb_json_string(&j, host->engines[i].engine.name);
        sb_json_key(&j, "version");
        sb_json_string(&j, host->engines[i].engine.version);
        sb_json_key(&j, "precision");
        sb_json_string(&j, host->engines[i].engine.precision == SB_PRECISION_FLOAT ? "float" : "double");
        sb_json_end_object(&j);
    }
    sb_json_end_array(&j);
    sb_json_end_object(&j);
}
