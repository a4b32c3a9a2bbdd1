/* SPDX-License-Identifier: MIT
 * socketcan_port.h - snake_can_port_t on a Linux raw SocketCAN socket
 * (PF_CAN, SOCK_RAW, CAN_RAW). Host only: with host_sim/ and bench/, the
 * one place where POSIX and Linux headers are used.
 *
 * The socket is non-blocking: send() never waits. A frame the kernel cannot
 * queue (ENOBUFS: the interface's queue is full; EAGAIN: the socket's send
 * buffer is full) is counted in `dropped` and reported as SNAKE_E_IO.
 */
#ifndef SNAKE_SOCKETCAN_PORT_H
#define SNAKE_SOCKETCAN_PORT_H

#include <stddef.h>
#include <stdint.h>
#include "snake/can_bus.h"
#include "snake/can_port.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int fd; /* -1 when closed */
    int ifindex;
    char ifname[32];
    uint64_t sent;    /* frames the kernel accepted */
    uint64_t dropped; /* ENOBUFS / EAGAIN: queue full, frame not sent */
    uint64_t errors;  /* any other send error (also SNAKE_E_IO) */
    int last_errno;   /* errno of the last failed send, 0 if none */
} snake_socketcan_t;

/*
 * Open a raw CAN socket bound to iface. Returns SNAKE_OK, or a status with a
 * one-line message in the caller's buffer err[errlen] (if err != NULL and
 * errlen > 0; truncated to fit, always NUL-terminated):
 *   SNAKE_E_NULL   s or iface is NULL (s untouched);
 *   SNAKE_E_RANGE  iface is empty or longer than IFNAMSIZ - 1 (s untouched);
 *   SNAKE_E_IO     the kernel refused (s reset and closed: fd = -1), e.g.
 *     "socketcan: vcan0: this kernel has no CAN support (CONFIG_CAN) (Address family not supported
 * by protocol)" "socketcan: can7: no such CAN interface (No such device)" loopback: 1 keeps the
 * kernel's default (other sockets on this host see our frames, as a monitor on the same vcan
 * needs); 0 turns it off.
 */
snake_status_t snake_socketcan_open(snake_socketcan_t *s, const char *iface, int loopback,
                                    char *err, size_t errlen);

/* The snake_can_port_t view of an open socket (ctx = s). */
snake_can_port_t snake_socketcan_port(snake_socketcan_t *s);

/* The port's send function: SNAKE_OK, SNAKE_E_NULL, SNAKE_E_RANGE (id > 0x7FF
 * or dlc > 8), or SNAKE_E_IO (closed socket, queue full, other errors). */
snake_status_t snake_socketcan_send(void *ctx, const snake_can_frame_t *frame);

/* Receive one classical 11-bit data frame, waiting up to timeout_ms (-1:
 * forever). Returns 1 with *frame filled, 0 on time-out, -1 on error.
 * Extended, RTR and error frames are skipped (they count as no frame). */
int snake_socketcan_recv(snake_socketcan_t *s, snake_can_frame_t *frame, int timeout_ms);

/*
 * The closed-loop bus (snake/can_bus.h, docs/bus.md). snake_socketcan_bus_setup:
 * a large receive buffer (rcvbuf_bytes, e.g. 4 MiB: 63 feedback frames a
 * tick must not overflow it) and, with fd = 1, CAN FD frames
 * (CAN_RAW_FD_FRAMES; the interface must have the CANFD MTU, as vcan can:
 * `ip link set vcan0 mtu 72`). SNAKE_OK; SNAKE_E_NULL; SNAKE_E_IO with a
 * line in err (the kernel or the interface cannot do FD).
 * send_fd: a classical frame (flags 0) as struct can_frame, an FD frame as
 * struct canfd_frame (CANFD_MTU, BRS kept); SNAKE_E_RANGE for a bad
 * length/ID, SNAKE_E_IO as snake_socketcan_send. recv_fd: either kind, up
 * to timeout_ms (-1 forever, 0 poll); 1 frame, 0 time-out, -1 error.
 */
snake_status_t snake_socketcan_bus_setup(snake_socketcan_t *s, int fd, int rcvbuf_bytes, char *err,
                                         size_t errlen);
snake_status_t snake_socketcan_send_fd(snake_socketcan_t *s, const snake_canfd_frame_t *frame);
int snake_socketcan_recv_fd(snake_socketcan_t *s, snake_canfd_frame_t *frame, int timeout_ms);

/* Close (idempotent; a zeroed or never-opened struct with fd = -1 is fine). */
void snake_socketcan_close(snake_socketcan_t *s);

/* The message for an errno from socket()/bind()/ioctl(SIOCGIFINDEX), e.g.
 * EAFNOSUPPORT -> "this kernel has no CAN support (CONFIG_CAN)". */
const char *snake_socketcan_errno_hint(int err);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_SOCKETCAN_PORT_H */
