/* stepbench — a message that quotes input, kept to one line.
 *
 * Every refusal the project prints is one line (a file name, a JSON key or
 * a command-line value may hold a line break or a control character). The
 * JSON checks, the scene loader and the command all use this; it depends on
 * nothing, so each of them can include it from below.
 */
#ifndef STEPBENCH_ONE_LINE_H
#define STEPBENCH_ONE_LINE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Rewrites control characters in `msg` (in place, cut to `size`) as
/// \n, \t, \r or \xNN, so a message quoting input stays one line.
void sb_one_line(char *msg, size_t size);

#ifdef __cplusplus
}
#endif

#endif
