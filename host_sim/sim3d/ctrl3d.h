/* SPDX-License-Identifier: MIT
 * ctrl3d.h - the firmware's 3-D controller in snakesim3d: the motion
 * generator (undulation, sidewinding: snake_mg3_*) or the deformed curve of
 * lateral rolling (snake_gait3_rolling_scps, snake_deform3_*), set up from
 * the options and stepped once per control tick.
 */
#ifndef SNAKE_CTRL3D_H
#define SNAKE_CTRL3D_H

#include <stddef.h>

#include "snake/gait3d.h"
#include "snake/motion3d.h"
#include "snake/steer3d.h"
#include "options3d.h"

typedef struct {
    snake3d_scenario_t sc;
    int n;                     /* links */
    float link;                /* link length, m */
    float dt;                  /* control period, s */
    double turn_at, turn_to;   /* heading reference turn_to (rad) from turn_at (s) ... */
    double turn2_at, turn2_to; /* ... and turn2_to from turn2_at; 0 before turn_at */
    int conical, pi_on;        /* rolling: the conical arc; its heading PI on */
    snake_cone3_t cone;
    snake_hdg_pi_t pi;
    snake_mg3_t mg;
    snake_deform3_t deform;
    snake_roll3_t roll;
} snake3d_ctrl_t;

/* Sets c up from o. SNAKE_OK; else the firmware's refusal, with one line in
 * err[errlen] naming the option(s) it refused ("--steer 0.6: ..."). The
 * rolling gait's parameters are checked here, once, so a refused one is
 * exit 2 and not a run of held references. */
snake_status_t snake3d_ctrl_init(snake3d_ctrl_t *c, const snake3d_opts_t *o, char *err,
                                 size_t errlen);

/* The references of the tick at time t (s) for the measured heading (rad):
 * N - 1 yaw and pitch references. The conical arc's cone is the heading
 * PI's output (when on), computed from this tick's heading. On a refusal the outputs are left as
 * they were (the firmware keeps its previous references). */
snake_status_t snake3d_ctrl_tick(snake3d_ctrl_t *c, double t, double heading, float *yaw_ref,
                                 float *pitch_ref);

#endif /* SNAKE_CTRL3D_H */
