/* SPDX-License-Identifier: MIT
 * adaptive_main.c - the full adaptive controller image for the Cortex-M4F
 * (QEMU mps2-an386): the head controller of a 20-link snake with the
 * environment-adaptive generator (snake/envmap.h) behind the controller node
 * of the bus (snake/ctrl_node.h), at 100 Hz on SysTick, its references out
 * through the target CAN port. Built with SNAKE_MAX_LINKS = 20 (the
 * controller's state for N = 20; make target-budgets, docs/target.md).
 *
 * This file and adaptive_robot.c are the test harness, not what flies: the
 * synthetic robot (adaptive_robot.h: the virtual snake itself in a peg
 * field, its JOINT_FB and IMU frames, its contacts and, every 10th tick, a
 * range scan) and the semihosting output. The measured part is the
 * controller's tick (adaptive_ctrl.c, adaptive_tick); flight_main.c links
 * the same controller without the harness (docs/target.md).
 *
 *   --ticks K   ticks to run (default 3000: 30 s)
 *   --candump   the controller's frames as candump lines on stdout (else
 *               discarded, as the instruction count wants)
 *
 * stdout: a "calib 400000 counts 0 0" row (the 40-instructions-per-count
 * check of systick.h), then per tick "tick k counts contacts frames"
 * (SysTick counts of the measured part); with --candump the frames instead.
 * stderr: a summary, and the start-up's stack peak (startup.c). Exit 0; 1 if
 * a call was refused, a reference was NaN or beyond the joint limit, or a
 * tick overran; 2 for a failed set-up.
 */
#include <stdint.h>
#include "adaptive_ctrl.h"
#include "adaptive_robot.h"
#include "can_port_m4f.h"
#include "semihost.h"
#include "systick.h"

/* The arguments: --ticks K, --candump (kept out of main's frame). */
static void __attribute__((noinline)) parse(uint32_t *ticks, int *candump)
{
    char cl[128];
    if (m4f_sh_cmdline(cl, sizeof cl) != 0) return;
    *candump = m4f_sh_has_word(cl, "--candump");
    (void)m4f_sh_word_u32(cl, "--ticks", ticks);
}

static m4f_can_t port_state;

int main(void)
{
    snake_can_port_t port;
    float phi[ADAPT_NJ] = {0.0f};
    uint32_t ticks = 3000u, k, bad = 0u, overruns = 0u, n_contacts = 0u;
    int candump = 0;
    m4f_sh_init();
    parse(&ticks, &candump);
    m4f_can_init(&port_state, candump ? m4f_can_candump_sink : 0, 0, &port);
    if (adaptive_setup() != 0) {
        m4f_sh_puts(2, "snake_adaptive: bad configuration\n");
        return 2;
    }
    m4f_calibrate();
    for (k = 1u; k <= ticks; ++k) {
        const uint32_t n_rx = robot_frames(k);
        const int scan = k > 1u && k % 10u == 0u;
        uint32_t c0, c1, n_sent = 0u;
        if (adaptive_env.mg.vs.n_links > 0u) robot_sense();
        if (scan) robot_scan();
        m4f_wait_tick(k);
        m4f_can_set_time(&port_state, k / M4F_TICK_HZ,
                         (k % M4F_TICK_HZ) * (1000000u / M4F_TICK_HZ));
        c0 = M4F_SYST_CVR;
        bad += (uint32_t)adaptive_tick(n_rx, scan, &port, phi, &n_sent);
        c1 = M4F_SYST_CVR;
        if (!candump) m4f_put_row("tick ", k, m4f_systick_elapsed(c0, c1), adaptive_ct.n, n_sent);
        bad += (uint32_t)!adaptive_refs_ok(phi);
        n_contacts += adaptive_ct.n;
        if (m4f_systick_ticks() > k) overruns++;
    }
    m4f_systick_stop();
    m4f_sh_puts(2, "snake_adaptive: ticks ");
    m4f_sh_put_u32(2, ticks);
    m4f_sh_puts(2, " contacts ");
    m4f_sh_put_u32(2, n_contacts);
    m4f_sh_puts(2, " map ");
    m4f_sh_put_u32(2, adaptive_env.map.n);
    m4f_sh_puts(2, " frames ");
    m4f_sh_put_u32(2, port_state.sent);
    m4f_sh_puts(2, " overruns ");
    m4f_sh_put_u32(2, overruns);
    m4f_sh_puts(2, " failed ");
    m4f_sh_put_u32(2, bad);
    m4f_sh_puts(2, "\n");
    return (bad != 0u || overruns != 0u) ? 1 : 0;
}
