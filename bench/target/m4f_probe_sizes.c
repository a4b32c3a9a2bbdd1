/* SPDX-License-Identifier: MIT
 * m4f_probe_sizes.c - compiled (never linked) by make bench-target so that
 * arm-none-eabi-nm -S reads the sizes of the caller-owned state types for a
 * given SNAKE_MAX_LINKS off the symbol sizes: one array of sizeof(T) bytes
 * per type, named m4f_sizeof_<type>.
 */
#include "snake/can_msg.h"
#include "snake/motion.h"

char m4f_sizeof_snake_mg_t[sizeof(snake_mg_t)];
char m4f_sizeof_snake_curve_t[sizeof(snake_curve_t)];
char m4f_sizeof_snake_vsnake_t[sizeof(snake_vsnake_t)];
char m4f_sizeof_snake_gait_t[sizeof(snake_gait_t)];
char m4f_sizeof_snake_deform_t[sizeof(snake_deform_t)];
char m4f_sizeof_snake_can_cfg_t[sizeof(snake_can_cfg_t)];
