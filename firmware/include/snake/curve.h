/* SPDX-License-Identifier: MIT
 * curve.h - the shape curve S(s) (12): a ring buffer of SCPs with the Bezier
 * segment between each consecutive pair cached beside it.
 *
 * The curve parameter s runs over [0, count - 1]; floor(s) is the segment
 * index counted from the oldest SCP still in the buffer, the fraction is the
 * parameter inside that segment. Dropping SCPs from the tail end shifts every
 * parameter down by the number dropped (an integer, so the shift is exact in
 * float): snake_curve_drop() tells how far, and the motion generator shifts
 * its own parameters by the same amount. s therefore stays small however long
 * the curve has grown ("rebasing"). `dropped_total` counts the SCPs ever
 * dropped, so base-free positions can still be reconstructed by a caller.
 *
 * Coordinates are rebased the same way: a curve that has grown for an hour
 * lies kilometres from where it started, where a float resolves only ~0.1 mm.
 * snake_curve_recentre() moves every stored point by a whole number of metres
 * (exact in float for points within 2^23 m of each other) and adds that
 * offset to `origin`, so the stored curve always lies near (0, 0) and the
 * global position of a stored point p is p + origin.
 */
#ifndef SNAKE_CURVE_H
#define SNAKE_CURVE_H

#include <stdint.h>
#include "snake/config.h"
#include "snake/geom.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    snake_scp_t scp[SNAKE_CURVE_CAPACITY];
    /* seg[k] joins scp[k] and scp[(k + 1) % capacity] (ring indices). */
    snake_bezier_t seg[SNAKE_CURVE_CAPACITY];
    uint16_t first;         /* ring index of the oldest SCP (s = 0) */
    uint16_t count;         /* SCPs in the curve, 0 .. SNAKE_CURVE_CAPACITY */
    uint32_t dropped_total; /* SCPs dropped since init */
    snake_vec2_t origin;    /* global position of the stored (0, 0), whole metres */
} snake_curve_t;

snake_status_t snake_curve_init(snake_curve_t *c);

/* Append an SCP at the head end. Computes the new segment first; on any
 * failure (NaN, singular tangents, full buffer) the curve is unchanged. */
snake_status_t snake_curve_append(snake_curve_t *c, const snake_scp_t *scp);

/* Drop the n oldest SCPs. Refuses (SNAKE_E_RANGE) to leave fewer than 1 SCP.
 * Every curve parameter held by the caller must be decreased by n. */
snake_status_t snake_curve_drop(snake_curve_t *c, uint16_t n);

/* Shift the stored curve by (-dx, -dy) and add (dx, dy) to origin. dx, dy
 * must be whole numbers (SNAKE_E_RANGE otherwise) so the shift is exact. */
snake_status_t snake_curve_recentre(snake_curve_t *c, float dx, float dy);

/* SCP i (0 = oldest) and the newest SCP. */
snake_status_t snake_curve_scp(const snake_curve_t *c, uint16_t i, snake_scp_t *out);
snake_status_t snake_curve_last(const snake_curve_t *c, snake_scp_t *out);

/* Segment i, i in [0, count - 2]. */
snake_status_t snake_curve_segment(const snake_curve_t *c, uint16_t i, const snake_bezier_t **out);

/* The largest curve parameter, count - 1 (0 for a one-SCP curve). */
float snake_curve_s_max(const snake_curve_t *c);

/* S(s) and S'(s) (12); s in [0, count - 1], SNAKE_E_RANGE outside,
 * SNAKE_E_EMPTY with fewer than 2 SCPs. S'(s) is the derivative with respect
 * to the curve parameter, inside the segment floor(s) (the last segment at
 * s = count - 1). */
snake_status_t snake_curve_eval(const snake_curve_t *c, float s, snake_vec2_t *point);
snake_status_t snake_curve_deriv(const snake_curve_t *c, float s, snake_vec2_t *deriv);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_CURVE_H */
