/* SPDX-License-Identifier: MIT
 * sim_num.h - the numbers of a command line: plain decimal only.
 *
 * A number is what strtod reads from the characters 0-9 + - . e E alone:
 * "1.5", "-2e-3"; no white space, hex (floats included), inf, nan or
 * trailing characters. An integer is decimal ("010" is ten); with hex_ok
 * also "0x" followed by hex digits (a CAN identifier). A value out of
 * [lo, hi] is refused like a malformed one.
 *
 * On a refusal the functions return -1 and write one line to err[errlen]
 * (when err is not NULL and errlen > 0):
 *   "OPT: expected a number in [LO, HI], got 'TEXT'"
 *   "OPT: expected an integer in LO..HI, got 'TEXT'"
 * and leave *out untouched; 0 on success. NULL opt, s or out: -1.
 */
#ifndef SIM_NUM_H
#define SIM_NUM_H

#include <stddef.h>

int sim_parse_num(const char *opt, const char *s, double lo, double hi, double *out, char *err,
                  size_t errlen);
int sim_parse_int(const char *opt, const char *s, long lo, long hi, int hex_ok, long *out,
                  char *err, size_t errlen);

#endif /* SIM_NUM_H */
