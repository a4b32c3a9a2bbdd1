/* SPDX-License-Identifier: MIT */
/* The real body of the environment-adaptive generator (envmap.h section 6):
 * its configuration, the all-or-nothing tick with measurements, contacts and
 * observations placed through the estimate and kept in the curve's frame
 * through the registration T, and the jams. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "envmap_body_fixture.h"

static void test_config_is_checked_and_a_refusal_changes_nothing(void)
{
    static snake_env_t before;
    snake_env_body_config_t c;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_config_default(&c, 10u, LINK));
    TEST_ASSERT_EQUAL_FLOAT(0.5f * LINK, c.pose.half_length);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_body_config_default(NULL, 10u, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_body_config_default(&c, 1u, LINK));
    before = env;
    c.jam_dist = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_body_init(&env, &c, 0.0f, 0.0f));
    c.jam_dist = 0.05f;
    c.tau = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_body_init(&env, &c, 0.0f, 0.0f));
    c.tau = 0.0f;
    c.jam_force = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_body_init(&env, &c, 0.0f, 0.0f));
    c.jam_force = 5.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_config_default(&c, 9u, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_body_init(&env, &c, 0.0f, 0.0f)); /* 9 links */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_config_default(&c, 10u, 2.0f * LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_body_init(&env, &c, 0.0f, 0.0f)); /* length */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_config_default(&c, 10u, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_body_init(&env, &c, NAN, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_body_init(NULL, &c, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_body_init(&env, NULL, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_MEMORY(&before, &env, sizeof env);
    TEST_ASSERT_EQUAL_UINT8(0u, env.body.on);
    /* off: the measurements are not read, NULL is fine */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
}

static void test_a_refused_tick_changes_nothing_the_pose_included(void)
{
    static snake_env_t before;
    float keep[9];
    int i;
    start_body();
    for (i = 0; i < 50; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 10.0f));
    TEST_ASSERT_EQUAL_UINT16(1u, env.body.n_ct);
    before = env;
    memcpy(keep, phi, sizeof keep);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    mphi[4] = 7.0f; /* beyond 2 pi */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, tick());
    mphi[4] = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, tick());
    mphi[4] = 0.0f;
    meas.n_joints = 8u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, tick());
    meas.n_joints = 9u;
    meas.dphi = NULL;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, tick());
    meas.dphi = mdphi;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_step(&env, 2.0f, 0.0f, 0.0f, &meas, phi, 9u));
    TEST_ASSERT_EQUAL_MEMORY(&before, &env, sizeof env);
    TEST_ASSERT_EQUAL_FLOAT_ARRAY(keep, phi, 9);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_UINT32(before.body.pose.updates + 1u, env.body.pose.updates);
    TEST_ASSERT_EQUAL_UINT16(0u, env.body.n_ct); /* the tick took it */
}

static void test_a_contact_goes_in_through_the_estimated_link(void)
{
    const float d = ecfg.r_link + ecfg.r_assumed;
    snake_vec2_t q;
    int i;
    start_body();
    for (i = 0; i < 30; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_UINT16(0u, env.map.n);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 4u, 0.05f, -1.0f, 12.0f));
    TEST_ASSERT_EQUAL_UINT16(0u, env.map.n); /* placed at the tick */
    TEST_ASSERT_EQUAL_FLOAT(12.0f, env.body.ct[0].force);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_UINT16(1u, env.map.n);
    TEST_ASSERT_EQUAL_UINT8(1u, env.map.obst[0].from_contact);
    /* the straight estimate lies along x (yaw 0, joints 0): link 4's point
     * 5 cm towards the head, the obstacle d to its right */
    q = to_e(env.map.obst[0].c);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, env.body.pose.x[3] + 0.05f, q.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, env.body.pose.y[3] - d, q.y);
}

static void test_the_map_stays_put_in_the_estimate_s_frame(void)
{
    snake_vec2_t q0, q;
    int i;
    start_body();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_observe(&env, 2.0e6f, 0.3f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_observe(&env, 1.2f, -2.0e6f, 0.05f));
    TEST_ASSERT_EQUAL_UINT16(0u, env.map.n);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 1.2f, 0.3f, 0.05f));
    q0 = to_e(env.map.obst[0].c);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 1.2f, q0.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.3f, q0.y);
    /* the virtual snake runs on, the still real body does not: T changes and
     * the entry moves with it in the curve's frame, not in E */
    for (i = 0; i < 300; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    q = to_e(env.map.obst[0].c);
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, 1.2f, q.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, 0.3f, q.y);
    TEST_ASSERT_TRUE(fabsf(env.body.t.x) > 0.1f || fabsf(env.body.t.y) > 0.1f);
}

static void test_a_range_reading_goes_in_through_the_estimated_head(void)
{
    snake_vec2_t q;
    int i;
    start_body();
    for (i = 0; i < 20; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.4f, 0.1f, 0.05f));
    q = to_e(env.map.obst[0].c);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, env.body.pose.x[9] + 0.5f * LINK + 0.4f, q.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, env.body.pose.y[9] + 0.1f, q.y);
}

static void test_a_jam_is_detected_acted_on_and_resolved(void)
{
    int i;
    start_body();
    bcfg.jam_window = 1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    env.place.last_side = 1;
    for (i = 0; i < 99; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick()); /* no force: no jam */
    TEST_ASSERT_EQUAL_UINT32(0u, env.body.jams);
    for (i = 0; i < 400 && env.body.jams == 0u; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 5u, 0.0f, 1.0f, 50.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    }
    TEST_ASSERT_EQUAL_UINT32(1u, env.body.jams);
    TEST_ASSERT_EQUAL_UINT8(1u, env.body.jammed);
    TEST_ASSERT_EQUAL_UINT8(1u, env.body.flip); /* the next crossing bends the other way */
    TEST_ASSERT_TRUE(env.body.hold > 1.9f);     /* the escape faded in */
    for (i = 0; i < 110; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 5u, 0.0f, 1.0f, 50.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    }
    TEST_ASSERT_EQUAL_UINT32(1u, env.body.jams); /* still the same jam: a re-try */
    TEST_ASSERT_EQUAL_UINT32(1u, env.body.retries);
    TEST_ASSERT_EQUAL_UINT32(0u, env.body.resolved);
    env.body.pose.px += 0.1f; /* the estimate moves on (written behind the API) */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_UINT32(1u, env.body.resolved);
    TEST_ASSERT_EQUAL_UINT8(0u, env.body.jammed);
    TEST_ASSERT_FLOAT_WITHIN(0.02f, 1.11f, env.body.resolve_s);
}

/* The jam's back-off: with jam_rate 0 all of jam_back in the jam's tick, by
 * default jam_rate dt a tick after it (0.6 m/s: 6 mm a tick, 17 ticks). */
static void jam_now(float rate)
{
    int i;
    start_body();
    bcfg.jam_window = 1.0f;
    bcfg.jam_rate = rate;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick()); /* a virtual snake to touch */
    for (i = 0; i < 400 && env.body.jams == 0u; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 5u, 0.0f, 1.0f, 50.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    }
    TEST_ASSERT_EQUAL_UINT32(1u, env.body.jams);
}

static void test_a_jam_backs_off_over_ticks(void)
{
    int i;
    jam_now(0.0f);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.body.back); /* moved in the jam's tick */
    jam_now(0.6f);
    TEST_ASSERT_EQUAL_FLOAT(bcfg.jam_back, env.body.back);
    for (i = 1; i <= 16; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, bcfg.jam_back - 0.006f * (float)i, env.body.back);
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.body.back); /* the rest, 4 mm */
    bcfg.jam_rate = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    bcfg.jam_rate = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
}

/* Progress (go_speed > 0): the estimate's advance along theta_ref low-passed
 * over go_tau; at or above go_speed the escape is not faded in, a jam's hold
 * included; below it, it is. */
static void test_no_escape_while_the_estimate_advances(void)
{
    int i;
    start();
    ecfg.escape_amp = 0.5f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_config_default(&bcfg, 10u, LINK));
    bcfg.go_speed = 0.05f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    for (i = 0; i < 50; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    env.body.go = 0.1f; /* advancing (written behind the API); the body is still: V = 0 */
    env.body.hold = 2.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.react.escape_w);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.1f * (1.0f - 0.01f / 1.01f), env.body.go);
    env.cfg.escape_force = 5.0f; /* advancing on strong contacts: still no escape */
    env.tick.force_lp = 50.0f;
    env.body.go = 0.1f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.react.escape_w);
    env.cfg.escape_force = 0.0f;
    env.body.go = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_TRUE(env.react.escape_w > 0.0f); /* not advancing: the hold fades it in */
    bcfg.go_tau = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    bcfg.go_tau = 1.0f;
    bcfg.go_speed = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    bcfg.go_speed = 0.0f;
    ecfg.escape_amp = 0.0f;
}

/* Advancing (go >= go_speed) with weak contacts (force_lp < escape_force):
 * the crossings are the gait's own, the map not used: a generator with a
 * field of pegs ahead gives the references of one with an empty map, tick
 * for tick; not advancing, or on strong contacts, the same field is placed. */
static void test_advancing_keeps_the_plain_gait(void)
{
    static snake_env_t a, b, c, d;
    float pa[SNAKE_MAX_JOINTS], pb[SNAKE_MAX_JOINTS];
    int i, j;
    start_body();
    bcfg.go_speed = 0.05f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    env.cfg.escape_force = 5.0f; /* no contacts: force_lp 0, weak */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    b = env; /* the empty map */
    for (i = 0; i < 10; ++i)
        for (j = -2; j <= 2; ++j)
            TEST_ASSERT_EQUAL_INT(
                SNAKE_OK, snake_env_observe(&env, 0.3f + 0.3f * (float)i, 0.3f * (float)j, 0.05f));
    TEST_ASSERT_TRUE(env.map.n > 10u);
    a = env;
    c = env;
    d = env;
    for (i = 0; i < 1500; ++i) {
        d.body.go = 1.0f; /* advancing, but on strong contacts */
        d.tick.force_lp = 50.0f;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&d, 0.01f, 0.0f, 0.0f, &meas, pa, 9u));
        a.body.go = b.body.go = 1.0f; /* advancing (written behind the API) */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&a, 0.01f, 0.0f, 0.0f, &meas, pa, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&b, 0.01f, 0.0f, 0.0f, &meas, pb, 9u));
        TEST_ASSERT_EQUAL_FLOAT_ARRAY(pb, pa, 9);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&c, 0.01f, 0.0f, 0.0f, &meas, phi, 9u));
    }
    TEST_ASSERT_EQUAL_UINT32(0u, a.place.placed);
    TEST_ASSERT_TRUE(c.place.placed > 0u); /* not advancing: the pegs are placed */
    TEST_ASSERT_TRUE(d.place.placed > 0u); /* strong contacts: too */
    bcfg.go_speed = 0.0f;
}

static void test_flip_at_crossing(void)
{
    int8_t side;
    int i;
    start_body();
    for (i = 0; i < 5000 && (env.place.last_side == 0 || (env.mg.gait_next & 1u) == 0u); ++i)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_TRUE(env.place.last_side != 0);
    env.body.flip = 1u; /* as a jam sets it: not while the apex is due */
    side = env.place.last_side;
    for (i = 0; i < 5000 && (env.mg.gait_next & 1u) != 0u; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
        if ((env.mg.gait_next & 1u) != 0u) TEST_ASSERT_EQUAL_UINT8(1u, env.body.flip);
    }
    side = env.place.last_side; /* the apex's commit set it */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_UINT8(0u, env.body.flip);
    TEST_ASSERT_EQUAL_INT8(-side, env.place.last_side);
}

static void test_the_heading_is_the_estimated_travel_direction(void)
{
    static snake_env_t a;
    float pa[SNAKE_MAX_JOINTS];
    int i;
    start_body();
    for (i = 0; i < 300; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    a = env;
    a.body.cfg.heading_tau = 1.0f;
    a.body.w = v2(0.0f, 0.1f); /* travelling along +y (written behind the API) */
    for (i = 0; i < 100; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&a, 0.01f, 0.0f, 0.0f, &meas, pa, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, atan2f(a.body.w.y, a.body.w.x),
                                                       0.0f, &meas, phi, 9u));
        TEST_ASSERT_EQUAL_FLOAT_ARRAY(phi, pa, 9);
        a.body.w = v2(0.0f, 0.1f);
    }
    a.body.w = v2(0.0f, 0.01f); /* below heading_speed: theta_bar as given */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&a, 0.01f, 0.3f, 0.0f, &meas, pa, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.3f, 0.0f, &meas, phi, 9u));
    TEST_ASSERT_EQUAL_FLOAT_ARRAY(phi, pa, 9);
}

static void test_a_corrupted_contact_count_is_refused(void)
{
    start_body();
    env.body.n_ct = SNAKE_POSE_MAX_CONTACTS + 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, tick());
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_contact(&env, 2u, 0.0f, 1.0f));
}

/* snake_env_body_init: each field NaN, each bound just outside, py NaN, a
 * corrupted generator, a pose configuration snake_pose_init refuses (the
 * body's own check does not read mass): the exact status, *e unchanged. */
#define BCFG(f) offsetof(snake_env_body_config_t, f)
static const struct {
    size_t off;
    float v;
    int st;
} body_cases[] = {
    {BCFG(tau), NAN, SNAKE_E_NONFINITE},
    {BCFG(jam_window), INFINITY, SNAKE_E_NONFINITE},
    {BCFG(jam_dist), NAN, SNAKE_E_NONFINITE},
    {BCFG(jam_back), NAN, SNAKE_E_NONFINITE},
    {BCFG(jam_hold), -INFINITY, SNAKE_E_NONFINITE},
    {BCFG(pose.half_length), NAN, SNAKE_E_NONFINITE},
    {BCFG(heading_tau), NAN, SNAKE_E_NONFINITE},
    {BCFG(heading_speed), INFINITY, SNAKE_E_NONFINITE},
    {BCFG(jam_force), NAN, SNAKE_E_NONFINITE},
    {BCFG(jam_rate), NAN, SNAKE_E_NONFINITE},
    {BCFG(go_speed), INFINITY, SNAKE_E_NONFINITE},
    {BCFG(go_tau), NAN, SNAKE_E_NONFINITE},
    {BCFG(tau), -0.01f, SNAKE_E_RANGE},
    {BCFG(tau), 100.5f, SNAKE_E_RANGE},
    {BCFG(jam_window), -0.01f, SNAKE_E_RANGE},
    {BCFG(jam_window), 1.1e4f, SNAKE_E_RANGE},
    {BCFG(jam_dist), 100.5f, SNAKE_E_RANGE},
    {BCFG(jam_force), -0.01f, SNAKE_E_RANGE},
    {BCFG(jam_force), 1.1e5f, SNAKE_E_RANGE},
    {BCFG(jam_back), -0.01f, SNAKE_E_RANGE},
    {BCFG(jam_back), 10.5f, SNAKE_E_RANGE},
    {BCFG(jam_hold), -0.01f, SNAKE_E_RANGE},
    {BCFG(jam_hold), 1.1e4f, SNAKE_E_RANGE},
    {BCFG(heading_tau), -0.01f, SNAKE_E_RANGE},
    {BCFG(heading_tau), 100.5f, SNAKE_E_RANGE},
    {BCFG(heading_speed), -0.01f, SNAKE_E_RANGE},
    {BCFG(heading_speed), 10.5f, SNAKE_E_RANGE},
    {BCFG(jam_dist), 0.0f, SNAKE_E_RANGE},
    {BCFG(jam_rate), -0.01f, SNAKE_E_RANGE},
    {BCFG(jam_rate), 100.5f, SNAKE_E_RANGE},
    {BCFG(go_speed), -0.01f, SNAKE_E_RANGE},
    {BCFG(go_speed), 10.5f, SNAKE_E_RANGE},
    {BCFG(go_tau), 0.0f, SNAKE_E_RANGE},
    {BCFG(go_tau), 100.5f, SNAKE_E_RANGE},
    {BCFG(pose.mass), 0.0f, SNAKE_E_RANGE}, /* snake_pose_init's refusal */
};

static void test_init_refuses_each_field_and_changes_nothing(void)
{
    static snake_env_t before;
    snake_env_body_config_t c;
    size_t i;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_config_default(&c, 10u, LINK));
    before = env;
    for (i = 0; i < sizeof body_cases / sizeof body_cases[0]; ++i) {
        snake_env_body_config_t bad = c;
        memcpy((char *)&bad + body_cases[i].off, &body_cases[i].v, sizeof(float));
        TEST_ASSERT_EQUAL_INT_MESSAGE(body_cases[i].st, snake_env_body_init(&env, &bad, 0.0f, 0.0f),
                                      "row");
        TEST_ASSERT_EQUAL_MEMORY(&before, &env, sizeof env);
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_body_init(&env, &c, 0.0f, NAN));
    env.base.n = 3u; /* corrupted behind the API */
    before = env;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_body_init(&env, &c, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_MEMORY(&before, &env, sizeof env);
    env.base.n = 4u;
    /* each bound itself is accepted */
    c.tau = 100.0f;
    c.jam_window = 1.0e4f;
    c.jam_dist = 100.0f;
    c.jam_force = 1.0e5f;
    c.jam_back = 10.0f;
    c.jam_hold = 1.0e4f;
    c.heading_tau = 100.0f;
    c.heading_speed = 10.0f;
    c.jam_rate = 100.0f;
    c.go_speed = 10.0f;
    c.go_tau = 100.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &c, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_UINT8(1u, env.body.on);
}

/* More contacts in one tick than the estimator takes: the first
 * SNAKE_POSE_MAX_CONTACTS are kept, the rest dropped, each one counted as
 * support; the tick places every kept one. */
static void test_contacts_beyond_the_estimator_s_capacity_are_dropped(void)
{
    uint16_t i;
    start_body();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    for (i = 0; i < SNAKE_POSE_MAX_CONTACTS + 3u; ++i) {
        const uint16_t link = (uint16_t)(1u + i % 10u);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, link, 0.0f, 1.0f, 1.0f));
    }
    TEST_ASSERT_EQUAL_UINT16(SNAKE_POSE_MAX_CONTACTS, env.body.n_ct);
    TEST_ASSERT_EQUAL_UINT16(SNAKE_POSE_MAX_CONTACTS + 3u, env.tick.support);
    TEST_ASSERT_EQUAL_UINT16(1u + (SNAKE_POSE_MAX_CONTACTS - 1u) % 10u,
                             env.body.ct[SNAKE_POSE_MAX_CONTACTS - 1u].link);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_UINT16(0u, env.body.n_ct);
    TEST_ASSERT_TRUE(env.map.n > 0u);
}

/* Before the first update the estimate has no head: a range reading goes
 * in through the virtual snake's, as with the body off (T the identity). */
static void test_a_reading_before_the_first_update_uses_the_virtual_head(void)
{
    static snake_env_t off;
    int i;
    start();
    for (i = 0; i < 20; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    off = env;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_config_default(&bcfg, 10u, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_UINT32(0u, env.body.pose.updates);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.4f, 0.1f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&off, 0.4f, 0.1f, 0.05f));
    TEST_ASSERT_EQUAL_UINT16(1u, env.map.n);
    TEST_ASSERT_EQUAL_FLOAT(off.map.obst[0].c.x, env.map.obst[0].c.x);
    TEST_ASSERT_EQUAL_FLOAT(off.map.obst[0].c.y, env.map.obst[0].c.y);
}

/* A scan in progress while the body ticks: its staged observations move
 * with T, so they stay put in E, as the map's entries do; the scan's frame
 * turns with T's rotation. */
static void test_a_scan_in_progress_moves_with_the_registration(void)
{
    snake_vec2_t q0, q, f0;
    float a0;
    int i;
    start_body();
    bcfg.tau = 1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    for (i = 0; i < 30; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.5f, 0.2f, 0.05f));
    TEST_ASSERT_EQUAL_UINT16(1u, env.scan.n);
    q0 = to_e(env.scan.obs[0].c);
    f0 = env.scan.f;
    a0 = atan2f(env.body.rs, env.body.rc);
    meas.yaw = 0.3f; /* the real body turns: T's rotation follows */
    for (i = 0; i < 100; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    q = to_e(env.scan.obs[0].c);
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, q0.x, q.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, q0.y, q.y);
    /* the frame turned by T's change of angle */
    TEST_ASSERT_TRUE(fabsf(atan2f(env.body.rs, env.body.rc) - a0) > 0.01f);
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, atan2f(f0.y, f0.x) + atan2f(env.body.rs, env.body.rc) - a0,
                             atan2f(env.scan.f.y, env.scan.f.x));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    TEST_ASSERT_EQUAL_UINT16(1u, env.map.n);
}

/* Without jam_back the head is not moved back on a jam (the side still
 * flips, the escape still holds); progress without a jam only moves the
 * anchor; the counters saturate. */
static void test_jam_without_back_off_progress_and_saturating_counters(void)
{
    float s0;
    int i;
    start_body();
    bcfg.jam_window = 0.5f;
    bcfg.jam_back = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
    for (i = 0; i < 20; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    env.body.pose.px += 0.1f; /* progress, no jam (written behind the API) */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.body.still);
    TEST_ASSERT_EQUAL_FLOAT(env.body.pose.px, env.body.anchor.x);
    TEST_ASSERT_EQUAL_UINT32(0u, env.body.resolved);
    env.body.jams = 0xFFFFFFFFu;
    s0 = env.mg.s_head;
    for (i = 0; i < 400 && !env.body.jammed; ++i) {
        s0 = env.mg.s_head;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 5u, 0.0f, 1.0f, 50.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    }
    TEST_ASSERT_EQUAL_UINT8(1u, env.body.jammed);
    TEST_ASSERT_EQUAL_UINT32(0xFFFFFFFFu, env.body.jams);
    TEST_ASSERT_EQUAL_UINT8(1u, env.body.flip);
    TEST_ASSERT_TRUE(env.mg.s_head >= s0); /* not moved back */
    env.body.retries = 0xFFFFFFFFu;
    for (i = 0; i < 60; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 5u, 0.0f, 1.0f, 50.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    }
    TEST_ASSERT_EQUAL_UINT32(0xFFFFFFFFu, env.body.retries); /* a re-try came (60 ticks > 0.5 s) */
    TEST_ASSERT_TRUE(env.body.still < bcfg.jam_window);
}

/* The escape is faded in for jam_hold after a jam though the body is held
 * (contacts every tick: not quiet) and not weak (escape_force 0): the same
 * run without jam detection keeps the escape's weight at 0. */
static void test_a_jam_fades_the_escape_in_while_held(void)
{
    int pass, i;
    for (pass = 0; pass < 2; ++pass) {
        start();
        ecfg.escape_amp = 0.5f;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_config_default(&bcfg, 10u, LINK));
        bcfg.jam_window = pass == 0 ? 0.5f : 0.0f;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, 0.0f, 0.0f));
        memset(mphi, 0, sizeof mphi);
        memset(mdphi, 0, sizeof mdphi);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick()); /* a virtual snake to place contacts on */
        for (i = 0; i < 150; ++i) {
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 5u, 0.0f, 1.0f, 50.0f));
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
        }
        if (pass == 0) {
            TEST_ASSERT_EQUAL_UINT32(1u, env.body.jams);
            TEST_ASSERT_TRUE(env.body.hold > 0.0f);
            TEST_ASSERT_TRUE(env.react.escape_w > 0.5f);
        } else {
            TEST_ASSERT_EQUAL_UINT32(0u, env.body.jams);
            TEST_ASSERT_EQUAL_FLOAT(0.0f, env.react.escape_w);
        }
        TEST_ASSERT_EQUAL_UINT32(0u, env.tick.quiet_ticks);
    }
    ecfg.escape_amp = 0.0f;
}

/* A scan begun but with nothing seen yet has no frame: the ticks do not
 * turn one, and the first observation takes the head's frame of its time. */
static void test_a_scan_with_no_observation_has_no_frame_to_move(void)
{
    snake_vec2_t f0;
    int i;
    start_body();
    for (i = 0; i < 30; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    f0 = env.scan.f;
    meas.yaw = 0.3f;
    for (i = 0; i < 50; ++i) TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    TEST_ASSERT_EQUAL_MEMORY(&f0, &env.scan.f, sizeof f0);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.5f, 0.0f, 0.05f));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f,
                             env.scan.f.x * env.scan.f.x + env.scan.f.y * env.scan.f.y);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f,
                             env.body.rc * cosf(env.body.pose.theta[9]) -
                                 env.body.rs * sinf(env.body.pose.theta[9]),
                             env.scan.f.x);
}

/* With the body on, a contact counts as support too, saturating at 0xFFFF. */
static void test_support_saturates_with_the_body_on(void)
{
    start_body();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, tick());
    env.tick.support = 0xFFFFu;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 3u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_UINT16(0xFFFFu, env.tick.support);
    TEST_ASSERT_EQUAL_UINT16(1u, env.body.n_ct);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_config_is_checked_and_a_refusal_changes_nothing);
    RUN_TEST(test_a_refused_tick_changes_nothing_the_pose_included);
    RUN_TEST(test_a_contact_goes_in_through_the_estimated_link);
    RUN_TEST(test_the_map_stays_put_in_the_estimate_s_frame);
    RUN_TEST(test_a_range_reading_goes_in_through_the_estimated_head);
    RUN_TEST(test_a_jam_is_detected_acted_on_and_resolved);
    RUN_TEST(test_a_jam_backs_off_over_ticks);
    RUN_TEST(test_no_escape_while_the_estimate_advances);
    RUN_TEST(test_advancing_keeps_the_plain_gait);
    RUN_TEST(test_flip_at_crossing);
    RUN_TEST(test_the_heading_is_the_estimated_travel_direction);
    RUN_TEST(test_a_corrupted_contact_count_is_refused);
    RUN_TEST(test_init_refuses_each_field_and_changes_nothing);
    RUN_TEST(test_contacts_beyond_the_estimator_s_capacity_are_dropped);
    RUN_TEST(test_a_reading_before_the_first_update_uses_the_virtual_head);
    RUN_TEST(test_a_scan_in_progress_moves_with_the_registration);
    RUN_TEST(test_jam_without_back_off_progress_and_saturating_counters);
    RUN_TEST(test_a_jam_fades_the_escape_in_while_held);
    RUN_TEST(test_a_scan_with_no_observation_has_no_frame_to_move);
    RUN_TEST(test_support_saturates_with_the_body_on);
    return UNITY_END();
}
