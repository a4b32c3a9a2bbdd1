/* SPDX-License-Identifier: MIT
 * test_target_selfcheck.c - checks the target test runner itself: Unity
 * runs, its output reaches the host, the FPU is on and single-precision
 * math from newlib's libm behaves, and the emulated core is what we think
 * (little-endian, 32-bit pointers, hard-float calling convention).
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include "unity.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static volatile float vol_two = 2.0f; /* keeps the compiler from folding */

static void test_unity_runs(void)
{
    TEST_ASSERT_EQUAL_INT(4, 2 + 2);
}

static void test_core_is_32bit_little_endian(void)
{
    uint32_t word = 0x01020304u;
    TEST_ASSERT_EQUAL_UINT(4u, sizeof(void *));
    TEST_ASSERT_EQUAL_HEX8(0x04, *(const uint8_t *)&word);
}

static void test_fpu_single_precision(void)
{
#if !defined(__ARM_FP) || !(__ARM_FP & 4) || !defined(__ARM_PCS_VFP)
    TEST_FAIL_MESSAGE("not built for a hard-float single-precision FPU");
#endif
    TEST_ASSERT_EQUAL_FLOAT(1.41421356f, sqrtf(vol_two));
    TEST_ASSERT_EQUAL_FLOAT(FLT_EPSILON, nextafterf(1.0f, 2.0f) - 1.0f);
    /* single precision really is single: 1 + eps/2 rounds back to 1 */
    TEST_ASSERT_TRUE((1.0f + FLT_EPSILON / vol_two) == 1.0f);
}

static void test_libm_float(void)
{
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, sinf(0.0f));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f, sinf(1.57079633f));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, -1.0f, cosf(3.14159265f));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.785398163f, atan2f(1.0f, 1.0f));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, -2.35619449f, atan2f(-vol_two, -vol_two));
    TEST_ASSERT_TRUE(isnan(sqrtf(-vol_two)));
    TEST_ASSERT_TRUE(isinf(vol_two / 0.0f));
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_unity_runs);
    RUN_TEST(test_core_is_32bit_little_endian);
    RUN_TEST(test_fpu_single_precision);
    RUN_TEST(test_libm_float);
    return UNITY_END();
}
