/* SPDX-License-Identifier: MIT
 * joint_node.h - the firmware of one joint module on the bus: it takes its
 * slot of the reference frames (classical JOINT_REF_g or CAN FD
 * JOINT_REF_FD_h), runs the joint controller (15) on its own measured angle
 * once per its control tick, and publishes JOINT_FB_i (snake/can_bus.h).
 * One snake_jn_t per joint, caller-owned, no heap, no globals.
 *
 * Per tick the caller hands every received frame to snake_jn_rx, then calls
 * snake_jn_step with the measured angle phi_i (rad) and speed (rad/s), which
 * returns the torque to apply (N m), then snake_jn_feedback for the frame.
 *
 * Watchdog (ticks are the node's own control ticks): a reference is fresh
 * when its Seq is newer than the last one accepted (8-bit serial-number
 * order; any new Seq once the node is holding); a duplicate or older frame
 * is not. With a = ticks since the last fresh reference at a step:
 *   a = 0                OK          (15) on the new reference
 *   1 <= a < t_hold      STALE_REF   (15) on the last reference
 *   t_hold <= a < t_limp SAFE_HOLD   (15) holding the last reference
 *   a >= t_limp          LIMP        zero torque
 * and it recovers by itself: the first fresh reference makes it OK again.
 * Before the first reference the node is LIMP (no_ref set). A HEARTBEAT
 * whose ProtocolVersion is not SNAKE_CAN_PROTOCOL_VERSION puts the node in
 * FAULT (zero torque, references refused and counted) until a heartbeat
 * with the right version arrives. Reference frames with another NJoints,
 * another length, or a marker in the node's slot, and malformed heartbeats
 * (another length, an FD frame), are refused and counted (refs_refused).
 * The reference used is always clamped to +-joint_limit; the torque is
 * saturated at +-u_max by (15).
 */
#ifndef SNAKE_JOINT_NODE_H
#define SNAKE_JOINT_NODE_H

#include <stdint.h>
#include "snake/can_bus.h"
#include "snake/joint_ctrl.h"
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SNAKE_JN_DEFAULT_T_HOLD 5u
#define SNAKE_JN_DEFAULT_T_LIMP 50u

typedef struct {
    snake_can_cfg_t can;  /* base id (<= SNAKE_CAN_BUS_MAX_BASE_ID), n_joints of the snake */
    uint8_t joint;        /* i, 1 .. n_joints */
    snake_jc_config_t jc; /* (15) gains and torque limit */
    float joint_limit;    /* rad, (0, pi] */
    uint16_t t_hold;      /* ticks, >= 1 */
    uint16_t t_limp;      /* ticks, > t_hold */
} snake_jn_config_t;

typedef struct {
    snake_jn_config_t cfg;
    float ref;              /* the reference acted on (rad, clamped) */
    float torque;           /* the torque of the last step (N m) */
    uint8_t ref_seq;        /* its Seq */
    uint8_t have_ref;       /* a reference was accepted since init */
    uint8_t fresh;          /* a fresh reference arrived since the last step */
    uint8_t version_ok;     /* 0 after a heartbeat of another protocol version */
    uint8_t state;          /* SNAKE_JN_* of the last step */
    uint8_t fb_counter;     /* FbCounter of the next feedback frame */
    uint16_t since_ref;     /* ticks since the last fresh reference (saturating) */
    uint32_t ticks;         /* steps */
    uint32_t refs_accepted; /* fresh references */
    uint32_t refs_old;      /* duplicates / older Seq, ignored */
    uint32_t refs_refused;  /* frames refused (SNAKE_E_RANGE): references with another NJoints,
                               length, a marker or while in FAULT; heartbeats malformed or of
                               another protocol version */
} snake_jn_t;

/* c = joint of n_joints at the default base, gains jc, joint limit 90 deg,
 * t_hold 5, t_limp 50. SNAKE_E_NULL; SNAKE_E_RANGE (joint or n_joints out
 * of range); c untouched on failure. */
snake_status_t snake_jn_config_default(snake_jn_config_t *c, uint8_t joint, uint16_t n_joints,
                                       const snake_jc_config_t *jc);

/* SNAKE_OK or why c is invalid (SNAKE_E_NULL, SNAKE_E_NONFINITE, SNAKE_E_RANGE). */
snake_status_t snake_jn_config_check(const snake_jn_config_t *c);

/* Start LIMP with no reference. Refused (jn untouched) as snake_jn_config_check. */
snake_status_t snake_jn_init(snake_jn_t *jn, const snake_jn_config_t *c);

/* One received frame. SNAKE_OK: a reference for this node (fresh or not) or
 * a heartbeat was taken; SNAKE_E_NOT_FOUND: not for this node (ignored);
 * SNAKE_E_RANGE: a frame for it that was refused (counted); SNAKE_E_NULL. */
snake_status_t snake_jn_rx(snake_jn_t *jn, const snake_canfd_frame_t *frame);

/* 1 if a fresh reference with Seq seq arrived since the last step (the
 * lockstep test of the plant), else 0. */
int snake_jn_has_ref(const snake_jn_t *jn, uint8_t seq);

/* One control tick on the measured phi (rad) and phi_dot (rad/s): watchdog,
 * then (15); *u = the torque (N m). SNAKE_E_NULL (nothing changed);
 * SNAKE_E_NONFINITE for a non-finite measurement: the node goes to FAULT
 * and *u = 0 (the safe output), the tick counts. */
snake_status_t snake_jn_step(snake_jn_t *jn, float phi, float phi_dot, float *u);

/* The JOINT_FB_i frame of the last step with the measured phi, phi_dot
 * (a non-finite or out-of-range angle is sent as 0 with state FAULT);
 * FbCounter +1. SNAKE_E_NULL (nothing changed). */
snake_status_t snake_jn_feedback(snake_jn_t *jn, float phi, float phi_dot,
                                 snake_canfd_frame_t *frame);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_JOINT_NODE_H */
