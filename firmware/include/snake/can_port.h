/* SPDX-License-Identifier: MIT
 * can_port.h - the one small interface between the controller and a CAN bus.
 *
 * The firmware core never talks to hardware or to an OS. It hands classical
 * CAN 2.0 frames to a port: a function pointer plus an opaque context that
 * the port's owner fills in. The host port (SocketCAN) and the target port
 * (a board's CAN driver, or a semihosting sink under QEMU) each implement
 * exactly this.
 */
#ifndef SNAKE_CAN_PORT_H
#define SNAKE_CAN_PORT_H

#include <stdint.h>
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SNAKE_CAN_MAX_DLC 8u

/* A classical CAN 2.0 data frame with an 11-bit identifier. */
typedef struct {
    uint32_t id;                     /* 11-bit identifier, 0 .. 0x7FF */
    uint8_t dlc;                     /* 0 .. 8 */
    uint8_t data[SNAKE_CAN_MAX_DLC]; /* payload, data[0] first on the wire */
} snake_can_frame_t;

/*
 * send() queues one frame. It must not block for long; it returns SNAKE_OK,
 * or SNAKE_E_IO when the frame could not be queued (the caller counts it
 * as dropped and goes on with the control loop).
 *
 * What goes through a port is the joint-reference protocol of
 * snake/can_msg.h (layout: firmware/can/snake.dbc); snake_can_send_frames()
 * there hands a tick's frames to send() and counts the dropped ones. Host
 * port: firmware/port/socketcan/socketcan_port.h (non-blocking raw socket;
 * ENOBUFS/EAGAIN -> SNAKE_E_IO, counted as dropped).
 */
typedef struct {
    void *ctx;
    snake_status_t (*send)(void *ctx, const snake_can_frame_t *frame);
} snake_can_port_t;

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_CAN_PORT_H */
