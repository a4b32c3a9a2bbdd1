/* SPDX-License-Identifier: MIT
 * test_can_msg.c - Unity tests of the CAN joint-reference encoder/decoder.
 * Uses only Unity and the firmware, so it also builds for the Cortex-M4F.
 */
#include <string.h>
#include "unity.h"
#include "snake/can_msg.h"

void setUp(void)
{
}
void tearDown(void)
{
}

#define CAP 32u

/* A deterministic reference pattern in the valid range, joint j of n. */
static float pattern(unsigned j, unsigned n, unsigned t)
{
    float x = (float)((j * 7u + n * 3u + t * 11u) % 201u) / 100.0f - 1.0f; /* -1 .. 1 */
    return x * 1.6f;                                                       /* within pi/2+ */
}

static void test_round_trip_every_joint_count(void)
{
    unsigned n;
    for (n = 1u; n <= SNAKE_CAN_MAX_JOINTS; ++n) {
        snake_can_cfg_t cfg = {0x100u, (uint16_t)n};
        float phi[SNAKE_CAN_MAX_JOINTS];
        float back[SNAKE_CAN_MAX_JOINTS];
        unsigned seen[SNAKE_CAN_MAX_JOINTS];
        snake_can_frame_t fr[CAP];
        size_t nf = 0u, i;
        unsigned j;
        uint8_t seq = (uint8_t)(250u + n); /* wraps for large n */
        for (j = 0; j < n; ++j) {
            phi[j] = pattern(j, n, 0u);
            back[j] = 99.0f;
            seen[j] = 0u;
        }
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs(&cfg, seq, phi, fr, CAP, &nf));
        TEST_ASSERT_EQUAL_UINT((n + 2u) / 3u, (unsigned)nf);
        TEST_ASSERT_EQUAL_UINT((n + 2u) / 3u, snake_can_ref_frame_count((uint16_t)n));
        for (i = 0; i < nf; ++i) {
            snake_can_ref_t r;
            uint8_t g = 0xFFu;
            TEST_ASSERT_EQUAL_UINT32(0x110u + i, fr[i].id);
            TEST_ASSERT_EQUAL_UINT8(8u, fr[i].dlc);
            TEST_ASSERT_EQUAL_INT(SNAKE_CAN_KIND_REF, snake_can_classify(&cfg, &fr[i], &g));
            TEST_ASSERT_EQUAL_UINT8(i, g);
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_ref(&cfg, &fr[i], &r));
            TEST_ASSERT_EQUAL_UINT8(seq, r.seq);
            TEST_ASSERT_EQUAL_UINT8(n, r.n_joints);
            TEST_ASSERT_EQUAL_UINT8(3u * i, r.first_joint);
            for (j = 0; j < r.count; ++j) {
                back[r.first_joint + j] = r.phi[j];
                seen[r.first_joint + j]++;
            }
        }
        for (j = 0; j < n; ++j) {
            TEST_ASSERT_EQUAL_UINT(1u, seen[j]);
            /* resolution 1e-4 rad: rounding error at most half a step (+ float slack) */
            TEST_ASSERT_FLOAT_WITHIN(0.5e-4f + 1e-6f, phi[j], back[j]);
        }
    }
}

static void test_byte_layout(void)
{
    snake_can_cfg_t cfg = {0x200u, 4u};
    const float phi[4] = {1.0f, -0.0001f, 3.2767f, -3.2767f};
    snake_can_frame_t fr[2];
    size_t nf = 0u;
    /* 1.0 rad = 10000 = 0x2710; -1 = 0xFFFF; 32767 = 0x7FFF; -32767 = 0x8001 */
    const uint8_t f0[8] = {0x2Au, 4u, 0x10u, 0x27u, 0xFFu, 0xFFu, 0xFFu, 0x7Fu};
    const uint8_t f1[8] = {0x2Au, 4u, 0x01u, 0x80u, 0x00u, 0x80u, 0x00u, 0x80u};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs(&cfg, 0x2Au, phi, fr, 2u, &nf));
    TEST_ASSERT_EQUAL_UINT(2u, (unsigned)nf);
    TEST_ASSERT_EQUAL_UINT32(0x210u, fr[0].id);
    TEST_ASSERT_EQUAL_UINT32(0x211u, fr[1].id);
    TEST_ASSERT_EQUAL_HEX8_ARRAY(f0, fr[0].data, 8);
    TEST_ASSERT_EQUAL_HEX8_ARRAY(f1, fr[1].data, 8);
}

static void test_rounding(void)
{
    snake_can_cfg_t cfg = {0u, 3u};
    const float phi[3] = {0.00004f, 0.00006f, -0.00006f};
    snake_can_frame_t fr[1];
    size_t nf = 0u;
    const uint8_t want[8] = {0u, 3u, 0x00u, 0x00u, 0x01u, 0x00u, 0xFFu, 0xFFu};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs(&cfg, 0u, phi, fr, 1u, &nf));
    TEST_ASSERT_EQUAL_UINT32(0x010u, fr[0].id);
    TEST_ASSERT_EQUAL_HEX8_ARRAY(want, fr[0].data, 8);
}

static void test_bad_references_rejected_outputs_untouched(void)
{
    snake_can_cfg_t cfg = {0x100u, 5u};
    float phi[5] = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f};
    volatile float big = 1e30f;
    float inf = big * big;
    snake_can_frame_t fr[2];
    size_t nf = 77u;
    const float bad_range[] = {3.27676f, -3.27676f, 4.0f, -100.0f, 1e30f};
    const float bad_nonfinite[] = {inf - inf, inf, -inf};
    unsigned i;
    fr[0].id = 0x555u;
    fr[0].dlc = 3u;
    for (i = 0; i < sizeof bad_range / sizeof bad_range[0]; ++i) {
        phi[4] = bad_range[i];
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_refs(&cfg, 1u, phi, fr, 2u, &nf));
    }
    for (i = 0; i < sizeof bad_nonfinite / sizeof bad_nonfinite[0]; ++i) {
        phi[2] = bad_nonfinite[i];
        phi[4] = 9.0f; /* a range error after a NaN: the NaN is reported */
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_can_encode_refs(&cfg, 1u, phi, fr, 2u, &nf));
    }
    TEST_ASSERT_EQUAL_UINT(77u, (unsigned)nf);
    TEST_ASSERT_EQUAL_UINT32(0x555u, fr[0].id);
    TEST_ASSERT_EQUAL_UINT8(3u, fr[0].dlc);
    /* the edges are accepted */
    phi[2] = 3.2767f;
    phi[4] = -3.27674f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs(&cfg, 1u, phi, fr, 2u, &nf));
}

static void test_bad_config_and_null(void)
{
    float phi[63] = {0.0f};
    snake_can_frame_t fr[CAP];
    size_t nf = 0u;
    snake_can_cfg_t cfg = {0x100u, 0u};
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_refs(&cfg, 0u, phi, fr, CAP, &nf));
    cfg.n_joints = 64u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_refs(&cfg, 0u, phi, fr, CAP, &nf));
    cfg.n_joints = 63u;
    cfg.base_id = (uint16_t)(SNAKE_CAN_MAX_BASE_ID + 1u);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_cfg_check(&cfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_refs(&cfg, 0u, phi, fr, CAP, &nf));
    cfg.base_id = (uint16_t)SNAKE_CAN_MAX_BASE_ID;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs(&cfg, 0u, phi, fr, CAP, &nf));
    TEST_ASSERT_EQUAL_UINT(21u, (unsigned)nf);
    TEST_ASSERT_EQUAL_UINT32(0x7FFu, fr[20].id);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_refs(&cfg, 0u, phi, fr, 20u, &nf));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_refs(NULL, 0u, phi, fr, CAP, &nf));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_refs(&cfg, 0u, NULL, fr, CAP, &nf));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_refs(&cfg, 0u, phi, NULL, CAP, &nf));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_refs(&cfg, 0u, phi, fr, CAP, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_cfg_check(NULL));
    TEST_ASSERT_EQUAL_UINT(0u, snake_can_ref_frame_count(0u));
    TEST_ASSERT_EQUAL_UINT(0u, snake_can_ref_frame_count(64u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_decode_ref(&cfg, NULL, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_KIND_UNKNOWN, snake_can_classify(NULL, fr, NULL));
}

static void test_decode_rejects_malformed(void)
{
    snake_can_cfg_t cfg = {0x100u, 4u};
    const float phi[4] = {0.5f, 0.25f, -0.5f, 1.5f};
    snake_can_frame_t fr[2], f;
    snake_can_ref_t r, keep;
    size_t nf = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs(&cfg, 9u, phi, fr, 2u, &nf));
    keep.seq = 0xEEu;
    r = keep;
    /* wrong DLC */
    f = fr[0];
    f.dlc = 7u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_ref(&cfg, &f, &r));
    TEST_ASSERT_EQUAL_UINT8(0xEEu, r.seq);
    /* NJoints mismatch */
    f = fr[0];
    f.data[1] = 5u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_ref(&cfg, &f, &r));
    /* unused marker in a used slot ("NaN" on the wire) */
    f = fr[0];
    f.data[2] = 0x00u;
    f.data[3] = 0x80u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_ref(&cfg, &f, &r));
    /* a value in an unused slot */
    f = fr[1];
    f.data[5] = 0x00u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_ref(&cfg, &f, &r));
    /* a group beyond the last one for 4 joints */
    f = fr[1];
    f.id = 0x112u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_ref(&cfg, &f, &r));
    /* IDs that are not reference frames */
    f = fr[0];
    f.id = 0x0FFu;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_can_decode_ref(&cfg, &f, &r));
    f.id = 0x125u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_can_decode_ref(&cfg, &f, &r));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_KIND_UNKNOWN, snake_can_classify(&cfg, &f, NULL));
    f.id = 0x102u;
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_KIND_UNKNOWN, snake_can_classify(&cfg, &f, NULL));
    f.id = 0x101u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_can_decode_ref(&cfg, &f, &r));
    TEST_ASSERT_EQUAL_UINT8(0xEEu, r.seq);
    /* the last frame decodes with count 1 */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_ref(&cfg, &fr[1], &r));
    TEST_ASSERT_EQUAL_UINT8(1u, r.count);
    TEST_ASSERT_EQUAL_FLOAT(1.5f, r.phi[0]);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, r.phi[1]);
}

static void test_status_round_trip_and_layout(void)
{
    snake_can_cfg_t cfg = {0x100u, 9u};
    snake_can_status_t st = {
        SNAKE_CAN_MODE_FAULT, 0u, (int8_t)SNAKE_E_SINGULAR, 200u, 0x1234u, 10000u};
    snake_can_status_t back;
    snake_can_frame_t f;
    const uint8_t want[8] = {3u, 9u, 0xFCu, 200u, 0x34u, 0x12u, 0x10u, 0x27u};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_status(&cfg, &st, &f));
    TEST_ASSERT_EQUAL_UINT32(0x100u, f.id);
    TEST_ASSERT_EQUAL_UINT8(8u, f.dlc);
    TEST_ASSERT_EQUAL_HEX8_ARRAY(want, f.data, 8);
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_KIND_STATUS, snake_can_classify(&cfg, &f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_status(&cfg, &f, &back));
    TEST_ASSERT_EQUAL_UINT8(3u, back.mode);
    TEST_ASSERT_EQUAL_UINT8(9u, back.n_joints);
    TEST_ASSERT_EQUAL_INT8(SNAKE_E_SINGULAR, back.last_status);
    TEST_ASSERT_EQUAL_UINT8(200u, back.ref_seq);
    TEST_ASSERT_EQUAL_UINT16(0x1234u, back.tx_dropped);
    TEST_ASSERT_EQUAL_UINT16(10000u, back.period_us);
    st.mode = 4u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_status(&cfg, &st, &f));
    f.data[0] = 4u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_status(&cfg, &f, &back));
    f.data[0] = 1u;
    f.dlc = 2u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_status(&cfg, &f, &back));
    f.dlc = 8u;
    f.id = 0x101u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_can_decode_status(&cfg, &f, &back));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_status(&cfg, NULL, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_decode_status(&cfg, &f, NULL));
}

static void test_heartbeat_round_trip_and_layout(void)
{
    snake_can_cfg_t cfg = {0x300u, 63u};
    snake_can_heartbeat_t hb = {0xA1B2C3D4u, 17u, 0u};
    snake_can_heartbeat_t back;
    snake_can_frame_t f;
    const uint8_t want[8] = {0xD4u, 0xC3u, 0xB2u, 0xA1u, 17u, SNAKE_CAN_PROTOCOL_VERSION, 0u, 0u};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_heartbeat(&cfg, &hb, &f));
    TEST_ASSERT_EQUAL_UINT32(0x301u, f.id);
    TEST_ASSERT_EQUAL_HEX8_ARRAY(want, f.data, 8);
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_KIND_HEARTBEAT, snake_can_classify(&cfg, &f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_heartbeat(&cfg, &f, &back));
    TEST_ASSERT_EQUAL_UINT32(0xA1B2C3D4u, back.tick);
    TEST_ASSERT_EQUAL_UINT8(17u, back.counter);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_CAN_PROTOCOL_VERSION, back.version);
    f.dlc = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_heartbeat(&cfg, &f, &back));
    f.dlc = 8u;
    f.id = 0x300u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_can_decode_heartbeat(&cfg, &f, &back));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_heartbeat(NULL, &hb, &f));
}

/* A fake port that refuses every third frame. */
typedef struct {
    unsigned calls;
    unsigned accepted;
} fake_port_t;

static snake_status_t fake_send(void *ctx, const snake_can_frame_t *frame)
{
    fake_port_t *p = (fake_port_t *)ctx;
    (void)frame;
    p->calls++;
    if (p->calls % 3u == 0u) {
        return SNAKE_E_IO;
    }
    p->accepted++;
    return SNAKE_OK;
}

static void test_send_frames_counts_drops(void)
{
    fake_port_t fp = {0u, 0u};
    snake_can_port_t port;
    snake_can_tx_stats_t stats = {0u, 0u};
    snake_can_frame_t fr[2];
    snake_can_frame_t one[1];
    port.ctx = &fp;
    port.send = fake_send;
    fr[0].id = 1u;
    fr[1].id = 2u;
    one[0].id = 3u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_send_frames(&port, fr, 2u, &stats));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO, snake_can_send_frames(&port, one, 1u, &stats));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_send_frames(&port, fr, 2u, &stats));
    TEST_ASSERT_EQUAL_UINT32(4u, stats.sent);
    TEST_ASSERT_EQUAL_UINT32(1u, stats.dropped);
    TEST_ASSERT_EQUAL_UINT(5u, fp.calls);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_send_frames(&port, NULL, 0u, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_send_frames(&port, NULL, 1u, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_send_frames(NULL, fr, 1u, NULL));
    port.send = NULL;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_send_frames(&port, fr, 1u, NULL));
}

/* Each of the three pointers of every single-frame coder NULL in turn:
 * SNAKE_E_NULL, and neither buffer that was passed was written. */
typedef snake_status_t (*can_coder_t)(const snake_can_cfg_t *cfg, void *a, void *b);

static snake_status_t w_decode_ref(const snake_can_cfg_t *cfg, void *a, void *b)
{
    return snake_can_decode_ref(cfg, (const snake_can_frame_t *)a, (snake_can_ref_t *)b);
}
static snake_status_t w_encode_status(const snake_can_cfg_t *cfg, void *a, void *b)
{
    return snake_can_encode_status(cfg, (const snake_can_status_t *)b, (snake_can_frame_t *)a);
}
static snake_status_t w_decode_status(const snake_can_cfg_t *cfg, void *a, void *b)
{
    return snake_can_decode_status(cfg, (const snake_can_frame_t *)a, (snake_can_status_t *)b);
}
static snake_status_t w_encode_hb(const snake_can_cfg_t *cfg, void *a, void *b)
{
    return snake_can_encode_heartbeat(cfg, (const snake_can_heartbeat_t *)b,
                                      (snake_can_frame_t *)a);
}
static snake_status_t w_decode_hb(const snake_can_cfg_t *cfg, void *a, void *b)
{
    return snake_can_decode_heartbeat(cfg, (const snake_can_frame_t *)a,
                                      (snake_can_heartbeat_t *)b);
}

static void test_each_null_pointer_of_every_coder(void)
{
    static const can_coder_t coders[] = {w_decode_ref, w_encode_status, w_decode_status,
                                         w_encode_hb, w_decode_hb};
    const snake_can_cfg_t cfg = {0x100u, 4u};
    union {
        snake_can_ref_t r;
        snake_can_status_t s;
        snake_can_heartbeat_t h;
    } obj, obj0;
    snake_can_frame_t fr, fr0;
    size_t i, which;
    uint8_t g = 7u;
    for (i = 0; i < sizeof coders / sizeof coders[0]; ++i) {
        for (which = 0; which < 3u; ++which) {
            memset(&obj, 0x5A, sizeof obj);
            memset(&fr, 0xA5, sizeof fr);
            obj0 = obj;
            fr0 = fr;
            TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                                  coders[i](which == 0u ? NULL : &cfg, which == 1u ? NULL : &fr,
                                            which == 2u ? NULL : &obj));
            TEST_ASSERT_EQUAL_MEMORY(&obj0, &obj, sizeof obj);
            TEST_ASSERT_EQUAL_MEMORY(&fr0, &fr, sizeof fr);
        }
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_KIND_UNKNOWN, snake_can_classify(&cfg, NULL, &g));
    TEST_ASSERT_EQUAL_UINT8(0u, g);
    fr.id = 0x800u; /* beyond 11 bits */
    g = 7u;
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_KIND_UNKNOWN, snake_can_classify(&cfg, &fr, &g));
    TEST_ASSERT_EQUAL_UINT8(0u, g);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_round_trip_every_joint_count);
    RUN_TEST(test_byte_layout);
    RUN_TEST(test_rounding);
    RUN_TEST(test_bad_references_rejected_outputs_untouched);
    RUN_TEST(test_bad_config_and_null);
    RUN_TEST(test_decode_rejects_malformed);
    RUN_TEST(test_status_round_trip_and_layout);
    RUN_TEST(test_heartbeat_round_trip_and_layout);
    RUN_TEST(test_send_frames_counts_drops);
    RUN_TEST(test_each_null_pointer_of_every_coder);
    return UNITY_END();
}
