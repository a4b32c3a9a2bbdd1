/* SPDX-License-Identifier: MIT
 * test_ctrl_node.c - Unity tests of the controller node (snake/ctrl_node.h):
 * the heading from IMU yaw and measured joint angles, a stale joint's last
 * reference used and flagged, a stale IMU freezing the correction (both
 * readings of (18)), duplicates, the lockstep test, CTRL_HEALTH's schedule,
 * CAN FD references, refusals.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "unity.h"
#include "snake/ctrl_node.h"
#include "snake/geom.h"

void setUp(void)
{
}
void tearDown(void)
{
}

#define NL      4u
#define NJ      (NL - 1u)
#define PI_TEST 3.14159265f

static snake_cn_t cn;
static snake_canfd_frame_t out[SNAKE_CN_MAX_FRAMES];

static void init_cn(uint8_t fd)
{
    snake_cn_config_t c;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_config_default(&c, NL));
    c.fd = fd;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_init(&cn, &c));
}

static void send_fb(uint8_t joint, float phi, uint8_t counter)
{
    snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    snake_can_fb_t fb = {0};
    snake_canfd_frame_t f;
    fb.joint = joint;
    fb.phi = phi;
    fb.counter = counter;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_fb(&c, &fb, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_rx(&cn, &f));
}

static void send_imu(float yaw, uint8_t counter)
{
    snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    snake_can_imu_t imu = {0};
    snake_canfd_frame_t f;
    imu.yaw = yaw;
    imu.counter = counter;
    imu.valid = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_imu(&c, &imu, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_rx(&cn, &f));
}

static size_t publish(const float *phi)
{
    size_t n = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_publish(&cn, phi, NJ, SNAKE_CAN_MODE_RUN, SNAKE_OK,
                                                     out, SNAKE_CN_MAX_FRAMES, &n));
    return n;
}

static void test_heading_from_bus(void)
{
    float tb = 0.0f;
    init_cn(0u);
    send_imu(0.4f, 0u);
    send_fb(1u, 0.1f, 0u);
    send_fb(2u, -0.2f, 0u);
    send_fb(3u, 0.3f, 0u);
    TEST_ASSERT_TRUE(snake_cn_have_tick(&cn, 0u));
    TEST_ASSERT_FALSE(snake_cn_have_tick(&cn, 1u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_estimate(&cn, 0.0f, &tb));
    /* theta_4 = 0.4, theta_3 = 0.7, theta_2 = 0.5, theta_1 = 0.6: mean 0.55 */
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.55f, tb);
    TEST_ASSERT_EQUAL_UINT8(0u, cn.health.flags);
    TEST_ASSERT_EQUAL_UINT8(0u, cn.health.n_stale);
}

static void test_stale_joint_uses_last_ref(void)
{
    float tb = 0.0f, ref[NJ] = {0.05f, 0.05f, 0.05f};
    int k;
    init_cn(0u);
    for (k = 0; k < 8; ++k) {
        send_imu(0.0f, (uint8_t)k);
        send_fb(1u, 0.1f, (uint8_t)(k & 15));
        send_fb(3u, 0.1f, (uint8_t)(k & 15));
        if (k == 0) send_fb(2u, 0.1f, 0u); /* joint 2 goes silent after tick 0 */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_estimate(&cn, 0.0f, &tb));
        if (k < 5) TEST_ASSERT_EQUAL_UINT8(0u, cn.health.n_stale);
        (void)publish(ref);
    }
    TEST_ASSERT_EQUAL_UINT8(1u, cn.health.n_stale);
    TEST_ASSERT_EQUAL_UINT8(2u, cn.health.first_stale);
    TEST_ASSERT_EQUAL_HEX8(SNAKE_CAN_HEALTH_FB_STALE, cn.health.flags);
    /* theta_4 = 0, theta_3 = 0.1, theta_2 = 0.15 (last ref), theta_1 = 0.25 */
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.125f, tb);
    TEST_ASSERT_EQUAL_UINT8(7u, cn.health.fb_age_max);
}

static void test_stale_imu_freezes(void)
{
    float tb = 0.0f, ref[NJ] = {0};
    int k;
    snake_cn_config_t c;
    init_cn(0u);
    /* never an IMU: frozen from the start; relative (18): theta_bar = theta_ref */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_estimate(&cn, 0.7f, &tb));
    TEST_ASSERT_EQUAL_FLOAT(0.7f, tb);
    TEST_ASSERT_TRUE((cn.health.flags & SNAKE_CAN_HEALTH_DIR_FROZEN) != 0u);
    /* absolute (18): the last correction is held */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_config_default(&c, NL));
    c.dir_relative = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_init(&cn, &c));
    for (k = 0; k < 10; ++k) {
        if (k < 3) send_imu(0.2f, (uint8_t)k);
        send_fb(1u, 0.0f, (uint8_t)k);
        send_fb(2u, 0.0f, (uint8_t)k);
        send_fb(3u, 0.0f, (uint8_t)k);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_estimate(&cn, 0.5f, &tb));
        if (k < 7) {
            TEST_ASSERT_EQUAL_UINT8(0u, cn.health.flags & SNAKE_CAN_HEALTH_IMU_STALE);
            TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.2f, tb);
        }
        (void)publish(ref);
    }
    TEST_ASSERT_EQUAL_HEX8(SNAKE_CAN_HEALTH_IMU_STALE | SNAKE_CAN_HEALTH_DIR_FROZEN,
                           cn.health.flags);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.2f, tb); /* theta_ref - e_last = 0.5 - 0.3 */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_estimate(&cn, 0.9f, &tb));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.6f, tb);
    TEST_ASSERT_EQUAL_UINT8(8u, cn.health.imu_age); /* last IMU at tick 2, 8 publishes since */
}

static void test_duplicates_are_not_fresh(void)
{
    float ref[NJ] = {0};
    init_cn(0u);
    send_fb(1u, 0.1f, 3u);
    (void)publish(ref);
    send_fb(1u, 0.2f, 3u); /* same counter again: a duplicate */
    TEST_ASSERT_EQUAL_UINT32(1u, cn.dup_frames);
    TEST_ASSERT_EQUAL_UINT8(1u, cn.fb_age[0]);
    TEST_ASSERT_EQUAL_FLOAT(0.1f, cn.fb_phi[0]);
}

static void test_health_schedule_and_frames(void)
{
    float ref[NJ] = {0.1f, 0.2f, 0.3f}, tb;
    size_t n, i;
    int k, health_ticks = 0;
    init_cn(0u);
    for (k = 0; k < 30; ++k) {
        int has = 0;
        if (k == 13) { /* everything arrives: the flags change, health goes out at once */
            send_imu(0.0f, 13u);
            send_fb(1u, 0.0f, 1u);
            send_fb(2u, 0.0f, 1u);
            send_fb(3u, 0.0f, 1u);
        }
        (void)snake_cn_estimate(&cn, 0.0f, &tb);
        n = publish(ref);
        for (i = 0; i < n; ++i) {
            if (out[i].id == 0x102u) has = 1;
        }
        if (has) health_ticks |= 1 << k;
    }
    /* ticks 0, 10, 13 (flags change), 14 (stale again: age 1 is not stale... */
    TEST_ASSERT_TRUE((health_ticks & (1 << 0)) != 0);
    TEST_ASSERT_TRUE((health_ticks & (1 << 10)) != 0);
    TEST_ASSERT_TRUE((health_ticks & (1 << 13)) != 0);
    TEST_ASSERT_TRUE((health_ticks & (1 << 18)) != 0); /* stale again at age 5 */
    TEST_ASSERT_TRUE((health_ticks & (1 << 20)) != 0);
    TEST_ASSERT_TRUE((health_ticks & (1 << 5)) == 0);
    TEST_ASSERT_TRUE((health_ticks & (1 << 15)) == 0);
}

static void test_fd_publish(void)
{
    float ref[NJ] = {0.1f, 0.2f, 0.3f};
    size_t n, i, n_fd = 0u, n_classic_ref = 0u;
    init_cn(1u);
    n = publish(ref);
    for (i = 0; i < n; ++i) {
        if (out[i].id == 0x150u) {
            n_fd++;
            TEST_ASSERT_EQUAL_UINT8(64u, out[i].len);
            TEST_ASSERT_EQUAL_UINT8(0u, out[i].data[0]); /* Seq 0 */
        }
        if (out[i].id == 0x110u) n_classic_ref++;
    }
    TEST_ASSERT_EQUAL_UINT(1u, n_fd);
    TEST_ASSERT_EQUAL_UINT(0u, n_classic_ref);
    n = publish(ref);
    TEST_ASSERT_EQUAL_HEX32(0x150u, out[0].id);
    TEST_ASSERT_EQUAL_UINT8(1u, out[0].data[0]);
}

static void test_refusals(void)
{
    snake_cn_config_t c;
    float ref[NJ] = {0}, tb = 0.0f;
    snake_cn_t keep;
    size_t n = 99u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_cn_config_default(&c, 1u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_cn_config_default(&c, 65u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_config_default(&c, NL));
    c.fb_stale_ticks = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_cn_init(&cn, &c));
    init_cn(0u);
    keep = cn;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_cn_publish(&cn, ref, NJ, 1u, SNAKE_OK, out, 3u, &n));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_cn_publish(&cn, ref, NJ + 1u, 1u, SNAKE_OK, out,
                                                          SNAKE_CN_MAX_FRAMES, &n));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_cn_estimate(&cn, 1.0f / 0.0f, &tb));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &cn, sizeof cn);
    TEST_ASSERT_EQUAL_UINT(99u, n);
}

static snake_cn_t cn_keep;

/* One field of a valid configuration out of range: SNAKE_E_RANGE and the
 * node as it was; NULL arguments: SNAKE_E_NULL. */
static void test_init_refuses_each_field(void)
{
    static const size_t u16s[] = {offsetof(snake_cn_config_t, tx.can.base_id),
                                  offsetof(snake_cn_config_t, tx.can.n_joints),
                                  offsetof(snake_cn_config_t, tx.status_every),
                                  offsetof(snake_cn_config_t, tx.heartbeat_every)};
    static const uint16_t u16v[] = {SNAKE_CAN_BUS_MAX_BASE_ID + 1u, 0u, 0u, 0u};
    static const size_t u8s[] = {
        offsetof(snake_cn_config_t, fb_stale_ticks), offsetof(snake_cn_config_t, imu_stale_ticks),
        offsetof(snake_cn_config_t, fd), offsetof(snake_cn_config_t, lockstep),
        offsetof(snake_cn_config_t, dir_relative)};
    static const uint8_t u8v[] = {0u, 0u, 2u, 2u, 2u};
    snake_cn_config_t bad;
    size_t i;
    init_cn(0u);
    send_imu(0.1f, 0u);
    memcpy(&cn_keep, &cn, sizeof cn);
    for (i = 0; i < sizeof u16s / sizeof u16s[0]; ++i) {
        bad = cn_keep.cfg;
        memcpy((char *)&bad + u16s[i], &u16v[i], sizeof(uint16_t));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_cn_init(&cn, &bad));
    }
    for (i = 0; i < sizeof u8s / sizeof u8s[0]; ++i) {
        bad = cn_keep.cfg;
        memcpy((char *)&bad + u8s[i], &u8v[i], sizeof(uint8_t));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_cn_init(&cn, &bad));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_cn_init(&cn, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_cn_init(NULL, &cn_keep.cfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_cn_config_default(NULL, NL));
    TEST_ASSERT_EQUAL_MEMORY(&cn_keep, &cn, sizeof cn);
}

/* Frames the controller cannot take: a short feedback or IMU frame, an IMU
 * frame marked invalid (counted in bad_frames, nothing else changes), a
 * frame of another kind (SNAKE_E_NOT_FOUND, nothing changes). */
static snake_canfd_frame_t bad_rx[5];

static void test_rx_counts_malformed_frames(void)
{
    static const int st[] = {SNAKE_E_RANGE, SNAKE_E_RANGE, SNAKE_E_RANGE, SNAKE_E_NOT_FOUND,
                             SNAKE_E_NOT_FOUND};
    static const uint32_t bad[] = {1u, 1u, 1u, 0u, 0u};
    snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    snake_can_fb_t fb = {0};
    snake_can_imu_t imu = {0};
    size_t i;
    fb.joint = 2u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_fb(&c, &fb, &bad_rx[0]));
    bad_rx[0].len = 7u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_imu(&c, &imu, &bad_rx[1])); /* valid 0 */
    bad_rx[2] = bad_rx[1];
    bad_rx[2].data[5] = 1u;
    bad_rx[2].len = 7u;
    bad_rx[3] = bad_rx[1];
    bad_rx[3].id = SNAKE_CAN_DEFAULT_BASE_ID + SNAKE_CAN_OFS_STATUS;
    bad_rx[4] = bad_rx[1];
    bad_rx[4].id = SNAKE_CAN_DEFAULT_BASE_ID + SNAKE_CAN_OFS_HEALTH;
    init_cn(0u);
    for (i = 0; i < sizeof st / sizeof st[0]; ++i) {
        memcpy(&cn_keep, &cn, sizeof cn);
        TEST_ASSERT_EQUAL_INT(st[i], snake_cn_rx(&cn, &bad_rx[i]));
        TEST_ASSERT_EQUAL_UINT32(cn_keep.bad_frames + bad[i], cn.bad_frames);
        cn.bad_frames = cn_keep.bad_frames;
        TEST_ASSERT_EQUAL_MEMORY(&cn_keep, &cn, sizeof cn);
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_cn_rx(NULL, &bad_rx[0]));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_cn_rx(&cn, NULL));
    TEST_ASSERT_EQUAL_MEMORY(&cn_keep, &cn, sizeof cn);
}

/* The same IMU counter again is a duplicate: not fresh, yaw kept. */
static void test_duplicate_imu_is_not_fresh(void)
{
    float ref[NJ] = {0};
    init_cn(0u);
    send_imu(0.1f, 4u);
    (void)publish(ref);
    send_imu(0.3f, 4u);
    TEST_ASSERT_EQUAL_UINT32(1u, cn.dup_frames);
    TEST_ASSERT_EQUAL_UINT32(1u, cn.imu_frames);
    TEST_ASSERT_EQUAL_UINT8(1u, cn.imu_age);
    TEST_ASSERT_EQUAL_FLOAT(0.1f, cn.imu_yaw);
}

/* snake_cn_have_tick is 1 only with everything of the tick fresh: each
 * condition failing alone (no IMU, an aged IMU, a joint never heard, an aged
 * joint, a joint's counter of another tick) gives 0. */
static void test_have_tick_each_condition(void)
{
    static const struct {
        size_t off;
        uint8_t v;
    } cases[] = {{offsetof(snake_cn_t, imu_have), 0u},
                 {offsetof(snake_cn_t, imu_age), 1u},
                 {offsetof(snake_cn_t, fb_have) + 1u, 0u},
                 {offsetof(snake_cn_t, fb_age) + 1u, 1u},
                 {offsetof(snake_cn_t, fb_counter) + 2u, 6u}};
    size_t i;
    init_cn(0u);
    send_imu(0.0f, 5u);
    send_fb(1u, 0.0f, 5u);
    send_fb(2u, 0.0f, 5u);
    send_fb(3u, 0.0f, 5u);
    TEST_ASSERT_EQUAL_INT(1, snake_cn_have_tick(&cn, 5u));
    memcpy(&cn_keep, &cn, sizeof cn);
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        memcpy(&cn, &cn_keep, sizeof cn);
        memcpy((char *)&cn + cases[i].off, &cases[i].v, 1u);
        TEST_ASSERT_EQUAL_INT(0, snake_cn_have_tick(&cn, 5u));
    }
    TEST_ASSERT_EQUAL_INT(0, snake_cn_have_tick(NULL, 5u));
}

/* A heading beyond +-pi is wrapped: mean of 3.0, 3.3, 3.6, 3.9 = 3.45 -> 3.45 - 2 pi,
 * and the mirror image. */
static void test_heading_wraps_both_ways(void)
{
    static const float sign[] = {1.0f, -1.0f};
    float tb = 0.0f;
    size_t i;
    uint8_t j;
    for (i = 0; i < 2u; ++i) {
        init_cn(0u);
        send_imu(3.0f * sign[i], 0u);
        for (j = 1u; j <= NJ; ++j) send_fb(j, 0.3f * sign[i], 0u);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_estimate(&cn, 0.0f, &tb));
        TEST_ASSERT_FLOAT_WITHIN(1e-4f, sign[i] * (3.45f - 2.0f * PI_TEST), tb);
        TEST_ASSERT_FLOAT_WITHIN(1e-4f, tb, cn.health.heading);
        TEST_ASSERT_FLOAT_WITHIN(1e-4f, -tb, cn.e_last);
    }
}

/* NULL arguments of the estimate: refused, node untouched. LOCKSTEP is
 * set in the health record and in CTRL_HEALTH when configured. */
static void test_estimate_nulls_and_lockstep(void)
{
    snake_cn_config_t c;
    snake_can_cfg_t bus = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    snake_can_health_t h;
    float tb = 7.0f, ref[NJ] = {0};
    size_t n, i, found = 0u;
    init_cn(0u);
    memcpy(&cn_keep, &cn, sizeof cn);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_cn_estimate(NULL, 0.0f, &tb));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_cn_estimate(&cn, 0.0f, NULL));
    TEST_ASSERT_EQUAL_MEMORY(&cn_keep, &cn, sizeof cn);
    TEST_ASSERT_EQUAL_FLOAT(7.0f, tb);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_config_default(&c, NL));
    c.lockstep = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_init(&cn, &c));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_estimate(&cn, 0.0f, &tb));
    TEST_ASSERT_TRUE((cn.health.flags & SNAKE_CAN_HEALTH_LOCKSTEP) != 0u);
    n = publish(ref);
    for (i = 0; i < n; ++i) {
        if (snake_can_decode_health(&bus, &out[i], &h) != SNAKE_OK) continue;
        found++;
        TEST_ASSERT_EQUAL_HEX8(SNAKE_CAN_HEALTH_LOCKSTEP | SNAKE_CAN_HEALTH_IMU_STALE |
                                   SNAKE_CAN_HEALTH_FB_STALE | SNAKE_CAN_HEALTH_DIR_FROZEN,
                               h.flags);
    }
    TEST_ASSERT_EQUAL_UINT(1u, found);
}

/* A tick whose references cannot be encoded (NaN) goes out without
 * reference frames, classical or FD; last_ref keeps the previous tick's
 * references, which a stale joint's estimate then uses. */
static void test_rejected_references_keep_last_ref(void)
{
    float good_ref[NJ] = {0.1f, 0.2f, 0.3f}, nan_ref[NJ] = {NAN, 0.0f, 0.0f}, tb = 0.0f;
    size_t n, i;
    uint8_t fd;
    for (fd = 0u; fd <= 1u; ++fd) {
        init_cn(fd);
        (void)publish(good_ref);
        n = publish(nan_ref);
        TEST_ASSERT_EQUAL_UINT32(1u, cn.tx.rejected);
        for (i = 0; i < n; ++i) {
            TEST_ASSERT_TRUE(out[i].id < 0x110u || out[i].id > 0x152u);
        }
        TEST_ASSERT_EQUAL_FLOAT_ARRAY(good_ref, cn.last_ref, NJ);
        send_imu(0.0f, 0u);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_estimate(&cn, 0.0f, &tb));
        /* theta_4 = 0, theta_3 = 0.3, theta_2 = 0.5, theta_1 = 0.6: mean 0.35 */
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.35f, tb);
    }
}

/* Each pointer argument of snake_cn_publish NULL in turn: SNAKE_E_NULL,
 * node, output and count untouched. */
static void test_publish_null_operands(void)
{
    float ref[NJ] = {0};
    size_t n = 99u;
    unsigned m;
    init_cn(0u);
    memcpy(&cn_keep, &cn, sizeof cn);
    memset(out, 0x5A, sizeof out);
    for (m = 1u; m < 16u; ++m) {
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                              snake_cn_publish((m & 1u) ? NULL : &cn, (m & 2u) ? NULL : ref, NJ,
                                               SNAKE_CAN_MODE_RUN, SNAKE_OK, (m & 4u) ? NULL : out,
                                               SNAKE_CN_MAX_FRAMES, (m & 8u) ? NULL : &n));
    }
    TEST_ASSERT_EQUAL_UINT(99u, n);
    TEST_ASSERT_EACH_EQUAL_HEX8(0x5Au, out, sizeof out);
    TEST_ASSERT_EQUAL_MEMORY(&cn_keep, &cn, sizeof cn);
}

/* A health record corrupted so that it cannot be encoded (a NaN heading)
 * is not sent, and not taken as sent; the next estimate's record is. */
static void test_unencodable_health_is_not_sent(void)
{
    float ref[NJ] = {0}, tb = 0.0f;
    size_t n, i;
    init_cn(0u);
    cn.health.heading = NAN;
    n = publish(ref);
    for (i = 0; i < n; ++i) TEST_ASSERT_NOT_EQUAL(0x102u, out[i].id);
    TEST_ASSERT_EQUAL_HEX8(0xFFu, cn.health_sent_flags);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_estimate(&cn, 0.0f, &tb));
    n = publish(ref);
    TEST_ASSERT_EQUAL_HEX32(0x102u, out[n - 1u].id);
    TEST_ASSERT_EQUAL_HEX8(cn.health.flags, cn.health_sent_flags);
}

/* A huge but finite theta_ref (found by fuzz_can_bus): the correction e_last
 * = wrap(theta_ref - theta_bar) is snake_wrap_angle's (the directional
 * controller's reading of the same theta_ref), in one step. Was: wrap_pi
 * subtracted 2 pi in a loop, which at 1e8 took 1.4e7 steps that each lost
 * up to 2 rad (-2.56 instead of 2.30) and above about 1.3e8 never ended. */
static void test_estimate_of_a_huge_theta_ref(void)
{
    static const float huge[] = {1e8f, -1e8f, 1e30f, -3.4e38f};
    float tb = 1.0f;
    size_t i;
    uint8_t j;
    for (i = 0; i < sizeof huge / sizeof huge[0]; ++i) {
        init_cn(0u);
        send_imu(0.0f, 0u);
        for (j = 1u; j <= NJ; ++j) send_fb(j, 0.0f, 0u);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cn_estimate(&cn, huge[i], &tb));
        TEST_ASSERT_EQUAL_FLOAT(0.0f, tb);
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, snake_wrap_angle(huge[i]), cn.e_last);
    }
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_heading_from_bus);
    RUN_TEST(test_stale_joint_uses_last_ref);
    RUN_TEST(test_stale_imu_freezes);
    RUN_TEST(test_duplicates_are_not_fresh);
    RUN_TEST(test_health_schedule_and_frames);
    RUN_TEST(test_fd_publish);
    RUN_TEST(test_refusals);
    RUN_TEST(test_init_refuses_each_field);
    RUN_TEST(test_rx_counts_malformed_frames);
    RUN_TEST(test_duplicate_imu_is_not_fresh);
    RUN_TEST(test_have_tick_each_condition);
    RUN_TEST(test_heading_wraps_both_ways);
    RUN_TEST(test_estimate_nulls_and_lockstep);
    RUN_TEST(test_rejected_references_keep_last_ref);
    RUN_TEST(test_publish_null_operands);
    RUN_TEST(test_unencodable_health_is_not_sent);
    RUN_TEST(test_estimate_of_a_huge_theta_ref);
    return UNITY_END();
}
