/* SPDX-License-Identifier: MIT
 * config.h - compile-time sizes of the controller. Override with -D.
 *
 * Every buffer in the firmware is sized from these; nothing is allocated at
 * run time. Runtime values (the number of links N, the number of SCPs in a
 * gait segment) are checked against them and rejected with SNAKE_E_RANGE.
 */
#ifndef SNAKE_CONFIG_H
#define SNAKE_CONFIG_H

/* Largest number of links N of the (virtual) snake. N joints = N - 1. */
#ifndef SNAKE_MAX_LINKS
#define SNAKE_MAX_LINKS 64
#endif

/* Capacity of the ring buffer of shape control points in one shape curve. */
#ifndef SNAKE_CURVE_CAPACITY
#define SNAKE_CURVE_CAPACITY 64
#endif

/* Largest number of SCPs j in one gait segment. */
#ifndef SNAKE_GAIT_MAX_SCPS
#define SNAKE_GAIT_MAX_SCPS 16
#endif

#define SNAKE_MAX_JOINTS (SNAKE_MAX_LINKS - 1)

#if SNAKE_MAX_LINKS < 2
#error "SNAKE_MAX_LINKS must be at least 2"
#endif
#if SNAKE_CURVE_CAPACITY < 3
#error "SNAKE_CURVE_CAPACITY must be at least 3"
#endif

#endif /* SNAKE_CONFIG_H */
