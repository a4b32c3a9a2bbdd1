/* SPDX-License-Identifier: MIT */
/* A tick of snake_mg_step / snake_mg3_step that appends more than one SCP is
 * all or nothing: when a later SCP of the tick would make a singular segment
 * the tick is refused (SNAKE_E_SINGULAR) and every byte of the generator is
 * as it was, the SCPs before it included.
 *
 * The gait is set in the generator's state, as the environment generator
 * does with its placed SCPs: two SCPs, straight ahead (L, 0), then (L, L)
 * with the same frame and alpha = 0, whose tangents are parallel but not
 * along the chord. From the start SCP (alpha 0) a tick of v_shape dt = 0.15 m
 * needs both, and no turn (theta_ref = theta_bar) leaves the refused turn's
 * retry the same segment. A shorter tick, which needs only the first, goes
 * on; so does the generator after the refusal, with the next tick short. */
#include <math.h>
#include <string.h>
#include "fw_test_util.h"
#include "snake/curve.h"
#include "snake/gait.h"
#include "snake/geom.h"
#include "snake/motion.h"
#include "snake/motion3d.h"

void setUp(void)
{
}
void tearDown(void)
{
}

#define N 5u
#define L 0.1f

static snake_mg_t mg, before;
static snake_mg3_t mg3, before3;
static float phi[SNAKE_MAX_JOINTS], phi_before[SNAKE_MAX_JOINTS];
static float pitch[SNAKE_MAX_JOINTS], pitch_before[SNAKE_MAX_JOINTS];

static void cfg_gait(snake_mg_config_t *cfg, snake_gait_t *gait)
{
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(cfg, N, L));
    cfg->start_mode = SNAKE_START_PAPER; /* written for the paper's start */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(gait, L));
}

static void start_planar(void)
{
    snake_mg_config_t cfg;
    snake_gait_t gait;
    cfg_gait(&cfg, &gait);
    memset(&mg, 0, sizeof mg); /* padding compares equal in memcmp */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&mg, &cfg, &gait));
    mg.gait.n = 2u;
    mg.gait.dx[0] = L;
    mg.gait.dy[0] = 0.0f;
    mg.gait.alpha[0] = 0.0f;
    mg.gait.dx[1] = L;
    mg.gait.dy[1] = L;
    mg.gait.alpha[1] = 0.0f;
}

static void start_3d(void)
{
    snake_mg_config_t cfg;
    snake_gait_t gait;
    snake_gait3_t g3;
    cfg_gait(&cfg, &gait);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_from_planar(&g3, &gait));
    memset(&mg3, 0, sizeof mg3);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg3_init(&mg3, &cfg, &g3));
    memset(&mg3.gait, 0, sizeof mg3.gait);
    mg3.gait.n = 2u;
    mg3.gait.dx[0] = L;
    mg3.gait.dx[1] = L;
    mg3.gait.dy[1] = L;
}

static void test_planar_second_append_singular_changes_nothing(void)
{
    start_planar();
    memcpy(&before, &mg, sizeof mg);
    memcpy(phi_before, phi, sizeof phi);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_mg_step(&mg, 1.0f, 0.0f, 0.0f, phi, N - 1u));
    TEST_ASSERT_EQUAL_UINT32(before.scps_appended, mg.scps_appended);
    TEST_ASSERT_EQUAL_UINT16(before.curve.count, mg.curve.count);
    TEST_ASSERT_EQUAL_INT(0, memcmp(&before, &mg, sizeof mg));
    TEST_ASSERT_EQUAL_INT(0, memcmp(phi_before, phi, sizeof phi));
}

static void test_planar_first_append_alone_goes_on(void)
{
    start_planar();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR, snake_mg_step(&mg, 1.0f, 0.0f, 0.0f, phi, N - 1u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&mg, 0.5f, 0.0f, 0.0f, phi, N - 1u));
    TEST_ASSERT_EQUAL_UINT32(1u, mg.scps_appended);
    TEST_ASSERT_EQUAL_UINT16(2u, mg.curve.count);
}

static void test_3d_second_append_singular_changes_nothing(void)
{
    start_3d();
    memcpy(&before3, &mg3, sizeof mg3);
    memcpy(phi_before, phi, sizeof phi);
    memcpy(pitch_before, pitch, sizeof pitch);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR,
                          snake_mg3_step(&mg3, 1.0f, 0.0f, 0.0f, phi, pitch, N - 1u));
    TEST_ASSERT_EQUAL_UINT32(before3.scps_appended, mg3.scps_appended);
    TEST_ASSERT_EQUAL_INT(0, memcmp(&before3, &mg3, sizeof mg3));
    TEST_ASSERT_EQUAL_INT(0, memcmp(phi_before, phi, sizeof phi));
    TEST_ASSERT_EQUAL_INT(0, memcmp(pitch_before, pitch, sizeof pitch));
}

static void test_3d_first_append_alone_goes_on(void)
{
    start_3d();
    TEST_ASSERT_EQUAL_INT(SNAKE_E_SINGULAR,
                          snake_mg3_step(&mg3, 1.0f, 0.0f, 0.0f, phi, pitch, N - 1u));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg3_step(&mg3, 0.5f, 0.0f, 0.0f, phi, pitch, N - 1u));
    TEST_ASSERT_EQUAL_UINT32(1u, mg3.scps_appended);
}

/* A tick that fills the ring and trims on the way: the state behind the API
 * (the tail moved up to the head, as a body within the newest segment would
 * lie) leaves SCPs the trim can drop once the ring is full; the start 20 m
 * out makes that trim recentre. Some long tick then fits only with the trim:
 * the dry run's shifted numbering and coordinates must give the walk on mg
 * the same SCPs (it appends them all, or the tick is refused whole). */
static void test_planar_tick_that_trims_on_the_way(void)
{
    const uint16_t n = 20u; /* a 2-m body over about 11 segments */
    snake_mg_config_t cfg;
    snake_gait_t gait;
    float dt;
    int trimmed = 0;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&cfg, n, L));
    cfg.start_mode = SNAKE_START_PAPER;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&gait, L));
    cfg.start.p.x = 20.3f;
    for (dt = 40.0f; dt < 90.0f && !trimmed; dt += 1.0f) {
        uint32_t dropped, made;
        snake_status_t st;
        uint16_t k;
        memset(&mg, 0, sizeof mg);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&mg, &cfg, &gait));
        for (k = 0; k < 400u; ++k)
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&mg, 0.05f, 0.0f, 0.0f, phi, n - 1u));
        for (k = 0; k <= mg.vs.n_links; ++k) {
            mg.vs.s[k] = mg.s_head;
            mg.vs.inside[k] = 1u;
            mg.vs.point[k] = mg.vs.point[mg.vs.n_links];
        }
        memcpy(&before, &mg, sizeof mg);
        dropped = mg.curve.dropped_total;
        made = mg.scps_appended;
        st = snake_mg_step(&mg, dt, 0.0f, 0.0f, phi, n - 1u);
        if (st != SNAKE_OK) {
            TEST_ASSERT_EQUAL_INT(0, memcmp(&before, &mg, sizeof mg));
            continue;
        }
        TEST_ASSERT_TRUE(mg.curve.count <= SNAKE_CURVE_CAPACITY);
        TEST_ASSERT_TRUE(mg.scps_appended > made);
        trimmed = mg.scps_appended - made > (uint32_t)(SNAKE_CURVE_CAPACITY - before.curve.count) &&
                  mg.curve.dropped_total > dropped;
        if (trimmed) {
            TEST_ASSERT_TRUE(mg.curve.origin.x != before.curve.origin.x);
        }
    }
    TEST_ASSERT_TRUE(trimmed);
}

/* The same for the 3-D generator. */
static void test_3d_tick_that_trims_on_the_way(void)
{
    const uint16_t n = 20u;
    snake_mg_config_t cfg;
    snake_gait_t gait;
    snake_gait3_t g3;
    float dt;
    int trimmed = 0;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&cfg, n, L));
    cfg.start_mode = SNAKE_START_PAPER;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&gait, L));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_from_planar(&g3, &gait));
    cfg.start.p.x = 20.3f;
    for (dt = 40.0f; dt < 90.0f && !trimmed; dt += 1.0f) {
        uint32_t dropped, made;
        snake_status_t st;
        uint16_t k;
        memset(&mg3, 0, sizeof mg3);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg3_init(&mg3, &cfg, &g3));
        for (k = 0; k < 400u; ++k) {
            TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                                  snake_mg3_step(&mg3, 0.05f, 0.0f, 0.0f, phi, pitch, n - 1u));
        }
        for (k = 0; k <= mg3.vs.n_links; ++k) {
            mg3.vs.s[k] = mg3.s_head;
            mg3.vs.inside[k] = 1u;
            mg3.vs.point[k] = mg3.vs.point[mg3.vs.n_links];
        }
        memcpy(&before3, &mg3, sizeof mg3);
        dropped = mg3.curve.dropped_total;
        made = mg3.scps_appended;
        st = snake_mg3_step(&mg3, dt, 0.0f, 0.0f, phi, pitch, n - 1u);
        if (st != SNAKE_OK) {
            TEST_ASSERT_EQUAL_INT(0, memcmp(&before3, &mg3, sizeof mg3));
            continue;
        }
        TEST_ASSERT_TRUE(mg3.curve.count <= SNAKE_CURVE_CAPACITY);
        trimmed =
            mg3.scps_appended - made > (uint32_t)(SNAKE_CURVE_CAPACITY - before3.curve.count) &&
            mg3.curve.dropped_total > dropped;
    }
    TEST_ASSERT_TRUE(trimmed);
}

/* A one-SCP tick on a full ring: the ring filled straight ahead behind the
 * API, the head just short of its end and the tail (moved, as above) 25
 * segments behind it, so the dry run trims before its one SCP and the tick
 * commits the drop and the SCP. From the origin nothing is recentred; from
 * start_x = 7.95 m with the tail's points moved up to the head's (8 m out or
 * more) the trim recentres, the dry run's SCP with it. */
static void one_append_on_a_full_ring(float start_x, int recentre)
{
    const uint16_t n = 20u;
    snake_mg_config_t cfg;
    snake_gait_t gait;
    snake_scp_t last, next;
    uint32_t dropped, made;
    uint16_t k;
    float s_tail;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&cfg, n, L));
    cfg.start_mode = SNAKE_START_PAPER;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&gait, L));
    cfg.start.p.x = start_x;
    memset(&mg, 0, sizeof mg);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_init(&mg, &cfg, &gait));
    for (k = 0; k < 80u; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&mg, 0.05f, 0.0f, 0.0f, phi, n - 1u));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, mg.curve.origin.x); /* no recentring so far */
    while (mg.curve.count < SNAKE_CURVE_CAPACITY) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_last(&mg.curve, &last));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_scp_place(&last, L, 0.0f, last.psi, 0.0f, &next));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(&mg.curve, &next));
    }
    mg.s_head = snake_curve_s_max(&mg.curve) - 0.001f;
    s_tail = mg.s_head - 25.0f;
    for (k = 0; k <= mg.vs.n_links; ++k) {
        mg.vs.s[k] = s_tail;
        mg.vs.inside[k] = 1u;
        if (recentre) mg.vs.point[k] = mg.vs.point[mg.vs.n_links];
    }
    TEST_ASSERT_EQUAL_INT(recentre, fabsf(mg.vs.point[0].x) >= 8.0f);
    memcpy(&before, &mg, sizeof mg);
    dropped = mg.curve.dropped_total;
    made = mg.scps_appended;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_step(&mg, 0.05f, 0.0f, 0.0f, phi, n - 1u));
    TEST_ASSERT_EQUAL_UINT32(made + 1u, mg.scps_appended);
    TEST_ASSERT_TRUE(mg.curve.dropped_total >= dropped + (uint32_t)s_tail);
    TEST_ASSERT_TRUE(mg.curve.count < SNAKE_CURVE_CAPACITY);
    TEST_ASSERT_EQUAL_INT(recentre, mg.curve.origin.x != before.curve.origin.x);
    TEST_ASSERT_EQUAL_FLOAT(before.curve.origin.y, mg.curve.origin.y);
}

static void test_planar_one_append_tick_on_a_full_ring(void)
{
    one_append_on_a_full_ring(0.0f, 0);
}

static void test_planar_one_append_tick_on_a_full_ring_recentres(void)
{
    one_append_on_a_full_ring(7.95f, 1);
}

/* The same for the 3-D generator (its dry-run trim, the commit of that
 * drop, the trim's recentring of the dry run's SCP): yaw and pitch as the
 * planar run would give them. */
static void one_append_on_a_full_ring_3d(float start_x, int recentre)
{
    const uint16_t n = 20u;
    snake_mg_config_t cfg;
    snake_gait_t gait;
    snake_gait3_t g3;
    snake_scp3_t last, next;
    uint32_t dropped, made;
    uint16_t k;
    float s_tail;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&cfg, n, L));
    cfg.start_mode = SNAKE_START_PAPER;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&gait, L));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait3_from_planar(&g3, &gait));
    cfg.start.p.x = start_x;
    memset(&mg3, 0, sizeof mg3);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg3_init(&mg3, &cfg, &g3));
    for (k = 0; k < 80u; ++k)
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_mg3_step(&mg3, 0.05f, 0.0f, 0.0f, phi, pitch, n - 1u));
    TEST_ASSERT_EQUAL_FLOAT(0.0f, mg3.curve.origin.x); /* no recentring so far */
    while (mg3.curve.count < SNAKE_CURVE_CAPACITY) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_last(&mg3.curve, &last));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_scp3_place(&last, L, 0.0f, 0.0f, last.psi, 0.0f, 0.0f, &next));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_append(&mg3.curve, &next));
    }
    mg3.s_head = snake_curve3_s_max(&mg3.curve) - 0.001f;
    s_tail = mg3.s_head - 25.0f;
    for (k = 0; k <= mg3.vs.n_links; ++k) {
        mg3.vs.s[k] = s_tail;
        mg3.vs.inside[k] = 1u;
        if (recentre) mg3.vs.point[k] = mg3.vs.point[mg3.vs.n_links];
    }
    TEST_ASSERT_EQUAL_INT(recentre, fabsf(mg3.vs.point[0].x) >= 8.0f);
    memcpy(&before3, &mg3, sizeof mg3);
    dropped = mg3.curve.dropped_total;
    made = mg3.scps_appended;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg3_step(&mg3, 0.05f, 0.0f, 0.0f, phi, pitch, n - 1u));
    TEST_ASSERT_EQUAL_UINT32(made + 1u, mg3.scps_appended);
    TEST_ASSERT_TRUE(mg3.curve.dropped_total >= dropped + (uint32_t)s_tail);
    TEST_ASSERT_TRUE(mg3.curve.count < SNAKE_CURVE_CAPACITY);
    TEST_ASSERT_EQUAL_INT(recentre, mg3.curve.origin.x != before3.curve.origin.x);
    TEST_ASSERT_EQUAL_FLOAT(before3.curve.origin.y, mg3.curve.origin.y);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, mg3.curve.origin.z);
    for (k = 0; k + 1u < n; ++k) {
        TEST_ASSERT_TRUE(isfinite(phi[k]) && isfinite(pitch[k]));
        TEST_ASSERT_EQUAL_FLOAT(0.0f, pitch[k]); /* a planar gait: no pitch */
    }
}

static void test_3d_one_append_tick_on_a_full_ring(void)
{
    one_append_on_a_full_ring_3d(0.0f, 0);
}

static void test_3d_one_append_tick_on_a_full_ring_recentres(void)
{
    one_append_on_a_full_ring_3d(7.95f, 1);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_planar_second_append_singular_changes_nothing);
    RUN_TEST(test_planar_first_append_alone_goes_on);
    RUN_TEST(test_3d_second_append_singular_changes_nothing);
    RUN_TEST(test_3d_first_append_alone_goes_on);
    RUN_TEST(test_planar_tick_that_trims_on_the_way);
    RUN_TEST(test_planar_one_append_tick_on_a_full_ring);
    RUN_TEST(test_planar_one_append_tick_on_a_full_ring_recentres);
    RUN_TEST(test_3d_tick_that_trims_on_the_way);
    RUN_TEST(test_3d_one_append_tick_on_a_full_ring);
    RUN_TEST(test_3d_one_append_tick_on_a_full_ring_recentres);
    return UNITY_END();
}
