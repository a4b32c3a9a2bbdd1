/* SPDX-License-Identifier: MIT */
/* 3-D SCPs and cubic segments (firmware/src/3d/geom3d.c): every refusal with
 * its status and the outputs as they were, the planar/general dispatch and
 * the handle fallbacks of the general construction. */
#include <string.h>
#include "fw_test_util.h"
#include "fw_test_util3d.h"
#include "snake/geom3d.h"

void setUp(void)
{
}
void tearDown(void)
{
}

/* Sentinel outputs: every refused call below must leave them as they are. */
static snake_scp3_t o_scp;
static snake_vec3_t o_vec;
static snake_seg3_t o_seg;
static float o_len;

static void fill_outputs(void)
{
    memset(&o_scp, 0x3C, sizeof o_scp);
    memset(&o_vec, 0x3C, sizeof o_vec);
    memset(&o_seg, 0x3C, sizeof o_seg);
    memset(&o_len, 0x3C, sizeof o_len);
}

static void assert_outputs_untouched(void)
{
    TEST_ASSERT_EACH_EQUAL_HEX8(0x3C, &o_scp, sizeof o_scp);
    TEST_ASSERT_EACH_EQUAL_HEX8(0x3C, &o_vec, sizeof o_vec);
    TEST_ASSERT_EACH_EQUAL_HEX8(0x3C, &o_seg, sizeof o_seg);
    TEST_ASSERT_EACH_EQUAL_HEX8(0x3C, &o_len, sizeof o_len);
}

/* One field of an SCP at a time non-finite (SNAKE_E_NONFINITE) or its
 * elevation at +-pi/2 (SNAKE_E_RANGE): the check, the tangent, the segment
 * (as either end) and the placement all refuse it alike. */
static void test_each_bad_scp_field_is_refused(void)
{
    static const struct {
        int field;
        float value;
        int want;
    } bad[] = {{0, NAN, SNAKE_E_NONFINITE},       {1, INFINITY, SNAKE_E_NONFINITE},
               {2, -INFINITY, SNAKE_E_NONFINITE}, {3, NAN, SNAKE_E_NONFINITE},
               {4, NAN, SNAKE_E_NONFINITE},       {5, NAN, SNAKE_E_NONFINITE},
               {5, 0.5f * PI_F, SNAKE_E_RANGE},   {5, -0.5f * PI_F, SNAKE_E_RANGE}};
    const snake_scp3_t good = mk3(1.0f, 0.0f, 0.2f, 0.0f, 0.1f);
    size_t i;
    fill_outputs();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_scp3_check(NULL));
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        snake_scp3_t b = mk3(0.0f, 0.0f, 0.0f, 0.0f, 0.0f);
        float *f[6];
        f[0] = &b.p.x;
        f[1] = &b.p.y;
        f[2] = &b.p.z;
        f[3] = &b.psi;
        f[4] = &b.alpha;
        f[5] = &b.beta;
        *f[bad[i].field] = bad[i].value;
        TEST_ASSERT_EQUAL_INT(bad[i].want, snake_scp3_check(&b));
        TEST_ASSERT_EQUAL_INT(bad[i].want, snake_scp3_tangent(&b, &o_vec));
        TEST_ASSERT_EQUAL_INT(bad[i].want, snake_seg3_from_scps(&b, &good, &o_seg));
        TEST_ASSERT_EQUAL_INT(bad[i].want, snake_seg3_from_scps(&good, &b, &o_seg));
        TEST_ASSERT_EQUAL_INT(bad[i].want,
                              snake_scp3_place(&b, 0.1f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, &o_scp));
    }
    assert_outputs_untouched();
}

/* snake_scp3_place: a NULL output, each non-finite step argument, an
 * elevation at pi/2 and a sum that overflows to infinity. */
static void test_place_refusals(void)
{
    static const struct {
        float a[6];
        int want;
    } bad[] = {{{NAN, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f}, SNAKE_E_NONFINITE},
               {{0.0f, INFINITY, 0.0f, 0.0f, 0.0f, 0.0f}, SNAKE_E_NONFINITE},
               {{0.0f, 0.0f, NAN, 0.0f, 0.0f, 0.0f}, SNAKE_E_NONFINITE},
               {{0.0f, 0.0f, 0.0f, NAN, 0.0f, 0.0f}, SNAKE_E_NONFINITE},
               {{0.0f, 0.0f, 0.0f, 0.0f, -INFINITY, 0.0f}, SNAKE_E_NONFINITE},
               {{0.0f, 0.0f, 0.0f, 0.0f, 0.0f, NAN}, SNAKE_E_NONFINITE},
               {{0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 2.0f}, SNAKE_E_RANGE},
               {{0.0f, 0.0f, 3e38f, 0.0f, 0.0f, 0.0f}, SNAKE_E_NONFINITE}};
    const snake_scp3_t prev = mk3(0.0f, 0.0f, 3e38f, 0.0f, 0.0f);
    size_t i;
    fill_outputs();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                          snake_scp3_place(&prev, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                          snake_scp3_place(NULL, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, &o_scp));
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        const float *a = bad[i].a;
        TEST_ASSERT_EQUAL_INT(bad[i].want,
                              snake_scp3_place(&prev, a[0], a[1], a[2], a[3], a[4], a[5], &o_scp));
    }
    assert_outputs_untouched();
}

/* Lifting a planar SCP and building one from a tangent: NULL, non-finite,
 * zero, overflowing and vertical tangents are refused; a tangent's SCP has
 * that tangent. */
static void test_from_planar_and_from_tangent(void)
{
    static const struct {
        float p[3], t[3];
        int want;
    } bad[] = {{{NAN, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, SNAKE_E_NONFINITE},
               {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, INFINITY}, SNAKE_E_NONFINITE},
               {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, SNAKE_E_RANGE},
               {{0.0f, 0.0f, 0.0f}, {3e38f, 3e38f, 0.0f}, SNAKE_E_RANGE},
               {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -2.0f}, SNAKE_E_RANGE}};
    const snake_scp_t planar_bad = mk_scp(NAN, 0.0f, 0.0f, 0.0f);
    const snake_vec3_t t = fw_v3(1.0f, -2.0f, 0.5f);
    snake_scp3_t s;
    snake_vec3_t u;
    size_t i;
    fill_outputs();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_scp3_from_planar(&planar_bad, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_scp3_from_planar(&planar_bad, &o_scp));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_scp3_tangent(&o_scp, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_scp3_from_tangent(t, t, NULL));
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        const snake_vec3_t p = fw_v3(bad[i].p[0], bad[i].p[1], bad[i].p[2]);
        const snake_vec3_t d = fw_v3(bad[i].t[0], bad[i].t[1], bad[i].t[2]);
        TEST_ASSERT_EQUAL_INT(bad[i].want, snake_scp3_from_tangent(p, d, &o_scp));
    }
    assert_outputs_untouched();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_scp3_from_tangent(t, t, &s));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_scp3_tangent(&s, &u));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f / sqrtf(5.25f), u.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, -2.0f / sqrtf(5.25f), u.y);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.5f / sqrtf(5.25f), u.z);
}

/* The general construction: handles from the closest points of the tangent
 * lines, or |P_b - P_a| / 3 when the lines are parallel, a closest point
 * lies behind its SCP, or one lies more than 8 chords out. The fallback
 * shows in B'(0) = |P_b - P_a| t_a; every segment joins its SCPs. */
static void test_general_segment_handles_and_fallbacks(void)
{
    static const struct {
        float pa[3], ta[3], pb[3], tb[3];
        int fallback;
    } cases[] = {
        /* both tangent lines cross 0.3 m ahead of a, behind b: closest points */
        {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.1f}, {0.6f, 0.3f, 0.03f}, {0.3f, 0.3f, 0.0f}, 0},
        {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.2f}, {1.0f, 0.0f, 0.7f}, {1.0f, 0.0f, 0.2f}, 1},
        /* crossing behind a (sa < 0) */
        {{0.0f, 0.0f, 0.0f}, {-1.0f, 0.0f, 0.1f}, {1.0f, 0.5f, 0.0f}, {1.0f, 1.0f, 0.0f}, 1},
        /* crossing ahead of b (sb > 0) */
        {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {1.0f, 0.2f, 0.01f}, {1.0f, -0.1f, 0.0f}, 1},
        /* crossing 20 chords ahead of a, behind b */
        {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {1.0f, 0.1f, 0.01f}, {-19.0f, 0.1f, 0.01f}, 1},
        /* 7.5 chords ahead of a, 8.5 behind b */
        {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {-1.0f, 0.1f, 0.01f}, {-8.5f, 0.1f, 0.01f}, 1}};
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        snake_scp3_t a, b;
        snake_seg3_t g;
        snake_vec3_t ta, p, d;
        float len;
        TEST_ASSERT_EQUAL_INT(
            SNAKE_OK,
            snake_scp3_from_tangent(fw_v3(cases[i].pa[0], cases[i].pa[1], cases[i].pa[2]),
                                    fw_v3(cases[i].ta[0], cases[i].ta[1], cases[i].ta[2]), &a));
        TEST_ASSERT_EQUAL_INT(
            SNAKE_OK,
            snake_scp3_from_tangent(fw_v3(cases[i].pb[0], cases[i].pb[1], cases[i].pb[2]),
                                    fw_v3(cases[i].tb[0], cases[i].tb[1], cases[i].tb[2]), &b));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_seg3_from_scps(&a, &b, &g));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_scp3_tangent(&a, &ta));
        len = d3(a.p, b.p);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_seg3_eval(&g, 1.0f, &p));
        TEST_ASSERT_FLOAT_WITHIN(2e-6f, 0.0f, d3(p, b.p));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_seg3_deriv(&g, 0.0f, &d));
        p.x = len * ta.x;
        p.y = len * ta.y;
        p.z = len * ta.z;
        if (cases[i].fallback)
            TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.0f, d3(d, p));
        else
            TEST_ASSERT_TRUE(d3(d, p) > 0.01f);
    }
}

/* The planar path needs equal heights and both elevations zero: one
 * elevation non-zero takes the general path (a rising start tangent), and a
 * chord whose square overflows is refused. */
static void test_planar_dispatch_and_overflowing_chord(void)
{
    static const float beta[3][2] = {{0.0f, 0.0f}, {0.2f, 0.0f}, {0.0f, 0.2f}};
    const snake_scp3_t far_a = mk3(-1e20f, 0.0f, 0.0f, 0.0f, 0.1f);
    const snake_scp3_t far_b = mk3(1e20f, 0.0f, 1.0f, 0.0f, 0.1f);
    size_t i;
    for (i = 0; i < 3; ++i) {
        const snake_scp3_t a = mk3(0.0f, 0.0f, 0.5f, DEG_F(30.0f), beta[i][0]);
        const snake_scp3_t b = mk3(1.0f, 0.4f, 0.5f, DEG_F(-10.0f), beta[i][1]);
        snake_seg3_t g;
        snake_vec3_t d0, d1;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_seg3_from_scps(&a, &b, &g));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_seg3_deriv(&g, 0.0f, &d0));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_seg3_deriv(&g, 1.0f, &d1));
        /* planar: no cubic term at all; general: the given elevations */
        TEST_ASSERT_EQUAL_INT(i == 0u, g.c3.x == 0.0f && g.c3.y == 0.0f && g.c3.z == 0.0f);
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, beta[i][0], atan2f(d0.z, sqrtf(d0.x * d0.x + d0.y * d0.y)));
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, beta[i][1], atan2f(d1.z, sqrtf(d1.x * d1.x + d1.y * d1.y)));
    }
    fill_outputs();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_seg3_from_scps(&far_a, &far_b, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_seg3_from_scps(&far_a, &far_b, &o_seg));
    assert_outputs_untouched();
}

/* Evaluation, derivative and arc length: NULL segment or output, a
 * non-finite or out-of-range parameter (either end of the arc), a reversed
 * interval. */
static void test_segment_api_refusals(void)
{
    static const struct {
        float s0, s1;
        int want;
    } bad[] = {{NAN, 1.0f, SNAKE_E_NONFINITE},
               {0.0f, INFINITY, SNAKE_E_NONFINITE},
               {-0.1f, 1.0f, SNAKE_E_RANGE},
               {0.0f, 1.1f, SNAKE_E_RANGE},
               {0.7f, 0.2f, SNAKE_E_RANGE}};
    const snake_scp3_t a = mk3(0.0f, 0.0f, 0.0f, 0.0f, 0.1f), b = mk3(1.0f, 0.0f, 0.1f, 0.0f, 0.1f);
    snake_seg3_t g;
    size_t i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_seg3_from_scps(&a, &b, &g));
    fill_outputs();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_seg3_eval(NULL, 0.5f, &o_vec));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_seg3_eval(&g, 0.5f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_seg3_deriv(NULL, 0.5f, &o_vec));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_seg3_deriv(&g, 0.5f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_seg3_eval(&g, NAN, &o_vec));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_seg3_deriv(&g, 2.0f, &o_vec));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_seg3_arc_length(NULL, 0.0f, 1.0f, &o_len));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_seg3_arc_length(&g, 0.0f, 1.0f, NULL));
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i)
        TEST_ASSERT_EQUAL_INT(bad[i].want, snake_seg3_arc_length(&g, bad[i].s0, bad[i].s1, &o_len));
    assert_outputs_untouched();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_seg3_arc_length(&g, 0.0f, 1.0f, &o_len));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, sqrtf(1.01f), o_len);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_each_bad_scp_field_is_refused);
    RUN_TEST(test_place_refusals);
    RUN_TEST(test_from_planar_and_from_tangent);
    RUN_TEST(test_general_segment_handles_and_fallbacks);
    RUN_TEST(test_planar_dispatch_and_overflowing_chord);
    RUN_TEST(test_segment_api_refusals);
    return UNITY_END();
}
