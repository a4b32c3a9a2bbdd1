/* SPDX-License-Identifier: MIT */
/* The real body of the environment-adaptive generator (envmap.h section 6)
 * at the edges of float: a pose update refused after the step, a fit with
 * no rotation (an estimate so far out its link centres coincide), a fit
 * half a turn away blended halfway, and entries or contacts that T would
 * move beyond FLT_MAX (each left out or left where it was). The body's
 * ordinary behaviour: test_envmap_body.c. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "envmap_body_fixture.h"

/* A pose update refused after the step was taken (its result not finite:
 * here a velocity corrupted to NaN behind the API): the tick is taken, the
 * estimate kept, the refusal counted, the tick's contacts dropped. */
static void test_a_pose_update_refused_after_the_step_is_counted(void)
{
    static snake_pose_t kept;
    int i;
    start_body();
    for (i = 0; i < 10; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    env.body.pose.vx = NAN;
    kept = env.body.pose;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 10.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_UINT32(1u, env.body.pose_refused);
    TEST_ASSERT_EQUAL_UINT16(0u, env.body.n_ct);
    TEST_ASSERT_EQUAL_UINT16(0u, env.map.n); /* the contact went nowhere */
    TEST_ASSERT_EQUAL_MEMORY(&kept, &env.body.pose, offsetof(snake_pose_t, work));
    for (i = 0; i < (int)mcfg.n_links - 1; ++i) TEST_ASSERT_TRUE(isfinite(phi[i]));
    env.body.pose_refused = 0xFFFFFFFFu; /* saturates */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_UINT32(0xFFFFFFFFu, env.body.pose_refused);
}

/* An estimate so far out that its link centres coincide in float and the
 * fit has no rotation: at 2^100 m the centred centres are all exactly 0
 * (|sum| 0); at 1e35 m they are all one rounding error of ~1e28 m, whose
 * products overflow (|sum| infinite); at 1e38 m the sum of the centres
 * overflows (NaN). T is kept as it was (the identity), the tick goes on
 * with finite references. */
static void test_a_degenerate_fit_keeps_the_registration(void)
{
    static const float far[] = {1.2676506e30f /* 2^100 */, 1.0e35f, 1.0e38f};
    size_t i;
    int k;
    for (i = 0; i < sizeof far / sizeof far[0]; ++i) {
        start_body_at(far[i]);
        for (k = 0; k < 5; ++k) {
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
            TEST_ASSERT_EQUAL_FLOAT(1.0f, env.body.rc);
            TEST_ASSERT_EQUAL_FLOAT(0.0f, env.body.rs);
            TEST_ASSERT_EQUAL_FLOAT(0.0f, env.body.t.x);
            TEST_ASSERT_EQUAL_FLOAT(0.0f, env.body.t.y);
        }
        TEST_ASSERT_EQUAL_FLOAT(far[i], env.body.pose.x[0]);
        TEST_ASSERT_EQUAL_FLOAT(far[i], env.body.pose.x[9]);
        for (k = 0; k < 9; ++k) TEST_ASSERT_TRUE(isfinite(phi[k]));
    }
}

/* Entries so far out (3e38 m, the map takes any finite point while the
 * body is off; a staged scan observation written behind the API) that T's
 * first turn of about 45 degrees would move them beyond FLT_MAX: each
 * stays where it was, the ordinary ones move. */
static void test_an_entry_a_turn_would_overflow_stays_where_it_was(void)
{
    static const float far[2][2] = {{3.0e38f, 3.0e38f}, {3.0e38f, -3.0e38f}};
    snake_vec2_t near0;
    int i;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, far[0][0], far[0][1], 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, far[1][0], far[1][1], 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 1.0f, 0.5f, 0.05f));
    TEST_ASSERT_EQUAL_UINT16(3u, env.map.n);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_config_default(&bcfg, 10u, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.5f, 0.0f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.6f, 0.0f, 0.05f));
    env.scan.obs[0].c = fw_v2_test(far[0][0], far[0][1]);
    env.scan.obs[1].c = fw_v2_test(far[1][0], far[1][1]);
    near0 = env.map.obst[2].c;
    memset(mphi, 0, sizeof mphi);
    memset(mdphi, 0, sizeof mdphi);
    meas.phi = mphi;
    meas.dphi = mdphi;
    meas.n_joints = 9u;
    meas.yaw = 0.785f; /* the real body 45 degrees left of the virtual one */
    meas.yaw_rate = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_TRUE(fabsf(atan2f(env.body.rs, env.body.rc) + 0.785f) < 0.2f);
    for (i = 0; i < 2; ++i) {
        TEST_ASSERT_EQUAL_FLOAT(far[i][0], env.map.obst[i].c.x);
        TEST_ASSERT_EQUAL_FLOAT(far[i][1], env.map.obst[i].c.y);
        TEST_ASSERT_EQUAL_FLOAT(far[i][0], env.scan.obs[i].c.x);
        TEST_ASSERT_EQUAL_FLOAT(far[i][1], env.scan.obs[i].c.y);
    }
    TEST_ASSERT_TRUE(fabsf(env.map.obst[2].c.x - near0.x) + fabsf(env.map.obst[2].c.y - near0.y) >
                     0.01f);
}

/* A contact the estimate would place beyond FLT_MAX through T (an estimate
 * corrupted to 3e38 m behind the API, T turned by about 45 degrees): not
 * put into the map; the tick goes on. */
static void test_a_contact_beyond_flt_max_through_t_is_left_out(void)
{
    static const float far[2] = {3.0e38f, -3.0e38f};
    int pass, i;
    for (pass = 0; pass < 2; ++pass) {
        start_body();
        meas.yaw = 0.785f;
        for (i = 0; i < 5; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
        TEST_ASSERT_TRUE(fabsf(atan2f(env.body.rs, env.body.rc) + 0.785f) < 0.2f);
        env.body.pose.px = 3.0e38f;
        env.body.pose.py = far[pass];
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 10.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
        TEST_ASSERT_EQUAL_UINT32(0u, env.body.pose_refused);
        TEST_ASSERT_EQUAL_UINT16(0u, env.map.n);
        TEST_ASSERT_EQUAL_UINT16(0u, env.body.n_ct);
        for (i = 0; i < 9; ++i) TEST_ASSERT_TRUE(isfinite(phi[i]));
    }
}

/* tau = dt blends T halfway (a = 1/2) from the second update on; a fit
 * half a turn from T (the real body's yaw jumping by pi: an IMU reading of
 * any branch) leaves no rotation to normalise: T is kept for that tick. */
static void test_a_half_turn_blended_halfway_keeps_t(void)
{
    float rc, rs;
    snake_vec2_t t;
    start_body();
    bcfg.tau = 0.01f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    rc = env.body.rc;
    rs = env.body.rs;
    t = env.body.t;
    meas.yaw = 3.14159265f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_FLOAT(rc, env.body.rc);
    TEST_ASSERT_EQUAL_FLOAT(rs, env.body.rs);
    TEST_ASSERT_EQUAL_FLOAT(t.x, env.body.t.x);
    TEST_ASSERT_EQUAL_FLOAT(t.y, env.body.t.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick()); /* the next fit turns it */
    TEST_ASSERT_TRUE(env.body.rc < 0.9f);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_a_pose_update_refused_after_the_step_is_counted);
    RUN_TEST(test_a_degenerate_fit_keeps_the_registration);
    RUN_TEST(test_an_entry_a_turn_would_overflow_stays_where_it_was);
    RUN_TEST(test_a_contact_beyond_flt_max_through_t_is_left_out);
    RUN_TEST(test_a_half_turn_blended_halfway_keeps_t);
    return UNITY_END();
}
