/* The machine record: the first line of a results file, saying where and
 * with what the numbers were measured. */
#define _POSIX_C_SOURCE 200809L
#include "case_run.h"

#include <stdio.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

#include "json_writer.h"

void sb_write_machine_record(FILE *out, const sb_host *host, const char *suite, const char *commit, int jobs)
{
    char cpu[256] = "unknown", line[512];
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
