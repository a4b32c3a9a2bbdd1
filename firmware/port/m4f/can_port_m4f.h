/* SPDX-License-Identifier: MIT
 * can_port_m4f.h - the target's CAN port: snake_can_port_t (can_port.h) for
 * the Cortex-M4F.
 *
 * On a board, send() would put the frame in a bxCAN/FDCAN/MCAN transmit
 * mailbox or a driver's software queue. The MPS2 AN386 that QEMU models has
 * no CAN controller, so this port hands each accepted frame, stamped with
 * the port's clock, to a sink: m4f_can_candump_sink() prints it as a
 * candump log line over semihosting, so the host checks the target's traffic
 * with the same tools as vcan captures. A NULL sink accepts and discards
 * (what the instruction-count benchmark uses).
 *
 * The port validates what a controller would refuse (ID > 0x7FF, DLC > 8)
 * and answers SNAKE_E_IO for it, as can_port.h asks of a frame that cannot
 * be queued. It never blocks and never allocates.
 */
#ifndef SNAKE_M4F_CAN_PORT_H
#define SNAKE_M4F_CAN_PORT_H

#include <stdint.h>
#include "snake/can_port.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Where accepted frames go. Returns SNAKE_OK or SNAKE_E_IO. */
typedef snake_status_t (*m4f_can_sink_fn)(void *sink_ctx, uint32_t sec, uint32_t usec,
                                          const snake_can_frame_t *frame);

typedef struct {
    m4f_can_sink_fn sink;
    void *sink_ctx;
    uint32_t sec; /* the port's clock, set by the control loop (m4f_can_set_time) */
    uint32_t usec;
    uint32_t sent;    /* frames accepted */
    uint32_t refused; /* frames answered with SNAKE_E_IO */
} m4f_can_t;

/* Initialise the port state and fill *port (ctx = c, send = the target send). */
void m4f_can_init(m4f_can_t *c, m4f_can_sink_fn sink, void *sink_ctx, snake_can_port_t *port);

/* Timestamp for the frames that follow. */
void m4f_can_set_time(m4f_can_t *c, uint32_t sec, uint32_t usec);

/* The send function itself (ctx must be an m4f_can_t). */
snake_status_t m4f_can_send(void *ctx, const snake_can_frame_t *frame);

/* The semihosting sink: one candump line "(sec.usec) <ifname> ID#DATA" on
 * the host's stdout. sink_ctx is the interface name (const char *, e.g.
 * "can0"); NULL means "can0". */
snake_status_t m4f_can_candump_sink(void *sink_ctx, uint32_t sec, uint32_t usec,
                                    const snake_can_frame_t *frame);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_M4F_CAN_PORT_H */
