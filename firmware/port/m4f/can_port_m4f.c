/* SPDX-License-Identifier: MIT */
#include <stddef.h>
#include "can_port_m4f.h"
#include "candump_fmt.h"
#include "semihost.h"

void m4f_can_init(m4f_can_t *c, m4f_can_sink_fn sink, void *sink_ctx, snake_can_port_t *port)
{
    c->sink = sink;
    c->sink_ctx = sink_ctx;
    c->sec = 0u;
    c->usec = 0u;
    c->sent = 0u;
    c->refused = 0u;
    if (port != NULL) {
        port->ctx = c;
        port->send = m4f_can_send;
    }
}

void m4f_can_set_time(m4f_can_t *c, uint32_t sec, uint32_t usec)
{
    c->sec = sec;
    c->usec = usec;
}

snake_status_t m4f_can_send(void *ctx, const snake_can_frame_t *frame)
{
    m4f_can_t *c = (m4f_can_t *)ctx;
    if (c == NULL) {
        return SNAKE_E_IO;
    }
    if (frame == NULL || frame->id > 0x7FFu || frame->dlc > SNAKE_CAN_MAX_DLC) {
        c->refused++;
        return SNAKE_E_IO;
    }
    if (c->sink != NULL && c->sink(c->sink_ctx, c->sec, c->usec, frame) != SNAKE_OK) {
        c->refused++;
        return SNAKE_E_IO;
    }
    c->sent++;
    return SNAKE_OK;
}

snake_status_t m4f_can_candump_sink(void *sink_ctx, uint32_t sec, uint32_t usec,
                                    const snake_can_frame_t *frame)
{
    char line[M4F_CANDUMP_LINE_MAX];
    const char *ifname = sink_ctx != NULL ? (const char *)sink_ctx : "can0";
    size_t n = m4f_candump_format(line, sizeof line, sec, usec, ifname, frame);
    if (n == 0u) {
        return SNAKE_E_IO;
    }
    m4f_sh_write(1, line, n);
    return SNAKE_OK;
}
