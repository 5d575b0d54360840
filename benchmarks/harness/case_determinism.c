/* The determinism kind: the same run twice, each in a fresh process, and
 * the two final states compared bit for bit.
 *
 * Box2D's tests hash a run to catch non-determinism; this does it for
 * every engine. "Fresh" matters: each run is an exec of `stepbench
 * simulate` (not a fork, which would copy one address space into both), so
 * whatever differs between two processes — address-space layout and with
 * it any order that follows pointers, the allocator's state, the clock,
 * threads — may show. Each run loads only the case's engine module. The
 * record says whether the two agree (`deterministic`), their state hashes
 * (FNV-1a over the last sample's bytes, state_hash.h), and when they do
 * not, how many coordinates differ and by how much at most. */
#define _GNU_SOURCE /* mkdtemp, prctl */
#include "case_common.h"

#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#define RUNS 2

/* The running stepbench binary: the worker is a fork of `stepbench run`.
 * (A kind run from another program, a test binary, would exec that one.) */
#define SELF "/proc/self/exe"

/* One run's outcome: its simulate output, or why there is none. */
typedef struct run_output {
    json_t *result;
    char error[512];
} run_output;

/* The first line of a file, for a run's stderr. */
static void first_line(const char *path, char *out, size_t size)
{
    out[0] = '\0';
    FILE *f = fopen(path, "rb");
    if (!f)
        return;
    if (fgets(out, (int)size, f))
        out[strcspn(out, "\n")] = '\0';
    fclose(f);
}

static void run_in_fresh_process(const sb_case *c, const char *module, const char *dir, int index, run_output *out)
{
    char dt[64], result_path[1100], err_path[1100];
    snprintf(dt, sizeof dt, "%.17g", c->dt);
    snprintf(result_path, sizeof result_path, "%s/run%d.json", dir, index);
    snprintf(err_path, sizeof err_path, "%s/run%d.err", dir, index);
    const char *argv[64] = {SELF, "simulate", c->scene, "--engine", c->engine, "--method", c->method,
                            "--dt", dt, "--samples", "2", "--plugin-dir", dir, "--plugin", module,
                            "--out", result_path};
    size_t argc = 17;
    char options[8][100];
    for (size_t k = 0; k < c->option_count; ++k) {
        snprintf(options[k], sizeof options[k], "%s=%s", c->option_name[k], c->option_value[k]);
        argv[argc++] = "--option";
        argv[argc++] = options[k];
    }
    argv[argc] = NULL;
    fflush(NULL);
    const pid_t pid = fork();
    if (pid < 0) {
        snprintf(out->error, sizeof out->error, "run %d: cannot fork: %s", index, strerror(errno));
        return;
    }
    if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL); /* a killed worker takes its runs with it */
        const int null_fd = open("/dev/null", O_WRONLY), err_fd = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (null_fd >= 0)
            dup2(null_fd, STDOUT_FILENO);
        if (err_fd >= 0)
            dup2(err_fd, STDERR_FILENO);
        unsetenv("STEPBENCH_PLUGINS"); /* the case's engine module alone */
        execv(argv[0], (char *const *)argv);
        fprintf(stderr, "cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    char message[400];
    first_line(err_path, message, sizeof message);
    if (WIFSIGNALED(status)) {
        snprintf(out->error, sizeof out->error, "run %d: killed by signal %d (%s)", index, WTERMSIG(status),
                 strsignal(WTERMSIG(status)));
    } else if (WEXITSTATUS(status) != 0) {
        snprintf(out->error, sizeof out->error, "run %d: %s", index, message[0] ? message : "failed");
    } else {
        json_error_t e;
        out->result = json_load_file(result_path, 0, &e);
        if (!out->result)
            snprintf(out->error, sizeof out->error, "run %d: no result (%s)", index, e.text);
    }
    unlink(result_path);
    unlink(err_path);
}

/* The last sample's coordinates (x then v) of a simulate result, malloc'd;
 * a coordinate that is not a number (a diverged run's) is NaN. */
static size_t last_state(json_t *result, double **out)
{
    json_t *samples = json_object_get(result, "samples");
    json_t *last = json_array_get(samples, json_array_size(samples) - 1);
    json_t *x = json_object_get(last, "x"), *v = json_object_get(last, "v");
    const size_t particles = json_array_size(x), dim = json_array_size(json_array_get(x, 0));
    *out = malloc(sizeof **out * (2 * particles * dim + 1));
    size_t n = 0;
    for (int which = 0; *out && which < 2; ++which)
        for (size_t i = 0; i < particles; ++i)
            for (size_t d = 0; d < dim; ++d) {
                json_t *c = json_array_get(json_array_get(which ? v : x, i), d);
                (*out)[n++] = json_is_number(c) ? json_number_value(c) : NAN;
            }
    return n;
}

static void compare_runs(sb_json *j, run_output runs[RUNS])
{
    const char *status[RUNS], *hash[RUNS];
    for (int r = 0; r < RUNS; ++r) {
        status[r] = json_string_value(json_object_get(runs[r].result, "status"));
        hash[r] = json_string_value(json_object_get(runs[r].result, "state_hash"));
    }
    const char *detail = json_string_value(json_object_get(runs[0].result, "status_detail"));
    if (status[0] && strcmp(status[0], "skipped") == 0) {
        sb_case_status(j, "skipped", detail);
        return;
    }
    sb_case_status(j, "ok", "");
    sb_json_key(j, "dt");
    sb_json_number(j, json_number_value(json_object_get(runs[0].result, "dt")));
    sb_json_key(j, "steps");
    sb_json_integer(j, json_integer_value(json_object_get(runs[0].result, "steps")));
    sb_json_key(j, "run_status");
    sb_json_string(j, status[0] ? status[0] : "?");
    sb_json_key(j, "runs");
    sb_json_integer(j, RUNS);
    sb_json_key(j, "state_hashes");
    sb_json_array(j);
    for (int r = 0; r < RUNS; ++r)
        sb_json_string(j, hash[r] ? hash[r] : "");
    sb_json_end_array(j);
    /* coordinates compared one by one: how far apart, not only whether */
    double *a, *b;
    const size_t na = last_state(runs[0].result, &a), nb = last_state(runs[1].result, &b);
    size_t differing = 0;
    double largest = 0.0;
    for (size_t k = 0; k < na && k < nb; ++k) {
        if (memcmp(&a[k], &b[k], sizeof a[k]) != 0)
            ++differing;
        if (fabs(a[k] - b[k]) > largest)
            largest = fabs(a[k] - b[k]);
    }
    free(a), free(b);
    const int same = hash[0] && hash[1] && strcmp(hash[0], hash[1]) == 0 && status[0] && status[1] &&
                     strcmp(status[0], status[1]) == 0 && na == nb && differing == 0;
    sb_json_key(j, "deterministic");
    sb_json_bool(j, same);
    sb_json_key(j, "differing_coordinates");
    sb_json_integer(j, (long long)(differing + (na > nb ? na - nb : nb - na)));
    sb_json_key(j, "max_difference");
    sb_json_number(j, largest);
    if (status[0] && status[1] && strcmp(status[0], status[1]) != 0) {
        char why[200];
        snprintf(why, sizeof why, "run 1 ended %s, run 2 %s", status[0], status[1]);
        sb_json_key(j, "determinism_detail");
        sb_json_string(j, why);
    }
}

static void run_determinism(const sb_case_context *cx)
{
    const sb_case *c = cx->c;
    const sb_loaded_engine *le = sb_host_find(cx->host, c->engine);
    char dir[] = "/tmp/stepbench-determinism-XXXXXX";
    if (!mkdtemp(dir)) {
        sb_case_status(cx->j, "failed", "cannot make a temporary directory for the runs");
        return;
    }
    run_output runs[RUNS] = {{0}};
    for (int r = 0; r < RUNS && !runs[0].error[0]; ++r)
        run_in_fresh_process(c, le->path, dir, r + 1, &runs[r]);
    rmdir(dir);
    const char *error = runs[0].error[0] ? runs[0].error : runs[1].error;
    if (error[0])
        sb_case_status(cx->j, "failed", error);
    else
        compare_runs(cx->j, runs);
    for (int r = 0; r < RUNS; ++r)
        json_decref(runs[r].result);
}

const sb_case_kind sb_case_kind_determinism = {
    .name = "determinism",
    .sweep = SB_CASE_SWEEP_DT,
    .takes_options = 1,
    .default_repeats = 1,
    .scene_refused = "failed",
    .id = sb_case_id_at_dt,
    .run = run_determinism,
};
