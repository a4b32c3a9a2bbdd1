/* SPDX-License-Identifier: MIT */
/* Finite inputs whose result would
 * overflow, and NaN/inf hidden in caller-built structs, never give SNAKE_OK
 * with a non-finite output; saturation keeps the sign of the exact value. */
#include <float.h>
#include <string.h>
#include "fw_test_util.h"
#include "snake/gait.h"
#include "snake/joint_ctrl.h"
#include "snake/motion.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static void test_rolling_scps_overflow_is_refused(void)
{
    snake_scp_t r[3], keep[3];
    memset(r, 0x5a, sizeof r);
    memcpy(keep, r, sizeof r);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_gait_rolling_scps(2.0f, 64u, 1e37f, r));
    TEST_ASSERT_EQUAL_INT(0, memcmp(keep, r, sizeof r));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_gait_rolling_scps(0.0f, 2u, FLT_MAX, r));
    TEST_ASSERT_EQUAL_INT(0, memcmp(keep, r, sizeof r));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_rolling_scps(2.0f, 2u, 1e30f, r));
}

static void test_jc_huge_gains_saturate_to_the_right_sign(void)
{
    snake_jc_config_t c;
    float ref[3] = {4.0f, -4.0f, 4.0f}, phi[3] = {0.0f, 0.0f, 0.0f};
    float dphi[3] = {3.0f, -3.0f, 4.0f}, u[3];
    c.kp = 1e38f;
    c.kd = 1e38f;
    c.u_max = 10.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jc_torques(&c, 3u, ref, phi, dphi, u));
    /* both terms overflow: 4e38 - 3e38 > 0, -4e38 + 3e38 < 0, 4e38 - 4e38 = 0 */
    TEST_ASSERT_EQUAL_FLOAT(10.0f, u[0]);
    TEST_ASSERT_EQUAL_FLOAT(-10.0f, u[1]);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, u[2]);
    /* the error itself overflows: ref - phi = 2 FLT_MAX */
    ref[0] = FLT_MAX;
    phi[0] = -FLT_MAX;
    dphi[0] = FLT_MAX;
    c.kp = 1.0f;
    c.kd = 1.0f;
    c.u_max = FLT_MAX;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jc_torques(&c, 1u, ref, phi, dphi, u));
    TEST_ASSERT_EQUAL_FLOAT(FLT_MAX, u[0]);
    /* found by fuzz_joint_ctrl: 1e30 * 1e30 - 1e30 * 1e30 overflowed even
     * the first rescaling; the exact value is 0 */
    ref[0] = 1e30f;
    phi[0] = 0.0f;
    dphi[0] = 1e30f;
    c.kp = 1e30f;
    c.kd = 1e30f;
    c.u_max = 1e30f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jc_torques(&c, 1u, ref, phi, dphi, u));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, u[0]);
}

static void bad_segment(snake_bezier_t *b, float bad)
{
    b->p0 = fw_v2_test(0.0f, 0.0f);
    b->p1 = fw_v2_test(bad, 1.0f);
    b->p2 = fw_v2_test(2.0f, 0.0f);
}

static void check_bezier_refuses(const snake_bezier_t *b, snake_status_t want)
{
    snake_vec2_t v = {7.0f, 7.0f};
    float a = 7.0f;
    TEST_ASSERT_EQUAL_INT(want, snake_bezier_eval(b, 0.5f, &v));
    TEST_ASSERT_EQUAL_INT(want, snake_bezier_deriv(b, 0.5f, &v));
    TEST_ASSERT_EQUAL_INT(want, snake_bezier_tangent_angle(b, 0.5f, &a));
    TEST_ASSERT_EQUAL_INT(want, snake_bezier_arc_length(b, 0.0f, 1.0f, &a));
    TEST_ASSERT_EQUAL_FLOAT(7.0f, v.x);
    TEST_ASSERT_EQUAL_FLOAT(7.0f, v.y);
    TEST_ASSERT_EQUAL_FLOAT(7.0f, a);
}

static void test_bezier_nonfinite_control_points(void)
{
    snake_bezier_t b;
    bad_segment(&b, NAN);
    check_bezier_refuses(&b, SNAKE_E_NONFINITE);
    bad_segment(&b, INFINITY);
    check_bezier_refuses(&b, SNAKE_E_NONFINITE);
    /* finite points whose polynomial overflows: p0 - 2 p1 + p2 */
    b.p0 = fw_v2_test(FLT_MAX, 0.0f);
    b.p1 = fw_v2_test(-FLT_MAX, 0.0f);
    b.p2 = fw_v2_test(FLT_MAX, 0.0f);
    check_bezier_refuses(&b, SNAKE_E_NONFINITE);
}

static void test_curve_eval_overflow_is_refused(void)
{
    static snake_curve_t c;
    snake_scp_t a = mk_scp(-3e38f, 0.0f, 0.0f, 0.0f), b = mk_scp(3e38f, 0.0f, 0.0f, 0.0f);
    snake_vec2_t v = {7.0f, 7.0f};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(&c));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &a));
    /* b - a overflows: the segment cannot be made */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_curve_append(&c, &b));
    TEST_ASSERT_EQUAL_INT(1, c.count);
    /* found by fuzz_motion: a zero-length segment at FLT_MAX (p0 - 2 p1 + p2
     * overflows in every evaluation); refused, the curve keeps one SCP */
    a = mk_scp(FLT_MAX, FLT_MAX, 0.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(&c));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &a));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_curve_append(&c, &a));
    TEST_ASSERT_EQUAL_INT(1, c.count);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_curve_eval(&c, 0.0f, &v));
}

static void test_bezier_from_scps_overflowing_angle(void)
{
    snake_scp_t a = mk_scp(0.0f, 0.0f, FLT_MAX, FLT_MAX), b = mk_scp(1.0f, 0.0f, 0.0f, 0.0f);
    snake_bezier_t bz;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_bezier_from_scps(&a, &b, &bz));
}

static void test_mg_config_bounds(void)
{
    snake_mg_config_t cfg;
    snake_gait_t g;
    static snake_mg_t mg;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&g, 0.1f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&cfg, 10u, 0.1f));
    cfg.k_theta = 1e38f; /* k_theta * err would overflow */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_mg_init(&mg, &cfg, &g));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&cfg, 10u, 0.1f));
    cfg.link_length = 1e37f; /* a body 1e38 m long */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_mg_init(&mg, &cfg, &g));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_mg_config_default(&cfg, 10u, 1e37f));
}

static void test_mg_step_heading_difference_overflow(void)
{
    snake_mg_config_t cfg;
    snake_gait_t g;
    static snake_mg_t mg, keep;
    float phi[9] = {0};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&g, 0.1f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&cfg, 10u, 0.1f));
    memset(&mg, 0, sizeof mg);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&mg, &cfg, &g));
    memcpy(&keep, &mg, sizeof mg);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_mg_step(&mg, 0.01f, -FLT_MAX, FLT_MAX, phi, 9u));
    TEST_ASSERT_EQUAL_INT(0, memcmp(&keep, &mg, sizeof mg));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&mg, 0.01f, 0.0f, 0.0f, phi, 9u));
}

static void test_deform_init_bounds(void)
{
    static snake_deform_t d;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_deform_init(&d, 10u, 1e37f, 5u, 1.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_deform_init(&d, 10u, 0.1f, 5u, 1.0f, 1.0f));
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_rolling_scps_overflow_is_refused);
    RUN_TEST(test_jc_huge_gains_saturate_to_the_right_sign);
    RUN_TEST(test_bezier_nonfinite_control_points);
    RUN_TEST(test_curve_eval_overflow_is_refused);
    RUN_TEST(test_bezier_from_scps_overflowing_angle);
    RUN_TEST(test_mg_config_bounds);
    RUN_TEST(test_mg_step_heading_difference_overflow);
    RUN_TEST(test_deform_init_bounds);
    return UNITY_END();
}
