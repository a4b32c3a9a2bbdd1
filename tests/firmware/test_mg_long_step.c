/* SPDX-License-Identifier: MIT */
/* One over-long snake_mg_step must be refused whole.
 *
 * After a normal run, a tick whose head advance v_shape dt needs more SCPs
 * than the ring can hold returns SNAKE_E_RANGE and leaves every byte of
 * snake_mg_t as it was; the next normal tick succeeds. A long tick that
 * fits still succeeds. Lateral undulation at N = 2, 10, 20, 64 (as many as
 * this build allows) and concertina. */
#include <string.h>
#include "fw_test_util.h"
#include "snake/motion.h"
#include "snake/gait.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_mg_t mg;
static snake_mg_t before;
static snake_mg_config_t cfg;
static snake_gait_t gait;
static float phi[SNAKE_MAX_JOINTS];
static float phi_before[SNAKE_MAX_JOINTS];

static void start(uint16_t n, int concertina)
{
    const float L = 0.1f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&cfg, n, L));
    if (concertina) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_concertina(&gait, L));
    } else {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&gait, L));
    }
    /* Zero the whole struct first so padding compares equal in memcmp. */
    memset(&mg, 0, sizeof mg);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&mg, &cfg, &gait));
}

static void run_ticks(int ticks, uint16_t n)
{
    int k;
    for (k = 0; k < ticks; ++k) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_mg_step(&mg, 0.01f, 0.0f, 0.0f, phi, (uint16_t)(n - 1u)));
    }
}

/* A refused step leaves mg and phi_ref exactly as they were. */
static void expect_refused_whole(float dt, uint16_t n)
{
    memcpy(&before, &mg, sizeof mg);
    memcpy(phi_before, phi, sizeof phi);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_mg_step(&mg, dt, 0.0f, 0.0f, phi, (uint16_t)(n - 1u)));
    TEST_ASSERT_EQUAL_INT(0, memcmp(&before, &mg, sizeof mg));
    TEST_ASSERT_EQUAL_INT(0, memcmp(phi_before, phi, sizeof phi));
}

static void check_long_step(uint16_t n, int concertina)
{
    if (n > SNAKE_MAX_LINKS) {
        TEST_IGNORE_MESSAGE("N larger than SNAKE_MAX_LINKS in this build");
    }
    start(n, concertina);
    run_ticks(2000, n);
    /* a 21.6 m head jump (lateral undulation), 150 m (concertina's SCPs lie
     * up to 1 m apart at this scale, so its ring holds more) */
    expect_refused_whole(concertina ? 1000.0f : 144.0f, n);
    expect_refused_whole(1e30f, n); /* any finite dt, however long */
    run_ticks(10, n);               /* not wedged */
    /* a long tick that fits the ring still runs: 0.3 m of head advance */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&mg, 2.0f, 0.0f, 0.0f, phi, (uint16_t)(n - 1u)));
    run_ticks(200, n);
}

static void test_long_step_n10_lateral(void)
{
    check_long_step(10u, 0);
}
static void test_long_step_n2_lateral(void)
{
    check_long_step(2u, 0);
}
static void test_long_step_n20_lateral(void)
{
    check_long_step(20u, 0);
}
static void test_long_step_n64_lateral(void)
{
    check_long_step(64u, 0);
}
static void test_long_step_n10_concertina(void)
{
    check_long_step(10u, 1);
}
static void test_long_step_n64_concertina(void)
{
    check_long_step(64u, 1);
}

/* The very first tick (a one-SCP curve, no alignment yet) is refused whole too. */
static void test_long_first_step(void)
{
    start(10u, 0);
    expect_refused_whole(144.0f, 10u);
    run_ticks(10, 10u);
}

/* Refusals leave no trace however many come in a row, interleaved with normal ticks. */
static void test_many_refusals_interleaved(void)
{
    int k;
    start(10u, 0);
    for (k = 0; k < 500; ++k) {
        run_ticks(7, 10u);
        expect_refused_whole(144.0f + (float)k, 10u);
    }
}

/* A new SCP singular in the directional controller's frame and in the last
 * SCP's frame too (the gait entry written behind the API, as envmap.c
 * places its SCPs: a lateral step with both tangents along the frame):
 * SNAKE_E_SINGULAR, and nothing changes, turns_refused included (it was
 * counted before the retry failed; found by fuzz_envmap,
 * corpus/envmap/crash-singular-retry-counted). */
static void test_singular_in_both_frames_is_refused_whole(void)
{
    start(10u, 0);
    mg.gait.dx[0] = 0.0f;
    mg.gait.dy[0] = 0.1f;
    mg.gait.alpha[0] = 0.0f;
    memcpy(&before, &mg, sizeof mg);
    memset(phi, 0x3C, sizeof phi);
    memcpy(phi_before, phi, sizeof phi);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_mg_step(&mg, 0.01f, 0.0f, 0.3f, phi, 9u));
    TEST_ASSERT_EQUAL_MEMORY(&before, &mg, sizeof mg);
    TEST_ASSERT_EQUAL_MEMORY(phi_before, phi, sizeof phi);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_long_step_n10_lateral);
    RUN_TEST(test_long_step_n2_lateral);
    RUN_TEST(test_long_step_n20_lateral);
    RUN_TEST(test_long_step_n64_lateral);
    RUN_TEST(test_long_step_n10_concertina);
    RUN_TEST(test_long_step_n64_concertina);
    RUN_TEST(test_long_first_step);
    RUN_TEST(test_many_refusals_interleaved);
    RUN_TEST(test_singular_in_both_frames_is_refused_whole);
    return UNITY_END();
}
