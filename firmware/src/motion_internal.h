/* SPDX-License-Identifier: MIT
 * motion_internal.h - the check of a motion generator's configuration,
 * shared by the planar generator (motion.c) and the 3-D one
 * (3d/motion3d.c), which take the same snake_mg_config_t. Not part of the
 * public API.
 */
#ifndef SNAKE_MOTION_INTERNAL_H
#define SNAKE_MOTION_INTERNAL_H

#include "snake/dirctl.h"
#include "snake/motion.h"
#include "fw_internal.h"

/* Longest link (m) and largest k_theta accepted: beyond them the geometry
 * or k_theta (theta_ref - theta_bar) leaves float. */
#define SNAKE_MAX_LINK_M  100.0f
#define SNAKE_MAX_K_THETA 1.0e6f

/* Distance (m) of the tail from the stored origin beyond which the curve is
 * recentred (both generators' trim step). */
#define RECENTRE_M 8.0f

/* SNAKE_OK if cfg is a configuration snake_mg_init / snake_mg3_init accept:
 * SNAKE_E_NULL, SNAKE_E_NONFINITE (a non-finite number, the start SCP
 * included) or SNAKE_E_RANGE (n_links outside 2..SNAKE_MAX_LINKS, a link
 * length outside (0, 100] m, v_shape or k_theta < 0, k_theta > 1e6, a joint
 * limit outside (0, pi], an unknown dir_mode or start_mode, entry_half
 * above SNAKE_GAIT_MAX_SCPS) otherwise. */
static inline snake_status_t fw_mg_config_check(const snake_mg_config_t *cfg)
{
    snake_status_t st;
    if (cfg == NULL) return SNAKE_E_NULL;
    /* one sum: any NaN or infinity makes it non-finite (a finite overflow
     * is out of range anyway) */
    if (!fw_finite(cfg->link_length + cfg->v_shape + cfg->k_theta + cfg->joint_limit)) {
        return SNAKE_E_NONFINITE;
    }
    st = snake_scp_check(&cfg->start);
    if (st != SNAKE_OK) return st;
    if (cfg->n_links < 2u || cfg->n_links > SNAKE_MAX_LINKS) return SNAKE_E_RANGE;
    if (!(cfg->link_length > 0.0f) || cfg->v_shape < 0.0f || cfg->k_theta < 0.0f)
        return SNAKE_E_RANGE;
    if (cfg->link_length > SNAKE_MAX_LINK_M || cfg->k_theta > SNAKE_MAX_K_THETA) {
        return SNAKE_E_RANGE;
    }
    if (!(cfg->joint_limit > 0.0f) || cfg->joint_limit > SNAKE_PI) return SNAKE_E_RANGE;
    if (cfg->dir_mode != SNAKE_DIR_RELATIVE && cfg->dir_mode != SNAKE_DIR_ABSOLUTE &&
        cfg->dir_mode != SNAKE_DIR_PREDICTIVE) {
        return SNAKE_E_RANGE;
    }
    if (cfg->start_mode != SNAKE_START_PAPER && cfg->start_mode != SNAKE_START_LEAD_IN)
        return SNAKE_E_RANGE;
    if (cfg->entry_half > SNAKE_GAIT_MAX_SCPS) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

/* snake_dirctl_observe on a view of curve c (dirctl.c): its `dropped` oldest
 * SCPs gone (the virtual snake's parameters shifted by as much), `count`
 * SCPs in all, the newest with frame angle `last`; no pointer checks. What a
 * generator's check of a tick's SCPs sees before it appends them (motion.c). */
snake_status_t fw_dirctl_observe_view(const snake_curve_t *c, uint16_t dropped, uint16_t count,
                                      float last, const snake_vsnake_t *vs, float *theta_v,
                                      float *psi_body);

/* What snake_curve_append checks of scp after a curve of count SCPs whose
 * newest is *last (NULL for none), and the segment from *last into *bz
 * (curve.c). */
snake_status_t fw_curve_next(const snake_scp_t *last, uint16_t count, const snake_scp_t *scp,
                             snake_bezier_t *bz);

/* snake_curve_append of an SCP that it accepts (checked by the caller: a
 * finite SCP, room in the ring, at least one SCP there) with its segment from
 * the newest SCP, bz = snake_bezier_from_scps of the two (curve.c). */
void fw_curve_push(snake_curve_t *c, const snake_scp_t *scp, const snake_bezier_t *bz);

/* --- The trim and the room check of a generator's step, shared by the
 * planar (motion.c) and the 3-D generator (3d/motion3d.c). Like the ring
 * helpers of fw_internal.h they take the fields they read, so one piece of
 * code serves snake_mg_t and snake_mg3_t. --- */

/* How many SCPs the trim may drop: those wholly behind the tail of a
 * virtual snake of n_links links (0: not aligned yet), whose tail lies on
 * the curve (tail_inside) at parameter s_tail, on a curve of count SCPs. 0 if
 * none; the last segment always stays. */
static inline uint16_t fw_mg_droppable(uint16_t n_links, uint8_t tail_inside, float s_tail,
                                       uint16_t count)
{
    uint16_t n;
    if (n_links == 0u || !tail_inside) return 0u;
    n = (uint16_t)s_tail; /* floor: s >= 0 inside the curve */
    return n + 1u >= count ? 0u : n;
}

/* After n SCPs were dropped: shift the head's parameter and those of the
 * n_links + 1 points of the virtual snake that lie on the curve by the same
 * integer (exact in float). */
static inline void fw_mg_shift(float *s_head, float *s, const uint8_t *inside, uint16_t n_links,
                               uint16_t n)
{
    uint16_t k;
    *s_head -= (float)n;
    for (k = 0; k <= n_links; ++k) {
        if (inside[k]) s[k] -= (float)n;
    }
}

/* Keep the stored coordinates near the origin (see curve.h): 1, and the
 * whole-metre offset (*dx, *dy) to move everything by, once the tail (x, y)
 * lies RECENTRE_M metres or more out and the offset is one the curves'
 * recentring takes (finite, at most 2^23); 0 otherwise. */
static inline int fw_mg_recentre_by(float x, float y, float *dx, float *dy)
{
    float tx, ty;
    if (!(fabsf(x) >= RECENTRE_M || fabsf(y) >= RECENTRE_M)) return 0;
    tx = truncf(x);
    ty = truncf(y);
    if (!(fabsf(tx) <= 8388608.0f && fabsf(ty) <= 8388608.0f)) return 0;
    *dx = tx;
    *dy = ty;
    return 1;
}

/*
 * The head has reached the end of the curve with `dist` metres still to go:
 * will the SCPs that the rest of this step appends fit the ring? Each appended
 * segment is at least as long as its chord |(dx_k, w dy_k, dz_k)| (the gait's
 * displacement, the same in any frame; dz = NULL for the planar gait; w = 1/2
 * for the SCPs made while `made` < half_until, the entry), so counting chords
 * bounds the number of appends from above; 0.999 absorbs the quadrature's
 * rounding. The room is the free slots of a curve of `count` SCPs plus the
 * `droppable` ones the trim can drop when the ring fills (at most once a step:
 * the virtual snake of the last tick stays where it was). `next` is the gait
 * SCP the next append uses, of n. Checked before anything changes, so a step
 * that is too long is refused whole (SNAKE_E_RANGE) and the generator runs on
 * at the next tick.
 */
static inline snake_status_t fw_mg_check_room(uint16_t count, uint16_t droppable, const float *dx,
                                              const float *dy, const float *dz, uint16_t n,
                                              uint16_t next, uint32_t made, uint32_t half_until,
                                              float dist)
{
    const uint32_t room = (uint32_t)(SNAKE_CURVE_CAPACITY - count) + droppable;
    uint32_t needed = 0u;
    uint16_t k = next;
    float covered = 0.0f;
    while (covered <= dist) {
        const float w = made++ < half_until ? 0.5f : 1.0f;
        const float cx = dx[k], cy = w * dy[k], cz = dz != NULL ? dz[k] : 0.0f;
        if (++needed > room) return SNAKE_E_RANGE;
        covered += 0.999f * sqrtf(cx * cx + cy * cy + cz * cz); /* (+ 0: the planar norm) */
        k = (uint16_t)((k + 1u) % n);
    }
    return SNAKE_OK;
}

#endif /* SNAKE_MOTION_INTERNAL_H */
