/* SPDX-License-Identifier: MIT */
/* A run of map inserts (envmap.h sections 1 and 2; env_internal.h's
 * env_evict_t): a scan's observations into a full map, which snake_env_scan_end
 * inserts as one run keeping the eviction order's keys, leave the map the
 * same observations inserted one by one (snake_env_observe_rel outside a
 * scan: each insert takes the order afresh) leave, bit for bit. */
#include <string.h>

#include "envmap_fixture.h"

static snake_env_t one_by_one;

/* The generator after a few ticks (a virtual snake), its map filled with
 * 32 seen entries on a grid in the head's frame, 0.3 m apart. */
static void full_map(void)
{
    uint16_t k;
    int i, j;
    start();
    for (k = 0; k < 20u; ++k) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_step(&env, 0.01f, 0.0f, 0.0f, NULL, phi, 9u));
    }
    for (i = 0; i < 8; ++i) {
        for (j = 0; j < 4; ++j) {
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(&env, -0.6f + 0.3f * (float)i,
                                                                  -0.45f + 0.3f * (float)j, 0.05f));
        }
    }
    TEST_ASSERT_EQUAL_UINT16(SNAKE_ENV_MAP_CAPACITY, env.map.n);
}

/* Observations between the grid's points (0.21 m from the nearest: no scan
 * match, no merge with the grid), each of the first three seen again 2 cm
 * off (a merge with an entry the run has just stored), and one far ahead. */
static const float obs[][2] = {
    {-0.45f, -0.3f}, {-0.15f, 0.0f}, {0.15f, 0.3f},  {-0.43f, -0.3f}, {0.45f, -0.3f},
    {0.75f, 0.0f},   {-0.13f, 0.0f}, {1.05f, 0.3f},  {1.35f, -0.3f},  {0.17f, 0.3f},
    {-0.45f, 0.3f},  {0.45f, 0.3f},  {1.05f, -0.3f}, {3.0f, 0.0f},    {-0.15f, -0.3f},
};
#define N_OBS (sizeof obs / sizeof obs[0])

static void observe_all(snake_env_t *e)
{
    size_t i;
    for (i = 0; i < N_OBS; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(e, obs[i][0], obs[i][1], 0.04f));
    }
}

static void test_a_scan_run_leaves_the_map_single_inserts_leave(void)
{
    snake_env_map_t before;
    uint16_t i, changed = 0u;
    full_map();
    memcpy(&one_by_one, &env, sizeof env);
    before = env.map;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(&env));
    observe_all(&env);
    TEST_ASSERT_EQUAL_UINT16(N_OBS, env.scan.n);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(&env));
    observe_all(&one_by_one); /* no scan: each into the map at once */
    TEST_ASSERT_EQUAL_UINT16(one_by_one.map.n, env.map.n);
    for (i = 0; i < env.map.n; ++i) {
        const snake_env_obst_t *p = &env.map.obst[i], *q = &one_by_one.map.obst[i];
        TEST_ASSERT_EQUAL_MEMORY(&q->c, &p->c, sizeof p->c);
        TEST_ASSERT_EQUAL_MEMORY(&q->r, &p->r, sizeof p->r);
        TEST_ASSERT_EQUAL_UINT8(q->from_contact, p->from_contact);
        if (memcmp(&p->c, &before.obst[i].c, sizeof p->c) != 0) changed++;
    }
    TEST_ASSERT_EQUAL_INT16(one_by_one.place.target_obst, env.place.target_obst);
    /* the run evicted and merged: most observations replaced an entry */
    TEST_ASSERT_TRUE(changed >= 8u);
    TEST_ASSERT_EQUAL_UINT16(SNAKE_ENV_MAP_CAPACITY, env.map.n);
}

/* One scan of observations A, B, C; the same in two scans, A and B, then C
 * alone. A (far ahead) and C (ahead, between the grid's points) are
 * unmatched; B is matched (10 cm behind a grid point) and moves its entry
 * between the two inserts, to the back of the eviction order (a stale key
 * there changes which entry C evicts): in one scan C's eviction reads the
 * run's keys, B's entry's kept up to date (env_map_run_moved); in two it
 * takes them afresh. */
static void scan(snake_env_t *e, const float (*o)[2], size_t n)
{
    size_t i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_begin(e));
    for (i = 0; i < n; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_observe_rel(e, o[i][0], o[i][1], 0.04f));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_scan_end(e));
}

static void test_an_entry_moved_within_a_run_keeps_its_key(void)
{
    static const float abc[][2] = {{3.0f, 0.0f}, {-0.7f, -0.45f}, {0.75f, 0.6f}};
    uint16_t i;
    full_map();
    memcpy(&one_by_one, &env, sizeof env);
    scan(&env, abc, 3u);
    scan(&one_by_one, abc, 2u);
    scan(&one_by_one, abc + 2, 1u);
    TEST_ASSERT_EQUAL_UINT16(one_by_one.map.n, env.map.n);
    for (i = 0; i < env.map.n; ++i) {
        TEST_ASSERT_EQUAL_MEMORY(&one_by_one.map.obst[i].c, &env.map.obst[i].c,
                                 sizeof(snake_vec2_t));
        TEST_ASSERT_EQUAL_MEMORY(&one_by_one.map.obst[i].r, &env.map.obst[i].r, sizeof(float));
    }
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_a_scan_run_leaves_the_map_single_inserts_leave);
    RUN_TEST(test_an_entry_moved_within_a_run_keeps_its_key);
    return UNITY_END();
}
