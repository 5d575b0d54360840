/* stepbench — numbers read from text (command lines, method options): the
 * whole string must be the number, or it is refused. */
#ifndef STEPBENCH_TEXT_NUMBER_H
#define STEPBENCH_TEXT_NUMBER_H

#ifdef __cplusplus
extern "C" {
#endif

/// The whole of `text` as a finite number, > 0 when `positive`; 0 on
/// success, -1 (and *out untouched) for anything else: "", "1x", "nan",
/// "inf", an overflow or underflow.
int sb_text_to_number(const char *text, int positive, double *out);

/// The whole of `text` as a decimal integer in [lo, hi]; 0 on success, -1
/// (and *out untouched) otherwise.
int sb_text_to_integer(const char *text, long long lo, long long hi, long long *out);

#ifdef __cplusplus
}
#endif

#endif
