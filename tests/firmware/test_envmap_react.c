/* SPDX-License-Identifier: MIT */
/* The environment-adaptive generator's contacts (snake/envmap.h section
 * 4): a contact placed through the virtual snake, the joint feedback (gain,
 * low-pass, saturation, both joint-limit clamps), the search, the escape
 * (quiet and weak-contact triggers, the blend, the offset clamp) and the
 * tick's force sum saturating. */

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "envmap_fixture.h"

static snake_env_t env_copy;
static snake_mg_t plain;
static float phi2[SNAKE_MAX_JOINTS];

static void test_contact_placed_through_virtual_snake(void)
{
    const snake_vsnake_t *vs = &env.mg.vs;
    snake_vec2_t a, b, mid, t;
    float len;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_env_contact(&env, 3u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 3u, 0.05f, 1.0f));
    TEST_ASSERT_EQUAL_INT(1, env.map.n);
    TEST_ASSERT_EQUAL_INT(1, env.map.obst[0].from_contact);
    a = vs->point[2];
    b = vs->point[3];
    t = fw_v2_test(b.x - a.x, b.y - a.y);
    len = sqrtf(t.x * t.x + t.y * t.y);
    mid =
        fw_v2_test(0.5f * (a.x + b.x) + 0.05f * t.x / len, 0.5f * (a.y + b.y) + 0.05f * t.y / len);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, ecfg.r_link + ecfg.r_assumed, dist2f(env.map.obst[0].c, mid));
    /* on the left of the link: cross(t, c - mid) > 0 */
    TEST_ASSERT_TRUE(t.x * (env.map.obst[0].c.y - mid.y) - t.y * (env.map.obst[0].c.x - mid.x) >
                     0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_contact(&env, 0u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_contact(&env, 11u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_contact(&env, 3u, 0.2f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_contact(&env, 3u, 0.0f, 0.5f));
}

/* Contact feedback: a link touching an obstacle on its left, at half the
 * saturation force, moves the two joints at its ends by -fb_gain / 2 from
 * the plain gait's references (phi_j = theta_j - theta_{j+1}); the others
 * are untouched, the feedback lasts one tick, and the sum is clamped. */
static void test_contact_feedback_bends_the_joints_at_the_link(void)
{
    int i;
    start();
    ecfg.fb_gain = 0.4f;
    ecfg.fb_force = 20.0f;
    ecfg.search_gain = 1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&plain, &mcfg, &gait));
    for (i = 0; i < 50; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
    }
    /* link 4 (joints 3, 4 = indices 2, 3), 10 N on its left */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 4u, 0.0f, 1.0f, 10.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
    for (i = 0; i < 9; ++i) {
        const float want = (i == 2 || i == 3) ? phi2[i] - 0.2f : phi2[i];
        TEST_ASSERT_FLOAT_WITHIN(1e-6f, want, phi[i]);
    }
    /* the next tick without contact: the plain gait again */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
    for (i = 0; i < 9; ++i) TEST_ASSERT_EQUAL_FLOAT(phi2[i], phi[i]);
    /* saturation at fb_force and the joint limit: every link pushed hard on its right */
    env.cfg.fb_gain = 1.0f;
    for (i = 1; i <= 10; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_env_contact_force(&env, (uint16_t)i, 0.0f, -1.0f, 1e3f));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
    for (i = 0; i < 9; ++i) {
        float want = phi2[i] + 2.0f;
        if (want > mcfg.joint_limit) want = mcfg.joint_limit;
        TEST_ASSERT_FLOAT_WITHIN(1e-6f, want, phi[i]);
        TEST_ASSERT_TRUE(fabsf(phi[i]) <= mcfg.joint_limit);
    }
    /* the low-pass: with fb_tau = dt the first tick applies half, the next
     * (no contact) a quarter */
    env.cfg.fb_gain = 0.4f;
    env.cfg.fb_tau = 0.01f;
    for (i = 0; i < SNAKE_MAX_LINKS; ++i) env.react.fb_lp[i] = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 4u, 0.0f, 1.0f, 40.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, phi2[2] - 0.2f, phi[2]);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, phi2[1], phi[1]);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, phi2[3] - 0.1f, phi[3]);
    /* refused inputs change nothing */
    memcpy(&env_copy, &env, sizeof env);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_contact_force(&env, 4u, 0.0f, 1.0f, -1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_contact_force(&env, 4u, 0.0f, 1.0f, NAN));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_contact_force(&env, 11u, 0.0f, 1.0f, 5.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_contact_force(NULL, 4u, 0.0f, 1.0f, 5.0f));
    TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
    ecfg.fb_gain = 1.5f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
    ecfg.fb_gain = 0.0f;
    ecfg.fb_force = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
    ecfg.fb_force = 20.0f;
    ecfg.fb_tau = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
}

/* Search: after search_ticks without a contact the gait's SCPs are
 * search_gain times larger (dx and dy), the map is ignored; a contact ends
 * it. Before that the plain gait's references exactly. */
static void test_search_widens_the_gait_without_contacts(void)
{
    snake_scp_t a, b;
    int k, i;
    start();
    ecfg.search_gain = 2.0f;
    ecfg.search_ticks = 500u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&plain, &mcfg, &gait));
    for (k = 0; k < 500; ++k) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
        for (i = 0; i < 9; ++i) TEST_ASSERT_EQUAL_FLOAT(phi2[i], phi[i]);
    }
    TEST_ASSERT_EQUAL_UINT32(500u, env.tick.quiet_ticks);
    for (k = 0; k < 3000; ++k) {
        const uint32_t n0 = env.mg.scps_appended;
        if (k % 50 == 0) { /* obstacles seen ahead are ignored while searching */
            snake_vec2_t h = env.mg.vs.point[10];
            TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                                  snake_env_observe(&env, h.x + env.mg.curve.origin.x + 0.8f,
                                                    h.y + env.mg.curve.origin.y + 0.1f, 0.05f));
        }
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&env.mg.curve, &a));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        for (i = 0; i < 9; ++i)
            TEST_ASSERT_TRUE(isfinite(phi[i]) && fabsf(phi[i]) <= mcfg.joint_limit);
        if (env.mg.scps_appended > n0 && k > 100) { /* a searching SCP: twice the gait's step */
            float dx, dy;
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&env.mg.curve, &b));
            dx = b.p.x - a.p.x;
            dy = b.p.y - a.p.y;
            TEST_ASSERT_FLOAT_WITHIN(1e-3f, 2.0f * sqrtf(0.3f * 0.3f + 0.2f * 0.2f),
                                     sqrtf(dx * dx + dy * dy));
        }
    }
    TEST_ASSERT_EQUAL_UINT32(0u, env.place.placed);
    TEST_ASSERT_TRUE(env.place.fallbacks >= 3u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 5u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_UINT32(0u, env.tick.quiet_ticks);
    ecfg.search_gain = 0.5f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
}

/* Escape: after search_ticks quiet ticks the references fade, over
 * escape_blend, to the serpenoid whose wave runs from the tail to the head
 * (with the heading offset), and back at the next contact; the curve runs
 * on underneath. */
static void test_escape_fades_to_the_headward_serpenoid(void)
{
    snake_serpenoid_t s;
    int k, i;
    start();
    ecfg.search_ticks = 100u;
    ecfg.escape_amp = 0.5f;
    ecfg.escape_blend = 0.5f; /* 50 ticks */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&plain, &mcfg, &gait));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_serpenoid_init(&s, 0.5f, ecfg.escape_omega, ecfg.escape_delta, 0.0f,
                                               mcfg.joint_limit));
    TEST_ASSERT_TRUE(ecfg.escape_delta < 0.0f); /* phase falls along the body: wave to the head */
    for (k = 0; k < 99; ++k) { /* quiet, but not yet for search_ticks: the plain gait */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
        for (i = 0; i < 9; ++i) TEST_ASSERT_EQUAL_FLOAT(phi2[i], phi[i]);
    }
    for (k = 0; k < 80; ++k) { /* fading in: the blend of the two, w rising 0.02 a tick */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.4f, NULL, phi, 9u));
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, k < 50 ? 0.02f * (float)(k + 1) : 1.0f, env.react.escape_w);
        for (i = 0; i < 9; ++i) {
            const float w = env.react.escape_w;
            TEST_ASSERT_FLOAT_WITHIN(
                1e-5f, (1.0f - w) * env.mg.phi_ref[i] + w * env.react.escape_ref[i], phi[i]);
            TEST_ASSERT_TRUE(fabsf(phi[i]) <= mcfg.joint_limit);
        }
    }
    /* all escape now: the serpenoid with offset -k (theta_ref - theta_bar) */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_set_offset(&s, -0.5f * 0.4f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, env.react.escape_t, 9u, phi2));
    for (i = 0; i < 9; ++i) TEST_ASSERT_FLOAT_WITHIN(1e-6f, phi2[i], phi[i]);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 5u, 0.0f, 1.0f));
    for (k = 0; k < 50; ++k) { /* a contact: back to the curve over 50 ticks */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        if (k < 49) TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 5u, 0.0f, 1.0f));
    }
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.react.escape_w);
    for (i = 0; i < 9; ++i) TEST_ASSERT_EQUAL_FLOAT(env.mg.phi_ref[i], phi[i]);
    memcpy(&env_copy, &env, sizeof env);
    ecfg.escape_delta = 0.2f; /* a wave to the tail is no escape */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
    ecfg.escape_delta = -0.7f;
    ecfg.escape_blend = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
    ecfg.escape_blend = 0.5f;
    ecfg.escape_amp = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_init(&env, &mcfg, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(0, memcmp(&env_copy, &env, sizeof env));
}

/* Escape also while the low-passed total contact force stays weak (a body
 * brushing a peg now and then cannot push on it), never before
 * search_ticks, and back once the contacts carry force again. */
static void test_escape_when_contacts_are_weak(void)
{
    int k;
    start();
    ecfg.search_ticks = 50u;
    ecfg.escape_amp = 0.5f;
    ecfg.escape_blend = 0.1f; /* 10 ticks */
    ecfg.escape_force = 5.0f;
    ecfg.escape_tau = 0.2f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    for (k = 0; k < 49; ++k) { /* weak from the start, but not before search_ticks */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        TEST_ASSERT_EQUAL_FLOAT(0.0f, env.react.escape_w);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 1.0f));
    }
    for (k = 0; k < 100; ++k) { /* strong contacts: no escape */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 30.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    }
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.react.escape_w);
    TEST_ASSERT_FLOAT_WITHIN(0.5f, 30.0f, env.tick.force_lp);
    for (k = 0; k < 100; ++k) { /* contacts every tick, but weak: escape */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 1.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    }
    TEST_ASSERT_EQUAL_UINT32(0u, env.tick.quiet_ticks);
    TEST_ASSERT_TRUE(env.tick.force_lp < 5.0f);
    TEST_ASSERT_EQUAL_FLOAT(1.0f, env.react.escape_w);
    for (k = 0; k < 100; ++k) { /* strong again: back to the curve */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 30.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    }
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.react.escape_w);
    ecfg.escape_tau = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
    ecfg.escape_tau = 1.0f;
    ecfg.escape_force = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
}

/* The contact count saturates (a contact is still mapped); a link of no
 * length (a corrupted virtual snake) has no side to place a contact on. */
static void test_contact_count_saturates_and_a_degenerate_link_is_refused(void)
{
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    env.tick.support = 0xFFFFu;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 3u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_UINT16(0xFFFFu, env.tick.support);
    TEST_ASSERT_EQUAL_INT(1, env.map.n);
    env.mg.vs.point[5] = env.mg.vs.point[4];
    memcpy(&env_copy, &env, sizeof env);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_env_contact(&env, 5u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_env_contact_force(&env, 5u, 0.0f, 1.0f, 5.0f));
    TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
}

/* Feedback pushing every joint below -joint_limit is clamped there. */
static void test_contact_feedback_clamps_at_the_lower_limit(void)
{
    int i, clamped = 0;
    start();
    ecfg.fb_gain = 1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    for (i = 1; i <= 10; ++i)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_env_contact_force(&env, (uint16_t)i, 0.0f, 1.0f, 1e3f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    for (i = 0; i < 9; ++i) {
        const float want = env.mg.phi_ref[i] - 2.0f;
        TEST_ASSERT_FLOAT_WITHIN(1e-6f, want < -mcfg.joint_limit ? -mcfg.joint_limit : want,
                                 phi[i]);
        clamped += phi[i] == -mcfg.joint_limit;
    }
    TEST_ASSERT_TRUE(clamped > 0);
}

/* A heading error beyond what escape_k may turn: the escape serpenoid's
 * offset stops at +-escape_max_off, on either side. */
static void test_escape_offset_is_clamped_on_both_sides(void)
{
    static const float err[] = {2.0f, -2.0f};
    snake_serpenoid_t s;
    size_t c;
    int k, i;
    for (c = 0; c < sizeof err / sizeof err[0]; ++c) {
        const float off = err[c] > 0.0f ? -ecfg.escape_max_off : ecfg.escape_max_off;
        start();
        ecfg.search_ticks = 10u;
        ecfg.escape_amp = 0.5f;
        ecfg.escape_blend = 0.01f; /* in within one tick */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
        for (k = 0; k < 12; ++k)
            TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                                  snake_env_step(&env, 0.01f, 0.0f, err[c], NULL, phi, 9u));
        TEST_ASSERT_EQUAL_FLOAT(1.0f, env.react.escape_w);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_serpenoid_init(&s, 0.5f, ecfg.escape_omega, ecfg.escape_delta,
                                                   off, mcfg.joint_limit));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, env.react.escape_t, 9u, phi2));
        for (i = 0; i < 9; ++i) TEST_ASSERT_FLOAT_WITHIN(1e-6f, phi2[i], phi[i]);
    }
}

/* Forces that are finite one by one but overflow summed (two of FLT_MAX N
 * in one tick): the tick's force saturates, the low-pass stays finite and
 * decays again (was inf, then NaN for good; found by fuzz_envmap,
 * corpus/envmap/crash-force-sum-overflows). */
static void test_overflowing_force_sum_stays_finite(void)
{
    int k;
    start();
    ecfg.escape_force = 5.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, FLT_MAX));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 4u, 0.0f, 1.0f, FLT_MAX));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_TRUE(isfinite(env.tick.force_lp) && env.tick.force_lp > 0.0f);
    for (k = 0; k < 20; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_TRUE(isfinite(env.tick.force_lp) && env.tick.force_lp > 0.0f);
}

/* An escape serpenoid corrupted behind the API (a zero joint limit, which
 * snake_env_init would refuse): the escape is skipped and the curve's
 * references stand, bit for bit those of the same generator with the
 * escape faded out. */
static void test_a_corrupted_escape_serpenoid_leaves_the_curve_s_references(void)
{
    static snake_env_t twin;
    float out[SNAKE_MAX_JOINTS];
    int k;
    start();
    ecfg.escape_amp = 0.5f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    ecfg.escape_amp = 0.0f;
    for (k = 0; k < 20; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    twin = env;
    twin.react.escape_w = 0.0f;
    env.react.escape_w = 1.0f;
    env.react.escape.limit = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&twin, 0.01f, 0.0f, 0.0f, NULL, out, 9u));
    TEST_ASSERT_TRUE(env.react.escape_w > 0.9f);
    TEST_ASSERT_EQUAL_FLOAT_ARRAY(out, phi, 9);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_contact_placed_through_virtual_snake);
    RUN_TEST(test_contact_feedback_bends_the_joints_at_the_link);
    RUN_TEST(test_search_widens_the_gait_without_contacts);
    RUN_TEST(test_escape_fades_to_the_headward_serpenoid);
    RUN_TEST(test_escape_when_contacts_are_weak);
    RUN_TEST(test_contact_count_saturates_and_a_degenerate_link_is_refused);
    RUN_TEST(test_contact_feedback_clamps_at_the_lower_limit);
    RUN_TEST(test_escape_offset_is_clamped_on_both_sides);
    RUN_TEST(test_overflowing_force_sum_stays_finite);
    RUN_TEST(test_a_corrupted_escape_serpenoid_leaves_the_curve_s_references);
    return UNITY_END();
}
