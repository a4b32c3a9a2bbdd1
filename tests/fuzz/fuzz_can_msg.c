/* SPDX-License-Identifier: MIT */
/* libFuzzer target (a): the CAN frame decoder, with round trips.
 *
 * Input: a cfg (base_id, n_joints), then frames (id, dlc, 8 data bytes).
 * Each frame goes to every decoder. Whatever a decoder accepts must encode
 * back to the same frame (REF: byte for byte; STATUS: byte for byte but the
 * NJoints byte, which the encoder takes from cfg; HEARTBEAT: the decoded
 * fields, as the encoder writes its own version and zero reserved bytes).
 * A refused decode leaves its output untouched. The encoder direction: the
 * fuzzed references either refuse to encode (outputs untouched) or decode
 * back to within half a step of 1e-4 rad. */
#include <stdio.h>
#include "fuzz_util.h"
#include "snake/can_msg.h"

static void check_ref(const snake_can_cfg_t *cfg, const snake_can_frame_t *fr)
{
    snake_can_ref_t r, keep;
    snake_can_frame_t out[SNAKE_CAN_MAX_REF_FRAMES];
    float phi[SNAKE_CAN_MAX_JOINTS];
    size_t n = 0, i;
    int st;
    memset(&r, 0xA5, sizeof r);
    keep = r;
    st = snake_can_decode_ref(cfg, fr, &r);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&r, &keep, sizeof r) == 0);
        return;
    }
    FZ_CHECK(r.count >= 1u && r.count <= SNAKE_CAN_JOINTS_PER_FRAME);
    FZ_CHECK(r.n_joints == cfg->n_joints);
    FZ_CHECK((unsigned)r.first_joint + r.count <= cfg->n_joints);
    for (i = 0; i < SNAKE_CAN_MAX_JOINTS; ++i) phi[i] = 0.0f;
    for (i = 0; i < r.count; ++i) {
        FZ_CHECK(fz_finite(r.phi[i]) && fabsf(r.phi[i]) <= SNAKE_CAN_REF_MAX_RAD);
        phi[r.first_joint + i] = r.phi[i];
    }
    st = snake_can_encode_refs(cfg, r.seq, phi, out, SNAKE_CAN_MAX_REF_FRAMES, &n);
    FZ_CHECK(st == SNAKE_OK);
    FZ_CHECK(r.group < n);
    FZ_CHECK(out[r.group].id == fr->id && out[r.group].dlc == fr->dlc);
    FZ_CHECK(memcmp(out[r.group].data, fr->data, 8) == 0);
}

static void check_status(const snake_can_cfg_t *cfg, const snake_can_frame_t *fr)
{
    snake_can_status_t s, keep;
    snake_can_frame_t out;
    int st;
    memset(&s, 0xA5, sizeof s);
    keep = s;
    st = snake_can_decode_status(cfg, fr, &s);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&s, &keep, sizeof s) == 0);
        return;
    }
    FZ_CHECK(s.mode <= SNAKE_CAN_MODE_MAX);
    st = snake_can_encode_status(cfg, &s, &out);
    FZ_CHECK(st == SNAKE_OK);
    FZ_CHECK(out.id == fr->id && out.dlc == fr->dlc);
    FZ_CHECK(out.data[0] == fr->data[0]);
    FZ_CHECK(out.data[1] == cfg->n_joints);
    FZ_CHECK(memcmp(out.data + 2, fr->data + 2, 6) == 0);
}

static void check_heartbeat(const snake_can_cfg_t *cfg, const snake_can_frame_t *fr)
{
    snake_can_heartbeat_t h, keep, back;
    snake_can_frame_t out;
    int st;
    memset(&h, 0xA5, sizeof h);
    keep = h;
    st = snake_can_decode_heartbeat(cfg, fr, &h);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&h, &keep, sizeof h) == 0);
        return;
    }
    st = snake_can_encode_heartbeat(cfg, &h, &out);
    FZ_CHECK(st == SNAKE_OK);
    FZ_CHECK(out.id == fr->id && out.dlc == fr->dlc);
    FZ_CHECK(memcmp(out.data, fr->data, 5) == 0);
    FZ_CHECK(snake_can_decode_heartbeat(cfg, &out, &back) == SNAKE_OK);
    FZ_CHECK(back.tick == h.tick && back.counter == h.counter);
    FZ_CHECK(back.version == SNAKE_CAN_PROTOCOL_VERSION);
}

static void check_encode(const snake_can_cfg_t *cfg, fz_t *f)
{
    float phi[SNAKE_CAN_MAX_JOINTS];
    snake_can_frame_t out[SNAKE_CAN_MAX_REF_FRAMES], keep[SNAKE_CAN_MAX_REF_FRAMES];
    size_t n = 12345, cap = fz_u8(f) % (SNAKE_CAN_MAX_REF_FRAMES + 1u), i;
    const uint8_t seq = fz_u8(f);
    int st;
    for (i = 0; i < SNAKE_CAN_MAX_JOINTS; ++i) phi[i] = fz_float(f);
    memset(out, 0x5A, sizeof out);
    memcpy(keep, out, sizeof out);
    st = snake_can_encode_refs(cfg, seq, phi, out, cap, &n);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(n == 12345 && memcmp(out, keep, sizeof out) == 0);
        return;
    }
    FZ_CHECK(n == snake_can_ref_frame_count(cfg->n_joints) && n <= cap);
    for (i = 0; i < n; ++i) {
        snake_can_ref_t r;
        unsigned k;
        FZ_CHECK(snake_can_decode_ref(cfg, &out[i], &r) == SNAKE_OK);
        FZ_CHECK(r.seq == seq && r.group == i);
        for (k = 0; k < r.count; ++k) {
            FZ_CHECK(fabsf(r.phi[k] - phi[r.first_joint + k]) <= 0.50001e-4f + 1e-7f);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f;
    snake_can_cfg_t cfg;
    int frames = 0;
    f.p = data;
    f.n = size;
    cfg.base_id = (uint16_t)(fz_u16(&f) & 0x7FFu);
    cfg.n_joints = fz_u8(&f);
    if (fz_u8(&f) & 1u) cfg.base_id = SNAKE_CAN_DEFAULT_BASE_ID;
    if (snake_can_cfg_check(&cfg) != SNAKE_OK) {
        /* every entry point refuses a bad cfg */
        snake_can_frame_t fr;
        snake_can_ref_t r;
        memset(&fr, 0, sizeof fr);
        FZ_CHECK(snake_can_decode_ref(&cfg, &fr, &r) != SNAKE_OK);
        FZ_CHECK(snake_can_ref_frame_count(cfg.n_joints) == 0u ||
                 cfg.base_id > SNAKE_CAN_MAX_BASE_ID);
        return 0;
    }
    check_encode(&cfg, &f);
    while (f.n > 0 && frames++ < 64) {
        snake_can_frame_t fr;
        const uint8_t ofs = fz_u8(&f);
        /* mostly IDs near the base, sometimes anywhere */
        fr.id = (ofs & 0x80u) ? (uint32_t)(fz_u16(&f) & 0xFFFu)
                              : (uint32_t)(cfg.base_id + (ofs & 0x3Fu));
        fr.dlc = fz_u8(&f);
        if (fr.dlc < 0xF0u)
            fr.dlc = 8u;
        else
            fr.dlc &= 0x0Fu;
        {
            unsigned i;
            for (i = 0; i < 8u; ++i) fr.data[i] = fz_u8(&f);
        }
        check_ref(&cfg, &fr);
        check_status(&cfg, &fr);
        check_heartbeat(&cfg, &fr);
        (void)snake_can_classify(&cfg, &fr, NULL);
    }
    return 0;
}
