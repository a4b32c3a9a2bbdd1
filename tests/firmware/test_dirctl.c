/* SPDX-License-Identifier: MIT */
/* The predictive directional controller (dirctl) and the lead-in start of
 * the motion generator: the control law, its limits and anti-windup, the
 * refusals, and the motion generator's use of both. */
#include <string.h>
#include "fw_test_util.h"
#include "snake/dirctl.h"
#include "snake/gait.h"
#include "snake/motion.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_mg_t mg;
static snake_mg_config_t mcfg;
static snake_gait_t gait;
static float phi[SNAKE_MAX_JOINTS];

static snake_dirctl_t mk_dc(float g, float k, float ki, float max_turn_deg)
{
    snake_dirctl_config_t c;
    snake_dirctl_t dc;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_dirctl_config_default(&c));
    c.turn_gain = g;
    c.k = k;
    c.k_i = ki;
    c.max_turn = DEG_F(max_turn_deg);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_dirctl_init(&dc, &c));
    return dc;
}

static void test_config_validation_refuses_and_changes_nothing(void)
{
    snake_dirctl_config_t c, bad;
    snake_dirctl_t dc, before;
    const float nan = (float)NAN;
    int i;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_dirctl_config_default(NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_dirctl_config_default(&c));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.7f, c.turn_gain);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, DEG_F(25.0f), c.max_turn);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_dirctl_init(NULL, &c));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_dirctl_init(&dc, NULL));
    memset(&dc, 0x5a, sizeof dc);
    before = dc;
    for (i = 0; i < 10; ++i) {
        bad = c;
        switch (i) {
        case 0: bad.turn_gain = 0.05f; break;
        case 1: bad.turn_gain = nan; break;
        case 2: bad.k = 0.0f; break;
        case 3: bad.k = 2.5f; break;
        case 4: bad.k_i = -0.1f; break;
        case 5: bad.i_limit = DEG_F(100.0f); break;
        case 6: bad.i_band = 0.0f; break;
        case 7: bad.max_turn = 0.0f; break;
        case 8: bad.max_turn = DEG_F(95.0f); break;
        default: bad.k_i = (float)INFINITY; break;
        }
        TEST_ASSERT_NOT_EQUAL(SNAKE_OK, snake_dirctl_init(&dc, &bad));
        TEST_ASSERT_EQUAL_MEMORY(&before, &dc, sizeof dc);
    }
}

/* g = k = 1, no integral: psi = theta_ref - (theta_bar - theta_v), whatever
 * psi_last and psi_body are. */
static void test_deadbeat_law_removes_the_offset(void)
{
    snake_dirctl_t dc = mk_dc(1.0f, 1.0f, 0.0f, 60.0f);
    float psi = 99.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_dirctl_frame(&dc, DEG_F(10.0f), DEG_F(-5.0f), DEG_F(-12.0f),
                                             DEG_F(3.0f), DEG_F(20.0f), &psi));
    /* b = -12 - 3 = -15 deg: aim 20 + 15 = 35 deg */
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, DEG_F(35.0f), psi);
}

/* g < 1: the part of the pending turn the robot will not make is laid again. */
static void test_turn_gain_scales_the_pending_turn(void)
{
    snake_dirctl_t dc = mk_dc(0.5f, 1.0f, 0.0f, 80.0f);
    float psi = 0.0f;
    /* b = 0, 20 deg laid ahead of the body, reference 20 deg: predicted
     * = 20 - 0.5 * 20 = 10, d = (1 / 0.5) * 10 = 20 deg more. */
    TEST_ASSERT_EQUAL_INT(
        SNAKE_OK, snake_dirctl_frame(&dc, DEG_F(20.0f), 0.0f, 0.0f, 0.0f, DEG_F(20.0f), &psi));
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, DEG_F(40.0f), psi);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, DEG_F(20.0f), dc.pending);
}

static void test_rate_limit_and_anti_windup(void)
{
    snake_dirctl_t dc = mk_dc(1.0f, 1.0f, 0.1f, 20.0f);
    float psi = 0.0f, last = 0.0f;
    int i;
    /* A 90-deg step: psi climbs by exactly max_turn per SCP, and the
     * integral stays at 0 while the frame is rate-limited. */
    for (i = 0; i < 4; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_dirctl_frame(&dc, last, 0.0f, 0.0f, 0.0f, DEG_F(90.0f), &psi));
        TEST_ASSERT_FLOAT_WITHIN(1e-4f, DEG_F(20.0f) * (float)(i + 1), psi);
        TEST_ASSERT_EQUAL_FLOAT(0.0f, dc.integ);
        last = psi;
    }
    /* A small steady error integrates, up to i_limit and no further. */
    dc = mk_dc(1.0f, 1.0f, 0.5f, 20.0f);
    for (i = 0; i < 20; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_dirctl_frame(&dc, 0.0f, 0.0f, DEG_F(-5.0f), 0.0f, 0.0f, &psi));
        /* theta_bar is 5 deg below theta_ref each time */
        TEST_ASSERT_TRUE(dc.integ <= dc.cfg.i_limit + 1e-6f);
    }
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, dc.cfg.i_limit, dc.integ);
}

static void test_frames_do_not_wind_round_when_the_robot_does_not_turn(void)
{
    /* Concertina-like: the robot's heading stays 0 whatever the curve does
     * (theta_bar 0, the virtual snake on the last frame, so b = -psi_last
     * and predicted = theta_bar). Unbounded, psi would climb by max_turn every SCP
     * and wind round; the frame stays within 1.6 max_turn of
     * theta_ref, and a frame beyond it comes back by at most max_turn. */
    snake_dirctl_t dc = mk_dc(0.7f, 1.0f, 0.0f, 25.0f);
    const float lim = 1.6f * DEG_F(25.0f);
    float psi = 0.0f, last = 0.0f;
    int i;
    for (i = 0; i < 30; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_dirctl_frame(&dc, last, last, 0.0f, last, DEG_F(30.0f), &psi));
        TEST_ASSERT_TRUE(fabsf(psi - last) <= DEG_F(25.0f) + 1e-5f);
        TEST_ASSERT_TRUE(fabsf(psi - DEG_F(30.0f)) <= lim + 1e-5f);
        last = psi;
    }
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, DEG_F(30.0f) + lim, psi);
    /* theta_ref jumps by 90 deg below the frame: back by max_turn per SCP */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_dirctl_frame(&dc, last, last, 0.0f, last, DEG_F(-60.0f), &psi));
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, last - DEG_F(25.0f), psi);
}

static void test_wraps_and_refuses_bad_input(void)
{
    snake_dirctl_t dc = mk_dc(1.0f, 1.0f, 0.05f, 20.0f), before;
    float psi = 1.25f;
    /* Near +-180 deg the new frame is wrapped, and the turn goes the short way. */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_dirctl_frame(&dc, DEG_F(175.0f), DEG_F(175.0f), DEG_F(175.0f),
                                             DEG_F(175.0f), DEG_F(-175.0f), &psi));
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, DEG_F(-175.0f), psi);
    before = dc;
    psi = 1.25f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE,
                          snake_dirctl_frame(&dc, 0.0f, 0.0f, (float)NAN, 0.0f, 0.0f, &psi));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                          snake_dirctl_frame(&dc, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, NULL));
    /* frames are stored wrapped: an unwrapped one is refused */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_dirctl_frame(&dc, 4.0f, 0.0f, 0.0f, 0.0f, 0.0f, &psi));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_dirctl_frame(&dc, 0.0f, -3.2f, 0.0f, 0.0f, 0.0f, &psi));
    TEST_ASSERT_EQUAL_FLOAT(1.25f, psi);
    dc.integ = 3.0f; /* corrupted: beyond i_limit */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_dirctl_frame(&dc, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, &psi));
    TEST_ASSERT_EQUAL_FLOAT(1.25f, psi);
    TEST_ASSERT_EQUAL_FLOAT(3.0f, dc.integ);
    TEST_ASSERT_EQUAL_FLOAT(before.pending, dc.pending);
}

static void test_observe_is_wrap_safe_and_refuses(void)
{
    snake_vsnake_t vs;
    snake_curve_t c;
    snake_scp_t scp;
    float th = 0.0f, pb = 0.0f;
    int i;
    memset(&vs, 0, sizeof vs);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(&c));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_dirctl_observe(NULL, &vs, &th, &pb));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_dirctl_observe(&c, &vs, &th, &pb));
    /* two SCPs at -+179 deg, a straight-enough segment between them */
    memset(&scp, 0, sizeof scp);
    scp.psi = DEG_F(-179.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &scp));
    scp.p.x = -1.0f;
    scp.psi = DEG_F(179.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&c, &scp));
    vs.n_links = 4u;
    for (i = 0; i < 4; ++i) vs.theta[i] = (i % 2) ? DEG_F(179.0f) : DEG_F(-179.0f);
    for (i = 0; i <= 4; ++i) {
        vs.inside[i] = 1u;
        vs.s[i] = (i < 2) ? 0.25f : 1.0f; /* 2 points on SCP 0, 3 on SCP 1 */
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_dirctl_observe(&c, &vs, &th, &pb));
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, PI_F, fabsf(th)); /* not 0 */
    /* about 179 deg: -179 is 2 deg further on, (2 * 2 + 3 * 0) / 5 = 0.8 deg */
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, DEG_F(179.8f), pb);
    vs.s[3] = 2.0f; /* beyond the curve */
    th = pb = 7.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_dirctl_observe(&c, &vs, &th, &pb));
    vs.s[3] = 1.0f;
    vs.theta[2] = (float)NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_dirctl_observe(&c, &vs, &th, &pb));
    TEST_ASSERT_EQUAL_FLOAT(7.0f, th);
    TEST_ASSERT_EQUAL_FLOAT(7.0f, pb);
}

static void start_lu(snake_dir_mode_t mode, snake_start_mode_t start)
{
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&mcfg, 10u, 0.2f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&gait, 0.2f));
    mcfg.dir_mode = mode;
    mcfg.start_mode = start;
    if (start == SNAKE_START_LEAD_IN) mcfg.entry_half = 2u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&mg, &mcfg, &gait));
}

/* Largest per-tick reference change over `ticks` ticks, the robot's heading
 * fed as the virtual snake's own (a robot that follows the curve exactly). */
static float max_ref_step(int ticks, float theta_ref)
{
    float prev[SNAKE_MAX_JOINTS] = {0.0f}, worst = 0.0f, th = 0.0f, pb = 0.0f;
    int k, j;
    for (k = 0; k < ticks; ++k) {
        if (mg.vs.n_links == 10u) (void)snake_dirctl_observe(&mg.curve, &mg.vs, &th, &pb);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&mg, 0.01f, th, theta_ref, phi, 9u));
        for (j = 0; j < 9; ++j) {
            const float d = fabsf(phi[j] - prev[j]);
            TEST_ASSERT_TRUE(phi[j] == phi[j]);
            if (d > worst) worst = d;
            prev[j] = phi[j];
        }
    }
    return worst;
}

static void test_lead_in_puts_the_body_on_the_curve_from_the_first_tick(void)
{
    int k;
    start_lu(SNAKE_DIR_RELATIVE, SNAKE_START_LEAD_IN);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&mg, 0.01f, 0.0f, 0.0f, phi, 9u));
    for (k = 0; k <= 10; ++k) TEST_ASSERT_EQUAL_INT(1, mg.vs.inside[k]);
    for (k = 0; k < 9; ++k) TEST_ASSERT_FLOAT_WITHIN(DEG_F(1.0f), 0.0f, phi[k]);
    /* 30 s at 100 Hz: no reference step above 2 deg; the paper's start has
     * the ~19-deg entry jumps. */
    TEST_ASSERT_TRUE(max_ref_step(3000, 0.0f) < DEG_F(2.0f));
    start_lu(SNAKE_DIR_RELATIVE, SNAKE_START_PAPER);
    TEST_ASSERT_TRUE(max_ref_step(3000, 0.0f) > DEG_F(10.0f));
}

/* With a robot that follows the curve (theta_bar = theta_v), the predictive
 * controller lays the curve at theta_ref and keeps it there. */
static void test_predictive_mode_turns_the_curve_to_the_reference(void)
{
    snake_scp_t last;
    start_lu(SNAKE_DIR_PREDICTIVE, SNAKE_START_LEAD_IN);
    mcfg.dirctl.turn_gain = 1.0f; /* the train-like robot makes the whole turn */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&mg, &mcfg, &gait));
    TEST_ASSERT_TRUE(max_ref_step(3000, DEG_F(40.0f)) < DEG_F(2.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&mg.curve, &last));
    TEST_ASSERT_FLOAT_WITHIN(DEG_F(3.0f), DEG_F(40.0f), last.psi);
    TEST_ASSERT_EQUAL_UINT32(0u, mg.turns_refused);
}

static void test_motion_config_refusals_change_nothing(void)
{
    snake_mg_t before;
    start_lu(SNAKE_DIR_PREDICTIVE, SNAKE_START_LEAD_IN);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&mg, 0.01f, 0.0f, 0.0f, phi, 9u));
    memcpy(&before, &mg, sizeof mg);
    mcfg.dir_mode = (snake_dir_mode_t)3;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_mg_init(&mg, &mcfg, &gait));
    mcfg.dir_mode = SNAKE_DIR_PREDICTIVE;
    mcfg.start_mode = (snake_start_mode_t)2;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_mg_init(&mg, &mcfg, &gait));
    mcfg.start_mode = SNAKE_START_LEAD_IN;
    mcfg.entry_half = 1u; /* half, then full: tangents that cannot meet */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_mg_init(&mg, &mcfg, &gait));
    mcfg.entry_half = 2u;
    mcfg.dirctl.max_turn = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_mg_init(&mg, &mcfg, &gait));
    TEST_ASSERT_EQUAL_MEMORY(&before, &mg, sizeof mg);
}

/* A corrupted turn gain (below 0.1) and a NULL controller: refused, and
 * neither the state nor the output moved. */
static void test_frame_refuses_a_corrupted_gain(void)
{
    snake_dirctl_t dc = mk_dc(1.0f, 1.0f, 0.05f, 20.0f), before;
    float psi = 1.25f;
    dc.cfg.turn_gain = 0.05f;
    before = dc;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_dirctl_frame(&dc, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, &psi));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                          snake_dirctl_frame(NULL, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, &psi));
    TEST_ASSERT_EQUAL_MEMORY(&before, &dc, sizeof dc);
    TEST_ASSERT_EQUAL_FLOAT(1.25f, psi);
}

/* snake_dirctl_observe: each pointer NULL in turn, an empty curve under a
 * snake, a snake of one or too many links, a corrupted ring, a point before
 * the curve: the exact status, the outputs as they were. */
static snake_curve_t oc;
static snake_vsnake_t ovs;

static void test_observe_each_refusal_keeps_the_outputs(void)
{
    static const struct {
        uint16_t n_links, first, count;
        float s1;
        int st;
    } cases[] = {
        {3u, 0u, 0u, 0.5f, SNAKE_E_EMPTY},
        {1u, 0u, 3u, 0.5f, SNAKE_E_RANGE},
        {SNAKE_MAX_LINKS + 1u, 0u, 3u, 0.5f, SNAKE_E_RANGE},
        {3u, 0u, SNAKE_CURVE_CAPACITY + 1u, 0.5f, SNAKE_E_RANGE},
        {3u, SNAKE_CURVE_CAPACITY, 3u, 0.5f, SNAKE_E_RANGE},
        {3u, 0u, 3u, -0.5f, SNAKE_E_NONFINITE},
    };
    float th = 7.0f, pb = 7.0f;
    size_t i;
    int k;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        mk_straight(&oc, 3, 0.2f);
        memset(&ovs, 0, sizeof ovs);
        for (k = 0; k <= 3; ++k) {
            ovs.inside[k] = 1u;
            ovs.s[k] = 0.5f * (float)k;
        }
        ovs.n_links = 3u;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_dirctl_observe(&oc, &ovs, &th, &pb)); /* valid before */
        th = pb = 7.0f;
        ovs.n_links = cases[i].n_links;
        ovs.s[1] = cases[i].s1;
        oc.first = cases[i].first;
        oc.count = cases[i].count;
        TEST_ASSERT_EQUAL_INT(cases[i].st, snake_dirctl_observe(&oc, &ovs, &th, &pb));
        TEST_ASSERT_EQUAL_FLOAT(7.0f, th);
        TEST_ASSERT_EQUAL_FLOAT(7.0f, pb);
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_dirctl_observe(&oc, NULL, &th, &pb));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_dirctl_observe(&oc, &ovs, NULL, &pb));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_dirctl_observe(&oc, &ovs, &th, NULL));
    TEST_ASSERT_EQUAL_FLOAT(7.0f, th);
    TEST_ASSERT_EQUAL_FLOAT(7.0f, pb);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_config_validation_refuses_and_changes_nothing);
    RUN_TEST(test_deadbeat_law_removes_the_offset);
    RUN_TEST(test_turn_gain_scales_the_pending_turn);
    RUN_TEST(test_rate_limit_and_anti_windup);
    RUN_TEST(test_frames_do_not_wind_round_when_the_robot_does_not_turn);
    RUN_TEST(test_wraps_and_refuses_bad_input);
    RUN_TEST(test_observe_is_wrap_safe_and_refuses);
    RUN_TEST(test_lead_in_puts_the_body_on_the_curve_from_the_first_tick);
    RUN_TEST(test_predictive_mode_turns_the_curve_to_the_reference);
    RUN_TEST(test_motion_config_refusals_change_nothing);
    RUN_TEST(test_frame_refuses_a_corrupted_gain);
    RUN_TEST(test_observe_each_refusal_keeps_the_outputs);
    return UNITY_END();
}
