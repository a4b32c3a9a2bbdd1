/* SPDX-License-Identifier: MIT
 * sim_num.c - plain decimal numbers (sim_num.h).
 */
#include "sim_num.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 1 if s is made of the characters of a plain decimal number only (no
 * white space, hex, inf or nan, which strtod would take). */
static int plain_decimal(const char *s, int allow_real)
{
    const char *ok = allow_real ? "0123456789+-.eE" : "0123456789+-";
    if (*s == '\0') return 0;
    for (; *s != '\0'; ++s) {
        if (strchr(ok, *s) == NULL) return 0;
    }
    return 1;
}

int sim_parse_num(const char *opt, const char *s, double lo, double hi, double *out, char *err,
                  size_t errlen)
{
    char *end;
    double v;
    if (opt == NULL || s == NULL || out == NULL) return -1;
    errno = 0;
    v = strtod(s, &end);
    if (!plain_decimal(s, 1) || end == s || *end != '\0' || errno != 0 || !isfinite(v) || v < lo ||
        v > hi) {
        if (err != NULL && errlen > 0u) {
            snprintf(err, errlen, "%s: expected a number in [%g, %g], got '%s'", opt, lo, hi, s);
        }
        return -1;
    }
    *out = v;
    return 0;
}

int sim_parse_int(const char *opt, const char *s, long lo, long hi, int hex_ok, long *out,
                  char *err, size_t errlen)
{
    char *end;
    long v;
    int hex;
    if (opt == NULL || s == NULL || out == NULL) return -1;
    hex = hex_ok && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
    errno = 0;
    v = strtol(s, &end, hex ? 16 : 10);
    if ((hex ? !isxdigit((unsigned char)s[2]) : !plain_decimal(s, 0)) || end == s || *end != '\0' ||
        errno != 0 || v < lo || v > hi) {
        if (err != NULL && errlen > 0u) {
            snprintf(err, errlen, "%s: expected an integer in %ld..%ld, got '%s'", opt, lo, hi, s);
        }
        return -1;
    }
    *out = v;
    return 0;
}
