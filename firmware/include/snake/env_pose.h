/* SPDX-License-Identifier: MIT
 * env_pose.h - a planar pose estimate of the real body (every link's
 * centre and angle, and the centre of mass) from what the robot measures:
 * the joint angles and speeds (feedback phi_i, dphi_i), the IMU on the head
 * link (yaw = theta_N, yaw rate), and the sensed contacts (link, position
 * along it, side, normal force). Optional for the planar controller: in the
 * environment-adaptive generator's archive (libsnakeenv.a), run by
 * snake_env_step once the real body is on (envmap.h section 6). The derivation, its assumptions and
 * the measured errors are in docs/pose.md.
 *
 * Conventions as model (1): link 1 is the tail, link N the head, link i is
 * 2 l long, joint i joins links i and i+1 with phi_i = theta_i - theta_{i+1}.
 *
 * One update (tick of dt):
 *   1. shape: theta_N = yaw, unwrapped (after the first update the branch
 *      nearest the previous theta_N), theta_i = theta_{i+1} + phi_i; the rates
 *      omega_i likewise from the yaw rate and dphi_i; the link centres
 *      relative to the centre of mass, r_i, and their rates dr_i (exact in
 *      theta_i, omega_i).
 *   2. translation: the centre of mass moves by N m dV/dt = sum_i f_i(V +
 *      dr_i) + F_c, with f_i the ground friction of link i (Coulomb,
 *      mu_t along the link, mu_n across, sgn regularised with eps as
 *      model.h's) and F_c the contacts: with contact_gain > 0 each sensed
 *      contact adds the penalty contact_gain / 2 max(0, side n_i . v_c)^2
 *      (v_c the contact point's velocity, n_i the link's normal: the link
 *      does not move into the obstacle), with contact_gain = 0 the sensed
 *      force pushes the link away along its normal. The new V solves the
 *      implicit Euler step, which is the minimum of a strictly convex
 *      function (damped Newton, at most max_iter evaluations, warm-started
 *      at the previous V). With mu_n >> mu_t this is the "links do not slip
 *      sideways" constraint weighted by the normal friction; with mu_n =
 *      mu_t only the contacts and the inertia shape the velocity.
 *   3. the centre of mass integrates V (trapezoid); link i = CoM + r_i.
 *
 * Float only, no heap, caller-owned state; every function validates its
 * inputs and returns a snake_status_t; a refused call changes nothing; the
 * estimate is never NaN (an update whose result would not be finite is
 * refused with SNAKE_E_NONFINITE).
 */
#ifndef SNAKE_ENV_POSE_H
#define SNAKE_ENV_POSE_H

#include <stdint.h>
#include "snake/config.h"
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint16_t n_links;       /* 2 .. SNAKE_MAX_LINKS */
    float half_length;      /* l (m), > 0: links are 2 l long */
    float mass;             /* per link (kg), > 0 */
    float g;                /* gravity (m/s^2), > 0 */
    float mu_t, mu_n;       /* ground Coulomb coefficients along / across a link, >= 0 */
    float eps;              /* sgn regularisation (m/s), > 0 */
    float contact_gain;     /* N s/m, >= 0: a sensed contact's "not into the obstacle"
                             * weight; 0: its sensed force as an external force instead */
    float end_band;         /* m, in [0, l]: a contact with |s| >= l - end_band is on
                             * the link's end cap, where the sensor's side does not
                             * give the normal: its force is applied ... */
    float end_cos, end_sin; /* ... along -(end_cos side n + end_sin sgn(s) t), and at
                             * most end_cap times N m g max(mu_t, mu_n), the
                             * ground's whole friction (0: no cap; a stiff impact
                             * sampled once a tick overstates its impulse) */
    float end_cap;
    uint16_t max_iter; /* Newton steps per update, 1 .. 50 */
    float tol;         /* stop when a step is below this (m/s), > 0 */
} snake_pose_config_t;

/* One sensed contact: link 1..N, s along it (m, + towards the head, |s| <=
 * l), side +1 obstacle on the link's left (+normal), -1 right; force >= 0 N. */
typedef struct {
    uint16_t link;
    float s, side, force;
} snake_pose_contact_t;

/* One tick's measurements. phi, dphi: n_links - 1 joint angles (rad) and
 * speeds (rad/s); yaw, yaw_rate: the head link's theta_N (any branch) and
 * its rate; dt > 0 the time since the previous update (s); contacts[0..n_contacts). */
typedef struct {
    const float *phi, *dphi;
    uint16_t n_joints;
    float yaw, yaw_rate, dt;
    const snake_pose_contact_t *contacts;
    uint16_t n_contacts;
} snake_pose_input_t;

typedef struct {
    snake_pose_config_t cfg;
    float px, py;                 /* centre of mass (m) */
    float vx, vy;                 /* its velocity (m/s) */
    float theta[SNAKE_MAX_LINKS]; /* link angles (rad) */
    float x[SNAKE_MAX_LINKS];     /* link centres (m) */
    float y[SNAKE_MAX_LINKS];
    float theta_bar;        /* mean link angle (rad) */
    uint32_t updates;       /* accepted updates */
    uint32_t not_converged; /* updates whose Newton steps did not reach tol */
    /* scratch of an update (cos, sin theta_i; r_i; dr_i): not part of the
     * estimate, and the one thing an update refused for a non-finite result
     * may have written (a refusal of its inputs writes nothing at all) */
    struct {
        float c[SNAKE_MAX_LINKS], s[SNAKE_MAX_LINKS];
        float rx[SNAKE_MAX_LINKS], ry[SNAKE_MAX_LINKS];
        float wx[SNAKE_MAX_LINKS], wy[SNAKE_MAX_LINKS];
        float om[SNAKE_MAX_LINKS];
    } work;
} snake_pose_t;

/* Defaults for n links of half length l: m = 1 kg, g = 9.81, mu_t = 0.1,
 * mu_n = 1 (model.h's), eps = 0.001 m/s, contact_gain = 1e5 N s/m, end_band =
 * l / 10, end_cos = end_sin = 1/sqrt(2), end_cap = 1, max_iter = 3, tol = 1e-4 m/s.
 * SNAKE_E_NULL, SNAKE_E_RANGE (n or l out of range; *c untouched), SNAKE_OK. */
snake_status_t snake_pose_config_default(snake_pose_config_t *c, uint16_t n_links,
                                         float half_length);

/* Starts the estimate at rest with the centre of mass at (px, py); the link
 * poses are filled by the first update. SNAKE_E_NULL, SNAKE_E_NONFINITE,
 * SNAKE_E_RANGE (a configuration field out of range), SNAKE_OK. */
snake_status_t snake_pose_init(snake_pose_t *p, const snake_pose_config_t *c, float px, float py);

/* One tick (above). SNAKE_E_NULL (p, in, phi or dphi NULL; contacts NULL
 * with n_contacts > 0); SNAKE_E_NONFINITE (an input not finite, or the
 * result); SNAKE_E_RANGE: n_joints != n_links - 1, dt outside (0, 1] s,
 * |phi_i| > 2 pi, |yaw| > 1e4 rad, a rate above 1e3 rad/s, more than
 * SNAKE_POSE_MAX_CONTACTS contacts, a contact's link outside 1..N, side not
 * +-1, |s| > l or force outside [0, 1e5] N, or a link count corrupted behind
 * the API (outside [2, SNAKE_MAX_LINKS]). With these bounds the result is
 * finite by construction; it is checked all the same. The estimate is
 * unchanged on a refusal (see work above). */
#define SNAKE_POSE_MAX_CONTACTS (2u * SNAKE_MAX_LINKS)
snake_status_t snake_pose_update(snake_pose_t *p, const snake_pose_input_t *in);

/* snake_pose_update's checks of its inputs alone (the same statuses, but
 * not the result's SNAKE_E_NONFINITE); changes nothing. A caller that must
 * refuse before anything of its own changes (snake_env_step) checks first. */
snake_status_t snake_pose_check(const snake_pose_t *p, const snake_pose_input_t *in);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_ENV_POSE_H */
