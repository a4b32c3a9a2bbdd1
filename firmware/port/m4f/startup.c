/* SPDX-License-Identifier: MIT
 * startup.c - reset handler and vector table for the Cortex-M4F on the
 * MPS2 AN386 image (QEMU: -M mps2-an386).
 *
 * Reset: turn the FPU on (CPACR CP10/CP11 full access) before any float
 * instruction runs, copy .data from its load address, zero .bss, call
 * main() and end the program with main's return value (semihosting exit).
 *
 * Two flavours are built from this file:
 *   - the images (default): no C library start-up at all; exit is
 *     m4f_sh_exit(), so newlib's stdio, atexit and malloc stay out. The
 *     stack is painted before main (M4F_STACK_PAINT, systick.h) and, after main returns,
 *     its high-water mark of the whole run goes to stderr as
 *     "m4f: stack peak N B" (the RAM budgets, docs/target.md);
 *   - the target tests (-DM4F_WITH_NEWLIB): librdimon's
 *     initialise_monitor_handles() runs before main and newlib's exit()
 *     flushes stdio after it, so Unity's putchar output arrives whole;
 *   - the flight link (-DM4F_FLIGHT, snake_adaptive_flight.elf): no
 *     semihosting at all (without a debugger attached its BKPT would itself
 *     fault): a fault, or a main that returns, requests a system reset
 *     (SCB AIRCR SYSRESETREQ), the usual safe reaction of a board.
 * Otherwise faults print their name over semihosting and exit with status 3.
 */
#include <stdint.h>
#ifndef M4F_FLIGHT
#include "semihost.h"
#endif
#if !defined(M4F_WITH_NEWLIB) && !defined(M4F_FLIGHT)
#include "systick.h"
#endif

extern uint32_t __data_start__, __data_end__, __data_load__;
extern uint32_t __bss_start__, __bss_end__;
extern uint32_t __stack_top__;
#if !defined(M4F_WITH_NEWLIB) && !defined(M4F_FLIGHT)
extern uint32_t __stack_limit__;
#endif

int main(void);

#ifdef M4F_WITH_NEWLIB
#include <stdio.h>
#include <stdlib.h>
extern void initialise_monitor_handles(void);
/* newlib's exit() runs __libc_fini_array, which calls _fini; crti/crtn are
 * not linked (-nostartfiles), so give it empty ones. */
void _init(void);
void _fini(void);
void _init(void)
{
}
void _fini(void)
{
}
#endif

#ifndef M4F_WITH_NEWLIB
/* errno for libm's wrappers (fmodf's sets it on a domain error; nothing here
 * reads it): one int, instead of newlib's __errno, which brings in its
 * reentrancy structure (1,064 B of .data, in flash and in RAM). */
int *__errno(void);
int *__errno(void)
{
    static int e;
    return &e;
}
#endif

#if !defined(M4F_WITH_NEWLIB) && !defined(M4F_FLIGHT)
/* The stack below the caller's frame painted with M4F_STACK_PAINT; after the
 * run, the bytes from the lowest word no longer painted to the top. */
static void __attribute__((noinline)) paint_stack(void)
{
    uint32_t sp;
    uint32_t *p;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    for (p = &__stack_limit__; (uint32_t)(uintptr_t)p < sp - 16u; p++) *p = M4F_STACK_PAINT;
}
static uint32_t stack_peak(void)
{
    const uint32_t *p = &__stack_limit__;
    while (p < &__stack_top__ && *p == M4F_STACK_PAINT) p++;
    return (uint32_t)((uintptr_t)&__stack_top__ - (uintptr_t)p);
}
#endif

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)

void Reset_Handler(void);
void Default_Handler(void);
void HardFault_Handler(void);
void MemManage_Handler(void);
void BusFault_Handler(void);
void UsageFault_Handler(void);
void NMI_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SVC_Handler(void) __attribute__((weak, alias("Default_Handler")));
void DebugMon_Handler(void) __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

#ifdef M4F_FLIGHT
#define SCB_AIRCR (*(volatile uint32_t *)0xE000ED0Cu)
/* VECTKEY 0x05FA with SYSRESETREQ: the board resets. */
static void __attribute__((noreturn)) reset(void)
{
    __asm__ volatile("dsb" ::: "memory");
    SCB_AIRCR = 0x05FA0004u;
    __asm__ volatile("dsb" ::: "memory");
    for (;;) {
    }
}
static void fault(const char *what)
{
    (void)what;
    reset();
}
#else
static void fault(const char *what)
{
    m4f_sh_puts(2, "\n*** ");
    m4f_sh_puts(2, what);
    m4f_sh_puts(2, " ***\n");
    m4f_sh_exit(3);
}
#endif

void Default_Handler(void)
{
    fault("unexpected exception");
}
void HardFault_Handler(void)
{
    fault("HardFault");
}
void MemManage_Handler(void)
{
    fault("MemManage fault");
}
void BusFault_Handler(void)
{
    fault("BusFault");
}
void UsageFault_Handler(void)
{
    fault("UsageFault");
}

/* Kept out of Reset_Handler so that no FPU instruction can be scheduled
 * before CPACR is written. */
static void __attribute__((noinline)) c_startup(void)
{
    uint32_t *src = &__data_load__;
    uint32_t *dst = &__data_start__;
    int rc;

    while (dst < &__data_end__) {
        *dst++ = *src++;
    }
    for (dst = &__bss_start__; dst < &__bss_end__; dst++) {
        *dst = 0u;
    }
#if defined(M4F_FLIGHT)
    rc = main();
    (void)rc;
    reset();
#elif defined(M4F_WITH_NEWLIB)
    initialise_monitor_handles();
    setvbuf(stdout, NULL, _IONBF, 0);
    rc = main();
    exit(rc);
#else
    paint_stack();
    rc = main();
    m4f_sh_puts(2, "m4f: stack peak ");
    m4f_sh_put_u32(2, stack_peak());
    m4f_sh_puts(2, " B\n");
    m4f_sh_exit(rc);
#endif
}

void Reset_Handler(void)
{
    SCB_CPACR |= (0xFu << 20);
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    c_startup();
    for (;;) {
    }
}

/* 16 system exceptions + the AN386's 32 external interrupts (none used). */
typedef void (*vector_t)(void);
__attribute__((section(".vectors"), used)) const vector_t m4f_vectors[16 + 32] = {
    (vector_t)(uintptr_t)&__stack_top__,
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0,
    0,
    0,
    0,
    SVC_Handler,
    DebugMon_Handler,
    0,
    PendSV_Handler,
    SysTick_Handler,
    /* IRQ 0 .. 31 */
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
};
