/* SPDX-License-Identifier: MIT */
/* The environment-adaptive generator's range scans (snake/envmap.h
 * section 2): observations placed through the virtual head, staged until the
 * scan ends, in the frame of its first observation, at most
 * SNAKE_ENV_SCAN_CAPACITY; the registration moving the head back (support,
 * lead_max, the shift cap, the curve's start). */

#include <math.h>
#include <stddef.h>
#include "envmap_fixture.h"

static void test_scan_placed_through_virtual_head(void)
{
    const snake_vsnake_t *vs = &env.mg.vs;
    snake_vec2_t h, f;
    int k;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_env_observe_rel(&env, 0.5f, 0.1f, 0.05f));
    for (k = 0; k < 200; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.5f, 0.1f, 0.05f));
    TEST_ASSERT_EQUAL_INT(0, env.map.n); /* staged until the scan ends */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    TEST_ASSERT_EQUAL_INT(1, env.map.n);
    h = vs->point[10];
    f = fw_v2_test(cosf(vs->theta[9]), sinf(vs->theta[9]));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, h.x + 0.5f * f.x - 0.1f * f.y, env.map.obst[0].c.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, h.y + 0.5f * f.y + 0.1f * f.x, env.map.obst[0].c.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_observe_rel(&env, 0.5f, 0.1f, -1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_observe_rel(&env, NAN, 0.1f, 0.05f));
}

static void test_registration_moves_the_head_back(void)
{
    /* a robot that does not move sees the same peg at the same place relative
     * to its head while the virtual head runs on: with lead_max 0 the scan
     * moves the virtual head back by what it ran ahead */
    int k, scan;
    float s_before;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&mcfg, 10u, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&gait, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_config_default(&ecfg, LINK));
    ecfg.lead_max = 0.0f;
    ecfg.support_min = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    for (k = 0; k < 300; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    for (scan = 0; scan < 5; ++scan) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.3f, 0.05f));
        s_before = env.mg.s_head;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
        if (scan > 0) {
            TEST_ASSERT_TRUE(env.mg.s_head < s_before); /* moved back */
        }
        for (k = 0; k < 10; ++k)
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    }
    /* about 10 ticks x 1.5 mm per scan after the first */
    TEST_ASSERT_FLOAT_WITHIN(0.02f, 4.0f * 10.0f * 0.0015f, env.scan.shift_total);
    TEST_ASSERT_EQUAL_INT(1, env.map.n); /* the same peg each time */
}

/* Within a scan the head's frame is the one at its first observation (the
 * head may move on meanwhile); outside a scan an observation goes into the
 * map at once; a scan keeps at most SNAKE_ENV_SCAN_CAPACITY observations. */
static void test_scan_frame_direct_observation_and_capacity(void)
{
    snake_vec2_t f1, h2;
    int k;
    start();
    for (k = 0; k < 200; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.5f, 0.1f, 0.05f));
    TEST_ASSERT_EQUAL_INT(1, env.map.n);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.9f, 0.1f, 0.05f));
    f1 = fw_v2_test(cosf(env.mg.vs.theta[9]), sinf(env.mg.vs.theta[9]));
    for (k = 0; k < 5; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_TRUE(fabsf(cosf(env.mg.vs.theta[9]) - f1.x) > 1e-5f); /* the head turned */
    h2 = env.mg.vs.point[10];
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.9f, -0.3f, 0.05f));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, h2.x + 0.9f * f1.x + 0.3f * f1.y, env.scan.obs[1].c.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, h2.y + 0.9f * f1.y - 0.3f * f1.x, env.scan.obs[1].c.y);
    for (k = 2; k < SNAKE_ENV_SCAN_CAPACITY + 3; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 1.0f, 0.2f * (float)k, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_ENV_SCAN_CAPACITY, env.scan.n);
    TEST_ASSERT_EQUAL_INT(1, env.map.n); /* still staged */
}

/* Registration (snake_env_scan_end) against a peg seen every 10 ticks, the
 * robot standing still (fwd_step 0: the virtual head runs ahead of it),
 * moving faster than its virtual head (fwd_step < 0: behind it) or slipping
 * back (fwd_step > 0): the head moves back only while at least support_min
 * links touch, only past lead_max, at most SNAKE_ENV_MAX_SHIFT a scan, and
 * never for a negative lead, which stays 0. */
static void test_registration_needs_support_and_a_lead(void)
{
    static const struct {
        uint16_t support_min;
        float lead_max, fwd_step;
        int moves, leads;
    } cases[] = {
        {0u, 0.0f, 0.0f, 1, 1},   /* as test_registration_moves_the_head_back */
        {2u, 0.0f, 0.0f, 0, 0},   /* no contacts: not held, no registration */
        {0u, 1e6f, 0.0f, 0, 1},   /* the lead is only estimated */
        {0u, 0.0f, -0.05f, 0, 0}, /* the real head ahead: no lead */
        {0u, 0.0f, 0.12f, 1, 1},  /* the real head falls back 0.12 m a scan */
    };
    size_t i;
    int k, scan;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        start();
        ecfg.support_min = cases[i].support_min;
        ecfg.lead_max = cases[i].lead_max;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
        for (k = 0; k < 300; ++k)
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        for (scan = 0; scan < 5; ++scan) {
            const float s_before = env.mg.s_head;
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
            TEST_ASSERT_EQUAL_INT(
                SNAKE_OK,
                snake_env_observe_rel(&env, 0.8f + cases[i].fwd_step * (float)scan, 0.3f, 0.05f));
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
            if (!cases[i].moves) TEST_ASSERT_EQUAL_FLOAT(s_before, env.mg.s_head);
            TEST_ASSERT_TRUE(env.scan.lead >= 0.0f);
            if (cases[i].fwd_step > 0.0f && scan == 1) /* 0.135 m behind: 0.1 m moved back */
                TEST_ASSERT_FLOAT_WITHIN(1e-4f, SNAKE_ENV_MAX_SHIFT, env.scan.shift_total);
            for (k = 0; k < 10; ++k)
                TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                                      snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        }
        TEST_ASSERT_EQUAL_INT(cases[i].moves, env.scan.shift_total > 0.0f);

        TEST_ASSERT_EQUAL_INT(cases[i].leads, env.scan.lead > 0.0f || env.scan.shift_total > 0.0f);
        if (!(cases[i].fwd_step > 0.0f)) TEST_ASSERT_EQUAL_INT(1, env.map.n);
    }
}

/* Moving the head back stops at the curve's start (s = 0): only the arc
 * there is taken off the lead. */
static void test_registration_stops_at_the_curve_start(void)
{
    int k;
    start();
    ecfg.lead_max = 0.0f;
    ecfg.support_min = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    for (k = 0; k < 300; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.3f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    for (k = 0; k < 10; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    env.mg.s_head = 1e-4f; /* the head parameter just past the start of the curve */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.3f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.mg.s_head);
    TEST_ASSERT_TRUE(env.scan.shift_total > 0.0f && env.scan.shift_total < 1e-3f);
    TEST_ASSERT_TRUE(env.scan.lead > 0.0f); /* the rest of the lead stands */
}

/* An observation matches the nearest seen entry within the gate, not the
 * first one in reach: with a second entry 8 cm along x (inside the 15-cm
 * gate, outside the 5-cm merge distance) the scan updates the first one,
 * under the observation, and leaves the second as it was; felt entries are
 * never matched. */
static void test_scan_matches_the_nearest_entry_in_the_gate(void)
{
    snake_env_obst_t second;
    snake_vec2_t p;
    int k;
    start();
    for (k = 0; k < 200; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.0f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    TEST_ASSERT_EQUAL_INT(1, env.map.n);
    p = env.map.obst[0].c;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, p.x + env.map.origin.x + 0.08f,
                                                      p.y + env.map.origin.y, 0.05f));
    TEST_ASSERT_EQUAL_INT(2, env.map.n);
    second = env.map.obst[1];
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.0f, 0.06f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    TEST_ASSERT_EQUAL_INT(2, env.map.n);
    TEST_ASSERT_EQUAL_FLOAT(0.06f, env.map.obst[0].r); /* matched: takes the new radius */
    TEST_ASSERT_EQUAL_FLOAT(p.x, env.map.obst[0].c.x);
    TEST_ASSERT_EQUAL_FLOAT(p.y, env.map.obst[0].c.y);
    TEST_ASSERT_EQUAL_MEMORY(&second, &env.map.obst[1], sizeof second);
    /* the nearer entry felt: the observation matches the seen one 8 cm away */
    env.map.obst[0].from_contact = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.0f, 0.07f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    TEST_ASSERT_EQUAL_INT(2, env.map.n);
    TEST_ASSERT_EQUAL_FLOAT(0.07f, env.map.obst[1].r);
    TEST_ASSERT_EQUAL_FLOAT(p.x, env.map.obst[1].c.x);
    TEST_ASSERT_EQUAL_FLOAT(0.06f, env.map.obst[0].r);
}

/* The match among equals (envmap.h: the lowest index): an observation
 * exactly 1/8 m from two entries, the lower-indexed one further along x
 * (visited second, and the entries sorted by x on the way); one between
 * two entries of the same x (visited in index order); and one
 * exactly at the gate from its only entry, which is outside it. The
 * observations are written behind the API at exact points, so the
 * distances tie in float. */
static void test_scan_match_ties_and_the_gate_itself(void)
{
    snake_vec2_t o0, o1;
    int k;
    start();
    for (k = 0; k < 5; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.map.origin.x);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.map.origin.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 1.125f, 0.0f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.875f, 0.0f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 3.0f, SNAKE_ENV_MATCH_GATE, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 5.0f, 0.125f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 5.0f, -0.125f, 0.05f));
    TEST_ASSERT_EQUAL_UINT16(5u, env.map.n);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.5f, 0.0f, 0.07f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.6f, 0.0f, 0.06f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.7f, 0.0f, 0.08f));
    o0 = fw_v2_test(1.0f, 0.0f);
    o1 = fw_v2_test(3.0f, 0.0f);
    env.scan.obs[0].c = o0;
    env.scan.obs[1].c = o1;
    env.scan.obs[2].c = fw_v2_test(5.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.scan.shift_total); /* no support: no registration */
    TEST_ASSERT_EQUAL_FLOAT(1.0f, env.map.obst[0].c.x);  /* entry 0 took observation 0 */
    TEST_ASSERT_EQUAL_FLOAT(0.07f, env.map.obst[0].r);
    TEST_ASSERT_EQUAL_FLOAT(0.875f, env.map.obst[1].c.x); /* entry 1 as it was */
    TEST_ASSERT_EQUAL_FLOAT(0.05f, env.map.obst[1].r);
    /* observation 2 ties between entries 3 and 4 (the same x: index order) */
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.map.obst[3].c.y);
    TEST_ASSERT_EQUAL_FLOAT(0.08f, env.map.obst[3].r);
    TEST_ASSERT_EQUAL_FLOAT(-0.125f, env.map.obst[4].c.y);
    TEST_ASSERT_EQUAL_UINT16(6u, env.map.n); /* observation 1 a new entry */
    TEST_ASSERT_EQUAL_FLOAT(3.0f, env.map.obst[5].c.x);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.map.obst[5].c.y);
    TEST_ASSERT_EQUAL_FLOAT(SNAKE_ENV_MATCH_GATE, env.map.obst[2].c.y);
}

/* A curve corrupted behind the API (one SCP left, or the head's parameter
 * beyond the curve) gives the registration no tangent: the scan still
 * goes into the map, matched entries taking it uncorrected, the head and
 * the lead untouched. */
static void test_registration_without_a_tangent_moves_nothing(void)
{
    int pass, k;
    for (pass = 0; pass < 2; ++pass) {
        float s_before;
        start();
        ecfg.support_min = 0u;
        ecfg.lead_max = 0.0f;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
        for (k = 0; k < 300; ++k)
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.3f, 0.05f));
        for (k = 0; k < 10; ++k)
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.3f, 0.07f));
        if (pass == 0)
            env.mg.curve.count = 1u;
        else
            env.mg.s_head = 1.0e6f;
        s_before = env.mg.s_head;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
        TEST_ASSERT_EQUAL_FLOAT(s_before, env.mg.s_head);
        TEST_ASSERT_EQUAL_FLOAT(0.0f, env.scan.shift_total);
        TEST_ASSERT_EQUAL_FLOAT(0.0f, env.scan.lead);
        TEST_ASSERT_EQUAL_UINT16(1u, env.map.n);
        TEST_ASSERT_EQUAL_FLOAT(0.07f, env.map.obst[0].r); /* matched: the scan's radius */
        TEST_ASSERT_EQUAL_FLOAT(env.scan.obs[0].c.x, env.map.obst[0].c.x);
        TEST_ASSERT_EQUAL_FLOAT(env.scan.obs[0].c.y, env.map.obst[0].c.y);
    }
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_scan_placed_through_virtual_head);
    RUN_TEST(test_registration_moves_the_head_back);
    RUN_TEST(test_scan_frame_direct_observation_and_capacity);
    RUN_TEST(test_registration_needs_support_and_a_lead);
    RUN_TEST(test_registration_stops_at_the_curve_start);
    RUN_TEST(test_scan_matches_the_nearest_entry_in_the_gate);
    RUN_TEST(test_scan_match_ties_and_the_gate_itself);
    RUN_TEST(test_registration_without_a_tangent_moves_nothing);
    return UNITY_END();
}
