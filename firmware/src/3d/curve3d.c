/* SPDX-License-Identifier: MIT
 * curve3d.c - the 3-D shape curve as a ring buffer: the same ring as the
 * planar curve (the slot, check, drop and locate arithmetic of
 * fw_internal.h); only the element types and the segment construction
 * differ.
 */
#include "snake/curve3d.h"
#include "fw_internal3d.h"

static uint16_t ring(const snake_curve3_t *c, uint16_t i)
{
    return fw_ring_slot(c->first, i);
}

static snake_status_t check_curve(const snake_curve3_t *c)
{
    if (c == NULL) return SNAKE_E_NULL;
    return fw_ring_check(c->first, c->count);
}

snake_status_t snake_curve3_init(snake_curve3_t *c)
{
    if (c == NULL) return SNAKE_E_NULL;
    c->first = 0;
    c->count = 0;
    c->dropped_total = 0;
    c->origin = fw_v3(0.0f, 0.0f, 0.0f);
    return SNAKE_OK;
}

snake_status_t snake_curve3_append(snake_curve3_t *c, const snake_scp3_t *scp)
{
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    st = snake_scp3_check(scp);
    if (st != SNAKE_OK) return st;
    if (c->count >= FW_RING_CAP) return SNAKE_E_FULL;
    if (c->count > 0u) {
        snake_seg3_t g;
        const uint16_t last = ring(c, (uint16_t)(c->count - 1u));
        st = snake_seg3_from_scps(&c->scp[last], scp, &g);
        if (st != SNAKE_OK) return st;
        c->seg[last] = g;
    }
    c->scp[ring(c, c->count)] = *scp;
    c->count++;
    return SNAKE_OK;
}

void fw_curve3_push(snake_curve3_t *c, const snake_scp3_t *scp, const snake_seg3_t *g)
{
    c->seg[ring(c, (uint16_t)(c->count - 1u))] = *g;
    c->scp[ring(c, c->count)] = *scp;
    c->count++;
}

snake_status_t snake_curve3_drop(snake_curve3_t *c, uint16_t n)
{
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    return fw_ring_drop(&c->first, &c->count, &c->dropped_total, n);
}

static int whole(float v)
{
    return fw_finite(v) && floorf(v) == v && fabsf(v) <= 8388608.0f;
}

snake_status_t snake_curve3_recentre(snake_curve3_t *c, float dx, float dy, float dz)
{
    uint16_t i;
    const snake_vec3_t d = fw_v3(dx, dy, dz);
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    if (!fw_finite3(d)) return SNAKE_E_NONFINITE;
    if (!whole(dx) || !whole(dy) || !whole(dz)) return SNAKE_E_RANGE;
    for (i = 0; i < c->count; ++i) {
        const uint16_t r = ring(c, i);
        c->scp[r].p = fw_sub3(c->scp[r].p, d);
        /* only the constant term of a segment moves */
        if (i + 1u < c->count) c->seg[r].c0 = fw_sub3(c->seg[r].c0, d);
    }
    c->origin = fw_add3(c->origin, d);
    return SNAKE_OK;
}

snake_status_t snake_curve3_set(snake_curve3_t *c, uint16_t i, const snake_scp3_t *scp)
{
    snake_seg3_t before, after;
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    st = snake_scp3_check(scp);
    if (st != SNAKE_OK) return st;
    if (i >= c->count) return SNAKE_E_RANGE;
    if (i > 0u) {
        st = snake_seg3_from_scps(&c->scp[ring(c, (uint16_t)(i - 1u))], scp, &before);
        if (st != SNAKE_OK) return st;
    }
    if (i + 1u < c->count) {
        st = snake_seg3_from_scps(scp, &c->scp[ring(c, (uint16_t)(i + 1u))], &after);
        if (st != SNAKE_OK) return st;
    }
    if (i > 0u) c->seg[ring(c, (uint16_t)(i - 1u))] = before;
    if (i + 1u < c->count) c->seg[ring(c, i)] = after;
    c->scp[ring(c, i)] = *scp;
    return SNAKE_OK;
}

snake_status_t snake_curve3_scp(const snake_curve3_t *c, uint16_t i, snake_scp3_t *out)
{
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    if (out == NULL) return SNAKE_E_NULL;
    if (i >= c->count) return SNAKE_E_RANGE;
    *out = c->scp[ring(c, i)];
    return SNAKE_OK;
}

snake_status_t snake_curve3_last(const snake_curve3_t *c, snake_scp3_t *out)
{
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    if (c->count == 0u) return SNAKE_E_EMPTY;
    return snake_curve3_scp(c, (uint16_t)(c->count - 1u), out);
}

snake_status_t snake_curve3_segment(const snake_curve3_t *c, uint16_t i, const snake_seg3_t **out)
{
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    if (out == NULL) return SNAKE_E_NULL;
    if (c->count < 2u) return SNAKE_E_EMPTY;
    if (i + 1u >= c->count) return SNAKE_E_RANGE;
    *out = &c->seg[ring(c, i)];
    return SNAKE_OK;
}

float snake_curve3_s_max(const snake_curve3_t *c)
{
    if (c == NULL || c->count == 0u) return 0.0f;
    return (float)(c->count - 1u);
}

static snake_status_t locate(const snake_curve3_t *c, float s, const snake_seg3_t **g, float *t)
{
    uint16_t r;
    snake_status_t st;
    if (c == NULL) return SNAKE_E_NULL;
    st = fw_ring_locate(c->first, c->count, s, &r, t);
    if (st != SNAKE_OK) return st;
    *g = &c->seg[r];
    return SNAKE_OK;
}

snake_status_t snake_curve3_eval(const snake_curve3_t *c, float s, snake_vec3_t *point)
{
    const snake_seg3_t *g;
    float t;
    snake_status_t st;
    if (point == NULL) return SNAKE_E_NULL;
    st = locate(c, s, &g, &t);
    if (st != SNAKE_OK) return st;
    *point = fw_seg3_at(g, t);
    return SNAKE_OK;
}

snake_status_t snake_curve3_deriv(const snake_curve3_t *c, float s, snake_vec3_t *deriv)
{
    const snake_seg3_t *g;
    float t;
    snake_status_t st;
    if (deriv == NULL) return SNAKE_E_NULL;
    st = locate(c, s, &g, &t);
    if (st != SNAKE_OK) return st;
    *deriv = fw_seg3_d_at(g, t);
    return SNAKE_OK;
}
