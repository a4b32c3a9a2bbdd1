/* SPDX-License-Identifier: MIT
 * gait3d.h - 3-D gait segments and the 3-D gaits (docs/sim3d.md).
 *
 * A 3-D gait segment is the planar one (13)-(14) with a vertical offset dz
 * and a tangent elevation beta per SCP. A planar gait lifts to a 3-D one
 * with dz = beta = 0 and then produces the planar curve exactly.
 */
#ifndef SNAKE_GAIT3D_H
#define SNAKE_GAIT3D_H

#include <stdint.h>
#include "snake/config.h"
#include "snake/gait.h"
#include "snake/geom3d.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint16_t n;
    float dx[SNAKE_GAIT_MAX_SCPS];
    float dy[SNAKE_GAIT_MAX_SCPS];
    float dz[SNAKE_GAIT_MAX_SCPS];
    float alpha[SNAKE_GAIT_MAX_SCPS];
    float beta[SNAKE_GAIT_MAX_SCPS];
} snake_gait3_t;

/* dx, dy, dz in units of `scale` metres; alpha, beta in radians, each
 * |.| < pi/2; the horizontal displacement over the segment must not be 0.
 * SNAKE_E_NULL; SNAKE_E_NONFINITE (an input, or a scaled dx, dy, dz, not
 * finite); SNAKE_E_RANGE; and, as snake_gait_init, the status of a
 * transition of the cycle (last -> first included, all frames psi = 0)
 * that makes no segment: SNAKE_E_SINGULAR for parallel, non-coincident
 * tangents in one horizontal plane. *g unchanged on failure. */
snake_status_t snake_gait3_init(snake_gait3_t *g, uint16_t n, const float *dx, const float *dy,
                                const float *dz, const float *alpha, const float *beta,
                                float scale);

/* A planar gait segment as a 3-D one (dz = beta = 0); its transitions are
 * checked as snake_gait3_init checks them. *g unchanged on failure. */
snake_status_t snake_gait3_from_planar(snake_gait3_t *g, const snake_gait_t *planar);

/*
 * Sidewinding: the horizontal wave of (16)-(17) plus a vertical wave of the
 * same wavelength a quarter cycle ahead (Hirose's and Burdick's two-wave
 * sidewinding): z = lift sin(phase), so the body is highest and lowest where
 * it crosses the horizontal wave's centre line and level at its crests and
 * troughs; the robot rests on the low crossings and moves sideways. `lift` in
 * units of scale (0.5 is a good start), `beta_max` the tangent elevation at
 * the vertical wave's zero crossings (radians, e.g. 30 deg).
 */
snake_status_t snake_gait3_sidewinding(snake_gait3_t *g, float scale, float lift, float beta_max);

/* Lateral rolling in 3-D: (21)-(22) with an out-of-plane arc. */
typedef struct {
    float amp;      /* m: displacement of the end SCPs from the body axis (21): 2 link lengths */
    float angle;    /* rad: end tangent angle against the axis (22): pi/3 */
    float omega;    /* rad/s: (21): pi/4 */
    float vertical; /* vertical / horizontal amplitude: 1 rolls, 0 is the planar (21)-(22) */
    float steer;    /* in (-1, 1): tail end amplitude (1 - steer), head end (1 + steer) */
    float twist;    /* rad, |twist| <= pi/2: phase of the head end ahead of the tail end (0) */
} snake_roll3_t;

snake_status_t snake_roll3_default(snake_roll3_t *p, float link_length);

/*
 * The three SCPs at time t: P0 = (0, 0, 0) + o_tail, P1 = (N L / 2, 0, 0),
 * P2 = (N L, 0, 0) + o_head with o_e = a_e (0, sin wt, vertical cos wt),
 * a_e the end's amplitude; end tangents tilted by angle * |o_e| / amp
 * towards the axis in the plane through the axis and o_e. With vertical = 1
 * the arc keeps its shape and turns about the body axis (the robot rolls);
 * with vertical = 0 and steer = 0 this is (21)-(22).
 */
snake_status_t snake_gait3_rolling_scps(float t, uint16_t n_links, float link_length,
                                        const snake_roll3_t *p, snake_scp3_t out[3]);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_GAIT3D_H */
