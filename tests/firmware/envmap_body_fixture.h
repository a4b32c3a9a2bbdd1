/* SPDX-License-Identifier: MIT */
/* What the Unity tests of the real body (tests/firmware/test_envmap_body*.c,
 * envmap.h section 6) share on top of envmap_fixture.h: the body's
 * configuration, one tick's measurements (a straight, still body), the
 * tick, and T^-1. Header-only, as envmap_fixture.h. */
#ifndef ENVMAP_BODY_FIXTURE_H
#define ENVMAP_BODY_FIXTURE_H

#include <string.h>

#include "envmap_fixture.h"

static snake_env_body_config_t bcfg;
static float mphi[SNAKE_MAX_JOINTS], mdphi[SNAKE_MAX_JOINTS];
static snake_env_meas_t meas;

/* The fixture's generator with the real body on, its estimate starting at
 * (px, 0); a straight, still body. */
static inline void start_body_at(float px)
{
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_config_default(&bcfg, 10u, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_body_init(&env, &bcfg, px, 0.0f));
    memset(mphi, 0, sizeof mphi);
    memset(mdphi, 0, sizeof mdphi);
    meas.phi = mphi;
    meas.dphi = mdphi;
    meas.n_joints = 9u;
    meas.yaw = 0.0f;
    meas.yaw_rate = 0.0f;
}

static inline void start_body(void)
{
    start_body_at(0.0f);
}

static inline snake_status_t tick(void)
{
    return snake_env_step(&env, 0.01f, 0.0f, 0.0f, &meas, phi, 9u);
}

static inline snake_vec2_t v2(float x, float y)
{
    snake_vec2_t v;
    v.x = x;
    v.y = y;
    return v;
}

/* T^-1 of stored point c: the point of the estimate's frame E. */
static inline snake_vec2_t to_e(snake_vec2_t c)
{
    const snake_env_body_t *b = &env.body;
    const float x = c.x + env.map.origin.x - b->t.x, y = c.y + env.map.origin.y - b->t.y;
    snake_vec2_t q;
    q.x = b->rc * x + b->rs * y;
    q.y = -b->rs * x + b->rc * y;
    return q;
}

#endif /* ENVMAP_BODY_FIXTURE_H */
