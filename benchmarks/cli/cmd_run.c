/* stepbench run SUITE — every case in its own worker process, results
 * appended line by line so a crash or a kill loses at most the case in
 * flight, and --resume skips what is done. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "case_kind.h"
#include "case_run.h"
#include "cli.h"
#include "stepbench/text_number.h"
#include "json_writer.h"

typedef struct worker {
    pid_t pid;
    int fd;
    size_t index;
    double start;
    char *buffer;
    size_t length, capacity;
} worker;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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

static int append_line(int fd, const char *text, size_t length)
{
    while (length > 0) {
        const ssize_t w = write(fd, text, length);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        text += w;
        length -= (size_t)w;
    }
    return fsync(fd);
}

/* The line recorded for a case whose worker gave none. */
static void outcome_line(const sb_case *c, const char *status, const char *detail, char *out, size_t size)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    sb_json j;
    sb_json_begin(&j, m);
    sb_json_object(&j);
    sb_json_key(&j, "case");
    sb_json_string(&j, c->id);
    sb_json_key(&j, "kind");
    sb_json_string(&j, c->kind->name);
    sb_json_key(&j, "engine");
    sb_json_string(&j, c->engine);
    sb_json_key(&j, "method");
    sb_json_string(&j, c->method);
    sb_json_key(&j, "status");
    sb_json_string(&j, status);
    sb_json_key(&j, "status_detail");
    sb_json_string(&j, detail);
    sb_json_end_object(&j);
    fclose(m);
    snprintf(out, size, "%s", buf ? buf : "{}");
    free(buf);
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

int sb_cmd_run(int argc, char **argv)
{
    const char *suite_path = NULL, *out_path = "results.jsonl", *engines = NULL, *references = NULL;
    int resume = 0;
    long long timeout = 600, shard[2] = {1, 1}, jobs = 1;
    sb_cli_plugins plugins = {0};
    const sb_cli_opt opts[] = {
        {.name = "SUITE", .kind = SB_CLI_STRING, .dest = &suite_path, .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED},
        {.name = "--out", .kind = SB_CLI_STRING, .dest = &out_path, .value = "FILE",
         .help = "results file (default results.jsonl)"},
        {.name = "--resume", .kind = SB_CLI_FLAG, .dest = &resume, .help = "skip the cases FILE already records"},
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
    char resolved[1024];
    if (!strchr(suite_path, '/') && access(suite_path, R_OK) != 0) {
        snprintf(resolved, sizeof resolved, "%s/benchmarks/suites/%s%s", STEPBENCH_SOURCE_DIR, suite_path,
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
    sb_suite suite;
    if (sb_suite_load(suite_path, &host, sb_cli_scenes_dir(), &suite, err, sizeof err) != 0) {
        sb_host_close(&host);
        return sb_cli_fail("%s", err);
    }
    /* which cases: shard, engines, not yet done */
    char **done = NULL;
    size_t done_count = 0;
    int has_machine = 0;
    if (resume)
        read_done(out_path, &done, &done_count, &has_machine);
    size_t *todo = malloc(sizeof(size_t) * (suite.count + 1)), todo_count = 0, skipped_done = 0;
    for (size_t k = 0; k < suite.count; ++k) {
        if ((long long)(k % (size_t)shard_n) != shard_i - 1 || !sb_name_in_list(engines, suite.cases[k].engine))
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
        sb_write_machine_record(m, &host, suite.name, STEPBENCH_SOURCE_DIR, (int)jobs);
        fputc('\n', m);
        fclose(m);
        append_line(fd, buf, len);
        free(buf);
    }
    fprintf(stderr, "stepbench: suite %s: %zu cases to run (%zu already recorded), %lld at a time\n", suite.name,
            todo_count, skipped_done, jobs);
    const int tty = isatty(STDERR_FILENO);
    worker *running = calloc((size_t)jobs, sizeof(worker));
    size_t next = 0, finished = 0;
    const double started = now_s();
    int failures = 0;
    fflush(NULL);
    while (finished < todo_count) {
        /* start workers */
        for (long long w = 0; w < jobs && next < todo_count; ++w) {
            if (running[w].pid)
                continue;
            int pipe_fd[2];
            if (pipe(pipe_fd) != 0)
                break;
            const sb_case *c = &suite.cases[todo[next]];
            const pid_t pid = fork();
            if (pid == 0) {
                close(pipe_fd[0]);
                FILE *o = fdopen(pipe_fd[1], "w");
                sb_run_case(c, &host, o);
                fputc('\n', o);
                fclose(o);
                _exit(0);
            }
            close(pipe_fd[1]);
            running[w] = (worker){pid, pipe_fd[0], todo[next], now_s(), NULL, 0, 0};
            ++next;
        }
        /* wait for output, exits and timeouts */
        struct pollfd fds[64];
        int nfds = 0;
        for (long long w = 0; w < jobs; ++w)
            if (running[w].pid && running[w].fd >= 0)
                fds[nfds++] = (struct pollfd){running[w].fd, POLLIN, 0};
        poll(fds, (nfds_t)nfds, 100);
        for (long long w = 0; w < jobs; ++w) {
            worker *wk = &running[w];
            if (!wk->pid)
                continue;
            int eof = 0;
            if (wk->fd >= 0) {
                struct pollfd p = {wk->fd, POLLIN, 0};
                while (poll(&p, 1, 0) > 0 && (p.revents & (POLLIN | POLLHUP))) {
                    char chunk[4096];
                    const ssize_t got = read(wk->fd, chunk, sizeof chunk);
                    if (got <= 0) {
                        eof = 1;
                        break;
                    }
                    if (wk->length + (size_t)got + 1 > wk->capacity) {
                        wk->capacity = 2 * (wk->length + (size_t)got + 1);
                        wk->buffer = realloc(wk->buffer, wk->capacity);
                    }
                    memcpy(wk->buffer + wk->length, chunk, (size_t)got);
                    wk->length += (size_t)got;
                }
            }
            const sb_case *c = &suite.cases[wk->index];
            int st = 0;
            const int timed_out = !eof && now_s() - wk->start > (double)timeout;
            if (timed_out)
                kill(wk->pid, SIGKILL);
            if (!eof && !timed_out)
                continue;
            waitpid(wk->pid, &st, 0);
            char line[2048];
            const char *outcome = NULL; /* a status the harness records for the worker */
            if (timed_out) {
                char d[128];
                snprintf(d, sizeof d, "no result within %lld s; the worker was killed", timeout);
                outcome_line(c, "timeout", d, line, sizeof line);
                outcome = "timeout";
            } else if (WIFSIGNALED(st)) {
                char d[128];
                snprintf(d, sizeof d, "worker killed by signal %d (%s)", WTERMSIG(st), strsignal(WTERMSIG(st)));
                outcome_line(c, "crashed", d, line, sizeof line);
                outcome = "crashed";
            } else if (wk->length == 0 || wk->buffer[wk->length - 1] != '\n') {
                outcome_line(c, "crashed", "worker ended without a result", line, sizeof line);
                outcome = "crashed";
            }
            if (outcome) {
                const size_t l = strlen(line);
                line[l] = '\n';
                if (append_line(fd, line, l + 1) != 0)
                    failures = 1;
            } else {
                if (append_line(fd, wk->buffer, wk->length) != 0)
                    failures = 1;
                json_error_t e;
                json_t *j = json_loadb(wk->buffer, wk->length, 0, &e);
                json_t *s = j ? json_object_get(j, "status") : NULL;
                snprintf(line, sizeof line, "%s", json_is_string(s) ? json_string_value(s) : "?");
                json_decref(j);
            }
            ++finished;
            const double elapsed = now_s() - started;
            const double eta = elapsed / (double)finished * (double)(todo_count - finished);
            const char *result = outcome ? outcome : line;
            if (tty) {
                /* a terminal: one bar redrawn in place; anything but ok keeps its own line */
                if (strcmp(result, "ok") != 0)
                    fprintf(stderr, "\r\033[K%s: %s\n", c->id, result);
                char bar[41];
                const size_t filled = finished * 40 / (todo_count ? todo_count : 1);
                for (size_t b = 0; b < 40; ++b)
                    bar[b] = b < filled ? '#' : '.';
                bar[40] = '\0';
                fprintf(stderr, "\r\033[K[%s] %zu/%zu  ETA %.0f s%s", bar, finished, todo_count, eta,
                        finished == todo_count ? "\n" : "");
            } else {
                fprintf(stderr, "[%zu/%zu] %s: %s (%.1f s; ETA %.0f s)\n", finished, todo_count, c->id, result,
                        now_s() - wk->start, eta);
            }
            close(wk->fd);
            free(wk->buffer);
            *wk = (worker){0, -1, 0, 0, NULL, 0, 0};
        }
    }
    close(fd);
    free(running);
    free(todo);
    sb_suite_free(&suite);
    sb_host_close(&host);
    if (failures)
        return sb_cli_fail("%s: writing results failed", out_path);
    return SB_EXIT_OK;
}
