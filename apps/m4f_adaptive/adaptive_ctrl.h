/* SPDX-License-Identifier: MIT
 * adaptive_ctrl.h - what flies of the adaptive controller image
 * (apps/m4f_adaptive): the head controller of a 20-link snake, the
 * environment-adaptive generator (snake/envmap.h) with its pose estimate
 * behind the controller node of the bus (snake/ctrl_node.h), its references
 * out through a CAN port. Both images link it: snake_adaptive.elf (with the
 * test harness: the synthetic robot, adaptive_robot.h, and the semihosting
 * output, adaptive_main.c) and snake_adaptive_flight.elf (flight_main.c: the
 * same controller with its inputs from a driver's receive buffers, no
 * harness; its flash is the controller's figure, docs/target.md).
 *
 * A tick's inputs (written before adaptive_tick, by the harness or by the
 * drivers): adaptive_frames.rx[0 .. n_rx - 1] the classic frames received
 * (JOINT_FB_i, IMU); adaptive_ct the contacts (link 1..NL, s in m along the
 * link from its middle, side +-1); adaptive_sc, read on a scan tick (every
 * 10th), the range scan (forward and lateral in m in the head's frame,
 * radius in m). Output: phi[0 .. NJ - 1] in rad and the frames sent through
 * the port.
 */
#ifndef ADAPTIVE_CTRL_H
#define ADAPTIVE_CTRL_H

#include <stdint.h>
#include "snake/ctrl_node.h"
#include "snake/envmap.h"

#define ADAPT_NL     20u
#define ADAPT_NJ     (ADAPT_NL - 1u)
#define ADAPT_LINK   0.2f
#define ADAPT_SCAN_N 16u
#define ADAPT_N_RX   (ADAPT_NJ + 1u)

typedef struct {
    uint16_t link[ADAPT_NL];
    float s[ADAPT_NL], side[ADAPT_NL];
    uint16_t n;
} adaptive_contacts_t;

typedef struct {
    float fwd[ADAPT_SCAN_N], lat[ADAPT_SCAN_N], r[ADAPT_SCAN_N];
    uint16_t n;
} adaptive_scan_t;

/* The tick's frames: those received (as a classic controller receives them),
 * all read before the first of those sent is written (adaptive_tick), so the
 * two share their storage. */
typedef union {
    snake_can_frame_t rx[ADAPT_N_RX];
    snake_canfd_frame_t tx[SNAKE_CN_MAX_FRAMES];
} adaptive_frames_t;

/* The controller's state and inputs (adaptive_ctrl.c), each its own object
 * with its own address: gathered in one struct they cost the LTO image about
 * 260 B of flash in offset arithmetic (the generator's state is 5 KB). */
extern snake_env_t adaptive_env;
extern snake_cn_t adaptive_cn;
extern adaptive_frames_t adaptive_frames;
extern adaptive_contacts_t adaptive_ct;
extern adaptive_scan_t adaptive_sc;

/* The generator and the node as configured for the peg field (apex mode,
 * contact feedback, the escape; lateral undulation at 0.3 m/s). 0 on success. */
int adaptive_setup(void);

/* One control tick (see above; scan nonzero on a scan tick). Returns nonzero
 * when a call was refused; *n_sent the frames handed to the port. */
int adaptive_tick(uint32_t n_rx, int scan, const snake_can_port_t *port, float *phi,
                  uint32_t *n_sent);

/* 1 when every reference is finite and within the joint limit. */
int adaptive_refs_ok(const float *phi);

#endif /* ADAPTIVE_CTRL_H */
