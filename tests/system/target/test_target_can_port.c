/* SPDX-License-Identifier: MIT
 * test_target_can_port.c - the target CAN port (firmware/port/m4f) on the
 * target: the snake_can_port_t contract (SNAKE_OK or SNAKE_E_IO, never
 * blocking), the sink hand-over with the port's clock, and the candump line
 * format the host-side tools parse.
 */
#include <string.h>
#include "unity.h"
#include "can_port_m4f.h"
#include "candump_fmt.h"
#include "snake/can_msg.h"

void setUp(void)
{
}
void tearDown(void)
{
}

typedef struct {
    int calls;
    uint32_t sec, usec;
    snake_can_frame_t last;
    snake_status_t answer;
} fake_sink_t;

static snake_status_t fake_sink(void *ctx, uint32_t sec, uint32_t usec, const snake_can_frame_t *f)
{
    fake_sink_t *s = (fake_sink_t *)ctx;
    s->calls++;
    s->sec = sec;
    s->usec = usec;
    s->last = *f;
    return s->answer;
}

static snake_can_frame_t frame(uint32_t id, uint8_t dlc)
{
    snake_can_frame_t f;
    uint8_t i;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.dlc = dlc;
    for (i = 0; i < SNAKE_CAN_MAX_DLC; i++) {
        f.data[i] = (uint8_t)(0x01u + 0x22u * i);
    }
    return f;
}

static void test_candump_line_format(void)
{
    char line[M4F_CANDUMP_LINE_MAX];
    snake_can_frame_t f = frame(0x101u, 8u);
    size_t n;
    f.data[0] = 0x01;
    f.data[1] = 0x23;
    f.data[2] = 0x45;
    f.data[3] = 0x67;
    f.data[4] = 0x89;
    f.data[5] = 0xAB;
    f.data[6] = 0xCD;
    f.data[7] = 0xEF;
    n = m4f_candump_format(line, sizeof line, 1u, 10000u, "can0", &f);
    TEST_ASSERT_EQUAL_STRING("(0000000001.010000) can0 101#0123456789ABCDEF\n", line);
    TEST_ASSERT_EQUAL_UINT(strlen(line), n);
    f = frame(0x7FFu, 0u);
    n = m4f_candump_format(line, sizeof line, 4294967295u, 999999u, "vcan0", &f);
    TEST_ASSERT_EQUAL_STRING("(4294967295.999999) vcan0 7FF#\n", line);
    TEST_ASSERT_EQUAL_UINT(strlen(line), n);
}

static void test_candump_refuses_bad_frames(void)
{
    char line[M4F_CANDUMP_LINE_MAX];
    snake_can_frame_t f = frame(0x800u, 8u);
    TEST_ASSERT_EQUAL_UINT(0u, m4f_candump_format(line, sizeof line, 0u, 0u, "can0", &f));
    f = frame(0x100u, 9u);
    TEST_ASSERT_EQUAL_UINT(0u, m4f_candump_format(line, sizeof line, 0u, 0u, "can0", &f));
    f = frame(0x100u, 8u);
    TEST_ASSERT_EQUAL_UINT(0u, m4f_candump_format(line, 8u, 0u, 0u, "can0", &f));
    TEST_ASSERT_EQUAL_UINT(0u,
                           m4f_candump_format(line, sizeof line, 0u, 0u, "a_name_too_long_", &f));
}

static void test_port_hands_frames_to_sink_with_time(void)
{
    m4f_can_t c;
    snake_can_port_t port;
    fake_sink_t sink;
    snake_can_frame_t f = frame(0x110u, 8u);
    memset(&sink, 0, sizeof sink);
    sink.answer = SNAKE_OK;
    m4f_can_init(&c, fake_sink, &sink, &port);
    TEST_ASSERT_EQUAL_PTR(&c, port.ctx);
    m4f_can_set_time(&c, 3u, 20000u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, port.send(port.ctx, &f));
    TEST_ASSERT_EQUAL_INT(1, sink.calls);
    TEST_ASSERT_EQUAL_UINT32(3u, sink.sec);
    TEST_ASSERT_EQUAL_UINT32(20000u, sink.usec);
    TEST_ASSERT_EQUAL_UINT32(0x110u, sink.last.id);
    TEST_ASSERT_EQUAL_MEMORY(f.data, sink.last.data, 8);
    TEST_ASSERT_EQUAL_UINT32(1u, c.sent);
    TEST_ASSERT_EQUAL_UINT32(0u, c.refused);
}

static void test_port_refuses_with_io_error(void)
{
    m4f_can_t c;
    snake_can_port_t port;
    fake_sink_t sink;
    snake_can_frame_t bad_id = frame(0x800u, 8u);
    snake_can_frame_t bad_dlc = frame(0x100u, 9u);
    snake_can_frame_t ok = frame(0x100u, 8u);
    memset(&sink, 0, sizeof sink);
    sink.answer = SNAKE_OK;
    m4f_can_init(&c, fake_sink, &sink, &port);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO, port.send(port.ctx, &bad_id));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO, port.send(port.ctx, &bad_dlc));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO, port.send(port.ctx, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO, port.send(NULL, &ok));
    TEST_ASSERT_EQUAL_INT(0, sink.calls);
    sink.answer = SNAKE_E_IO; /* a full queue downstream */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO, port.send(port.ctx, &ok));
    TEST_ASSERT_EQUAL_UINT32(0u, c.sent);
    TEST_ASSERT_EQUAL_UINT32(4u, c.refused);
}

static void test_null_sink_accepts_and_counts(void)
{
    m4f_can_t c;
    snake_can_port_t port;
    snake_can_frame_t f = frame(0x100u, 8u);
    snake_can_frame_t frames[3];
    snake_can_tx_stats_t st = {0u, 0u};
    m4f_can_init(&c, NULL, NULL, &port);
    frames[0] = f;
    frames[1] = frame(0x900u, 8u); /* refused */
    frames[2] = f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO, snake_can_send_frames(&port, frames, 3u, &st));
    TEST_ASSERT_EQUAL_UINT32(2u, st.sent);
    TEST_ASSERT_EQUAL_UINT32(1u, st.dropped);
    TEST_ASSERT_EQUAL_UINT32(2u, c.sent);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_candump_line_format);
    RUN_TEST(test_candump_refuses_bad_frames);
    RUN_TEST(test_port_hands_frames_to_sink_with_time);
    RUN_TEST(test_port_refuses_with_io_error);
    RUN_TEST(test_null_sink_accepts_and_counts);
    return UNITY_END();
}
