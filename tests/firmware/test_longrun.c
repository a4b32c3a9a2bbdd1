/* SPDX-License-Identifier: MIT */
/* A long run of the controller: 10^6 ticks (2.8 h at 100 Hz) of lateral
 * undulation with a heading that keeps changing. Memory is the fixed-size
 * state (no heap to grow); the checks are that every reference stays finite
 * and in its limit, the curve parameters stay small (rebasing works), the
 * ring buffer stays short, and the chord invariant has not drifted.
 * LONGRUN_TICKS can be lowered for slow targets (the QEMU build). */
#include "fw_test_util.h"
#include "snake/motion.h"

#ifndef LONGRUN_TICKS
#define LONGRUN_TICKS 1000000L
#endif

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_mg_t mg;

static float chord_error(const snake_vsnake_t *v)
{
    float worst = 0.0f;
    int k;
    for (k = 1; k <= (int)v->n_links; ++k) {
        const float e = fabsf(dist2f(v->point[k], v->point[k - 1]) - v->link_length);
        if (e > worst) worst = e;
    }
    return worst;
}

static void test_long_run(void)
{
    snake_mg_config_t cfg;
    snake_gait_t g;
    float phi[SNAKE_MAX_JOINTS];
    float err_start = -1.0f, err_end, theta_bar = 0.0f;
    long tick;
    uint16_t max_count = 0u;
    int i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&cfg, 10u, 0.2f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&g, 0.2f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&mg, &cfg, &g));
    for (tick = 0; tick < LONGRUN_TICKS; ++tick) {
        /* a heading reference that turns a full circle every ~17 min and a
         * measured heading that lags it */
        const float ref = snake_wrap_angle(0.006f * (float)(tick % 100000L) * 0.01f);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&mg, 0.01f, theta_bar, ref, phi, 9u));
        theta_bar = snake_wrap_angle(theta_bar + 0.01f * snake_wrap_angle(ref - theta_bar));
        for (i = 0; i < 9; ++i) {
            if (!(fabsf(phi[i]) <= cfg.joint_limit))
                TEST_FAIL_MESSAGE("reference non-finite or out of limit");
        }
        if (mg.curve.count > max_count) max_count = mg.curve.count;
        if (!(mg.s_head >= 0.0f && mg.s_head < 16.0f)) TEST_FAIL_MESSAGE("curve parameter grew");
        if (tick == 3000) err_start = chord_error(&mg.vs);
    }
    err_end = chord_error(&mg.vs);
    TEST_ASSERT_TRUE(err_start >= 0.0f);
    TEST_ASSERT_TRUE(fabsf(mg.vs.point[0].x) < 16.0f &&
                     fabsf(mg.vs.point[0].y) < 16.0f); /* recentred */
    TEST_ASSERT_TRUE(err_end <= 2e-6f);
    TEST_ASSERT_TRUE(err_end <= err_start + 1e-6f);
    TEST_ASSERT_TRUE(max_count <= 12u);
    TEST_ASSERT_TRUE(mg.curve.dropped_total > (uint32_t)(LONGRUN_TICKS / 400L));
    TEST_ASSERT_EQUAL_UINT8(1u, mg.vs.inside[0]);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_long_run);
    return UNITY_END();
}
