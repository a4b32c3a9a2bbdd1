/* SPDX-License-Identifier: MIT
 * curve3d.h - the 3-D shape curve S(s): a ring buffer of 3-D SCPs with the
 * cubic segment between each consecutive pair cached beside it. The same
 * conventions as curve.h: s in [0, count - 1], dropping n SCPs shifts every
 * parameter down by n, recentring moves the stored points by whole metres
 * and adds that to `origin`.
 */
#ifndef SNAKE_CURVE3D_H
#define SNAKE_CURVE3D_H

#include <stdint.h>
#include "snake/config.h"
#include "snake/geom3d.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    snake_scp3_t scp[SNAKE_CURVE_CAPACITY];
    snake_seg3_t seg[SNAKE_CURVE_CAPACITY]; /* seg[k] joins scp[k] and the next SCP (ring) */
    uint16_t first;
    uint16_t count;
    uint32_t dropped_total;
    snake_vec3_t origin;
} snake_curve3_t;

snake_status_t snake_curve3_init(snake_curve3_t *c);
/* Append at the head end; unchanged on failure. */
snake_status_t snake_curve3_append(snake_curve3_t *c, const snake_scp3_t *scp);
/* Drop the n oldest SCPs (must leave at least one). */
snake_status_t snake_curve3_drop(snake_curve3_t *c, uint16_t n);
/* Whole-metre shift, |d| <= 2^23 per axis. */
snake_status_t snake_curve3_recentre(snake_curve3_t *c, float dx, float dy, float dz);
/* Replace SCP i in place (both touched segments recomputed); unchanged on failure. */
snake_status_t snake_curve3_set(snake_curve3_t *c, uint16_t i, const snake_scp3_t *scp);
snake_status_t snake_curve3_scp(const snake_curve3_t *c, uint16_t i, snake_scp3_t *out);
snake_status_t snake_curve3_last(const snake_curve3_t *c, snake_scp3_t *out);
snake_status_t snake_curve3_segment(const snake_curve3_t *c, uint16_t i, const snake_seg3_t **out);
float snake_curve3_s_max(const snake_curve3_t *c);
snake_status_t snake_curve3_eval(const snake_curve3_t *c, float s, snake_vec3_t *point);
snake_status_t snake_curve3_deriv(const snake_curve3_t *c, float s, snake_vec3_t *deriv);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_CURVE3D_H */
