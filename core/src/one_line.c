/* Messages that quote input kept to one line (one_line.h). */
#include "stepbench/one_line.h"

#include <stdio.h>

void sb_one_line(char *msg, size_t size)
{
    if (size == 0)
        return;
    char out[2048];
    size_t o = 0;
    for (const unsigned char *p = (const unsigned char *)msg; *p && o + 5 < sizeof out; ++p) {
        if (*p >= 0x20 && *p != 0x7f) {
            out[o++] = (char)*p;
        } else if (*p == '\n' || *p == '\t' || *p == '\r') {
            out[o++] = '\\';
            out[o++] = *p == '\n' ? 'n' : (*p == '\t' ? 't' : 'r');
        } else {
            o += (size_t)snprintf(out + o, sizeof out - o, "\\x%02x", *p);
        }
    }
    out[o] = '\0';
    snprintf(msg, size, "%s", out);
}
