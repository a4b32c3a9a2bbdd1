/* SPDX-License-Identifier: MIT
 * fw_internal.h - small private helpers shared by the firmware modules.
 * Not part of the public API.
 */
#ifndef SNAKE_FW_INTERNAL_H
#define SNAKE_FW_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include "snake/config.h"
#include "snake/geom.h"
#include "snake/status.h"

#define SNAKE_PI     3.14159265358979f
#define SNAKE_TWO_PI 6.28318530717959f

/* Code that runs once (set-up, configuration) or only as a rare fallback of
 * a tick: GCC and Clang optimise it for size and keep it out of line, for
 * the M4F flash budget (docs/target.md). Empty elsewhere. */
#if defined(__GNUC__)
#define FW_COLD __attribute__((cold))
#else
#define FW_COLD
#endif

/* A function whose locals must not join its caller's frame when a link-time
 * optimised image inlines it (a large local needed only after the caller's
 * deep calls have returned: the stack peak, docs/target.md). Empty elsewhere. */
#if defined(__GNUC__)
#define FW_NOINLINE __attribute__((noinline))
#else
#define FW_NOINLINE
#endif

static inline int fw_finite(float x)
{
    return isfinite(x) ? 1 : 0;
}
/* a in (-pi, pi] for any finite a, exact where it already lies there: a
 * large one is reduced by one fmodf (snake_wrap_angle) first, because taking
 * 2 pi off a huge float changes nothing (a loop alone never ends above about
 * 1e8, and rounds every step before that), then at most one step. */
static inline float fw_wrap_pi(float a)
{
    if (a > SNAKE_TWO_PI || a < -SNAKE_TWO_PI) a = snake_wrap_angle(a);
    while (a > SNAKE_PI) a -= SNAKE_TWO_PI;
    while (a <= -SNAKE_PI) a += SNAKE_TWO_PI;
    return a;
}

static inline int fw_finite2(snake_vec2_t v)
{
    return fw_finite(v.x) && fw_finite(v.y);
}

static inline snake_vec2_t fw_v2(float x, float y)
{
    snake_vec2_t v;
    v.x = x;
    v.y = y;
    return v;
}
static inline snake_vec2_t fw_add(snake_vec2_t a, snake_vec2_t b)
{
    return fw_v2(a.x + b.x, a.y + b.y);
}
static inline snake_vec2_t fw_sub(snake_vec2_t a, snake_vec2_t b)
{
    return fw_v2(a.x - b.x, a.y - b.y);
}
static inline snake_vec2_t fw_scale(snake_vec2_t a, float k)
{
    return fw_v2(a.x * k, a.y * k);
}
static inline float fw_dot(snake_vec2_t a, snake_vec2_t b)
{
    return a.x * b.x + a.y * b.y;
}
static inline float fw_cross(snake_vec2_t a, snake_vec2_t b)
{
    return a.x * b.y - a.y * b.x;
}
static inline float fw_norm(snake_vec2_t a)
{
    return sqrtf(fw_dot(a, a));
}
static inline snake_vec2_t fw_dir(float angle)
{
    return fw_v2(cosf(angle), sinf(angle));
}

/* Polynomial form of a Bezier segment: B(s) = p0 + b s + a s^2. */
static inline void fw_bezier_poly(const snake_bezier_t *bz, snake_vec2_t *a, snake_vec2_t *b)
{
    a->x = bz->p0.x - 2.0f * bz->p1.x + bz->p2.x;
    a->y = bz->p0.y - 2.0f * bz->p1.y + bz->p2.y;
    b->x = 2.0f * (bz->p1.x - bz->p0.x);
    b->y = 2.0f * (bz->p1.y - bz->p0.y);
}

static inline snake_vec2_t fw_bezier_at(const snake_bezier_t *bz, float s)
{
    snake_vec2_t a, b;
    fw_bezier_poly(bz, &a, &b);
    return fw_v2(bz->p0.x + s * (b.x + s * a.x), bz->p0.y + s * (b.y + s * a.y));
}

static inline snake_vec2_t fw_bezier_d_at(const snake_bezier_t *bz, float s)
{
    snake_vec2_t a, b;
    fw_bezier_poly(bz, &a, &b);
    return fw_v2(b.x + 2.0f * s * a.x, b.y + 2.0f * s * a.y);
}

/* 1 if B and B' of the segment are finite on [0, 1] (geom.c). */
int fw_bezier_bounded(const snake_bezier_t *bz);

/* The 5-point Gauss-Legendre rule on [-1, 1], nodes and weights in the same
 * order, as initialisers of the arc-length integrals of both libraries
 * (fw_bezier_arc, fw_seg3_arc). */
#define FW_GL5_NODES                                                                           \
    {                                                                                          \
        0.0f, -0.538469310105683f, 0.538469310105683f, -0.906179845938664f, 0.906179845938664f \
    }
#define FW_GL5_WEIGHTS                                                                  \
    {                                                                                   \
        0.568888888888889f, 0.478628670499366f, 0.478628670499366f, 0.236926885056189f, \
            0.236926885056189f                                                          \
    }

/* Arc length of a segment over [s0, s1] (no argument checks). */
float fw_bezier_arc(const snake_bezier_t *bz, float s0, float s1);

/* --- The SCP ring buffer, shared by snake_curve_t (curve.c) and
 * snake_curve3_t (3d/curve3d.c): SNAKE_CURVE_CAPACITY slots, the SCP at
 * logical index i (0 = oldest) in slot (first + i) % capacity, and seg[r]
 * joining scp[r] to the SCP after it. These helpers take the two index
 * fields, so one piece of code serves both element types. --- */
#define FW_RING_CAP ((uint16_t)SNAKE_CURVE_CAPACITY)

/* Slot of logical index i. */
static inline uint16_t fw_ring_slot(uint16_t first, uint16_t i)
{
    return (uint16_t)((first + i) % FW_RING_CAP);
}

/* SNAKE_E_RANGE for a corrupted ring (count or first out of range). */
static inline snake_status_t fw_ring_check(uint16_t first, uint16_t count)
{
    if (count > FW_RING_CAP || first >= FW_RING_CAP) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

/* Drop the n oldest SCPs of a checked ring; at least one must stay
 * (SNAKE_E_RANGE, nothing changed, if n >= count). */
static inline snake_status_t fw_ring_drop(uint16_t *first, uint16_t *count, uint32_t *dropped_total,
                                          uint16_t n)
{
    if (n == 0u) return SNAKE_OK;
    if (n >= *count) return SNAKE_E_RANGE;
    *first = fw_ring_slot(*first, n);
    *count = (uint16_t)(*count - n);
    *dropped_total += n;
    return SNAKE_OK;
}

/* Split the curve parameter s of (12) into the slot of its segment and the
 * local parameter t in [0, 1]; s = count - 1 maps to the end of the last
 * segment. Checks the ring first; SNAKE_E_NONFINITE, SNAKE_E_EMPTY (fewer
 * than two SCPs) or SNAKE_E_RANGE (s outside [0, count - 1]) leave the
 * outputs as they were. */
static inline snake_status_t fw_ring_locate(uint16_t first, uint16_t count, float s, uint16_t *slot,
                                            float *t)
{
    float smax, fl;
    uint16_t i;
    snake_status_t st = fw_ring_check(first, count);
    if (st != SNAKE_OK) return st;
    if (!fw_finite(s)) return SNAKE_E_NONFINITE;
    if (count < 2u) return SNAKE_E_EMPTY;
    smax = (float)(count - 1u);
    if (s < 0.0f || s > smax) return SNAKE_E_RANGE;
    fl = floorf(s);
    i = (uint16_t)fl;
    if (i + 1u >= count) i = (uint16_t)(count - 2u);
    *slot = fw_ring_slot(first, i);
    *t = s - (float)i;
    return SNAKE_OK;
}

/* Tolerance on a segment's local parameter s in [0, 1]: rounding may put an
 * s computed elsewhere a few ulps outside. */
#define FW_S_EPS 1e-6f

/* Clamp a segment parameter s in [-FW_S_EPS, 1 + FW_S_EPS] to [0, 1]
 * (SNAKE_E_RANGE outside, *clamped unchanged); s must be finite. Used by
 * the planar (geom.c) and the 3-D (3d/geom3d.c) segment API. */
static inline snake_status_t fw_param_clamp(float s, float *clamped)
{
    if (s < -FW_S_EPS || s > 1.0f + FW_S_EPS) return SNAKE_E_RANGE;
    *clamped = s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
    return SNAKE_OK;
}

#endif /* SNAKE_FW_INTERNAL_H */
