/* The worker pool of `stepbench run` (run_pool.h): timing sets, worker
 * processes, their results appended line by line, progress. */
#define _POSIX_C_SOURCE 200809L
#include "run_pool.h"

#include <errno.h>
#include <jansson.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "case_kind.h"
#include "case_run.h"
#include "json_writer.h"

/* A timing set to run: indices into the suite's cases. */
typedef struct timing_set {
    size_t *cases;
    size_t count;
} timing_set;

typedef struct worker {
    pid_t pid;
    int fd;
    size_t set;
    double start;
    char *buffer;
    size_t length, capacity;
} worker;

typedef struct pool {
    const sb_suite *suite;
    const sb_host *host;
    int fd;
    long long jobs, timeout;
    timing_set *sets;
    size_t set_count, set_capacity;
    size_t finished, total;
    double started;
    int tty, failures;
} pool;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int sb_append_line(int fd, const char *text, size_t length)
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

static int add_set(pool *p, const size_t *cases, size_t count)
{
    if (p->set_count == p->set_capacity) {
        const size_t capacity = p->set_capacity ? 2 * p->set_capacity : 64;
        timing_set *grown = realloc(p->sets, sizeof *grown * capacity);
        if (!grown)
            return -1;
        p->sets = grown;
        p->set_capacity = capacity;
    }
    size_t *copy = malloc(sizeof *copy * (count ? count : 1));
    if (!copy)
        return -1;
    memcpy(copy, cases, sizeof *copy * count);
    p->sets[p->set_count++] = (timing_set){copy, count};
    return 0;
}

/* Sets in the order of their first case: each case joins the set of the
 * first earlier case it is timed with (sb_case_same_timing_set). */
static int make_sets(pool *p, const size_t *todo, size_t todo_count)
{
    size_t *set_of = malloc(sizeof *set_of * (todo_count + 1)), *first = malloc(sizeof *first * (todo_count + 1));
    size_t *members = malloc(sizeof *members * (todo_count + 1)), sets = 0;
    int rc = set_of && first && members ? 0 : -1;
    for (size_t t = 0; t < todo_count && rc == 0; ++t) {
        const sb_case *c = &p->suite->cases[todo[t]];
        size_t s = sets;
        for (size_t k = 0; k < sets && s == sets; ++k)
            if (sb_case_same_timing_set(&p->suite->cases[todo[first[k]]], c))
                s = k;
        if (s == sets)
            first[sets++] = t;
        set_of[t] = s;
    }
    for (size_t s = 0; s < sets && rc == 0; ++s) {
        size_t count = 0;
        for (size_t t = first[s]; t < todo_count; ++t)
            if (set_of[t] == s)
                members[count++] = todo[t];
        rc = add_set(p, members, count);
    }
    free(set_of), free(first), free(members);
    return rc;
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
    snprintf(out, size, "%s\n", buf ? buf : "{}");
    free(buf);
}

static void progress(pool *p, const sb_case *c, const char *result, double seconds)
{
    ++p->finished;
    const double elapsed = now_s() - p->started;
    const double eta = elapsed / (double)p->finished * (double)(p->total - p->finished);
    if (p->tty) {
        /* a terminal: one bar redrawn in place; anything but ok keeps its own line */
        if (strcmp(result, "ok") != 0)
            fprintf(stderr, "\r\033[K%s: %s\n", c->id, result);
        char bar[41];
        const size_t filled = p->finished * 40 / (p->total ? p->total : 1);
        for (size_t b = 0; b < 40; ++b)
            bar[b] = b < filled ? '#' : '.';
        bar[40] = '\0';
        fprintf(stderr, "\r\033[K[%s] %zu/%zu  ETA %.0f s%s", bar, p->finished, p->total, eta,
                p->finished == p->total ? "\n" : "");
    } else {
        fprintf(stderr, "[%zu/%zu] %s: %s (%.1f s; ETA %.0f s)\n", p->finished, p->total, c->id, result, seconds,
                eta);
    }
}

/* Appends one line the worker wrote for case c when it is that case's
 * record; returns 0 then, -1 when the line is not (torn or another case's). */
static int take_line(pool *p, const sb_case *c, const char *line, size_t length, double seconds)
{
    json_error_t e;
    json_t *j = json_loadb(line, length, 0, &e);
    json_t *id = j ? json_object_get(j, "case") : NULL, *s = j ? json_object_get(j, "status") : NULL;
    if (!json_is_string(id) || strcmp(json_string_value(id), c->id) != 0) {
        json_decref(j);
        return -1;
    }
    char status[64];
    snprintf(status, sizeof status, "%s", json_is_string(s) ? json_string_value(s) : "?");
    json_decref(j);
    if (sb_append_line(p->fd, line, length) != 0)
        p->failures = 1;
    progress(p, c, status, seconds);
    return 0;
}

/* A worker has ended (or was killed): its complete lines are recorded; the
 * cases it left without a line are run again one at a time when it ran a
 * set of several (so a crash costs only the crashing case), and recorded
 * as crashed or timed out when it ran one. */
static void collect(pool *p, worker *wk, int status, int timed_out)
{
    const timing_set set = p->sets[wk->set];
    const double seconds = now_s() - wk->start;
    size_t done = 0, at = 0;
    while (done < set.count && at < wk->length) {
        const char *nl = memchr(wk->buffer + at, '\n', wk->length - at);
        if (!nl)
            break;
        const size_t length = (size_t)(nl - (wk->buffer + at)) + 1;
        if (take_line(p, &p->suite->cases[set.cases[done]], wk->buffer + at, length, seconds) != 0)
            break;
        ++done;
        at += length;
    }
    if (done == set.count)
        return;
    char why[160];
    if (timed_out)
        snprintf(why, sizeof why, "no result within %lld s; the worker was killed", p->timeout * (long long)set.count);
    else if (WIFSIGNALED(status))
        snprintf(why, sizeof why, "worker killed by signal %d (%s)", WTERMSIG(status), strsignal(WTERMSIG(status)));
    else
        snprintf(why, sizeof why, "worker ended without a result");
    if (set.count > 1) {
        fprintf(stderr, "%sstepbench: a worker timing %zu cases together ended early (%s); running the %zu left one at a time\n",
                p->tty ? "\r\033[K" : "", set.count, why, set.count - done);
        for (size_t k = done; k < set.count; ++k)
            if (add_set(p, &set.cases[k], 1) != 0)
                p->failures = 1;
        return;
    }
    const sb_case *c = &p->suite->cases[set.cases[0]];
    const char *outcome = timed_out ? "timeout" : "crashed";
    char line[2048];
    outcome_line(c, outcome, why, line, sizeof line);
    if (sb_append_line(p->fd, line, strlen(line)) != 0)
        p->failures = 1;
    progress(p, c, outcome, seconds);
}

static int start_worker(pool *p, worker *wk, size_t set_index)
{
    int pipe_fd[2];
    if (pipe(pipe_fd) != 0)
        return -1;
    const timing_set *set = &p->sets[set_index];
    const pid_t pid = fork();
    if (pid < 0) {
        close(pipe_fd[0]), close(pipe_fd[1]);
        return -1;
    }
    if (pid == 0) {
        close(pipe_fd[0]);
        FILE *o = fdopen(pipe_fd[1], "w");
        const sb_case **cases = malloc(sizeof *cases * set->count);
        for (size_t k = 0; cases && k < set->count; ++k)
            cases[k] = &p->suite->cases[set->cases[k]];
        const int rc = cases && o ? sb_run_case_set(cases, set->count, p->host, o) : -1;
        if (o)
            fclose(o);
        _exit(rc == 0 ? 0 : 1);
    }
    close(pipe_fd[1]);
    *wk = (worker){pid, pipe_fd[0], set_index, now_s(), NULL, 0, 0};
    return 0;
}

/* Reads what the worker has written; 1 at end of file. */
static int drain(worker *wk)
{
    struct pollfd pf = {wk->fd, POLLIN, 0};
    while (poll(&pf, 1, 0) > 0 && (pf.revents & (POLLIN | POLLHUP))) {
        char chunk[4096];
        const ssize_t got = read(wk->fd, chunk, sizeof chunk);
        if (got <= 0)
            return 1;
        if (wk->length + (size_t)got + 1 > wk->capacity) {
            const size_t capacity = 2 * (wk->length + (size_t)got + 1);
            char *grown = realloc(wk->buffer, capacity);
            if (!grown)
                return 1;
            wk->buffer = grown;
            wk->capacity = capacity;
        }
        memcpy(wk->buffer + wk->length, chunk, (size_t)got);
        wk->length += (size_t)got;
    }
    return 0;
}

int sb_run_pool(const sb_suite *suite, const size_t *todo, size_t todo_count, const sb_host *host, int fd,
                long long jobs, long long timeout)
{
    pool p = {suite, host, fd, jobs, timeout, NULL, 0, 0, 0, todo_count, now_s(), isatty(STDERR_FILENO), 0};
    if (make_sets(&p, todo, todo_count) != 0)
        return -1;
    worker *running = calloc((size_t)jobs, sizeof(worker));
    if (!running)
        return -1;
    size_t next = 0;
    fflush(NULL);
    while (p.finished < p.total) {
        int start_failed = 0;
        for (long long w = 0; w < jobs && next < p.set_count && !start_failed; ++w)
            if (!running[w].pid) {
                if (start_worker(&p, &running[w], next) == 0)
                    ++next;
                else
                    start_failed = 1; /* no pipe or no fork: try again once a worker is done */
            }
        struct pollfd fds[64];
        int nfds = 0;
        for (long long w = 0; w < jobs; ++w)
            if (running[w].pid)
                fds[nfds++] = (struct pollfd){running[w].fd, POLLIN, 0};
        if (nfds == 0 && (start_failed || next >= p.set_count)) {
            /* nothing running to wait for: the cases left stay unrecorded (--resume runs them) */
            if (start_failed)
                fprintf(stderr, "stepbench: cannot start a worker: %s\n", strerror(errno));
            break;
        }
        poll(fds, (nfds_t)nfds, 100);
        for (long long w = 0; w < jobs; ++w) {
            worker *wk = &running[w];
            if (!wk->pid)
                continue;
            const int eof = drain(wk);
            const long long limit = timeout * (long long)p.sets[wk->set].count;
            const int timed_out = !eof && now_s() - wk->start > (double)limit;
            if (!eof && !timed_out)
                continue;
            if (timed_out)
                kill(wk->pid, SIGKILL);
            int status = 0;
            waitpid(wk->pid, &status, 0);
            collect(&p, wk, status, timed_out);
            close(wk->fd);
            free(wk->buffer);
            *wk = (worker){0, -1, 0, 0, NULL, 0, 0};
        }
    }
    free(running);
    for (size_t s = 0; s < p.set_count; ++s)
        free(p.sets[s].cases);
    free(p.sets);
    return p.failures || p.finished < p.total ? -1 : 0;
}
