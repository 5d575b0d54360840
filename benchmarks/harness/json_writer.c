/* Streaming JSON output. */
#include "json_writer.h"

#include <math.h>

static void separate(sb_json *j)
{
    if (j->depth > 0) {
        if (!j->first[j->depth])
            fputc(',', j->out);
        j->first[j->depth] = 0;
    }
}

void sb_json_begin(sb_json *j, FILE *out)
{
    j->out = out;
    j->depth = 0;
    j->first[0] = 1;
}

static void open_scope(sb_json *j, char c)
{
    separate(j);
    fputc(c, j->out);
    if (j->depth < 31)
        j->depth++;
    j->first[j->depth] = 1;
}

void sb_json_object(sb_json *j) { open_scope(j, '{'); }
void sb_json_array(sb_json *j) { open_scope(j, '['); }

void sb_json_end_object(sb_json *j)
{
    if (j->depth > 0)
        j->depth--;
    fputc('}', j->out);
}

void sb_json_end_array(sb_json *j)
{
    if (j->depth > 0)
        j->depth--;
    fputc(']', j->out);
}

static void raw_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
        switch (*p) {
        case '"': fputs("\\\"", out); break;
        case '\\': fputs("\\\\", out); break;
        case '\n': fputs("\\n", out); break;
        case '\r': fputs("\\r", out); break;
        case '\t': fputs("\\t", out); break;
        default:
            if (*p < 0x20)
                fprintf(out, "\\u%04x", *p);
            else
                fputc(*p, out);
        }
    }
    fputc('"', out);
}

void sb_json_key(sb_json *j, const char *key)
{
    separate(j);
    raw_string(j->out, key);
    fputc(':', j->out);
    /* the value that follows is not a new element */
    j->first[j->depth] = 1;
}

void sb_json_string(sb_json *j, const char *s)
{
    separate(j);
    raw_string(j->out, s ? s : "");
}

void sb_json_number(sb_json *j, double x)
{
    separate(j);
    if (isfinite(x))
        fprintf(j->out, "%.17g", x);
    else
        fputs("null", j->out);
}

void sb_json_integer(sb_json *j, long long x)
{
    separate(j);
    fprintf(j->out, "%lld", x);
}

void sb_json_bool(sb_json *j, int b)
{
    separate(j);
    fputs(b ? "true" : "false", j->out);
}

void sb_json_null(sb_json *j)
{
    separate(j);
    fputs("null", j->out);
}

void sb_json_newline(sb_json *j)
{
    if (!j->first[j->depth]) {
        fputc(',', j->out);
        j->first[j->depth] = 1;
    }
    fputc('\n', j->out);
}
