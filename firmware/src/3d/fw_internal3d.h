/* SPDX-License-Identifier: MIT
 * fw_internal3d.h - private 3-D vector helpers of the 3-D modules.
 */
#ifndef SNAKE_FW_INTERNAL3D_H
#define SNAKE_FW_INTERNAL3D_H

#include "../fw_internal.h"
#include "snake/curve3d.h"
#include "snake/geom3d.h"

static inline int fw_finite3(snake_vec3_t v)
{
    return fw_finite(v.x) && fw_finite(v.y) && fw_finite(v.z);
}
static inline snake_vec3_t fw_v3(float x, float y, float z)
{
    snake_vec3_t v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}
static inline snake_vec3_t fw_add3(snake_vec3_t a, snake_vec3_t b)
{
    return fw_v3(a.x + b.x, a.y + b.y, a.z + b.z);
}
static inline snake_vec3_t fw_sub3(snake_vec3_t a, snake_vec3_t b)
{
    return fw_v3(a.x - b.x, a.y - b.y, a.z - b.z);
}
static inline snake_vec3_t fw_scale3(snake_vec3_t a, float k)
{
    return fw_v3(a.x * k, a.y * k, a.z * k);
}
static inline float fw_dot3(snake_vec3_t a, snake_vec3_t b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
static inline float fw_norm3(snake_vec3_t a)
{
    return sqrtf(fw_dot3(a, a));
}
static inline snake_vec3_t fw_cross3(snake_vec3_t a, snake_vec3_t b)
{
    return fw_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

/* B(s) = c0 + s (c1 + s (c2 + s c3)): with c3 = 0 this is, operation for
 * operation, the planar p0 + s (b + s a). */
static inline snake_vec3_t fw_seg3_at(const snake_seg3_t *g, float s)
{
    return fw_v3(g->c0.x + s * (g->c1.x + s * (g->c2.x + s * g->c3.x)),
                 g->c0.y + s * (g->c1.y + s * (g->c2.y + s * g->c3.y)),
                 g->c0.z + s * (g->c1.z + s * (g->c2.z + s * g->c3.z)));
}

/* B'(s) = c1 + 2s c2 + 3s^2 c3 (planar: b + 2 s a). */
static inline snake_vec3_t fw_seg3_d_at(const snake_seg3_t *g, float s)
{
    const float s2 = 2.0f * s, s3 = 3.0f * s * s;
    return fw_v3(g->c1.x + s2 * g->c2.x + s3 * g->c3.x, g->c1.y + s2 * g->c2.y + s3 * g->c3.y,
                 g->c1.z + s2 * g->c2.z + s3 * g->c3.z);
}

float fw_seg3_arc(const snake_seg3_t *g, float s0, float s1);

/* snake_curve3_append of an SCP that it accepts (checked by the caller: a
 * finite SCP, room in the ring, at least one SCP there) with its segment from
 * the newest SCP, g = snake_seg3_from_scps of the two (curve3d.c). */
void fw_curve3_push(snake_curve3_t *c, const snake_scp3_t *scp, const snake_seg3_t *g);

#endif /* SNAKE_FW_INTERNAL3D_H */
