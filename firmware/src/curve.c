/* SPDX-License-Identifier: MIT
 * curve.c - the shape curve S(s) (12) as a ring buffer of SCPs.
 *
 * Each SCP slot has a segment slot beside it: seg[r] joins scp[r] and the
 * SCP after it. Segments are computed once, when an SCP is appended or
 * replaced, so evaluating S(s) in the control loop costs a few multiplies.
 */
#include "snake/curve.h"
#include "fw_internal.h"
#include "motion_internal.h"

/* The ring arithmetic (slot, check, drop, locate) is in fw_internal.h,
 * shared with the 3-D curve (3d/curve3d.c). */
static uint16_t ring(const snake_curve_t *c, uint16_t i)
{
    return fw_ring_slot(c->first, i);
}

snake_status_t snake_curve_init(snake_curve_t *c)
{
    if (c == NULL) return SNAKE_E_NULL;
    c->first = 0;
    c->count = 0;
    c->dropped_total = 0;
    c->origin.x = 0.0f;
    c->origin.y = 0.0f;
    return SNAKE_OK;
}

static snake_status_t check_curve(const snake_curve_t *c)
{
    if (c == NULL) return SNAKE_E_NULL;
    return fw_ring_check(c->first, c->count); /* corrupted state */
}

snake_status_t fw_curve_next(const snake_scp_t *last, uint16_t count, const snake_scp_t *scp,
                             snake_bezier_t *bz)
{
    const snake_status_t st = snake_scp_check(scp);
    if (st != SNAKE_OK) return st;
    if (count >= FW_RING_CAP) return SNAKE_E_FULL; /* never overwrite the oldest */
    return last != NULL ? snake_bezier_from_scps(last, scp, bz) : SNAKE_OK;
}

snake_status_t snake_curve_append(snake_curve_t *c, const snake_scp_t *scp)
{
    snake_bezier_t bz;
    const snake_scp_t *last = NULL;
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    if (c->count > 0u) last = &c->scp[ring(c, (uint16_t)(c->count - 1u))];
    st = fw_curve_next(last, c->count, scp, &bz);
    if (st != SNAKE_OK) return st;
    if (last != NULL) c->seg[ring(c, (uint16_t)(c->count - 1u))] = bz;
    c->scp[ring(c, c->count)] = *scp;
    c->count++;
    return SNAKE_OK;
}

void fw_curve_push(snake_curve_t *c, const snake_scp_t *scp, const snake_bezier_t *bz)
{
    c->seg[ring(c, (uint16_t)(c->count - 1u))] = *bz;
    c->scp[ring(c, c->count)] = *scp;
    c->count++;
}

snake_status_t snake_curve_drop(snake_curve_t *c, uint16_t n)
{
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    return fw_ring_drop(&c->first, &c->count, &c->dropped_total, n);
}

static void shift(snake_vec2_t *p, float dx, float dy)
{
    p->x -= dx;
    p->y -= dy;
}

snake_status_t snake_curve_recentre(snake_curve_t *c, float dx, float dy)
{
    uint16_t i;
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    if (!fw_finite(dx) || !fw_finite(dy)) return SNAKE_E_NONFINITE;
    if (floorf(dx) != dx || floorf(dy) != dy || fabsf(dx) > 8388608.0f || fabsf(dy) > 8388608.0f) {
        return SNAKE_E_RANGE;
    }
    for (i = 0; i < c->count; ++i) {
        const uint16_t r = ring(c, i);
        shift(&c->scp[r].p, dx, dy);
        if (i + 1u < c->count) {
            shift(&c->seg[r].p0, dx, dy);
            shift(&c->seg[r].p1, dx, dy);
            shift(&c->seg[r].p2, dx, dy);
        }
    }
    c->origin.x += dx;
    c->origin.y += dy;
    return SNAKE_OK;
}

snake_status_t snake_curve_scp(const snake_curve_t *c, uint16_t i, snake_scp_t *out)
{
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    if (out == NULL) return SNAKE_E_NULL;
    if (i >= c->count) return SNAKE_E_RANGE;
    *out = c->scp[ring(c, i)];
    return SNAKE_OK;
}

snake_status_t snake_curve_last(const snake_curve_t *c, snake_scp_t *out)
{
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    if (c->count == 0u) return SNAKE_E_EMPTY;
    return snake_curve_scp(c, (uint16_t)(c->count - 1u), out);
}

snake_status_t snake_curve_segment(const snake_curve_t *c, uint16_t i, const snake_bezier_t **out)
{
    snake_status_t st = check_curve(c);
    if (st != SNAKE_OK) return st;
    if (out == NULL) return SNAKE_E_NULL;
    if (c->count < 2u) return SNAKE_E_EMPTY;
    if (i + 1u >= c->count) return SNAKE_E_RANGE;
    *out = &c->seg[ring(c, i)];
    return SNAKE_OK;
}

float snake_curve_s_max(const snake_curve_t *c)
{
    if (c == NULL || c->count == 0u) return 0.0f;
    return (float)(c->count - 1u);
}

/* Split s into a segment and a local parameter (fw_ring_locate). */
static snake_status_t locate(const snake_curve_t *c, float s, const snake_bezier_t **bz, float *t)
{
    uint16_t r;
    snake_status_t st;
    if (c == NULL) return SNAKE_E_NULL;
    st = fw_ring_locate(c->first, c->count, s, &r, t);
    if (st != SNAKE_OK) return st;
    *bz = &c->seg[r];
    return SNAKE_OK;
}

snake_status_t snake_curve_eval(const snake_curve_t *c, float s, snake_vec2_t *point)
{
    const snake_bezier_t *bz;
    float t;
    snake_status_t st;
    if (point == NULL) return SNAKE_E_NULL;
    st = locate(c, s, &bz, &t);
    if (st != SNAKE_OK) return st;
    *point = fw_bezier_at(bz, t); /* finite: append checked the segment */
    return SNAKE_OK;
}

snake_status_t snake_curve_deriv(const snake_curve_t *c, float s, snake_vec2_t *deriv)
{
    const snake_bezier_t *bz;
    float t;
    snake_status_t st;
    if (deriv == NULL) return SNAKE_E_NULL;
    st = locate(c, s, &bz, &t);
    if (st != SNAKE_OK) return st;
    *deriv = fw_bezier_d_at(bz, t);
    return SNAKE_OK;
}
