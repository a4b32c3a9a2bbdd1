/* SPDX-License-Identifier: MIT */
/* The shape curve S(s) and its ring buffer. */
#include <string.h>
#include "fw_test_util.h"
#include "snake/curve.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_curve_t c;

static void test_empty_and_single(void)
{
    snake_vec2_t p;
    snake_scp_t s0 = mk_scp(1.0f, 2.0f, 0.0f, 0.0f), out;
    const snake_bezier_t *bz;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(&c));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_curve_eval(&c, 0.0f, &p));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_curve_last(&c, &out));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &s0));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, snake_curve_s_max(&c));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_curve_eval(&c, 0.0f, &p));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_curve_segment(&c, 0u, &bz));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&c, &out));
    TEST_ASSERT_EQUAL_FLOAT(2.0f, out.p.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_curve_init(NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_curve_append(&c, NULL));
}

static void test_eval_piecewise(void)
{
    snake_vec2_t p, d;
    mk_straight(&c, 4, 0.5f);
    TEST_ASSERT_EQUAL_FLOAT(3.0f, snake_curve_s_max(&c));
    /* integer part = segment, fraction = parameter: S(1.5) lies mid segment 1 */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_eval(&c, 1.5f, &p));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.75f, p.x);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_eval(&c, 3.0f, &p)); /* (12): S(k-1) = B_{k-2}(1) */
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.5f, p.x);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_deriv(&c, 0.25f, &d));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.5f, d.x);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_curve_eval(&c, 3.0001f, &p));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_curve_eval(&c, -0.0001f, &p));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_curve_eval(&c, NAN, &p));
}

static void test_full_buffer_is_an_error_and_loses_nothing(void)
{
    snake_scp_t extra = mk_scp(1000.0f, 0.0f, 0.0f, 0.0f), first;
    snake_vec2_t p;
    mk_straight(&c, SNAKE_CURVE_CAPACITY, 0.1f);
    TEST_ASSERT_EQUAL_INT(SNAKE_CURVE_CAPACITY, c.count);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_FULL, snake_curve_append(&c, &extra));
    TEST_ASSERT_EQUAL_INT(SNAKE_CURVE_CAPACITY, c.count);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_scp(&c, 0u, &first));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, first.p.x); /* the oldest SCP was not overwritten */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_eval(&c, snake_curve_s_max(&c), &p));
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.1f * (float)(SNAKE_CURVE_CAPACITY - 1), p.x);
}

static void test_failed_append_leaves_curve_unchanged(void)
{
    snake_scp_t bad = mk_scp(1.0f, 0.5f, 0.0f, 0.0f); /* parallel to the last tangent, offset */
    snake_scp_t nan_scp = mk_scp(NAN, 0.0f, 0.0f, 0.0f);
    mk_straight(&c, 3, 0.5f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_curve_append(&c, &bad));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_curve_append(&c, &nan_scp));
    TEST_ASSERT_EQUAL_INT(3, c.count);
}

static void test_drop_rebases_parameters(void)
{
    snake_vec2_t before, after;
    uint16_t k;
    mk_straight(&c, 6, 0.5f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_eval(&c, 3.25f, &before));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_drop(&c, 2u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_eval(&c, 1.25f, &after));
    TEST_ASSERT_EQUAL_FLOAT(before.x, after.x);
    TEST_ASSERT_EQUAL_FLOAT(before.y, after.y);
    TEST_ASSERT_EQUAL_UINT32(2u, c.dropped_total);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_curve_drop(&c, 4u)); /* would leave none */
    TEST_ASSERT_EQUAL_INT(4, c.count);
    /* Many append/drop cycles wrap the ring; the curve stays what it was. */
    for (k = 0; k < 10u * SNAKE_CURVE_CAPACITY; ++k) {
        snake_scp_t last, next;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&c, &last));
        next = mk_scp(last.p.x + 0.5f, 0.0f, 0.0f, 0.0f);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &next));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_drop(&c, 1u));
    }
    TEST_ASSERT_EQUAL_INT(4, c.count);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_eval(&c, 0.5f, &after));
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, 0.5f * (2.0f + 10.0f * SNAKE_CURVE_CAPACITY) + 0.25f, after.x);
}

static void test_corrupted_state_is_rejected(void)
{
    snake_vec2_t p;
    mk_straight(&c, 3, 0.5f);
    c.count = SNAKE_CURVE_CAPACITY + 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_curve_eval(&c, 0.5f, &p));
    c.count = 3u;
    c.first = SNAKE_CURVE_CAPACITY;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_curve_eval(&c, 0.5f, &p));
}

static void test_recentre_is_exact(void)
{
    /* A curve that has wandered 1 km out comes back without rounding: each
     * stored coordinate minus a whole number of metres nearer to it is exact. */
    float xs[4];
    int i;
    snake_scp_t s;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(&c));
    for (i = 0; i < 4; ++i) {
        xs[i] = 1000.0f + 0.37f * (float)i;
        s = mk_scp(xs[i], 250.3f, 0.0f, 0.0f);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &s));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_recentre(&c, 1000.0f, 250.0f));
    for (i = 0; i < 4; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_scp(&c, (uint16_t)i, &s));
        TEST_ASSERT_TRUE(s.p.x == xs[i] - 1000.0f);
        TEST_ASSERT_TRUE(s.p.x + 1000.0f == xs[i]); /* nothing was lost */
        TEST_ASSERT_TRUE(s.p.y + 250.0f == 250.3f);
    }
    TEST_ASSERT_EQUAL_FLOAT(1000.0f, c.origin.x);
    TEST_ASSERT_EQUAL_FLOAT(250.0f, c.origin.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_curve_recentre(&c, 0.5f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_curve_recentre(&c, NAN, 0.0f));
    TEST_ASSERT_EQUAL_FLOAT(1000.0f, c.origin.x);
}

/* Every entry point on a corrupted ring (count above the capacity, first
 * outside it): SNAKE_E_RANGE, and neither the curve nor the output moved. */
static snake_curve_t c_before;
static snake_scp_t call_scp;
static snake_vec2_t call_v;
static const snake_bezier_t *call_bz;

static int call_append(snake_curve_t *cv)
{
    const snake_scp_t s = mk_scp(9.0f, 0.0f, 0.0f, 0.0f);
    return snake_curve_append(cv, &s);
}
static int call_drop(snake_curve_t *cv)
{
    return snake_curve_drop(cv, 1u);
}
static int call_recentre(snake_curve_t *cv)
{
    return snake_curve_recentre(cv, 1.0f, 0.0f);
}
static int call_scp_at(snake_curve_t *cv)
{
    return snake_curve_scp(cv, 0u, &call_scp);
}
static int call_last(snake_curve_t *cv)
{
    return snake_curve_last(cv, &call_scp);
}
static int call_segment(snake_curve_t *cv)
{
    return snake_curve_segment(cv, 0u, &call_bz);
}
static int call_deriv(snake_curve_t *cv)
{
    return snake_curve_deriv(cv, 0.5f, &call_v);
}

typedef int (*curve_call_t)(snake_curve_t *cv);

static void test_every_entry_point_refuses_a_corrupted_ring(void)
{
    static const curve_call_t calls[] = {call_append, call_drop,    call_recentre, call_scp_at,
                                         call_last,   call_segment, call_deriv};
    static const uint16_t bad[2][2] = {{0u, SNAKE_CURVE_CAPACITY + 1u}, {SNAKE_CURVE_CAPACITY, 3u}};
    size_t i, k;
    for (k = 0; k < 2u; ++k) {
        for (i = 0; i < sizeof calls / sizeof calls[0]; ++i) {
            const snake_scp_t scp0 = mk_scp(-1.0f, -2.0f, -3.0f, -4.0f);
            const snake_vec2_t v0 = fw_v2_test(-5.0f, -6.0f);
            mk_straight(&c, 3, 0.5f);
            c.first = bad[k][0];
            c.count = bad[k][1];
            memcpy(&c_before, &c, sizeof c);
            call_scp = scp0;
            call_v = v0;
            call_bz = NULL;
            TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, calls[i](&c));
            TEST_ASSERT_EQUAL_MEMORY(&c_before, &c, sizeof c);
            TEST_ASSERT_EQUAL_MEMORY(&scp0, &call_scp, sizeof scp0);
            TEST_ASSERT_EQUAL_MEMORY(&v0, &call_v, sizeof v0);
            TEST_ASSERT_NULL(call_bz);
        }
    }
}

/* NULL for each pointer argument in turn, an index past the end, a
 * non-finite or fractional shift on either axis: the exact status, and the
 * curve unchanged. */
static void test_each_refused_argument_changes_nothing(void)
{
    static const float shifts[][2] = {
        {0.0f, NAN}, {0.0f, INFINITY}, {0.0f, 0.5f}, {0.0f, 16777216.0f}, {16777216.0f, 0.0f}};
    static const int shift_st[] = {SNAKE_E_NONFINITE, SNAKE_E_NONFINITE, SNAKE_E_RANGE,
                                   SNAKE_E_RANGE, SNAKE_E_RANGE};
    size_t i;
    snake_scp_t s = mk_scp(-1.0f, -2.0f, -3.0f, -4.0f);
    const snake_scp_t s0 = s;
    snake_vec2_t v = fw_v2_test(-5.0f, -6.0f);
    const snake_vec2_t v0 = v;
    const snake_bezier_t *bz = NULL;
    mk_straight(&c, 3, 0.5f);
    memcpy(&c_before, &c, sizeof c);
    for (i = 0; i < sizeof shifts / sizeof shifts[0]; ++i) {
        TEST_ASSERT_EQUAL_INT(shift_st[i], snake_curve_recentre(&c, shifts[i][0], shifts[i][1]));
        TEST_ASSERT_EQUAL_MEMORY(&c_before, &c, sizeof c);
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_curve_drop(NULL, 1u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_curve_scp(&c, 0u, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_curve_scp(&c, 3u, &s));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_curve_segment(&c, 0u, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_curve_eval(NULL, 0.5f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_curve_eval(&c, 0.5f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_curve_deriv(&c, 0.5f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_curve_deriv(&c, 2.5f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_curve_deriv(NULL, 0.5f, &v));
    TEST_ASSERT_EQUAL_MEMORY(&c_before, &c, sizeof c);
    TEST_ASSERT_EQUAL_MEMORY(&s0, &s, sizeof s);
    TEST_ASSERT_EQUAL_MEMORY(&v0, &v, sizeof v);
    TEST_ASSERT_NULL(bz);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, snake_curve_s_max(NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(&c));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, snake_curve_s_max(&c));
    /* dropping none is a no-op that succeeds */
    mk_straight(&c, 3, 0.5f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_drop(&c, 0u));
    TEST_ASSERT_EQUAL_MEMORY(&c_before, &c, sizeof c);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_empty_and_single);
    RUN_TEST(test_eval_piecewise);
    RUN_TEST(test_full_buffer_is_an_error_and_loses_nothing);
    RUN_TEST(test_failed_append_leaves_curve_unchanged);
    RUN_TEST(test_drop_rebases_parameters);
    RUN_TEST(test_corrupted_state_is_rejected);
    RUN_TEST(test_recentre_is_exact);
    RUN_TEST(test_every_entry_point_refuses_a_corrupted_ring);
    RUN_TEST(test_each_refused_argument_changes_nothing);
    return UNITY_END();
}
