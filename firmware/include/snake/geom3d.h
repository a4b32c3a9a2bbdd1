/* SPDX-License-Identifier: MIT
 * geom3d.h - 3-D shape control points and the segment between two of them
 * (docs/sim3d.md: the framework's "future work", Sec. V-D and VI of the paper).
 *
 * An SCP keeps the planar SCP's frame angle psi (a yaw about the global z
 * axis, so gait segments, (5) and the directional controller (18) read as in
 * the plane) and gains a z coordinate and an elevation beta of the curve
 * tangent above the frame's horizontal plane:
 *
 *   tangent = Rz(psi + alpha) [cos beta, 0, sin beta]^T
 *
 * The roll reference of the curve is the global vertical (gravity), carried
 * along the virtual snake by its joints (see vsnake3d.h); so an SCP needs no
 * full frame.
 *
 * Segment construction. Two end tangents in 3-D generally do not meet, so
 * one quadratic cannot join them. Each span is a cubic Bezier
 *   P_i, P_i + h_a t_a, P_{i+1} - h_b t_b, P_{i+1}
 * with handle lengths h = 2/3 of the distances from the SCPs to the closest
 * points of the two tangent lines. Where the lines meet (always in the
 * plane) those closest points are the crossing P_{i,i+1} of (10)-(11), and
 * the cubic is the exact degree elevation of the planar quadratic (7): the
 * same curve with the same parametrisation. When both SCPs lie in one
 * horizontal plane with beta = 0 the segment is built by the planar code
 * itself (snake_bezier_from_scps) and stored with a zero cubic term, so it
 * evaluates bit for bit like the planar segment and refuses exactly what the
 * planar library refuses. Off the plane, tangents that are (nearly) parallel
 * or whose closest points lie behind an SCP fall back to handles of
 * |P_{i+1} - P_i| / 3 (a Hermite-like span) instead of failing.
 */
#ifndef SNAKE_GEOM3D_H
#define SNAKE_GEOM3D_H

#include "snake/geom.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float x;
    float y;
    float z;
} snake_vec3_t;

typedef struct {
    snake_vec3_t p;
    float psi;   /* frame yaw about global z, CCW+ (as the planar psi) */
    float alpha; /* tangent yaw relative to the frame (as the planar alpha) */
    float beta;  /* tangent elevation above the horizontal, up +, |beta| < pi/2 */
} snake_scp3_t;

/* A cubic segment in power form: B(s) = c0 + c1 s + c2 s^2 + c3 s^3. */
typedef struct {
    snake_vec3_t c0, c1, c2, c3;
} snake_seg3_t;

/* All numbers finite (SNAKE_E_NONFINITE) and |beta| < pi/2 (SNAKE_E_RANGE). */
snake_status_t snake_scp3_check(const snake_scp3_t *scp);

/* A planar SCP lifted to z = 0, beta = 0. */
snake_status_t snake_scp3_from_planar(const snake_scp_t *in, snake_scp3_t *out);

/* (5) in 3-D: the next SCP at (dx, dy, dz) in prev's frame (yaw psi, z up). */
snake_status_t snake_scp3_place(const snake_scp3_t *prev, float dx, float dy, float dz, float psi,
                                float alpha, float beta, snake_scp3_t *out);

/* The unit tangent of an SCP. */
snake_status_t snake_scp3_tangent(const snake_scp3_t *scp, snake_vec3_t *t);

/* The SCP (psi = 0) at point p whose tangent is the direction of t (t != 0). */
snake_status_t snake_scp3_from_tangent(snake_vec3_t p, snake_vec3_t t, snake_scp3_t *out);

/* The segment from a to b (see the construction above). SNAKE_E_SINGULAR only
 * in the planar case, for what the planar library refuses. */
snake_status_t snake_seg3_from_scps(const snake_scp3_t *a, const snake_scp3_t *b,
                                    snake_seg3_t *out);

/* B(s), B'(s) for s in [0, 1] (a few ulps of tolerance, SNAKE_E_RANGE outside). */
snake_status_t snake_seg3_eval(const snake_seg3_t *g, float s, snake_vec3_t *point);
snake_status_t snake_seg3_deriv(const snake_seg3_t *g, float s, snake_vec3_t *deriv);

/* Arc length over [s0, s1], 0 <= s0 <= s1 <= 1 (Gauss-Legendre, 5 nodes). */
snake_status_t snake_seg3_arc_length(const snake_seg3_t *g, float s0, float s1, float *length);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_GEOM3D_H */
