/* SPDX-License-Identifier: MIT
 * can_bus.h - the closed-loop part of the CAN protocol (ProtocolVersion 2):
 * joint feedback, the head module's IMU, the controller's bus health, and
 * the CAN FD layout of the joint references. firmware/can/snake.dbc is the
 * single source of truth; tests/firmware/test_can_bus_dbc.py checks this
 * code against it with cantools. The version-1 frames (STATUS, HEARTBEAT,
 * JOINT_REF_g) are snake/can_msg.h and keep their layout.
 *
 * Identifiers (11-bit) are base_id + offset (DBC written for base 0x100):
 *
 *   0x02          CTRL_HEALTH     what the controller knows of the bus  DLC 8
 *   0x03          IMU             yaw of link N, yaw rate, counter      DLC 8
 *   0x50 + h      JOINT_REF_FD_h  CAN FD, joints 31h+1..31h+31, h=0..2  len 64
 *   0x60 + i - 1  JOINT_FB_i      feedback of joint i = 1..63           DLC 8
 *
 * (0x30 .. 0x44 stay free for the 3-D pitch channel, snake/can_pitch.h), so a
 * bus of this protocol spans base .. base + 0x9E and base_id is at most
 * SNAKE_CAN_BUS_MAX_BASE_ID (0x761). Lower IDs win arbitration: status and
 * references (yaw, pitch) before feedback, feedback in joint order.
 *
 * JOINT_FB_i (sent by joint module i once per its control tick), little-endian:
 *   bytes 0-1  Angle    int16, 0.0001 rad/bit (the reference scale), measured phi_i
 *   bytes 2-3  Velocity int16, 0.001 rad/s/bit, saturated at +-32.767 rad/s
 *   bytes 4-5  Torque   int16, 0.001 N m/bit, the torque applied, saturated at +-32.767
 *   byte 6     bits 0-2 State (SNAKE_JN_*: 0 OK, 1 STALE_REF, 2 SAFE_HOLD,
 *                       3 LIMP, 4 FAULT); bit 3 NoRef (no reference accepted
 *                       yet: RefSeq means nothing); bits 4-7 FbCounter (+1 per
 *                       feedback frame, wraps 15 -> 0)
 *   byte 7     RefSeq   Seq of the reference the node is acting on
 *
 * IMU: bytes 0-1 Yaw int16 0.0001 rad/bit in (-pi, pi]; bytes 2-3 YawRate
 * int16 0.001 rad/s/bit (saturated); byte 4 ImuCounter (+1 per frame); byte 5
 * bit 0 Valid; bytes 6-7 reserved 0.
 *
 * CTRL_HEALTH: byte 0 flags (bit 0 IMU stale, bit 1 a joint's feedback
 * stale, bit 2 directional correction frozen, bit 3 lockstep); byte 1 NStale
 * (joints with stale feedback); byte 2 FirstStale (1-based, 0 none); byte 3
 * ImuAge (ticks since the last IMU frame, saturating at 255); bytes 4-5
 * HeadingEst int16 0.0001 rad (the theta_bar the controller used); byte 6
 * FbAgeMax (oldest joint feedback, ticks, saturating); byte 7 reserved 0.
 *
 * JOINT_REF_FD_h (CAN FD, 64 bytes, bit-rate switch): byte 0 Seq, byte 1
 * NJoints, bytes 2+2k..3+2k joint 31h+k+1 as int16 (0.0001 rad/bit, raw
 * -32768 = slot not used), k = 0..30; ceil(n/31) frames per tick.
 *
 * Encoders validate everything and leave the output untouched on failure.
 * No heap, no OS headers, reentrant.
 */
#ifndef SNAKE_CAN_BUS_H
#define SNAKE_CAN_BUS_H

#include <stddef.h>
#include <stdint.h>
#include "snake/can_msg.h"
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SNAKE_CAN_OFS_HEALTH      0x02u
#define SNAKE_CAN_OFS_IMU         0x03u
#define SNAKE_CAN_OFS_REF_FD0     0x50u
#define SNAKE_CAN_OFS_FB0         0x60u
#define SNAKE_CAN_BUS_ID_SPAN     (SNAKE_CAN_OFS_FB0 + SNAKE_CAN_MAX_JOINTS) /* 0x9F */
#define SNAKE_CAN_BUS_MAX_BASE_ID (0x7FFu - (SNAKE_CAN_BUS_ID_SPAN - 1u))    /* 0x761 */

#define SNAKE_CANFD_MAX_LEN           64u
#define SNAKE_CAN_FD_JOINTS_PER_FRAME 31u
#define SNAKE_CAN_FD_MAX_REF_FRAMES   3u /* ceil(63 / 31) */

#define SNAKE_CAN_VEL_PER_RADS  1000.0f /* feedback velocity and IMU yaw rate */
#define SNAKE_CAN_TORQUE_PER_NM 1000.0f

/* Joint node states (feedback byte 6 bits 0-2). */
#define SNAKE_JN_OK        0u
#define SNAKE_JN_STALE_REF 1u
#define SNAKE_JN_SAFE_HOLD 2u
#define SNAKE_JN_LIMP      3u
#define SNAKE_JN_FAULT     4u
#define SNAKE_JN_STATE_MAX SNAKE_JN_FAULT

/* CTRL_HEALTH flags. */
#define SNAKE_CAN_HEALTH_IMU_STALE  0x01u
#define SNAKE_CAN_HEALTH_FB_STALE   0x02u
#define SNAKE_CAN_HEALTH_DIR_FROZEN 0x04u
#define SNAKE_CAN_HEALTH_LOCKSTEP   0x08u

/* A frame on the bus: classical (flags 0, len 0..8) or CAN FD (flags
 * SNAKE_CANFD_FDF, len one of 0..8, 12, 16, 20, 24, 32, 48, 64). */
#define SNAKE_CANFD_FDF 0x01u /* an FD frame */
#define SNAKE_CANFD_BRS 0x02u /* bit-rate switch in the data phase */
typedef struct {
    uint32_t id; /* 11-bit */
    uint8_t len;
    uint8_t flags;
    uint8_t data[SNAKE_CANFD_MAX_LEN];
} snake_canfd_frame_t;

/* What a frame of this protocol is, by its identifier. */
typedef enum {
    SNAKE_CAN_BUS_UNKNOWN = 0,
    SNAKE_CAN_BUS_STATUS,
    SNAKE_CAN_BUS_HEARTBEAT,
    SNAKE_CAN_BUS_HEALTH,
    SNAKE_CAN_BUS_IMU,
    SNAKE_CAN_BUS_REF,    /* classical JOINT_REF_g, index = g */
    SNAKE_CAN_BUS_REF_FD, /* JOINT_REF_FD_h, index = h */
    SNAKE_CAN_BUS_FB      /* JOINT_FB_i, index = i (1-based) */
} snake_can_bus_kind_t;

typedef struct {
    uint8_t joint;   /* i, 1-based */
    float phi;       /* rad */
    float phi_dot;   /* rad/s */
    float torque;    /* N m */
    uint8_t state;   /* SNAKE_JN_* */
    uint8_t no_ref;  /* 1: no reference accepted yet */
    uint8_t counter; /* 0..15 */
    uint8_t ref_seq;
} snake_can_fb_t;

typedef struct {
    float yaw;      /* rad, (-pi, pi] on the wire */
    float yaw_rate; /* rad/s */
    uint8_t counter;
    uint8_t valid; /* 0 or 1 */
} snake_can_imu_t;

typedef struct {
    uint8_t flags; /* SNAKE_CAN_HEALTH_* */
    uint8_t n_stale;
    uint8_t first_stale; /* 1-based, 0 none */
    uint8_t imu_age;     /* ticks */
    float heading;       /* rad, |heading| <= 3.2767 */
    uint8_t fb_age_max;  /* ticks */
} snake_can_health_t;

typedef struct {
    uint8_t group; /* h */
    uint8_t seq;
    uint8_t n_joints;
    uint8_t first_joint; /* 0-based: 31 h */
    uint8_t count;       /* used slots, 1..31 */
    float phi[SNAKE_CAN_FD_JOINTS_PER_FRAME];
} snake_can_ref_fd_t;

/* SNAKE_OK, SNAKE_E_NULL, SNAKE_E_RANGE (base_id > SNAKE_CAN_BUS_MAX_BASE_ID
 * or n_joints outside 1..63). */
snake_status_t snake_can_bus_cfg_check(const snake_can_cfg_t *cfg);

/* The kind of a frame (ID only; *index as above, may be NULL). UNKNOWN for
 * NULL arguments, a bad cfg, or a group/joint beyond cfg->n_joints. */
snake_can_bus_kind_t snake_can_bus_classify(const snake_can_cfg_t *cfg, uint32_t id,
                                            uint8_t *index);

/* Classical <-> bus frame. to_fd: always SNAKE_OK unless NULL. from_fd:
 * SNAKE_E_RANGE for an FD frame or len > 8. */
snake_status_t snake_canfd_from_classic(const snake_can_frame_t *in, snake_canfd_frame_t *out);
snake_status_t snake_canfd_to_classic(const snake_canfd_frame_t *in, snake_can_frame_t *out);

/* Feedback. Encode: SNAKE_E_NULL; SNAKE_E_RANGE (bad cfg, joint outside
 * 1..n_joints, state > SNAKE_JN_STATE_MAX, counter > 15, |phi| > 3.2767 rad
 * after rounding); SNAKE_E_NONFINITE (any float NaN/inf). Velocity and
 * torque saturate at their field's range. Decode: SNAKE_E_NULL,
 * SNAKE_E_NOT_FOUND (not a feedback ID), SNAKE_E_RANGE (bad cfg, an FD
 * frame, len != 8, joint beyond n_joints, state > SNAKE_JN_STATE_MAX). */
snake_status_t snake_can_encode_fb(const snake_can_cfg_t *cfg, const snake_can_fb_t *fb,
                                   snake_canfd_frame_t *frame);
snake_status_t snake_can_decode_fb(const snake_can_cfg_t *cfg, const snake_canfd_frame_t *frame,
                                   snake_can_fb_t *fb);

/* IMU. Encode: the yaw is wrapped to (-pi, pi] first; SNAKE_E_NULL,
 * SNAKE_E_NONFINITE, SNAKE_E_RANGE (bad cfg, valid > 1, |yaw| > 1e6); the rate
 * saturates. Decode: as for feedback; the yaw is in (-pi, pi] (a raw +-31416,
 * the encoder's rounding of a yaw within 0.5e-4 of +-pi, is the range's end). */
snake_status_t snake_can_encode_imu(const snake_can_cfg_t *cfg, const snake_can_imu_t *imu,
                                    snake_canfd_frame_t *frame);
snake_status_t snake_can_decode_imu(const snake_can_cfg_t *cfg, const snake_canfd_frame_t *frame,
                                    snake_can_imu_t *imu);

/* CTRL_HEALTH. Encode: SNAKE_E_NULL, SNAKE_E_NONFINITE, SNAKE_E_RANGE (bad
 * cfg, flags > 0x0F, |heading| > 3.2767). Decode: as for feedback. */
snake_status_t snake_can_encode_health(const snake_can_cfg_t *cfg, const snake_can_health_t *h,
                                       snake_canfd_frame_t *frame);
snake_status_t snake_can_decode_health(const snake_can_cfg_t *cfg, const snake_canfd_frame_t *frame,
                                       snake_can_health_t *h);

/* FD reference frames per tick for n joints: ceil(n / 31); 0 if out of range. */
uint16_t snake_can_fd_ref_frame_count(uint16_t n_joints);

/* One tick's references as CAN FD frames (len 64, FDF|BRS). Errors as
 * snake_can_encode_refs (snake/can_msg.h), outputs untouched. */
snake_status_t snake_can_encode_refs_fd(const snake_can_cfg_t *cfg, uint8_t seq,
                                        const float *phi_ref, snake_canfd_frame_t *frames,
                                        size_t cap, size_t *n_frames);

/* Decode JOINT_REF_FD_h. SNAKE_E_NULL; SNAKE_E_NOT_FOUND (other ID);
 * SNAKE_E_RANGE (bad cfg, not FD, len != 64, NJoints != cfg->n_joints, a
 * group beyond the last, a marker in a used slot or a value in an unused one). */
snake_status_t snake_can_decode_ref_fd(const snake_can_cfg_t *cfg, const snake_canfd_frame_t *frame,
                                       snake_can_ref_fd_t *out);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_CAN_BUS_H */
