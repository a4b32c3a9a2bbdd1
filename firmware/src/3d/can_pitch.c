/* SPDX-License-Identifier: MIT
 * can_pitch.c - the pitch channel: the JOINT_REF encoder and decoder of
 * can_msg.c, moved to the pitch identifiers (offset 0x30 instead of 0x10).
 */
#include "snake/can_pitch.h"

#define SHIFT (SNAKE_CAN_OFS_PITCH0 - SNAKE_CAN_OFS_REF0)

static snake_status_t check(const snake_can_cfg_t *cfg)
{
    snake_status_t st = snake_can_cfg_check(cfg);
    if (st != SNAKE_OK) return st;
    return cfg->base_id <= SNAKE_CAN_PITCH_MAX_BASE_ID ? SNAKE_OK : SNAKE_E_RANGE;
}

snake_status_t snake_can_encode_pitch_refs(const snake_can_cfg_t *cfg, uint8_t seq,
                                           const float *pitch_ref, snake_can_frame_t *frames,
                                           size_t cap, size_t *n_frames)
{
    size_t k, n = 0;
    snake_status_t st;
    if (cfg == NULL || pitch_ref == NULL || frames == NULL || n_frames == NULL) return SNAKE_E_NULL;
    st = check(cfg);
    if (st != SNAKE_OK) return st;
    st = snake_can_encode_refs(cfg, seq, pitch_ref, frames, cap, &n);
    if (st != SNAKE_OK) return st;
    for (k = 0; k < n; ++k) frames[k].id += SHIFT;
    *n_frames = n;
    return SNAKE_OK;
}

int snake_can_is_pitch(const snake_can_cfg_t *cfg, const snake_can_frame_t *frame, uint8_t *group)
{
    uint32_t lo;
    if (cfg == NULL || frame == NULL || check(cfg) != SNAKE_OK) return 0;
    lo = (uint32_t)cfg->base_id + SNAKE_CAN_OFS_PITCH0;
    if (frame->id < lo || frame->id >= lo + SNAKE_CAN_MAX_REF_FRAMES) return 0;
    if (group != NULL) *group = (uint8_t)(frame->id - lo);
    return 1;
}

snake_status_t snake_can_decode_pitch_ref(const snake_can_cfg_t *cfg,
                                          const snake_can_frame_t *frame, snake_can_ref_t *out)
{
    snake_can_frame_t f;
    snake_status_t st;
    if (cfg == NULL || frame == NULL || out == NULL) return SNAKE_E_NULL;
    st = check(cfg);
    if (st != SNAKE_OK) return st;
    if (!snake_can_is_pitch(cfg, frame, NULL)) return SNAKE_E_NOT_FOUND;
    f = *frame;
    f.id -= SHIFT;
    return snake_can_decode_ref(cfg, &f, out);
}
