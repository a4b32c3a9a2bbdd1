/* SPDX-License-Identifier: MIT
 * can_msg.c - encoder and decoder of the joint-reference CAN protocol.
 * Layout: see snake/can_msg.h and firmware/can/snake.dbc.
 */
#include "snake/can_msg.h"

/* ---- byte helpers (independent of the host's byte order) ---------------- */

static void put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
}

static uint16_t get_u16(const uint8_t *p)
{
    return (uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8));
}

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)((v >> 24) & 0xFFu);
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

/* Two's complement int16 <-> uint16 without implementation-defined casts. */
static uint16_t i16_to_u16(int32_t v)
{
    return (v < 0) ? (uint16_t)(65536L + v) : (uint16_t)v;
}

static int32_t u16_to_i16(uint16_t u)
{
    return (u >= 32768u) ? ((int32_t)u - 65536L) : (int32_t)u;
}

static int is_finite_f(float x)
{
    /* NaN != NaN; inf - inf is NaN. Written without math.h. */
    return (x == x) && ((x - x) == 0.0f);
}

/* Reference in rad -> raw count, rounded half away from zero. */
static snake_status_t ref_to_raw(float phi, int32_t *raw)
{
    float scaled;
    if (!is_finite_f(phi)) {
        return SNAKE_E_NONFINITE;
    }
    scaled = phi * SNAKE_CAN_REF_PER_RAD;
    /* Rounds into -32767 .. 32767 exactly when -32767.5 < scaled < 32767.5. */
    if (!(scaled > -32767.5f && scaled < 32767.5f)) {
        return SNAKE_E_RANGE;
    }
    *raw = (scaled >= 0.0f) ? (int32_t)(scaled + 0.5f) : -(int32_t)(0.5f - scaled);
    return SNAKE_OK;
}

static void clear_frame(snake_can_frame_t *f, uint32_t id)
{
    unsigned i;
    f->id = id;
    f->dlc = SNAKE_CAN_MAX_DLC;
    for (i = 0; i < SNAKE_CAN_MAX_DLC; ++i) {
        f->data[i] = 0u;
    }
}

/* ---- configuration ------------------------------------------------------- */

snake_status_t snake_can_cfg_check(const snake_can_cfg_t *cfg)
{
    if (cfg == NULL) {
        return SNAKE_E_NULL;
    }
    if (cfg->base_id > SNAKE_CAN_MAX_BASE_ID || cfg->n_joints < 1u ||
        cfg->n_joints > SNAKE_CAN_MAX_JOINTS) {
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

uint16_t snake_can_ref_frame_count(uint16_t n_joints)
{
    if (n_joints < 1u || n_joints > SNAKE_CAN_MAX_JOINTS) {
        return 0u;
    }
    return (uint16_t)((n_joints + SNAKE_CAN_JOINTS_PER_FRAME - 1u) / SNAKE_CAN_JOINTS_PER_FRAME);
}

/* ---- joint references ---------------------------------------------------- */

snake_status_t snake_can_encode_refs(const snake_can_cfg_t *cfg, uint8_t seq, const float *phi_ref,
                                     snake_can_frame_t *frames, size_t cap, size_t *n_frames)
{
    snake_status_t st;
    uint16_t n, nf, g, j;
    int32_t raw = 0;
    int16_t raws[SNAKE_CAN_MAX_JOINTS];

    if (cfg == NULL || phi_ref == NULL || frames == NULL || n_frames == NULL) {
        return SNAKE_E_NULL;
    }
    st = snake_can_cfg_check(cfg);
    if (st != SNAKE_OK) {
        return st;
    }
    n = cfg->n_joints;
    nf = snake_can_ref_frame_count(n);
    if (cap < (size_t)nf) {
        return SNAKE_E_RANGE;
    }
    /* Validate (and convert) everything first: on failure nothing is
     * written. A NaN or infinity anywhere is reported before a range error. */
    st = SNAKE_OK;
    for (j = 0; j < n; ++j) {
        const snake_status_t sj = ref_to_raw(phi_ref[j], &raw);
        if (sj == SNAKE_E_NONFINITE) {
            return sj;
        }
        if (sj != SNAKE_OK) {
            st = sj;
        }
        raws[j] = (int16_t)raw; /* in -32767 .. 32767 when sj is SNAKE_OK */
    }
    if (st != SNAKE_OK) {
        return st;
    }
    for (g = 0; g < nf; ++g) {
        snake_can_frame_t *f = &frames[g];
        unsigned k;
        clear_frame(f, (uint32_t)cfg->base_id + SNAKE_CAN_OFS_REF0 + g);
        f->data[0] = seq;
        f->data[1] = (uint8_t)n;
        for (k = 0; k < SNAKE_CAN_JOINTS_PER_FRAME; ++k) {
            uint16_t joint = (uint16_t)(g * SNAKE_CAN_JOINTS_PER_FRAME + k);
            raw = (joint < n) ? (int32_t)raws[joint] : SNAKE_CAN_REF_RAW_UNUSED;
            put_u16(&f->data[2u + 2u * k], i16_to_u16(raw));
        }
    }
    *n_frames = nf;
    return SNAKE_OK;
}

snake_can_kind_t snake_can_classify(const snake_can_cfg_t *cfg, const snake_can_frame_t *frame,
                                    uint8_t *group)
{
    uint32_t ofs;
    if (group != NULL) {
        *group = 0u;
    }
    if (cfg == NULL || frame == NULL || frame->id > 0x7FFu || frame->id < cfg->base_id) {
        return SNAKE_CAN_KIND_UNKNOWN;
    }
    ofs = frame->id - cfg->base_id;
    if (ofs == SNAKE_CAN_OFS_STATUS) {
        return SNAKE_CAN_KIND_STATUS;
    }
    if (ofs == SNAKE_CAN_OFS_HEARTBEAT) {
        return SNAKE_CAN_KIND_HEARTBEAT;
    }
    if (ofs >= SNAKE_CAN_OFS_REF0 && ofs < SNAKE_CAN_OFS_REF0 + SNAKE_CAN_MAX_REF_FRAMES) {
        if (group != NULL) {
            *group = (uint8_t)(ofs - SNAKE_CAN_OFS_REF0);
        }
        return SNAKE_CAN_KIND_REF;
    }
    return SNAKE_CAN_KIND_UNKNOWN;
}

snake_status_t snake_can_decode_ref(const snake_can_cfg_t *cfg, const snake_can_frame_t *frame,
                                    snake_can_ref_t *out)
{
    snake_status_t st;
    snake_can_ref_t r;
    uint8_t g;
    unsigned k;

    if (cfg == NULL || frame == NULL || out == NULL) {
        return SNAKE_E_NULL;
    }
    st = snake_can_cfg_check(cfg);
    if (st != SNAKE_OK) {
        return st;
    }
    if (snake_can_classify(cfg, frame, &g) != SNAKE_CAN_KIND_REF) {
        return SNAKE_E_NOT_FOUND;
    }
    if (frame->dlc != SNAKE_CAN_MAX_DLC || frame->data[1] != cfg->n_joints ||
        g >= snake_can_ref_frame_count(cfg->n_joints)) {
        return SNAKE_E_RANGE;
    }
    r.group = g;
    r.seq = frame->data[0];
    r.n_joints = frame->data[1];
    r.first_joint = (uint8_t)(g * SNAKE_CAN_JOINTS_PER_FRAME);
    r.count = 0u;
    for (k = 0; k < SNAKE_CAN_JOINTS_PER_FRAME; ++k) {
        int32_t raw = u16_to_i16(get_u16(&frame->data[2u + 2u * k]));
        int used = (r.first_joint + k) < cfg->n_joints;
        if (used != (raw != SNAKE_CAN_REF_RAW_UNUSED)) {
            return SNAKE_E_RANGE;
        }
        r.phi[k] = used ? (float)raw / SNAKE_CAN_REF_PER_RAD : 0.0f;
        if (used) {
            r.count = (uint8_t)(r.count + 1u);
        }
    }
    *out = r;
    return SNAKE_OK;
}

/* ---- status -------------------------------------------------------------- */

snake_status_t snake_can_encode_status(const snake_can_cfg_t *cfg, const snake_can_status_t *st,
                                       snake_can_frame_t *frame)
{
    snake_status_t s;
    if (cfg == NULL || st == NULL || frame == NULL) {
        return SNAKE_E_NULL;
    }
    s = snake_can_cfg_check(cfg);
    if (s != SNAKE_OK) {
        return s;
    }
    if (st->mode > SNAKE_CAN_MODE_MAX) {
        return SNAKE_E_RANGE;
    }
    clear_frame(frame, (uint32_t)cfg->base_id + SNAKE_CAN_OFS_STATUS);
    frame->data[0] = st->mode;
    frame->data[1] = (uint8_t)cfg->n_joints;
    frame->data[2] = (uint8_t)i16_to_u16(st->last_status); /* low byte = int8 two's complement */
    frame->data[3] = st->ref_seq;
    put_u16(&frame->data[4], st->tx_dropped);
    put_u16(&frame->data[6], st->period_us);
    return SNAKE_OK;
}

snake_status_t snake_can_decode_status(const snake_can_cfg_t *cfg, const snake_can_frame_t *frame,
                                       snake_can_status_t *st)
{
    snake_status_t s;
    uint8_t b;
    if (cfg == NULL || frame == NULL || st == NULL) {
        return SNAKE_E_NULL;
    }
    s = snake_can_cfg_check(cfg);
    if (s != SNAKE_OK) {
        return s;
    }
    if (snake_can_classify(cfg, frame, NULL) != SNAKE_CAN_KIND_STATUS) {
        return SNAKE_E_NOT_FOUND;
    }
    if (frame->dlc != SNAKE_CAN_MAX_DLC || frame->data[0] > SNAKE_CAN_MODE_MAX) {
        return SNAKE_E_RANGE;
    }
    st->mode = frame->data[0];
    st->n_joints = frame->data[1];
    b = frame->data[2];
    st->last_status = (int8_t)((b >= 128u) ? ((int)b - 256) : (int)b);
    st->ref_seq = frame->data[3];
    st->tx_dropped = get_u16(&frame->data[4]);
    st->period_us = get_u16(&frame->data[6]);
    return SNAKE_OK;
}

/* ---- heartbeat ----------------------------------------------------------- */

snake_status_t snake_can_encode_heartbeat(const snake_can_cfg_t *cfg,
                                          const snake_can_heartbeat_t *hb, snake_can_frame_t *frame)
{
    snake_status_t s;
    if (cfg == NULL || hb == NULL || frame == NULL) {
        return SNAKE_E_NULL;
    }
    s = snake_can_cfg_check(cfg);
    if (s != SNAKE_OK) {
        return s;
    }
    clear_frame(frame, (uint32_t)cfg->base_id + SNAKE_CAN_OFS_HEARTBEAT);
    put_u32(&frame->data[0], hb->tick);
    frame->data[4] = hb->counter;
    frame->data[5] = (uint8_t)SNAKE_CAN_PROTOCOL_VERSION;
    return SNAKE_OK;
}

snake_status_t snake_can_decode_heartbeat(const snake_can_cfg_t *cfg,
                                          const snake_can_frame_t *frame, snake_can_heartbeat_t *hb)
{
    snake_status_t s;
    if (cfg == NULL || frame == NULL || hb == NULL) {
        return SNAKE_E_NULL;
    }
    s = snake_can_cfg_check(cfg);
    if (s != SNAKE_OK) {
        return s;
    }
    if (snake_can_classify(cfg, frame, NULL) != SNAKE_CAN_KIND_HEARTBEAT) {
        return SNAKE_E_NOT_FOUND;
    }
    if (frame->dlc != SNAKE_CAN_MAX_DLC) {
        return SNAKE_E_RANGE;
    }
    hb->tick = get_u32(&frame->data[0]);
    hb->counter = frame->data[4];
    hb->version = frame->data[5];
    return SNAKE_OK;
}

/* ---- sending ------------------------------------------------------------- */

snake_status_t snake_can_send_frames(const snake_can_port_t *port, const snake_can_frame_t *frames,
                                     size_t n, snake_can_tx_stats_t *stats)
{
    size_t i;
    uint32_t sent = 0u, dropped = 0u;
    if (port == NULL || port->send == NULL || (frames == NULL && n > 0u)) {
        return SNAKE_E_NULL;
    }
    for (i = 0; i < n; ++i) {
        if (port->send(port->ctx, &frames[i]) == SNAKE_OK) {
            ++sent;
        } else {
            ++dropped;
        }
    }
    if (stats != NULL) {
        stats->sent += sent;
        stats->dropped += dropped;
    }
    return (dropped == 0u) ? SNAKE_OK : SNAKE_E_IO;
}
