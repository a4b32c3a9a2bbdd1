/* SPDX-License-Identifier: MIT */
/* The environment-adaptive generator's SCP placement (snake/envmap.h
 * section 3): the geometry (apex and flank clearance, alternating sides,
 * windows, the heading, blocked gaps), snake_env_choose's cases and
 * refusals, the empty map giving the plain gait, field runs in relative and
 * absolute heading, and a refused plan falling back to the gait. */

#include <math.h>
#include <stddef.h>
#include <string.h>
#include "envmap_fixture.h"

static snake_env_t env_copy;
static snake_mg_t plain;
static float phi2[SNAKE_MAX_JOINTS];

static float clearance(void)
{
    return 0.05f + ecfg.r_link - ecfg.press;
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

/* Flank mode, absolute heading (psi = k_theta (theta_ref - theta_bar)). */
static void start_absolute(float k_theta)
{
    start_mode(1u);
    mcfg.dir_mode = SNAKE_DIR_ABSOLUTE;
    mcfg.k_theta = k_theta;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, turn, NULL, phi, 9u));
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

static void test_empty_map_is_the_plain_gait(void)
{
    int k, i;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&plain, &mcfg, &gait));
    for (k = 0; k < 3000; ++k) {
        const float tb = 0.1f * sinf(0.01f * (float)k);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, tb, 0.3f, NULL, phi, 9u));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&plain, 0.01f, tb, 0.3f, phi2, 9u));
        for (i = 0; i < 9; ++i) TEST_ASSERT_EQUAL_FLOAT(phi2[i], phi[i]);
    }
    TEST_ASSERT_EQUAL_UINT32(0u, env.place.placed);
    TEST_ASSERT_TRUE(env.place.fallbacks >= 3u);
}

static void test_field_run_places_apexes_within_limits(void)
{
    int k, i;
    start_mode(1u);
    for (k = 0; k < 4000; ++k) {
        if (k % 50 == 0) see_lattice(); /* a range sensor: seen again and again */
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
        for (i = 0; i < 9; ++i) {
            TEST_ASSERT_TRUE(isfinite(phi[i]));
            TEST_ASSERT_TRUE(fabsf(phi[i]) <= mcfg.joint_limit);
        }
    }
    TEST_ASSERT_TRUE(env.place.placed >= 3u);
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
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.1f, NULL, phi, 9u));
        if (env.place.placed > placed) {
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&env.mg.curve, &last));
            TEST_ASSERT_FLOAT_WITHIN(1e-4f, env.place.target.x, last.p.x);
            TEST_ASSERT_FLOAT_WITHIN(1e-4f, env.place.target.y, last.p.y);
            on_target++;
        }
    }
    TEST_ASSERT_TRUE(on_target >= 3);
}

static void test_refused_plan_falls_back_to_the_gait_in_the_same_tick(void)
{
    static const int8_t last_side[] = {-1, 0, 1};
    size_t i;
    for (i = 0; i < sizeof last_side; ++i) refused_plan_case(last_side[i]);
}

/* An apex due whose planned point the curve refuses (here the plan's apex
 * written behind the API 0.3 m behind the last SCP: SNAKE_E_SINGULAR): the
 * tick is taken with the gait's apex of the crossing turning the way the
 * last one did (after the gait's left crossing 0, last_side +1, its apex 1;
 * after its right crossing 2, last_side -1, apex 3), the refusal counted,
 * the plan dropped. */
static void refused_apex_case(uint16_t k)
{
    const int8_t last_side = (int8_t)(k == 1u ? 1 : -1);
    const uint8_t fb = (uint8_t)(k - 1u);
    snake_scp_t L, n;
    int t;
    start();
    for (t = 0; t < 300 || env.mg.gait_next != k; ++t)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_UINT32(0u, env.place.refused_plans);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&env.mg.curve, &L));
    for (t = 0; t < 1000 && env.mg.gait_next == k; ++t) {
        env.place.last_side = last_side;
        env.place.have_target = 1u;
        env.place.target_obst = -1;
        /* 0.3 m behind the last SCP along its frame: the segment would leave
         * it backwards (stored coordinates: no recentring this early) */
        env.place.target = fw_v2_test(L.p.x - 0.3f * cosf(L.psi), L.p.y - 0.3f * sinf(L.psi));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    }
    TEST_ASSERT_TRUE(env.mg.gait_next != k);
    TEST_ASSERT_EQUAL_UINT32(1u, env.place.refused_plans);
    TEST_ASSERT_EQUAL_INT(0, env.place.have_target);
    TEST_ASSERT_EQUAL_INT(fb, env.place.fb_k);
    TEST_ASSERT_EQUAL_INT(last_side, env.place.last_side);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&env.mg.curve, &n)); /* the gait's apex */
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, L.p.x + cosf(L.psi) * gait.dx[k] - sinf(L.psi) * gait.dy[k],
                             n.p.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, L.p.y + sinf(L.psi) * gait.dx[k] + cosf(L.psi) * gait.dy[k],
                             n.p.y);
    for (t = 0; t < 9; ++t) TEST_ASSERT_TRUE(fabsf(phi[t]) <= mcfg.joint_limit);
}

static void test_refused_apex_falls_back_to_the_gait_s_apex(void)
{
    refused_apex_case(1u);
    refused_apex_case(3u);
}

/* The paper's start: a one-SCP curve, so the head cannot be evaluated at
 * the first tick ("unsure": the crossing is planned as if it may be
 * appended): the peg ahead is chosen at once. */
static void test_first_tick_of_a_one_scp_curve_plans_the_crossing(void)
{
    snake_vec2_t P;
    int16_t o = -1;
    snake_scp_t L = mk_scp(0.0f, 0.0f, 0.0f, 0.0f);
    start();
    mcfg.start_mode = SNAKE_START_PAPER;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
    TEST_ASSERT_EQUAL_UINT16(1u, env.mg.curve.count);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe(&env, 0.5f, 0.15f, 0.05f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_choose(&env, &L, 0.0f, &P, &o));
    TEST_ASSERT_EQUAL_INT(0, o);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    TEST_ASSERT_EQUAL_INT(0, env.place.target_obst);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, P.x, env.place.target.x);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, P.y, env.place.target.y);
    mcfg.start_mode = SNAKE_START_LEAD_IN;
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_apex_beside_peg_at_clearance);
    RUN_TEST(test_flank_crossing_passes_peg_at_clearance);
    RUN_TEST(test_sides_alternate);
    RUN_TEST(test_window_and_heading);
    RUN_TEST(test_gap_blocked);
    RUN_TEST(test_empty_map_is_the_plain_gait);
    RUN_TEST(test_field_run_places_apexes_within_limits);
    RUN_TEST(test_choose_cases);
    RUN_TEST(test_choose_refuses_each_argument);
    RUN_TEST(test_absolute_heading_places_apexes_on_target);
    RUN_TEST(test_refused_plan_falls_back_to_the_gait_in_the_same_tick);
    RUN_TEST(test_refused_apex_falls_back_to_the_gait_s_apex);
    RUN_TEST(test_first_tick_of_a_one_scp_curve_plans_the_crossing);
    return UNITY_END();
}
