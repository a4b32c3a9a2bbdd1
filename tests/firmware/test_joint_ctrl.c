/* SPDX-License-Identifier: MIT */
/* The joint controller (15) and the reference clamp. */
#include <string.h>
#include "fw_test_util.h"
#include "snake/joint_ctrl.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static void test_pd_law_and_saturation(void)
{
    const snake_jc_config_t cfg = {20.0f, 0.2f, 5.0f};
    const float ref[3] = {0.1f, 1.0f, -1.0f};
    const float phi[3] = {0.0f, 0.0f, 0.0f};
    const float dphi[3] = {1.0f, 0.0f, 0.0f};
    float u[3];
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jc_torques(&cfg, 3u, ref, phi, dphi, u));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 20.0f * 0.1f - 0.2f * 1.0f, u[0]);
    TEST_ASSERT_EQUAL_FLOAT(5.0f, u[1]); /* 20 N m asked, 5 allowed */
    TEST_ASSERT_EQUAL_FLOAT(-5.0f, u[2]);
}

static void test_rejects_bad_input_and_keeps_output(void)
{
    snake_jc_config_t cfg = {20.0f, 0.2f, 5.0f};
    float ref[2] = {0.1f, 0.2f}, phi[2] = {0.0f, 0.0f}, dphi[2] = {0.0f, 0.0f};
    float u[2] = {7.0f, 7.0f};
    phi[1] = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_jc_torques(&cfg, 2u, ref, phi, dphi, u));
    phi[1] = 0.0f;
    dphi[0] = INFINITY;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_jc_torques(&cfg, 2u, ref, phi, dphi, u));
    TEST_ASSERT_EQUAL_FLOAT(7.0f, u[0]);
    TEST_ASSERT_EQUAL_FLOAT(7.0f, u[1]);
    dphi[0] = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jc_torques(&cfg, 0u, ref, phi, dphi, u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_jc_torques(&cfg, SNAKE_MAX_JOINTS + 1u, ref, phi, dphi, u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jc_torques(&cfg, 2u, ref, NULL, dphi, u));
    cfg.u_max = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jc_torques(&cfg, 2u, ref, phi, dphi, u));
    cfg.u_max = 5.0f;
    cfg.kp = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_jc_config_check(&cfg));
    cfg.kp = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_jc_config_check(&cfg));
    /* huge but finite gains overflow to inf inside: saturated, not inf */
    cfg.kp = 3e38f;
    ref[0] = 3e38f;
    phi[0] = -3e38f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jc_torques(&cfg, 2u, ref, phi, dphi, u));
    TEST_ASSERT_EQUAL_FLOAT(5.0f, u[0]);
}

/* Fuzz regression: kp = 0 with ref - phi overflowing takes the overflow path
 * (0 * inf = NaN); the damping term there must not lose the low bits of a
 * subnormal rate (4099 x 2^-149, odd, so halving it would round). */
static void test_overflow_path_keeps_a_small_damping_term(void)
{
    const snake_jc_config_t cfg = {0.0f, 1e30f, 2.0f};
    const float ref[1] = {-3.4e38f}, phi[1] = {1e37f};
    volatile float rate = 4099.0f * 1.40129846e-45f, kd = 1e30f;
    const float dphi[1] = {rate};
    const float want = -(kd * rate);
    float u[1] = {7.0f};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jc_torques(&cfg, 1u, ref, phi, dphi, u));
    TEST_ASSERT_TRUE(u[0] == want);
}

static void test_clamp(void)
{
    float r[4] = {0.5f, -2.0f, 2.0f, 0.0f};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_clamp_refs(1.0f, 4u, r));
    TEST_ASSERT_EQUAL_FLOAT(0.5f, r[0]);
    TEST_ASSERT_EQUAL_FLOAT(-1.0f, r[1]);
    TEST_ASSERT_EQUAL_FLOAT(1.0f, r[2]);
    r[3] = NAN;
    r[0] = 5.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_clamp_refs(1.0f, 4u, r));
    TEST_ASSERT_EQUAL_FLOAT(5.0f, r[0]); /* nothing touched */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_clamp_refs(0.0f, 4u, r));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_clamp_refs(NAN, 4u, r));
}

/* Each gain of the configuration non-finite or out of range in turn, each
 * array NULL in turn, each sample non-finite in turn: the exact status and
 * the torques as they were. */
static void test_each_refused_operand_keeps_the_torques(void)
{
    static const struct {
        snake_jc_config_t cfg;
        int st;
    } cfgs[] = {
        {{NAN, 0.2f, 5.0f}, SNAKE_E_NONFINITE},  {{20.0f, INFINITY, 5.0f}, SNAKE_E_NONFINITE},
        {{20.0f, 0.2f, NAN}, SNAKE_E_NONFINITE}, {{-1.0f, 0.2f, 5.0f}, SNAKE_E_RANGE},
        {{20.0f, -0.2f, 5.0f}, SNAKE_E_RANGE},   {{20.0f, 0.2f, 0.0f}, SNAKE_E_RANGE},
    };
    const snake_jc_config_t ok = {20.0f, 0.2f, 5.0f};
    float in[3][2] = {{0.1f, 0.2f}, {0.0f, 0.0f}, {0.0f, 0.0f}}, u[2] = {7.0f, 7.0f};
    const float u0[2] = {7.0f, 7.0f};
    size_t i, k;
    for (i = 0; i < sizeof cfgs / sizeof cfgs[0]; ++i) {
        TEST_ASSERT_EQUAL_INT(cfgs[i].st, snake_jc_config_check(&cfgs[i].cfg));
        TEST_ASSERT_EQUAL_INT(cfgs[i].st,
                              snake_jc_torques(&cfgs[i].cfg, 2u, in[0], in[1], in[2], u));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jc_config_check(NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jc_torques(&ok, 2u, NULL, in[1], in[2], u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jc_torques(&ok, 2u, in[0], NULL, in[2], u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jc_torques(&ok, 2u, in[0], in[1], NULL, u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_jc_torques(&ok, 2u, in[0], in[1], in[2], NULL));
    for (k = 0; k < 3u; ++k) {
        const float keep = in[k][1];
        in[k][1] = NAN;
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_jc_torques(&ok, 2u, in[0], in[1], in[2], u));
        in[k][1] = keep;
    }
    TEST_ASSERT_EQUAL_MEMORY(u0, u, sizeof u);
}

/* The overflow path with a large gain on a small half error: kp e/2 stays
 * finite and kp is scaled alone; the torque saturates on its exact side. */
static void test_overflow_with_a_large_gain_and_a_small_error(void)
{
    const snake_jc_config_t cfg = {3.0e38f, 3.0e38f, 5.0f};
    const float ref[1] = {1.5f}, phi[1] = {0.0f}, dphi[1] = {-1.7f};
    float u[1] = {0.0f};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_jc_torques(&cfg, 1u, ref, phi, dphi, u));
    TEST_ASSERT_EQUAL_FLOAT(5.0f, u[0]);
}

static void test_clamp_refusals_keep_the_references(void)
{
    float r[2] = {0.5f, -0.5f};
    const float r0[2] = {0.5f, -0.5f};
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_clamp_refs(1.0f, 2u, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_clamp_refs(1.0f, SNAKE_MAX_JOINTS + 1u, r));
    TEST_ASSERT_EQUAL_MEMORY(r0, r, sizeof r);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_pd_law_and_saturation);
    RUN_TEST(test_rejects_bad_input_and_keeps_output);
    RUN_TEST(test_overflow_path_keeps_a_small_damping_term);
    RUN_TEST(test_clamp);
    RUN_TEST(test_each_refused_operand_keeps_the_torques);
    RUN_TEST(test_overflow_with_a_large_gain_and_a_small_error);
    RUN_TEST(test_clamp_refusals_keep_the_references);
    return UNITY_END();
}
