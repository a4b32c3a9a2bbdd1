/* SPDX-License-Identifier: MIT */
/* The virtual snake: alignment invariants, the chord search, error paths. */
#include <string.h>
#include "fw_test_util.h"
#include "snake/vsnake.h"
#include "vsnake_internal.h" /* snake_vsnake_chord_search */
#include "snake/gait.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_curve_t c;
static snake_vsnake_t v;

/* Every point on the curve lies on S(s); every chord is one link length. */
static void assert_invariants(const snake_vsnake_t *vs, const snake_curve_t *cv, float tol)
{
    int k;
    for (k = 0; k <= (int)vs->n_links; ++k) {
        if (vs->inside[k]) {
            snake_vec2_t p;
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_eval(cv, vs->s[k], &p));
            TEST_ASSERT_FLOAT_WITHIN(tol, p.x, vs->point[k].x);
            TEST_ASSERT_FLOAT_WITHIN(tol, p.y, vs->point[k].y);
        }
        if (k > 0) {
            TEST_ASSERT_FLOAT_WITHIN(tol, vs->link_length, dist2f(vs->point[k], vs->point[k - 1]));
            TEST_ASSERT_FLOAT_WITHIN(
                1e-5f,
                atan2f(vs->point[k].y - vs->point[k - 1].y, vs->point[k].x - vs->point[k - 1].x),
                vs->theta[k - 1]);
        }
    }
    for (k = 1; k < (int)vs->n_links; ++k) {
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, snake_wrap_angle(vs->theta[k - 1] - vs->theta[k]),
                                 vs->phi[k - 1]);
    }
}

static void test_straight_curve_gives_zero_angles(void)
{
    int k;
    mk_straight(&c, 12, 0.3f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_vsnake_align_head(&c, 10u, 0.2f, 11.0f, &v));
    assert_invariants(&v, &c, 2e-6f);
    for (k = 0; k < 9; ++k) TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, v.phi[k]);
    for (k = 0; k <= 10; ++k) TEST_ASSERT_EQUAL_UINT8(1u, v.inside[k]);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 3.3f - 2.0f, v.point[0].x);
}

static void test_circular_arc_gives_equal_angles(void)
{
    /* SCPs every 10 deg on a circle of radius 1: the Bezier pieces follow it
     * to ~1e-5 R, and every joint angle is -2 asin(L / 2R) (CCW curve, the
     * link angle grows towards the head, so phi_i = theta_i - theta_{i+1} < 0). */
    const float R = 1.0f, L = 0.2f;
    const float expect = -2.0f * asinf(L / (2.0f * R));
    int k;
    mk_circle(&c, 30, R, 10.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_vsnake_align_head(&c, 12u, L, 25.3f, &v));
    assert_invariants(&v, &c, 3e-6f);
    for (k = 0; k < 11; ++k) TEST_ASSERT_FLOAT_WITHIN(2e-4f, expect, v.phi[k]);
}

static void test_outside_joints_are_zero_and_straight(void)
{
    int k, inside = 0;
    snake_gait_t g;
    snake_scp_t s = mk_scp(0.0f, 0.0f, 0.0f, 0.0f), n;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&g, 0.2f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(&c));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &s));
    for (k = 0; k < 3; ++k) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_scp_place(&s, g.dx[k], g.dy[k], 0.0f, g.alpha[k], &n));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &n));
        s = n;
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_vsnake_align_head(&c, 10u, 0.2f, 2.5f, &v));
    assert_invariants(&v, &c, 3e-6f);
    for (k = 0; k <= 10; ++k) inside += v.inside[k];
    TEST_ASSERT_TRUE(inside >= 2 && inside < 11);
    for (k = 1; k < 10; ++k) {
        if (!v.inside[k]) TEST_ASSERT_EQUAL_FLOAT(0.0f, v.phi[k - 1]);
    }
    /* Head at the very start: everything but the head is outside. */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_vsnake_align_head(&c, 10u, 0.2f, 0.0f, &v));
    for (k = 0; k < 9; ++k) TEST_ASSERT_EQUAL_FLOAT(0.0f, v.phi[k]);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, -2.0f, v.point[0].x); /* straight behind S(0) along -x */
}

/* Brute force in double: the largest s < s_from where |S(s) - c| crosses r. */
static double brute_backward(const snake_curve_t *cv, snake_vec2_t ctr, double r, float s_from)
{
    const int n = 40000;
    double prev_f = 0.0, s_prev = s_from;
    int k;
    for (k = 0; k <= n; ++k) {
        const double s = (double)s_from * (1.0 - (double)k / n);
        snake_vec2_t p;
        double f;
        (void)snake_curve_eval(cv, (float)s, &p);
        {
            const double ex = (double)p.x - (double)ctr.x, ey = (double)p.y - (double)ctr.y;
            f = sqrt(ex * ex + ey * ey) - r;
        }
        if (k > 0 && ((prev_f < 0.0) != (f < 0.0))) return 0.5 * (s + s_prev);
        prev_f = f;
        s_prev = s;
    }
    return -1.0;
}

static void test_chord_search_finds_the_nearest_root(void)
{
    /* A tight hairpin: a circle around a point near the bend crosses the
     * curve several times inside one segment. Sampling with a coarse step
     * would miss the pair of close crossings; the search must not. */
    snake_scp_t a = mk_scp(0.0f, 0.0f, 0.0f, DEG_F(80.0f));
    snake_scp_t b = mk_scp(0.1f, 0.0f, 0.0f, DEG_F(-80.0f));
    snake_scp_t d = mk_scp(0.2f, 0.3f, 0.0f, DEG_F(80.0f));
    snake_vec2_t ctr;
    test_rng_t rng = {12345u};
    int trial;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(&c));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &a));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &b));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &d));
    for (trial = 0; trial < 60; ++trial) {
        const float s_from = rng_uniform(&rng, 0.05f, 2.0f);
        const float r = rng_uniform(&rng, 0.01f, 0.4f);
        float s;
        double ref;
        snake_status_t st;
        (void)snake_curve_eval(&c, s_from, &ctr);
        ref = brute_backward(&c, ctr, (double)r, s_from);
        st = snake_vsnake_chord_search(&c, ctr, r, s_from, -1, &s);
        if (ref < 0.0) {
            TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, st);
        } else {
            snake_vec2_t p;
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, st);
            TEST_ASSERT_FLOAT_WITHIN(2e-4f, (float)ref, s);
            (void)snake_curve_eval(&c, s, &p);
            TEST_ASSERT_FLOAT_WITHIN(2e-6f, r, dist2f(p, ctr));
        }
    }
}

static void test_align_around_fixed_joint(void)
{
    snake_scp_t scps[3];
    int k;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_rolling_scps(2.0f, 10u, 0.2f, scps)); /* sin = 1 */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(&c));
    for (k = 0; k < 3; ++k) TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &scps[k]));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_vsnake_align_joint(&c, 10u, 0.2f, 5u, 1.0f, &v));
    assert_invariants(&v, &c, 3e-6f);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f, v.point[5].x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, v.point[5].y);
    /* The curve is mirror-symmetric about x = 1: so are the joint angles. */
    for (k = 1; k <= 4; ++k) TEST_ASSERT_FLOAT_WITHIN(1e-5f, v.phi[5 - k - 1], v.phi[5 + k - 1]);
    /* Bent: the arc opens upwards, so the link angle grows from tail to head
     * (CCW) and phi_i = theta_i - theta_{i+1} is negative. */
    TEST_ASSERT_TRUE(v.phi[4] < -0.05f);
    /* Head end off the far end of the curve is laid straight on. */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_vsnake_align_joint(&c, 10u, 0.2f, 2u, 1.5f, &v));
    assert_invariants(&v, &c, 3e-6f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake_align_joint(&c, 10u, 0.2f, 11u, 1.0f, &v));
}

static void test_error_paths(void)
{
    snake_vec2_t ctr = {0.0f, 0.0f};
    float s = 7.0f;
    mk_straight(&c, 5, 0.3f);
    v.n_links = 77u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake_align_head(&c, 1u, 0.2f, 1.0f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_vsnake_align_head(&c, SNAKE_MAX_LINKS + 1u, 0.2f, 1.0f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake_align_head(&c, 10u, 0.0f, 1.0f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake_align_head(&c, 10u, -0.2f, 1.0f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_vsnake_align_head(&c, 10u, NAN, 1.0f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_vsnake_align_head(&c, 10u, INFINITY, 1.0f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_vsnake_align_head(&c, 10u, 0.2f, NAN, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake_align_head(&c, 10u, 0.2f, 4.5f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake_align_head(&c, 10u, 0.2f, -0.5f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_vsnake_align_head(NULL, 10u, 0.2f, 1.0f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_vsnake_align_head(&c, 10u, 0.2f, 1.0f, NULL));
    TEST_ASSERT_EQUAL_UINT16(77u, v.n_links); /* untouched on argument errors */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake_chord_search(&c, ctr, 0.0f, 1.0f, -1, &s));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake_chord_search(&c, ctr, 0.2f, 1.0f, 0, &s));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_vsnake_chord_search(&c, ctr, NAN, 1.0f, -1, &s));
    ctr.x = 0.3f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND,
                          snake_vsnake_chord_search(&c, ctr, 0.5f, 1.0f, -1, &s));
    TEST_ASSERT_EQUAL_FLOAT(7.0f, s);
    (void)snake_curve_init(&c);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_vsnake_align_head(&c, 10u, 0.2f, 0.0f, &v));
}

/* The chord search and both alignments: each pointer NULL, each number
 * non-finite, a corrupted ring, a curve of one SCP, a start outside the
 * curve, in turn: the exact status, the snake and s_out as they were. */
static snake_vsnake_t v_before;

static void test_each_refused_argument_changes_nothing(void)
{
    static const struct {
        float cx, cy, s_from;
        uint16_t first, count;
        int st;
    } cases[] = {
        {NAN, 0.0f, 1.0f, 0u, 4u, SNAKE_E_NONFINITE},
        {0.0f, INFINITY, 1.0f, 0u, 4u, SNAKE_E_NONFINITE},
        {0.0f, 0.0f, NAN, 0u, 4u, SNAKE_E_NONFINITE},
        {0.0f, 0.0f, 1.0f, 0u, SNAKE_CURVE_CAPACITY + 1u, SNAKE_E_RANGE},
        {0.0f, 0.0f, 1.0f, SNAKE_CURVE_CAPACITY, 4u, SNAKE_E_RANGE},
        {0.0f, 0.0f, 0.0f, 0u, 1u, SNAKE_E_EMPTY},
        {0.0f, 0.0f, -0.5f, 0u, 4u, SNAKE_E_RANGE},
        {0.0f, 0.0f, 3.5f, 0u, 4u, SNAKE_E_RANGE},
    };
    size_t i;
    float s = 42.0f;
    memset(&v, 0x3C, sizeof v);
    memcpy(&v_before, &v, sizeof v);
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const int st_align = cases[i].cx == 0.0f && cases[i].cy == 0.0f ? cases[i].st : SNAKE_OK;
        mk_straight(&c, 4, 0.2f);
        c.first = cases[i].first;
        c.count = cases[i].count;
        TEST_ASSERT_EQUAL_INT(cases[i].st,
                              snake_vsnake_chord_search(&c, fw_v2_test(cases[i].cx, cases[i].cy),
                                                        0.2f, cases[i].s_from, -1, &s));
        if (st_align != SNAKE_OK) {
            TEST_ASSERT_EQUAL_INT(st_align,
                                  snake_vsnake_align_head(&c, 3u, 0.2f, cases[i].s_from, &v));
            TEST_ASSERT_EQUAL_INT(st_align,
                                  snake_vsnake_align_joint(&c, 3u, 0.2f, 1u, cases[i].s_from, &v));
        }
    }
    mk_straight(&c, 4, 0.2f);
    TEST_ASSERT_EQUAL_INT(
        SNAKE_E_NULL, snake_vsnake_chord_search(NULL, fw_v2_test(0.0f, 0.0f), 0.2f, 1.0f, -1, &s));
    TEST_ASSERT_EQUAL_INT(
        SNAKE_E_NULL, snake_vsnake_chord_search(&c, fw_v2_test(0.0f, 0.0f), 0.2f, 1.0f, -1, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_vsnake_align_head(NULL, 3u, 0.2f, 1.0f, &v));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_vsnake_align_head(&c, 3u, 0.2f, 1.0f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_vsnake_align_head(&c, 3u, NAN, 1.0f, &v));
    TEST_ASSERT_EQUAL_FLOAT(42.0f, s);
    TEST_ASSERT_EQUAL_MEMORY(&v_before, &v, sizeof v);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_straight_curve_gives_zero_angles);
    RUN_TEST(test_circular_arc_gives_equal_angles);
    RUN_TEST(test_outside_joints_are_zero_and_straight);
    RUN_TEST(test_chord_search_finds_the_nearest_root);
    RUN_TEST(test_align_around_fixed_joint);
    RUN_TEST(test_error_paths);
    RUN_TEST(test_each_refused_argument_changes_nothing);
    return UNITY_END();
}
