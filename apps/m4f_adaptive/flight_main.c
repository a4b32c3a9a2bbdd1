/* SPDX-License-Identifier: MIT
 * flight_main.c - the adaptive controller as it would fly, without the test
 * harness: snake_adaptive_flight.elf, linked from the same objects as
 * snake_adaptive.elf but with this loop instead of adaptive_main.c and
 * adaptive_robot.c (no synthetic robot, no semihosting output). Its flash is
 * the controller's figure that make test-target-budgets holds to the 32-KiB
 * goal (docs/target.md, "Budgets of the images"); the whole image's is
 * reported beside it.
 *
 * Each 10-ms tick (SysTick, systick.h) it takes the frames, contacts and
 * scan a board's drivers left in their receive buffers (below), runs the
 * controller's tick (adaptive_tick) and hands its frames to the target CAN
 * port (can_port_m4f.h, which on a board would queue them in the CAN
 * controller's transmit mailboxes; here with no sink). The buffers are
 * volatile: the drivers' interrupt handlers write them, so the compiler
 * keeps every path of the tick (nothing is known about its inputs). QEMU's
 * mps2-an386 has no CAN controller or sensors: this image is linked and
 * measured, not run (make firmware, make target-budgets).
 */
#include <stdint.h>
#include "adaptive_ctrl.h"
#include "can_port_m4f.h"
#include "systick.h"

/* What the drivers received since the last tick: classic CAN frames
 * (a FIFO's count and frames), the contact sensors' and the range sensor's
 * latest reports and a flag for a fresh scan. */
typedef struct {
    uint32_t n_rx;
    snake_can_frame_t rx[ADAPT_N_RX];
    adaptive_contacts_t ct;
    adaptive_scan_t sc;
    uint32_t scan_fresh;
} flight_inbox_t;

static volatile flight_inbox_t inbox;
static adaptive_t ad;
static m4f_can_t port_state;

static uint32_t at_most(uint32_t n, uint32_t cap)
{
    return n < cap ? n : cap;
}

/* Copy the inbox into the controller's inputs; returns the frames' count. */
static uint32_t take_inputs(int *scan)
{
    const uint32_t n_rx = at_most(inbox.n_rx, ADAPT_N_RX);
    uint32_t i, j;
    for (i = 0u; i < n_rx; ++i) {
        ad.frames.rx[i].id = inbox.rx[i].id;
        ad.frames.rx[i].dlc = inbox.rx[i].dlc;
        for (j = 0u; j < SNAKE_CAN_MAX_DLC; ++j) ad.frames.rx[i].data[j] = inbox.rx[i].data[j];
    }
    ad.ct.n = (uint16_t)at_most(inbox.ct.n, ADAPT_NL);
    for (i = 0u; i < ad.ct.n; ++i) {
        ad.ct.link[i] = inbox.ct.link[i];
        ad.ct.s[i] = inbox.ct.s[i];
        ad.ct.side[i] = inbox.ct.side[i];
    }
    *scan = inbox.scan_fresh != 0u;
    ad.sc.n = (uint16_t)at_most(inbox.sc.n, ADAPT_SCAN_N);
    for (i = 0u; i < ad.sc.n; ++i) {
        ad.sc.fwd[i] = inbox.sc.fwd[i];
        ad.sc.lat[i] = inbox.sc.lat[i];
        ad.sc.r[i] = inbox.sc.r[i];
    }
    inbox.n_rx = 0u;
    inbox.scan_fresh = 0u;
    return n_rx;
}

int main(void)
{
    snake_can_port_t port;
    float phi[ADAPT_NJ] = {0.0f};
    uint32_t k;
    m4f_can_init(&port_state, 0, 0, &port);
    if (adaptive_setup(&ad) != 0) return 2;
    m4f_systick_start();
    for (k = 1u;; ++k) {
        int scan = 0;
        uint32_t n_sent = 0u;
        const uint32_t n_rx = take_inputs(&scan);
        m4f_wait_tick(k);
        m4f_can_set_time(&port_state, k / M4F_TICK_HZ, (k % M4F_TICK_HZ) * (1000000u / M4F_TICK_HZ));
        (void)adaptive_tick(&ad, n_rx, scan, &port, phi, &n_sent);
    }
}
