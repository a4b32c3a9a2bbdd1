/* SPDX-License-Identifier: MIT
 * can_pitch.h - the pitch channel of the joint references (docs/sim3d.md): the
 * JOINT_REF frames of can_msg.h carry the yaw references (the planar phi_ref);
 * a robot with universal joints also needs one pitch reference per joint.
 *
 *   offset 0x30 + g   JOINT_PITCH_REF_g   pitch of joints 3g+1..3g+3   DLC 8
 *
 * with exactly the JOINT_REF_g payload (Seq, NJoints, three int16 at 1e-4 rad,
 * -32768 for an unused slot), sent in the same tick with the same Seq right
 * after the yaw frames. A receiver applies a tick's references once it holds
 * both channels with equal Seq. The layout is in firmware/can/snake_pitch.dbc
 * (an extension of snake.dbc, loaded beside it).
 *
 * With the pitch channel, base_id + 0x44 must fit in 11 bits:
 * base_id <= SNAKE_CAN_PITCH_MAX_BASE_ID.
 */
#ifndef SNAKE_CAN_PITCH_H
#define SNAKE_CAN_PITCH_H

#include "snake/can_msg.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SNAKE_CAN_OFS_PITCH0 0x30u
#define SNAKE_CAN_PITCH_MAX_BASE_ID \
    (0x7FFu - (SNAKE_CAN_OFS_PITCH0 + SNAKE_CAN_MAX_REF_FRAMES - 1u)) /* 0x7BB */

/* Encode one tick's pitch references (as snake_can_encode_refs; also
 * SNAKE_E_RANGE for base_id > SNAKE_CAN_PITCH_MAX_BASE_ID). */
snake_status_t snake_can_encode_pitch_refs(const snake_can_cfg_t *cfg, uint8_t seq,
                                           const float *pitch_ref, snake_can_frame_t *frames,
                                           size_t cap, size_t *n_frames);

/* Is this a pitch frame of cfg's base? 1 and *group, or 0. */
int snake_can_is_pitch(const snake_can_cfg_t *cfg, const snake_can_frame_t *frame, uint8_t *group);

/* Decode a JOINT_PITCH_REF frame into out (out->phi holds the pitch angles);
 * errors as snake_can_decode_ref, output untouched. */
snake_status_t snake_can_decode_pitch_ref(const snake_can_cfg_t *cfg,
                                          const snake_can_frame_t *frame, snake_can_ref_t *out);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_CAN_PITCH_H */
