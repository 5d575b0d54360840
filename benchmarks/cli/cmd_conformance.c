/* stepbench conformance PLUGIN — checks a plugin against its own
 * descriptor (conformance.h) and prints a line per check. Two checks need
 * this command's help: everything the plugin does runs with stdout
 * captured (a plugin must write nothing there: results go to stdout), and
 * destroy's leak check reruns the plugin's life cycle in a child under
 * valgrind. */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "conformance.h"
#include "json_writer.h"

#if defined(__SANITIZE_ADDRESS__)
#define SB_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SB_UNDER_ASAN 1
#endif
#endif

/* The engine PLUGIN names: a file (a '/' or ".so" in it), or an engine of
 * the plugin directory. NULL after printing why. */
static const sb_loaded_engine *load_plugin(const char *plugin, const sb_cli_plugins *plugins, sb_host *host)
{
    const size_t len = strlen(plugin);
    if (strchr(plugin, '/') || (len > 3 && strcmp(plugin + len - 3, ".so") == 0)) {
        if (access(plugin, R_OK) != 0) {
            sb_cli_fail("%s: no such plugin file", plugin);
            return NULL;
        }
        sb_host_load_file(host, plugin);
        if (!host->engines[host->count - 1].ok) {
            sb_cli_fail("%s", host->engines[host->count - 1].error);
            return NULL;
        }
        return &host->engines[host->count - 1];
    }
    sb_cli_load_plugins(plugins, host);
    return sb_cli_engine(host, plugin);
}

/* Reruns this command with --lifecycle under valgrind; one line. */
static void check_leaks(const sb_loaded_engine *le, const char *valgrind_mode, const char *method,
                        sb_conformance *c)
{
#ifdef SB_UNDER_ASAN
    (void)le, (void)valgrind_mode, (void)method;
    sb_conformance_add(c, "destroy frees", "", SB_CHECK_SKIP,
                       "this stepbench is built with AddressSanitizer, whose leak check runs at exit instead");
    return;
#else
    if (strcmp(valgrind_mode, "off") == 0) {
        sb_conformance_add(c, "destroy frees", "", SB_CHECK_SKIP, "--valgrind off");
        return;
    }
    if (system("command -v valgrind >/dev/null 2>&1") != 0) {
        sb_conformance_add(c, "destroy frees", "", strcmp(valgrind_mode, "on") == 0 ? SB_CHECK_FAIL : SB_CHECK_SKIP,
                           "valgrind not found (setup.sh installs it)");
        return;
    }
    char exe[PATH_MAX] = "", log[] = "/tmp/stepbench_conformance_XXXXXX";
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    const int fd = mkstemp(log);
    if (n <= 0 || fd < 0) {
        sb_conformance_add(c, "destroy frees", "", SB_CHECK_FAIL, "cannot start valgrind: no executable or log");
        if (fd >= 0)
            close(fd), unlink(log);
        return;
    }
    close(fd);
    exe[n] = '\0';
    char log_option[64];
    snprintf(log_option, sizeof log_option, "--log-file=%s", log);
    const pid_t pid = fork();
    if (pid == 0) {
        const int devnull = open("/dev/null", O_WRONLY);
        if (devnull >= 0)
            dup2(devnull, 1), dup2(devnull, 2);
        const char *argv[] = {"valgrind", "--leak-check=full", "--errors-for-leak-kinds=definite",
                              "--show-leak-kinds=definite", "--error-exitcode=99", log_option, exe, "conformance",
                              le->path, "--lifecycle", method ? "--method" : NULL, method, NULL};
        execvp("valgrind", (char **)argv);
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    long long lost = -1, blocks = 0, errors = -1;
    FILE *f = fopen(log, "r");
    char line[512];
    while (f && fgets(line, sizeof line, f)) {
        const char *p;
        if ((p = strstr(line, "definitely lost: ")))
            sscanf(p, "definitely lost: %lld bytes in %lld blocks", &lost, &blocks);
        if ((p = strstr(line, "ERROR SUMMARY: ")))
            sscanf(p, "ERROR SUMMARY: %lld errors", &errors);
        if (strstr(line, "All heap blocks were freed"))
            lost = 0;
    }
    if (f)
        fclose(f);
    unlink(log);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (code == 0 && errors == 0)
        sb_conformance_add(c, "destroy frees", "", SB_CHECK_PASS,
                           "under valgrind: %lld bytes definitely lost, 0 errors (every method created, stepped and "
                           "destroyed twice, every pair method run)",
                           lost < 0 ? 0 : lost);
    else
        sb_conformance_add(c, "destroy frees", "", SB_CHECK_FAIL,
                           "under valgrind: exit %d, %lld bytes in %lld blocks definitely lost, %lld errors", code,
                           lost, blocks, errors);
#endif
}

static void print_table(FILE *out, const sb_loaded_engine *le, const sb_conformance *c, const int counts[4])
{
    const sb_engine *e = &le->engine;
    fprintf(out, "stepbench conformance: %s %s (%s), %s\n\n", e->name, e->version, le->path,
            e->precision == SB_PRECISION_FLOAT ? "float" : "double");
    size_t check_width = 5, method_width = 6;
    for (size_t i = 0; i < c->count; ++i) {
        check_width = strlen(c->lines[i].check) > check_width ? strlen(c->lines[i].check) : check_width;
        method_width = strlen(c->lines[i].method) > method_width ? strlen(c->lines[i].method) : method_width;
    }
    fprintf(out, "%-6s %-*s %-*s %s\n", "result", (int)check_width, "check", (int)method_width, "method", "measured");
    for (size_t i = 0; i < c->count; ++i)
        fprintf(out, "%-6s %-*s %-*s %s\n", sb_check_result_name(c->lines[i].result), (int)check_width,
                c->lines[i].check, (int)method_width, c->lines[i].method[0] ? c->lines[i].method : "-",
                c->lines[i].figure);
    fprintf(out, "\n%zu checks: %d passed, %d failed, %d noted, %d skipped\n", c->count, counts[SB_CHECK_PASS],
            counts[SB_CHECK_FAIL], counts[SB_CHECK_NOTE], counts[SB_CHECK_SKIP]);
}

static void print_json(FILE *out, const sb_loaded_engine *le, const sb_conformance *c, const int counts[4])
{
    sb_json j;
    sb_json_begin(&j, out);
    sb_json_object(&j);
    sb_json_key(&j, "engine");
    sb_json_string(&j, le->engine.name);
    sb_json_key(&j, "version");
    sb_json_string(&j, le->engine.version);
    sb_json_key(&j, "path");
    sb_json_string(&j, le->path);
    sb_json_key(&j, "failed");
    sb_json_integer(&j, counts[SB_CHECK_FAIL]);
    sb_json_key(&j, "checks");
    sb_json_array(&j);
    for (size_t i = 0; i < c->count; ++i) {
        sb_json_object(&j);
        sb_json_key(&j, "check");
        sb_json_string(&j, c->lines[i].check);
        sb_json_key(&j, "method");
        sb_json_string(&j, c->lines[i].method);
        sb_json_key(&j, "result");
        sb_json_string(&j, sb_check_result_name(c->lines[i].result));
        sb_json_key(&j, "measured");
        sb_json_string(&j, c->lines[i].figure);
        sb_json_end_object(&j);
    }
    sb_json_end_array(&j);
    sb_json_end_object(&j);
    fputc('\n', out);
}

static int parse_valgrind(const char *value, void *dest, char *message, size_t message_size)
{
    (void)message, (void)message_size;
    if (strcmp(value, "auto") != 0 && strcmp(value, "on") != 0 && strcmp(value, "off") != 0)
        return -1;
    *(const char **)dest = value;
    return 0;
}

int sb_cmd_conformance(int argc, char **argv)
{
    const char *plugin = NULL, *method = NULL, *valgrind = "auto";
    long long levels = 14;
    int json = 0, lifecycle = 0;
    sb_cli_plugins plugins = {0};
    const sb_cli_opt opts[] = {
        {.name = "PLUGIN", .kind = SB_CLI_STRING, .dest = &plugin, .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED},
        {.name = "--method", .kind = SB_CLI_STRING, .dest = &method, .value = "M",
         .help = "check this method alone (default: every method)"},
        {.name = "--levels", .kind = SB_CLI_INTEGER, .dest = &levels, .value = "N", .min = 5, .max = 20,
         .help = "dt levels of each order sweep, from duration/50 halving\n(default 14, as the convergence suite)"},
        {.name = "--valgrind", .kind = SB_CLI_CUSTOM, .dest = &valgrind, .value = "auto|on|off",
         .parse = parse_valgrind, .expected = "auto, on or off",
         .help = "the leak check under valgrind: auto (when installed), on, off"},
        {.name = "--json", .kind = SB_CLI_FLAG, .dest = &json, .help = "the lines as one JSON object"},
        {.name = "--lifecycle", .kind = SB_CLI_FLAG, .dest = &lifecycle,
         .help = "only create, step and destroy every method twice (what\nthe leak check runs under valgrind)"},
        SB_CLI_PLUGIN_OPTIONS(&plugins),
        {0}};
    const sb_cli_command command = {
        "conformance",
        "Checks a plugin (a file, or an engine of the plugin directory) against\n"
        "what its descriptor declares, and prints a line per check with what it\n"
        "measured: the descriptor; unknown methods and options refused; for each\n"
        "method, probe scenes needing what it lacks refused with SB_ERR_UNSUPPORTED,\n"
        "those it claims created and stepped, its declared order against the one\n"
        "fitted on each shipped closed-form scene it can express, read_state's\n"
        "sizes, and two runs bit-identical (noted, not failed, when not); the\n"
        "declared precision against the initial state read back; each pair\n"
        "method against brute force; nothing written to stdout; and destroy\n"
        "leaving nothing behind, under valgrind.\n",
        opts,
        "Exits 1 when a check fails. Every shipped adapter passes (CTest runs it).\n"};
    const int parsed = sb_cli_parse(&command, argc, argv);
    if (parsed != SB_CLI_RUN)
        return parsed;

    /* Everything the plugin does, loading included, with stdout captured. */
    fflush(stdout);
    const int real_stdout = dup(1);
    FILE *capture = tmpfile();
    if (real_stdout < 0 || !capture)
        return sb_cli_fail("cannot capture stdout for the silence check");
    dup2(fileno(capture), 1);
    sb_host host = {0};
    const sb_loaded_engine *le = load_plugin(plugin, &plugins, &host);
    sb_conformance c = {0};
    if (le && method && !sb_engine_find_method(&le->engine, method)) {
        sb_cli_fail("engine %s has no method \"%s\"", le->engine.name, method);
        le = NULL;
    }
    if (le && lifecycle) {
        sb_conformance_lifecycle(&le->engine);
    } else if (le) {
        const sb_conformance_options o = {.scenes_dir = sb_cli_scenes_dir(), .method = method,
                                          .levels = (size_t)levels};
        sb_conformance_run(&le->engine, &o, &c);
    }
    fflush(stdout);
    dup2(real_stdout, 1);
    close(real_stdout);
    const long written = ftell(capture);
    char head[81] = "";
    rewind(capture);
    const size_t got = fread(head, 1, sizeof head - 1, capture);
    head[got] = '\0';
    head[strcspn(head, "\n")] = '\0';
    fclose(capture);
    if (!le || lifecycle) {
        sb_host_close(&host);
        return le ? SB_EXIT_OK : SB_EXIT_FAIL;
    }
    if (written > 0)
        sb_conformance_add(&c, "silent on stdout", "", SB_CHECK_FAIL, "%ld bytes written to stdout, first: \"%s\"",
                           written, head);
    else
        sb_conformance_add(&c, "silent on stdout", "", SB_CHECK_PASS, "0 bytes written to stdout");
    check_leaks(le, valgrind, method, &c);

    int counts[4] = {0};
    for (size_t i = 0; i < c.count; ++i)
        counts[c.lines[i].result]++;
    if (json)
        print_json(stdout, le, &c, counts);
    else
        print_table(stdout, le, &c, counts);
    sb_conformance_free(&c);
    sb_host_close(&host);
    return counts[SB_CHECK_FAIL] ? SB_EXIT_FAIL : SB_EXIT_OK;
}
