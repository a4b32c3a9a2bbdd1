/* SPDX-License-Identifier: MIT
 * candump_fmt.h - one CAN frame as a line of candump's log format (-l):
 *
 *     (0000000001.010000) can0 101#0123456789ABCDEF\n
 *
 * i.e. "(seconds.microseconds) interface ID#DATA", 3 hex digits of an
 * 11-bit ID, 2 upper-case hex digits per data byte. python-can's
 * can.LogReader reads such a file (.log) like a vcan capture.
 * Pure C, no libc formatting: used by the target port and the host twin.
 */
#ifndef SNAKE_M4F_CANDUMP_FMT_H
#define SNAKE_M4F_CANDUMP_FMT_H

#include <stddef.h>
#include <stdint.h>
#include "snake/can_port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Longest line: "(" 10 "." 6 ") " ifname(<=15) " " 3 "#" 16 "\n" NUL */
#define M4F_CANDUMP_LINE_MAX 64u

/* Format into buf (cap >= M4F_CANDUMP_LINE_MAX); returns the length without
 * the NUL, or 0 if the frame is invalid (id > 0x7FF, dlc > 8) or the
 * interface name is longer than 15 characters. */
size_t m4f_candump_format(char *buf, size_t cap, uint32_t sec, uint32_t usec, const char *ifname,
                          const snake_can_frame_t *frame);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_M4F_CANDUMP_FMT_H */
