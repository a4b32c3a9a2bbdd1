/* SPDX-License-Identifier: MIT
 * can_msg.h - the joint-reference protocol on classical CAN 2.0: encoder and
 * decoder. firmware/can/snake.dbc is the single source of truth for the
 * layout; tests/firmware/test_can_dbc.py checks this code against it.
 *
 * Identifiers (11-bit) are base_id + offset:
 *
 *   offset 0x00         STATUS      controller mode and state       DLC 8
 *   offset 0x01         HEARTBEAT   tick counter, liveness          DLC 8
 *   offset 0x10 + g     JOINT_REF_g references of joints 3g+1..3g+3 DLC 8
 *                       g = 0 .. ceil(n_joints / 3) - 1 (at most 20)
 *
 * base_id is 0 .. SNAKE_CAN_MAX_BASE_ID (0x7FF - 0x24); the DBC is written
 * for the default base 0x100.
 *
 * JOINT_REF_g payload, all multi-byte fields little-endian:
 *   byte 0     Seq      uint8, tick counter: the same in all reference frames
 *                       of one tick, +1 per tick, wraps 255 -> 0
 *   byte 1     NJoints  uint8, number of joints of the snake (1..63)
 *   bytes 2-3  joint 3g+1 \   int16, 0.0001 rad per bit (resolution 1e-4 rad,
 *   bytes 4-5  joint 3g+2  >  range -3.2767 .. +3.2767 rad); raw -32768
 *   bytes 6-7  joint 3g+3 /   (0x8000) marks a slot above NJoints (unused)
 *
 * STATUS payload: byte 0 mode (SNAKE_CAN_MODE_*), byte 1 NJoints, byte 2
 * last snake_status_t (int8), byte 3 RefSeq (Seq of the last reference tick),
 * bytes 4-5 TxDropped (uint16, saturating), bytes 6-7 PeriodUs (uint16).
 *
 * HEARTBEAT payload: bytes 0-3 Tick (uint32), byte 4 HbCounter (uint8, +1 per
 * heartbeat), byte 5 ProtocolVersion (SNAKE_CAN_PROTOCOL_VERSION), bytes 6-7
 * reserved, sent as 0.
 *
 * Which frames a control tick sends, and what Seq, LastStatus, RefSeq and
 * Tick hold: the one transmit schedule, snake/can_tx.h.
 *
 * Bytes are assembled with shifts, so the code does not depend on the host's
 * byte order. No heap, no OS headers; every function is reentrant.
 */
#ifndef SNAKE_CAN_MSG_H
#define SNAKE_CAN_MSG_H

#include <stddef.h>
#include <stdint.h>
#include "snake/can_port.h"
#include "snake/config.h"
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 2: feedback, IMU, health, CAN FD references (snake/can_bus.h) */
#define SNAKE_CAN_PROTOCOL_VERSION 2u

#define SNAKE_CAN_OFS_STATUS    0x00u
#define SNAKE_CAN_OFS_HEARTBEAT 0x01u
#define SNAKE_CAN_OFS_REF0      0x10u

#define SNAKE_CAN_JOINTS_PER_FRAME 3u
/* Joints the protocol can carry (fixed by the DBC, independent of config.h). */
#define SNAKE_CAN_MAX_JOINTS      63u
#define SNAKE_CAN_MAX_REF_FRAMES  21u                                             /* ceil(63 / 3) */
#define SNAKE_CAN_ID_SPAN         (SNAKE_CAN_OFS_REF0 + SNAKE_CAN_MAX_REF_FRAMES) /* 0x25 */
#define SNAKE_CAN_MAX_BASE_ID     (0x7FFu - (SNAKE_CAN_ID_SPAN - 1u))             /* 0x7DB */
#define SNAKE_CAN_DEFAULT_BASE_ID 0x100u

/* Reference scaling: raw = round(phi * SNAKE_CAN_REF_PER_RAD). */
#define SNAKE_CAN_REF_PER_RAD    10000.0f
#define SNAKE_CAN_REF_RAW_MAX    32767
#define SNAKE_CAN_REF_RAW_UNUSED (-32768)
#define SNAKE_CAN_REF_MAX_RAD    3.2767f

/* Controller modes carried in STATUS byte 0. */
#define SNAKE_CAN_MODE_INIT  0u
#define SNAKE_CAN_MODE_RUN   1u
#define SNAKE_CAN_MODE_STOP  2u
#define SNAKE_CAN_MODE_FAULT 3u
#define SNAKE_CAN_MODE_MAX   SNAKE_CAN_MODE_FAULT

/* Caller-owned configuration. Valid: base_id <= SNAKE_CAN_MAX_BASE_ID,
 * 1 <= n_joints <= SNAKE_CAN_MAX_JOINTS. */
typedef struct {
    uint16_t base_id;
    uint16_t n_joints;
} snake_can_cfg_t;

/* What a frame is, by its identifier. */
typedef enum {
    SNAKE_CAN_KIND_UNKNOWN = 0, /* not one of this protocol's IDs */
    SNAKE_CAN_KIND_STATUS,
    SNAKE_CAN_KIND_HEARTBEAT,
    SNAKE_CAN_KIND_REF
} snake_can_kind_t;

/* One decoded JOINT_REF frame. Joint numbers are 0-based here: the frame
 * holds joints first_joint .. first_joint + count - 1 (count 1..3). */
typedef struct {
    uint8_t group; /* g */
    uint8_t seq;
    uint8_t n_joints;                      /* NJoints field */
    uint8_t first_joint;                   /* 3 g */
    uint8_t count;                         /* used slots */
    float phi[SNAKE_CAN_JOINTS_PER_FRAME]; /* rad; slots >= count are 0 */
} snake_can_ref_t;

typedef struct {
    uint8_t mode; /* SNAKE_CAN_MODE_* */
    uint8_t n_joints;
    int8_t last_status; /* a snake_status_t */
    uint8_t ref_seq;
    uint16_t tx_dropped;
    uint16_t period_us;
} snake_can_status_t;

typedef struct {
    uint32_t tick;
    uint8_t counter;
    uint8_t version; /* decoded value; the encoder always writes SNAKE_CAN_PROTOCOL_VERSION */
} snake_can_heartbeat_t;

/* Transmit counters kept by the caller (see snake_can_send_frames). */
typedef struct {
    uint32_t sent;
    uint32_t dropped;
} snake_can_tx_stats_t;

/* SNAKE_OK, SNAKE_E_NULL, or SNAKE_E_RANGE for a base_id or n_joints outside
 * the ranges above. */
snake_status_t snake_can_cfg_check(const snake_can_cfg_t *cfg);

/* Reference frames per tick for n joints: ceil(n / 3); 0 if n is out of range. */
uint16_t snake_can_ref_frame_count(uint16_t n_joints);

/*
 * Encode one tick's references phi_ref[0 .. cfg->n_joints-1] (rad) with
 * sequence number seq into frames[0 .. *n_frames-1]. cap is the capacity of
 * frames. Errors (outputs untouched): SNAKE_E_NULL; SNAKE_E_RANGE for a bad
 * cfg, cap too small, or a reference outside +-3.2767 rad (after rounding);
 * SNAKE_E_NONFINITE for a NaN or infinite reference.
 */
snake_status_t snake_can_encode_refs(const snake_can_cfg_t *cfg, uint8_t seq, const float *phi_ref,
                                     snake_can_frame_t *frames, size_t cap, size_t *n_frames);

/* Which kind of frame this is for cfg's base ID (only the ID is looked at;
 * the joint count is not). *group gets g for a REF frame (0 otherwise);
 * group may be NULL. Returns SNAKE_CAN_KIND_UNKNOWN for a NULL argument. */
snake_can_kind_t snake_can_classify(const snake_can_cfg_t *cfg, const snake_can_frame_t *frame,
                                    uint8_t *group);

/*
 * Decode a JOINT_REF frame. Errors (output untouched): SNAKE_E_NULL;
 * SNAKE_E_NOT_FOUND if the ID is not a reference frame of cfg's base;
 * SNAKE_E_RANGE for a bad cfg, DLC != 8, NJoints != cfg->n_joints, a group
 * beyond the last one for n_joints, an unused marker in a used slot, or a
 * used value in an unused slot.
 */
snake_status_t snake_can_decode_ref(const snake_can_cfg_t *cfg, const snake_can_frame_t *frame,
                                    snake_can_ref_t *out);

/* Encode / decode STATUS. Encode errors: SNAKE_E_NULL, SNAKE_E_RANGE (bad cfg,
 * mode > SNAKE_CAN_MODE_MAX). The NJoints byte is cfg->n_joints (st->n_joints
 * is ignored on encode). Decode errors: SNAKE_E_NULL, SNAKE_E_NOT_FOUND (wrong
 * ID), SNAKE_E_RANGE (bad cfg, DLC != 8, mode > SNAKE_CAN_MODE_MAX). */
snake_status_t snake_can_encode_status(const snake_can_cfg_t *cfg, const snake_can_status_t *st,
                                       snake_can_frame_t *frame);
snake_status_t snake_can_decode_status(const snake_can_cfg_t *cfg, const snake_can_frame_t *frame,
                                       snake_can_status_t *st);

/* Encode / decode HEARTBEAT. Decode errors: SNAKE_E_NULL, SNAKE_E_NOT_FOUND
 * (wrong ID), SNAKE_E_RANGE (bad cfg, DLC != 8). hb->version is ignored on
 * encode. */
snake_status_t snake_can_encode_heartbeat(const snake_can_cfg_t *cfg,
                                          const snake_can_heartbeat_t *hb,
                                          snake_can_frame_t *frame);
snake_status_t snake_can_decode_heartbeat(const snake_can_cfg_t *cfg,
                                          const snake_can_frame_t *frame,
                                          snake_can_heartbeat_t *hb);

/*
 * Hand frames[0 .. n-1] to port->send one by one. A frame the port refuses
 * (any status other than SNAKE_OK) counts as dropped, and sending goes on
 * with the next one. stats (may be NULL) gets sent/dropped added. Returns
 * SNAKE_OK if every frame was queued, SNAKE_E_IO if any was dropped,
 * SNAKE_E_NULL for a NULL port, port->send or (with n > 0) frames.
 */
snake_status_t snake_can_send_frames(const snake_can_port_t *port, const snake_can_frame_t *frames,
                                     size_t n, snake_can_tx_stats_t *stats);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_CAN_MSG_H */
