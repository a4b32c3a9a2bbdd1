/* SPDX-License-Identifier: MIT
 * bus_internal.h - what the bus nodes (firmware/src/bus/) share beyond
 * their public headers. Not part of the public API: no argument checks.
 */
#ifndef SNAKE_BUS_INTERNAL_H
#define SNAKE_BUS_INTERNAL_H

#include "snake/can_bus.h"

/* snake_can_decode_fb of a frame whose ID snake_can_bus_classify has found
 * to be JOINT_FB_joint of a valid cfg: its remaining checks (a classical
 * 8-byte frame: SNAKE_E_RANGE otherwise; State <= SNAKE_JN_STATE_MAX) and
 * the decoding into *fb, the same status and *fb as snake_can_decode_fb. */
snake_status_t fw_can_decode_fb_joint(const snake_canfd_frame_t *frame, uint8_t joint,
                                      snake_can_fb_t *fb);

#endif /* SNAKE_BUS_INTERNAL_H */
