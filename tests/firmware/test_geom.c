/* SPDX-License-Identifier: MIT */
/* SCPs and Bezier segments: hand-computed values and every error path. */
#include <string.h>
#include "fw_test_util.h"
#include "snake/geom.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static const float NaN_F = NAN;
static const float INF_F = INFINITY;

/* The worked example: l = 0.1 m, gait (16) laid from P0 = (0,0),
 * alpha0 = psi0 = 0. */
static void test_place_paper_example(void)
{
    const float l = 0.1f;
    snake_scp_t p0 = mk_scp(0.0f, 0.0f, 0.0f, 0.0f), p1;
    snake_bezier_t bz;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_scp_place(&p0, 1.5f * l, 1.0f * l, 0.0f, DEG_F(60.0f), &p1));
    TEST_ASSERT_FLOAT_WITHIN(1e-7f, 0.15f, p1.p.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-7f, 0.10f, p1.p.y);
    TEST_ASSERT_FLOAT_WITHIN(1e-7f, DEG_F(60.0f), p1.psi + p1.alpha);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_from_scps(&p0, &p1, &bz));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.15f - 0.10f / tanf(DEG_F(60.0f)), bz.p1.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, bz.p1.y);
}

static void test_place_rotated_frame(void)
{
    /* Delta is in the previous SCP's frame: psi = 90 deg turns (1, 0) into (0, 1). */
    snake_scp_t a = mk_scp(1.0f, 2.0f, DEG_F(90.0f), 0.0f), b;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_scp_place(&a, 1.0f, 0.0f, 0.3f, 0.2f, &b));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f, b.p.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 3.0f, b.p.y);
    TEST_ASSERT_EQUAL_FLOAT(0.3f, b.psi);
    TEST_ASSERT_EQUAL_FLOAT(0.2f, b.alpha);
}

static void test_place_rejects_nonfinite(void)
{
    snake_scp_t a = mk_scp(0.0f, 0.0f, 0.0f, 0.0f), b = mk_scp(7.0f, 7.0f, 7.0f, 7.0f), bad;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_scp_place(&a, NaN_F, 0.0f, 0.0f, 0.0f, &b));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_scp_place(&a, 0.0f, INF_F, 0.0f, 0.0f, &b));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_scp_place(&a, 0.0f, 0.0f, NaN_F, 0.0f, &b));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_scp_place(&a, 0.0f, 0.0f, 0.0f, -INF_F, &b));
    bad = mk_scp(NaN_F, 0.0f, 0.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_scp_place(&bad, 0.0f, 0.0f, 0.0f, 0.0f, &b));
    bad = mk_scp(0.0f, 0.0f, INF_F, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_scp_place(&bad, 0.0f, 0.0f, 0.0f, 0.0f, &b));
    /* overflow to infinity */
    bad = mk_scp(3e38f, 0.0f, 0.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_scp_place(&bad, 3e38f, 0.0f, 0.0f, 0.0f, &b));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_scp_place(NULL, 0.0f, 0.0f, 0.0f, 0.0f, &b));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_scp_place(&a, 0.0f, 0.0f, 0.0f, 0.0f, NULL));
    /* the output was never touched */
    TEST_ASSERT_EQUAL_FLOAT(7.0f, b.p.x);
    TEST_ASSERT_EQUAL_FLOAT(7.0f, b.psi);
}

static void test_vertical_tangent(void)
{
    /* tan() would blow up here; cross products do not. */
    snake_scp_t a = mk_scp(0.0f, 0.0f, 0.0f, DEG_F(90.0f));
    snake_scp_t b = mk_scp(1.0f, 1.0f, 0.0f, 0.0f);
    snake_bezier_t bz;
    float ang;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_from_scps(&a, &b, &bz));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, bz.p1.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f, bz.p1.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_tangent_angle(&bz, 0.0f, &ang));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, DEG_F(90.0f), ang);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_tangent_angle(&bz, 1.0f, &ang));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, ang);
    /* and a vertical tangent at the far end */
    a = mk_scp(0.0f, 0.0f, 0.0f, 0.0f);
    b = mk_scp(1.0f, 1.0f, DEG_F(90.0f), 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_from_scps(&a, &b, &bz));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f, bz.p1.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, bz.p1.y);
}

static void test_coincident_tangents_give_midpoint(void)
{
    snake_scp_t a = mk_scp(1.0f, 1.0f, DEG_F(45.0f), 0.0f);
    snake_scp_t b = mk_scp(3.0f, 3.0f, 0.0f, DEG_F(45.0f));
    snake_bezier_t bz;
    snake_vec2_t p;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_from_scps(&a, &b, &bz));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 2.0f, bz.p1.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 2.0f, bz.p1.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_eval(&bz, 0.25f, &p));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.5f, p.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.5f, p.y);
}

static void test_parallel_tangents_are_singular(void)
{
    snake_bezier_t bz;
    snake_scp_t a = mk_scp(0.0f, 0.0f, 0.0f, 0.0f);
    snake_scp_t b = mk_scp(1.0f, 0.5f, 0.0f, 0.0f); /* parallel, offset */
    bz.p1.x = 42.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_bezier_from_scps(&a, &b, &bz));
    TEST_ASSERT_EQUAL_FLOAT(42.0f, bz.p1.x); /* untouched */
    /* anti-parallel along the chord is not a curve either */
    b = mk_scp(1.0f, 0.0f, DEG_F(180.0f), 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_bezier_from_scps(&a, &b, &bz));
    /* tangents pointing backwards along the chord */
    b = mk_scp(-1.0f, 0.0f, 0.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_bezier_from_scps(&a, &b, &bz));
}

static void test_crossing_behind_is_singular(void)
{
    /* Tangents cross behind a: the curve would leave a against its tangent. */
    snake_bezier_t bz;
    snake_scp_t a = mk_scp(0.0f, 0.0f, 0.0f, DEG_F(-45.0f));
    snake_scp_t b = mk_scp(2.0f, 1.0f, 0.0f, 0.0f); /* crossing at (-1, 1) */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_bezier_from_scps(&a, &b, &bz));
    /* ... and beyond b */
    a = mk_scp(0.0f, 0.0f, 0.0f, 0.0f);
    b = mk_scp(1.0f, 1.0f, 0.0f, DEG_F(-45.0f)); /* crossing at (2, 0) */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_bezier_from_scps(&a, &b, &bz));
}

static void test_zero_length_segment_is_legal(void)
{
    snake_scp_t a = mk_scp(0.5f, -0.5f, 0.0f, 0.0f);
    snake_scp_t b = mk_scp(0.5f, -0.5f, 0.0f, DEG_F(80.0f));
    snake_bezier_t bz;
    snake_vec2_t p, d;
    float len = -1.0f, ang = 99.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_from_scps(&a, &b, &bz));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_eval(&bz, 0.5f, &p));
    TEST_ASSERT_EQUAL_FLOAT(0.5f, p.x);
    TEST_ASSERT_EQUAL_FLOAT(-0.5f, p.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_deriv(&bz, 0.5f, &d));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, d.x);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_arc_length(&bz, 0.0f, 1.0f, &len));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, len);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_bezier_tangent_angle(&bz, 0.5f, &ang));
    TEST_ASSERT_EQUAL_FLOAT(99.0f, ang);
}

static void test_bezier_rejects_bad_scps(void)
{
    snake_bezier_t bz;
    snake_scp_t a = mk_scp(0.0f, 0.0f, 0.0f, 0.0f);
    snake_scp_t b = mk_scp(1.0f, 0.0f, NaN_F, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_bezier_from_scps(&a, &b, &bz));
    b = mk_scp(INF_F, 0.0f, 0.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_bezier_from_scps(&b, &a, &bz));
    b = mk_scp(3e38f, 0.0f, 0.0f, 0.0f);
    a = mk_scp(-3e38f, 0.0f, 0.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE,
                          snake_bezier_from_scps(&a, &b, &bz)); /* |d| overflows */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_bezier_from_scps(NULL, &b, &bz));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_bezier_from_scps(&a, &b, NULL));
}

static void test_eval_and_derivative(void)
{
    snake_bezier_t bz;
    snake_vec2_t p, d;
    bz.p0.x = 0.0f;
    bz.p0.y = 0.0f;
    bz.p1.x = 1.0f;
    bz.p1.y = 2.0f;
    bz.p2.x = 2.0f;
    bz.p2.y = 0.0f;
    /* B(0.5) = 0.25 p0 + 0.5 p1 + 0.25 p2 = (1, 1); B'(s) = 2(1-s)(p1-p0) + 2s(p2-p1) */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_eval(&bz, 0.5f, &p));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f, p.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f, p.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_deriv(&bz, 0.25f, &d));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 2.0f, d.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 2.0f, d.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_bezier_eval(&bz, 1.01f, &p));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_bezier_eval(&bz, -0.01f, &p));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_bezier_eval(&bz, NaN_F, &p));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_bezier_deriv(&bz, INF_F, &d));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_bezier_eval(NULL, 0.5f, &p));
}

static void test_arc_length(void)
{
    snake_bezier_t bz;
    float len, ref = 0.0f;
    int k;
    const int n = 20000;
    snake_vec2_t prev, p;
    /* straight, unevenly parametrised: exact length 3 */
    bz.p0.x = 0.0f;
    bz.p0.y = 0.0f;
    bz.p1.x = 0.5f;
    bz.p1.y = 0.0f;
    bz.p2.x = 3.0f;
    bz.p2.y = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_arc_length(&bz, 0.0f, 1.0f, &len));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 3.0f, len);
    /* the first segment of gait (16), against a fine polyline */
    bz.p0.x = 0.0f;
    bz.p0.y = 0.0f;
    bz.p1.x = 0.15f - 0.10f / tanf(DEG_F(60.0f));
    bz.p1.y = 0.0f;
    bz.p2.x = 0.15f;
    bz.p2.y = 0.10f;
    (void)snake_bezier_eval(&bz, 0.0f, &prev);
    for (k = 1; k <= n; ++k) {
        (void)snake_bezier_eval(&bz, (float)k / (float)n, &p);
        ref += dist2f(p, prev);
        prev = p;
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_arc_length(&bz, 0.0f, 1.0f, &len));
    TEST_ASSERT_FLOAT_WITHIN(2e-5f * ref, ref, len);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_bezier_arc_length(&bz, 0.6f, 0.4f, &len));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_bezier_arc_length(&bz, 0.0f, 1.5f, &len));
}

static void test_tangent_matches_scp_angles(void)
{
    snake_scp_t a = mk_scp(0.0f, 0.0f, DEG_F(20.0f), DEG_F(30.0f));
    snake_scp_t b = mk_scp(1.0f, 0.2f, DEG_F(-10.0f), DEG_F(-25.0f));
    snake_bezier_t bz;
    float ang;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_from_scps(&a, &b, &bz));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_tangent_angle(&bz, 0.0f, &ang));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, DEG_F(50.0f), ang);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_tangent_angle(&bz, 1.0f, &ang));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, DEG_F(-35.0f), ang);
}

static void test_wrap_angle(void)
{
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.5f, snake_wrap_angle(0.5f));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, -PI_F + 0.5f, snake_wrap_angle(PI_F + 0.5f));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, PI_F - 0.5f, snake_wrap_angle(-PI_F - 0.5f));
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, 0.25f, snake_wrap_angle(0.25f + 2000.0f * PI_F));
    TEST_ASSERT_TRUE(snake_wrap_angle(PI_F) > 0.0f);
    TEST_ASSERT_TRUE(isnan(snake_wrap_angle(NaN_F)));
}

static void test_status_strings(void)
{
    TEST_ASSERT_EQUAL_STRING("SNAKE_OK", snake_status_str(SNAKE_OK));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_SINGULAR", snake_status_str(SNAKE_E_SINGULAR));
    TEST_ASSERT_EQUAL_STRING("SNAKE_E_UNKNOWN", snake_status_str((snake_status_t)-99));
}

/* One non-finite field of an SCP at a time, an angle sum beyond float on
 * either end: the exact status, the output as it was. */
static void test_each_nonfinite_field_is_refused(void)
{
    static const float bad[][4] = {{0.0f, NAN, 0.0f, 0.0f},
                                   {0.0f, 0.0f, INFINITY, 0.0f},
                                   {0.0f, 0.0f, 0.0f, NAN},
                                   {0.0f, 0.0f, 3e38f, 3e38f}};
    const snake_scp_t good = mk_scp(1.0f, 0.0f, 0.0f, 0.0f);
    snake_bezier_t out, keep;
    size_t i;
    memset(&out, 0x3C, sizeof out);
    memcpy(&keep, &out, sizeof out);
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        const snake_scp_t b = mk_scp(bad[i][0], bad[i][1], bad[i][2], bad[i][3]);
        const int st_check = i < 3u ? SNAKE_E_NONFINITE : SNAKE_OK;
        TEST_ASSERT_EQUAL_INT(st_check, snake_scp_check(&b));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_bezier_from_scps(&b, &good, &out));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_bezier_from_scps(&good, &b, &out));
    }
    TEST_ASSERT_EQUAL_MEMORY(&keep, &out, sizeof out);
}

/* NULL outputs of eval, deriv, tangent angle and arc length; an arc length
 * whose |B'|^2 overflows although B is bounded; a parameter a few ulps
 * outside [0, 1] clamped to the end; a tangent with d.x == 0 exactly. */
static void test_segment_api_edges(void)
{
    snake_bezier_t big, vert;
    snake_vec2_t p;
    float len = 42.0f, ang;
    big.p0 = fw_v2_test(0.0f, 0.0f);
    big.p1 = fw_v2_test(1e20f, 0.0f);
    big.p2 = fw_v2_test(2e20f, 0.0f);
    vert.p0 = fw_v2_test(0.0f, 0.0f);
    vert.p1 = fw_v2_test(0.0f, 1.0f);
    vert.p2 = fw_v2_test(0.0f, 2.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_bezier_eval(&vert, 0.5f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_bezier_deriv(&vert, 0.5f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_bezier_tangent_angle(&vert, 0.5f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_bezier_arc_length(&vert, 0.0f, 1.0f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_bezier_arc_length(&big, 0.0f, 1.0f, &len));
    TEST_ASSERT_EQUAL_FLOAT(42.0f, len);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_eval(&vert, -5e-7f, &p));
    TEST_ASSERT_TRUE(p.x == 0.0f && p.y == 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_eval(&vert, 1.0000005f, &p));
    TEST_ASSERT_TRUE(p.x == 0.0f && p.y == 2.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_bezier_tangent_angle(&vert, 0.5f, &ang));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, DEG_F(90.0f), ang);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_place_paper_example);
    RUN_TEST(test_place_rotated_frame);
    RUN_TEST(test_place_rejects_nonfinite);
    RUN_TEST(test_vertical_tangent);
    RUN_TEST(test_coincident_tangents_give_midpoint);
    RUN_TEST(test_parallel_tangents_are_singular);
    RUN_TEST(test_crossing_behind_is_singular);
    RUN_TEST(test_zero_length_segment_is_legal);
    RUN_TEST(test_bezier_rejects_bad_scps);
    RUN_TEST(test_eval_and_derivative);
    RUN_TEST(test_arc_length);
    RUN_TEST(test_tangent_matches_scp_angles);
    RUN_TEST(test_wrap_angle);
    RUN_TEST(test_status_strings);
    RUN_TEST(test_each_nonfinite_field_is_refused);
    RUN_TEST(test_segment_api_edges);
    return UNITY_END();
}
