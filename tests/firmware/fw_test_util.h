/* SPDX-License-Identifier: MIT */
/* Helpers shared by the firmware Unity tests. Header-only, no stdio, so the
 * same tests build for the Cortex-M4F target. */
#ifndef FW_TEST_UTIL_H
#define FW_TEST_UTIL_H

#include <math.h>
#include <stdint.h>
#include "unity.h"
#include "snake/curve.h"

#define PI_F     3.14159265358979f
#define DEG_F(x) ((x) * (PI_F / 180.0f))

static inline snake_scp_t mk_scp(float x, float y, float psi, float alpha)
{
    snake_scp_t s;
    s.p.x = x;
    s.p.y = y;
    s.psi = psi;
    s.alpha = alpha;
    return s;
}

static inline snake_vec2_t fw_v2_test(float x, float y)
{
    snake_vec2_t v;
    v.x = x;
    v.y = y;
    return v;
}

static inline float dist2f(snake_vec2_t a, snake_vec2_t b)
{
    const float dx = a.x - b.x, dy = a.y - b.y;
    return sqrtf(dx * dx + dy * dy);
}

/* Deterministic xorshift32: seeded random tests give the same run on the
 * host and on the target. */
typedef struct {
    uint32_t s;
} test_rng_t;
static inline uint32_t rng_next(test_rng_t *r)
{
    uint32_t x = r->s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    r->s = x;
    return x;
}
static inline float rng_uniform(test_rng_t *r, float lo, float hi)
{
    return lo + (hi - lo) * ((float)(rng_next(r) >> 8) * (1.0f / 16777216.0f));
}

/* A straight curve along +x with k SCPs spaced `step` apart. */
static inline void mk_straight(snake_curve_t *c, int k, float step)
{
    int i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(c));
    for (i = 0; i < k; ++i) {
        snake_scp_t s = mk_scp((float)i * step, 0.0f, 0.0f, 0.0f);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(c, &s));
    }
}

/* SCPs on a circle of radius R about the origin, counter-clockwise from
 * angle 0, every `step_deg` degrees, tangents along the circle. */
static inline void mk_circle(snake_curve_t *c, int k, float R, float step_deg)
{
    int i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_init(c));
    for (i = 0; i < k; ++i) {
        const float a = DEG_F(step_deg * (float)i);
        snake_scp_t s = mk_scp(R * sinf(a), R - R * cosf(a), 0.0f, a);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve_append(c, &s));
    }
}

#endif
