/* stepbench compare OLD.jsonl NEW.jsonl (or --ab AB.jsonl, the two builds
 * of one A/B run) — what changed between two runs of a suite: time ratios
 * with intervals, status and error changes, and exit statuses a CI job
 * gates on (compare.h does the comparing). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "atomic_file.h"
#include "cli.h"
#include "compare.h"
#include "json_writer.h"
#include "stepbench/text_number.h"

/* --fail-on-slower R: a ratio >= 1 */
static int parse_ratio(const char *value, void *dest, char *message, size_t message_size)
{
    (void)message, (void)message_size;
    double r;
    if (sb_text_to_number(value, 1, &r) != 0 || !(r >= 1.0) || !isfinite(r))
        return -1;
    *(double *)dest = r;
    return 0;
}

/* --level P: a confidence strictly between 0 and 1 */
static int parse_level(const char *value, void *dest, char *message, size_t message_size)
{
    (void)message, (void)message_size;
    double p;
    if (sb_text_to_number(value, 1, &p) != 0 || !(p > 0.0 && p < 1.0))
        return -1;
    *(double *)dest = p;
    return 0;
}

static const char *verdict_name(sb_time_verdict v)
{
    switch (v) {
    case SB_TIME_SLOWER: return "slower";
    case SB_TIME_FASTER: return "faster";
    case SB_TIME_NO_VERDICT: return "too few repeats";
    default: return "same";
    }
}

/* A case id in a Markdown table: its | escaped. */
static void md_cell(FILE *out, const char *text)
{
    for (const char *p = text ? text : ""; *p; ++p) {
        if (*p == '|')
            fputc('\\', out);
        fputc(*p, out);
    }
}

/* A string field of a record, or `otherwise` when it is missing. */
static const char *text_field(json_t *record, const char *key, const char *otherwise)
{
    const char *text = json_string_value(json_object_get(record, key));
    return text ? text : otherwise;
}

static void machine_line(FILE *out, const char *label, const sb_results *r)
{
    if (!r->machine_count) {
        fprintf(out, "- %s: no machine record\n", label);
        return;
    }
    json_t *m = r->machines[0];
    const char *commit = text_field(m, "commit", "");
    fprintf(out, "- %s: suite %s, commit %.12s, %s, %s, %lld cores\n", label, text_field(m, "suite", "?"),
            *commit ? commit : "unknown", text_field(m, "date", "?"), text_field(m, "cpu", "?"),
            (long long)json_integer_value(json_object_get(m, "cores")));
}

static void write_markdown(FILE *out, const sb_comparison *c, const sb_results *old_results,
                           const sb_results *new_results, const char *old_path, const char *new_path)
{
    fprintf(out, "# stepbench compare: %s → %s\n\n", old_path, new_path);
    machine_line(out, "OLD", old_results);
    machine_line(out, "NEW", new_results);
    if (c->machine_differences[0])
        fprintf(out, "\n**Warning: the two runs come from different machines or set-ups** — %s. Times are "
                     "compared anyway; a ratio then measures the machines as much as the code.\n",
                c->machine_differences);
    fprintf(out, "\n**Summary:** %zu cases timed in both, geometric-mean time ratio (new/old) ", c->timed);
    if (c->timed)
        fprintf(out, "%.3f", c->geomean_ratio);
    else
        fprintf(out, "—");
    fprintf(out, "; %zu slower and %zu faster beyond their interval; %zu status changes; %zu error changes; "
                 "%zu cases only in OLD, %zu only in NEW.\n\n",
            c->slower, c->faster, c->status_changes, c->error_changes, c->only_old, c->only_new);
    if (c->paired)
        fprintf(out, "Ratio (A/B, one run): repeat i of a case and of its twin ran side by side in one round, so "
                     "each pair's new/old ratio has that round's drift of the machine divided out; the ratio is "
                     "the median of the paired ratios, the interval the sign-test interval of their order "
                     "statistics, aiming at %.0f %% (fewer pairs give less: 5 pairs 93.8 %%, its level is given "
                     "when short); *slower* or *faster* when the whole interval lies beyond 1 and its level is "
                     "at least %.0f %% (3 pairs, 75 %%, are too few: run A/B with --repeats 5 or more).\n",
                100.0 * c->level, 100.0 * SB_VERDICT_CONFIDENCE);
    else
        fprintf(out, "Ratio: the median of all new/old ratios of the two cases' repeats (Hodges–Lehmann); interval: "
                     "the distribution-free Mann–Whitney interval on the same ratios, aiming at %.0f %% (fewer "
                     "repeats give less: 3 against 3 at most 90 %%, its level is given when short); *slower* or "
                     "*faster* when the whole interval lies beyond 1 and its level is at least %.0f %% (1 repeat "
                     "against any number, or 2 against 2, is too few).\n",
                100.0 * c->level, 100.0 * SB_VERDICT_CONFIDENCE);
    if (c->timed) {
        fprintf(out, "\n## Time\n\n| case | old (ms) | new (ms) | ratio | interval | |\n|---|---|---|---|---|---|\n");
        for (size_t k = 0; k < c->count; ++k) {
            const sb_compared_case *cc = &c->cases[k];
            if (!cc->timed)
                continue;
            fputs("| ", out);
            md_cell(out, cc->id);
            fprintf(out, " | %.4g | %.4g | %.3f | ", cc->old_ns / 1e6, cc->new_ns / 1e6, cc->ratio.estimate);
            if (cc->ratio.confidence <= 0.0)
                fprintf(out, "— | too few repeats (%zu and %zu) |\n", cc->old_repeats, cc->new_repeats);
            else if (cc->verdict == SB_TIME_NO_VERDICT)
                fprintf(out, "%.3f–%.3f (%.0f %%) | too few repeats (%zu and %zu) |\n", cc->ratio.low,
                        cc->ratio.high, 100.0 * cc->ratio.confidence, cc->old_repeats, cc->new_repeats);
            else if (cc->ratio.confidence < c->level - 1e-9)
                fprintf(out, "%.3f–%.3f (%.0f %%) | %s |\n", cc->ratio.low, cc->ratio.high,
                        100.0 * cc->ratio.confidence, cc->verdict == SB_TIME_SAME ? "" : verdict_name(cc->verdict));
            else
                fprintf(out, "%.3f–%.3f | %s |\n", cc->ratio.low, cc->ratio.high,
                        cc->verdict == SB_TIME_SAME ? "" : verdict_name(cc->verdict));
        }
    }
    for (int part = 0; part < 2; ++part) {
        const size_t changes = part ? c->error_changes : c->status_changes;
        fprintf(out, "\n## %s\n\n", part ? "Error changes" : "Status changes");
        if (!changes) {
            fprintf(out, "None.\n");
            continue;
        }
        fprintf(out, "| case | change |\n|---|---|\n");
        for (size_t k = 0; k < c->count; ++k) {
            const char *text = part ? c->cases[k].error_change : c->cases[k].status_change;
            if (!text[0])
                continue;
            fputs("| ", out);
            md_cell(out, c->cases[k].id);
            fputs(" | ", out);
            md_cell(out, text);
            fputs(" |\n", out);
        }
    }
}

static void json_number_or_null(sb_json *j, const char *key, double x)
{
    sb_json_key(j, key);
    if (isfinite(x))
        sb_json_number(j, x);
    else
        sb_json_null(j);
}

static void write_json(FILE *out, const sb_comparison *c)
{
    sb_json j;
    sb_json_begin(&j, out);
    sb_json_object(&j);
    sb_json_key(&j, "machine_differences");
    sb_json_string(&j, c->machine_differences);
    sb_json_key(&j, "level");
    sb_json_number(&j, c->level);
    sb_json_key(&j, "paired");
    sb_json_bool(&j, c->paired);
    sb_json_key(&j, "summary");
    sb_json_object(&j);
    sb_json_key(&j, "timed");
    sb_json_integer(&j, (long long)c->timed);
    json_number_or_null(&j, "geomean_ratio", c->geomean_ratio);
    sb_json_key(&j, "slower");
    sb_json_integer(&j, (long long)c->slower);
    sb_json_key(&j, "faster");
    sb_json_integer(&j, (long long)c->faster);
    sb_json_key(&j, "status_changes");
    sb_json_integer(&j, (long long)c->status_changes);
    sb_json_key(&j, "error_changes");
    sb_json_integer(&j, (long long)c->error_changes);
    sb_json_key(&j, "only_old");
    sb_json_integer(&j, (long long)c->only_old);
    sb_json_key(&j, "only_new");
    sb_json_integer(&j, (long long)c->only_new);
    sb_json_end_object(&j);
    sb_json_key(&j, "cases");
    sb_json_array(&j);
    for (size_t k = 0; k < c->count; ++k) {
        const sb_compared_case *cc = &c->cases[k];
        sb_json_object(&j);
        sb_json_key(&j, "case");
        sb_json_string(&j, cc->id);
        sb_json_key(&j, "kind");
        sb_json_string(&j, cc->kind);
        sb_json_key(&j, "old_status");
        cc->old_status ? sb_json_string(&j, cc->old_status) : sb_json_null(&j);
        sb_json_key(&j, "new_status");
        cc->new_status ? sb_json_string(&j, cc->new_status) : sb_json_null(&j);
        if (cc->timed) {
            sb_json_key(&j, "old_ns");
            sb_json_number(&j, cc->old_ns);
            sb_json_key(&j, "new_ns");
            sb_json_number(&j, cc->new_ns);
            sb_json_key(&j, "old_repeats");
            sb_json_integer(&j, (long long)cc->old_repeats);
            sb_json_key(&j, "new_repeats");
            sb_json_integer(&j, (long long)cc->new_repeats);
            sb_json_key(&j, "ratio");
            sb_json_number(&j, cc->ratio.estimate);
            sb_json_key(&j, "low");
            sb_json_number(&j, cc->ratio.low);
            sb_json_key(&j, "high");
            sb_json_number(&j, cc->ratio.high);
            sb_json_key(&j, "confidence");
            sb_json_number(&j, cc->ratio.confidence);
            sb_json_key(&j, "verdict");
            sb_json_string(&j, verdict_name(cc->verdict));
        }
        sb_json_key(&j, "status_change");
        sb_json_string(&j, cc->status_change);
        sb_json_key(&j, "error_change");
        sb_json_string(&j, cc->error_change);
        sb_json_end_object(&j);
    }
    sb_json_end_array(&j);
    sb_json_end_object(&j);
    fputc('\n', out);
}

int sb_cmd_compare(int argc, char **argv)
{
    const char *old_path = NULL, *new_path = NULL, *out_path = NULL;
    int as_json = 0, fail_on_status = 0, ab = 0;
    double fail_on_slower = 0.0, level = 0.0; /* 0: the default, 0.95 (0.8 with --ab) */
    const sb_cli_opt opts[] = {
        {.name = "OLD.jsonl", .kind = SB_CLI_STRING, .dest = &old_path, .flags = SB_CLI_OPERAND | SB_CLI_REQUIRED},
        {.name = "NEW.jsonl", .kind = SB_CLI_STRING, .dest = &new_path, .flags = SB_CLI_OPERAND},
        {.name = "--ab", .kind = SB_CLI_FLAG, .dest = &ab,
         .help = "one results file of an A/B run (stepbench run --baseline):\n"
                 "every case of NAME@base is OLD, its twin on NAME is NEW"},
        {.name = "--json", .kind = SB_CLI_FLAG, .dest = &as_json, .help = "JSON instead of Markdown"},
        SB_CLI_OUT_OPTION(&out_path),
        {.name = "--fail-on-slower", .kind = SB_CLI_CUSTOM, .dest = &fail_on_slower, .value = "R",
         .parse = parse_ratio, .expected = "a ratio >= 1",
         .help = "exit 3 when a case is slower beyond its interval and by\n"
                 "more than R times (1.10: 10 %)"},
        {.name = "--fail-on-status-change", .kind = SB_CLI_FLAG, .dest = &fail_on_status,
         .help = "exit 3 when a status or a stability limit changed,\n"
                 "or a case of OLD is missing from NEW"},
        {.name = "--level", .kind = SB_CLI_CUSTOM, .dest = &level, .value = "P", .parse = parse_level,
         .expected = "a confidence between 0 and 1", .help = "confidence the intervals aim at (default 0.95; 0.8\n"
                 "with --ab, where the paired ratios of 9 rounds then\n"
                 "take the 3rd from each end)"},
        {0}};
    const sb_cli_command command = {
        "compare",
        "Compares two results files of `stepbench run` case by case (matched by\n"
        "id): each timed case's time ratio new/old with a Mann–Whitney confidence\n"
        "interval from the repeats, every status change (ok -> unstable, a new\n"
        "skip, a changed stability limit, a missing case), every error change,\n"
        "and a summary with the geometric-mean time ratio. Runs on different\n"
        "machines are compared with a warning naming the fields that differ.\n"
        "With --ab the one file of an A/B run is both: the baseline build's\n"
        "cases (NAME@base) against the current build's, timed in the same run.\n",
        opts,
        "Exit status: 0; 3 when a --fail-on-* gate fails (the reason on stderr);\n"
        "1 when a file cannot be read; 2 for a bad command line.\n"};
    const int parsed = sb_cli_parse(&command, argc, argv);
    if (parsed != SB_CLI_RUN)
        return parsed;
    if (level == 0.0)
        /* A/B: pairs that share a round are tight, but a disturbed round
         * is an outlier on one side; at 80 % nine rounds' interval drops
         * the two farthest each way, and --fail-on-slower's ratio keeps
         * noise from passing the gate (benchmarks/README.md, A/B) */
        level = ab ? 0.8 : 0.95;
    if (ab && new_path)
        return sb_cli_usage("compare", "--ab takes one results file (its NAME@base cases are the old), got two");
    if (!ab && !new_path)
        return sb_cli_usage("compare", "missing NEW.jsonl");
    char err[1024];
    sb_results old_results, new_results;
    if (ab) {
        sb_results all;
        if (sb_results_load(old_path, &all, err, sizeof err) != 0)
            return sb_cli_fail("%s", err);
        const int split = sb_results_split_baseline(&all, SB_BASELINE_SUFFIX, &old_results, &new_results, err,
                                                    sizeof err);
        sb_results_free(&all);
        if (split != 0)
            return sb_cli_fail("%s: %s", old_path, err);
    } else {
        if (sb_results_load(old_path, &old_results, err, sizeof err) != 0)
            return sb_cli_fail("%s", err);
        if (sb_results_load(new_path, &new_results, err, sizeof err) != 0) {
            sb_results_free(&old_results);
            return sb_cli_fail("%s", err);
        }
    }
    /* what the Markdown names OLD and NEW by */
    char old_label[1100], new_label[1100];
    snprintf(old_label, sizeof old_label, ab ? "%s (engines NAME@base)" : "%s", old_path);
    snprintf(new_label, sizeof new_label, ab ? "%s (engines NAME)" : "%s", ab ? old_path : new_path);
    sb_comparison c;
    int status = SB_EXIT_OK;
    if (sb_compare(&old_results, &new_results, level, ab, &c) != 0) {
        status = sb_cli_fail("out of memory comparing %s and %s", old_path, new_path);
    } else {
        sb_atomic_file af = {0};
        FILE *out = stdout;
        if (out_path && sb_atomic_open(&af, out_path, err, sizeof err) != 0)
            status = sb_cli_fail("%s", err);
        else if (out_path)
            out = af.f;
        if (status == SB_EXIT_OK) {
            if (as_json)
                write_json(out, &c);
            else
                write_markdown(out, &c, &old_results, &new_results, old_label, new_label);
            if (out_path && sb_atomic_commit(&af, err, sizeof err) != 0)
                status = sb_cli_fail("%s", err);
        }
        if (status == SB_EXIT_OK && c.machine_differences[0])
            fprintf(stderr, "stepbench compare: warning: different machines or set-ups: %s\n",
                    c.machine_differences);
        size_t slower = 0;
        for (size_t k = 0; k < c.count; ++k)
            slower += c.cases[k].timed && c.cases[k].verdict == SB_TIME_SLOWER &&
                      c.cases[k].ratio.estimate > fail_on_slower;
        const int slower_gate = status == SB_EXIT_OK && fail_on_slower > 0.0 && slower;
        const int status_gate = status == SB_EXIT_OK && fail_on_status && c.status_changes;
        if (slower_gate)
            fprintf(stderr, "stepbench compare: %zu case%s slower than %.3g x, beyond the interval\n", slower,
                    slower == 1 ? "" : "s", fail_on_slower);
        if (status_gate)
            fprintf(stderr, "stepbench compare: %zu status change%s\n", c.status_changes,
                    c.status_changes == 1 ? "" : "s");
        if (slower_gate || status_gate)
            status = SB_EXIT_GATE;
        sb_comparison_free(&c);
    }
    sb_results_free(&new_results);
    sb_results_free(&old_results);
    return status;
}
