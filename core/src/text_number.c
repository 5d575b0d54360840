/* Numbers read from text (text_number.h). */
#include "stepbench/text_number.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>

int sb_text_to_number(const char *text, int positive, double *out)
{
    char *end = NULL;
    errno = 0;
    const double x = strtod(text, &end);
    if (!*text || *end || errno == ERANGE || !isfinite(x) || (positive && !(x > 0.0)))
        return -1;
    *out = x;
    return 0;
}

int sb_text_to_integer(const char *text, long long lo, long long hi, long long *out)
{
    char *end = NULL;
    errno = 0;
    const long long x = strtoll(text, &end, 10);
    if (!*text || *end || errno == ERANGE || x < lo || x > hi)
        return -1;
    *out = x;
    return 0;
}
