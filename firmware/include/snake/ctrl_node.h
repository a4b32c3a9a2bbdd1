/* SPDX-License-Identifier: MIT
 * ctrl_node.h - the head controller's view of the bus: what the motion
 * generator may know of the robot comes only from JOINT_FB_i and IMU
 * frames (snake/can_bus.h), and its references go out through the one
 * transmit schedule (snake/can_tx.h) plus CTRL_HEALTH. Caller-owned, no heap.
 *
 * Per control tick: snake_cn_rx for every received frame; snake_cn_estimate
 * for the heading theta_bar to give the motion generator; the generator's
 * step; snake_cn_publish for the tick's frames.
 *
 * Heading (the directional controller (18)'s theta_bar): theta_N = the IMU
 * yaw, theta_i = theta_{i+1} + phi_i for i = N-1 .. 1 with phi_i the
 * measured angle of JOINT_FB_i, theta_bar = (1/N) sum theta_i (rad).
 * Staleness is counted in controller ticks since the last fresh frame (a
 * new FbCounter / ImuCounter; duplicates do not count): a joint whose
 * feedback is fb_stale_ticks or more old (or never came) is STALE and its
 * last sent reference is used as phi_i; the IMU is stale at imu_stale_ticks.
 * A stale IMU freezes the directional correction: with the relative
 * reading of (18) (dir_relative = 1) the estimate returned is theta_ref, so
 * new SCP frames add no turn; with the absolute reading it is
 * theta_ref - e_last, e_last being the last correction theta_ref - theta_bar
 * made with a fresh IMU (0 before the first), so the frame angle is held.
 * All is reported in CTRL_HEALTH (DIR_FROZEN, IMU_STALE, FB_STALE, NStale,
 * FirstStale, ImuAge, FbAgeMax, HeadingEst).
 * A duplicate frame (same counter as the last taken) is not fresh.
 *
 * CTRL_HEALTH goes out on the STATUS period (t % status_every == 0) and at
 * once when its flags change, after the schedule's frames. With fd set,
 * the tick's references go out as JOINT_REF_FD_h frames instead of JOINT_REF_g.
 */
#ifndef SNAKE_CTRL_NODE_H
#define SNAKE_CTRL_NODE_H

#include <stddef.h>
#include <stdint.h>
#include "snake/can_bus.h"
#include "snake/can_tx.h"
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SNAKE_CN_DEFAULT_STALE_TICKS 5u

/* Joints a node can hold: a build-time bound (default the protocol's
 * SNAKE_CAN_MAX_JOINTS, at most that) sizing the arrays below and the
 * publish buffer; a configuration for more joints is refused. */
#ifndef SNAKE_CN_MAX_JOINTS
#define SNAKE_CN_MAX_JOINTS SNAKE_CAN_MAX_JOINTS
#endif
#if SNAKE_CN_MAX_JOINTS < 1 || SNAKE_CN_MAX_JOINTS > SNAKE_CAN_MAX_JOINTS
#error "SNAKE_CN_MAX_JOINTS must be 1 .. SNAKE_CAN_MAX_JOINTS"
#endif
/* Frames of one publish: the reference groups, STATUS, HEARTBEAT, CTRL_HEALTH. */
#define SNAKE_CN_MAX_FRAMES ((SNAKE_CN_MAX_JOINTS + 2u) / 3u + 3u)

typedef struct {
    snake_can_tx_config_t tx; /* base id, n_joints = N - 1, period, STATUS/HEARTBEAT periods */
    uint8_t fb_stale_ticks;   /* >= 1 */
    uint8_t imu_stale_ticks;  /* >= 1 */
    uint8_t fd;               /* 1: references as CAN FD frames */
    uint8_t lockstep;         /* 1: sets the LOCKSTEP flag of CTRL_HEALTH (information only) */
    uint8_t dir_relative;     /* 1: the relative reading of (18) (default), 0: absolute */
} snake_cn_config_t;

typedef struct {
    snake_cn_config_t cfg;
    snake_can_tx_t tx;
    float fb_phi[SNAKE_CN_MAX_JOINTS]; /* last measured angles (rad) */
    float fb_torque[SNAKE_CN_MAX_JOINTS];
    float last_ref[SNAKE_CN_MAX_JOINTS]; /* references of the last published tick */
    uint8_t fb_age[SNAKE_CN_MAX_JOINTS]; /* ticks since a fresh feedback (255: never / long) */
    uint8_t fb_counter[SNAKE_CN_MAX_JOINTS];
    uint8_t fb_state[SNAKE_CN_MAX_JOINTS];
    uint8_t fb_have[SNAKE_CN_MAX_JOINTS];
    float imu_yaw, imu_rate;
    uint8_t imu_age, imu_counter, imu_have;
    float e_last;              /* last correction with a fresh IMU */
    snake_can_health_t health; /* of the last estimate */
    uint8_t health_sent_flags; /* 0xFF before the first */
    uint32_t fb_frames, imu_frames, dup_frames, bad_frames;
} snake_cn_t;

/* c = n_links links (2 .. SNAKE_CN_MAX_JOINTS + 1) on the default base, 10 ms, staleness 5
 * ticks, classical CAN, relative (18). SNAKE_E_NULL; SNAKE_E_RANGE (c untouched). */
snake_status_t snake_cn_config_default(snake_cn_config_t *c, uint16_t n_links);

/* Start: no feedback, no IMU (both stale). SNAKE_E_NULL; SNAKE_E_RANGE for
 * a bad configuration (base beyond SNAKE_CAN_BUS_MAX_BASE_ID, more than
 * SNAKE_CN_MAX_JOINTS joints, staleness 0,
 * fd, lockstep or dir_relative > 1). cn untouched on failure. */
snake_status_t snake_cn_init(snake_cn_t *cn, const snake_cn_config_t *c);

/* One received frame: JOINT_FB_i and IMU are taken (SNAKE_OK), others are
 * SNAKE_E_NOT_FOUND, malformed ones SNAKE_E_RANGE (counted in bad_frames). */
snake_status_t snake_cn_rx(snake_cn_t *cn, const snake_canfd_frame_t *frame);

/* 1 if every joint's feedback and the IMU arrived fresh since the last
 * publish with FbCounter = tick mod 16 and ImuCounter = tick mod 256 (the
 * lockstep test), else 0 (also for a node corrupted as below). */
int snake_cn_have_tick(const snake_cn_t *cn, uint32_t tick);

/* theta_bar for this tick (rad, wrapped to (-pi, pi]) given theta_ref
 * (rad), with the freeze above; fills cn->health. SNAKE_E_NULL;
 * SNAKE_E_NONFINITE for a non-finite theta_ref; SNAKE_E_RANGE for a node
 * corrupted behind the API (its joint count outside 1 .. 63 or not the
 * schedule's, a STATUS period of 0); nothing changed on failure. */
snake_status_t snake_cn_estimate(snake_cn_t *cn, float theta_ref, float *theta_bar);

/* The tick's frames: the schedule's (snake_can_tx_build: references, STATUS,
 * HEARTBEAT; references as FD frames when cfg.fd) and CTRL_HEALTH when due,
 * into out[0..cap-1], *n_out; phi_ref[0..n_joints-1] is kept as last_ref;
 * ages +1. cap >= SNAKE_CN_MAX_FRAMES. Refused (nothing changed) as
 * snake_can_tx_build is, and SNAKE_E_RANGE for a small cap or a corrupted
 * node (as snake_cn_estimate). */
snake_status_t snake_cn_publish(snake_cn_t *cn, const float *phi_ref, uint16_t n_joints,
                                uint8_t mode, snake_status_t step_status, snake_canfd_frame_t *out,
                                size_t cap, size_t *n_out);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_CTRL_NODE_H */
