/* SPDX-License-Identifier: MIT
 * model_demo.h - a stand-in joint controller for exercising the model on its
 * own (tests, benchmark, step-size study): serpenoid joint references
 *   phi_ref_i(t) = alpha sin(omega t + (i-1) delta) + offset,  i = 1..N-1
 * (the wave travels from head to tail, so the robot moves towards its head)
 * tracked by the joint PD law (15) u_i = kp (phi_ref_i - phi_i) - kd dphi_i.
 * The project's real controller is the firmware library; this is only load.
 *
 * Why not the firmware's snake_serpenoid_* (snake/gait.h), which snakesim
 * and can_sendtest use: this load runs the model up to N = 128 links in
 * double (bench-model times N = 100), the firmware's gait is float and
 * capped at SNAKE_MAX_JOINTS (63); and libsnakemodel.so, which carries
 * this load, stays free of firmware objects. This is the one other copy of
 * the formula on the host (model_study uses snake_demo_refs).
 */
#ifndef SNAKE_SIM_MODEL_DEMO_H
#define SNAKE_SIM_MODEL_DEMO_H

#include "model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double alpha;  /* rad */
    double omega;  /* rad/s */
    double delta;  /* rad */
    double offset; /* rad */
    double kp;     /* N m/rad */
    double kd;     /* N m s/rad */
} snake_demo_ctrl_t;

/* alpha = 30 deg, omega = 70 deg/s, delta = 40 deg, offset = 0,
 * kp = SNAKE_SIM_DEFAULT_KP, kd = SNAKE_SIM_DEFAULT_KD. */
void snake_demo_ctrl_default(snake_demo_ctrl_t *c);

/* ref[0..n_joints-1] (rad) at time t (s), unclamped. SNAKE_E_NULL;
 * SNAKE_E_RANGE for n_joints outside 1..SNAKE_SIM_MAX_LINKS-1. */
snake_status_t snake_demo_refs(const snake_demo_ctrl_t *c, int n_joints, double t, double *ref);

/* u[N-1] from the serpenoid references at time t and the state x. */
snake_status_t snake_demo_torques(const snake_demo_ctrl_t *c, const snake_model_params_t *p,
                                  double t, const double *x, double *u);

/* Closed-loop run from x (in/out, 2N+4) for `periods` control periods of
 * length dt_ctrl, each integrated in `substeps` physics steps with u held.
 * Returns a model.h status, snake_status_t (the run stops at the first error). */
snake_status_t snake_demo_run(const snake_demo_ctrl_t *c, const snake_model_params_t *p, int method,
                              double dt_ctrl, int substeps, long periods, double *x);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_SIM_MODEL_DEMO_H */
