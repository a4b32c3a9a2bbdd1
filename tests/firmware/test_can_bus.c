/* SPDX-License-Identifier: MIT
 * test_can_bus.c - Unity tests of the protocol-2 frames (snake/can_bus.h):
 * feedback, IMU, health and CAN FD references, round trips at the
 * resolution, saturation, every refusal, and that a refusal writes nothing.
 * The layout against the DBC: tests/firmware/test_can_bus_dbc.py.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "unity.h"
#include "snake/can_bus.h"
#include "snake/geom.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_can_cfg_t cfg(uint16_t n)
{
    snake_can_cfg_t c;
    c.base_id = SNAKE_CAN_DEFAULT_BASE_ID;
    c.n_joints = n;
    return c;
}

static snake_can_fb_t fb_of(uint8_t joint, float phi)
{
    snake_can_fb_t f;
    f.joint = joint;
    f.phi = phi;
    f.phi_dot = -1.2345f;
    f.torque = 3.25f;
    f.state = SNAKE_JN_SAFE_HOLD;
    f.no_ref = 0u;
    f.counter = 11u;
    f.ref_seq = 200u;
    return f;
}

static void test_classify(void)
{
    snake_can_cfg_t c = cfg(20);
    uint8_t ix = 99u;
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_STATUS, snake_can_bus_classify(&c, 0x100, &ix));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_HEARTBEAT, snake_can_bus_classify(&c, 0x101, &ix));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_HEALTH, snake_can_bus_classify(&c, 0x102, &ix));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_IMU, snake_can_bus_classify(&c, 0x103, &ix));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_REF, snake_can_bus_classify(&c, 0x116, &ix));
    TEST_ASSERT_EQUAL_UINT8(6u, ix);
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_UNKNOWN,
                          snake_can_bus_classify(&c, 0x117, &ix)); /* group 7 > 19 joints */
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_REF_FD, snake_can_bus_classify(&c, 0x150, &ix));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_UNKNOWN, snake_can_bus_classify(&c, 0x151, &ix));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_FB, snake_can_bus_classify(&c, 0x160, &ix));
    TEST_ASSERT_EQUAL_UINT8(1u, ix);
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_FB, snake_can_bus_classify(&c, 0x173, &ix));
    TEST_ASSERT_EQUAL_UINT8(20u, ix);
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_UNKNOWN, snake_can_bus_classify(&c, 0x174, &ix));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_UNKNOWN, snake_can_bus_classify(&c, 0x0FF, &ix));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_UNKNOWN, snake_can_bus_classify(NULL, 0x100, &ix));
    c.base_id = SNAKE_CAN_BUS_MAX_BASE_ID + 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_bus_cfg_check(&c));
    c.base_id = SNAKE_CAN_BUS_MAX_BASE_ID;
    c.n_joints = 63u;
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_FB, snake_can_bus_classify(&c, 0x7FF, &ix));
    TEST_ASSERT_EQUAL_UINT8(63u, ix);
}

static void test_feedback_round_trip(void)
{
    snake_can_cfg_t c = cfg(20);
    snake_can_fb_t in = fb_of(7u, 0.61234f), out;
    snake_canfd_frame_t f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_fb(&c, &in, &f));
    TEST_ASSERT_EQUAL_HEX32(0x166u, f.id);
    TEST_ASSERT_EQUAL_UINT8(8u, f.len);
    TEST_ASSERT_EQUAL_UINT8(0u, f.flags);
    TEST_ASSERT_EQUAL_HEX8(0xEBu, f.data[0]); /* 6123 = 0x17EB */
    TEST_ASSERT_EQUAL_HEX8(0x17u, f.data[1]);
    TEST_ASSERT_EQUAL_HEX8((uint8_t)(2u | (11u << 4)), f.data[6]);
    TEST_ASSERT_EQUAL_UINT8(200u, f.data[7]);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_fb(&c, &f, &out));
    TEST_ASSERT_EQUAL_UINT8(7u, out.joint);
    TEST_ASSERT_FLOAT_WITHIN(0.5e-4f, in.phi, out.phi);
    TEST_ASSERT_FLOAT_WITHIN(0.5e-3f, in.phi_dot, out.phi_dot);
    TEST_ASSERT_FLOAT_WITHIN(0.5e-3f, in.torque, out.torque);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_SAFE_HOLD, out.state);
    TEST_ASSERT_EQUAL_UINT8(11u, out.counter);
    TEST_ASSERT_EQUAL_UINT8(0u, out.no_ref);
    TEST_ASSERT_EQUAL_UINT8(200u, out.ref_seq);
}

static void test_feedback_saturates_and_refuses(void)
{
    snake_can_cfg_t c = cfg(20);
    snake_can_fb_t in = fb_of(1u, 0.0f), out;
    snake_canfd_frame_t f, keep;
    const float inf = 1.0f / 0.0f;
    in.phi_dot = 100.0f;
    in.torque = -1e9f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_fb(&c, &in, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_fb(&c, &f, &out));
    TEST_ASSERT_EQUAL_FLOAT(32.767f, out.phi_dot);
    TEST_ASSERT_EQUAL_FLOAT(-32.767f, out.torque);
    memset(&keep, 0x5A, sizeof keep);
    f = keep;
    in = fb_of(21u, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_fb(&c, &in, &f));
    in = fb_of(0u, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_fb(&c, &in, &f));
    in = fb_of(1u, 3.3f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_fb(&c, &in, &f));
    in = fb_of(1u, 0.0f);
    in.state = 5u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_fb(&c, &in, &f));
    in = fb_of(1u, 0.0f);
    in.counter = 16u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_fb(&c, &in, &f));
    in = fb_of(1u, 0.0f);
    in.torque = inf - inf;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_can_encode_fb(&c, &in, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_fb(&c, NULL, &f));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &f, sizeof f);
}

static void test_feedback_decode_refusals(void)
{
    snake_can_cfg_t c = cfg(20), c5 = cfg(5);
    snake_can_fb_t in = fb_of(7u, 0.1f), out, keep;
    snake_canfd_frame_t f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_fb(&c, &in, &f));
    memset(&keep, 0x33, sizeof keep);
    out = keep;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_fb(&c5, &f, &out)); /* joint 7 of 5 */
    f.len = 7u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_fb(&c, &f, &out));
    f.len = 8u;
    f.flags = SNAKE_CANFD_FDF;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_fb(&c, &f, &out));
    f.flags = 0u;
    f.data[6] = 0x07u; /* state 7 */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_fb(&c, &f, &out));
    f.id = 0x103u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_can_decode_fb(&c, &f, &out));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &out, sizeof out);
}

static void test_imu(void)
{
    snake_can_cfg_t c = cfg(9);
    snake_can_imu_t in, out;
    snake_canfd_frame_t f, keep;
    in.yaw = 3.0f * 3.14159265f + 0.1f; /* wraps to -pi + 0.1 */
    in.yaw_rate = -0.5f;
    in.counter = 255u;
    in.valid = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_imu(&c, &in, &f));
    TEST_ASSERT_EQUAL_HEX32(0x103u, f.id);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_imu(&c, &f, &out));
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, -3.14159265f + 0.1f, out.yaw);
    TEST_ASSERT_FLOAT_WITHIN(0.5e-3f, -0.5f, out.yaw_rate);
    TEST_ASSERT_EQUAL_UINT8(255u, out.counter);
    TEST_ASSERT_EQUAL_UINT8(1u, out.valid);
    memset(&keep, 0x5A, sizeof keep);
    f = keep;
    in.valid = 2u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_imu(&c, &in, &f));
    in.valid = 1u;
    in.yaw = 1.0f / 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_can_encode_imu(&c, &in, &f));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &f, sizeof f);
}

/* The largest yaw the encoder takes, 1e6 rad, wraps to the angle one fmodf
 * gives (snake_wrap_angle), in one step: a loop taking 2 pi off at a time
 * needed 1.6e5 steps there, and each step rounded to the float spacing at
 * 1e6 (0.0625), so the angle it reached was wrong. */
static void test_imu_large_yaw_wraps_exactly(void)
{
    static const float yaws[] = {1e6f, -1e6f, 123456.7f, 7.0f};
    snake_can_cfg_t c = cfg(9);
    snake_can_imu_t in, out;
    snake_canfd_frame_t f;
    size_t i;
    for (i = 0; i < sizeof yaws / sizeof yaws[0]; ++i) {
        in.yaw = yaws[i];
        in.yaw_rate = 0.0f;
        in.counter = 1u;
        in.valid = 1u;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_imu(&c, &in, &f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_imu(&c, &f, &out));
        TEST_ASSERT_FLOAT_WITHIN(1e-4f, snake_wrap_angle(yaws[i]), out.yaw);
    }
}

static void test_health(void)
{
    snake_can_cfg_t c = cfg(9);
    snake_can_health_t in, out;
    snake_canfd_frame_t f, keep;
    in.flags = SNAKE_CAN_HEALTH_IMU_STALE | SNAKE_CAN_HEALTH_DIR_FROZEN;
    in.n_stale = 3u;
    in.first_stale = 2u;
    in.imu_age = 17u;
    in.heading = -0.785f;
    in.fb_age_max = 40u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_health(&c, &in, &f));
    TEST_ASSERT_EQUAL_HEX32(0x102u, f.id);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_health(&c, &f, &out));
    TEST_ASSERT_EQUAL_UINT8(in.flags, out.flags);
    TEST_ASSERT_EQUAL_UINT8(3u, out.n_stale);
    TEST_ASSERT_EQUAL_UINT8(2u, out.first_stale);
    TEST_ASSERT_EQUAL_UINT8(17u, out.imu_age);
    TEST_ASSERT_EQUAL_UINT8(40u, out.fb_age_max);
    TEST_ASSERT_FLOAT_WITHIN(0.5e-4f, -0.785f, out.heading);
    memset(&keep, 0x5A, sizeof keep);
    f = keep;
    in.flags = 0x10u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_health(&c, &in, &f));
    in.flags = 0u;
    in.heading = 4.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_health(&c, &in, &f));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &f, sizeof f);
}

static void test_refs_fd(void)
{
    snake_can_cfg_t c = cfg(63);
    float phi[63];
    snake_canfd_frame_t f[3];
    snake_can_ref_fd_t r;
    size_t n = 0u, i;
    for (i = 0; i < 63u; ++i) phi[i] = 0.01f * (float)i - 0.3f;
    TEST_ASSERT_EQUAL_UINT16(3u, snake_can_fd_ref_frame_count(63u));
    TEST_ASSERT_EQUAL_UINT16(1u, snake_can_fd_ref_frame_count(31u));
    TEST_ASSERT_EQUAL_UINT16(2u, snake_can_fd_ref_frame_count(32u));
    TEST_ASSERT_EQUAL_UINT16(0u, snake_can_fd_ref_frame_count(64u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs_fd(&c, 42u, phi, f, 3u, &n));
    TEST_ASSERT_EQUAL_UINT(3u, n);
    TEST_ASSERT_EQUAL_HEX32(0x152u, f[2].id);
    TEST_ASSERT_EQUAL_UINT8(64u, f[2].len);
    TEST_ASSERT_EQUAL_HEX8(SNAKE_CANFD_FDF | SNAKE_CANFD_BRS, f[2].flags);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_ref_fd(&c, &f[1], &r));
    TEST_ASSERT_EQUAL_UINT8(42u, r.seq);
    TEST_ASSERT_EQUAL_UINT8(31u, r.first_joint);
    TEST_ASSERT_EQUAL_UINT8(31u, r.count);
    for (i = 0; i < 31u; ++i) TEST_ASSERT_FLOAT_WITHIN(0.5e-4f, phi[31 + i], r.phi[i]);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_ref_fd(&c, &f[2], &r));
    TEST_ASSERT_EQUAL_UINT8(1u, r.count);
    /* unused slot carrying a value, NJoints mismatch, not FD, short */
    f[2].data[4] = 0u;
    f[2].data[5] = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_ref_fd(&c, &f[2], &r));
    f[0].data[1] = 62u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_ref_fd(&c, &f[0], &r));
    f[1].flags = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_ref_fd(&c, &f[1], &r));
    c.n_joints = 20u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_ref_fd(&c, &f[2], &r)); /* group 2 of 1 */
    /* refusals: NaN, out of range, small cap; nothing written */
    memset(f, 0x5A, sizeof f);
    n = 7u;
    phi[3] = 0.0f / 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_can_encode_refs_fd(&c, 1u, phi, f, 3u, &n));
    phi[3] = 3.3f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_refs_fd(&c, 1u, phi, f, 3u, &n));
    phi[3] = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_refs_fd(&c, 1u, phi, f, 0u, &n));
    TEST_ASSERT_EQUAL_UINT(7u, n);
    TEST_ASSERT_EQUAL_HEX8(0x5Au, f[0].data[0]);
}

static void test_classic_conversion(void)
{
    snake_can_frame_t cf, back;
    snake_canfd_frame_t f;
    memset(&cf, 0, sizeof cf);
    cf.id = 0x123u;
    cf.dlc = 3u;
    cf.data[0] = 1u;
    cf.data[2] = 3u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_canfd_from_classic(&cf, &f));
    TEST_ASSERT_EQUAL_UINT8(3u, f.len);
    TEST_ASSERT_EQUAL_UINT8(0u, f.flags);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_canfd_to_classic(&f, &back));
    TEST_ASSERT_EQUAL_HEX32(cf.id, back.id);
    TEST_ASSERT_EQUAL_UINT8(cf.dlc, back.dlc);
    TEST_ASSERT_EQUAL_MEMORY(cf.data, back.data, sizeof cf.data);
    f.flags = SNAKE_CANFD_FDF;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_canfd_to_classic(&f, &back));
    cf.dlc = 9u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_canfd_from_classic(&cf, &f));
}

/* The decoders by kind, into one output buffer the tests fill first. */
enum { K_FB, K_IMU, K_HEALTH, K_REF_FD };
static union {
    snake_can_fb_t fb;
    snake_can_imu_t imu;
    snake_can_health_t h;
    snake_can_ref_fd_t r;
} dec_out, dec_keep;

static snake_status_t decode_as(int kind, const snake_can_cfg_t *c, const snake_canfd_frame_t *f)
{
    switch (kind) {
    case K_FB: return snake_can_decode_fb(c, f, &dec_out.fb);
    case K_IMU: return snake_can_decode_imu(c, f, &dec_out.imu);
    case K_HEALTH: return snake_can_decode_health(c, f, &dec_out.h);
    default: return snake_can_decode_ref_fd(c, f, &dec_out.r);
    }
}

static snake_can_imu_t imu_of(float yaw)
{
    snake_can_imu_t m;
    m.yaw = yaw;
    m.yaw_rate = 0.25f;
    m.counter = 9u;
    m.valid = 1u;
    return m;
}

static snake_can_health_t health_of(float heading)
{
    snake_can_health_t h;
    memset(&h, 0, sizeof h);
    h.flags = SNAKE_CAN_HEALTH_FB_STALE;
    h.heading = heading;
    return h;
}

/* A frame of each kind for cfg(20), encoded by the library. */
static snake_canfd_frame_t good[4];

static void make_good_frames(void)
{
    snake_can_cfg_t c = cfg(20);
    snake_can_fb_t fb = fb_of(3u, 0.1f);
    snake_can_imu_t imu = imu_of(0.2f);
    snake_can_health_t h = health_of(-0.3f);
    float phi[20] = {0};
    size_t n = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_fb(&c, &fb, &good[K_FB]));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_imu(&c, &imu, &good[K_IMU]));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_health(&c, &h, &good[K_HEALTH]));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs_fd(&c, 1u, phi, &good[K_REF_FD], 1u, &n));
}

/* Good frames made, a classical frame and the decoders' output filled with
 * 0x5A and copied, for the refusals to be checked against. */
static void arm_outputs(snake_can_frame_t *cf, snake_can_frame_t *cf_keep)
{
    make_good_frames();
    memset(cf, 0x5A, sizeof *cf);
    *cf_keep = *cf;
    memset(&dec_out, 0x5A, sizeof dec_out);
    dec_keep = dec_out;
}

/* A configuration out of range (base ID beyond the last, no joints, 64
 * joints): every encoder and decoder returns SNAKE_E_RANGE and writes nothing. */
static void test_bad_config_is_refused_by_every_call(void)
{
    static const snake_can_cfg_t bad[] = {{SNAKE_CAN_BUS_MAX_BASE_ID + 1u, 20u},
                                          {SNAKE_CAN_DEFAULT_BASE_ID, 0u},
                                          {SNAKE_CAN_DEFAULT_BASE_ID, SNAKE_CAN_MAX_JOINTS + 1u}};
    snake_can_fb_t fb = fb_of(1u, 0.0f);
    snake_can_imu_t imu = imu_of(0.0f);
    snake_can_health_t h = health_of(0.0f);
    static float phi[SNAKE_CAN_MAX_JOINTS + 1u];
    static snake_canfd_frame_t f[3], keep[3];
    size_t i, n = 7u;
    int k;
    uint8_t ix = 5u;
    make_good_frames();
    memset(f, 0x5A, sizeof f);
    memcpy(keep, f, sizeof f);
    memset(&dec_out, 0x5A, sizeof dec_out);
    dec_keep = dec_out;
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_bus_cfg_check(&bad[i]));
        TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_UNKNOWN, snake_can_bus_classify(&bad[i], 0x160u, &ix));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_fb(&bad[i], &fb, &f[0]));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_imu(&bad[i], &imu, &f[0]));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_health(&bad[i], &h, &f[0]));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_refs_fd(&bad[i], 1u, phi, f, 3u, &n));
        for (k = K_FB; k <= K_REF_FD; ++k)
            TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, decode_as(k, &bad[i], &good[k]));
    }
    TEST_ASSERT_EQUAL_UINT8(5u, ix);
    TEST_ASSERT_EQUAL_UINT(7u, n);
    TEST_ASSERT_EQUAL_MEMORY(keep, f, sizeof f);
    TEST_ASSERT_EQUAL_MEMORY(&dec_keep, &dec_out, sizeof dec_out);
}

/* Each pointer argument NULL in turn (bit b of m: argument b NULL): SNAKE_E_NULL, nothing written.
 */
static void test_each_null_operand_is_refused(void)
{
    snake_can_cfg_t c = cfg(20);
    snake_can_fb_t fb = fb_of(3u, 0.1f);
    snake_can_imu_t imu = imu_of(0.2f);
    snake_can_health_t h = health_of(0.3f);
    snake_can_frame_t cf, cf_keep;
    float phi[20] = {0};
    snake_canfd_frame_t f, keep;
    size_t n = 7u;
    unsigned m;
    int k;
    arm_outputs(&cf, &cf_keep);
    memset(&f, 0x5A, sizeof f);
    keep = f;
    for (m = 1u; m < 16u; ++m) {
        const snake_can_cfg_t *pc = (m & 1u) ? NULL : &c;
        snake_canfd_frame_t *pf = (m & 4u) ? NULL : &f;
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_refs_fd(pc, 1u, (m & 2u) ? NULL : phi,
                                                                     pf, 1u, (m & 8u) ? NULL : &n));
        if (m >= 8u) continue;
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_fb(pc, (m & 2u) ? NULL : &fb, pf));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_imu(pc, (m & 2u) ? NULL : &imu, pf));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_encode_health(pc, (m & 2u) ? NULL : &h, pf));
        if (m & 4u) {
            TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_decode_fb(pc, &good[K_FB], NULL));
            TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_decode_imu(pc, &good[K_IMU], NULL));
            TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_decode_health(pc, &good[K_HEALTH], NULL));
            TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_decode_ref_fd(pc, &good[K_REF_FD], NULL));
            continue;
        }
        for (k = K_FB; k <= K_REF_FD; ++k)
            TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, decode_as(k, pc, (m & 2u) ? NULL : &good[k]));
        if (m >= 4u) continue;
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_canfd_from_classic((m & 1u) ? NULL : &cf_keep,
                                                                     (m & 2u) ? NULL : &f));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_canfd_to_classic((m & 1u) ? NULL : &good[K_FB],
                                                                   (m & 2u) ? NULL : &cf));
    }
    TEST_ASSERT_EQUAL_UINT(7u, n);
    TEST_ASSERT_EQUAL_MEMORY(&keep, &f, sizeof f);
    TEST_ASSERT_EQUAL_MEMORY(&cf_keep, &cf, sizeof cf);
    TEST_ASSERT_EQUAL_MEMORY(&dec_keep, &dec_out, sizeof dec_out);
}

/* An identifier of another kind, or of no kind, given to each decoder:
 * SNAKE_E_NOT_FOUND (SNAKE_E_RANGE for one of its own IDs beyond the joint
 * count or the last group), nothing written. */
static void test_decoders_refuse_identifiers_of_other_kinds(void)
{
    static const struct {
        int kind;
        uint32_t id;
        int st;
    } cases[] = {
        {K_FB, 0x0FFu, SNAKE_E_NOT_FOUND}, /* below the base */
        {K_IMU, 0x0FFu, SNAKE_E_NOT_FOUND},
        {K_HEALTH, 0x0FFu, SNAKE_E_NOT_FOUND},
        {K_REF_FD, 0x0FFu, SNAKE_E_NOT_FOUND},
        {K_IMU, 0x102u, SNAKE_E_NOT_FOUND},                        /* health */
        {K_HEALTH, 0x160u, SNAKE_E_NOT_FOUND},                     /* feedback */
        {K_FB, 0x174u, SNAKE_E_RANGE},                             /* joint 21 of 20 */
        {K_FB, 0x100u + SNAKE_CAN_BUS_ID_SPAN, SNAKE_E_NOT_FOUND}, /* beyond joint 63 */
        {K_REF_FD, 0x110u, SNAKE_E_NOT_FOUND},                     /* classical ref */
        {K_REF_FD, 0x151u, SNAKE_E_RANGE},                         /* group 1 of 1 */
        {K_REF_FD, 0x153u, SNAKE_E_NOT_FOUND},                     /* beyond group 2 */
        {K_REF_FD, 0x160u, SNAKE_E_NOT_FOUND},
    };
    snake_can_cfg_t c = cfg(20);
    snake_canfd_frame_t f;
    size_t i;
    uint8_t ix = 5u;
    make_good_frames();
    memset(&dec_out, 0x5A, sizeof dec_out);
    dec_keep = dec_out;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        f = good[cases[i].kind];
        f.id = cases[i].id;
        TEST_ASSERT_EQUAL_INT(cases[i].st, decode_as(cases[i].kind, &c, &f));
    }
    TEST_ASSERT_EQUAL_MEMORY(&dec_keep, &dec_out, sizeof dec_out);
    /* offsets 4 .. 0x0F are no kind */
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_UNKNOWN, snake_can_bus_classify(&c, 0x104u, &ix));
    TEST_ASSERT_EQUAL_INT(SNAKE_CAN_BUS_UNKNOWN, snake_can_bus_classify(&c, 0x10Fu, &ix));
    TEST_ASSERT_EQUAL_UINT8(0u, ix);
    TEST_ASSERT_EQUAL_UINT16(0u, snake_can_fd_ref_frame_count(0u));
}

/* One field of a valid feedback, IMU or health record out of range or
 * non-finite: the exact status, the frame untouched. */
static void test_encoders_refuse_each_bad_field(void)
{
    static const struct {
        int kind;
        size_t off;
        float v;
        int st;
    } floats[] = {
        {K_FB, offsetof(snake_can_fb_t, phi), NAN, SNAKE_E_NONFINITE},
        {K_FB, offsetof(snake_can_fb_t, phi_dot), INFINITY, SNAKE_E_NONFINITE},
        {K_FB, offsetof(snake_can_fb_t, phi_dot), NAN, SNAKE_E_NONFINITE},
        {K_IMU, offsetof(snake_can_imu_t, yaw_rate), NAN, SNAKE_E_NONFINITE},
        {K_IMU, offsetof(snake_can_imu_t, yaw), 2e6f, SNAKE_E_RANGE},
        {K_IMU, offsetof(snake_can_imu_t, yaw), -2e6f, SNAKE_E_RANGE},
        {K_HEALTH, offsetof(snake_can_health_t, heading), NAN, SNAKE_E_NONFINITE},
        {K_HEALTH, offsetof(snake_can_health_t, heading), -3.3f, SNAKE_E_RANGE},
    };
    snake_can_cfg_t c = cfg(20);
    snake_canfd_frame_t f, keep;
    size_t i;
    memset(&f, 0x5A, sizeof f);
    keep = f;
    for (i = 0; i < sizeof floats / sizeof floats[0]; ++i) {
        snake_status_t st;
        dec_out.fb = fb_of(2u, 0.1f);
        if (floats[i].kind == K_IMU) dec_out.imu = imu_of(0.1f);
        if (floats[i].kind == K_HEALTH) dec_out.h = health_of(0.1f);
        memcpy((char *)&dec_out + floats[i].off, &floats[i].v, sizeof(float));
        if (floats[i].kind == K_FB)
            st = snake_can_encode_fb(&c, &dec_out.fb, &f);
        else if (floats[i].kind == K_IMU)
            st = snake_can_encode_imu(&c, &dec_out.imu, &f);
        else
            st = snake_can_encode_health(&c, &dec_out.h, &f);
        TEST_ASSERT_EQUAL_INT(floats[i].st, st);
    }
    dec_out.fb = fb_of(2u, 0.1f);
    dec_out.fb.no_ref = 2u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_fb(&c, &dec_out.fb, &f));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &f, sizeof f);
}

/* A yaw below -pi is wrapped up into (-pi, pi] (the test_imu case wraps down). */
static void test_imu_yaw_wraps_from_below(void)
{
    snake_can_cfg_t c = cfg(9);
    snake_can_imu_t in = imu_of(-3.0f * 3.14159265f - 0.1f), out;
    snake_canfd_frame_t f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_imu(&c, &in, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_imu(&c, &f, &out));
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, 3.14159265f - 0.1f, out.yaw);
    in.yaw = -3.14159265f; /* -pi itself is outside (-pi, pi]: sent as +pi */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_imu(&c, &in, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_imu(&c, &f, &out));
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, 3.14159265f, out.yaw);
}

/* Every yaw the wire can carry decodes into (-pi, pi]: the encoder's
 * rounding sends pi (and a yaw just below it) as raw 31416 and a yaw just
 * above -pi as -31416, 3.1416 and -3.1416 as scaled. The decoded yaw is
 * within the resolution of the yaw sent (mod 2 pi). */
#define PI_F 3.14159265358979f /* the float pi, as the library's */

static void test_imu_yaw_decodes_within_pi(void)
{
    static const float yaws[] = {3.14159265f, 3.14158f, -3.14159f, -3.14158f, 0.0f, 3.1415f};
    static const int16_t raws[] = {31416, -31416, 31415, -31415, 32767, -32768};
    snake_can_cfg_t c = cfg(9);
    snake_can_imu_t in, out;
    snake_canfd_frame_t f;
    float d;
    size_t i;
    for (i = 0; i < sizeof yaws / sizeof yaws[0]; ++i) {
        in = imu_of(yaws[i]);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_imu(&c, &in, &f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_imu(&c, &f, &out));
        TEST_ASSERT_TRUE_MESSAGE(out.yaw > -PI_F && out.yaw <= PI_F, "yaw outside (-pi, pi]");
        d = snake_wrap_angle(out.yaw - yaws[i]);
        TEST_ASSERT_FLOAT_WITHIN(0.6e-4f, 0.0f, d);
    }
    for (i = 0; i < sizeof raws / sizeof raws[0]; ++i) {
        in = imu_of(0.0f);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_imu(&c, &in, &f));
        f.data[0] = (uint8_t)((uint16_t)raws[i] & 0xFFu);
        f.data[1] = (uint8_t)((uint16_t)raws[i] >> 8);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_imu(&c, &f, &out));
        TEST_ASSERT_TRUE_MESSAGE(out.yaw > -PI_F && out.yaw <= PI_F, "yaw outside (-pi, pi]");
        /* the protocol's raw values (|raw| <= 31416) decode within 1e-5 of raw * 1e-4; beyond,
         * the yaw saturates at the range's ends */
        d = (raws[i] > 31416) ? PI_F : (raws[i] < -31416) ? -PI_F : (float)raws[i] * 1e-4f;
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, d, out.yaw);
    }
}

/* Frame shapes: a classical frame longer than 8 bytes, an FD reference
 * frame shorter than 64: SNAKE_E_RANGE, outputs untouched. */
static void test_frame_lengths_are_checked(void)
{
    snake_can_cfg_t c = cfg(20);
    snake_can_frame_t cf, cf_keep;
    snake_canfd_frame_t f;
    arm_outputs(&cf, &cf_keep);
    f = good[K_FB];
    f.len = 9u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_canfd_to_classic(&f, &cf));
    f = good[K_REF_FD];
    f.len = SNAKE_CANFD_MAX_LEN - 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, decode_as(K_REF_FD, &c, &f));
    TEST_ASSERT_EQUAL_MEMORY(&cf_keep, &cf, sizeof cf);
    TEST_ASSERT_EQUAL_MEMORY(&dec_keep, &dec_out, sizeof dec_out);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_classify);
    RUN_TEST(test_feedback_round_trip);
    RUN_TEST(test_feedback_saturates_and_refuses);
    RUN_TEST(test_feedback_decode_refusals);
    RUN_TEST(test_imu);
    RUN_TEST(test_imu_large_yaw_wraps_exactly);
    RUN_TEST(test_health);
    RUN_TEST(test_refs_fd);
    RUN_TEST(test_classic_conversion);
    RUN_TEST(test_bad_config_is_refused_by_every_call);
    RUN_TEST(test_each_null_operand_is_refused);
    RUN_TEST(test_decoders_refuse_identifiers_of_other_kinds);
    RUN_TEST(test_encoders_refuse_each_bad_field);
    RUN_TEST(test_imu_yaw_wraps_from_below);
    RUN_TEST(test_imu_yaw_decodes_within_pi);
    RUN_TEST(test_frame_lengths_are_checked);
    return UNITY_END();
}
