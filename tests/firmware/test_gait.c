/* SPDX-License-Identifier: MIT
 * test_gait.c - Unity tests of the serpenoid reference (snake/gait.h):
 * the formula against a double-precision evaluation, the direction of the
 * wave, the heading offset, the limit, and every refusal (which changes
 * nothing). The gait segments are exercised through test_motion.
 */
#include <math.h>
#include <string.h>
#include "unity.h"
#include "snake/gait.h"
#include "fw_test_util.h"

void setUp(void)
{
}
void tearDown(void)
{
}

/* snakesim's defaults: 30 deg, 70 deg/s, 40 deg, limit 90 deg. */
static snake_serpenoid_t dflt(void)
{
    snake_serpenoid_t s;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_init(&s, DEG_F(30.0f), DEG_F(70.0f),
                                                         DEG_F(40.0f), 0.0f, DEG_F(90.0f)));
    return s;
}

static void test_formula_matches_double(void)
{
    snake_serpenoid_t s = dflt();
    float phi[SNAKE_MAX_JOINTS];
    int k;
    uint16_t i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_set_offset(&s, -0.1f));
    for (k = 0; k <= 7000; k += 37) {
        const float t = 0.01f * (float)k;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, t, SNAKE_MAX_JOINTS, phi));
        for (i = 0; i < SNAKE_MAX_JOINTS; ++i) {
            double want =
                (double)s.alpha * sin((double)s.omega * (double)t + (double)i * (double)s.delta) +
                (double)s.offset;
            TEST_ASSERT_DOUBLE_WITHIN(2e-5, want, (double)phi[i]);
        }
    }
}

/* Joint j at time t + delta / omega repeats joint j + 1 at time t: the wave
 * runs towards joint 1, the tail. */
static void test_wave_travels_to_the_tail(void)
{
    snake_serpenoid_t s = dflt();
    float a[9], b[9];
    const float t = 1.3f, dt = s.delta / s.omega;
    uint16_t j;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, t, 9u, a));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, t + dt, 9u, b));
    for (j = 0; j + 1u < 9u; ++j) TEST_ASSERT_FLOAT_WITHIN(1e-5f, a[j + 1u], b[j]);
    TEST_ASSERT_TRUE(fabsf(a[0] - b[0]) > 1e-2f); /* it does move */
}

static void test_offset_and_limit(void)
{
    snake_serpenoid_t s;
    float phi[20];
    uint16_t i;
    int k, clamped = 0;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_init(&s, 1.0f, 2.0f, 0.5f, 0.0f, 0.8f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_set_offset(&s, -0.3f));
    TEST_ASSERT_EQUAL_FLOAT(-0.3f, s.offset);
    for (k = 0; k < 200; ++k) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, 0.05f * (float)k, 20u, phi));
        for (i = 0; i < 20u; ++i) {
            float raw = sinf(2.0f * 0.05f * (float)k + (float)i * 0.5f) - 0.3f;
            TEST_ASSERT_TRUE(phi[i] >= -0.8f && phi[i] <= 0.8f);
            if (raw > 0.8f)
                TEST_ASSERT_EQUAL_FLOAT(0.8f, phi[i]);
            else if (raw < -0.8f) {
                TEST_ASSERT_EQUAL_FLOAT(-0.8f, phi[i]);
                clamped++;
            } else
                TEST_ASSERT_FLOAT_WITHIN(1e-5f, raw, phi[i]);
        }
    }
    TEST_ASSERT_TRUE(clamped > 100); /* the limit was exercised */
    /* zero amplitude: the offset alone */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_init(&s, 0.0f, 1.0f, 0.1f, 0.25f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, 3.0f, 1u, phi));
    TEST_ASSERT_EQUAL_FLOAT(0.25f, phi[0]);
}

static void test_init_refusals(void)
{
    snake_serpenoid_t s, keep;
    memset(&s, 0x3C, sizeof s);
    memcpy(&keep, &s, sizeof s);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_serpenoid_init(NULL, 0.5f, 1.0f, 0.5f, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_serpenoid_init(&s, NAN, 1.0f, 0.5f, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE,
                          snake_serpenoid_init(&s, 0.5f, INFINITY, 0.5f, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_serpenoid_init(&s, 0.5f, 1.0f, NAN, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE,
                          snake_serpenoid_init(&s, 0.5f, 1.0f, 0.5f, -INFINITY, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_serpenoid_init(&s, 0.5f, 1.0f, 0.5f, 0.0f, NAN));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_serpenoid_init(&s, -0.1f, 1.0f, 0.5f, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_serpenoid_init(&s, 3.2f, 1.0f, 0.5f, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_serpenoid_init(&s, 0.5f, 1.0f, 3.2f, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_serpenoid_init(&s, 0.5f, 1.0f, 0.5f, -3.2f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_serpenoid_init(&s, 0.5f, 1.0f, 0.5f, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_serpenoid_init(&s, 0.5f, 1.0f, 0.5f, 0.0f, 3.2f));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &s, sizeof s);
    /* the edges of the ranges are accepted; a negative omega too */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_init(&s, PI_F, -5.0f, -PI_F, PI_F, PI_F));
}

static void test_set_offset_refusals(void)
{
    snake_serpenoid_t s = dflt(), keep;
    memcpy(&keep, &s, sizeof s);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_serpenoid_set_offset(NULL, 0.1f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_serpenoid_set_offset(&s, NAN));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_serpenoid_set_offset(&s, 4.0f));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &s, sizeof s);
}

static void test_refs_refusals(void)
{
    snake_serpenoid_t s = dflt(), bad;
    float phi[SNAKE_MAX_JOINTS + 1u], keep[SNAKE_MAX_JOINTS + 1u];
    uint16_t i;
    for (i = 0; i < SNAKE_MAX_JOINTS + 1u; ++i) phi[i] = 42.0f;
    memcpy(keep, phi, sizeof phi);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_serpenoid_refs(NULL, 0.0f, 3u, phi));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_serpenoid_refs(&s, 0.0f, 3u, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_serpenoid_refs(&s, NAN, 3u, phi));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_serpenoid_refs(&s, INFINITY, 3u, phi));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE,
                          snake_serpenoid_refs(&s, 3e38f, 3u, phi)); /* omega t overflows */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_serpenoid_refs(&s, 0.0f, 0u, phi));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_serpenoid_refs(&s, 0.0f, SNAKE_MAX_JOINTS + 1u, phi));
    bad = s;
    bad.limit = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_serpenoid_refs(&bad, 0.0f, 3u, phi));
    bad = s;
    bad.alpha = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_serpenoid_refs(&bad, 0.0f, 3u, phi));
    TEST_ASSERT_EQUAL_MEMORY(keep, phi, sizeof phi);
    /* a very large finite time still gives finite, limited values */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, 1e30f, SNAKE_MAX_JOINTS, phi));
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i)
        TEST_ASSERT_TRUE(isfinite(phi[i]) && fabsf(phi[i]) <= s.limit);
    TEST_ASSERT_EQUAL_FLOAT(42.0f, phi[SNAKE_MAX_JOINTS]); /* nothing past n_joints */
}

/* The positive side of the limit: offset +0.3 lifts the crest above it. */
static void test_positive_limit(void)
{
    snake_serpenoid_t s;
    float phi[20];
    uint16_t i;
    int k, clamped = 0;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_init(&s, 1.0f, 2.0f, 0.5f, 0.3f, 0.8f));
    for (k = 0; k < 50; ++k) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, 0.05f * (float)k, 20u, phi));
        for (i = 0; i < 20u; ++i) {
            const float raw = sinf(2.0f * 0.05f * (float)k + (float)i * 0.5f) + 0.3f;
            if (raw > 0.8f) {
                TEST_ASSERT_EQUAL_FLOAT(0.8f, phi[i]);
                clamped++;
            } else {
                TEST_ASSERT_FLOAT_WITHIN(1e-5f, raw, phi[i]);
            }
        }
    }
    TEST_ASSERT_TRUE(clamped > 50);
}

/* snake_gait_init: each pointer NULL, each sample non-finite, a scaled
 * sample or the running SCP beyond float, a cycle that does not advance:
 * the exact status, the gait as it was. */
static void test_gait_init_each_refusal_keeps_the_gait(void)
{
    static const struct {
        float dx0, dy0, al0, dx1, scale;
        int st;
    } cases[] = {
        {NAN, 0.0f, 0.0f, 1.0f, 1.0f, SNAKE_E_NONFINITE},      /* dx */
        {1.0f, NAN, 0.0f, 1.0f, 1.0f, SNAKE_E_NONFINITE},      /* dy */
        {1.0f, 0.0f, INFINITY, 1.0f, 1.0f, SNAKE_E_NONFINITE}, /* alpha */
        {1.0f, 0.0f, 0.0f, 1.0f, INFINITY, SNAKE_E_NONFINITE}, /* scale */
        {1e30f, 0.0f, 0.0f, 1.0f, 1e10f, SNAKE_E_NONFINITE},   /* dx * scale */
        {1.0f, 1e30f, 0.0f, 1.0f, 1e10f, SNAKE_E_NONFINITE},   /* dy * scale */
        {3e38f, 0.0f, 0.0f, 3e38f, 1.0f, SNAKE_E_NONFINITE},   /* |chord| beyond float */
        {-1.0f, 0.5f, 0.0f, 0.0f, 1.0f, SNAKE_E_SINGULAR},     /* back, sideways: no segment */
    };
    const float dx[2] = {1.0f, 1.0f}, dy[2] = {0.0f, 0.0f}, al[2] = {0.0f, 0.0f};
    snake_gait_t g, keep;
    size_t i;
    memset(&g, 0x3C, sizeof g);
    memcpy(&keep, &g, sizeof g);
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const float cdx[2] = {cases[i].dx0, cases[i].dx1}, cdy[2] = {cases[i].dy0, 0.0f};
        const float cal[2] = {cases[i].al0, 0.0f};
        TEST_ASSERT_EQUAL_INT(cases[i].st, snake_gait_init(&g, 2u, cdx, cdy, cal, cases[i].scale));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait_init(&g, 2u, NULL, dy, al, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait_init(&g, 2u, dx, NULL, al, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait_init(&g, 2u, dx, dy, NULL, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait_init(NULL, 2u, dx, dy, al, 1.0f));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &g, sizeof g);
}

static void test_rolling_scps_refusals_keep_the_output(void)
{
    static const struct {
        float t, l;
        uint16_t n;
        int st;
    } cases[] = {
        {NAN, 0.1f, 10u, SNAKE_E_NONFINITE},
        {0.0f, NAN, 10u, SNAKE_E_NONFINITE},
        {0.0f, 0.1f, 1u, SNAKE_E_RANGE},
        {0.0f, 0.1f, SNAKE_MAX_LINKS + 1u, SNAKE_E_RANGE},
        {0.0f, 0.0f, 10u, SNAKE_E_RANGE},
        {0.0f, 3e37f, 64u, SNAKE_E_NONFINITE}, /* the body length overflows */
    };
    snake_scp_t out[3], keep[3];
    size_t i;
    memset(out, 0x3C, sizeof out);
    memcpy(keep, out, sizeof out);
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        TEST_ASSERT_EQUAL_INT(cases[i].st,
                              snake_gait_rolling_scps(cases[i].t, cases[i].n, cases[i].l, out));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait_rolling_scps(0.0f, 10u, 0.1f, NULL));
    TEST_ASSERT_EQUAL_MEMORY(keep, out, sizeof out);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_formula_matches_double);
    RUN_TEST(test_wave_travels_to_the_tail);
    RUN_TEST(test_offset_and_limit);
    RUN_TEST(test_init_refusals);
    RUN_TEST(test_set_offset_refusals);
    RUN_TEST(test_refs_refusals);
    RUN_TEST(test_positive_limit);
    RUN_TEST(test_gait_init_each_refusal_keeps_the_gait);
    RUN_TEST(test_rolling_scps_refusals_keep_the_output);
    return UNITY_END();
}
