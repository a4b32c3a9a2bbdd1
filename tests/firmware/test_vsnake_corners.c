/* SPDX-License-Identifier: MIT */
/* The chord search's exact-float corners (docs/coverage.md): segments written
 * straight into a curve (any quadratic Bezier a curve can hold, p1 on the end
 * tangents), searched from a point outside the circle so that neither the
 * hull test nor the quick root (both need the start inside) takes the case
 * before the full search. Every expected value is worked out independently
 * in the comment above it. */
#include <math.h>
#include <string.h>
#include "fw_test_util.h"
#include "vsnake_internal.h" /* snake_vsnake_chord_search */

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_curve_t c;

/* A curve of `nseg` segments from the control points p[3 k .. 3 k + 2]. */
static void curve_of(const float (*p)[2], int nseg)
{
    int k;
    memset(&c, 0, sizeof c);
    for (k = 0; k < nseg; ++k) {
        c.seg[k].p0 = fw_v2_test(p[3 * k][0], p[3 * k][1]);
        c.seg[k].p1 = fw_v2_test(p[3 * k + 1][0], p[3 * k + 1][1]);
        c.seg[k].p2 = fw_v2_test(p[3 * k + 2][0], p[3 * k + 2][1]);
    }
    c.count = (uint16_t)(nseg + 1);
}

/* The search's answer, or the refusal with *s_out untouched. */
static snake_status_t search(float cx, float cy, float r, float s_from, int dir, float *s)
{
    return snake_vsnake_chord_search(&c, fw_v2_test(cx, cy), r, s_from, dir, s);
}

/* The straight segment (0,0)-(2,0) and the unit circle about (3,0): B(1) =
 * (2,0) lies on it exactly (f(1) = 1 - 1 = 0 in floats), B(t) approaches it
 * monotonically from outside, so the only root is the bracket's far end,
 * returned as it is (bracket_root's g1 == 0). Backwards about (-1,0) the
 * same root sits at t = 0, the bracket's low end (g0 == 0). */
static void test_root_exactly_on_a_bracket_end(void)
{
    static const float p[3][2] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {2.0f, 0.0f}};
    float s = -7.0f;
    curve_of(p, 1);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(3.0f, 0.0f, 1.0f, 0.0f, 1, &s));
    TEST_ASSERT_EQUAL_FLOAT(1.0f, s);
    s = -7.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(-1.0f, 0.0f, 1.0f, 1.0f, -1, &s));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, s);
}

/* Searching down from s = 0 (or up from s_max) leaves an empty part of the
 * first segment (hi <= lo) and no segment beyond it: no root, *s untouched. */
static void test_search_from_the_curve_end_outwards_finds_nothing(void)
{
    static const float p[3][2] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {2.0f, 0.0f}};
    float s = -7.0f;
    curve_of(p, 1);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, search(5.0f, 0.0f, 1.0f, 0.0f, -1, &s));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, search(-3.0f, 0.0f, 1.0f, 1.0f, 1, &s));
    TEST_ASSERT_EQUAL_FLOAT(-7.0f, s);
}

/* A zero-length start handle (p1 = p0): B(t) = (t^2, 0), speed 0 at t = 0,
 * so the first guess has no speed to go by and the bracket starts from
 * regula falsi. About (1,0) with r = 0.8 the start is outside (distance 1)
 * and the first crossing is 1 - t^2 = 0.8, t = sqrt(0.2). The cut of f''
 * (A = 6, B = 0, C = -2) at t = 1/sqrt(3) lies beyond it. */
static void test_zero_speed_at_the_start(void)
{
    static const float p[3][2] = {{0.0f, 0.0f}, {0.0f, 0.0f}, {1.0f, 0.0f}};
    float s = -7.0f;
    curve_of(p, 1);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(1.0f, 0.0f, 0.8f, 0.0f, 1, &s));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, sqrtf(0.2f), s);
}

/* B(t) = (0, t^2) about (1,0): a = (0,1) is orthogonal to both b = 0 and
 * q = (-1,0), so f''/2 = 6 t^2 has the double root 0 (B = C = 0, qq = 0
 * exactly). With r = 1.2 the start (distance 1) is inside but the quick root
 * has no speed there, and the crossing is 1 + t^4 = 1.44, t = 0.44^(1/4). */
static void test_double_root_of_the_second_derivative(void)
{
    static const float p[3][2] = {{0.0f, 0.0f}, {0.0f, 0.0f}, {0.0f, 1.0f}};
    float s = -7.0f;
    curve_of(p, 1);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(1.0f, 0.0f, 1.2f, 0.0f, 1, &s));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, sqrtf(sqrtf(0.44f)), s);
}

/* The arch (-1,0)-(0,1)-(1,0), B(t) = (2t - 1, 2t - 2t^2), about (0,-1.5):
 * a.b = -4 < 0 and f''/2 = 24 t^2 - 24 t + 2 has both roots in (0, 1), the
 * second cut (C / qq) below the first. The distance grows from 1.80 at the
 * ends to 2 at the top, so r = 1.7 crosses nowhere. */
static void test_two_cuts_arriving_out_of_order(void)
{
    static const float p[3][2] = {{-1.0f, 0.0f}, {0.0f, 1.0f}, {1.0f, 0.0f}};
    float s = -7.0f;
    curve_of(p, 1);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, search(0.0f, -1.5f, 1.7f, 0.0f, 1, &s));
    TEST_ASSERT_EQUAL_FLOAT(-7.0f, s);
    /* r = 1.9 (start inside, 1.80 < 1.9 < 2): the arch leaves the circle
     * where (2t - 1)^2 + (2t - 2t^2 + 1.5)^2 = 3.61, found by bisection. */
    {
        float lo = 0.0f, hi = 0.5f;
        int k;
        for (k = 0; k < 60; ++k) {
            const float m = 0.5f * (lo + hi), x = 2.0f * m - 1.0f,
                        y = 2.0f * m - 2.0f * m * m + 1.5f;
            if (x * x + y * y < 3.61f)
                lo = m;
            else
                hi = m;
        }
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(0.0f, -1.5f, 1.9f, 0.0f, 1, &s));
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, lo, s);
    }
}

/* Two straight segments (-2,.5)-(2,.5)-(4,.5) about the origin, searched
 * down from s = 2: the second segment stays outside; in the first, entered
 * from its far end, f' changes sign at the closest point t = 0.5, and the
 * crossing behind it is (4t - 2)^2 + 0.25 = 1, t = (2 + sqrt(0.75)) / 4. */
static void test_critical_point_searched_from_the_far_end(void)
{
    static const float p[6][2] = {{-2.0f, 0.5f}, {0.0f, 0.5f}, {2.0f, 0.5f},
                                  {2.0f, 0.5f},  {3.0f, 0.5f}, {4.0f, 0.5f}};
    float s = -7.0f;
    curve_of(p, 2);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(0.0f, 0.0f, 1.0f, 2.0f, -1, &s));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.25f * (2.0f + sqrtf(0.75f)), s);
}

/* A root exactly at the start of a later segment: the joint (0,0) lies on
 * the unit circle about (1,0) exactly, while the first segment's end,
 * evaluated as q + (b + a) from p0 = -1.6341999 and p1 = -0.5947062 (found
 * by a float32 search over random straight segments ending at 0), rounds to
 * -1.0000001, just outside. The answer is the joint, s = 1, whichever
 * segment reports it (with fused multiply-adds the first one may). */
static void test_root_exactly_at_a_later_segment_start(void)
{
    static const float p[6][2] = {{-1.634199857711792f, 0.0f},
                                  {-0.5947062373161316f, 0.0f},
                                  {0.0f, 0.0f},
                                  {0.0f, 0.0f},
                                  {1.0f, 0.0f},
                                  {2.0f, 0.0f}};
    float s = -7.0f;
    curve_of(p, 2);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(1.0f, 0.0f, 1.0f, 0.0f, 1, &s));
    TEST_ASSERT_EQUAL_FLOAT(1.0f, s);
}

/* A centre away from the search's start (the entry point allows any): the
 * straight segment (-2,.5)-(2,.5) enters the unit circle about the origin at
 * (4t - 2)^2 + 0.25 = 1, t = (2 - sqrt(0.75)) / 4, inside the first piece.
 * The search used to skip f''s sign at the start as if the centre were
 * S(s_from) (only walk()'s searches are) and so missed the pair of roots:
 * SNAKE_E_NOT_FOUND. */
static void test_centre_away_from_the_start(void)
{
    static const float p[3][2] = {{-2.0f, 0.5f}, {0.0f, 0.5f}, {2.0f, 0.5f}};
    float s = -7.0f;
    curve_of(p, 1);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(0.0f, 0.0f, 1.0f, 0.0f, 1, &s));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.25f * (2.0f - sqrtf(0.75f)), s);
}

/* The start exactly on the circle (the unit circle about (1,0) through
 * B(0) = (0,0) of the straight segment (0,0)-(2,0)): that root is excluded,
 * the segment dips inside and leaves through B(1) = (2,0), exactly on the
 * circle again: s = 1. (Found by the search only since it stopped skipping
 * f''s sign at a start that is not the centre.) */
static void test_start_exactly_on_the_circle(void)
{
    static const float p[3][2] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {2.0f, 0.0f}};
    float s = -7.0f;
    curve_of(p, 1);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(1.0f, 0.0f, 1.0f, 0.0f, 1, &s));
    TEST_ASSERT_EQUAL_FLOAT(1.0f, s);
}

/* The quick root's first guess landing exactly on f's critical point:
 * B(t) = (4t, 0), centre (1,1), r = 2, from t = 1/16 (distance 1.25, all
 * exact): the guess 1/16 + (2 - 1.25) / 4 = 1/4 is B = (1,0), straight
 * below the centre, where f' = 0 exactly. The full search then finds
 * (4t - 1)^2 + 1 = 4, t = (1 + sqrt(3)) / 4. */
static void test_quick_root_on_a_flat_derivative(void)
{
    static const float p[3][2] = {{0.0f, 0.0f}, {2.0f, 0.0f}, {4.0f, 0.0f}};
    float s = -7.0f;
    curve_of(p, 1);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(1.0f, 1.0f, 2.0f, 0.0625f, 1, &s));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.25f * (1.0f + sqrtf(3.0f)), s);
}

/* The quick root converging behind the start: B(t) = (8t, 0), centre (3,0),
 * r = 1.5, forwards from t = 1/4 (B = 2, distance 1). The guess assumes the
 * distance grows, lands at B = 2.5 (before the centre), and Newton on the
 * quadratic f runs to the root behind, B = 1.5; refused, the full search
 * finds the one ahead, B = 4.5, t = 0.5625. */
static void test_quick_root_behind_the_start(void)
{
    static const float p[3][2] = {{0.0f, 0.0f}, {4.0f, 0.0f}, {8.0f, 0.0f}};
    float s = -7.0f;
    curve_of(p, 1);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, search(3.0f, 0.0f, 1.5f, 0.25f, 1, &s));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.5625f, s);
}

int main(void)
{

    UNITY_BEGIN();
    RUN_TEST(test_root_exactly_on_a_bracket_end);
    RUN_TEST(test_search_from_the_curve_end_outwards_finds_nothing);
    RUN_TEST(test_zero_speed_at_the_start);
    RUN_TEST(test_double_root_of_the_second_derivative);
    RUN_TEST(test_two_cuts_arriving_out_of_order);
    RUN_TEST(test_critical_point_searched_from_the_far_end);
    RUN_TEST(test_root_exactly_at_a_later_segment_start);
    RUN_TEST(test_centre_away_from_the_start);
    RUN_TEST(test_start_exactly_on_the_circle);
    RUN_TEST(test_quick_root_on_a_flat_derivative);
    RUN_TEST(test_quick_root_behind_the_start);
    return UNITY_END();
}
