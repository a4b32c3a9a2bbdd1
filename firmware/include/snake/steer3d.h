/* SPDX-License-Identifier: MIT
 * steer3d.h - steering the 3-D gaits (docs/sim3d.md, "Steering"):
 * the conical rolling arc and a heading PI controller for it.
 *
 * Conical rolling arc. The rolling arc of snake_gait3_rolling_scps keeps
 * its curvature constant along the body; here the curvature varies linearly
 * with the arc length sigma from the body's middle (sigma in [-L/2, L/2],
 * L = N * link_length the body length, sigma > 0 towards the head):
 *
 *     kappa(sigma) = kappa0 (1 + cone * 2 sigma / L),  kappa0 = angle / (L / 2)
 *     theta(sigma) = -kappa0 (sigma + cone sigma^2 / L)        (tangent angle)
 *     u(sigma) = int_0^sigma cos theta,  w(sigma) = -int_0^sigma sin theta
 *
 * so with cone = 0 both body ends leave the axis at `angle` (the paper's
 * (22): 60 deg) and with cone != 0 the head end is curled more (cone > 0) or
 * less than the tail end. The arc lies in the plane through the body axis
 * (+x, through the middle point (N L / 2, 0, 0)) and the direction
 * (0, sin wt, cos wt), which turns about the axis at omega as in
 * snake_gait3_rolling_scps: a point (u, w) of the arc is at
 * (N L / 2 + u, w sin wt, w cos wt). SNAKE_CONE3_SCPS SCPs sample the arc at
 * equal steps of sigma over [-(L + l) / 2, (L + l) / 2] (half a link past
 * each end, so the virtual snake's chord search stays on the curve); SCP
 * SNAKE_CONE3_SCPS / 2 is the middle, where joint N/2 is aligned
 * (snake_deform3_init(.., n / 2, SNAKE_CONE3_SCPS / 2, ..)). The positions
 * come from the 5-point Gauss-Legendre rule per span (exact to ~1e-6 m for
 * these curvatures). Lying flat, the arc rolls sideways; the asymmetric
 * arc turns it (measured: docs/sim3d.md, "Steering").
 */
#ifndef SNAKE_STEER3D_H
#define SNAKE_STEER3D_H

#include <stdint.h>
#include "snake/geom3d.h"
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SNAKE_CONE3_SCPS 5u
/* The largest tangent angle |theta| at the sampled curve's ends, rad (120 deg):
 * the arc must not fold back on itself. */
#define SNAKE_CONE3_MAX_END 2.0943951f

typedef struct {
    float angle; /* rad, (0, pi/2): end angle of the arc at cone = 0 (pi/3) */
    float omega; /* rad/s, != 0: rotation rate of the arc's plane (pi/4) */
    float cone;  /* curvature slope, [-1, 1]: kappa from kappa0 (1 - cone) at the tail to
                  * kappa0 (1 + cone) at the head; further limited by SNAKE_CONE3_MAX_END */
} snake_cone3_t;

/* angle pi/3, omega pi/4, cone 0. SNAKE_E_NULL. */
snake_status_t snake_cone3_default(snake_cone3_t *p);

/* The largest |cone| whose arc n_links x link_length keeps |theta| below
 * SNAKE_CONE3_MAX_END at its sampled ends (a closed form of theta above).
 * SNAKE_E_NULL, SNAKE_E_NONFINITE, SNAKE_E_RANGE (as snake_gait3_cone_scps,
 * or angle so large that no cone fits); *max unchanged on failure. */
snake_status_t snake_cone3_max(uint16_t n_links, float link_length, float angle, float *max);

/* The SNAKE_CONE3_SCPS SCPs at time t (s). SNAKE_E_NULL; SNAKE_E_NONFINITE
 * (t, link_length or a field of *p); SNAKE_E_RANGE (n_links outside
 * 2 .. SNAKE_MAX_LINKS, link_length <= 0, a field outside its range, or
 * |cone| above snake_cone3_max). out unchanged on failure. */
snake_status_t snake_gait3_cone_scps(float t, uint16_t n_links, float link_length,
                                     const snake_cone3_t *p, snake_scp3_t out[SNAKE_CONE3_SCPS]);

/*
 * Heading PI controller (yaw of the body frame, e.g. an IMU's):
 *
 *     e = wrap(ref - yaw) in (-pi, pi]
 *     u = clamp(kp e + ki I, -u_max, u_max),   I += e dt
 *
 * with conditional integration as anti-windup: I is not advanced in a tick
 * whose unclamped output is beyond u_max and e would push it further. u is
 * the steering input (for rolling: the cone; its sign convention is the
 * caller's: a positive u must turn the yaw up). Units: rad, s, u's unit per
 * rad (kp) and per rad s (ki).
 */
typedef struct {
    float kp, ki, u_max;
    float integral; /* rad s */
    float u;        /* the last output */
} snake_hdg_pi_t;

/* SNAKE_E_NULL; SNAKE_E_NONFINITE; SNAKE_E_RANGE (kp or ki outside [0, 1e6],
 * u_max <= 0 or above 1e6). Integral and output start at 0. *c unchanged on failure. */
snake_status_t snake_hdg_pi_init(snake_hdg_pi_t *c, float kp, float ki, float u_max);

/* One tick: writes u (|u| <= u_max, finite). SNAKE_E_NULL; SNAKE_E_NONFINITE
 * (dt, yaw or ref); SNAKE_E_RANGE (dt <= 0 or > 1 s, |yaw| or |ref| above
 * 1e4 rad). *c and *u unchanged on failure. */
snake_status_t snake_hdg_pi_step(snake_hdg_pi_t *c, float dt, float yaw, float ref, float *u);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_STEER3D_H */
