/* SPDX-License-Identifier: MIT
 * reflex.h - a decentralized contact-reflex controller after Sato, Kano,
 * Kobayashi and Ishiguro (docs/reflex.md): a curvature wave made at the head
 * travels tail-ward along the body (curvature-derivative control), and each
 * link that feels an obstacle bends its two joints so the body wraps the
 * obstacle (or, with a negative gain, bends away from it). A comparison
 * baseline for the environment-adaptive generator (envmap.h); it keeps no
 * map and no curve: each joint sees only its head-ward neighbour, its own
 * links' contacts and (the head joint only) the heading.
 *
 * Conventions (model (1), motion.h): links 1 (tail) .. N (head); joint i
 * (array index i - 1, i = 1 .. N - 1) joins links i and i + 1, phi_i =
 * theta_i - theta_{i+1} (rad): phi_i < 0 bends the body to the left (CCW)
 * going head-ward. Lengths in m (the link is 2 l long), times in s, forces
 * in N, angles in rad.
 *
 * Equations, per tick of length dt (joint index j = 0 .. N - 2, the head
 * joint h = N - 2):
 *   tau = 2 l / v                 the time the wave takes from a joint to
 *                                 the next one tail-ward (v: --reflex-v)
 *   phase <- phase + omega dt     (wrapped to [0, 2 pi))
 *   off = clamp(-k_heading wrap(theta_ref - theta_bar), +-max_offset)
 *   psi_h(t) = amp sin(phase) + off                        the head's wave
 *   psi_j(t) = u_{j+1}(t - tau)   for j < h                the propagation
 *   u_j = clamp(follow phi_j + (1 - follow) phi_ref_j, +-pi)    (this tick)
 * i.e. a discrete form of dkappa/dt = v dkappa/ds (s from the tail, so the
 * curvature moves tail-ward at v): the curvature each joint was given
 * (follow = 0) or took (follow = 1) reaches the next joint tail-ward tau
 * later. The delay line keeps SNAKE_RFX_RING samples per joint, one every
 * ceil(D / (SNAKE_RFX_RING - 2)) ticks (D = tau / dt), read by linear
 * interpolation at age D (a delay under one sample interpolates towards
 * this tick's value).
 *   Reflex: link k (1 .. N) with sensed force f_k, side d_k (+1 obstacle on
 *   the link's left, -1 right, 0 none) and position s_k along it (m from its
 *   centre, + head-ward) gives c_k = d_k min(1, f_k / f_sat) to its tail
 *   joint (k - 1) with weight (1 - s_k / l) / 2 and to its head joint (k)
 *   with weight (1 + s_k / l) / 2; per joint the target
 *     q_j = -gain (sum of the weighted c_k of its two links)
 *   low-passed: r_j <- r_j + dt / (tau_f + dt) (q_j - r_j).
 *   gain > 0 bends the joints so the body curves round the obstacle
 *   (concave side towards it: it wraps the peg and pushes on it as the wave
 *   travels back); gain < 0 bends away from it.
 *   phi_ref_j = clamp(psi_j + r_j, +-joint_limit)
 * The reflex enters the references, so (follow = 0) the wrapped shape
 * travels tail-ward with the wave, as in the papers' scheme.
 *
 * Failure behaviour: every function checks all of its inputs before it
 * changes anything and returns a status (status.h); a refused call changes
 * nothing (outputs and state untouched). Outputs are finite and within
 * +-joint_limit. No heap, no globals; the controller is caller-owned.
 */
#ifndef SNAKE_REFLEX_H
#define SNAKE_REFLEX_H

#include <stdint.h>

#include "snake/config.h"
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Samples of the delay line per joint (at least 3). */
#define SNAKE_RFX_RING 16u

/* The configuration; the ranges are what snake_rfx_init accepts. */
typedef struct {
    uint16_t n_links;  /* N in [2, SNAKE_MAX_LINKS] */
    float link;        /* 2 l, m, in (0, 10] */
    float dt;          /* control period, s, in [1e-4, 1] */
    float amp;         /* head wave amplitude, rad, in [0, pi/2] */
    float omega;       /* head wave frequency, rad/s, in [0, 100] */
    float v;           /* propagation speed along the body, m/s, in [0.01, 10] */
    float follow;      /* what travels: 0 the references, 1 the measured angles, in [0, 1] */
    float gain;        /* reflex gain, rad at full force, in [-1, 1] (0: off) */
    float f_sat;       /* reflex saturation force, N, in [1e-3, 1e4] */
    float tau_f;       /* reflex low-pass time constant, s, in [0, 10] */
    float k_heading;   /* heading gain, rad/rad, in [0, 10] (0: off) */
    float max_offset;  /* largest heading offset, rad, in [0, pi/2] */
    float joint_limit; /* |phi_ref| limit, rad, in (0, pi] */
} snake_rfx_config_t;

/* The controller (caller-owned; 4,608 B at SNAKE_MAX_LINKS 64). */
typedef struct {
    snake_rfx_config_t cfg;
    float phase;                                  /* head wave phase, rad, [0, 2 pi) */
    float delay;                                  /* D = tau / dt, ticks */
    uint32_t every;                               /* delay line spacing, ticks */
    uint32_t since;                               /* ticks since the newest sample */
    uint16_t head;                                /* ring index of the newest sample */
    float ring[SNAKE_MAX_JOINTS][SNAKE_RFX_RING]; /* u_j, newest at head */
    float ref[SNAKE_MAX_JOINTS];                  /* the last references, rad */
    float rfx[SNAKE_MAX_JOINTS];                  /* the reflex terms r_j, rad */
} snake_rfx_t;

/* What the robot senses at one tick. phi: the N - 1 measured joint angles
 * (rad). force, side, pos: per link (array index k - 1 for link k), both
 * force and side NULL for no contact sensing (pos NULL: every contact at
 * the link's centre); force >= 0 (N), side -1, 0 or +1, |pos| <= 1.01 l (m;
 * clamped to +-l). theta_bar (IMU yaw) and theta_ref: rad, finite. */
typedef struct {
    const float *phi;
    const float *force, *side, *pos;
    float theta_bar, theta_ref;
} snake_rfx_sense_t;

/* *c = the defaults for n_links links of length link at period dt: amp 60
 * deg, omega 70 deg/s, v = link omega / (40 deg) (the serpenoid's 40 deg
 * between joints), follow 0, gain -0.6 rad (bend away from the pressure),
 * f_sat 5 N, tau_f 0.1 s, k_heading 0.5, max_offset 30 deg, joint_limit 90
 * deg (amp and gain tuned for 0.2 m links in peg fields, docs/reflex.md,
 * the rest the serpenoid baseline's). SNAKE_E_NULL;
 * SNAKE_E_NONFINITE; SNAKE_E_RANGE (n_links, link or dt out of range; c
 * untouched). */
snake_status_t snake_rfx_config_default(snake_rfx_config_t *c, uint16_t n_links, float link,
                                        float dt);

/* Checks c and starts r: phase 0, the delay line, references and reflex
 * terms 0 (the straight body). SNAKE_E_NULL; SNAKE_E_NONFINITE (a field NaN
 * or infinite); SNAKE_E_RANGE (a field outside its range, or amp >
 * joint_limit). r untouched on failure. */
snake_status_t snake_rfx_init(snake_rfx_t *r, const snake_rfx_config_t *c);

/* One tick: the sensed state in, phi_ref[0 .. nj - 1] out (rad), nj = N - 1.
 * SNAKE_E_NULL (r, in, in->phi or phi_ref NULL, or only one of force and
 * side); SNAKE_E_RANGE (nj != N - 1, a force < 0, a side not -1/0/+1, |pos|
 * > 1.01 l, or a controller corrupted behind the API: n_links outside [2,
 * SNAKE_MAX_LINKS] or head outside the ring); SNAKE_E_NONFINITE (an input
 * NaN or infinite). On failure nothing changes: phi_ref and r are
 * untouched. */
snake_status_t snake_rfx_step(snake_rfx_t *r, const snake_rfx_sense_t *in, float *phi_ref,
                              uint16_t nj);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_REFLEX_H */
