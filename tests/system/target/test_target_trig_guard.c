/* SPDX-License-Identifier: MIT
 * test_target_trig_guard.c - the adaptive images' sinf/cosf guard
 * (apps/m4f_adaptive/libm_guard.c) on the target, linked as they are
 * (-Wl,--wrap=sinf,--wrap=cosf and the faulting __kernel_rem_pio2f in place
 * of newlib's): an argument up to the bound reaches libm as it is, bit for
 * bit; a larger one is folded first and reaches no fault, for libm's callers
 * here and in the library (fw_dir, snake_scp_place).
 */
#include <math.h>
#include <string.h>
#include "unity.h"
#include "snake/geom.h"
#include "fw_internal.h"

float __real_sinf(float x);
float __real_cosf(float x);

void setUp(void)
{
}
void tearDown(void)
{
}

static const float big[] = {100.001f, 250.0f, 1.0e4f, -3.0e7f, 3.4e38f};

static void same_bits(float a, float b)
{
    TEST_ASSERT_EQUAL_MEMORY(&a, &b, sizeof a);
}

void test_up_to_the_bound_libm_gets_the_argument_itself(void)
{
    const float a[] = {0.0f, -0.0f, 0.5f, -3.5f, 57.3f, 99.99f, 100.0f, -100.0f};
    size_t i;
    for (i = 0; i < sizeof a / sizeof a[0]; ++i) {
        same_bits(sinf(a[i]), __real_sinf(a[i]));
        same_bits(cosf(a[i]), __real_cosf(a[i]));
    }
    TEST_ASSERT_TRUE(isnan(sinf(NAN)));
    TEST_ASSERT_TRUE(isnan(cosf(INFINITY)));
}

/* Beyond the bound: the folded angle's result, no fault. */
void test_beyond_it_the_argument_is_folded(void)
{
    size_t i;
    for (i = 0; i < sizeof big / sizeof big[0]; ++i) {
        const float w = snake_wrap_angle(big[i]);
        TEST_ASSERT_TRUE(fabsf(w) <= SNAKE_PI);
        same_bits(sinf(big[i]), __real_sinf(w));
        same_bits(cosf(-big[i]), __real_cosf(-w));
    }
}

/* The library's calls are wrapped too. */
void test_library_calls_go_through_the_guard(void)
{
    size_t i;
    for (i = 0; i < sizeof big / sizeof big[0]; ++i) {
        const float w = snake_wrap_angle(big[i]);
        snake_scp_t prev, a;
        memset(&prev, 0, sizeof prev);
        prev.p.x = 1.0f;
        prev.psi = big[i];
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_scp_place(&prev, 0.3f, 0.0f, 0.0f, 0.0f, &a));
        same_bits(a.p.x, 1.0f + __real_cosf(w) * 0.3f);
        same_bits(a.p.y, __real_sinf(w) * 0.3f);
    }
}

/* Up to 2^7 pi/2 newlib reduces on its medium path, without the large one. */
void test_libm_medium_arguments_need_no_large_reduction(void)
{
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, -0.71487643f, __real_sinf(150.0f));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.99808f, __real_cosf(201.0f));
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_up_to_the_bound_libm_gets_the_argument_itself);
    RUN_TEST(test_beyond_it_the_argument_is_folded);
    RUN_TEST(test_library_calls_go_through_the_guard);
    RUN_TEST(test_libm_medium_arguments_need_no_large_reduction);
    return UNITY_END();
}
