/* Where the command finds its files: relative to its own executable
 * (install_layout.h). */
#define _POSIX_C_SOURCE 200809L
#include "install_layout.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

const char *sb_layout_path(const char *relative, char *buf, size_t size)
{
    char exe[PATH_MAX];
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) { /* no /proc: relative to the working directory */
        snprintf(buf, size, "%s", relative);
        return buf;
    }
    exe[n] = '\0';
    /* .../bin/stepbench -> ... (the tree's root), so messages name plain paths */
    for (int up = 0; up < 2; ++up) {
        char *slash = strrchr(exe, '/');
        if (slash)
            *slash = '\0';
    }
    snprintf(buf, size, "%s/%s", exe, relative);
    return buf;
}

const char *sb_layout_path_or_env(const char *name, const char *relative, char *buf, size_t size)
{
    const char *env = getenv(name);
    if (env && *env) {
        snprintf(buf, size, "%s", env);
        return buf;
    }
    return sb_layout_path(relative, buf, size);
}
