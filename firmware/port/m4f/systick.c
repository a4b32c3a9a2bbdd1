/* SPDX-License-Identifier: MIT
 * systick.c - the control tick and the measurement helpers (systick.h).
 */
#include "systick.h"

#include "semihost.h"

#define SYST_CSR           (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR           (*(volatile uint32_t *)0xE000E014u)
#define SYST_CSR_ENABLE    (1u << 0)
#define SYST_CSR_TICKINT   (1u << 1)
#define SYST_CSR_CLKSOURCE (1u << 2)

extern uint32_t __stack_limit__;

static volatile uint32_t systick_count;

void SysTick_Handler(void);
void SysTick_Handler(void)
{
    systick_count++;
}

void m4f_systick_start(void)
{
    SYST_CSR = 0u;
    systick_count = 0u;
    SYST_RVR = M4F_CPU_HZ / M4F_TICK_HZ - 1u;
    M4F_SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
}

void m4f_systick_stop(void)
{
    SYST_CSR = 0u;
}

uint32_t m4f_systick_ticks(void)
{
    return systick_count;
}

uint32_t m4f_systick_elapsed(uint32_t a, uint32_t b)
{
    const uint32_t period = M4F_CPU_HZ / M4F_TICK_HZ;
    return a >= b ? a - b : a + period - b;
}

void m4f_wait_tick(uint32_t k)
{
    __asm__ volatile("cpsid i" ::: "memory");
    while (systick_count < k) {
        __asm__ volatile("wfi\n\tcpsie i\n\tisb\n\tcpsid i" ::: "memory");
    }
    __asm__ volatile("cpsie i" ::: "memory");
}

uint32_t __attribute__((noinline)) m4f_calib_loop(uint32_t n)
{
    /* 2 instructions per iteration (subs, bne). */
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    return n;
}

void m4f_calibrate(void)
{
    uint32_t c0, c1;
    m4f_systick_start();
    m4f_wait_tick(1u);
    c0 = M4F_SYST_CVR;
    (void)m4f_calib_loop(200000u);
    c1 = M4F_SYST_CVR;
    m4f_put_row("calib ", 400000u, m4f_systick_elapsed(c0, c1), 0u, 0u);
    m4f_systick_stop();
    m4f_systick_start();
}

void __attribute__((noinline)) m4f_stack_paint(void)
{
    uint32_t sp;
    uint32_t *p;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    for (p = &__stack_limit__; (uint32_t)(uintptr_t)p < sp - 16u; p++) {
        *p = M4F_STACK_PAINT;
    }
}

uint32_t m4f_stack_used(uint32_t top)
{
    const uint32_t *p = &__stack_limit__;
    while ((uint32_t)(uintptr_t)p < top && *p == M4F_STACK_PAINT) {
        p++;
    }
    return top - (uint32_t)(uintptr_t)p;
}

void m4f_put_row(const char *tag, uint32_t a, uint32_t b, uint32_t c, uint32_t d)
{
    m4f_sh_puts(1, tag);
    m4f_sh_put_u32(1, a);
    m4f_sh_puts(1, " ");
    m4f_sh_put_u32(1, b);
    m4f_sh_puts(1, " ");
    m4f_sh_put_u32(1, c);
    m4f_sh_puts(1, " ");
    m4f_sh_put_u32(1, d);
    m4f_sh_puts(1, "\n");
}
