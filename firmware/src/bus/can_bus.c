/* SPDX-License-Identifier: MIT
 * can_bus.c - feedback, IMU, health and CAN FD reference frames
 * (snake/can_bus.h; layout in firmware/can/snake.dbc).
 */
#include "snake/can_bus.h"

#include <string.h>

#include "../fw_internal.h"
#include "bus_internal.h"

static void put_i16(uint8_t *p, int32_t v)
{
    uint16_t u = (v < 0) ? (uint16_t)(65536L + v) : (uint16_t)v;
    p[0] = (uint8_t)(u & 0xFFu);
    p[1] = (uint8_t)((u >> 8) & 0xFFu);
}

static int32_t get_i16(const uint8_t *p)
{
    uint16_t u = (uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8));
    return (u >= 32768u) ? ((int32_t)u - 65536L) : (int32_t)u;
}

/* x * scale rounded half away from zero; SNAKE_E_RANGE outside +-32767
 * unless saturate (then clamped). x must be finite. */
static snake_status_t to_raw(float x, float scale, int saturate, int32_t *raw)
{
    float s = x * scale;
    if (!(s > -32767.5f && s < 32767.5f)) {
        if (!saturate) return SNAKE_E_RANGE;
        *raw = (s > 0.0f) ? 32767 : -32767;
        return SNAKE_OK;
    }
    *raw = (s >= 0.0f) ? (int32_t)(s + 0.5f) : -(int32_t)(0.5f - s);
    return SNAKE_OK;
}

/* The whole frame cleared at once (word-aligned: a faster memset than of
 * the data alone, which starts two bytes off a word), then its header. */
static void clear_fd(snake_canfd_frame_t *f, uint32_t id, uint8_t len, uint8_t flags)
{
    memset(f, 0, sizeof *f);
    f->id = id;
    f->len = len;
    f->flags = flags;
}

snake_status_t snake_can_bus_cfg_check(const snake_can_cfg_t *cfg)
{
    if (cfg == NULL) return SNAKE_E_NULL;
    if (cfg->base_id > SNAKE_CAN_BUS_MAX_BASE_ID || cfg->n_joints < 1u ||
        cfg->n_joints > SNAKE_CAN_MAX_JOINTS) {
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

snake_can_bus_kind_t snake_can_bus_classify(const snake_can_cfg_t *cfg, uint32_t id, uint8_t *index)
{
    uint32_t ofs;
    snake_can_bus_kind_t k = SNAKE_CAN_BUS_UNKNOWN;
    uint8_t ix = 0u;
    if (snake_can_bus_cfg_check(cfg) != SNAKE_OK || id < cfg->base_id) return SNAKE_CAN_BUS_UNKNOWN;
    ofs = id - cfg->base_id;
    if (ofs == SNAKE_CAN_OFS_STATUS)
        k = SNAKE_CAN_BUS_STATUS;
    else if (ofs == SNAKE_CAN_OFS_HEARTBEAT)
        k = SNAKE_CAN_BUS_HEARTBEAT;
    else if (ofs == SNAKE_CAN_OFS_HEALTH)
        k = SNAKE_CAN_BUS_HEALTH;
    else if (ofs == SNAKE_CAN_OFS_IMU)
        k = SNAKE_CAN_BUS_IMU;
    else if (ofs >= SNAKE_CAN_OFS_FB0 && ofs - SNAKE_CAN_OFS_FB0 < cfg->n_joints) {
        /* (the commonest first: the ranges of the kinds are disjoint) */
        k = SNAKE_CAN_BUS_FB;
        ix = (uint8_t)(ofs - SNAKE_CAN_OFS_FB0 + 1u);
    } else if (ofs >= SNAKE_CAN_OFS_REF0 &&
               ofs - SNAKE_CAN_OFS_REF0 < snake_can_ref_frame_count(cfg->n_joints)) {
        k = SNAKE_CAN_BUS_REF;
        ix = (uint8_t)(ofs - SNAKE_CAN_OFS_REF0);
    } else if (ofs >= SNAKE_CAN_OFS_REF_FD0 &&
               ofs - SNAKE_CAN_OFS_REF_FD0 < snake_can_fd_ref_frame_count(cfg->n_joints)) {
        k = SNAKE_CAN_BUS_REF_FD;
        ix = (uint8_t)(ofs - SNAKE_CAN_OFS_REF_FD0);
    }
    if (index != NULL) *index = ix;
    return k;
}

snake_status_t snake_canfd_from_classic(const snake_can_frame_t *in, snake_canfd_frame_t *out)
{
    unsigned i;
    if (in == NULL || out == NULL) return SNAKE_E_NULL;
    if (in->dlc > SNAKE_CAN_MAX_DLC) return SNAKE_E_RANGE;
    clear_fd(out, in->id, in->dlc, 0u);
    for (i = 0; i < in->dlc; ++i) out->data[i] = in->data[i];
    return SNAKE_OK;
}

snake_status_t snake_canfd_to_classic(const snake_canfd_frame_t *in, snake_can_frame_t *out)
{
    unsigned i;
    if (in == NULL || out == NULL) return SNAKE_E_NULL;
    if ((in->flags & SNAKE_CANFD_FDF) != 0u || in->len > SNAKE_CAN_MAX_DLC) return SNAKE_E_RANGE;
    out->id = in->id;
    out->dlc = in->len;
    for (i = 0; i < SNAKE_CAN_MAX_DLC; ++i) out->data[i] = (i < in->len) ? in->data[i] : 0u;
    return SNAKE_OK;
}

/* 1 for a classical frame of 8 bytes (what every frame below is). */
static int classic8(const snake_canfd_frame_t *f)
{
    return (f->flags & SNAKE_CANFD_FDF) == 0u && f->len == 8u;
}

/* Common checks of a classical 8-byte frame of kind want; *index out. */
static snake_status_t check_rx(const snake_can_cfg_t *cfg, const snake_canfd_frame_t *f,
                               snake_can_bus_kind_t want, uint8_t *index)
{
    snake_status_t st;
    if (cfg == NULL || f == NULL) return SNAKE_E_NULL;
    st = snake_can_bus_cfg_check(cfg);
    if (st != SNAKE_OK) return st;
    if (f->id < cfg->base_id) return SNAKE_E_NOT_FOUND;
    if (snake_can_bus_classify(cfg, f->id, index) != want) {
        /* a feedback ID beyond n_joints is ours but out of range */
        if (want == SNAKE_CAN_BUS_FB && f->id - cfg->base_id >= SNAKE_CAN_OFS_FB0 &&
            f->id - cfg->base_id < SNAKE_CAN_BUS_ID_SPAN) {
            return SNAKE_E_RANGE;
        }
        return SNAKE_E_NOT_FOUND;
    }
    if (!classic8(f)) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

snake_status_t snake_can_encode_fb(const snake_can_cfg_t *cfg, const snake_can_fb_t *fb,
                                   snake_canfd_frame_t *frame)
{
    int32_t ra, rv, rt;
    snake_status_t st;
    if (cfg == NULL || fb == NULL || frame == NULL) return SNAKE_E_NULL;
    st = snake_can_bus_cfg_check(cfg);
    if (st != SNAKE_OK) return st;
    if (fb->joint < 1u || fb->joint > cfg->n_joints || fb->state > SNAKE_JN_STATE_MAX ||
        fb->counter > 15u || fb->no_ref > 1u) {
        return SNAKE_E_RANGE;
    }
    if (!fw_finite(fb->phi) || !fw_finite(fb->phi_dot) || !fw_finite(fb->torque)) {
        return SNAKE_E_NONFINITE;
    }
    st = to_raw(fb->phi, SNAKE_CAN_REF_PER_RAD, 0, &ra);
    if (st != SNAKE_OK) return st;
    (void)to_raw(fb->phi_dot, SNAKE_CAN_VEL_PER_RADS, 1, &rv);
    (void)to_raw(fb->torque, SNAKE_CAN_TORQUE_PER_NM, 1, &rt);
    clear_fd(frame, cfg->base_id + SNAKE_CAN_OFS_FB0 + fb->joint - 1u, 8u, 0u);
    put_i16(&frame->data[0], ra);
    put_i16(&frame->data[2], rv);
    put_i16(&frame->data[4], rt);
    frame->data[6] =
        (uint8_t)(fb->state | (uint8_t)(fb->no_ref << 3) | (uint8_t)(fb->counter << 4));
    frame->data[7] = fb->ref_seq;
    return SNAKE_OK;
}

snake_status_t snake_can_decode_fb(const snake_can_cfg_t *cfg, const snake_canfd_frame_t *frame,
                                   snake_can_fb_t *fb)
{
    uint8_t joint = 0u;
    snake_status_t st = check_rx(cfg, frame, SNAKE_CAN_BUS_FB, &joint);
    if (st != SNAKE_OK) return st;
    if (fb == NULL) return SNAKE_E_NULL;
    return fw_can_decode_fb_joint(frame, joint, fb);
}

/* (bus_internal.h) */
snake_status_t fw_can_decode_fb_joint(const snake_canfd_frame_t *frame, uint8_t joint,
                                      snake_can_fb_t *fb)
{
    if (!classic8(frame) || (frame->data[6] & 0x07u) > SNAKE_JN_STATE_MAX) return SNAKE_E_RANGE;
    fb->joint = joint;
    fb->phi = (float)get_i16(&frame->data[0]) / SNAKE_CAN_REF_PER_RAD;
    fb->phi_dot = (float)get_i16(&frame->data[2]) / SNAKE_CAN_VEL_PER_RADS;
    fb->torque = (float)get_i16(&frame->data[4]) / SNAKE_CAN_TORQUE_PER_NM;
    fb->state = (uint8_t)(frame->data[6] & 0x07u);
    fb->no_ref = (uint8_t)((frame->data[6] >> 3) & 0x01u);
    fb->counter = (uint8_t)((frame->data[6] >> 4) & 0x0Fu);
    fb->ref_seq = frame->data[7];
    return SNAKE_OK;
}

snake_status_t snake_can_encode_imu(const snake_can_cfg_t *cfg, const snake_can_imu_t *imu,
                                    snake_canfd_frame_t *frame)
{
    int32_t ry, rr;
    snake_status_t st;
    if (cfg == NULL || imu == NULL || frame == NULL) return SNAKE_E_NULL;
    st = snake_can_bus_cfg_check(cfg);
    if (st != SNAKE_OK) return st;
    if (!fw_finite(imu->yaw) || !fw_finite(imu->yaw_rate)) return SNAKE_E_NONFINITE;
    if (imu->valid > 1u || fabsf(imu->yaw) > 1e6f) return SNAKE_E_RANGE;
    st = to_raw(fw_wrap_pi(imu->yaw), SNAKE_CAN_REF_PER_RAD, 0, &ry);
    if (st != SNAKE_OK) return st;
    (void)to_raw(imu->yaw_rate, SNAKE_CAN_VEL_PER_RADS, 1, &rr);
    clear_fd(frame, cfg->base_id + SNAKE_CAN_OFS_IMU, 8u, 0u);
    put_i16(&frame->data[0], ry);
    put_i16(&frame->data[2], rr);
    frame->data[4] = imu->counter;
    frame->data[5] = imu->valid;
    return SNAKE_OK;
}

/* A decoded yaw in (-pi, pi]: the encoder's rounding sends a yaw within
 * 0.5e-4 of +-pi as raw +-31416 (+-3.1416); those are the ends of the range. */
static float yaw_in_pi(float yaw)
{
    if (yaw > SNAKE_PI) return SNAKE_PI;
    if (yaw <= -SNAKE_PI) return -3.1415925f; /* the float next above -pi */
    return yaw;
}

snake_status_t snake_can_decode_imu(const snake_can_cfg_t *cfg, const snake_canfd_frame_t *frame,
                                    snake_can_imu_t *imu)
{
    snake_status_t st = check_rx(cfg, frame, SNAKE_CAN_BUS_IMU, NULL);
    if (st != SNAKE_OK) return st;
    if (imu == NULL) return SNAKE_E_NULL;
    imu->yaw = yaw_in_pi((float)get_i16(&frame->data[0]) / SNAKE_CAN_REF_PER_RAD);
    imu->yaw_rate = (float)get_i16(&frame->data[2]) / SNAKE_CAN_VEL_PER_RADS;
    imu->counter = frame->data[4];
    imu->valid = (uint8_t)(frame->data[5] & 0x01u);
    return SNAKE_OK;
}

snake_status_t snake_can_encode_health(const snake_can_cfg_t *cfg, const snake_can_health_t *h,
                                       snake_canfd_frame_t *frame)
{
    int32_t rh;
    snake_status_t st;
    if (cfg == NULL || h == NULL || frame == NULL) return SNAKE_E_NULL;
    st = snake_can_bus_cfg_check(cfg);
    if (st != SNAKE_OK) return st;
    if (!fw_finite(h->heading)) return SNAKE_E_NONFINITE;
    if (h->flags > 0x0Fu) return SNAKE_E_RANGE;
    st = to_raw(h->heading, SNAKE_CAN_REF_PER_RAD, 0, &rh);
    if (st != SNAKE_OK) return st;
    clear_fd(frame, cfg->base_id + SNAKE_CAN_OFS_HEALTH, 8u, 0u);
    frame->data[0] = h->flags;
    frame->data[1] = h->n_stale;
    frame->data[2] = h->first_stale;
    frame->data[3] = h->imu_age;
    put_i16(&frame->data[4], rh);
    frame->data[6] = h->fb_age_max;
    return SNAKE_OK;
}

snake_status_t snake_can_decode_health(const snake_can_cfg_t *cfg, const snake_canfd_frame_t *frame,
                                       snake_can_health_t *h)
{
    snake_status_t st = check_rx(cfg, frame, SNAKE_CAN_BUS_HEALTH, NULL);
    if (st != SNAKE_OK) return st;
    if (h == NULL) return SNAKE_E_NULL;
    h->flags = (uint8_t)(frame->data[0] & 0x0Fu);
    h->n_stale = frame->data[1];
    h->first_stale = frame->data[2];
    h->imu_age = frame->data[3];
    h->heading = (float)get_i16(&frame->data[4]) / SNAKE_CAN_REF_PER_RAD;
    h->fb_age_max = frame->data[6];
    return SNAKE_OK;
}

uint16_t snake_can_fd_ref_frame_count(uint16_t n_joints)
{
    if (n_joints < 1u || n_joints > SNAKE_CAN_MAX_JOINTS) return 0u;
    return (uint16_t)((n_joints + SNAKE_CAN_FD_JOINTS_PER_FRAME - 1u) /
                      SNAKE_CAN_FD_JOINTS_PER_FRAME);
}

snake_status_t snake_can_encode_refs_fd(const snake_can_cfg_t *cfg, uint8_t seq,
                                        const float *phi_ref, snake_canfd_frame_t *frames,
                                        size_t cap, size_t *n_frames)
{
    int32_t raw[SNAKE_CAN_MAX_JOINTS];
    uint16_t n, nf, h, k, j;
    snake_status_t st;
    if (cfg == NULL || phi_ref == NULL || frames == NULL || n_frames == NULL) return SNAKE_E_NULL;
    st = snake_can_bus_cfg_check(cfg);
    if (st != SNAKE_OK) return st;
    n = cfg->n_joints;
    nf = snake_can_fd_ref_frame_count(n);
    if (cap < (size_t)nf) return SNAKE_E_RANGE;
    for (j = 0; j < n; ++j) {
        if (!fw_finite(phi_ref[j])) return SNAKE_E_NONFINITE;
    }
    for (j = 0; j < n; ++j) {
        st = to_raw(phi_ref[j], SNAKE_CAN_REF_PER_RAD, 0, &raw[j]);
        if (st != SNAKE_OK) return st;
    }
    for (h = 0; h < nf; ++h) {
        snake_canfd_frame_t *f = &frames[h];
        clear_fd(f, cfg->base_id + SNAKE_CAN_OFS_REF_FD0 + h, SNAKE_CANFD_MAX_LEN,
                 (uint8_t)(SNAKE_CANFD_FDF | SNAKE_CANFD_BRS));
        f->data[0] = seq;
        f->data[1] = (uint8_t)n;
        for (k = 0; k < SNAKE_CAN_FD_JOINTS_PER_FRAME; ++k) {
            j = (uint16_t)(h * SNAKE_CAN_FD_JOINTS_PER_FRAME + k);
            put_i16(&f->data[2u + 2u * k], (j < n) ? raw[j] : SNAKE_CAN_REF_RAW_UNUSED);
        }
    }
    *n_frames = nf;
    return SNAKE_OK;
}

snake_status_t snake_can_decode_ref_fd(const snake_can_cfg_t *cfg, const snake_canfd_frame_t *frame,
                                       snake_can_ref_fd_t *out)
{
    snake_can_ref_fd_t r;
    uint8_t h = 0u;
    uint16_t k;
    snake_status_t st;
    if (cfg == NULL || frame == NULL || out == NULL) return SNAKE_E_NULL;
    st = snake_can_bus_cfg_check(cfg);
    if (st != SNAKE_OK) return st;
    if (snake_can_bus_classify(cfg, frame->id, &h) != SNAKE_CAN_BUS_REF_FD) {
        uint32_t ofs = frame->id - cfg->base_id;
        if (frame->id >= cfg->base_id && ofs >= SNAKE_CAN_OFS_REF_FD0 &&
            ofs < SNAKE_CAN_OFS_REF_FD0 + SNAKE_CAN_FD_MAX_REF_FRAMES) {
            return SNAKE_E_RANGE; /* a group beyond the last one */
        }
        return SNAKE_E_NOT_FOUND;
    }
    if ((frame->flags & SNAKE_CANFD_FDF) == 0u || frame->len != SNAKE_CANFD_MAX_LEN ||
        frame->data[1] != cfg->n_joints) {
        return SNAKE_E_RANGE;
    }
    r.group = h;
    r.seq = frame->data[0];
    r.n_joints = frame->data[1];
    r.first_joint = (uint8_t)(h * SNAKE_CAN_FD_JOINTS_PER_FRAME);
    r.count = 0u;
    for (k = 0; k < SNAKE_CAN_FD_JOINTS_PER_FRAME; ++k) {
        int32_t raw = get_i16(&frame->data[2u + 2u * k]);
        int used = (uint16_t)(r.first_joint + k) < cfg->n_joints;
        if (used == (raw == SNAKE_CAN_REF_RAW_UNUSED)) return SNAKE_E_RANGE;
        r.phi[k] = used ? (float)raw / SNAKE_CAN_REF_PER_RAD : 0.0f;
        if (used) r.count++;
    }
    *out = r;
    return SNAKE_OK;
}
