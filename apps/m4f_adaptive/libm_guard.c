/* SPDX-License-Identifier: MIT
 * libm_guard.c - the adaptive images (snake_adaptive.elf,
 * snake_adaptive_flight.elf) without newlib's large-argument reduction of
 * sinf/cosf (__kernel_rem_pio2f and scalbnf, 1,880 B).
 *
 * newlib's sinf/cosf (sf_sin.c, sf_cos.c) call __ieee754_rem_pio2f for
 * |x| > pi/4, which reduces |x| <= 2^7 pi/2 (201.06 rad) on its medium path
 * and calls __kernel_rem_pio2f only beyond (e_rem_pio2f.c); a NaN or an
 * infinity never reaches either. The images are linked with
 * -Wl,--wrap=sinf,--wrap=cosf, so every call of sinf/cosf in them (library,
 * port, application) comes here first: an argument with |x| <= M4F_TRIG_BOUND
 * goes to libm's as it is (the same result bit for bit: the runs' frames are
 * those of the image without the guard), a larger one is folded into
 * [-pi, pi] by snake_wrap_angle (an exact fmodf: the result differs from an
 * exact reduction by the rounding of x + pi, at most half an ulp of x).
 * libm's large-argument path is then unreachable, and this file's
 * __kernel_rem_pio2f takes its place in the link: reaching it would be a
 * defect, so it says so over semihosting and faults (the start-up's handler
 * names the fault, exit status 3); it never returns a wrong reduction.
 * tests/system/target/test_target_trig_guard.c checks both on the target.
 */
#include <math.h>
#include <stdint.h>
#ifndef M4F_FLIGHT
#include "semihost.h"
#endif
#include "snake/geom.h"

#define M4F_TRIG_BOUND 100.0f

float __real_sinf(float x);
float __real_cosf(float x);
float __wrap_sinf(float x);
float __wrap_cosf(float x);
int __kernel_rem_pio2f(float *x, float *y, int e0, int nx, int prec, const int32_t *ipio2);

float __wrap_sinf(float x)
{
    return __real_sinf(fabsf(x) > M4F_TRIG_BOUND ? snake_wrap_angle(x) : x);
}

float __wrap_cosf(float x)
{
    return __real_cosf(fabsf(x) > M4F_TRIG_BOUND ? snake_wrap_angle(x) : x);
}

int __kernel_rem_pio2f(float *x, float *y, int e0, int nx, int prec, const int32_t *ipio2)
{
    (void)x;
    (void)y;
    (void)e0;
    (void)nx;
    (void)prec;
    (void)ipio2;
#ifndef M4F_FLIGHT /* (the flight link has no console: the fault resets the board) */
    m4f_sh_puts(2, "m4f: libm's large-argument reduction reached (libm_guard.c): a defect\n");
#endif
    __builtin_trap();
}
