/* SPDX-License-Identifier: MIT
 * sim_can.h - the simulator's CAN glue: a SocketCAN socket
 * (firmware/port/socketcan) plus the firmware's one transmit schedule
 * (snake/can_tx.h), and a one-line summary. Used by snakesim --can and by
 * bench/can/can_sendtest.
 *
 * Per call of sim_can_publish (one control tick) the frames are those of
 * snake_can_tx_build: the tick's JOINT_REF frames, STATUS on every 10th tick
 * and at once when the mode or the tick status changes, HEARTBEAT half way
 * between two STATUS frames (see can_tx.h for the exact schedule and the
 * fields). Layout: firmware/can/snake.dbc, firmware/include/snake/can_msg.h.
 *
 * Sending never blocks: a frame the kernel cannot queue is counted in
 * `dropped` and the tick goes on. A tick whose references the encoder
 * rejects (NaN, infinity, |phi| > 3.2767 rad) sends no reference frames,
 * still uses up its sequence number, counts in `rejected`, and is reported
 * in a STATUS frame sent at once. A call the schedule refuses (NULL
 * phi_ref, n_joints other than the opened count) sends nothing and counts
 * in `rejected` too.
 */
#ifndef SIM_CAN_H
#define SIM_CAN_H

#include <stddef.h>
#include <stdint.h>
#include "snake/can_msg.h"
#include "snake/can_tx.h"
#include "snake/status.h"
#include "socketcan_port.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    snake_socketcan_t sock;
    snake_can_port_t port;
    snake_can_tx_t tx; /* the schedule: tick, seq, its own counters */
    uint64_t sent;     /* frames queued */
    uint64_t dropped;  /* frames the kernel refused (queue full, ...) */
    uint64_t rejected; /* ticks whose references were not sent (see above) */
    int is_open;
} sim_can_t;

/*
 * Open iface (e.g. "vcan0") and set up the schedule for base_id and
 * n_joints (1..63), period 10000 us. Returns SNAKE_OK, or SNAKE_E_NULL (s or
 * iface NULL), SNAKE_E_RANGE (n_joints or base_id out of range, or a bad
 * interface name) or SNAKE_E_IO (the socket could not be opened), each with
 * a one-line message in the caller's buffer err[errlen] (see
 * snake_socketcan_open), e.g.
 * "socketcan: vcan0: this kernel has no CAN support (CONFIG_CAN) (...)" or
 * "socketcan: can9: no such CAN interface (No such device)" or
 * "sim_can: n_joints 70 outside 1..63". On failure *s is closed (is_open 0).
 */
snake_status_t sim_can_open(sim_can_t *s, const char *iface, uint16_t base_id, uint16_t n_joints,
                            char *err, size_t errlen);

/* The control period sent in STATUS PeriodUs (us). Only before the first
 * tick: SNAKE_E_RANGE after it, SNAKE_E_NULL for a NULL or closed s. */
snake_status_t sim_can_set_period_us(sim_can_t *s, uint16_t period_us);

/* Publish one tick. phi_ref[0..n_joints-1] in rad; n_joints must be the
 * value given to sim_can_open. mode is a SNAKE_CAN_MODE_* value (anything
 * above SNAKE_CAN_MODE_MAX is sent as FAULT); step_status the status of this
 * tick's controller step (STATUS LastStatus). Returns SNAKE_OK, SNAKE_E_IO
 * (a frame was dropped), SNAKE_E_NULL (s NULL or not open: nothing done), or
 * the schedule's refusal (counted in rejected). */
snake_status_t sim_can_publish(sim_can_t *s, const float *phi_ref, uint16_t n_joints, uint8_t mode,
                               snake_status_t step_status);

/* A one-line summary: "can vcan0: ticks T, frames sent S, dropped D, ticks rejected R". */
void sim_can_summary(const sim_can_t *s, char *buf, size_t len);

/* Close the socket (idempotent). Counters stay readable. */
void sim_can_close(sim_can_t *s);

#ifdef __cplusplus
}
#endif

#endif /* SIM_CAN_H */
