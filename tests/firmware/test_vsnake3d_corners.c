/* SPDX-License-Identifier: MIT */
/* The 3-D chord search's float corners (docs/coverage.md), on a segment
 * written straight into a curve: B(t) = (t, 0, 0), whose samples at
 * k / 16 + m / 128 (16 pieces of 8 samples) are exact in floats. */
#include <math.h>
#include <string.h>
#include "fw_test_util3d.h"
#include "unity.h"
#include "snake/vsnake3d.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_curve3_t c;

/* About the origin with r just below 9/128: the first piece [0, 1/16] lies
 * inside (its hull is), so the scan enters the second with the stand-in
 * g = -1 for its start, and its first sample t = 9/128 is outside by
 * 9/128^2 - r^2 (one rounding of a 2^-27 step, below 1e-9). Regula falsi's
 * weight 1 / (1 + g) rounds to 1 and puts the first iterate on the
 * bracket's outer end, so solve bisects first; the root is t = r. */
static void test_first_iterate_on_the_bracket_end(void)
{
    const float r = nextafterf(9.0f / 128.0f, 0.0f), x = 9.0f / 128.0f;
    float s = -7.0f;
    memset(&c, 0, sizeof c);
    c.seg[0].c1 = fw_v3(1.0f, 0.0f, 0.0f);
    c.count = 2u;
    /* the construction: outside by less than a float step of 1 */
    TEST_ASSERT_TRUE(x * x - r * r > 0.0f);
    TEST_ASSERT_TRUE(1.0f / (1.0f + (x * x - r * r)) == 1.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_vsnake3_chord_search(&c, fw_v3(0.0f, 0.0f, 0.0f), r, 0.0f, 1, &s));
    TEST_ASSERT_FLOAT_WITHIN(1e-7f, r, s);
}

/* Regula falsi landing exactly on f's minimum, where f' = 0: centre
 * (cx, h, 0) = (0.5 + 2^-10, 2^-10, 0), r = 2^-9, from s = 0.5 (inside by
 * 2^-19). The first sample ahead, t = 0.5 + 2^-8, is outside by 6 * 2^-20;
 * with u = cx - 0.5 = 2^-10 and w = 3 * 2^-10 the weight (r^2 - h^2 - u^2) /
 * (w^2 - u^2) is 1/4 exactly, so the first iterate is cx itself (all these
 * numbers exact in floats), f' = 0 there and solve bisects. The root is
 * t = cx + sqrt(r^2 - h^2) = cx + sqrt(3) * 2^-10. */
static void test_first_iterate_on_a_flat_derivative(void)
{
    const float cx = 0.5f + 1.0f / 1024.0f, h = 1.0f / 1024.0f, r = 1.0f / 512.0f;
    float s = -7.0f;
    memset(&c, 0, sizeof c);
    c.seg[0].c1 = fw_v3(1.0f, 0.0f, 0.0f);
    c.count = 2u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_vsnake3_chord_search(&c, fw_v3(cx, h, 0.0f), r, 0.5f, 1, &s));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, cx + sqrtf(3.0f) / 1024.0f, s);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_first_iterate_on_the_bracket_end);
    RUN_TEST(test_first_iterate_on_a_flat_derivative);
    return UNITY_END();
}
