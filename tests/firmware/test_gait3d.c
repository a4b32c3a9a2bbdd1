/* SPDX-License-Identifier: MIT */
/* 3-D gait segments, sidewinding and 3-D lateral rolling
 * (firmware/src/3d/gait3d.c): each refused argument with its exact status
 * and the output as it was, the scaling, and the rolling end tangents. */
#include <string.h>
#include "fw_test_util.h"
#include "snake/gait3d.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_gait3_t g3, keep;

static void fill_gait(void)
{
    memset(&g3, 0x3C, sizeof g3);
    memcpy(&keep, &g3, sizeof g3);
}

static void assert_gait_untouched(void)
{
    TEST_ASSERT_EQUAL_MEMORY(&keep, &g3, sizeof g3);
}

/* snake_gait3_init on a two-SCP segment with one defect each: a NULL
 * pointer, a non-finite or non-positive scale, n outside 1..16, one
 * non-finite number per array, an angle at pi/2, no horizontal travel. */
static void test_init_refusals(void)
{
    enum { NUL, SCALE, N, VAL };
    static const struct {
        int kind, arg;
        float value;
        int want;
    } bad[] = {{NUL, 0, 0.0f, SNAKE_E_NULL},          {NUL, 1, 0.0f, SNAKE_E_NULL},
               {NUL, 2, 0.0f, SNAKE_E_NULL},          {NUL, 3, 0.0f, SNAKE_E_NULL},
               {NUL, 4, 0.0f, SNAKE_E_NULL},          {NUL, 5, 0.0f, SNAKE_E_NULL},
               {SCALE, 0, NAN, SNAKE_E_NONFINITE},    {SCALE, 0, 0.0f, SNAKE_E_RANGE},
               {N, 0, 0.0f, SNAKE_E_RANGE},           {N, 17, 0.0f, SNAKE_E_RANGE},
               {VAL, 0, NAN, SNAKE_E_NONFINITE},      {VAL, 1, INFINITY, SNAKE_E_NONFINITE},
               {VAL, 2, NAN, SNAKE_E_NONFINITE},      {VAL, 3, -INFINITY, SNAKE_E_NONFINITE},
               {VAL, 4, NAN, SNAKE_E_NONFINITE},      {VAL, 3, 0.5f * PI_F, SNAKE_E_RANGE},
               {VAL, 4, -0.5f * PI_F, SNAKE_E_RANGE}, {VAL, 0, -1.0f, SNAKE_E_RANGE}};
    size_t i;
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        float a[5][SNAKE_GAIT_MAX_SCPS] = {{1.0f, 0.0f}, {0.0f, 0.0f}, {0.1f}, {0.2f}, {0.1f}};
        const float *arr[5];
        uint16_t n = 2u, k;
        float scale = 0.5f;
        snake_gait3_t *g = &g3;
        for (k = 0; k < 5; ++k) arr[k] = a[k];
        if (bad[i].kind == NUL && bad[i].arg == 0) g = NULL;
        if (bad[i].kind == NUL && bad[i].arg > 0) arr[bad[i].arg - 1] = NULL;
        if (bad[i].kind == SCALE) scale = bad[i].value;
        if (bad[i].kind == N) n = (uint16_t)bad[i].arg;
        if (bad[i].kind == VAL) a[bad[i].arg][1] = bad[i].value;
        fill_gait();
        TEST_ASSERT_EQUAL_INT(
            bad[i].want, snake_gait3_init(g, n, arr[0], arr[1], arr[2], arr[3], arr[4], scale));
        assert_gait_untouched();
    }
}

/* Accepted: dx, dy, dz scaled, the angles as given; travel along y only
 * (sum dx = 0) is travel. */
static void test_init_scales_and_accepts_sideways_travel(void)
{
    static const float dx[2] = {1.0f, -1.0f}, dy[2] = {0.5f, 0.0f}, dz[2] = {0.2f, -0.4f};
    static const float alpha[2] = {0.3f, -0.3f}, beta[2] = {0.1f, -0.2f};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_init(&g3, 2u, dx, dy, dz, alpha, beta, 0.5f));
    TEST_ASSERT_EQUAL_UINT16(2u, g3.n);
    TEST_ASSERT_EQUAL_FLOAT(-0.5f, g3.dx[1]);
    TEST_ASSERT_EQUAL_FLOAT(0.25f, g3.dy[0]);
    TEST_ASSERT_EQUAL_FLOAT(-0.2f, g3.dz[1]);
    TEST_ASSERT_EQUAL_FLOAT(-0.3f, g3.alpha[1]);
    TEST_ASSERT_EQUAL_FLOAT(-0.2f, g3.beta[1]);
}

/* Lifting a planar gait: NULL either side, n outside 1..16, one non-finite
 * dx, dy or alpha; sidewinding with a bad lift or elevation. */
static void test_from_planar_and_sidewinding_refusals(void)
{
    static const struct {
        float lift, beta_max;
        int want;
    } side[] = {{NAN, 0.3f, SNAKE_E_NONFINITE}, {0.5f, INFINITY, SNAKE_E_NONFINITE},
                {-0.1f, 0.3f, SNAKE_E_RANGE},   {4.5f, 0.3f, SNAKE_E_RANGE},
                {0.5f, -0.1f, SNAKE_E_RANGE},   {0.5f, 0.5f * PI_F, SNAKE_E_RANGE}};
    static const uint16_t bad_n[2] = {0u, SNAKE_GAIT_MAX_SCPS + 1u};
    static snake_gait_t pg;
    size_t i;
    fill_gait();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&pg, 0.2f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait3_from_planar(NULL, &pg));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait3_from_planar(&g3, NULL));
    for (i = 0; i < 2; ++i) {
        snake_gait_t b = pg;
        b.n = bad_n[i];
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_gait3_from_planar(&g3, &b));
    }
    for (i = 0; i < 3; ++i) {
        snake_gait_t b = pg;
        float *f = i == 0u ? &b.dx[2] : (i == 1u ? &b.dy[2] : &b.alpha[2]);
        *f = NAN;
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_gait3_from_planar(&g3, &b));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait3_sidewinding(NULL, 0.2f, 0.5f, 0.3f));
    for (i = 0; i < sizeof side / sizeof side[0]; ++i)
        TEST_ASSERT_EQUAL_INT(side[i].want,
                              snake_gait3_sidewinding(&g3, 0.2f, side[i].lift, side[i].beta_max));
    assert_gait_untouched();
}

/* The rolling parameters: snake_roll3_default's refusals, then one defect
 * per field of a default set (non-finite, amp <= 0, angle outside
 * [0, pi/2), vertical outside [0, 1], angle (1 + |steer|) at pi/2), and
 * the time, link and omega arguments. The SCPs stay as they were. */
static void test_rolling_refusals(void)
{
    static const struct {
        int field;
        float value;
        int want;
    } bad[] = {{0, NAN, SNAKE_E_NONFINITE},      {1, NAN, SNAKE_E_NONFINITE},
               {2, INFINITY, SNAKE_E_NONFINITE}, {3, NAN, SNAKE_E_NONFINITE},
               {4, NAN, SNAKE_E_NONFINITE},      {0, 0.0f, SNAKE_E_RANGE},
               {1, -0.1f, SNAKE_E_RANGE},        {1, 0.5f * PI_F, SNAKE_E_RANGE},
               {3, -0.1f, SNAKE_E_RANGE},        {3, 1.1f, SNAKE_E_RANGE},
               {4, 0.6f, SNAKE_E_RANGE},         {2, 0.0f, SNAKE_E_RANGE}};
    static const struct {
        float t, l;
        uint16_t n;
        int want;
    } args[] = {{INFINITY, 0.2f, 10u, SNAKE_E_NONFINITE},
                {0.0f, NAN, 10u, SNAKE_E_NONFINITE},
                {0.0f, 0.2f, 1u, SNAKE_E_RANGE},
                {0.0f, 0.2f, SNAKE_MAX_LINKS + 1u, SNAKE_E_RANGE},
                {0.0f, 0.0f, 10u, SNAKE_E_RANGE}};
    snake_roll3_t rp, def;
    snake_scp3_t out[3], kept[3];
    size_t i;
    memset(out, 0x3C, sizeof out);
    memcpy(kept, out, sizeof out);
    memset(&rp, 0x3C, sizeof rp);
    def = rp;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_roll3_default(NULL, 0.2f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_roll3_default(&rp, NAN));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_roll3_default(&rp, 0.0f));
    TEST_ASSERT_EQUAL_MEMORY(&def, &rp, sizeof rp);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_roll3_default(&def, 0.2f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait3_rolling_scps(0.0f, 10u, 0.2f, NULL, out));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait3_rolling_scps(0.0f, 10u, 0.2f, &def, NULL));
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        float *f[5];
        rp = def;
        f[0] = &rp.amp;
        f[1] = &rp.angle;
        f[2] = &rp.omega;
        f[3] = &rp.vertical;
        f[4] = &rp.steer;
        *f[bad[i].field] = bad[i].value;
        TEST_ASSERT_EQUAL_INT(bad[i].want, snake_gait3_rolling_scps(0.0f, 10u, 0.2f, &rp, out));
    }
    for (i = 0; i < sizeof args / sizeof args[0]; ++i)
        TEST_ASSERT_EQUAL_INT(args[i].want,
                              snake_gait3_rolling_scps(args[i].t, args[i].n, args[i].l, &def, out));
    TEST_ASSERT_EQUAL_MEMORY(kept, out, sizeof out);
}

/* vertical = 0 at t = 0: both ends sit on the body axis (o = 0) with their
 * tangents along it; a quarter period later both are out by amp in y, the
 * tail tilted towards the axis and the head away from it by the full angle. */
static void test_rolling_end_on_the_axis(void)
{
    snake_roll3_t rp;
    snake_scp3_t out[3];
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_roll3_default(&rp, 0.2f));
    rp.vertical = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_rolling_scps(0.0f, 10u, 0.2f, &rp, out));
    TEST_ASSERT_TRUE(out[0].p.x == 0.0f && out[0].p.y == 0.0f && out[0].p.z == 0.0f);
    TEST_ASSERT_TRUE(out[0].alpha == 0.0f && out[0].beta == 0.0f);
    TEST_ASSERT_EQUAL_FLOAT(1.0f, out[1].p.x);
    TEST_ASSERT_TRUE(out[2].p.x == 2.0f && out[2].p.y == 0.0f && out[2].p.z == 0.0f);
    /* a quarter period later both ends are at +amp in y, tilted by angle */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_rolling_scps(2.0f, 10u, 0.2f, &rp, out));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, rp.amp, out[0].p.y);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, -rp.angle, out[0].alpha);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, rp.angle, out[2].alpha);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_init_refusals);
    RUN_TEST(test_init_scales_and_accepts_sideways_travel);
    RUN_TEST(test_from_planar_and_sidewinding_refusals);
    RUN_TEST(test_rolling_refusals);
    RUN_TEST(test_rolling_end_on_the_axis);
    return UNITY_END();
}
