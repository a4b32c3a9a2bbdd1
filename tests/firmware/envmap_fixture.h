/* SPDX-License-Identifier: MIT */
/* What the Unity tests of the environment-adaptive generator
 * (tests/firmware/test_envmap*.c, one per job of snake/envmap.h) share: a
 * generator of 10 links of LINK metres on the lateral-undulation gait, with
 * the default configuration, and the references of its ticks. Header-only,
 * as fw_test_util.h, so each test stays one program on the host and the
 * target. */
#ifndef ENVMAP_FIXTURE_H
#define ENVMAP_FIXTURE_H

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
static snake_env_t env;
static snake_env_config_t ecfg;
static snake_mg_config_t mcfg;
static snake_gait_t gait;
static float phi[SNAKE_MAX_JOINTS];

/* The generator in flank (1) or apex (0) mode, the rest the defaults. */
static inline void start_mode(uint8_t at_flank)
{
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_config_default(&mcfg, 10u, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_gait_lateral_undulation(&gait, LINK));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_config_default(&ecfg, LINK));
    ecfg.at_flank = at_flank;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_env_init(&env, &mcfg, &gait, &ecfg));
}

/* Apex mode: the placement geometry tests are written for it. */
static inline void start(void)
{
    start_mode(0u);
}

#endif /* ENVMAP_FIXTURE_H */
