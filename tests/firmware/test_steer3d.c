/* SPDX-License-Identifier: MIT */
/* The conical rolling arc and the heading PI (firmware/src/3d/steer3d.c):
 * each refused argument with its exact status and the output as it was;
 * the arc's geometry against its closed form (cone 0: a circular arc);
 * the rotation about the body axis; the PI's law, wrap and anti-windup. */
#include <string.h>
#include "fw_test_util.h"
#include "fw_test_util3d.h"
#include "snake/steer3d.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_scp3_t out[SNAKE_CONE3_SCPS], keep[SNAKE_CONE3_SCPS];

static void fill_out(void)
{
    memset(out, 0x3C, sizeof out);
    memcpy(keep, out, sizeof out);
}

static void test_cone_refusals(void)
{
    snake_cone3_t p;
    float m = -7.0f;
    static const struct {
        float t, link, angle, omega, cone;
        uint16_t n;
        int want;
    } bad[] = {
        {NAN, 0.2f, 1.0f, 0.7f, 0.0f, 10u, SNAKE_E_NONFINITE},
        {0.0f, INFINITY, 1.0f, 0.7f, 0.0f, 10u, SNAKE_E_NONFINITE},
        {0.0f, 0.2f, NAN, 0.7f, 0.0f, 10u, SNAKE_E_NONFINITE},
        {0.0f, 0.2f, 1.0f, NAN, 0.0f, 10u, SNAKE_E_NONFINITE},
        {0.0f, 0.2f, 1.0f, 0.7f, NAN, 10u, SNAKE_E_NONFINITE},
        {0.0f, 0.2f, 1.0f, 0.7f, 0.0f, 1u, SNAKE_E_RANGE},
        {0.0f, 0.2f, 1.0f, 0.7f, 0.0f, SNAKE_MAX_LINKS + 1u, SNAKE_E_RANGE},
        {0.0f, 0.0f, 1.0f, 0.7f, 0.0f, 10u, SNAKE_E_RANGE},
        {0.0f, 0.2f, 0.0f, 0.7f, 0.0f, 10u, SNAKE_E_RANGE},
        {0.0f, 0.2f, 0.5f * PI_F, 0.7f, 0.0f, 10u, SNAKE_E_RANGE},
        {0.0f, 0.2f, 1.0f, 0.0f, 0.0f, 10u, SNAKE_E_RANGE},
        {0.0f, 0.2f, 1.0f, 0.7f, 1.01f, 10u, SNAKE_E_RANGE},
        {0.0f, 0.2f, 1.0f, 0.7f, -1.01f, 10u, SNAKE_E_RANGE},
        /* N = 2: the end tangent limit is below |cone| = 1 */
        {0.0f, 0.2f, 1.0f, 0.7f, 1.0f, 2u, SNAKE_E_RANGE},
    };
    size_t i;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_cone3_default(NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cone3_default(&p));
    fill_out();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait3_cone_scps(0.0f, 10u, 0.2f, NULL, out));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_gait3_cone_scps(0.0f, 10u, 0.2f, &p, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_cone3_max(10u, 0.2f, 1.0f, NULL));
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        p.angle = bad[i].angle;
        p.omega = bad[i].omega;
        p.cone = bad[i].cone;
        fill_out();
        TEST_ASSERT_EQUAL_INT_MESSAGE(
            bad[i].want, snake_gait3_cone_scps(bad[i].t, bad[i].n, bad[i].link, &p, out), "case");
        TEST_ASSERT_EQUAL_MEMORY(keep, out, sizeof out);
    }
    /* snake_cone3_max: refused inputs keep *max; a too large angle for
     * the body fits no cone (angle 1.5 rad over N = 2 links of 0.2 m) */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_cone3_max(10u, NAN, 1.0f, &m));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_cone3_max(1u, 0.2f, 1.0f, &m));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_cone3_max(2u, 0.2f, 1.5f, &m));
    /* links of 1e-30 m: the squared half range underflows to 0, the bound
     * is not finite and no cone is offered */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_cone3_max(10u, 1e-30f, 1.0f, &m));
    TEST_ASSERT_EQUAL_FLOAT(-7.0f, m);
}

/* cone 0 at N = 10, l = 0.2, angle pi/3: a circular arc of radius
 * R = (L/2) / angle through the middle (1, 0, 0); at t = 0 its plane is
 * the vertical x-z plane (w along +z), so each SCP is at
 * (1 + R sin(s/R), 0, R (1 - cos(s/R))) with s = -1.1 .. 1.1 m. */
static void test_cone_zero_is_a_circular_arc(void)
{
    snake_cone3_t p;
    const float half = 1.0f, R = half / (PI_F / 3.0f), h = 1.1f / 2.0f;
    uint16_t k;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cone3_default(&p));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_cone_scps(0.0f, 10u, 0.2f, &p, out));
    for (k = 0; k < SNAKE_CONE3_SCPS; ++k) {
        const float s = h * ((float)k - 2.0f);
        TEST_ASSERT_FLOAT_WITHIN(2e-6f, half + R * sinf(s / R), out[k].p.x);
        TEST_ASSERT_FLOAT_WITHIN(1e-7f, 0.0f, out[k].p.y);
        TEST_ASSERT_FLOAT_WITHIN(2e-6f, R * (1.0f - cosf(s / R)), out[k].p.z);
        /* tangent elevation: the arc falls towards the middle, rises after it */
        TEST_ASSERT_FLOAT_WITHIN(2e-6f, s / R, out[k].beta);
    }
    /* symmetric: the ends at the same height */
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, out[0].p.z, out[4].p.z);
}

/* cone != 0: the head end curled more; the tangent angle of each SCP is
 * theta(sigma) of the header; a quarter period turns the plane about the
 * body axis (z -> y) and keeps the distances from the axis. */
static void test_cone_slope_and_rotation(void)
{
    snake_cone3_t p;
    snake_scp3_t q[SNAKE_CONE3_SCPS];
    const float k0 = (PI_F / 3.0f) / 1.0f, h = 1.1f / 2.0f;
    uint16_t k;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cone3_default(&p));
    p.cone = 0.5f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_cone_scps(0.0f, 10u, 0.2f, &p, out));
    for (k = 0; k < SNAKE_CONE3_SCPS; ++k) {
        const float s = h * ((float)k - 2.0f);
        const float th = -k0 * (s + 0.5f * s * s / 2.0f);
        /* in the x-z plane: beta = -theta, alpha = 0 (tangent forward) */
        TEST_ASSERT_FLOAT_WITHIN(2e-6f, -th, out[k].beta);
        TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, out[k].alpha);
    }
    TEST_ASSERT_TRUE(out[4].p.z > out[0].p.z + 0.05f); /* head end further off the axis */
    /* a quarter period (omega pi/4: 2 s) later: w along +y */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_cone_scps(2.0f, 10u, 0.2f, &p, q));
    for (k = 0; k < SNAKE_CONE3_SCPS; ++k) {
        TEST_ASSERT_FLOAT_WITHIN(2e-6f, out[k].p.x, q[k].p.x);
        TEST_ASSERT_FLOAT_WITHIN(2e-6f, out[k].p.z, q[k].p.y);
        TEST_ASSERT_FLOAT_WITHIN(2e-6f, 0.0f, q[k].p.z);
    }
    /* the mirror: cone -0.5 swaps head and tail distances */
    p.cone = -0.5f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_cone_scps(0.0f, 10u, 0.2f, &p, q));
    TEST_ASSERT_FLOAT_WITHIN(2e-6f, out[4].p.z, q[0].p.z);
    TEST_ASSERT_FLOAT_WITHIN(2e-6f, 2.0f - out[4].p.x, q[0].p.x);
}

/* The largest cone: closed form, capped at 1, and accepted/refused at it. */
static void test_cone_max(void)
{
    snake_cone3_t p;
    float m = 0.0f;
    const float k0 = 1.0f / 0.2f, se = 0.3f; /* N = 2, angle 1: L/2 = 0.2 */
    const float want = (SNAKE_CONE3_MAX_END / k0 - se) * 0.4f / (se * se);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cone3_max(2u, 0.2f, 1.0f, &m));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, want, m);
    TEST_ASSERT_TRUE(m > 0.0f && m < 1.0f);
    p.angle = 1.0f;
    p.omega = 1.0f;
    p.cone = 0.999f * m;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_cone_scps(0.3f, 2u, 0.2f, &p, out));
    p.cone = -1.001f * m;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_gait3_cone_scps(0.3f, 2u, 0.2f, &p, out));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_cone3_max(10u, 0.2f, PI_F / 3.0f, &m));
    TEST_ASSERT_EQUAL_FLOAT(1.0f, m);
}

static void test_pi_refusals(void)
{
    snake_hdg_pi_t c, k;
    float u = 5.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_hdg_pi_init(NULL, 1.0f, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_init(&c, 2.0f, 0.5f, 1.0f));
    k = c;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_hdg_pi_init(&c, NAN, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_hdg_pi_init(&c, 1.0f, INFINITY, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_hdg_pi_init(&c, 1.0f, 0.0f, NAN));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_hdg_pi_init(&c, -1.0f, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_hdg_pi_init(&c, 1.0f, -1.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_hdg_pi_init(&c, 2e6f, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_hdg_pi_init(&c, 1.0f, 2e6f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_hdg_pi_init(&c, 1.0f, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_hdg_pi_init(&c, 1.0f, 0.0f, 2e6f));
    TEST_ASSERT_EQUAL_MEMORY(&k, &c, sizeof c);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_hdg_pi_step(NULL, 0.01f, 0.0f, 0.0f, &u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_hdg_pi_step(&c, 0.01f, 0.0f, 0.0f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_hdg_pi_step(&c, NAN, 0.0f, 0.0f, &u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_hdg_pi_step(&c, 0.01f, NAN, 0.0f, &u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_hdg_pi_step(&c, 0.01f, 0.0f, INFINITY, &u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_hdg_pi_step(&c, 0.0f, 0.0f, 0.0f, &u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_hdg_pi_step(&c, 1.5f, 0.0f, 0.0f, &u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_hdg_pi_step(&c, 0.01f, 2e4f, 0.0f, &u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_hdg_pi_step(&c, 0.01f, 0.0f, -2e4f, &u));
    TEST_ASSERT_EQUAL_MEMORY(&k, &c, sizeof c);
    TEST_ASSERT_EQUAL_FLOAT(5.0f, u);
}

/* u = kp e + ki I; the error wrapped to (-pi, pi]; saturated at u_max with
 * the integral held while it would push further. */
static void test_pi_law_wrap_and_windup(void)
{
    snake_hdg_pi_t c;
    float u = 0.0f;
    int i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_init(&c, 2.0f, 0.5f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_step(&c, 0.1f, 0.0f, 0.2f, &u));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 2.0f * 0.2f + 0.5f * 0.02f, u);
    TEST_ASSERT_FLOAT_WITHIN(1e-7f, 0.02f, c.integral);
    /* 350 deg ahead is 10 deg behind: the wrapped error is -10 deg */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_init(&c, 2.0f, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_step(&c, 0.1f, 0.0f, 350.0f * PI_F / 180.0f, &u));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, -2.0f * 10.0f * PI_F / 180.0f, u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_step(&c, 0.1f, 4.0f * PI_F + 0.1f, 0.0f, &u));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, -0.2f, u);
    /* 350 deg behind is 10 deg ahead */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_step(&c, 0.1f, 0.0f, -350.0f * PI_F / 180.0f, &u));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 2.0f * 10.0f * PI_F / 180.0f, u);
    /* saturation: a large error for 100 ticks keeps u at u_max and the
     * integral at what the first unsaturated ticks gave */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_init(&c, 1.0f, 1.0f, 0.5f));
    for (i = 0; i < 100; ++i)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_step(&c, 0.1f, 0.0f, 1.0f, &u));
    TEST_ASSERT_EQUAL_FLOAT(0.5f, u);
    TEST_ASSERT_TRUE(c.integral <= 0.1f + 1e-6f);
    /* back at the reference: u leaves saturation at once (no wound-up I) */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_step(&c, 0.1f, 1.0f, 1.0f, &u));
    TEST_ASSERT_TRUE(fabsf(u) <= 0.1f + 1e-6f);
    /* the same the other way */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_init(&c, 1.0f, 1.0f, 0.5f));
    for (i = 0; i < 100; ++i)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_step(&c, 0.1f, 1.0f, 0.0f, &u));
    TEST_ASSERT_EQUAL_FLOAT(-0.5f, u);
    TEST_ASSERT_TRUE(c.integral >= -0.1f - 1e-6f);
    /* the integral term is bounded at 1e6: with ki = 1e6 one tick of pi rad
     * for 1 s would give 3.1e6, so I is held at 0 (kp = 0, u_max 1e6) */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_init(&c, 0.0f, 1e6f, 1e6f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_hdg_pi_step(&c, 1.0f, 0.0f, 3.1f, &u));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, c.integral);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, u);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_cone_refusals);
    RUN_TEST(test_cone_zero_is_a_circular_arc);
    RUN_TEST(test_cone_slope_and_rotation);
    RUN_TEST(test_cone_max);
    RUN_TEST(test_pi_refusals);
    RUN_TEST(test_pi_law_wrap_and_windup);
    return UNITY_END();
}
