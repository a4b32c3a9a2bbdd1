/* SPDX-License-Identifier: MIT
 * dirctl.h - a predictive directional controller for the growing shape curve
 * (docs/directional-control.md).
 *
 * The paper's controller (18) turns each new SCP frame by k_theta times the
 * heading error. The curve it shapes reaches the body only about a body
 * length later, so in its relative reading it integrates the error over that
 * delay (slow settling), and in its literal reading it has no integral at
 * all (a steady offset). This one is a Smith predictor on the SCP frames:
 * it counts the turn already laid into the curve ahead of the body as done.
 *
 *   b         = wrap(theta_bar - theta_v)    the robot's heading less the virtual
 *                                            snake's (mean link angle): both carry
 *                                            the gait's oscillation, b does not
 *   pending   = wrap(psi_{i-1} - psi_body)   the turn laid ahead of the body
 *                                            (psi_body: mean frame angle of the
 *                                            SCPs under the virtual snake)
 *   predicted = psi_{i-1} + b - (1 - g) pending   the heading once the body lies
 *                                            on psi_{i-1} (g: the fraction of a
 *                                            curve turn the robot makes on this
 *                                            ground)
 *   d     = (k / g) wrap(theta_ref + I - predicted)
 *   psi_i = psi_{i-1} + sat(d, max_turn), then kept within 1.6 max_turn of
 *           theta_ref + I (anti-windup on the frames: a robot that does not
 *           follow the curve, e.g. concertina, must not wind them round),
 *           still moving by at most max_turn per SCP
 *   I    += k_i wrap(theta_ref - theta_bar)  only while d is not rate-limited
 *                                            and |error| < i_band (anti-windup),
 *                                            |I| <= i_limit
 *
 * With k = g = 1 the law reduces to psi_i = theta_ref + I - b.
 */
#ifndef SNAKE_DIRCTL_H
#define SNAKE_DIRCTL_H

#include "snake/curve.h"
#include "snake/status.h"
#include "snake/vsnake.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float turn_gain; /* g, in [0.1, 2]: robot heading change per curve frame change */
    float k;         /* in (0, 2]: loop gain (1 = deadbeat on the prediction) */
    float k_i;       /* in [0, 1]: integral gain per new SCP */
    float i_limit;   /* rad, in [0, pi/2]: |I| never exceeds it */
    float i_band;    /* rad, in (0, pi]: integrate only while |error| is below it */
    float max_turn;  /* rad, in (0, pi/2]: largest change of psi per new SCP */
} snake_dirctl_config_t;

typedef struct {
    snake_dirctl_config_t cfg;
    float integ;   /* I, rad */
    float pending; /* the pending turn at the last frame, rad (for logging) */
} snake_dirctl_t;

/* Defaults (docs/directional-control.md): g 0.7, k 1, k_i 0.05, i_limit 10 deg,
 * i_band 10 deg, max_turn 25 deg. */
snake_status_t snake_dirctl_config_default(snake_dirctl_config_t *cfg);

/* Check cfg and start with I = 0. On failure *dc is unchanged. */
snake_status_t snake_dirctl_init(snake_dirctl_t *dc, const snake_dirctl_config_t *cfg);

/*
 * The frame psi_i of the next SCP, from the previous SCP's frame psi_last
 * and psi_body (snake_dirctl_observe; both in [-pi, pi], else SNAKE_E_RANGE),
 * the robot's heading theta_bar, the virtual snake's theta_v and the
 * reference theta_ref (rad, any finite value: the law takes their wrapped
 * differences). Writes a wrapped angle to *psi_out and updates I.
 * SNAKE_E_NULL; SNAKE_E_NONFINITE for a non-finite input; SNAKE_E_RANGE for
 * a frame outside [-pi, pi] or a *dc corrupted behind the API (a
 * configuration snake_dirctl_init would refuse, or |I| > i_limit). On any
 * failure neither *dc nor *psi_out changes.
 */
snake_status_t snake_dirctl_frame(snake_dirctl_t *dc, float psi_last, float psi_body,
                                  float theta_bar, float theta_v, float theta_ref, float *psi_out);

/* What the controller observes of the virtual snake vs on curve c:
 * *theta_v, its heading (the mean of its link angles, taken about the head
 * link's so that wrapping at +-pi does not bias it), and *psi_body, the mean
 * frame angle psi of the SCPs its N + 1 points lie on (the SCP starting each
 * point's segment; SCP 0 for a point outside the curve), taken about the
 * newest SCP's frame. SNAKE_E_EMPTY if vs holds no alignment (n_links 0) or
 * c no SCP; on any failure neither output changes. */
snake_status_t snake_dirctl_observe(const snake_curve_t *c, const snake_vsnake_t *vs,
                                    float *theta_v, float *psi_body);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_DIRCTL_H */
