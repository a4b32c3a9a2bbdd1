/* SPDX-License-Identifier: MIT
 * flight_main.c - the adaptive controller as it would fly, without the test
 * harness: snake_adaptive_flight.elf, linked from the same objects as
 * snake_adaptive.elf but with this loop instead of adaptive_main.c and
 * adaptive_robot.c (no synthetic robot, no semihosting output). Its flash is
 * the controller's figure that make test-target-budgets holds to the 32-KiB
 * goal (docs/target.md, "Budgets of the images"); the whole image's is
 * reported beside it.
 *
 * Each 10-ms tick (SysTick, systick.h) it runs the controller's tick
 * (adaptive_tick) on the frames, contacts and scan a board's drivers wrote
 * into the controller's input buffers (adaptive_ctrl.h; drivers_wrote below)
 * and hands its frames to the target CAN port (can_port_m4f.h, which on a
 * board would queue them in the CAN controller's transmit mailboxes; here
 * with no sink). QEMU's mps2-an386 has no CAN controller or sensors: this
 * image is linked and measured, not run (make firmware, make
 * target-budgets).
 */
#include <stdint.h>
#include "adaptive_ctrl.h"
#include "can_port_m4f.h"
#include "systick.h"

static m4f_can_t port_state;

/* The drivers (their interrupt handlers, or DMA) write the controller's
 * input buffers themselves: adaptive_frames.rx, adaptive_ct, adaptive_sc and
 * the two counts below. An empty asm that takes their addresses and clobbers
 * memory stands for that here: the compiler must assume they changed, so it
 * keeps every path of the tick (nothing is known about its inputs). */
static uint32_t n_received, scan_fresh;

static void drivers_wrote(void)
{
    __asm__ volatile(""
                     :
                     : "r"(&adaptive_frames), "r"(&adaptive_ct), "r"(&adaptive_sc),
                       "r"(&n_received), "r"(&scan_fresh)
                     : "memory");
}

int main(void)
{
    snake_can_port_t port;
    float phi[ADAPT_NJ] = {0.0f};
    uint32_t k;
    m4f_can_init(&port_state, 0, 0, &port);
    if (adaptive_setup() != 0) return 2;
    m4f_systick_start();
    for (k = 1u;; ++k) {
        uint32_t n_sent = 0u, n_rx;
        int scan;
        m4f_wait_tick(k);
        drivers_wrote();
        n_rx = n_received < ADAPT_N_RX ? n_received : ADAPT_N_RX;
        scan = scan_fresh != 0u;
        if (adaptive_ct.n > ADAPT_NL) adaptive_ct.n = ADAPT_NL;
        if (adaptive_sc.n > ADAPT_SCAN_N) adaptive_sc.n = ADAPT_SCAN_N;
        m4f_can_set_time(&port_state, k / M4F_TICK_HZ,
                         (k % M4F_TICK_HZ) * (1000000u / M4F_TICK_HZ));
        (void)adaptive_tick(n_rx, scan, &port, phi, &n_sent);
        n_received = 0u;
        scan_fresh = 0u;
    }
}
