/* SPDX-License-Identifier: MIT
 * geom.h - shape control points (SCPs) and the quadratic Bezier segment
 * between two of them (paper Section IV-B, IV-C; equations (5)-(11)).
 *
 * Units: metres and radians. Angles are counter-clockwise positive from the
 * global x axis (psi) or from the SCP's local x axis (alpha).
 */
#ifndef SNAKE_GEOM_H
#define SNAKE_GEOM_H

#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float x;
    float y;
} snake_vec2_t;

/* One shape control point: position P, SCP frame angle psi, curve angle alpha
 * (relative to the SCP frame). The curve's global tangent angle here is
 * psi + alpha. */
typedef struct {
    snake_vec2_t p;
    float psi;
    float alpha;
} snake_scp_t;

/* A quadratic Bezier segment (7): B(s) = (1-s)^2 p0 + 2(1-s)s p1 + s^2 p2. */
typedef struct {
    snake_vec2_t p0; /* SCP i */
    snake_vec2_t p1; /* intermediate point P_{i,i+1} */
    snake_vec2_t p2; /* SCP i+1 */
} snake_bezier_t;

/* Check an SCP: all four numbers finite. */
snake_status_t snake_scp_check(const snake_scp_t *scp);

/*
 * (5)-(6): place the next SCP from `prev` by the relative coordinates
 * (dx, dy), given in prev's SCP frame, with frame angle `psi` and curve
 * angle `alpha`. Fails with SNAKE_E_NONFINITE on NaN/inf inputs.
 */
snake_status_t snake_scp_place(const snake_scp_t *prev, float dx, float dy, float psi, float alpha,
                               snake_scp_t *out);

/*
 * (7)-(11): the Bezier segment from SCP a to SCP b. The intermediate point is
 * the crossing of the end tangents, found with 2-D cross products so vertical
 * tangents are fine. Coincident tangents (parallel and along b - a) put it at
 * the midpoint; a zero-length segment (a.p == b.p) is legal and degenerates
 * to a point. Parallel, non-coincident tangents: SNAKE_E_SINGULAR. Tangents
 * whose crossing lies behind a or beyond b (the curve would leave a against
 * its tangent) are also reported as SNAKE_E_SINGULAR.
 */
snake_status_t snake_bezier_from_scps(const snake_scp_t *a, const snake_scp_t *b,
                                      snake_bezier_t *out);

/* B(s) and B'(s) for s in [0, 1] (SNAKE_E_RANGE outside, with a tolerance of
 * a few float ulps). These four take caller-built segments: a NaN/inf control
 * point, or a result that overflows float, is SNAKE_E_NONFINITE; the output
 * is untouched on any failure. */
snake_status_t snake_bezier_eval(const snake_bezier_t *b, float s, snake_vec2_t *point);
snake_status_t snake_bezier_deriv(const snake_bezier_t *b, float s, snake_vec2_t *deriv);

/* Tangent angle atan2(B'(s)) in (-pi, pi]. Where B'(s) = 0 (a zero-length
 * segment) there is no tangent: SNAKE_E_SINGULAR. */
snake_status_t snake_bezier_tangent_angle(const snake_bezier_t *b, float s, float *angle);

/* Arc length of B over [s0, s1], 0 <= s0 <= s1 <= 1. */
snake_status_t snake_bezier_arc_length(const snake_bezier_t *b, float s0, float s1, float *length);

/* Wrap an angle to (-pi, pi]. Pure helper; NaN in, NaN out. */
float snake_wrap_angle(float a);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_GEOM_H */
