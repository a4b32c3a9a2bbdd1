/* SPDX-License-Identifier: MIT
 * robot3d.h - the MuJoCo robot of snakesim3d: the model built from the
 * MJCF of mjcf3d.h, its links and joints bound by name, and what the closed
 * loop reads from it and applies to it.
 */
#ifndef SNAKE_ROBOT3D_H
#define SNAKE_ROBOT3D_H

#include <stddef.h>

#include <mujoco/mujoco.h>

#include "snake/config.h"
#include "snake/joint_ctrl.h"
#include "mjcf3d.h"

typedef struct {
    const mjModel *m;
    int n, nj; /* links, joints (n - 1) */
    int body[SNAKE_MAX_LINKS];
    int yaw_q[SNAKE_MAX_JOINTS], yaw_v[SNAKE_MAX_JOINTS]; /* qpos / qvel addresses */
    int pitch_q[SNAKE_MAX_JOINTS], pitch_v[SNAKE_MAX_JOINTS];
    double link_yaw[SNAKE_MAX_LINKS]; /* unwrapped */
} snake3d_robot_t;

/* MuJoCo's warnings are counted and the last one kept, instead of being
 * printed and appended to MUJOCO_LOG.TXT in the working folder: the run's
 * one line on a divergence quotes it, a finished run's summary counts them. */
void snake3d_mujoco_quiet(void);

/* The last warning kept ("" if none) and how many came (count may be NULL)
 * since the last call; then forgets them. */
const char *snake3d_mujoco_warnings(long *count);

/* The model of p, compiled by MuJoCo; NULL with one line in err[errlen]. */
mjModel *snake3d_model_load(const snake_mjcf_params_t *p, char *err, size_t errlen);

/* Binds r to the n links "link1".."linkN" and joints "yawI" / "pitchI" of
 * m. 0; -1 if one is missing. */
int snake3d_robot_bind(snake3d_robot_t *r, const mjModel *m, int n);

/* The heading: the mean of the link yaw angles, each unwrapped (continuous
 * in time from one call to the next). */
double snake3d_robot_heading(snake3d_robot_t *r, const mjData *d);

/* The centre of mass of the links (equal masses). */
void snake3d_robot_com(const snake3d_robot_t *r, const mjData *d, double c[3]);

/* Roll of the middle link about its own axis: the angle of its z axis from
 * the vertical plane through the link. */
double snake3d_robot_mid_roll(const snake3d_robot_t *r, const mjData *d);

/* The firmware's joint controller (15) on both channels, the torques set as
 * generalised forces of the hinges (qfrc_applied). 0; -1 if the controller
 * refuses the joint state (non-finite). */
int snake3d_robot_torques(const snake3d_robot_t *r, mjData *d, const snake_jc_config_t *jc,
                          const float *yaw_ref, const float *pitch_ref);

/* 1 if the state is sound: qpos and qvel finite, |qvel| <= 1e3 and no
 * bad-acceleration warning from MuJoCo; else 0 (the run diverged). */
int snake3d_state_ok(const mjModel *m, const mjData *d);

#endif /* SNAKE_ROBOT3D_H */
