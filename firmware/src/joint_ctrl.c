/* SPDX-License-Identifier: MIT
 * joint_ctrl.c - the joint PD controller (15) and the reference clamp.
 */
#include "snake/joint_ctrl.h"
#include "fw_internal.h"

snake_status_t snake_jc_config_check(const snake_jc_config_t *cfg)
{
    if (cfg == NULL) return SNAKE_E_NULL;
    if (!fw_finite(cfg->kp) || !fw_finite(cfg->kd) || !fw_finite(cfg->u_max))
        return SNAKE_E_NONFINITE;
    if (cfg->kp < 0.0f || cfg->kd < 0.0f || !(cfg->u_max > 0.0f)) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

/* x y 2^-130, finite for any finite x, y: a factor of magnitude < 1 cannot
 * overflow the product, so only two large factors are scaled first (a small
 * one scaled would underflow and lose the term). */
static float prod_scaled(float x, float y)
{
    const float s65 = 2.71050543e-20f; /* 2^-65 */
    if (fabsf(x) >= 1.0f && fabsf(y) >= 1.0f) return (x * s65) * (y * s65);
    return (x * y) * s65 * s65;
}

/* (15) where a term or the result overflowed float (inf, or inf - inf = NaN):
 * first at half scale (ref - phi itself may overflow); if a half term still
 * overflows, half of it scaled by 2^-130, which stays finite for finite
 * inputs (a term lost to underflow there is negligible beside the one that
 * overflowed). Saturated on the exact side, else returned scaled back. */
static float overflowed(const snake_jc_config_t *cfg, float ref, float phi, float phi_dot)
{
    const float s65 = 2.71050543e-20f, two65 = 3.68934881e19f;
    const float e_h = 0.5f * ref - 0.5f * phi;
    /* Half of kd phi_dot by halving its larger factor: exact unless both are
     * subnormal, where the product underflows to zero anyway. */
    const int kd_big = fabsf(cfg->kd) >= fabsf(phi_dot);
    const float kd_h = kd_big ? 0.5f * cfg->kd : cfg->kd, w_h = kd_big ? phi_dot : 0.5f * phi_dot;
    float v = cfg->kp * e_h - kd_h * w_h, lim = 0.5f * cfg->u_max, back = 1.0f;
    if (!fw_finite(v)) {
        v = prod_scaled(cfg->kp, e_h) - prod_scaled(kd_h, w_h);
        lim *= s65 * s65;
        back = two65;
    }
    if (v > lim) return cfg->u_max;
    if (v < -lim) return -cfg->u_max;
    return 2.0f * (v * back) * back;
}

snake_status_t snake_jc_torques(const snake_jc_config_t *cfg, uint16_t n_joints,
                                const float *phi_ref, const float *phi, const float *phi_dot,
                                float *u)
{
    uint16_t i;
    snake_status_t st = snake_jc_config_check(cfg);
    if (st != SNAKE_OK) return st;
    if (phi_ref == NULL || phi == NULL || phi_dot == NULL || u == NULL) return SNAKE_E_NULL;
    if (n_joints < 1u || n_joints > SNAKE_MAX_JOINTS) return SNAKE_E_RANGE;
    /* Check everything first so a bad sample leaves u as it was. */
    for (i = 0; i < n_joints; ++i) {
        if (!fw_finite(phi_ref[i]) || !fw_finite(phi[i]) || !fw_finite(phi_dot[i])) {
            return SNAKE_E_NONFINITE;
        }
    }
    for (i = 0; i < n_joints; ++i) {
        float v = cfg->kp * (phi_ref[i] - phi[i]) - cfg->kd * phi_dot[i];
        if (!fw_finite(v)) v = overflowed(cfg, phi_ref[i], phi[i], phi_dot[i]);
        if (v > cfg->u_max) v = cfg->u_max;
        if (v < -cfg->u_max) v = -cfg->u_max;
        u[i] = v;
    }
    return SNAKE_OK;
}

snake_status_t snake_clamp_refs(float limit, uint16_t n, float *phi_ref)
{
    uint16_t i;
    if (phi_ref == NULL) return SNAKE_E_NULL;
    if (!fw_finite(limit)) return SNAKE_E_NONFINITE;
    if (!(limit > 0.0f) || n > SNAKE_MAX_JOINTS) return SNAKE_E_RANGE;
    for (i = 0; i < n; ++i) {
        if (!fw_finite(phi_ref[i])) return SNAKE_E_NONFINITE;
    }
    for (i = 0; i < n; ++i) {
        if (phi_ref[i] > limit) phi_ref[i] = limit;
        if (phi_ref[i] < -limit) phi_ref[i] = -limit;
    }
    return SNAKE_OK;
}
