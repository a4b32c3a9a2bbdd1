/* SPDX-License-Identifier: MIT
 * vsnake.h - the virtual snake (paper Section IV-E): N links of one link
 * length whose joint points lie on the shape curve, consecutive points
 * exactly one link length apart in straight-line (chord) distance.
 *
 * Indexing (the same everywhere in this project):
 *   point[0]      the tail end of link 1            (s_tail)
 *   point[k]      joint k, joining link k and k+1   (s_k), k = 1 .. N-1
 *   point[N]      the head end of link N            (s_head)
 *   theta[i-1]    angle of link i, i = 1 (tail) .. N (head), from global x, CCW+
 *   phi[i-1]      joint angle phi_i = theta_i - theta_{i+1}, i = 1 .. N-1
 *
 * Joint points that fall before the start of the curve (s < 0) are "outside"
 * (paper IV-F.1): their joint angle is 0, and the virtual snake continues
 * straight behind the last joint on the curve, so point[] and theta[] stay
 * consistent with phi[]. The same holds beyond the end of the curve when
 * aligning forwards from a fixed joint.
 */
#ifndef SNAKE_VSNAKE_H
#define SNAKE_VSNAKE_H

#include <stdint.h>
#include "snake/config.h"
#include "snake/curve.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint16_t n_links;
    float link_length;
    float s[SNAKE_MAX_LINKS + 1];        /* curve parameter of point k; valid where inside[k] */
    uint8_t inside[SNAKE_MAX_LINKS + 1]; /* 1 if point k lies on the curve */
    snake_vec2_t point[SNAKE_MAX_LINKS + 1];
    float theta[SNAKE_MAX_LINKS];
    float phi[SNAKE_MAX_JOINTS];
} snake_vsnake_t;

/*
 * Align from the head at s_head (in [0, s_max]) backwards to the tail.
 * n_links in [2, SNAKE_MAX_LINKS], link_length > 0 and finite.
 * The curve needs at least 2 SCPs. Invalid arguments leave *out unchanged;
 * the alignment itself writes straight into *out (no stack copy: the
 * control tick's stack budget is 1 KiB) and, in the one failure it can meet
 * (a non-finite result from a corrupted curve), marks it invalid with
 * n_links = 0.
 */
snake_status_t snake_vsnake_align_head(const snake_curve_t *c, uint16_t n_links, float link_length,
                                       float s_head, snake_vsnake_t *out);

/*
 * Align around joint `joint` (point index, 0 .. N) fixed at s_joint: points
 * joint-1 .. 0 are found backwards, joint+1 .. N forwards (IV-F.2).
 */
snake_status_t snake_vsnake_align_joint(const snake_curve_t *c, uint16_t n_links, float link_length,
                                        uint16_t joint, float s_joint, snake_vsnake_t *out);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_VSNAKE_H */
