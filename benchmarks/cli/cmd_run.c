/* stepbench run SUITE — the cases in worker processes (run_pool.h),
 * results appended line by line so a crash or a kill loses at most the
 * cases in flight, and --resume skips what is done. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "case_kind.h"
#include "case_run.h"
#include "cli.h"
#include "stepbench_commit.h" /* generated: STEPBENCH_COMMIT */
#include "run_pool.h"
#include "stepbench/text_number.h"

/* Cases already in the results file; a torn last line (a kill in the
 * middle of a write) is cut off first. Returns the number of lines. */
static size_t read_done(const char *path, char ***ids, size_t *count, int *has_machine)
{
    *ids = NULL;
    *count = 0;
    *has_machine = 0;
    FILE *f = fopen(path, "r+b");
    if (!f)
        return 0;
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    long keep = size;
    /* find the last newline */
    while (keep > 0) {
        fseek(f, keep - 1, SEEK_SET);
        if (fgetc(f) == '\n')
            break;
        --keep;
    }
    fclose(f);
    if (keep < size && truncate(path, keep) != 0)
        return 0;
    f = fopen(path, "rb");
    if (!f)
        return 0;
    char *line = NULL;
    size_t cap = 0, lines = 0;
    ssize_t n;
    while ((n = getline(&line, &cap, f)) > 0) {
        ++lines;
        json_error_t e;
        json_t *j = json_loads(line, 0, &e);
        if (!j)
            continue;
        json_t *id = json_object_get(j, "case"), *record = json_object_get(j, "record");
        if (record)
            *has_machine = 1;
        if (json_is_string(id)) {
            char **grown = realloc(*ids, sizeof(char *) * (*count + 1));
            if (grown) {
                *ids = grown;
                (*ids)[(*count)++] = strdup(json_string_value(id));
            }
        }
        json_decref(j);
    }
    free(line);
    fclose(f);
    return lines;
}

/* --shard i/n, 1 <= i <= n */
static int parse_shard(const char *value, void *dest, char *message, size_t message_size)
{
    (void)message, (void)message_size;
    long long *shard = dest; /* {i, n} */
    const char *slash = strchr(value, '/');
    char left[32];
    snprintf(left, sizeof left, "%.*s", slash ? (int)(slash - value) : 0, value);
    if (!slash || sb_text_to_integer(left, 1, 100000, &shard[0]) || sb_text_to_integer(slash + 1, 1, 100000, &shard[1]) ||
        shard[0] > shard[1])
        return -1;
    return 0;
}

/* --engines a,b: a baseline twin (a@base) goes with its engine. */
static int engine_wanted(const char *engines, const char *engine)
{
    char own[64];
    const char *suffix = strstr(engine, SB_BASELINE_SUFFIX);
    snprintf(own, sizeof own, "%.*s", suffix ? (int)(suffix - engine) : (int)strlen(engine), engine);
    return sb_name_in_list(engines, engine) || sb_name_in_list(engines, own);
}

int sb_cmd_run(int argc, char **argv)
{
    const char *suite_path = NULL, *out_path = "results.jsonl", *engines = NULL, *references = NULL, *baseline = NULL;
    int resume = 0, list = 0;
    long long timeout = 600, shard[2] = {1, 1}, jobs = 1, repeats = 0;
    sb_cli_plugins plugins = {0};
    const sb_cli_opt opts[] = {
        {.name = "SUITE", .kind = SB_CLI_STRING, .dest = &suite_path, .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED},
        {.name = "--out", .kind = SB_CLI_STRING, .dest = &out_path, .value = "FILE",
         .help = "results file (default results.jsonl)"},
        {.name = "--resume", .kind = SB_CLI_FLAG, .dest = &resume, .help = "skip the cases FILE already records"},
        {.name = "--list", .kind = SB_CLI_FLAG, .dest = &list,
         .help = "print the ids of the cases it would run, one a line, and\nrun nothing (with --shard, --engines, --resume)"},
        {.name = "--engines", .kind = SB_CLI_STRING, .dest = &engines, .value = "a,b", .help = "only these engines"},
        {.name = "--timeout", .kind = SB_CLI_INTEGER, .dest = &timeout, .value = "S", .min = 1, .max = 100000000,
         .expected = "seconds >= 1", .help = "seconds per case (default 600)"},
        {.name = "--shard", .kind = SB_CLI_CUSTOM, .dest = shard, .value = "i/n", .parse = parse_shard,
         .expected = "i/n with 1 <= i <= n", .help = "only every n-th case, starting at the i-th (1-based)"},
        {.name = "--jobs", .kind = SB_CLI_INTEGER, .dest = &jobs, .value = "N", .min = 1, .max = 64,
         .help = "workers at once (default 1: timing cases run alone)"},
        {.name = "--references", .kind = SB_CLI_STRING, .dest = &references, .value = "DIR",
         .help = "cache of converged rk4 references, one file per scene\n"
                 "content hash (default: references/ beside FILE)"},
        {.name = "--repeats", .kind = SB_CLI_INTEGER, .dest = &repeats, .value = "N", .min = 1, .max = 1000,
         .help = "timed repeats of every timed case (accuracy, pairs),\n"
                 "whatever its group says: 5 or more for an A/B run"},
        {.name = "--baseline", .kind = SB_CLI_STRING, .dest = &baseline, .value = "DIR",
         .help = "also load the plugins of DIR (another build's plugin\n"
                 "directory), each engine NAME as NAME@base, and run every\n"
                 "case on both, the two side by side in one timing set (A/B;\n"
                 "stepbench compare --ab pairs them)"},
        SB_CLI_PLUGIN_OPTIONS(&plugins),
        {0}};
    const sb_cli_command command = {
        "run",
        "Runs every case of SUITE (benchmarks/suites/*.json, or a path), each in\n"
        "its own worker process, and appends one JSON line per case to the results\n"
        "file (flushed and synced line by line); the first line records the\n"
        "machine, compiler, engines, commit and date. A worker that crashes is\n"
        "recorded as crashed with its signal, one that runs past --timeout as\n"
        "timeout; the suite goes on.\n",
        opts,
        "Progress goes to stderr: a bar with counts and ETA on a terminal (cases\n"
        "that are not ok get a line of their own), a line per case otherwise.\n"};
    const int parsed = sb_cli_parse(&command, argc, argv);
    if (parsed != SB_CLI_RUN)
        return parsed;
    const long long shard_i = shard[0], shard_n = shard[1];
    char resolved[1024], suites_dir[1024];
    if (!strchr(suite_path, '/') && access(suite_path, R_OK) != 0) {
        snprintf(resolved, sizeof resolved, "%s/%s%s",
                 sb_layout_path("share/stepbench/suites", suites_dir, sizeof suites_dir), suite_path,
                 strstr(suite_path, ".json") ? "" : ".json");
        suite_path = resolved;
    }
    char reference_dir[1100];
    if (!references) {
        const char *slash = strrchr(out_path, '/');
        snprintf(reference_dir, sizeof reference_dir, "%.*sreferences", slash ? (int)(slash - out_path + 1) : 0,
                 out_path);
        references = reference_dir;
    }
    sb_case_set_reference_cache(references);
    sb_host host = {0};
    sb_cli_load_plugins(&plugins, &host);
    char err[1024];
    if (baseline) {
        const size_t before = host.count;
        if (sb_host_load_dir_renamed(&host, baseline, SB_BASELINE_SUFFIX) != 0) {
            sb_host_close(&host);
            return sb_cli_fail("--baseline %s: not a directory of plugins that can be read", baseline);
        }
        size_t accepted = 0;
        for (size_t i = before; i < host.count; ++i)
            accepted += host.engines[i].ok;
        if (!accepted) {
            sb_host_close(&host);
            return sb_cli_fail("--baseline %s: no plugin there could be loaded", baseline);
        }
    }
    sb_suite suite;
    if (sb_suite_load(suite_path, &host, sb_cli_scenes_dir(), &suite, err, sizeof err) != 0) {
        sb_host_close(&host);
        return sb_cli_fail("%s", err);
    }
    if (repeats > 0)
        for (size_t k = 0; k < suite.count; ++k)
            if (suite.cases[k].kind->timing)
                suite.cases[k].repeats = (int)repeats;
    /* which cases: shard, engines, not yet done */
    char **done = NULL;
    size_t done_count = 0;
    int has_machine = 0;
    if (resume)
        read_done(out_path, &done, &done_count, &has_machine);
    size_t *todo = malloc(sizeof(size_t) * (suite.count + 1)), todo_count = 0, skipped_done = 0;
    /* Shards deal out cases; a baseline twin goes with the case before it,
     * so that a pair is never timed on two machines. */
    size_t unit = 0, units = 0;
    for (size_t k = 0; k < suite.count; ++k) {
        if (!strstr(suite.cases[k].engine, SB_BASELINE_SUFFIX))
            unit = units++;
        if ((long long)(unit % (size_t)shard_n) != shard_i - 1 || !engine_wanted(engines, suite.cases[k].engine))
            continue;
        int already = 0;
        for (size_t d = 0; d < done_count && !already; ++d)
            already = strcmp(done[d], suite.cases[k].id) == 0;
        if (already) {
            ++skipped_done;
            continue;
        }
        todo[todo_count++] = k;
    }
    for (size_t d = 0; d < done_count; ++d)
        free(done[d]);
    free(done);
    if (list) {
        for (size_t t = 0; t < todo_count; ++t)
            printf("%s\n", suite.cases[todo[t]].id);
        free(todo);
        sb_suite_free(&suite);
        sb_host_close(&host);
        return SB_EXIT_OK;
    }
    const int fd = open(out_path, O_WRONLY | O_CREAT | O_APPEND | (resume ? 0 : O_TRUNC), 0666);
    if (fd < 0) {
        sb_suite_free(&suite);
        sb_host_close(&host);
        free(todo);
        return sb_cli_fail("%s: cannot open: %s", out_path, strerror(errno));
    }
    if (!has_machine) {
        char *buf = NULL;
        size_t len = 0;
        FILE *m = open_memstream(&buf, &len);
        sb_write_machine_record(m, &host, suite.name, STEPBENCH_COMMIT, (int)jobs);
        fputc('\n', m);
        fclose(m);
        sb_append_line(fd, buf, len);
        free(buf);
    }
    fprintf(stderr, "stepbench: suite %s: %zu cases to run (%zu already recorded), %lld at a time\n", suite.name,
            todo_count, skipped_done, jobs);
    const int failures = sb_run_pool(&suite, todo, todo_count, &host, fd, jobs, timeout) != 0;
    close(fd);
    free(todo);
    sb_suite_free(&suite);
    sb_host_close(&host);
    if (failures)
        return sb_cli_fail("%s: not every result was written (a write or a worker start failed); "
                           "--resume runs what is missing",
                           out_path);
    return SB_EXIT_OK;
}
