/* SPDX-License-Identifier: MIT
 * test_socketcan_port.c - the SocketCAN host port and the simulator glue on
 * whatever kernel this is. Without CAN (or without the interface) opening
 * must fail with a clear message; every send path must count, never crash.
 * With SNAKE_TEST_CAN_IFACE set (the vcan suite sets it to an up vcan), a
 * frame is also sent and received back through a second socket.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include "unity.h"
#include "socketcan_port.h"
#include "sim_can.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static void test_missing_interface_gives_clear_error(void)
{
    snake_socketcan_t s;
    char err[256] = "";
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO,
                          snake_socketcan_open(&s, "snakenoexist0", 1, err, sizeof err));
    TEST_ASSERT_EQUAL_INT(-1, s.fd);
    TEST_ASSERT_TRUE_MESSAGE(strstr(err, "this kernel has no CAN support (CONFIG_CAN)") != NULL ||
                                 strstr(err, "no such CAN interface") != NULL,
                             err);
    TEST_ASSERT_NOT_NULL(strstr(err, "snakenoexist0"));
    snake_socketcan_close(&s); /* closing a never-opened port is fine */
}

static void test_bad_arguments(void)
{
    snake_socketcan_t s;
    char err[256] = "";
    char longname[64];
    memset(longname, 'x', sizeof longname - 1u);
    longname[sizeof longname - 1u] = '\0';
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_socketcan_open(NULL, "vcan0", 1, err, sizeof err));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_socketcan_open(&s, NULL, 1, err, sizeof err));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_socketcan_open(&s, "", 1, NULL, 0u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_socketcan_open(&s, longname, 1, err, sizeof err));
    TEST_ASSERT_NOT_NULL(strstr(err, "too long"));
    /* a message that does not fit is cut, and still terminated */
    {
        char small[12];
        memset(small, 'z', sizeof small);
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                              snake_socketcan_open(&s, longname, 1, small, sizeof small));
        TEST_ASSERT_EQUAL_UINT((unsigned)(sizeof small - 1u), (unsigned)strlen(small));
    }
}

static void test_send_on_closed_port_counts(void)
{
    snake_socketcan_t s;
    snake_can_port_t p;
    snake_can_frame_t f;
    memset(&s, 0, sizeof s);
    s.fd = -1;
    memset(&f, 0, sizeof f);
    f.id = 0x123u;
    f.dlc = 8u;
    p = snake_socketcan_port(&s);
    TEST_ASSERT_EQUAL_PTR(&s, p.ctx);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO, p.send(p.ctx, &f));
    TEST_ASSERT_EQUAL_UINT64(1u, s.errors);
    f.id = 0x800u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, p.send(p.ctx, &f));
    f.id = 0x1u;
    f.dlc = 9u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, p.send(p.ctx, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, p.send(NULL, &f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, p.send(p.ctx, NULL));
}

static void test_errno_hints(void)
{
    TEST_ASSERT_EQUAL_STRING("this kernel has no CAN support (CONFIG_CAN)",
                             snake_socketcan_errno_hint(EAFNOSUPPORT));
    TEST_ASSERT_EQUAL_STRING("no such CAN interface", snake_socketcan_errno_hint(ENODEV));
    TEST_ASSERT_EQUAL_STRING("CAN transmit queue full", snake_socketcan_errno_hint(ENOBUFS));
}

static void test_sim_can_open_errors(void)
{
    sim_can_t s;
    char err[256] = "";
    float phi[3] = {0.0f, 0.0f, 0.0f};
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, sim_can_open(&s, "vcan0", 0x100u, 64u, err, sizeof err));
    TEST_ASSERT_NOT_NULL(strstr(err, "n_joints 64 outside 1..63"));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, sim_can_open(&s, "vcan0", 0x7FFu, 3u, err, sizeof err));
    TEST_ASSERT_NOT_NULL(strstr(err, "base id"));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO,
                          sim_can_open(&s, "snakenoexist0", 0x100u, 3u, err, sizeof err));
    TEST_ASSERT_NOT_NULL(strstr(err, "CAN"));
    (void)sim_can_publish(&s, phi, 3u, 1u, SNAKE_OK); /* on a failed open: a no-op, no crash */
    TEST_ASSERT_EQUAL_UINT64(0u, s.sent);
    sim_can_close(&s);
    sim_can_close(&s);
    (void)sim_can_publish(NULL, phi, 3u, 1u, SNAKE_OK);
}

/* A frame sent on vcan is in the receiver's queue when the send returns:
 * the receive time-out only guards against a hang (a loaded machine
 * never comes near it). */
#define RX_GUARD_MS 60000

static void test_live_interface(void)
{
    const char *iface = getenv("SNAKE_TEST_CAN_IFACE");
    sim_can_t tx;
    snake_socketcan_t rx;
    snake_can_frame_t f;
    char err[256] = "";
    float phi[4] = {0.1f, -0.2f, 0.3f, 1.5f};
    snake_can_cfg_t cfg = {0x100u, 4u};
    snake_can_ref_t r;
    unsigned got_ref = 0u, got_status = 0u, i;
    if (iface == NULL || iface[0] == '\0') {
        TEST_IGNORE_MESSAGE("SNAKE_TEST_CAN_IFACE not set (the vcan suite runs this part)");
    }
    TEST_ASSERT_EQUAL_INT_MESSAGE(SNAKE_OK, snake_socketcan_open(&rx, iface, 1, err, sizeof err),
                                  err);
    TEST_ASSERT_EQUAL_INT_MESSAGE(SNAKE_OK, sim_can_open(&tx, iface, 0x100u, 4u, err, sizeof err),
                                  err);
    (void)sim_can_publish(&tx, phi, 4u, 1u, SNAKE_OK); /* 2 reference frames + status */
    TEST_ASSERT_EQUAL_UINT64(3u, tx.sent);
    TEST_ASSERT_EQUAL_UINT64(0u, tx.dropped);
    for (i = 0; i < 3u; ++i) {
        TEST_ASSERT_EQUAL_INT(1, snake_socketcan_recv(&rx, &f, RX_GUARD_MS));
        if (snake_can_decode_ref(&cfg, &f, &r) == SNAKE_OK) {
            got_ref++;
            if (r.group == 0u) {
                TEST_ASSERT_FLOAT_WITHIN(1e-4f, -0.2f, r.phi[1]);
            }
        } else if (snake_can_classify(&cfg, &f, NULL) == SNAKE_CAN_KIND_STATUS) {
            got_status++;
        }
    }
    TEST_ASSERT_EQUAL_UINT(2u, got_ref);
    TEST_ASSERT_EQUAL_UINT(1u, got_status);
    TEST_ASSERT_EQUAL_INT(0, snake_socketcan_recv(&rx, &f, 50));

    /* A tick with a NaN reference: no reference frames, the sequence number
     * is used up, and a STATUS frame reports SNAKE_E_NONFINITE at once. */
    {
        volatile float zero = 0.0f;
        snake_can_status_t st;
        phi[2] = zero / zero;
        (void)sim_can_publish(&tx, phi, 4u, 1u, SNAKE_OK);
        TEST_ASSERT_EQUAL_UINT64(1u, tx.rejected);
        TEST_ASSERT_EQUAL_INT(1, snake_socketcan_recv(&rx, &f, RX_GUARD_MS));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_status(&cfg, &f, &st));
        TEST_ASSERT_EQUAL_INT8(SNAKE_E_NONFINITE, st.last_status);
        TEST_ASSERT_EQUAL_UINT8(1u, st.ref_seq);
        TEST_ASSERT_EQUAL_INT(0, snake_socketcan_recv(&rx, &f, 50));
        phi[2] = 0.3f;
        (void)sim_can_publish(&tx, phi, 4u, 1u,
                              SNAKE_OK); /* seq 2: a receiver sees seq 1 missing */
        TEST_ASSERT_EQUAL_INT(1, snake_socketcan_recv(&rx, &f, RX_GUARD_MS));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_can_decode_ref(&cfg, &f, &r));
        TEST_ASSERT_EQUAL_UINT8(2u, r.seq);
        /* a wrong joint count is rejected too */
        (void)sim_can_publish(&tx, phi, 3u, 1u, SNAKE_OK);
        TEST_ASSERT_EQUAL_UINT64(2u, tx.rejected);
    }
    sim_can_close(&tx);
    snake_socketcan_close(&rx);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_missing_interface_gives_clear_error);
    RUN_TEST(test_bad_arguments);
    RUN_TEST(test_send_on_closed_port_counts);
    RUN_TEST(test_errno_hints);
    RUN_TEST(test_sim_can_open_errors);
    RUN_TEST(test_live_interface);
    return UNITY_END();
}
