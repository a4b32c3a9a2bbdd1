/* SPDX-License-Identifier: MIT
 * adaptive_robot.h - the test harness's synthetic robot of snake_adaptive.elf
 * (not part of what flies, docs/target.md): the virtual snake itself
 * (perfect tracking) in a field of pegs of about 8 per m^2 (a jittered grid,
 * one peg per 0.354 m cell, radius 0.03 to 0.07 m, from x = -1.5 m on). Each
 * tick it writes into the controller's inputs (adaptive_ctrl.h) what a robot
 * would send: one JOINT_FB_i per joint (the angle of the last reference,
 * fresh counters) and an IMU frame (the head link's yaw); the links whose
 * capsule (radius 0.03 m) overlaps a peg (contact at the closest point) and,
 * on a scan tick, the pegs within 1 m ahead of the head (the range sensor).
 */
#ifndef ADAPTIVE_ROBOT_H
#define ADAPTIVE_ROBOT_H

#include <stdint.h>
#include "adaptive_ctrl.h"

/* The frames of tick k (k >= 1) into adaptive_frames.rx; returns their count. */
uint32_t robot_frames(uint32_t k);

/* The contacts of the virtual body with the pegs into adaptive_ct. */
void robot_sense(void);

/* The range scan ahead of the head into adaptive_sc. */
void robot_scan(void);

#endif /* ADAPTIVE_ROBOT_H */
