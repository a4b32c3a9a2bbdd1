/* SPDX-License-Identifier: MIT
 * test_joint_node.c - Unity tests of the joint node (snake/joint_node.h):
 * its slot, refusals (protocol version, joint count, markers), the
 * watchdog's SAFE_HOLD at t_hold and LIMP at t_limp, recovery, duplicates
 * and reordering, the joint limit, FD references, and the feedback frame.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "unity.h"
#include "snake/joint_node.h"

void setUp(void)
{
}
void tearDown(void)
{
}

#define NJ 9u

static snake_jn_t jn;

static void init_node(uint8_t joint)
{
    snake_jc_config_t jc = {10.0f, 1.0f, 20.0f};
    snake_jn_config_t c;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_config_default(&c, joint, NJ, &jc));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_init(&jn, &c));
}

/* The classical reference frames of one tick, delivered to the node. */
static void deliver(uint8_t seq, float value)
{
    snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    float phi[NJ];
    snake_can_frame_t f[3];
    snake_canfd_frame_t fd;
    size_t n = 0u, i;
    for (i = 0; i < NJ; ++i) phi[i] = value + 0.001f * (float)i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs(&c, seq, phi, f, 3u, &n));
    for (i = 0; i < n; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_canfd_from_classic(&f[i], &fd));
        (void)snake_jn_rx(&jn, &fd);
    }
}

static float step(void)
{
    float u = -99.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_step(&jn, 0.0f, 0.0f, &u));
    return u;
}

static void test_config(void)
{
    snake_jc_config_t jc = {10.0f, 1.0f, 20.0f};
    snake_jn_config_t c, keep;
    memset(&keep, 0x11, sizeof keep);
    c = keep;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_config_default(&c, 0u, NJ, &jc));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_config_default(&c, 10u, NJ, &jc));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_config_default(&c, 1u, NJ, NULL));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &c, sizeof c);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_config_default(&c, 4u, NJ, &jc));
    TEST_ASSERT_EQUAL_UINT16(5u, c.t_hold);
    TEST_ASSERT_EQUAL_UINT16(50u, c.t_limp);
    c.t_limp = 5u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_config_check(&c));
    c.t_limp = 50u;
    c.joint_limit = 4.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_config_check(&c));
    c.joint_limit = 1.0f;
    c.jc.u_max = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_init(&jn, &c));
}

static void test_limp_before_first_ref_then_ok(void)
{
    init_node(5u);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, step());
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_LIMP, jn.state);
    deliver(0u, 0.5f);
    TEST_ASSERT_TRUE(snake_jn_has_ref(&jn, 0u));
    TEST_ASSERT_FALSE(snake_jn_has_ref(&jn, 1u));
    /* joint 5 is slot 4 of the tick: 0.5 + 0.004; u = kp * ref */
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, 10.0f * 0.504f, step());
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_OK, jn.state);
    TEST_ASSERT_FALSE(snake_jn_has_ref(&jn, 0u));
}

static void test_watchdog_hold_limp_recover(void)
{
    int k;
    float u_ok;
    init_node(1u);
    deliver(10u, 0.2f);
    u_ok = step();
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 2.0f, u_ok);
    for (k = 1; k <= 60; ++k) {
        float u = step();
        if (k < 5) {
            TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_STALE_REF, jn.state);
            TEST_ASSERT_EQUAL_FLOAT(u_ok, u);
        } else if (k < 50) {
            TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_SAFE_HOLD, jn.state); /* holds the last reference */
            TEST_ASSERT_EQUAL_FLOAT(u_ok, u);
        } else {
            TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_LIMP, jn.state);
            TEST_ASSERT_EQUAL_FLOAT(0.0f, u);
        }
    }
    /* a Seq far "behind" after a long blackout is still taken */
    deliver(200u, -0.1f);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, -1.0f, step());
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_OK, jn.state);
}

static void test_duplicates_and_old_frames(void)
{
    init_node(2u);
    deliver(5u, 0.1f);
    (void)step();
    deliver(5u, 0.3f); /* duplicate Seq */
    (void)step();
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_STALE_REF, jn.state);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.101f, jn.ref);
    deliver(4u, 0.3f); /* older */
    (void)step();
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_STALE_REF, jn.state);
    TEST_ASSERT_EQUAL_UINT32(2u, jn.refs_old);
    deliver(6u, 0.3f);
    (void)step();
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_OK, jn.state);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.301f, jn.ref);
}

static void test_joint_limit(void)
{
    snake_jc_config_t jc = {10.0f, 0.0f, 1e6f};
    snake_jn_config_t c;
    float u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_config_default(&c, 1u, NJ, &jc));
    c.joint_limit = 0.5f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_init(&jn, &c));
    deliver(1u, 2.0f);
    TEST_ASSERT_EQUAL_FLOAT(0.5f, jn.ref);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_step(&jn, 0.0f, 0.0f, &u));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 5.0f, u);
    deliver(2u, -3.0f);
    TEST_ASSERT_EQUAL_FLOAT(-0.5f, jn.ref);
}

static void test_refusals(void)
{
    snake_can_cfg_t other = {SNAKE_CAN_DEFAULT_BASE_ID, 8u};
    snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    snake_can_heartbeat_t hb = {5u, 0u, 0u};
    snake_can_frame_t f[3], hf;
    snake_canfd_frame_t fd;
    float phi[NJ] = {0};
    size_t n = 0u;
    init_node(1u);
    /* another joint count */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs(&other, 1u, phi, f, 3u, &n));
    (void)snake_canfd_from_classic(&f[0], &fd);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_rx(&jn, &fd));
    TEST_ASSERT_EQUAL_UINT32(1u, jn.refs_refused);
    TEST_ASSERT_EQUAL_UINT8(0u, jn.have_ref);
    /* a group that is not this node's slot: ignored */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs(&c, 1u, phi, f, 3u, &n));
    (void)snake_canfd_from_classic(&f[1], &fd);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_jn_rx(&jn, &fd));
    /* a heartbeat of another protocol version: FAULT, refs refused */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_heartbeat(&c, &hb, &hf));
    hf.data[5] = 1u;
    (void)snake_canfd_from_classic(&hf, &fd);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_rx(&jn, &fd));
    deliver(2u, 0.4f);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, step());
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_FAULT, jn.state);
    hf.data[5] = SNAKE_CAN_PROTOCOL_VERSION;
    (void)snake_canfd_from_classic(&hf, &fd);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_rx(&jn, &fd));
    deliver(3u, 0.4f);
    (void)step();
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_OK, jn.state);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_rx(&jn, NULL));
}

static void test_nonfinite_measurement(void)
{
    float u = 5.0f;
    init_node(1u);
    deliver(0u, 0.3f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_jn_step(&jn, 0.0f / 0.0f, 0.0f, &u));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, u);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_FAULT, jn.state);
}

static void test_fd_refs(void)
{
    snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    float phi[NJ] = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f};
    snake_canfd_frame_t f[3];
    size_t n = 0u;
    init_node(9u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs_fd(&c, 3u, phi, f, 3u, &n));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_rx(&jn, &f[0]));
    TEST_ASSERT_TRUE(snake_jn_has_ref(&jn, 3u));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.9f, jn.ref);
}

static void test_feedback_frame(void)
{
    snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    snake_canfd_frame_t f;
    snake_can_fb_t fb;
    float u;
    init_node(3u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_feedback(&jn, 0.25f, 1.5f, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_fb(&c, &f, &fb));
    TEST_ASSERT_EQUAL_UINT8(3u, fb.joint);
    TEST_ASSERT_EQUAL_UINT8(1u, fb.no_ref);
    TEST_ASSERT_EQUAL_UINT8(0u, fb.counter);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_LIMP, fb.state);
    deliver(77u, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_step(&jn, 0.25f, 1.5f, &u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_feedback(&jn, 0.25f, 1.5f, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_fb(&c, &f, &fb));
    TEST_ASSERT_EQUAL_UINT8(0u, fb.no_ref);
    TEST_ASSERT_EQUAL_UINT8(1u, fb.counter);
    TEST_ASSERT_EQUAL_UINT8(77u, fb.ref_seq);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_OK, fb.state);
    TEST_ASSERT_FLOAT_WITHIN(0.5e-3f, u, fb.torque);
    TEST_ASSERT_FLOAT_WITHIN(0.5e-4f, 0.25f, fb.phi);
    /* an angle the frame cannot carry: sent as 0, FAULT */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_feedback(&jn, 5.0f, 0.0f, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_fb(&c, &f, &fb));
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_FAULT, fb.state);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, fb.phi);
}

static snake_jn_t jn_keep;

/* One field of a valid configuration out of range or non-finite: the exact
 * status from the check and from init, the node as it was. */
static void test_config_refuses_each_field(void)
{
    static const struct {
        size_t off;
        float v;
        int st;
    } floats[] = {
        {offsetof(snake_jn_config_t, joint_limit), NAN, SNAKE_E_NONFINITE},
        {offsetof(snake_jn_config_t, joint_limit), 0.0f, SNAKE_E_RANGE},
        {offsetof(snake_jn_config_t, joint_limit), -0.5f, SNAKE_E_RANGE},
        {offsetof(snake_jn_config_t, jc.kp), NAN, SNAKE_E_NONFINITE},
        {offsetof(snake_jn_config_t, jc.u_max), 0.0f, SNAKE_E_RANGE},
    };
    static const struct {
        size_t off;
        uint16_t v;
    } u16s[] = {{offsetof(snake_jn_config_t, can.base_id), SNAKE_CAN_BUS_MAX_BASE_ID + 1u},
                {offsetof(snake_jn_config_t, can.n_joints), 0u},
                {offsetof(snake_jn_config_t, t_hold), 0u},
                {offsetof(snake_jn_config_t, t_limp), SNAKE_JN_DEFAULT_T_HOLD}};
    static const uint8_t joints[] = {0u, NJ + 1u};
    snake_jn_config_t bad;
    size_t i;
    init_node(4u);
    deliver(3u, 0.2f);
    (void)step();
    memcpy(&jn_keep, &jn, sizeof jn);
    for (i = 0; i < sizeof floats / sizeof floats[0]; ++i) {
        bad = jn_keep.cfg;
        memcpy((char *)&bad + floats[i].off, &floats[i].v, sizeof(float));
        TEST_ASSERT_EQUAL_INT(floats[i].st, snake_jn_config_check(&bad));
        TEST_ASSERT_EQUAL_INT(floats[i].st, snake_jn_init(&jn, &bad));
    }
    for (i = 0; i < sizeof u16s / sizeof u16s[0]; ++i) {
        bad = jn_keep.cfg;
        memcpy((char *)&bad + u16s[i].off, &u16s[i].v, sizeof(uint16_t));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_config_check(&bad));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_init(&jn, &bad));
    }
    for (i = 0; i < sizeof joints; ++i) {
        bad = jn_keep.cfg;
        bad.joint = joints[i];
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_init(&jn, &bad));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_config_check(NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_init(&jn, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_init(NULL, &jn_keep.cfg));
    TEST_ASSERT_EQUAL_MEMORY(&jn_keep, &jn, sizeof jn);
}

/* snake_jn_config_default: a NULL output, 64 joints, gains that are
 * non-finite or out of range: the exact status, the output untouched. */
static void test_config_default_refusals(void)
{
    static const snake_jc_config_t bad_jc[] = {{NAN, 1.0f, 20.0f}, {10.0f, -1.0f, 20.0f}};
    static const int bad_st[] = {SNAKE_E_NONFINITE, SNAKE_E_RANGE};
    snake_jc_config_t jc = {10.0f, 1.0f, 20.0f};
    snake_jn_config_t c, keep;
    size_t i;
    memset(&keep, 0x11, sizeof keep);
    c = keep;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_config_default(NULL, 1u, NJ, &jc));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_jn_config_default(&c, 1u, SNAKE_CAN_MAX_JOINTS + 1u, &jc));
    for (i = 0; i < sizeof bad_st / sizeof bad_st[0]; ++i)
        TEST_ASSERT_EQUAL_INT(bad_st[i], snake_jn_config_default(&c, 1u, NJ, &bad_jc[i]));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &c, sizeof c);
}

/* Frames the node cannot take: a heartbeat marked FD or short, a classical
 * reference marked FD, an FD reference of 63 bytes, a frame of no kind for
 * the node (STATUS, feedback): the exact status; every frame refused with
 * SNAKE_E_RANGE (a heartbeat, or a reference frame of the node's group) is
 * counted in refs_refused, nothing else changes. */
static snake_canfd_frame_t bad_rx[6];

static void test_rx_refuses_malformed_frames(void)
{
    static const int st[] = {SNAKE_E_RANGE, SNAKE_E_RANGE,     SNAKE_E_RANGE,
                             SNAKE_E_RANGE, SNAKE_E_NOT_FOUND, SNAKE_E_NOT_FOUND};
    static const uint32_t refused[] = {1u, 1u, 1u, 1u, 0u, 0u};
    snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    snake_can_heartbeat_t hb = {5u, 0u, 0u};
    snake_can_frame_t cf, rf[3];
    float phi[NJ] = {0};
    size_t n = 0u, i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_heartbeat(&c, &hb, &cf));
    (void)snake_canfd_from_classic(&cf, &bad_rx[0]);
    bad_rx[0].flags = SNAKE_CANFD_FDF;
    (void)snake_canfd_from_classic(&cf, &bad_rx[1]);
    bad_rx[1].len = 7u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs(&c, 1u, phi, rf, 3u, &n));
    (void)snake_canfd_from_classic(&rf[0], &bad_rx[2]);
    bad_rx[2].flags = SNAKE_CANFD_FDF;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs_fd(&c, 1u, phi, &bad_rx[3], 1u, &n));
    bad_rx[3].len = SNAKE_CANFD_MAX_LEN - 1u;
    bad_rx[4] = bad_rx[3];
    bad_rx[4].id = SNAKE_CAN_DEFAULT_BASE_ID + SNAKE_CAN_OFS_STATUS;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_feedback(&jn, 0.0f, 0.0f, &bad_rx[5]));
    for (i = 0; i < sizeof st / sizeof st[0]; ++i) {
        init_node(1u);
        memcpy(&jn_keep, &jn, sizeof jn);
        TEST_ASSERT_EQUAL_INT(st[i], snake_jn_rx(&jn, &bad_rx[i]));
        TEST_ASSERT_EQUAL_UINT32(refused[i], jn.refs_refused);
        jn.refs_refused = 0u;
        TEST_ASSERT_EQUAL_MEMORY(&jn_keep, &jn, sizeof jn);
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_rx(NULL, &bad_rx[0]));
}

static void expect_fresh_ref(uint8_t seq, float value)
{
    TEST_ASSERT_TRUE(snake_jn_has_ref(&jn, seq));
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, value, jn.ref);
}

/* Joint 40 of 63 is in FD group 1: group 0 is not its frame. */
static void test_fd_group_of_another_node_is_ignored(void)
{
    snake_jc_config_t jc = {10.0f, 1.0f, 20.0f};
    snake_jn_config_t c;
    static float phi[SNAKE_CAN_MAX_JOINTS];
    static snake_canfd_frame_t f[3];
    size_t n = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_config_default(&c, 40u, SNAKE_CAN_MAX_JOINTS, &jc));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_init(&jn, &c));
    phi[39] = 0.25f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_encode_refs_fd(&c.can, 8u, phi, f, 3u, &n));
    memcpy(&jn_keep, &jn, sizeof jn);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_jn_rx(&jn, &f[0]));
    TEST_ASSERT_EQUAL_MEMORY(&jn_keep, &jn, sizeof jn);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_rx(&jn, &f[1]));
    expect_fresh_ref(8u, 0.25f);
}

/* After t_hold ticks of silence a Seq behind is taken, but the same Seq
 * again is still a duplicate: the hold goes on, the reference unchanged. */
static void test_same_seq_after_hold_is_a_duplicate(void)
{
    int k;
    init_node(1u);
    deliver(20u, 0.2f);
    for (k = 0; k < 6; ++k) (void)step();
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_SAFE_HOLD, jn.state);
    deliver(20u, 0.4f);
    TEST_ASSERT_EQUAL_UINT32(1u, jn.refs_old);
    TEST_ASSERT_FALSE(snake_jn_has_ref(&jn, 20u));
    (void)step();
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_SAFE_HOLD, jn.state);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.2f, jn.ref);
    deliver(19u, 0.4f);
    expect_fresh_ref(19u, 0.4f);
}

/* A blackout longer than 65535 ticks: since_ref stops at 0xFFFF (it does
 * not wrap to a small age), the node stays LIMP, and recovers on a reference. */
static void test_since_ref_saturates(void)
{
    uint32_t k;
    init_node(1u);
    deliver(1u, 0.1f);
    (void)step();
    for (k = 0; k < 70000u; ++k) (void)step();
    TEST_ASSERT_EQUAL_UINT16(0xFFFFu, jn.since_ref);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_LIMP, jn.state);
    TEST_ASSERT_EQUAL_UINT32(70001u, jn.ticks);
    deliver(2u, 0.1f);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 1.0f, step());
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_OK, jn.state);
}

/* NULL arguments of step, feedback and has_ref: refused, node untouched; a
 * non-finite velocity faults that step only; feedback sends it as 0, and a
 * non-finite angle as 0 with FAULT. */
static void test_step_feedback_null_and_nonfinite(void)
{
    snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    snake_canfd_frame_t f, keep;
    snake_can_fb_t fb;
    float u = 5.0f;
    init_node(2u);
    deliver(1u, 0.1f);
    memcpy(&jn_keep, &jn, sizeof jn);
    memset(&f, 0x5A, sizeof f);
    keep = f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_step(NULL, 0.0f, 0.0f, &u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_step(&jn, 0.0f, 0.0f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_feedback(NULL, 0.0f, 0.0f, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jn_feedback(&jn, 0.0f, 0.0f, NULL));
    TEST_ASSERT_EQUAL_INT(0, snake_jn_has_ref(NULL, 1u));
    TEST_ASSERT_EQUAL_MEMORY(&jn_keep, &jn, sizeof jn);
    TEST_ASSERT_EQUAL_MEMORY(&keep, &f, sizeof f);
    TEST_ASSERT_EQUAL_FLOAT(5.0f, u);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_jn_step(&jn, 0.0f, INFINITY, &u));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, u);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_FAULT, jn.state);
    /* the fault is of that sample only: the next finite one holds the reference */
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 10.0f * 0.101f, step());
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_feedback(&jn, 0.1f, NAN, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_fb(&c, &f, &fb));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, fb.phi_dot);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_STALE_REF, fb.state);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jn_feedback(&jn, NAN, 0.5f, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_fb(&c, &f, &fb));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, fb.phi);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_FAULT, fb.state);
}

/* A node whose configuration was corrupted after init (gains that the
 * controller refuses, a joint number beyond the bus): the step puts out no
 * torque; the feedback is refused and the frame and counter kept. */
static void test_corrupted_node_config(void)
{
    snake_canfd_frame_t f, keep;
    init_node(3u);
    deliver(1u, 0.3f);
    jn.cfg.jc.u_max = 0.0f;
    TEST_ASSERT_EQUAL_FLOAT(0.0f, step());
    TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_OK, jn.state);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, jn.torque);
    jn.cfg.joint = NJ + 1u;
    memcpy(&jn_keep, &jn, sizeof jn);
    memset(&f, 0x5A, sizeof f);
    keep = f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jn_feedback(&jn, 0.0f, 0.0f, &f));
    TEST_ASSERT_EQUAL_MEMORY(&jn_keep, &jn, sizeof jn);
    TEST_ASSERT_EQUAL_MEMORY(&keep, &f, sizeof f);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_config);
    RUN_TEST(test_limp_before_first_ref_then_ok);
    RUN_TEST(test_watchdog_hold_limp_recover);
    RUN_TEST(test_duplicates_and_old_frames);
    RUN_TEST(test_joint_limit);
    RUN_TEST(test_refusals);
    RUN_TEST(test_nonfinite_measurement);
    RUN_TEST(test_fd_refs);
    RUN_TEST(test_feedback_frame);
    RUN_TEST(test_config_refuses_each_field);
    RUN_TEST(test_config_default_refusals);
    RUN_TEST(test_rx_refuses_malformed_frames);
    RUN_TEST(test_fd_group_of_another_node_is_ignored);
    RUN_TEST(test_same_seq_after_hold_is_a_duplicate);
    RUN_TEST(test_since_ref_saturates);
    RUN_TEST(test_step_feedback_null_and_nonfinite);
    RUN_TEST(test_corrupted_node_config);
    return UNITY_END();
}
