/* SPDX-License-Identifier: MIT
 * systick.h - the 100 Hz control tick on SysTick and the measurement helpers
 * the target programs share (mps2-an386 under QEMU; the CPU and SysTick's
 * processor clock run at 25 MHz).
 *
 * Measuring: under qemu-system-arm -icount shift=0 the virtual clock counts
 * executed instructions (1 ns each), so one SysTick count at 25 MHz is 40
 * instructions, independent of the host's load. m4f_calib_loop(n) executes
 * exactly 2 n instructions, for a program to check that conversion. The
 * stack helpers paint the unused stack and find its high-water mark.
 *
 * Owns SysTick_Handler (it counts the ticks). Not for a board's production
 * image: the painting walks the whole stack region each tick.
 */
#ifndef SNAKE_M4F_SYSTICK_H
#define SNAKE_M4F_SYSTICK_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define M4F_CPU_HZ  25000000u
#define M4F_TICK_HZ 100u
/* SysTick's current value (counts down from M4F_CPU_HZ / M4F_TICK_HZ - 1). */
#define M4F_SYST_CVR (*(volatile uint32_t *)0xE000E018u)

/* Start SysTick at M4F_TICK_HZ with its interrupt (the tick count restarts
 * at 0) / stop it. */
void m4f_systick_start(void);
void m4f_systick_stop(void);

/* Ticks fired since m4f_systick_start. */
uint32_t m4f_systick_ticks(void);

/* Counts elapsed between two readings a (first) and b of M4F_SYST_CVR;
 * exact while less than one period lies between them. */
uint32_t m4f_systick_elapsed(uint32_t a, uint32_t b);

/* Sleep until k ticks have fired (race-free: PRIMASK set around the check;
 * WFI still wakes on the pending interrupt). */
void m4f_wait_tick(uint32_t k);

/* Exactly 2 n instructions (subs, bne); n >= 1. Returns 0. */
uint32_t m4f_calib_loop(uint32_t n);

/* The check of the 40-instructions-per-count conversion every measuring
 * program starts with: starts SysTick, times m4f_calib_loop(200000) (400,000
 * instructions), prints "calib 400000 COUNTS 0 0" (COUNTS must be 10000),
 * and restarts SysTick (tick count 0). */
void m4f_calibrate(void);

/* The word the stack helpers paint with. */
#define M4F_STACK_PAINT 0xA5A5A5A5u

/* Paint the unused stack below the caller's frame; then, after the work,
 * the bytes between `top` (an sp reading taken before it) and the lowest
 * word no longer painted. */
void m4f_stack_paint(void);
uint32_t m4f_stack_used(uint32_t top);

/* One row "TAG a b c d\n" on stdout. */
void m4f_put_row(const char *tag, uint32_t a, uint32_t b, uint32_t c, uint32_t d);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_M4F_SYSTICK_H */
