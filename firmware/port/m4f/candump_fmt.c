/* SPDX-License-Identifier: MIT */
#include "candump_fmt.h"

static const char hexdig[] = "0123456789ABCDEF";

static size_t put_dec_fixed(char *p, uint32_t v, unsigned width)
{
    unsigned i;
    for (i = width; i > 0u; i--) {
        p[i - 1u] = (char)('0' + (v % 10u));
        v /= 10u;
    }
    return width;
}

size_t m4f_candump_format(char *buf, size_t cap, uint32_t sec, uint32_t usec, const char *ifname,
                          const snake_can_frame_t *frame)
{
    size_t n = 0;
    size_t k;
    unsigned i;

    if (buf == NULL || ifname == NULL || frame == NULL || cap < M4F_CANDUMP_LINE_MAX ||
        frame->id > 0x7FFu || frame->dlc > SNAKE_CAN_MAX_DLC) {
        return 0u;
    }
    for (k = 0; ifname[k] != '\0'; k++) {
        if (k >= 15u) {
            return 0u;
        }
    }
    buf[n++] = '(';
    n += put_dec_fixed(&buf[n], sec, 10u);
    buf[n++] = '.';
    n += put_dec_fixed(&buf[n], usec % 1000000u, 6u);
    buf[n++] = ')';
    buf[n++] = ' ';
    for (k = 0; ifname[k] != '\0'; k++) {
        buf[n++] = ifname[k];
    }
    buf[n++] = ' ';
    buf[n++] = hexdig[(frame->id >> 8) & 0xFu];
    buf[n++] = hexdig[(frame->id >> 4) & 0xFu];
    buf[n++] = hexdig[frame->id & 0xFu];
    buf[n++] = '#';
    for (i = 0; i < frame->dlc; i++) {
        buf[n++] = hexdig[frame->data[i] >> 4];
        buf[n++] = hexdig[frame->data[i] & 0xFu];
    }
    buf[n++] = '\n';
    buf[n] = '\0';
    return n;
}
