/* SPDX-License-Identifier: MIT */
/* Error paths that no other test reaches (found by make coverage): every
 * status name, every CAN entry point refusing a bad cfg, a corrupted curve
 * under the virtual snake. Each assertion is a documented answer that
 * could break. */
#include <math.h>
#include <string.h>
#include "fw_test_util.h"
#include "snake/can_msg.h"
#include "snake/vsnake.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static void test_every_status_has_its_name(void)
{
    TEST_ASSERT_EQUAL_STRING("SNAKE_OK", snake_status_str(SNAKE_OK));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_NULL", snake_status_str(SNAKE_E_NULL));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_NONFINITE", snake_status_str(SNAKE_E_NONFINITE));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_RANGE", snake_status_str(SNAKE_E_RANGE));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_SINGULAR", snake_status_str(SNAKE_E_SINGULAR));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_FULL", snake_status_str(SNAKE_E_FULL));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_EMPTY", snake_status_str(SNAKE_E_EMPTY));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_NOT_FOUND", snake_status_str(SNAKE_E_NOT_FOUND));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_IO", snake_status_str(SNAKE_E_IO));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_UNKNOWN", snake_status_str((snake_status_t)-99));
}

static void test_can_entry_points_refuse_a_bad_cfg(void)
{
    const snake_can_cfg_t bad = {0x7FFu, 5u}; /* base beyond SNAKE_CAN_MAX_BASE_ID */
    snake_can_frame_t fr;
    snake_can_ref_t r;
    snake_can_status_t s;
    snake_can_heartbeat_t h;
    memset(&fr, 0, sizeof fr);
    memset(&s, 0, sizeof s);
    memset(&h, 0, sizeof h);
    fr.dlc = 8u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_ref(&bad, &fr, &r));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_status(&bad, &s, &fr));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_status(&bad, &fr, &s));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_encode_heartbeat(&bad, &h, &fr));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_can_decode_heartbeat(&bad, &fr, &h));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_can_decode_heartbeat(&bad, &fr, NULL));
}

static void test_can_encode_refuses_nonfinite_reference(void)
{
    const snake_can_cfg_t cfg = {SNAKE_CAN_DEFAULT_BASE_ID, 3u};
    float phi[3] = {0.1f, NAN, 0.2f};
    snake_can_frame_t out[1];
    size_t n = 77u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_can_encode_refs(&cfg, 1u, phi, out, 1u, &n));
    TEST_ASSERT_EQUAL_UINT(77u, n);
    phi[1] = INFINITY;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_can_encode_refs(&cfg, 1u, phi, out, 1u, &n));
}

/* A curve corrupted behind the API's back (a NaN control point in a cached
 * segment): the alignment reports it and marks the snake invalid. */
static void test_align_on_a_corrupted_curve(void)
{
    static snake_curve_t c;
    static snake_vsnake_t v;
    mk_straight(&c, 6, 0.2f);
    uint16_t k;
    int st;
    c.seg[4].p2.x = NAN; /* the head's own segment: the head point is NaN */
    st = snake_vsnake_align_head(&c, 4u, 0.2f, 4.5f, &v);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, st);
    TEST_ASSERT_EQUAL_UINT16(0u, v.n_links);
    /* a NaN off the head's segment is never silently passed on either */
    mk_straight(&c, 6, 0.2f);
    c.seg[1].p1.x = NAN;
    st = snake_vsnake_align_head(&c, 4u, 0.2f, 5.0f, &v);
    if (st == SNAKE_OK) {
        for (k = 0; k < 3u; ++k) TEST_ASSERT_FALSE(isnan(v.phi[k]));
    } else {
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, st);
    }
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_every_status_has_its_name);
    RUN_TEST(test_can_entry_points_refuse_a_bad_cfg);
    RUN_TEST(test_can_encode_refuses_nonfinite_reference);
    RUN_TEST(test_align_on_a_corrupted_curve);
    return UNITY_END();
}
