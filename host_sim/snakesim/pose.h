/* SPDX-License-Identifier: MIT
 * pose.h - snakesim's side of the body pose estimator (snake/env_pose.h,
 * docs/pose.md): with --pose-log FILE, every control tick feeds the
 * estimator what the robot would measure at t - the joint angles and
 * speeds, the head link's yaw and yaw rate (an IMU on link N, as the bus
 * plant's, sim_bus.h), the sensed contacts of env.h - and writes its
 * estimate. It never reads the model's positions; it changes nothing else
 * in the run (the controller does not see it).
 *
 * Noise on the estimator's inputs only: --imu-noise (Gaussian, sigma) and
 * --imu-bias on the yaw, --pose-joint-noise on each joint angle, seeded
 * with --imu-seed. The rates (dphi_i, the yaw rate) are noise free.
 * The estimator's ground model: the run's Coulomb coefficients (or
 * --pose-mu-t / --pose-mu-n, to measure a wrong one), link mass
 * and half length, the model's eps; its start: at rest, centre of mass at
 * the origin (the model's initial state).
 *
 * FILE's columns: t, px, py, vx, vy (centre of mass, m, m/s), theta_bar,
 * x_1..x_N, y_1..y_N (link centres), theta_1..theta_N (rad), contacts
 * (the contacts given to it), status (0, or the refusal's snake_status_t).
 */
#ifndef SNAKE_SIM_POSE_H
#define SNAKE_SIM_POSE_H

#include <stddef.h>
#include <stdint.h>

#include "env.h"
#include "model.h"
#include "options.h"
#include "sim_out.h"
#include "snake/env_pose.h"

typedef struct {
    int on;
    snake_pose_t est;
    sim_out_t out;
    uint64_t rng;
    double imu_noise, imu_bias, joint_noise;
    long refused; /* updates the estimator refused */
} snake_sim_pose_t;

/* The estimator for o and p (no file yet). SNAKE_OK (off without
 * --pose-log); SNAKE_E_RANGE with the line in err (refused configuration,
 * or FILE is also --csv / --curve-csv). */
snake_status_t snake_sim_pose_setup(snake_sim_pose_t *s, const snake_sim_opts_t *o,
                                    const snake_model_params_t *p, char *err, size_t errlen);

/* Opens FILE and writes its header. SNAKE_OK; SNAKE_E_IO with the line. */
snake_status_t snake_sim_pose_open(snake_sim_pose_t *s, const snake_sim_opts_t *o, char *err,
                                   size_t errlen);

/* One tick at t: the measurements of state x (and e's sensed contacts
 * when e->on), the update, the row. No-op when off. */
void snake_sim_pose_tick(snake_sim_pose_t *s, const snake_sim_opts_t *o,
                         const snake_model_params_t *p, const snake_sim_env_t *e, const double *x,
                         double t);

/* SNAKE_E_IO with "writing 'FILE' failed: ..." once a write failed. */
snake_status_t snake_sim_pose_status(snake_sim_pose_t *s, char *err, size_t errlen);

/* Finish (commit) or abort FILE. close: SNAKE_OK or SNAKE_E_IO with the line. */
snake_status_t snake_sim_pose_close(snake_sim_pose_t *s, char *err, size_t errlen);
void snake_sim_pose_abort(snake_sim_pose_t *s);

#endif /* SNAKE_SIM_POSE_H */
