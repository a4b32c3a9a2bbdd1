/* SPDX-License-Identifier: MIT
 * joint_ctrl.h - the joint controller (15) and the joint-limit clamp.
 *
 * u_i = k_p (phi_ref_i - phi_i) - k_d dphi_i, saturated to |u_i| <= u_max.
 * The derivative acts on the measured joint speed only (phi_ref' = 0 in (15)).
 */
#ifndef SNAKE_JOINT_CTRL_H
#define SNAKE_JOINT_CTRL_H

#include <stdint.h>
#include "snake/config.h"
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float kp;    /* N m / rad, >= 0 */
    float kd;    /* N m s / rad, >= 0 */
    float u_max; /* N m, > 0 */
} snake_jc_config_t;

snake_status_t snake_jc_config_check(const snake_jc_config_t *cfg);

/* Torques for n_joints joints (1 .. SNAKE_MAX_JOINTS). Any non-finite input:
 * SNAKE_E_NONFINITE and u is left unchanged. Finite inputs whose products
 * overflow float are evaluated scaled, so u saturates on the side of the
 * exact value (and is exact to float where that lies within +-u_max). */
snake_status_t snake_jc_torques(const snake_jc_config_t *cfg, uint16_t n_joints,
                                const float *phi_ref, const float *phi, const float *phi_dot,
                                float *u);

/* Clamp n references to [-limit, limit] in place (limit > 0). Returns
 * SNAKE_E_NONFINITE, without touching any value, if one is NaN/inf. */
snake_status_t snake_clamp_refs(float limit, uint16_t n, float *phi_ref);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_JOINT_CTRL_H */
