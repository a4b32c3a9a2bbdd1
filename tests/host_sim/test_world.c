/* SPDX-License-Identifier: MIT
 * test_world.c - Unity tests of the obstacle world (host_sim/model/world.h):
 * the bounds snake_world_init takes, the grid query at any cell size, and a
 * contact law that does not depend on how an obstacle is written (a
 * zero-length wall is a peg).
 */
#include "unity.h"

#include "world.h"

#include <math.h>
#include <string.h>

#define N     6
#define CELLS 64

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_model_params_t params(void)
{
    snake_model_params_t p;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_params_default(&p, N));
    return p;
}

static snake_status_t world(snake_world_t *w, const snake_peg_t *pegs, int np,
                            const snake_wall_t *walls, int nw, double cell, int *cells, int *items)
{
    snake_contact_params_t cp;
    (void)snake_contact_params_default(&cp);
    return snake_world_init(w, &cp, pegs, np, walls, nw, cell, cells, CELLS, items);
}

static void refused(const snake_peg_t *pegs, int np, const snake_wall_t *walls, int nw)
{
    snake_world_t w, keep;
    int cells[CELLS], items[4];
    memset(&w, 0x5a, sizeof w);
    keep = w;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, world(&w, pegs, np, walls, nw, 0.26, cells, items));
    TEST_ASSERT_EQUAL_MEMORY(&keep, &w, sizeof w);
}

static void test_world_bounds(void)
{
    const double M = SNAKE_WORLD_MAX_COORD, R = SNAKE_WORLD_MAX_RADIUS;
    const snake_peg_t huge_r = {0.0, 0.0, 1e9}, far_x = {1.5 * M, 0.0, 0.05};
    const snake_peg_t far_y = {0.0, -1.5 * M, 0.05}, fat = {0.0, 0.0, 1.5 * R};
    const snake_peg_t edge[2] = {{M, -M, R}, {-M, M, 0.0}};
    const snake_wall_t long_wall = {-1e200, 1.0, 1e200, 1.0, 0.0};
    const snake_wall_t thick = {-1.0, 1.0, 1.0, 1.0, 1.5 * R};
    const snake_wall_t edge_wall = {-M, M, M, -M, R};
    snake_world_t w;
    int cells[CELLS], items[4];
    refused(&huge_r, 1, NULL, 0);
    refused(&far_x, 1, NULL, 0);
    refused(&far_y, 1, NULL, 0);
    refused(&fat, 1, NULL, 0);
    refused(NULL, 0, &long_wall, 1);
    refused(NULL, 0, &thick, 1);
    /* the bounds themselves are taken (a cell as large as the field) */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, world(&w, edge, 2, &edge_wall, 1, 4.0 * M, cells, items));
}

/* The contact forces of a one-obstacle world on the straight robot at rest
 * at the origin (link k along +x, centre (2 k - N + 1) l). */
static void forces(const snake_peg_t *peg, const snake_wall_t *wall, double cell, double *fx,
                   double *fy, double *tau, snake_link_contact_t *out)
{
    snake_model_params_t p = params();
    snake_world_t w;
    double x[SNAKE_SIM_STATE_LEN(N)];
    int cells[CELLS], items[4];
    memset(x, 0, sizeof x);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          world(&w, peg, peg ? 1 : 0, wall, wall ? 1 : 0, cell, cells, items));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_contact_forces(&p, &w, x, fx, fy, tau));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_contacts(&p, &w, x, out, NULL, NULL));
}

static void test_zero_length_wall_is_a_peg(void)
{
    const snake_model_params_t p = params();
    int i, k, touched = 0;
    for (i = 0; i <= 24; i++) { /* along the body, over joints and link middles */
        const double qx = -N * p.l + i * (N * p.l / 12.0), qy = -0.06;
        const snake_peg_t peg = {qx, qy, 0.05};
        const snake_wall_t wall = {qx, qy, qx, qy, 0.05};
        double fx[N], fy[N], tau[N], gx[N], gy[N], gt[N];
        snake_link_contact_t a[N], b[N];
        forces(&peg, NULL, 0.26, fx, fy, tau, a);
        forces(NULL, &wall, 0.26, gx, gy, gt, b);
        TEST_ASSERT_EQUAL_MEMORY(fx, gx, sizeof fx); /* the same bits */
        TEST_ASSERT_EQUAL_MEMORY(fy, gy, sizeof fy);
        TEST_ASSERT_EQUAL_MEMORY(tau, gt, sizeof tau);
        for (k = 0; k < N; k++) {
            TEST_ASSERT_EQUAL_INT(a[k].n, b[k].n);
            TEST_ASSERT_EQUAL_MEMORY(&a[k].f, &b[k].f, sizeof a[k].f);
            touched += a[k].n;
        }
    }
    TEST_ASSERT_TRUE(touched >= 25); /* every position is a contact */
}

static void test_grid_query_at_any_cell_size(void)
{
    /* a peg under the robot's middle: a cell of 1e-12 m puts the link's query
     * box 1e11 cells off the grid's one cell, beyond an int */
    const snake_peg_t peg = {0.0, -0.06, 0.05};
    double fx[N], fy[N], tau[N], gx[N], gy[N], gt[N];
    snake_link_contact_t a[N], b[N];
    forces(&peg, NULL, 0.26, fx, fy, tau, a);
    forces(&peg, NULL, 1e-12, gx, gy, gt, b);
    TEST_ASSERT_TRUE(fy[N / 2] > 0.0 || fy[N / 2 - 1] > 0.0);
    TEST_ASSERT_EQUAL_MEMORY(fx, gx, sizeof fx);
    TEST_ASSERT_EQUAL_MEMORY(fy, gy, sizeof fy);
    TEST_ASSERT_EQUAL_MEMORY(tau, gt, sizeof tau);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_world_bounds);
    RUN_TEST(test_zero_length_wall_is_a_peg);
    RUN_TEST(test_grid_query_at_any_cell_size);
    return UNITY_END();
}
