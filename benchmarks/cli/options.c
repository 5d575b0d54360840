/* The table-driven argument parser of the stepbench subcommands (options.h). */
#define _POSIX_C_SOURCE 200809L
#include "options.h"

#include <stdarg.h>
#include <string.h>

#include "stepbench/text_number.h"

/* Usage lines wrap here; help texts are written for 80 columns. */
#define LINE_WIDTH 79
/* Option labels wider than this put their help on the next line. */
#define LABEL_WIDTH_MAX 18

int sb_cli_usage(const char *command, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "stepbench %s: ", command);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, " (see stepbench %s --help)\n", command);
    va_end(ap);
    return SB_EXIT_USAGE;
}

static int is_operand(const sb_cli_opt *o) { return (o->flags & SB_CLI_OPERAND) != 0; }

static const sb_cli_opt *find_option(const sb_cli_command *c, const char *arg)
{
    for (const sb_cli_opt *o = c->opts; o->name; ++o)
        if (!is_operand(o) && (strcmp(arg, o->name) == 0 || (o->alias && strcmp(arg, o->alias) == 0)))
            return o;
    return NULL;
}

/* Stores `value` as row `o` says; `typed` is the spelling the user gave
 * (for messages). 0, or the exit status after the refusal is printed. */
static int take_value(const sb_cli_command *c, const sb_cli_opt *o, const char *typed, const char *value)
{
    char expected[160] = "", message[512] = "";
    int bad = 0;
    switch (o->kind) {
    case SB_CLI_FLAG:
        *(int *)o->dest = 1;
        return 0;
    case SB_CLI_STRING:
        *(const char **)o->dest = value;
        return 0;
    case SB_CLI_POSITIVE:
        bad = sb_text_to_number(value, 1, (double *)o->dest) != 0;
        snprintf(expected, sizeof expected, "a finite number > 0");
        break;
    case SB_CLI_NUMBER:
        bad = sb_text_to_number(value, 0, (double *)o->dest) != 0;
        snprintf(expected, sizeof expected, "a finite number");
        break;
    case SB_CLI_INTEGER:
        bad = sb_text_to_integer(value, o->min, o->max, (long long *)o->dest) != 0;
        snprintf(expected, sizeof expected, "an integer in [%lld, %lld]", o->min, o->max);
        break;
    case SB_CLI_LIST: {
        sb_cli_list *list = o->dest;
        const size_t most = o->max > 0 && o->max < SB_CLI_LIST_MAX ? (size_t)o->max : SB_CLI_LIST_MAX;
        if (list->count == most)
            return sb_cli_usage(c->name, "at most %zu %s", most, o->name);
        list->items[list->count++] = value;
        return 0;
    }
    case SB_CLI_CUSTOM:
        bad = o->parse(value, o->dest, message, sizeof message) != 0;
        break;
    }
    if (!bad)
        return 0;
    if (message[0])
        return sb_cli_usage(c->name, "%s", message);
    return sb_cli_usage(c->name, "%s: expected %s, got \"%s\"", typed, o->expected ? o->expected : expected, value);
}

int sb_cli_parse(const sb_cli_command *c, int argc, char **argv)
{
    size_t count = 0;
    for (const sb_cli_opt *o = c->opts; o->name; ++o)
        ++count;
    unsigned char seen[64] = {0}; /* rows given at least once */
    if (count > sizeof seen)
        return sb_cli_usage(c->name, "internal error: too many options");
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            sb_cli_print_help(c, stdout);
            return SB_EXIT_OK;
        }
        const sb_cli_opt *o = NULL;
        if (a[0] == '-' && a[1] != '\0') {
            o = find_option(c, a);
            if (!o)
                return sb_cli_usage(c->name, "unknown option %s", a);
        } else {
            /* the first operand row not yet filled (a list keeps taking) */
            for (const sb_cli_opt *r = c->opts; r->name && !o; ++r)
                if (is_operand(r) && (!seen[r - c->opts] || r->kind == SB_CLI_LIST))
                    o = r;
            if (!o)
                return sb_cli_usage(c->name, "unexpected argument \"%s\"", a);
        }
        const char *value = a;
        if (!is_operand(o) && o->kind != SB_CLI_FLAG) {
            if (i + 1 >= argc)
                return sb_cli_usage(c->name, "%s needs a value", a);
            value = argv[++i];
        }
        const int rc = take_value(c, o, a, value);
        if (rc != 0)
            return rc;
        seen[o - c->opts] = 1;
    }
    /* required operands first, then required options, each in table order */
    for (int pass = 0; pass < 2; ++pass) {
        for (const sb_cli_opt *o = c->opts; o->name; ++o) {
            if (is_operand(o) != (pass == 0) || !(o->flags & SB_CLI_REQUIRED) || seen[o - c->opts])
                continue;
            if (o->missing)
                return sb_cli_usage(c->name, "%s", o->missing);
            return sb_cli_usage(c->name, "missing %s", o->name);
        }
    }
    return SB_CLI_RUN;
}

/* "--dt H", "-o, --out DIR", "SCENE" */
static void label(const sb_cli_opt *o, int for_usage, char *out, size_t size)
{
    const char *name = for_usage && o->alias && strlen(o->alias) < strlen(o->name) ? o->alias : o->name;
    if (for_usage || !o->alias)
        snprintf(out, size, "%s%s%s", name, o->value ? " " : "", o->value ? o->value : "");
    else
        snprintf(out, size, "%s, %s%s%s", o->alias, o->name, o->value ? " " : "", o->value ? o->value : "");
}

static void print_usage(const sb_cli_command *c, FILE *out)
{
    char head[96];
    snprintf(head, sizeof head, "usage: stepbench %s", c->name);
    fputs(head, out);
    size_t column = strlen(head);
    const size_t indent = column + 1;
    for (const sb_cli_opt *o = c->opts; o->name; ++o) {
        char text[160], word[200];
        label(o, 1, text, sizeof text);
        const int optional = !(o->flags & SB_CLI_REQUIRED);
        snprintf(word, sizeof word, "%s%s%s%s", optional ? "[" : "", text, optional ? "]" : "",
                 o->kind == SB_CLI_LIST || (o->flags & SB_CLI_REPEATS) ? "..." : "");
        if (column + 1 + strlen(word) > LINE_WIDTH) {
            fprintf(out, "\n%*s", (int)indent - 1, "");
            column = indent - 1;
        }
        fprintf(out, " %s", word);
        column += 1 + strlen(word);
    }
    fputc('\n', out);
}

void sb_cli_print_help(const sb_cli_command *c, FILE *out)
{
    print_usage(c, out);
    if (c->about)
        fprintf(out, "\n%s", c->about);
    size_t width = 0;
    int listed = 0;
    for (const sb_cli_opt *o = c->opts; o->name; ++o) {
        char text[160];
        label(o, 0, text, sizeof text);
        if (o->help && strlen(text) <= LABEL_WIDTH_MAX && strlen(text) > width)
            width = strlen(text);
        listed |= o->help != NULL;
    }
    if (listed)
        fputc('\n', out);
    for (const sb_cli_opt *o = c->opts; o->name; ++o) {
        if (!o->help)
            continue;
        char text[160];
        label(o, 0, text, sizeof text);
        fprintf(out, "  %s", text);
        if (strlen(text) > width)
            fprintf(out, "\n%*s", (int)width + 2, "");
        else
            fprintf(out, "%*s", (int)(width - strlen(text)), "");
        /* the help, its continuation lines indented to the same column */
        for (const char *h = o->help; *h;) {
            const size_t n = strcspn(h, "\n");
            fprintf(out, "  %.*s\n", (int)n, h);
            h += n;
            if (*h == '\n' && *++h)
                fprintf(out, "%*s", (int)width + 2, "");
        }
    }
    if (c->notes)
        fprintf(out, "\n%s", c->notes);
}

int sb_cli_parse_method_option(const char *value, void *dest, char *message, size_t message_size)
{
    sb_cli_method_options *m = dest;
    const char *eq = strchr(value, '=');
    const size_t name_length = eq ? (size_t)(eq - value) : 0;
    if (!eq || name_length == 0 || name_length >= sizeof m->names[0])
        return -1; /* the row's "expected NAME=VALUE" */
    if (m->count == SB_CLI_METHOD_OPTIONS_MAX) {
        snprintf(message, message_size, "at most %d --option", SB_CLI_METHOD_OPTIONS_MAX);
        return -1;
    }
    memcpy(m->names[m->count], value, name_length);
    m->names[m->count][name_length] = '\0';
    m->items[m->count] = (sb_option){m->names[m->count], eq + 1};
    ++m->count;
    return 0;
}
