/* SPDX-License-Identifier: MIT
 * can_tx.h - the one per-tick transmit schedule of the joint-reference
 * protocol (snake/can_msg.h, layout and comments in firmware/can/snake.dbc).
 * The host simulator and the M4F demo both publish through it, so both put
 * the same frames on the bus for the same controller output.
 *
 * Ticks are numbered t = 0, 1, 2, ... (t = the number of ticks built before
 * this one). A built tick writes, in this order:
 *   1. its JOINT_REF frames, ceil(n_joints / 3) of them, Seq = t mod 256;
 *   2. a STATUS frame when t % status_every == 0, and at once (whatever t)
 *      when the mode or the tick status differs from the previous tick's
 *      (the first tick, t = 0, always carries one);
 *   3. a HEARTBEAT frame when t % heartbeat_every == heartbeat_every / 2
 *      (half way between two STATUS frames for equal periods), Tick = t,
 *      HbCounter +1 per heartbeat from 0.
 * At a 10 ms period and the defaults (10, 10): 100 Hz references, STATUS at
 * t = 0, 10, 20, ..., HEARTBEAT at t = 5, 15, 25, ...
 *
 * The tick status (STATUS LastStatus) is the status of this tick's
 * controller step; when the step succeeded but its references cannot be
 * encoded (NaN, infinity, |phi| > 3.2767 rad), it is the encoder's status
 * (SNAKE_E_NONFINITE or SNAKE_E_RANGE). Such a tick sends no JOINT_REF
 * frame, still uses up its Seq (a receiver sees the gap), counts in
 * `rejected`, and its STATUS goes out at once (the tick status changed).
 * STATUS RefSeq is the Seq of the tick it is sent in; TxDropped is the
 * dropped count before this tick's frames were handed to the port.
 *
 * No heap, no globals: all state is in the caller-owned snake_can_tx_t.
 * Every function refuses bad input with a status and then changes nothing.
 */
#ifndef SNAKE_CAN_TX_H
#define SNAKE_CAN_TX_H

#include <stddef.h>
#include <stdint.h>
#include "snake/can_msg.h"
#include "snake/can_port.h"
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Frames one tick can produce: every reference group, one STATUS, one HEARTBEAT. */
#define SNAKE_CAN_TX_MAX_FRAMES (SNAKE_CAN_MAX_REF_FRAMES + 2u)

#define SNAKE_CAN_TX_DEFAULT_PERIOD_US 10000u
#define SNAKE_CAN_TX_DEFAULT_EVERY     10u

typedef struct {
    snake_can_cfg_t can;      /* base id and joint count (snake/can_msg.h) */
    uint16_t period_us;       /* control period, sent in STATUS PeriodUs (default 10000) */
    uint16_t status_every;    /* STATUS every k-th tick, 1..65535 (default 10) */
    uint16_t heartbeat_every; /* HEARTBEAT every k-th tick, 1..65535 (default 10) */
} snake_can_tx_config_t;

/* Caller-owned schedule state. Read the counters freely; change nothing. */
typedef struct {
    snake_can_tx_config_t cfg;
    uint32_t tick;      /* number t of the next tick (ticks built so far) */
    uint8_t seq;        /* Seq of the next tick, = tick mod 256 */
    uint8_t hb_counter; /* HbCounter of the next heartbeat */
    uint8_t last_mode;  /* mode of the previous tick; 0xFF before the first */
    int8_t last_status; /* tick status (STATUS LastStatus) of the previous tick */
    uint32_t sent;      /* frames the port queued (snake_can_tx_publish) */
    uint32_t dropped;   /* frames the port refused (snake_can_tx_publish) */
    uint32_t rejected;  /* ticks whose references could not be encoded */
} snake_can_tx_t;

/* c = default base id 0x100, n_joints, 10000 us, STATUS and HEARTBEAT every
 * 10th tick. SNAKE_E_NULL; SNAKE_E_RANGE for n_joints outside
 * 1..SNAKE_CAN_MAX_JOINTS (c untouched). */
snake_status_t snake_can_tx_config_default(snake_can_tx_config_t *c, uint16_t n_joints);

/* Start the schedule at t = 0 with zero counters. SNAKE_E_NULL; SNAKE_E_RANGE
 * for a bad c->can (snake_can_cfg_check) or a period of 0 ticks (tx untouched). */
snake_status_t snake_can_tx_init(snake_can_tx_t *tx, const snake_can_tx_config_t *c);

/* One control tick: phi_ref[0..n_joints-1] (rad), the controller's mode (SNAKE_CAN_MODE_*)
 * and the status of this tick's controller step (snake_mg_step's return). Writes the tick's
 * frames (JOINT_REF groups, STATUS on its period AND at once when mode or step status
 * changes, HEARTBEAT on its period half-way between STATUS) into out[0..cap-1], *n_out =
 * count. cap must be >= SNAKE_CAN_TX_MAX_FRAMES.
 * Returns SNAKE_OK when the tick was built, also for a tick whose references
 * were rejected (see above: tx->rejected, tx->last_status tell). Refused,
 * with tx, out and *n_out untouched: SNAKE_E_NULL (tx, phi_ref, out, n_out);
 * SNAKE_E_RANGE for cap too small, n_joints != the configured count, mode >
 * SNAKE_CAN_MODE_MAX, a step_status that is no snake_status_t, or a
 * corrupted tx (bad configuration). */
snake_status_t snake_can_tx_build(snake_can_tx_t *tx, const float *phi_ref, uint16_t n_joints,
                                  uint8_t mode, snake_status_t step_status, snake_can_frame_t *out,
                                  size_t cap, size_t *n_out);

/* build + hand every frame to port->send; counts sent/dropped in tx.
 * Returns SNAKE_OK, or SNAKE_E_IO if the port refused a frame (counted as
 * dropped; the other frames are still sent and the tick is done). Refused
 * as snake_can_tx_build is, and SNAKE_E_NULL for a NULL port or port->send. */
snake_status_t snake_can_tx_publish(snake_can_tx_t *tx, const snake_can_port_t *port,
                                    const float *phi_ref, uint16_t n_joints, uint8_t mode,
                                    snake_status_t step_status);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_CAN_TX_H */
