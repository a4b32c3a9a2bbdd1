/* SPDX-License-Identifier: MIT
 * test_can_tx.c - Unity tests of the per-tick transmit schedule
 * (snake/can_tx.h): every rule of the schedule, every refusal, and that a
 * refused call changes nothing. Firmware and Unity only (runs on the M4F too).
 */
#include <string.h>
#include "unity.h"
#include "snake/can_tx.h"

void setUp(void)
{
}
void tearDown(void)
{
}

#define CAP SNAKE_CAN_TX_MAX_FRAMES
#define NJ  9u

typedef struct {
    unsigned n_ref, n_status, n_hb;
    snake_can_status_t status;
    snake_can_heartbeat_t hb;
    uint8_t seq;
} tick_frames_t;

/* Sort a tick's frames by kind and decode them; asserts the order refs, STATUS, HEARTBEAT. */
static tick_frames_t split(const snake_can_cfg_t *cfg, const snake_can_frame_t *f, size_t n)
{
    tick_frames_t t;
    size_t i;
    int stage = 0;
    memset(&t, 0, sizeof t);
    for (i = 0; i < n; ++i) {
        uint8_t g = 0u;
        snake_can_kind_t k = snake_can_classify(cfg, &f[i], &g);
        if (k == SNAKE_CAN_KIND_REF) {
            snake_can_ref_t r;
            TEST_ASSERT_EQUAL_INT(0, stage);
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_ref(cfg, &f[i], &r));
            TEST_ASSERT_EQUAL_UINT8(t.n_ref, g);
            if (t.n_ref > 0u) TEST_ASSERT_EQUAL_UINT8(t.seq, r.seq);
            t.seq = r.seq;
            t.n_ref++;
        } else if (k == SNAKE_CAN_KIND_STATUS) {
            TEST_ASSERT_TRUE(stage < 1);
            stage = 1;
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_status(cfg, &f[i], &t.status));
            t.n_status++;
        } else {
            TEST_ASSERT_EQUAL_INT(SNAKE_CAN_KIND_HEARTBEAT, k);
            TEST_ASSERT_TRUE(stage < 2);
            stage = 2;
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_heartbeat(cfg, &f[i], &t.hb));
            t.n_hb++;
        }
    }
    return t;
}

static void refs(float *phi, unsigned n, unsigned t)
{
    unsigned j;
    for (j = 0; j < n; ++j) phi[j] = 0.01f * (float)((j + t) % 50u) - 0.2f;
}

static snake_can_tx_t fresh(uint16_t n_joints)
{
    snake_can_tx_config_t c;
    snake_can_tx_t tx;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_tx_config_default(&c, n_joints));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_tx_init(&tx, &c));
    return tx;
}

static tick_frames_t tick(snake_can_tx_t *tx, const float *phi, uint8_t mode, snake_status_t step)
{
    snake_can_frame_t f[CAP];
    size_t n = 999u;
    TEST_ASSERT_EQUAL_INT(
        SNAKE_OK, snake_can_tx_build(tx, phi, tx->cfg.can.n_joints, mode, step, f, CAP, &n));
    TEST_ASSERT_TRUE(n <= CAP);
    return split(&tx->cfg.can, f, n);
}

static void test_config_default(void)
{
    snake_can_tx_config_t c, keep;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_tx_config_default(&c, 7u));
    TEST_ASSERT_EQUAL_UINT16(SNAKE_CAN_DEFAULT_BASE_ID, c.can.base_id);
    TEST_ASSERT_EQUAL_UINT16(7u, c.can.n_joints);
    TEST_ASSERT_EQUAL_UINT16(10000u, c.period_us);
    TEST_ASSERT_EQUAL_UINT16(10u, c.status_every);
    TEST_ASSERT_EQUAL_UINT16(10u, c.heartbeat_every);
    memcpy(&keep, &c, sizeof c);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_tx_config_default(NULL, 7u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_tx_config_default(&c, 0u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_can_tx_config_default(&c, SNAKE_CAN_MAX_JOINTS + 1u));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &c, sizeof c);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_tx_config_default(&c, SNAKE_CAN_MAX_JOINTS));
}

static void test_init_refusals_change_nothing(void)
{
    snake_can_tx_config_t c, bad;
    snake_can_tx_t tx, keep;
    memset(&tx, 0x5A, sizeof tx);
    memcpy(&keep, &tx, sizeof tx);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_tx_config_default(&c, NJ));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_tx_init(NULL, &c));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_tx_init(&tx, NULL));
    bad = c;
    bad.can.base_id = SNAKE_CAN_MAX_BASE_ID + 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_tx_init(&tx, &bad));
    bad = c;
    bad.can.n_joints = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_tx_init(&tx, &bad));
    bad = c;
    bad.status_every = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_tx_init(&tx, &bad));
    bad = c;
    bad.heartbeat_every = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_tx_init(&tx, &bad));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &tx, sizeof tx);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_tx_init(&tx, &c));
    TEST_ASSERT_EQUAL_UINT32(0u, tx.tick);
    TEST_ASSERT_EQUAL_UINT32(0u, tx.sent + tx.dropped + tx.rejected);
}

/* Default periods: refs every tick, STATUS at t % 10 == 0, HEARTBEAT at t % 10 == 5. */
static void test_default_schedule(void)
{
    snake_can_tx_t tx = fresh(NJ);
    float phi[NJ];
    unsigned t, hb = 0u;
    for (t = 0u; t < 600u; ++t) {
        tick_frames_t f;
        refs(phi, NJ, t);
        f = tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK);
        TEST_ASSERT_EQUAL_UINT(3u, f.n_ref);
        TEST_ASSERT_EQUAL_UINT8(t & 0xFFu, f.seq);
        TEST_ASSERT_EQUAL_UINT(t % 10u == 0u ? 1u : 0u, f.n_status);
        TEST_ASSERT_EQUAL_UINT(t % 10u == 5u ? 1u : 0u, f.n_hb);
        if (f.n_status) {
            TEST_ASSERT_EQUAL_UINT8(SNAKE_CAN_MODE_RUN, f.status.mode);
            TEST_ASSERT_EQUAL_UINT8(NJ, f.status.n_joints);
            TEST_ASSERT_EQUAL_INT8(SNAKE_OK, f.status.last_status);
            TEST_ASSERT_EQUAL_UINT8(t & 0xFFu, f.status.ref_seq);
            TEST_ASSERT_EQUAL_UINT16(0u, f.status.tx_dropped);
            TEST_ASSERT_EQUAL_UINT16(10000u, f.status.period_us);
        }
        if (f.n_hb) {
            TEST_ASSERT_EQUAL_UINT32(t, f.hb.tick);
            TEST_ASSERT_EQUAL_UINT8(hb & 0xFFu, f.hb.counter);
            TEST_ASSERT_EQUAL_UINT8(SNAKE_CAN_PROTOCOL_VERSION, f.hb.version);
            hb++;
        }
    }
    TEST_ASSERT_EQUAL_UINT32(600u, tx.tick);
    TEST_ASSERT_EQUAL_UINT(60u, hb);
    TEST_ASSERT_EQUAL_UINT32(0u, tx.rejected);
}

static void test_other_periods(void)
{
    snake_can_tx_config_t c;
    snake_can_tx_t tx;
    float phi[1] = {0.1f};
    unsigned t;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_tx_config_default(&c, 1u));
    c.status_every = 3u;
    c.heartbeat_every = 4u;
    c.period_us = 2500u;
    c.can.base_id = 0x200u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_tx_init(&tx, &c));
    for (t = 0u; t < 24u; ++t) {
        tick_frames_t f = tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK);
        TEST_ASSERT_EQUAL_UINT(1u, f.n_ref);
        TEST_ASSERT_EQUAL_UINT(t % 3u == 0u ? 1u : 0u, f.n_status);
        TEST_ASSERT_EQUAL_UINT(t % 4u == 2u ? 1u : 0u, f.n_hb);
        if (f.n_status) TEST_ASSERT_EQUAL_UINT16(2500u, f.status.period_us);
    }
    c.status_every = 1u;
    c.heartbeat_every = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_tx_init(&tx, &c));
    for (t = 0u; t < 5u; ++t) {
        tick_frames_t f = tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK);
        TEST_ASSERT_EQUAL_UINT(1u, f.n_status);
        TEST_ASSERT_EQUAL_UINT(1u, f.n_hb);
        TEST_ASSERT_EQUAL_UINT32(t, f.hb.tick);
    }
}

static void test_status_at_once_on_mode_change(void)
{
    snake_can_tx_t tx = fresh(NJ);
    float phi[NJ];
    tick_frames_t f;
    unsigned t;
    refs(phi, NJ, 0u);
    f = tick(&tx, phi, SNAKE_CAN_MODE_INIT, SNAKE_OK); /* t = 0 */
    TEST_ASSERT_EQUAL_UINT(1u, f.n_status);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_CAN_MODE_INIT, f.status.mode);
    for (t = 1u; t < 3u; ++t)
        TEST_ASSERT_EQUAL_UINT(0u, tick(&tx, phi, SNAKE_CAN_MODE_INIT, SNAKE_OK).n_status);
    f = tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK); /* t = 3 */
    TEST_ASSERT_EQUAL_UINT(1u, f.n_status);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_CAN_MODE_RUN, f.status.mode);
    TEST_ASSERT_EQUAL_UINT8(3u, f.status.ref_seq);
    TEST_ASSERT_EQUAL_UINT(0u, tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK).n_status);
    f = tick(&tx, phi, SNAKE_CAN_MODE_STOP, SNAKE_OK); /* t = 5: STATUS and HEARTBEAT */
    TEST_ASSERT_EQUAL_UINT(1u, f.n_status);
    TEST_ASSERT_EQUAL_UINT(1u, f.n_hb);
    TEST_ASSERT_EQUAL_UINT(3u, f.n_ref);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_CAN_MODE_STOP, f.status.mode);
}

static void test_status_at_once_on_step_status_change(void)
{
    snake_can_tx_t tx = fresh(NJ);
    float phi[NJ];
    tick_frames_t f;
    refs(phi, NJ, 0u);
    (void)tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK);
    TEST_ASSERT_EQUAL_UINT(0u, tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK).n_status);
    f = tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_E_NOT_FOUND); /* t = 2 */
    TEST_ASSERT_EQUAL_UINT(1u, f.n_status);
    TEST_ASSERT_EQUAL_UINT(3u, f.n_ref); /* the references still go out */
    TEST_ASSERT_EQUAL_INT8(SNAKE_E_NOT_FOUND, f.status.last_status);
    TEST_ASSERT_EQUAL_UINT(0u, tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_E_NOT_FOUND).n_status);
    f = tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_E_FULL); /* another failure: a change */
    TEST_ASSERT_EQUAL_UINT(1u, f.n_status);
    TEST_ASSERT_EQUAL_INT8(SNAKE_E_FULL, f.status.last_status);
    f = tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK); /* back to OK: reported at once too */
    TEST_ASSERT_EQUAL_UINT(1u, f.n_status);
    TEST_ASSERT_EQUAL_INT8(SNAKE_OK, f.status.last_status);
    TEST_ASSERT_EQUAL_UINT32(0u, tx.rejected);
}

static void test_rejected_references(void)
{
    snake_can_tx_t tx = fresh(NJ);
    float phi[NJ];
    tick_frames_t f;
    refs(phi, NJ, 0u);
    (void)tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK);
    phi[4] = NAN;
    f = tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK); /* t = 1: no refs, STATUS at once */
    TEST_ASSERT_EQUAL_UINT(0u, f.n_ref);
    TEST_ASSERT_EQUAL_UINT(1u, f.n_status);
    TEST_ASSERT_EQUAL_INT8(SNAKE_E_NONFINITE, f.status.last_status);
    TEST_ASSERT_EQUAL_UINT8(1u, f.status.ref_seq);
    TEST_ASSERT_EQUAL_UINT32(1u, tx.rejected);
    phi[4] = 3.3f;
    f = tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK); /* t = 2: out of range */
    TEST_ASSERT_EQUAL_UINT(0u, f.n_ref);
    TEST_ASSERT_EQUAL_UINT(1u, f.n_status);
    TEST_ASSERT_EQUAL_INT8(SNAKE_E_RANGE, f.status.last_status);
    phi[4] = 0.0f;
    f = tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK); /* t = 3: Seq shows the gap */
    TEST_ASSERT_EQUAL_UINT(3u, f.n_ref);
    TEST_ASSERT_EQUAL_UINT8(3u, f.seq);
    TEST_ASSERT_EQUAL_UINT(1u, f.n_status);
    TEST_ASSERT_EQUAL_INT8(SNAKE_OK, f.status.last_status);
    TEST_ASSERT_EQUAL_UINT32(2u, tx.rejected);
    /* A failed step wins over the encoder's complaint. */
    phi[0] = INFINITY;
    f = tick(&tx, phi, SNAKE_CAN_MODE_FAULT, SNAKE_E_SINGULAR);
    TEST_ASSERT_EQUAL_UINT(0u, f.n_ref);
    TEST_ASSERT_EQUAL_INT8(SNAKE_E_SINGULAR, f.status.last_status);
    TEST_ASSERT_EQUAL_UINT8(SNAKE_CAN_MODE_FAULT, f.status.mode);
    TEST_ASSERT_EQUAL_UINT32(3u, tx.rejected);
}

static void test_build_refusals_change_nothing(void)
{
    snake_can_tx_t tx = fresh(NJ), keep;
    snake_can_frame_t f[CAP + 1u], fkeep[CAP + 1u];
    float phi[NJ];
    size_t n = 12345u;
    refs(phi, NJ, 0u);
    (void)tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK);
    memset(f, 0xA5, sizeof f);
    memcpy(fkeep, f, sizeof f);
    memcpy(&keep, &tx, sizeof tx);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                          snake_can_tx_build(NULL, phi, NJ, 1u, SNAKE_OK, f, CAP, &n));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                          snake_can_tx_build(&tx, NULL, NJ, 1u, SNAKE_OK, f, CAP, &n));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                          snake_can_tx_build(&tx, phi, NJ, 1u, SNAKE_OK, NULL, CAP, &n));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                          snake_can_tx_build(&tx, phi, NJ, 1u, SNAKE_OK, f, CAP, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_can_tx_build(&tx, phi, NJ, 1u, SNAKE_OK, f, CAP - 1u, &n));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_can_tx_build(&tx, phi, NJ - 1u, 1u, SNAKE_OK, f, CAP, &n));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_tx_build(&tx, phi, NJ, SNAKE_CAN_MODE_MAX + 1u,
                                                            SNAKE_OK, f, CAP, &n));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_can_tx_build(&tx, phi, NJ, 1u, (snake_status_t)1, f, CAP, &n));
    TEST_ASSERT_EQUAL_INT(
        SNAKE_E_RANGE,
        snake_can_tx_build(&tx, phi, NJ, 1u, (snake_status_t)(SNAKE_E_IO - 1), f, CAP, &n));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &tx, sizeof tx);
    tx.cfg.status_every = 0u; /* a corrupted state is refused, not divided by */
    memcpy(&keep, &tx, sizeof tx);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_can_tx_build(&tx, phi, NJ, 1u, SNAKE_OK, f, CAP, &n));
    tx.cfg.status_every = 10u;
    tx.cfg.can.n_joints = 64u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_can_tx_build(&tx, phi, 64u, 1u, SNAKE_OK, f, CAP, &n));
    TEST_ASSERT_EQUAL_UINT(12345u, (unsigned)n);
    TEST_ASSERT_EQUAL_MEMORY(fkeep, f, sizeof f);
}

/* The largest tick: 63 joints, STATUS and HEARTBEAT together fill every slot. */
static void test_max_frames(void)
{
    snake_can_tx_t tx = fresh(SNAKE_CAN_MAX_JOINTS);
    snake_can_frame_t f[CAP];
    float phi[SNAKE_CAN_MAX_JOINTS];
    size_t n = 0u;
    unsigned t;
    refs(phi, SNAKE_CAN_MAX_JOINTS, 0u);
    for (t = 0u; t < 5u; ++t) (void)tick(&tx, phi, SNAKE_CAN_MODE_RUN, SNAKE_OK);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_tx_build(&tx, phi, SNAKE_CAN_MAX_JOINTS,
                                                       SNAKE_CAN_MODE_STOP, SNAKE_OK, f, CAP, &n));
    TEST_ASSERT_EQUAL_UINT(SNAKE_CAN_TX_MAX_FRAMES, (unsigned)n);
    TEST_ASSERT_EQUAL_UINT32(0x100u + SNAKE_CAN_OFS_STATUS, f[n - 2u].id);
    TEST_ASSERT_EQUAL_UINT32(0x100u + SNAKE_CAN_OFS_HEARTBEAT, f[n - 1u].id);
}

typedef struct {
    unsigned calls;
    unsigned refuse_from; /* refuse every call from this one on */
} port_ctx_t;

static snake_status_t port_send(void *ctx, const snake_can_frame_t *frame)
{
    port_ctx_t *p = (port_ctx_t *)ctx;
    (void)frame;
    p->calls++;
    return p->calls > p->refuse_from ? SNAKE_E_IO : SNAKE_OK;
}

static void test_publish_counts(void)
{
    snake_can_tx_t tx = fresh(NJ);
    port_ctx_t ctx = {0u, 1000u};
    snake_can_port_t port;
    float phi[NJ];
    snake_can_frame_t f[CAP];
    size_t n = 0u;
    tick_frames_t tf;
    port.ctx = &ctx;
    port.send = port_send;
    refs(phi, NJ, 0u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_can_tx_publish(&tx, &port, phi, NJ, SNAKE_CAN_MODE_RUN, SNAKE_OK));
    TEST_ASSERT_EQUAL_UINT(4u, ctx.calls); /* 3 refs + STATUS */
    TEST_ASSERT_EQUAL_UINT32(4u, tx.sent);
    ctx.refuse_from = 5u; /* the next tick's 2nd frame on: refused */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO,
                          snake_can_tx_publish(&tx, &port, phi, NJ, SNAKE_CAN_MODE_RUN, SNAKE_OK));
    TEST_ASSERT_EQUAL_UINT(7u, ctx.calls); /* every frame was still tried */
    TEST_ASSERT_EQUAL_UINT32(5u, tx.sent);
    TEST_ASSERT_EQUAL_UINT32(2u, tx.dropped);
    TEST_ASSERT_EQUAL_UINT32(2u, tx.tick);
    /* TxDropped in the next STATUS, saturating at 65535. */
    tf = tick(&tx, phi, SNAKE_CAN_MODE_STOP, SNAKE_OK);
    TEST_ASSERT_EQUAL_UINT16(2u, tf.status.tx_dropped);
    tx.dropped = 70000u;
    TEST_ASSERT_EQUAL_INT(
        SNAKE_OK, snake_can_tx_build(&tx, phi, NJ, SNAKE_CAN_MODE_RUN, SNAKE_OK, f, CAP, &n));
    tf = split(&tx.cfg.can, f, n);
    TEST_ASSERT_EQUAL_UINT(1u, tf.n_status);
    TEST_ASSERT_EQUAL_UINT16(65535u, tf.status.tx_dropped);
}

static void test_publish_refusals_change_nothing(void)
{
    snake_can_tx_t tx = fresh(NJ), keep;
    port_ctx_t ctx = {0u, 1000u};
    snake_can_port_t port, no_send;
    float phi[NJ];
    port.ctx = &ctx;
    port.send = port_send;
    no_send.ctx = &ctx;
    no_send.send = NULL;
    refs(phi, NJ, 0u);
    memcpy(&keep, &tx, sizeof tx);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_tx_publish(&tx, NULL, phi, NJ, 1u, SNAKE_OK));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_tx_publish(&tx, &no_send, phi, NJ, 1u, SNAKE_OK));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_tx_publish(NULL, &port, phi, NJ, 1u, SNAKE_OK));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_tx_publish(&tx, &port, NULL, NJ, 1u, SNAKE_OK));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_can_tx_publish(&tx, &port, phi, NJ + 1u, 1u, SNAKE_OK));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_tx_publish(&tx, &port, phi, NJ, 9u, SNAKE_OK));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &tx, sizeof tx);
    TEST_ASSERT_EQUAL_UINT(0u, ctx.calls);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_config_default);
    RUN_TEST(test_init_refusals_change_nothing);
    RUN_TEST(test_default_schedule);
    RUN_TEST(test_other_periods);
    RUN_TEST(test_status_at_once_on_mode_change);
    RUN_TEST(test_status_at_once_on_step_status_change);
    RUN_TEST(test_rejected_references);
    RUN_TEST(test_build_refusals_change_nothing);
    RUN_TEST(test_max_frames);
    RUN_TEST(test_publish_counts);
    RUN_TEST(test_publish_refusals_change_nothing);
    return UNITY_END();
}
