/* The environment-adaptive motion generator (snake/envmap.h): placement
 * geometry (clearance, sides, windows, blocked gaps), the map (merge,
 * capacity, contacts placed through the virtual snake, recentring), the
 * fall-back to the plain gait, the contact feedback, the search and the
 * escape, and the error paths. */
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
    env.last_side = 1;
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
    env.last_side = -1;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_env_choose(&env, &L, 0.0f, &P, &o));
    env.last_side = 1;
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
    env.last_side = 1; /* the next crossing turns right: the apex below the peg */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, 0.0f, &P, &o));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.6f, P.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, -0.1f - clearance(), P.y);
    /* a second peg 4 cm off the middle of the path: closer than r + r_link
     * (8 cm), the body cannot pass between: refused */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.28f, -0.045f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_env_choose(&env, &L, 0.0f, &P, &o));
    /* 9 cm off: passable */
    env.map[1].c.y = -0.079f + 0.09f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, 0.0f, &P, &o));
    TEST_ASSERT_EQUAL_INT(0, o);
}

static void test_map_merge_capacity(void)
{
    int i;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 1.0f, 1.0f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 1.01f, 1.0f, 0.06f));
    TEST_ASSERT_EQUAL_INT(1, env.n_map);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.005f, env.map[0].c.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.06f, env.map[0].r);
    for (i = 0; i < 3 * SNAKE_ENV_MAP_CAPACITY; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.2f * (float)i, 2.0f, 0.05f));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_ENV_MAP_CAPACITY, env.n_map);
    /* nothing is behind the newest SCP (at the origin): the nearest ahead were kept */
    for (i = 0; i < SNAKE_ENV_MAP_CAPACITY; ++i)
        TEST_ASSERT_TRUE(env.map[i].c.x <= 0.2f * (float)SNAKE_ENV_MAP_CAPACITY + 1e-3f);
    /* one behind is dropped first */
    env.map[5].c.x = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.1f, 3.0f, 0.05f));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.1f, env.map[5].c.x);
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
    TEST_ASSERT_EQUAL_INT(1, env.n_map);
    TEST_ASSERT_EQUAL_INT(1, env.map[0].from_contact);
    a = vs->point[2];
    b = vs->point[3];
    t = fw_v2_test(b.x - a.x, b.y - a.y);
    len = sqrtf(t.x * t.x + t.y * t.y);
    mid =
        fw_v2_test(0.5f * (a.x + b.x) + 0.05f * t.x / len, 0.5f * (a.y + b.y) + 0.05f * t.y / len);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, ecfg.r_link + ecfg.r_assumed, dist2f(env.map[0].c, mid));
    /* on the left of the link: cross(t, c - mid) > 0 */
    TEST_ASSERT_TRUE(t.x * (env.map[0].c.y - mid.y) - t.y * (env.map[0].c.x - mid.x) > 0.0f);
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
    TEST_ASSERT_EQUAL_UINT32(0u, env.placed);
    TEST_ASSERT_TRUE(env.fallbacks >= 3u);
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
    for (i = 0; i < SNAKE_MAX_LINKS; ++i) env.fb_lp[i] = 0.0f;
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
    TEST_ASSERT_EQUAL_UINT32(500u, env.quiet_ticks);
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
    TEST_ASSERT_EQUAL_UINT32(0u, env.placed);
    TEST_ASSERT_TRUE(env.fallbacks >= 3u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 5u, 0.0f, 1.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    TEST_ASSERT_EQUAL_UINT32(0u, env.quiet_ticks);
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
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, k < 50 ? 0.02f * (float)(k + 1) : 1.0f, env.escape_w);
        for (i = 0; i < 9; ++i) {
            const float w = env.escape_w;
            TEST_ASSERT_FLOAT_WITHIN(1e-5f, (1.0f - w) * env.mg.phi_ref[i] + w * env.escape_ref[i],
                                     phi[i]);
            TEST_ASSERT_TRUE(fabsf(phi[i]) <= mcfg.joint_limit);
        }
    }
    /* all escape now: the serpenoid with offset -k (theta_ref - theta_bar) */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_set_offset(&s, -0.5f * 0.4f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_serpenoid_refs(&s, env.escape_t, 9u, phi2));
    for (i = 0; i < 9; ++i) TEST_ASSERT_FLOAT_WITHIN(1e-6f, phi2[i], phi[i]);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 5u, 0.0f, 1.0f));
    for (k = 0; k < 50; ++k) { /* a contact: back to the curve over 50 ticks */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
        if (k < 49) TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact(&env, 5u, 0.0f, 1.0f));
    }
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.escape_w);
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
        TEST_ASSERT_EQUAL_FLOAT(0.0f, env.escape_w);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 1.0f));
    }
    for (k = 0; k < 100; ++k) { /* strong contacts: no escape */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 30.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    }
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.escape_w);
    TEST_ASSERT_FLOAT_WITHIN(0.5f, 30.0f, env.force_lp);
    for (k = 0; k < 100; ++k) { /* contacts every tick, but weak: escape */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 1.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    }
    TEST_ASSERT_EQUAL_UINT32(0u, env.quiet_ticks);
    TEST_ASSERT_TRUE(env.force_lp < 5.0f);
    TEST_ASSERT_EQUAL_FLOAT(1.0f, env.escape_w);
    for (k = 0; k < 100; ++k) { /* strong again: back to the curve */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_contact_force(&env, 3u, 0.0f, 1.0f, 30.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
    }
    TEST_ASSERT_EQUAL_FLOAT(0.0f, env.escape_w);
    ecfg.escape_tau = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
    ecfg.escape_tau = 1.0f;
    ecfg.escape_force = -1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_env_init(&env, &mcfg, &gait, &ecfg));
}

static void test_field_run_places_apexes_within_limits(void)
{
    int k, i, j;
    start_mode(1u);
    for (k = 0; k < 4000; ++k) {
        if (k % 50 == 0) { /* a range sensor: the lattice, seen again and again */
            for (i = 0; i < 16; ++i) {
                for (j = -3; j <= 3; ++j) {
                    TEST_ASSERT_EQUAL_INT(
                        SNAKE_OK, snake_env_observe(&env, 0.45f * (float)i + 0.2f * (float)(j & 1),
                                                    0.35f * (float)j, 0.05f));
                }
            }
        }
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, phi, 9u));
        for (i = 0; i < 9; ++i) {
            TEST_ASSERT_TRUE(isfinite(phi[i]));
            TEST_ASSERT_TRUE(fabsf(phi[i]) <= mcfg.joint_limit);
        }
    }
    TEST_ASSERT_TRUE(env.placed >= 3u);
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
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 30.0f, env.map[0].c.x + env.mg.curve.origin.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 5.0f, env.map[0].c.y + env.mg.curve.origin.y);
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
    TEST_ASSERT_EQUAL_INT(0, env.n_map); /* staged until the scan ends */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    TEST_ASSERT_EQUAL_INT(1, env.n_map);
    h = vs->point[10];
    f = fw_v2_test(cosf(vs->theta[9]), sinf(vs->theta[9]));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, h.x + 0.5f * f.x - 0.1f * f.y, env.map[0].c.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, h.y + 0.5f * f.y + 0.1f * f.x, env.map[0].c.y);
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
    TEST_ASSERT_FLOAT_WITHIN(0.02f, 4.0f * 10.0f * 0.0015f, env.shift_total);
    TEST_ASSERT_EQUAL_INT(1, env.n_map); /* the same peg each time */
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
    return UNITY_END();
}
