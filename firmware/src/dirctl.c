/* SPDX-License-Identifier: MIT
 * dirctl.c - the predictive directional controller (see dirctl.h).
 */
#include "snake/dirctl.h"
#include "fw_internal.h"
#include "motion_internal.h"

#define DEG_F (SNAKE_PI / 180.0f)
#ifndef SNAKE_DIRCTL_OFFSET_TURNS
#define SNAKE_DIRCTL_OFFSET_TURNS 1.6f
#endif

FW_COLD snake_status_t snake_dirctl_config_default(snake_dirctl_config_t *cfg)
{
    if (cfg == NULL) return SNAKE_E_NULL;
    cfg->turn_gain = 0.7f;
    cfg->k = 1.0f;
    cfg->k_i = 0.05f;
    cfg->i_limit = 10.0f * DEG_F;
    cfg->i_band = 10.0f * DEG_F;
    cfg->max_turn = 25.0f * DEG_F;
    return SNAKE_OK;
}

/* lo <= x <= hi (lo_open: lo < x); false for NaN. */
static int in_range(float x, float lo, int lo_open, float hi)
{
    return (lo_open ? x > lo : x >= lo) && x <= hi;
}

static snake_status_t check_config(const snake_dirctl_config_t *cfg)
{
    const float half_pi = 0.5f * SNAKE_PI;
    if (cfg == NULL) return SNAKE_E_NULL;
    /* 0 x is 0 for a finite x and NaN for an infinity or NaN: the sum is
     * finite exactly when every field is, and cannot overflow */
    if (!fw_finite(0.0f * cfg->turn_gain + 0.0f * cfg->k + 0.0f * cfg->k_i + 0.0f * cfg->i_limit +
                   0.0f * cfg->i_band + 0.0f * cfg->max_turn)) {
        return SNAKE_E_NONFINITE;
    }
    if (!in_range(cfg->turn_gain, 0.1f, 0, 2.0f) || !in_range(cfg->k, 0.0f, 1, 2.0f) ||
        !in_range(cfg->k_i, 0.0f, 0, 1.0f) || !in_range(cfg->i_limit, 0.0f, 0, half_pi) ||
        !in_range(cfg->i_band, 0.0f, 1, SNAKE_PI) || !in_range(cfg->max_turn, 0.0f, 1, half_pi)) {
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

FW_COLD snake_status_t snake_dirctl_init(snake_dirctl_t *dc, const snake_dirctl_config_t *cfg)
{
    snake_status_t st;
    if (dc == NULL) return SNAKE_E_NULL;
    st = check_config(cfg);
    if (st != SNAKE_OK) return st;
    dc->cfg = *cfg;
    dc->integ = 0.0f;
    dc->pending = 0.0f;
    return SNAKE_OK;
}

static float clampf(float x, float lim)
{
    if (x > lim) return lim;
    if (x < -lim) return -lim;
    return x;
}

/* wrap(d) for d in [-2 pi, 2 pi] (the sum or difference of two angles in
 * [-pi, pi]: link angles, stored SCP frames): one fold, without the fmodf of
 * snake_wrap_angle (observe runs it 2N + 3 times per new SCP). */
static float fold(float d)
{
    if (d > SNAKE_PI) return d - SNAKE_TWO_PI;
    if (d <= -SNAKE_PI) return d + SNAKE_TWO_PI;
    return d;
}

/* wrap(a - b) for finite a and b: of the difference itself where it stays
 * within float, else of the difference of the wrapped angles (the same
 * angle modulo 2 pi). */
static float wrap_diff(float a, float b)
{
    const float d = a - b;
    return snake_wrap_angle(fw_finite(d) ? d : snake_wrap_angle(a) - snake_wrap_angle(b));
}

/* (once per new SCP: cold, see FW_COLD) */
FW_COLD snake_status_t snake_dirctl_frame(snake_dirctl_t *dc, float psi_last, float psi_body,
                                          float theta_bar, float theta_v, float theta_ref,
                                          float *psi_out)
{
    float pending, predicted, err, d, d_sat, integ, off, lim;
    if (dc == NULL || psi_out == NULL) return SNAKE_E_NULL;
    if (!fw_finite(0.0f * psi_last + 0.0f * psi_body + 0.0f * theta_bar + 0.0f * theta_v +
                   0.0f * theta_ref)) {
        return SNAKE_E_NONFINITE; /* one of them (0 x, as check_config) */
    }
    /* Frames outside [-pi, pi] and a state corrupted behind the API (its
     * configuration outside snake_dirctl_init's ranges, NaN included, or
     * |I| > i_limit) are refused, not propagated. */
    if (!(fabsf(psi_last) <= SNAKE_PI) || !(fabsf(psi_body) <= SNAKE_PI) ||
        check_config(&dc->cfg) != SNAKE_OK || !(fabsf(dc->integ) <= dc->cfg.i_limit)) {
        return SNAKE_E_RANGE;
    }
    /* The turn already laid ahead of the body, and the heading it will give:
     * the robot's offset from the virtual snake now, less the part of the
     * pending turn the robot will not make. */
    pending = fold(psi_last - psi_body); /* both are stored frames */
    predicted = psi_last + wrap_diff(theta_bar, theta_v) - (1.0f - dc->cfg.turn_gain) * pending;
    err = wrap_diff(theta_ref, theta_bar);
    d = dc->cfg.k / dc->cfg.turn_gain * snake_wrap_angle(theta_ref + dc->integ - predicted);
    d_sat = clampf(d, dc->cfg.max_turn);
    /* Anti-windup on the frames: the new frame stays within
     * SNAKE_DIRCTL_OFFSET_TURNS max_turn of theta_ref + I. A robot that
     * does not follow the curve (concertina: g << 1) would otherwise see
     * predicted ~ theta_bar forever and wind the frames round. */
    off = snake_wrap_angle(psi_last + d_sat - theta_ref - dc->integ);
    lim = SNAKE_DIRCTL_OFFSET_TURNS * dc->cfg.max_turn;
    if (fabsf(off) > lim) d_sat = clampf(d_sat + clampf(off, lim) - off, dc->cfg.max_turn);
    integ = dc->integ;
    /* Anti-windup: integrate only while the frame follows its target and the
     * error is small (a turn in progress is not a steady offset). */
    if (d_sat == d && fabsf(err) < dc->cfg.i_band) {
        integ = clampf(integ + dc->cfg.k_i * err, dc->cfg.i_limit);
    }
    dc->integ = integ;
    dc->pending = pending;
    *psi_out = fold(psi_last + d_sat); /* |d_sat| <= max_turn <= pi/2 */
    return SNAKE_OK;
}

FW_COLD snake_status_t fw_dirctl_observe_view(const snake_curve_t *c, uint16_t dropped,
                                              uint16_t count, float last, const snake_vsnake_t *vs,
                                              float *theta_v, float *psi_body)
{
    float ref, sum_t = 0.0f, sum_p = 0.0f;
    uint16_t k, n;
    n = vs->n_links;
    if (n == 0u || count == 0u) return SNAKE_E_EMPTY;
    if (n < 2u || n > SNAKE_MAX_LINKS || count > SNAKE_CURVE_CAPACITY ||
        c->first >= SNAKE_CURVE_CAPACITY || dropped >= SNAKE_CURVE_CAPACITY) {
        return SNAKE_E_RANGE;
    }
    ref = vs->theta[n - 1u];
    for (k = 0; k <= n; ++k) {
        uint16_t idx = 0u;
        if (vs->inside[k]) {
            const float s = vs->s[k] - (float)dropped;
            if (!(s >= 0.0f && s < (float)count)) return SNAKE_E_NONFINITE; /* NaN too */
            idx = (uint16_t)s;
        }
        if (k < n) sum_t += fold(vs->theta[k] - ref);
        sum_p += fold(c->scp[(c->first + dropped + idx) % SNAKE_CURVE_CAPACITY].psi - last);
    }
    if (!fw_finite(ref + last + sum_t + sum_p)) return SNAKE_E_NONFINITE;
    *theta_v = fold(ref + sum_t / (float)n); /* the means lie in [-pi, pi] */
    *psi_body = fold(last + sum_p / (float)(n + 1u));
    return SNAKE_OK;
}

FW_COLD snake_status_t snake_dirctl_observe(const snake_curve_t *c, const snake_vsnake_t *vs,
                                            float *theta_v, float *psi_body)
{
    if (c == NULL || vs == NULL || theta_v == NULL || psi_body == NULL) return SNAKE_E_NULL;
    if (vs->n_links == 0u || c->count == 0u) return SNAKE_E_EMPTY;
    if (c->count > SNAKE_CURVE_CAPACITY || c->first >= SNAKE_CURVE_CAPACITY) return SNAKE_E_RANGE;
    return fw_dirctl_observe_view(c, 0u, c->count,
                                  c->scp[(c->first + c->count - 1u) % SNAKE_CURVE_CAPACITY].psi, vs,
                                  theta_v, psi_body);
}
