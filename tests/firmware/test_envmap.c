/* The environment-adaptive motion generator (snake/envmap.h): placement
 * geometry (clearance, sides, windows, blocked gaps), the map (merge,
 * capacity, contacts placed through the virtual snake, recentring), the
 * fall-back to the plain gait, the contact feedback, the search and the
 * escape, and the error paths. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "fw_test_util.h"
#include "snake/envmap.h"
#include "snake/gait.h"

void setUp(void)
{
}
void tearDown(void)
{
}

#define LINK 0.2f
static snake_env_t env, env_copy;
static snake_mg_t plain;
static snake_env_config_t ecfg;
static snake_mg_config_t mcfg;
static snake_gait_t gait;
static float phi[SNAKE_MAX_JOINTS], phi2[SNAKE_MAX_JOINTS];

static void start_mode(uint8_t at_flank)
{
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&mcfg, 10u, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&gait, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_config_default(&ecfg, LINK));
    ecfg.at_flank = at_flank;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
}

static float clearance(void)
{
    return 0.05f + ecfg.r_link - ecfg.press;
}

/* Apex mode: the placement geometry tests below are written for it. */
static void start(void)
{
    start_mode(0u);
}

static void test_flank_crossing_passes_peg_at_clearance(void)
{
    /* flank mode: the crossing M (half-way to the apex P = 2 M from L at the
     * origin) touches the peg's clearance circle, normal to its tangent,
     * with the peg on the left of a crossing that turns left */
    snake_scp_t L = mk_scp(0.0f, 0.0f, 0.0f, 0.0f);
    snake_vec2_t P, M, c = {0.35f, 0.2f};
    float beta, d, ang;
    int16_t o = -1;
    start_mode(1u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, c.x, c.y, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, 0.0f, &P, &o));
    M = fw_v2_test(0.5f * P.x, 0.5f * P.y);
    beta = atan2f(2.0f * M.y, M.x);
    d = dist2f(M, c);
    TEST_ASSERT_FLOAT_WITHIN(0.004f, clearance(), d);
    ang = atan2f(c.y - M.y, c.x - M.x) - beta; /* the peg lies along the left normal */
    TEST_ASSERT_FLOAT_WITHIN(0.06f, 0.5f * PI_F, ang);
    TEST_ASSERT_TRUE(P.y > 0.0f && beta > 0.0f);
    /* the next crossing must turn right: a peg on the left is refused then */
    env.place.last_side = 1;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_env_choose(&env, &L, 0.0f, &P, &o));
}

static void test_apex_beside_peg_at_clearance(void)
{
    snake_scp_t L = mk_scp(0.0f, 0.0f, 0.0f, 0.0f);
    snake_vec2_t P;
    int16_t o = -1;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.5f, 0.15f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, 0.0f, &P, &o));
    TEST_ASSERT_EQUAL_INT(0, o);
    /* on the left of the peg would be a lateral step of 0.08 m < lat_min:
     * the curve passes the peg on its left (peg on the right), apex above it */
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.5f, P.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.15f + clearance(), P.y);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, clearance(), dist2f(P, fw_v2_test(0.5f, 0.15f)));
}

static void test_sides_alternate(void)
{
    /* last SCP 0.3 m left of a peg 0.5 m ahead: passing it on its left
     * (peg on the right) is a lateral step of 0.23 m the wrong way, so the
     * only apex is below it, with the peg on the left of the curve */
    snake_scp_t L = mk_scp(0.0f, 0.3f, 0.0f, 0.0f);
    snake_vec2_t P;
    int16_t o = -1;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.5f, 0.0f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, 0.0f, &P, &o));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, -clearance(), P.y);
    /* that crossing turns right: refused after one that turned right too */
    env.place.last_side = -1;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_env_choose(&env, &L, 0.0f, &P, &o));
    env.place.last_side = 1;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, 0.0f, &P, &o));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, -clearance(), P.y);
}

static void test_window_and_heading(void)
{
    snake_scp_t L = mk_scp(0.0f, 0.0f, 0.0f, 0.0f);
    snake_vec2_t P;
    int16_t o;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_env_observe(&env, 0.1f, 0.3f, 0.05f)); /* too close ahead */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 2.0f, 0.3f, 0.05f));  /* too far */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, -0.5f, 0.3f, 0.05f)); /* behind */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_env_choose(&env, &L, 0.0f, &P, &o));
    /* the one behind is in the window when the frame turns towards it (heading decides) */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, 3.14159265f, &P, &o));
    TEST_ASSERT_EQUAL_INT(2, o);
}

static void test_gap_blocked(void)
{
    snake_scp_t L = mk_scp(0.0f, 0.0f, 0.0f, 0.0f);
    snake_vec2_t P;
    int16_t o;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.6f, -0.1f, 0.05f));
    env.place.last_side = 1; /* the next crossing turns right: the apex below the peg */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, 0.0f, &P, &o));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.6f, P.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, -0.1f - clearance(), P.y);
    /* a second peg 4 cm off the middle of the path: closer than r + r_link
     * (8 cm), the body cannot pass between: refused */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.28f, -0.045f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_env_choose(&env, &L, 0.0f, &P, &o));
    /* 9 cm off: passable */
    env.map.obst[1].c.y = -0.079f + 0.09f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, 0.0f, &P, &o));
    TEST_ASSERT_EQUAL_INT(0, o);
}

static void test_map_merge_capacity(void)
{
    int i;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 1.0f, 1.0f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 1.01f, 1.0f, 0.06f));
    TEST_ASSERT_EQUAL_INT(1, env.map.n);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.005f, env.map.obst[0].c.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.06f, env.map.obst[0].r);
    for (i = 0; i < 3 * SNAKE_ENV_MAP_CAPACITY; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.2f * (float)i, 2.0f, 0.05f));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_ENV_MAP_CAPACITY, env.map.n);
    /* nothing is behind the newest SCP (at the origin): the nearest ahead were kept */
    for (i = 0; i < SNAKE_ENV_MAP_CAPACITY; ++i)
        TEST_ASSERT_TRUE(env.map.obst[i].c.x <= 0.2f * (float)SNAKE_ENV_MAP_CAPACITY + 1e-3f);
    /* one behind is dropped first */
    env.map.obst[5].c.x = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.1f, 3.0f, 0.05f));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.1f, env.map.obst[5].c.x);
}

static void test_contact_placed_through_virtual_snake(void)
{
    const snake_vsnake_t *vs = &env.mg.vs;
    snake_vec2_t a, b, mid, t;
    float len;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_env_contact(&env, 3u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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

static void test_empty_map_is_the_plain_gait(void)
{
    int k, i;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&plain, &mcfg, &gait));
    for (k = 0; k < 3000; ++k) {
        const float tb = 0.1f * sinf(0.01f * (float)k);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, tb, 0.3f, phi, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, tb, 0.3f, phi2, 9u));
        for (i = 0; i < 9; ++i) TEST_ASSERT_EQUAL_FLOAT(phi2[i], phi[i]);
    }
    TEST_ASSERT_EQUAL_UINT32(0u, env.place.placed);
    TEST_ASSERT_TRUE(env.place.fallbacks >= 3u);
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
    }
    /* link 4 (joints 3, 4 = indices 2, 3), 10 N on its left */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 4u, 0.0f, 1.0f, 10.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
    for (i = 0; i < 9; ++i) {
        const float want = (i == 2 || i == 3) ? phi2[i] - 0.2f : phi2[i];
        TEST_ASSERT_FLOAT_WITHIN(1e-6f, want, phi[i]);
    }
    /* the next tick without contact: the plain gait again */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
    for (i = 0; i < 9; ++i) TEST_ASSERT_EQUAL_FLOAT(phi2[i], phi[i]);
    /* saturation at fb_force and the joint limit: every link pushed hard on its right */
    env.cfg.fb_gain = 1.0f;
    for (i = 1; i <= 10; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_env_contact_force(&env, (uint16_t)i, 0.0f, -1.0f, 1e3f));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, phi2[2] - 0.2f, phi[2]);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, phi2[1], phi[1]);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, 0.0f, 0.0f, phi2, 9u));
        for (i = 0; i < 9; ++i) TEST_ASSERT_EQUAL_FLOAT(phi2[i], phi[i]);
    }
    for (k = 0; k < 80; ++k) { /* fading in: the blend of the two, w rising 0.02 a tick */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.4f, phi, 9u));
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
        TEST_ASSERT_EQUAL_FLOAT(0.0f, env.react.escape_w);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 1.0f));
    }
    for (k = 0; k < 100; ++k) { /* strong contacts: no escape */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 30.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    }
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.react.escape_w);
    TEST_ASSERT_FLOAT_WITHIN(0.5f, 30.0f, env.tick.force_lp);
    for (k = 0; k < 100; ++k) { /* contacts every tick, but weak: escape */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 1.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    }
    TEST_ASSERT_EQUAL_UINT32(0u, env.tick.quiet_ticks);
    TEST_ASSERT_TRUE(env.tick.force_lp < 5.0f);
    TEST_ASSERT_EQUAL_FLOAT(1.0f, env.react.escape_w);
    for (k = 0; k < 100; ++k) { /* strong again: back to the curve */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 30.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    }
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.react.escape_w);
    ecfg.escape_tau = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
    ecfg.escape_tau = 1.0f;
    ecfg.escape_force = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
}

/* A lattice of pegs 0.45 m apart along x, 0.35 m across, every other row
 * offset by 0.2 m. */
static void see_lattice(void)
{
    int i, j;
    for (i = 0; i < 16; ++i) {
        for (j = -3; j <= 3; ++j) {
            TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                                  snake_env_observe(&env, 0.45f * (float)i + 0.2f * (float)(j & 1),
                                                    0.35f * (float)j, 0.05f));
        }
    }
}

static void test_field_run_places_apexes_within_limits(void)
{
    int k, i;
    start_mode(1u);
    for (k = 0; k < 4000; ++k) {
        if (k % 50 == 0) see_lattice(); /* a range sensor: seen again and again */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
        for (i = 0; i < 9; ++i) {
            TEST_ASSERT_TRUE(isfinite(phi[i]));
            TEST_ASSERT_TRUE(fabsf(phi[i]) <= mcfg.joint_limit);
        }
    }
    TEST_ASSERT_TRUE(env.place.placed >= 3u);
}

static void test_map_follows_recentring(void)
{
    int k;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 30.0f, 5.0f, 0.05f));
    for (k = 0; k < 12000 && env.mg.curve.origin.x == 0.0f; ++k) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.02f, 0.0f, 0.0f, phi, 9u));
    }
    TEST_ASSERT_TRUE(env.mg.curve.origin.x != 0.0f);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 30.0f, env.map.obst[0].c.x + env.mg.curve.origin.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 5.0f, env.map.obst[0].c.y + env.mg.curve.origin.y);
}

static void test_scan_placed_through_virtual_head(void)
{
    const snake_vsnake_t *vs = &env.mg.vs;
    snake_vec2_t h, f;
    int k;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_env_observe_rel(&env, 0.5f, 0.1f, 0.05f));
    for (k = 0; k < 200; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    for (scan = 0; scan < 5; ++scan) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.3f, 0.05f));
        s_before = env.mg.s_head;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
        if (scan > 0) {
            TEST_ASSERT_TRUE(env.mg.s_head < s_before); /* moved back */
        }
        for (k = 0; k < 10; ++k)
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    }
    /* about 10 ticks x 1.5 mm per scan after the first */
    TEST_ASSERT_FLOAT_WITHIN(0.02f, 4.0f * 10.0f * 0.0015f, env.scan.shift_total);
    TEST_ASSERT_EQUAL_INT(1, env.map.n); /* the same peg each time */
}

static void test_errors_change_nothing(void)
{
    snake_env_config_t bad;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 1.0f, 0.0f, 0.05f));
    memcpy(&env_copy, &env, sizeof env);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_observe(NULL, 0.0f, 0.0f, 0.1f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_observe(&env, NAN, 0.0f, 0.1f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_observe(&env, 0.0f, 0.0f, -0.1f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_step(&env, NAN, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, 9u));
    TEST_ASSERT_EQUAL_INT(0, memcmp(&env_copy, &env, sizeof env));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 5u));
    TEST_ASSERT_EQUAL_INT(0, memcmp(env_copy.mg.gait.dx, env.mg.gait.dx, sizeof env.mg.gait.dx));
    bad = ecfg;
    bad.adv_max = bad.adv_min;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &bad));
    bad = ecfg;
    bad.press = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_init(&env, &mcfg, &gait, &bad));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_config_default(NULL, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_config_default(&bad, 0.0f));
}

/* snake_env_init: each configuration field out of its range in turn (every
 * operand of the combined checks), then a gait of other than 4 entries, a
 * joint limit the escape serpenoid refuses, a generator configuration
 * snake_mg_init refuses, a NULL argument: the exact status, the generator
 * as it was. */
#define ECFG(f) offsetof(snake_env_config_t, f)
static const struct {
    size_t off;
    float v;
    int st;
} cfg_cases[] = {
    {ECFG(r_link), NAN, SNAKE_E_NONFINITE},
    {ECFG(r_assumed), INFINITY, SNAKE_E_NONFINITE},
    {ECFG(adv_min), NAN, SNAKE_E_NONFINITE},
    {ECFG(adv_max), NAN, SNAKE_E_NONFINITE},
    {ECFG(lat_min), NAN, SNAKE_E_NONFINITE},
    {ECFG(lat_max), NAN, SNAKE_E_NONFINITE},
    {ECFG(merge_dist), NAN, SNAKE_E_NONFINITE},
    {ECFG(lead_max), NAN, SNAKE_E_NONFINITE},
    {ECFG(r_link), -0.01f, SNAKE_E_RANGE},
    {ECFG(r_link), 1.5f, SNAKE_E_RANGE},
    {ECFG(r_assumed), -0.01f, SNAKE_E_RANGE},
    {ECFG(r_assumed), 1.5f, SNAKE_E_RANGE},
    {ECFG(press), -0.01f, SNAKE_E_RANGE},
    {ECFG(press), 0.2f, SNAKE_E_RANGE},
    {ECFG(merge_dist), 0.0f, SNAKE_E_RANGE},
    {ECFG(lead_max), -1.0f, SNAKE_E_RANGE},
    {ECFG(lead_max), 2e6f, SNAKE_E_RANGE},
    {ECFG(behind), NAN, SNAKE_E_RANGE},
    {ECFG(behind), -1.0f, SNAKE_E_RANGE},
    {ECFG(behind), 101.0f, SNAKE_E_RANGE},
    {ECFG(slack), NAN, SNAKE_E_RANGE},
    {ECFG(slack), -0.01f, SNAKE_E_RANGE},
    {ECFG(slack), 0.2f, SNAKE_E_RANGE},
    {ECFG(fb_gain), NAN, SNAKE_E_NONFINITE},
    {ECFG(fb_force), NAN, SNAKE_E_NONFINITE},
    {ECFG(fb_tau), NAN, SNAKE_E_NONFINITE},
    {ECFG(fb_tau), 11.0f, SNAKE_E_RANGE},
    {ECFG(fb_gain), -1.5f, SNAKE_E_RANGE},
    {ECFG(fb_force), 2e4f, SNAKE_E_RANGE},
    {ECFG(search_gain), NAN, SNAKE_E_NONFINITE},
    {ECFG(search_gain), 5.0f, SNAKE_E_RANGE},
    {ECFG(escape_omega), NAN, SNAKE_E_NONFINITE},
    {ECFG(escape_delta), NAN, SNAKE_E_NONFINITE},
    {ECFG(escape_k), NAN, SNAKE_E_NONFINITE},
    {ECFG(escape_max_off), NAN, SNAKE_E_NONFINITE},
    {ECFG(escape_blend), NAN, SNAKE_E_NONFINITE},
    {ECFG(escape_force), NAN, SNAKE_E_NONFINITE},
    {ECFG(escape_tau), NAN, SNAKE_E_NONFINITE},
    {ECFG(escape_amp), -0.1f, SNAKE_E_RANGE},
    {ECFG(escape_amp), 2.0f, SNAKE_E_RANGE},
    {ECFG(escape_omega), 0.0f, SNAKE_E_RANGE},
    {ECFG(escape_omega), 21.0f, SNAKE_E_RANGE},
    {ECFG(escape_delta), -4.0f, SNAKE_E_RANGE},
    {ECFG(escape_k), -1.0f, SNAKE_E_RANGE},
    {ECFG(escape_k), 11.0f, SNAKE_E_RANGE},
    {ECFG(escape_max_off), -0.1f, SNAKE_E_RANGE},
    {ECFG(escape_max_off), 2.0f, SNAKE_E_RANGE},
    {ECFG(escape_blend), 11.0f, SNAKE_E_RANGE},
    {ECFG(escape_force), 2e4f, SNAKE_E_RANGE},
    {ECFG(escape_tau), 101.0f, SNAKE_E_RANGE},
    {ECFG(adv_min), 0.0f, SNAKE_E_RANGE},
    {ECFG(adv_max), 2000.0f, SNAKE_E_RANGE},
    {ECFG(lat_min), -0.1f, SNAKE_E_RANGE},
    {ECFG(lat_max), 0.1f, SNAKE_E_RANGE},
    {ECFG(lat_max), 2000.0f, SNAKE_E_RANGE},
};

static void test_init_refuses_each_field_and_keeps_the_generator(void)
{
    snake_env_config_t bad;
    snake_mg_config_t mbad;
    snake_gait_t g;
    size_t i;
    start();
    memcpy(&env_copy, &env, sizeof env);
    for (i = 0; i < sizeof cfg_cases / sizeof cfg_cases[0]; ++i) {
        bad = ecfg;
        memcpy((char *)&bad + cfg_cases[i].off, &cfg_cases[i].v, sizeof(float));
        TEST_ASSERT_EQUAL_INT_MESSAGE(cfg_cases[i].st, snake_env_init(&env, &mcfg, &gait, &bad),
                                      "config case");
        TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
    }
    g = gait;
    g.n = 3u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &g, &ecfg));
    mbad = mcfg;
    mbad.joint_limit = 4.0f; /* beyond pi: the escape serpenoid refuses it first */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mbad, &gait, &ecfg));
    mbad = mcfg;
    mbad.n_links = 1u; /* the serpenoid takes it, snake_mg_init does not */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mbad, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_init(NULL, &mcfg, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_init(&env, NULL, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_init(&env, &mcfg, NULL, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_init(&env, &mcfg, &gait, NULL));
    TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
}

/* snake_env_config_default: a non-finite or out-of-range link length leaves
 * the configuration as it was. */
static void test_config_default_refuses_each_link_length(void)
{
    static const struct {
        float l;
        int st;
    } cases[] = {{NAN, SNAKE_E_NONFINITE},
                 {INFINITY, SNAKE_E_NONFINITE},
                 {0.0f, SNAKE_E_RANGE},
                 {-0.2f, SNAKE_E_RANGE},
                 {101.0f, SNAKE_E_RANGE}};
    snake_env_config_t c, keep;
    size_t i;
    memset(&c, 0x3C, sizeof c);
    keep = c;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i)
        TEST_ASSERT_EQUAL_INT(cases[i].st, snake_env_config_default(&c, cases[i].l));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &c, sizeof c);
}

/* snake_env_observe / snake_env_observe_rel (same signature) and
 * snake_env_contact / snake_env_contact_force: each argument refused in
 * turn, the generator unchanged by each. */
typedef snake_status_t (*obs_fn_t)(snake_env_t *, float, float, float);
static void test_observers_refuse_each_argument_and_change_nothing(void)
{
    static const struct {
        obs_fn_t fn;
        float a, b, r;
        int st;
    } obs[] = {
        {snake_env_observe, 0.5f, NAN, 0.05f, SNAKE_E_NONFINITE},
        {snake_env_observe, 0.5f, 0.1f, INFINITY, SNAKE_E_NONFINITE},
        {snake_env_observe, 0.5f, 0.1f, 11.0f, SNAKE_E_RANGE},
        {snake_env_observe_rel, 0.5f, NAN, 0.05f, SNAKE_E_NONFINITE},
        {snake_env_observe_rel, 0.5f, 0.1f, NAN, SNAKE_E_NONFINITE},
        {snake_env_observe_rel, 0.5f, 0.1f, 11.0f, SNAKE_E_RANGE},
        {snake_env_observe_rel, 101.0f, 0.1f, 0.05f, SNAKE_E_RANGE},
        {snake_env_observe_rel, -101.0f, 0.1f, 0.05f, SNAKE_E_RANGE},
        {snake_env_observe_rel, 0.5f, 101.0f, 0.05f, SNAKE_E_RANGE},
    };
    static const struct {
        uint16_t link;
        float s, side, force;
        int st;
    } con[] = {
        {3u, NAN, 1.0f, 1.0f, SNAKE_E_NONFINITE},
        {3u, 0.0f, NAN, 1.0f, SNAKE_E_NONFINITE},
        {3u, 0.0f, 1.0f, INFINITY, SNAKE_E_NONFINITE},
    };
    size_t i;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.8f, 0.1f, 0.05f));
    memcpy(&env_copy, &env, sizeof env);
    for (i = 0; i < sizeof obs / sizeof obs[0]; ++i) {
        TEST_ASSERT_EQUAL_INT(obs[i].st, obs[i].fn(&env, obs[i].a, obs[i].b, obs[i].r));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, obs[i].fn(NULL, obs[i].a, obs[i].b, obs[i].r));
        TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
    }
    for (i = 0; i < sizeof con / sizeof con[0]; ++i) {
        const int both = isfinite(con[i].force);
        if (both)
            TEST_ASSERT_EQUAL_INT(con[i].st,
                                  snake_env_contact(&env, con[i].link, con[i].s, con[i].side));
        TEST_ASSERT_EQUAL_INT(con[i].st, snake_env_contact_force(&env, con[i].link, con[i].s,
                                                                 con[i].side, con[i].force));
        TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_contact(NULL, 3u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_scan_begin(NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_scan_end(NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env)); /* no scan begun: nothing to do */
    TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
}

/* snake_env_choose from the origin along +x on small maps: the nearest of
 * two qualifying pegs whichever is mapped first, a peg so large that the
 * chord to its own apex cuts its clearance (apex mode), a peg whose apex
 * step exceeds lat_max (apex mode, where no flank window filters it first). */
static void test_choose_cases(void)
{
    static const struct {
        uint8_t at_flank, n;
        float peg[2][3]; /* x, y, r */
        int st;
        int16_t obst;
    } cases[] = {
        {0u, 2u, {{0.9f, -0.15f, 0.05f}, {0.5f, 0.15f, 0.05f}}, SNAKE_OK, 1},
        {0u, 2u, {{0.5f, 0.15f, 0.05f}, {0.9f, -0.15f, 0.05f}}, SNAKE_OK, 0},
        {0u, 1u, {{0.6f, 0.0f, 0.1f}}, SNAKE_OK, 0},
        {0u, 1u, {{0.6f, 0.0f, 0.5f}}, SNAKE_E_NOT_FOUND, -1},
        {0u, 1u, {{0.6f, 1.0f, 0.05f}}, SNAKE_E_NOT_FOUND, -1},
    };
    const snake_scp_t L = mk_scp(0.0f, 0.0f, 0.0f, 0.0f);
    snake_vec2_t P;
    int16_t o;
    size_t i, j;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        start_mode(cases[i].at_flank);
        for (j = 0; j < cases[i].n; ++j) {
            TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                                  snake_env_observe(&env, cases[i].peg[j][0], cases[i].peg[j][1],
                                                    cases[i].peg[j][2]));
        }
        o = -1;
        TEST_ASSERT_EQUAL_INT(cases[i].st, snake_env_choose(&env, &L, 0.0f, &P, &o));
        TEST_ASSERT_EQUAL_INT(cases[i].obst, o);
        if (cases[i].st == SNAKE_OK) { /* the apex beside its peg, at the clearance */
            const float *pg = cases[i].peg[o];
            TEST_ASSERT_FLOAT_WITHIN(1e-5f, pg[0], P.x);
            TEST_ASSERT_FLOAT_WITHIN(1e-5f, pg[2] + ecfg.r_link - ecfg.press, fabsf(P.y - pg[1]));
        }
    }
}

/* snake_env_choose's refusals: NULL arguments, a non-finite frame angle or
 * last SCP; the outputs untouched. */
static void test_choose_refuses_each_argument(void)
{
    snake_scp_t L = mk_scp(0.0f, 0.0f, 0.0f, 0.0f), bad = mk_scp(NAN, 0.0f, 0.0f, 0.0f);
    snake_vec2_t P = fw_v2_test(7.0f, 7.0f);
    int16_t o = 77;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.5f, 0.15f, 0.05f));
    memcpy(&env_copy, &env, sizeof env);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_choose(NULL, &L, 0.0f, &P, &o));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_choose(&env, NULL, 0.0f, &P, &o));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_choose(&env, &L, 0.0f, NULL, &o));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_choose(&env, &L, 0.0f, &P, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_choose(&env, &L, NAN, &P, &o));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_env_choose(&env, &bad, 0.0f, &P, &o));
    TEST_ASSERT_EQUAL_FLOAT(7.0f, P.x);
    TEST_ASSERT_EQUAL_FLOAT(7.0f, P.y);
    TEST_ASSERT_EQUAL_INT(77, o);
    TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
}

/* A seen obstacle replaces a felt one at the same place (its centre and
 * radius are measured, a contact's are assumed); a contact at a seen one
 * leaves it; a scan does not register against felt entries. */
static void test_seen_obstacle_replaces_a_felt_one(void)
{
    snake_env_obst_t seen;
    snake_vec2_t g, h, f, q;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 3u, 0.0f, 1.0f));
    g = fw_v2_test(env.map.obst[0].c.x + env.mg.curve.origin.x,
                   env.map.obst[0].c.y + env.mg.curve.origin.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, g.x + 0.01f, g.y, 0.08f));
    TEST_ASSERT_EQUAL_INT(1, env.map.n);
    TEST_ASSERT_EQUAL_INT(0, env.map.obst[0].from_contact);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.08f, env.map.obst[0].r);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, g.x + 0.01f, env.map.obst[0].c.x + env.mg.curve.origin.x);
    seen = env.map.obst[0];
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 3u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(1, env.map.n);
    TEST_ASSERT_EQUAL_MEMORY(&seen, &env.map.obst[0], sizeof seen);
    /* a felt peg on link 7, then a scan that sees it there */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 7u, 0.0f, -1.0f));
    TEST_ASSERT_EQUAL_INT(2, env.map.n);
    h = env.mg.vs.point[10];
    f = fw_v2_test(cosf(env.mg.vs.theta[9]), sinf(env.mg.vs.theta[9]));
    q = fw_v2_test(env.map.obst[1].c.x - h.x, env.map.obst[1].c.y - h.y);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(
        SNAKE_OK, snake_env_observe_rel(&env, q.x * f.x + q.y * f.y, q.y * f.x - q.x * f.y, 0.07f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    TEST_ASSERT_EQUAL_INT(2, env.map.n);
    TEST_ASSERT_EQUAL_INT(0, env.map.obst[1].from_contact); /* merged as a seen one ... */
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.07f, env.map.obst[1].r);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.scan.lead); /* ... without registering against it */
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.scan.shift_total);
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.5f, 0.1f, 0.05f));
    TEST_ASSERT_EQUAL_INT(1, env.map.n);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.9f, 0.1f, 0.05f));
    f1 = fw_v2_test(cosf(env.mg.vs.theta[9]), sinf(env.mg.vs.theta[9]));
    for (k = 0; k < 5; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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
                TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.3f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    for (k = 0; k < 10; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    env.mg.s_head = 1e-4f; /* the head parameter just past the start of the curve */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, 0.8f, 0.3f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.mg.s_head);
    TEST_ASSERT_TRUE(env.scan.shift_total > 0.0f && env.scan.shift_total < 1e-3f);
    TEST_ASSERT_TRUE(env.scan.lead > 0.0f); /* the rest of the lead stands */
}

/* The contact count saturates (a contact is still mapped); a link of no
 * length (a corrupted virtual snake) has no side to place a contact on. */
static void test_contact_count_saturates_and_a_degenerate_link_is_refused(void)
{
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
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

/* The tick and quiet-tick counters saturate instead of wrapping (a wrapped
 * quiet count would end a search or an escape). */
static void test_step_counters_saturate(void)
{
    start();
    env.tick.quiet_ticks = 0xFFFFFFFFu;
    env.tick.ticks = 0xFFFFFFFFu;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_UINT32(0xFFFFFFFFu, env.tick.quiet_ticks);
    TEST_ASSERT_EQUAL_UINT32(0xFFFFFFFFu, env.tick.ticks);
}

/* Feedback pushing every joint below -joint_limit is clamped there. */
static void test_contact_feedback_clamps_at_the_lower_limit(void)
{
    int i, clamped = 0;
    start();
    ecfg.fb_gain = 1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    for (i = 1; i <= 10; ++i)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_env_contact_force(&env, (uint16_t)i, 0.0f, 1.0f, 1e3f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    for (i = 0; i < 9; ++i) {
        const float want = env.mg.phi_ref[i] - 2.0f;
        TEST_ASSERT_FLOAT_WITHIN(1e-6f, want < -mcfg.joint_limit ? -mcfg.joint_limit : want,
                                 phi[i]);
        clamped += phi[i] == -mcfg.joint_limit;
    }
    TEST_ASSERT_TRUE(clamped > 0);
}

/* The caller recentres the curve along y alone: the map follows it (its
 * global positions stay). */
static void test_map_follows_a_recentring_along_y(void)
{
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.7f, 0.4f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_recentre(&env.mg.curve, 0.0f, 3.0f));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.mg.curve.origin.x);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 5.0f, 5.0f, 0.05f));
    TEST_ASSERT_EQUAL_INT(2, env.map.n);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.7f, env.map.obst[0].c.x + env.mg.curve.origin.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.4f, env.map.obst[0].c.y + env.mg.curve.origin.y);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 5.0f, env.map.obst[1].c.y + env.mg.curve.origin.y);
}

/* A full map on a corrupted curve (no SCPs): eviction takes the frame at the
 * stored origin along +x, so the furthest ahead goes. */
static void test_full_map_without_a_last_scp_evicts_along_x(void)
{
    int i;
    start();
    for (i = 0; i < SNAKE_ENV_MAP_CAPACITY; ++i)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_env_observe(&env, 0.2f * (float)(i + 1), 2.0f, 0.05f));
    env.mg.curve.count = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.1f, 2.0f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_ENV_MAP_CAPACITY, env.map.n);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.1f, env.map.obst[SNAKE_ENV_MAP_CAPACITY - 1].c.x);
}

/* Flank mode, absolute heading (psi = k_theta (theta_ref - theta_bar)). */
static void start_absolute(float k_theta)
{
    start_mode(1u);
    mcfg.dir_mode = SNAKE_DIR_ABSOLUTE;
    mcfg.k_theta = k_theta;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
}

/* Absolute heading mode (psi = k_theta (theta_ref - theta_bar)): the
 * planner's frame is the one snake_mg_step makes, so every apex placed from
 * the map lands on its target. */
static void test_absolute_heading_places_apexes_on_target(void)
{
    snake_scp_t last;
    int k, on_target = 0;
    start_absolute(0.2f);
    for (k = 0; k < 4000; ++k) {
        const uint32_t placed = env.place.placed;
        if (k % 50 == 0) see_lattice();
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.1f, phi, 9u));
        if (env.place.placed > placed) {
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&env.mg.curve, &last));
            TEST_ASSERT_FLOAT_WITHIN(1e-4f, env.place.target.x, last.p.x);
            TEST_ASSERT_FLOAT_WITHIN(1e-4f, env.place.target.y, last.p.y);
            on_target++;
        }
    }
    TEST_ASSERT_TRUE(on_target >= 3);
}

/* A crossing planned around a peg while the heading turns hard the other
 * way makes a segment the curve refuses (its tangents on one side of the
 * chord, in either frame): the plan is dropped in the same tick and the
 * gait's crossing that keeps the sides alternating goes in instead (after
 * a crossing to the right, to the left, or none yet). */
static void refused_plan_case(int8_t last_side)
{
    snake_scp_t L, n;
    snake_vec2_t P, f;
    float side, turn;
    uint16_t k, kb;
    int16_t o;
    int t;
    start_absolute(1.0f);
    for (t = 0; t < 300 || (env.mg.gait_next & 1u) != 0u; ++t)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    env.place.last_side = last_side;
    k = env.mg.gait_next;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&env.mg.curve, &L));
    side = last_side > 0 ? -1.0f : 1.0f; /* the crossing the alternation allows */
    turn = -side * 1.0f;                 /* the heading turns against it */
    f = fw_v2_test(cosf(turn), sinf(turn));
    TEST_ASSERT_EQUAL_INT(
        SNAKE_OK,
        snake_env_observe(&env, L.p.x + 0.35f * f.x - side * 0.2f * f.y + env.map.origin.x,
                          L.p.y + 0.35f * f.y + side * 0.2f * f.x + env.map.origin.y, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, turn, &P, &o));
    kb = (uint16_t)(last_side < 0 ? 0u : (last_side > 0 ? 2u : k));
    for (t = 0; t < 1000 && env.mg.gait_next == k; ++t) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, turn, phi, 9u));
        TEST_ASSERT_EQUAL_UINT32(env.mg.gait_next == k ? 0u : 1u, env.place.refused_plans);
    }
    TEST_ASSERT_EQUAL_UINT32(1u, env.place.refused_plans);
    TEST_ASSERT_EQUAL_INT(-1, env.place.target_obst);
    TEST_ASSERT_EQUAL_INT(0, env.place.have_target);
    TEST_ASSERT_EQUAL_INT(kb, env.place.fb_k);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&env.mg.curve, &n)); /* the gait's SCP */
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, L.p.x + cosf(L.psi) * gait.dx[kb] - sinf(L.psi) * gait.dy[kb],
                             n.p.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, L.p.y + sinf(L.psi) * gait.dx[kb] + cosf(L.psi) * gait.dy[kb],
                             n.p.y);
    for (t = 0; t < 9; ++t) TEST_ASSERT_TRUE(fabsf(phi[t]) <= mcfg.joint_limit);
}

static void test_refused_plan_falls_back_to_the_gait_in_the_same_tick(void)
{
    static const int8_t last_side[] = {-1, 0, 1};
    size_t i;
    for (i = 0; i < sizeof last_side; ++i) refused_plan_case(last_side[i]);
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
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, err[c], phi, 9u));
        TEST_ASSERT_EQUAL_FLOAT(1.0f, env.react.escape_w);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_serpenoid_init(&s, 0.5f, ecfg.escape_omega, ecfg.escape_delta,
                                                   off, mcfg.joint_limit));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, env.react.escape_t, 9u, phi2));
        for (i = 0; i < 9; ++i) TEST_ASSERT_FLOAT_WITHIN(1e-6f, phi2[i], phi[i]);
    }
}

/* snake_env_step refusing each argument in turn (a NULL, a non-finite or
 * non-positive dt, a non-finite heading, a joint count other than N - 1),
 * after contacts were reported and forces sensed: the exact status, the
 * references untouched and the generator as it was (the contacts and the
 * force still count for the next tick, the tick counters did not move). */
static void test_step_refusals_change_nothing(void)
{
    static const struct {
        float dt, tb, tr;
        uint16_t n;
        int st;
    } cases[] = {
        {NAN, 0.0f, 0.0f, 9u, SNAKE_E_NONFINITE},  {0.01f, INFINITY, 0.0f, 9u, SNAKE_E_NONFINITE},
        {0.01f, 0.0f, NAN, 9u, SNAKE_E_NONFINITE}, {0.0f, 0.0f, 0.0f, 9u, SNAKE_E_RANGE},
        {-0.01f, 0.0f, 0.0f, 9u, SNAKE_E_RANGE},   {0.01f, 0.0f, 0.0f, 5u, SNAKE_E_RANGE},
        {0.01f, 0.0f, 0.0f, 10u, SNAKE_E_RANGE},
    };
    float out[SNAKE_MAX_JOINTS];
    size_t i;
    int k;
    start();
    for (k = 0; k < 20; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 4.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.9f, 0.1f, 0.05f));
    memcpy(&env_copy, &env, sizeof env);
    memset(out, 0x3C, sizeof out);
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        TEST_ASSERT_EQUAL_INT(cases[i].st, snake_env_step(&env, cases[i].dt, cases[i].tb,
                                                          cases[i].tr, out, cases[i].n));
        TEST_ASSERT_EACH_EQUAL_HEX8(0x3C, out, sizeof out);
        TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_step(NULL, 0.01f, 0.0f, 0.0f, out, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, 9u));
    TEST_ASSERT_EACH_EQUAL_HEX8(0x3C, out, sizeof out);
    TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
}

/* A tick that snake_mg_step itself refuses (a head advance too long for the
 * ring: SNAKE_E_RANGE) after contacts and forces: nothing changes either,
 * not the contact count, the quiet ticks, the force low-pass nor the tick
 * count (found by fuzz_envmap: corpus/envmap/crash-step-too-long-for-the-ring). */
static void test_step_refused_by_the_generator_changes_nothing(void)
{
    static const float dts[] = {1e6f, 1e30f};
    float out[SNAKE_MAX_JOINTS];
    size_t i;
    int k;
    start();
    for (k = 0; k < 20; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 4.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.9f, 0.1f, 0.05f));
    memcpy(&env_copy, &env, sizeof env);
    memset(out, 0x3C, sizeof out);
    for (i = 0; i < sizeof dts / sizeof dts[0]; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_step(&env, dts[i], 0.0f, 0.0f, out, 9u));
        TEST_ASSERT_EACH_EQUAL_HEX8(0x3C, out, sizeof out);
        TEST_ASSERT_EQUAL_MEMORY(&env_copy, &env, sizeof env);
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, out, 9u));
    TEST_ASSERT_EQUAL_UINT16(1u, env.tick.support_last);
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
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, FLT_MAX));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 4u, 0.0f, 1.0f, FLT_MAX));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_TRUE(isfinite(env.tick.force_lp) && env.tick.force_lp > 0.0f);
    for (k = 0; k < 20; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_TRUE(isfinite(env.tick.force_lp) && env.tick.force_lp > 0.0f);
}

/* Two observations at the far end of float's range, one merged into the
 * other: the merged centre stays finite (was 0.5 (a + b) = inf; found by
 * fuzz_envmap, corpus/envmap/crash-merge-overflows). */
static void test_merge_at_flt_max_stays_finite(void)
{
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, FLT_MAX, -FLT_MAX, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, FLT_MAX, -FLT_MAX, 0.05f));
    TEST_ASSERT_EQUAL_UINT16(1u, env.map.n);
    TEST_ASSERT_TRUE(isfinite(env.map.obst[0].c.x) && isfinite(env.map.obst[0].c.y));
    TEST_ASSERT_EQUAL_FLOAT(FLT_MAX, env.map.obst[0].c.x);
}

/* A corrupted generator (a curve of no SCPs): nothing to plan from, and
 * snake_mg_step refuses it; the gait entries are the base gait's again and
 * the references untouched. */
static void test_step_on_a_curve_without_scps_is_refused(void)
{
    float out[SNAKE_MAX_JOINTS];
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    env.mg.curve.count = 0u;
    memset(out, 0x3C, sizeof out);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_step(&env, 0.01f, 0.0f, 0.0f, out, 9u));
    TEST_ASSERT_EACH_EQUAL_HEX8(0x3C, out, sizeof out);
    TEST_ASSERT_EQUAL_MEMORY(&env.base, &env.mg.gait, sizeof env.base);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_apex_beside_peg_at_clearance);
    RUN_TEST(test_flank_crossing_passes_peg_at_clearance);
    RUN_TEST(test_sides_alternate);
    RUN_TEST(test_window_and_heading);
    RUN_TEST(test_gap_blocked);
    RUN_TEST(test_map_merge_capacity);
    RUN_TEST(test_contact_placed_through_virtual_snake);
    RUN_TEST(test_empty_map_is_the_plain_gait);
    RUN_TEST(test_contact_feedback_bends_the_joints_at_the_link);
    RUN_TEST(test_search_widens_the_gait_without_contacts);
    RUN_TEST(test_escape_fades_to_the_headward_serpenoid);
    RUN_TEST(test_escape_when_contacts_are_weak);
    RUN_TEST(test_field_run_places_apexes_within_limits);
    RUN_TEST(test_map_follows_recentring);
    RUN_TEST(test_scan_placed_through_virtual_head);
    RUN_TEST(test_registration_moves_the_head_back);
    RUN_TEST(test_errors_change_nothing);
    RUN_TEST(test_init_refuses_each_field_and_keeps_the_generator);
    RUN_TEST(test_config_default_refuses_each_link_length);
    RUN_TEST(test_observers_refuse_each_argument_and_change_nothing);
    RUN_TEST(test_choose_cases);
    RUN_TEST(test_choose_refuses_each_argument);
    RUN_TEST(test_seen_obstacle_replaces_a_felt_one);
    RUN_TEST(test_scan_frame_direct_observation_and_capacity);
    RUN_TEST(test_registration_needs_support_and_a_lead);
    RUN_TEST(test_registration_stops_at_the_curve_start);
    RUN_TEST(test_contact_count_saturates_and_a_degenerate_link_is_refused);
    RUN_TEST(test_step_counters_saturate);
    RUN_TEST(test_contact_feedback_clamps_at_the_lower_limit);
    RUN_TEST(test_map_follows_a_recentring_along_y);
    RUN_TEST(test_full_map_without_a_last_scp_evicts_along_x);
    RUN_TEST(test_absolute_heading_places_apexes_on_target);
    RUN_TEST(test_refused_plan_falls_back_to_the_gait_in_the_same_tick);
    RUN_TEST(test_escape_offset_is_clamped_on_both_sides);
    RUN_TEST(test_step_refusals_change_nothing);
    RUN_TEST(test_step_refused_by_the_generator_changes_nothing);
    RUN_TEST(test_overflowing_force_sum_stays_finite);
    RUN_TEST(test_merge_at_flt_max_stays_finite);
    RUN_TEST(test_step_on_a_curve_without_scps_is_refused);
    return UNITY_END();
}
