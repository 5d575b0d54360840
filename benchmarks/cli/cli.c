/* Helpers shared by the stepbench subcommands. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include "stepbench/one_line.h"
#include "stepbench/scene_load.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sb_cli_fail(const char *fmt, ...)
{
    char msg[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    sb_one_line(msg, sizeof msg); /* file names and values may hold line breaks */
    fprintf(stderr, "stepbench: %s\n", msg);
    return SB_EXIT_FAIL;
}

void sb_cli_load_plugins(const sb_cli_plugins *p, sb_host *host)
{
    char dir[1024];
    sb_host_load_dir(host, p->plugin_dir ? p->plugin_dir : sb_host_default_dir(dir, sizeof dir));
    const char *extra = getenv("STEPBENCH_PLUGINS"); /* colon-separated extra plugin files */
    if (extra && *extra) {
        char *copy = strdup(extra), *save = NULL;
        for (char *tok = copy ? strtok_r(copy, ":", &save) : NULL; tok; tok = strtok_r(NULL, ":", &save))
            sb_host_load_file(host, tok);
        free(copy);
    }
    for (size_t i = 0; i < p->paths.count; ++i)
        sb_host_load_file(host, p->paths.items[i]);
}

const sb_loaded_engine *sb_cli_engine(const sb_host *host, const char *name)
{
    const sb_loaded_engine *e = sb_host_find(host, name);
    if (e)
        return e;
    char names[512] = "";
    for (size_t i = 0; i < host->count; ++i) {
        if (!host->engines[i].ok)
            continue;
        if (names[0])
            strncat(names, ", ", sizeof names - strlen(names) - 1);
        strncat(names, host->engines[i].engine.name, sizeof names - strlen(names) - 1);
    }
    /* A broken plugin of that name explains itself. */
    for (size_t i = 0; i < host->count; ++i) {
        const char *base = strrchr(host->engines[i].path, '/');
        base = base ? base + 1 : host->engines[i].path;
        if (!host->engines[i].ok && strstr(base, name)) {
            sb_cli_fail("no engine \"%s\": %s", name, host->engines[i].error);
            return NULL;
        }
    }
    sb_cli_fail("no engine \"%s\" (available: %s)", name, names[0] ? names : "none");
    return NULL;
}

int sb_cli_start(const sb_cli_command *command, int argc, char **argv, const char *const *scene_path,
                 const sb_cli_plugins *plugins, const char *const *engine_name, sb_cli_session *s)
{
    const int parsed = sb_cli_parse(command, argc, argv);
    if (parsed != SB_CLI_RUN)
        return parsed;
    char err[1024];
    if (sb_scene_load(*scene_path, &s->scene, err, sizeof err) != 0)
        return sb_cli_fail("%s", err);
    memset(&s->host, 0, sizeof s->host);
    sb_cli_load_plugins(plugins, &s->host);
    s->engine = sb_cli_engine(&s->host, *engine_name);
    if (s->engine)
        return SB_CLI_RUN;
    sb_cli_close(s);
    return SB_EXIT_FAIL;
}

void sb_cli_close(sb_cli_session *s)
{
    sb_host_close(&s->host);
    sb_scene_free(&s->scene);
}

const char *sb_cli_scenes_dir(void)
{
    static char dir[1024];
    return sb_layout_path_or_env("STEPBENCH_SCENES_DIR", "share/stepbench/scenes", dir, sizeof dir);
}
