/* Temporary-file-and-rename output. */
#define _POSIX_C_SOURCE 200809L
#include "atomic_file.h"

#include <jansson.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int sb_atomic_open(sb_atomic_file *af, const char *path, char *err, size_t err_size)
{
    memset(af, 0, sizeof *af);
    snprintf(af->final_path, sizeof af->final_path, "%s", path);
    snprintf(af->temp_path, sizeof af->temp_path, "%s.tmp.XXXXXX", path);
    const int fd = mkstemp(af->temp_path);
    if (fd < 0) {
        snprintf(err, err_size, "%s: cannot create: %s", path, strerror(errno));
        return -1;
    }
    /* mkstemp makes the file 0600; give it the mode a plain fopen would. */
    const mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    af->f = fdopen(fd, "w");
    if (!af->f) {
        snprintf(err, err_size, "%s: cannot open: %s", path, strerror(errno));
        close(fd);
        unlink(af->temp_path);
        return -1;
    }
    return 0;
}

int sb_atomic_commit(sb_atomic_file *af, char *err, size_t err_size)
{
    int failed = fflush(af->f) != 0 || ferror(af->f);
    const int saved = errno;
    if (fclose(af->f) != 0)
        failed = 1;
    af->f = NULL;
    if (failed) {
        snprintf(err, err_size, "%s: write failed: %s", af->final_path, strerror(saved));
        unlink(af->temp_path);
        return -1;
    }
    if (rename(af->temp_path, af->final_path) != 0) {
        snprintf(err, err_size, "%s: cannot rename into place: %s", af->final_path, strerror(errno));
        unlink(af->temp_path);
        return -1;
    }
    return 0;
}

void sb_atomic_abort(sb_atomic_file *af)
{
    if (af->f)
        fclose(af->f);
    af->f = NULL;
    if (af->temp_path[0])
        unlink(af->temp_path);
}

int sb_atomic_write_json(const char *path, const void *json)
{
    sb_atomic_file af;
    char err[256];
    if (sb_atomic_open(&af, path, err, sizeof err) != 0)
        return -1;
    if (json_dumpf((const json_t *)json, af.f, JSON_COMPACT | JSON_REAL_PRECISION(17)) != 0) {
        sb_atomic_abort(&af);
        return -1;
    }
    return sb_atomic_commit(&af, err, sizeof err);
}

int sb_make_directories(const char *dir)
{
    char path[1024];
    if (snprintf(path, sizeof path, "%s", dir) >= (int)sizeof path)
        return -1;
    for (char *p = path + 1; *p; ++p) {
        if (*p == '/') {
            *p = '\0';
            mkdir(path, 0777); /* an existing parent is fine; a failure shows at the last one */
            *p = '/';
        }
    }
    return mkdir(path, 0777) == 0 || errno == EEXIST ? 0 : -1;
}

void *sb_json_doubles(const double *d, size_t n)
{
    json_t *a = json_array();
    for (size_t i = 0; i < n; ++i)
        json_array_append_new(a, json_real(d[i]));
    return a;
}

int sb_json_read_doubles(const void *json, double *out, size_t n)
{
    const json_t *array = json;
    if (!json_is_array(array) || json_array_size(array) != n)
        return -1;
    for (size_t i = 0; i < n; ++i) {
        const json_t *e = json_array_get(array, i);
        if (!json_is_number(e) || !isfinite(json_number_value(e)))
            return -1;
        out[i] = json_number_value(e);
    }
    return 0;
}
