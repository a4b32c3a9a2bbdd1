/* SPDX-License-Identifier: MIT
 * joint_main.c - one joint module's firmware on the Cortex-M4F (QEMU
 * mps2-an386): the joint node of snake/joint_node.h for joint 5 of a
 * 10-link snake (9 joints), at 100 Hz on SysTick.
 *
 * The bus is simulated on the target, outside the measured part: each tick
 * the controller's frames of that tick (JOINT_REF_0..2 with a travelling
 * sine, HEARTBEAT every 10th tick) arrive, except in a blackout from tick
 * 200 to 269 (70 ticks: SAFE_HOLD at 5, LIMP at 50, recovery at 270); the
 * joint is a small plant J phi'' = u - c phi' (J 0.01 kg m^2, c 0.1 N m s).
 * The measured part of a tick is the node's work: every received frame
 * through snake_jn_rx, snake_jn_step, snake_jn_feedback and the send.
 *
 *   --ticks K   ticks to run (default 400)
 *   --bench     frames discarded; per tick "tick k counts 0 stack" on stdout
 *               (SysTick counts at 25 MHz, 40 instructions per count under
 *               -icount shift=0), after a "calib" row, as snake_demo does
 * Otherwise stdout carries the feedback frames as candump lines. stderr: the
 * summary (ticks per node state). Exit 0, or 1 if a tick overran or a check
 * failed (a state out of order, a torque beyond u_max).
 */
#include <math.h>
#include <stdint.h>
#include "snake/joint_node.h"
#include "can_port_m4f.h"
#include "semihost.h"
#include "systick.h"

#define NJ    9u
#define JOINT 5u

static snake_jn_t node;
static m4f_can_t port_state;

/* The controller's frames of tick k (none in the blackout). */
static uint32_t bus_frames(uint32_t k, snake_canfd_frame_t *out)
{
    const snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    snake_can_frame_t f[3];
    float phi[NJ];
    size_t n = 0u, i;
    uint32_t m = 0u;
    if (k >= 200u && k < 270u) return 0u;
    for (i = 0; i < NJ; ++i) phi[i] = 0.5f * sinf(0.1f * (float)k - 0.7f * (float)i);
    if (snake_can_encode_refs(&c, (uint8_t)k, phi, f, 3u, &n) == SNAKE_OK) {
        for (i = 0; i < n; ++i) (void)snake_canfd_from_classic(&f[i], &out[m++]);
    }
    if (k % 10u == 5u) {
        snake_can_heartbeat_t hb = {0u, 0u, 0u};
        snake_can_frame_t h;
        hb.tick = k;
        hb.counter = (uint8_t)(k / 10u);
        if (snake_can_encode_heartbeat(&c, &hb, &h) == SNAKE_OK)
            (void)snake_canfd_from_classic(&h, &out[m++]);
    }
    return m;
}

/* The node's work of one tick; returns 0 on success. */
static int node_tick(const snake_canfd_frame_t *in, uint32_t n_in, float phi, float dphi, float *u,
                     const snake_can_port_t *port, int send)
{
    snake_canfd_frame_t fb;
    snake_can_frame_t cf;
    uint32_t i;
    for (i = 0; i < n_in; ++i) (void)snake_jn_rx(&node, &in[i]);
    (void)snake_jn_step(&node, phi, dphi, u);
    if (snake_jn_feedback(&node, phi, dphi, &fb) != SNAKE_OK) return 1;
    if (snake_canfd_to_classic(&fb, &cf) != SNAKE_OK) return 1;
    return (send && port->send(port->ctx, &cf) != SNAKE_OK) ? 1 : 0;
}

static void parse(uint32_t *ticks, int *bench)
{
    char cl[128];
    if (m4f_sh_cmdline(cl, sizeof cl) != 0) return;
    *bench = m4f_sh_has_word(cl, "--bench");
    (void)m4f_sh_word_u32(cl, "--ticks", ticks);
}

int main(void)
{
    snake_jc_config_t jc = {10.0f, 0.5f, 5.0f};
    snake_jn_config_t cfg;
    snake_can_port_t port;
    snake_canfd_frame_t in[4];
    uint32_t ticks = 400u, k, states[SNAKE_JN_STATE_MAX + 1] = {0}, overruns = 0u, bad = 0u;
    int bench = 0;
    float phi = 0.0f, dphi = 0.0f, u = 0.0f;
    m4f_sh_init();
    parse(&ticks, &bench);
    m4f_can_init(&port_state, bench ? 0 : m4f_can_candump_sink, 0, &port);
    if (snake_jn_config_default(&cfg, JOINT, NJ, &jc) != SNAKE_OK ||
        snake_jn_init(&node, &cfg) != SNAKE_OK) {
        m4f_sh_puts(2, "snake_joint: bad configuration\n");
        return 1;
    }
    if (bench) {
        m4f_calibrate();
    } else {
        m4f_systick_start();
    }
    for (k = 1u; k <= ticks; ++k) {
        uint32_t n_in = bus_frames(k, in), c0, c1, sp;
        m4f_wait_tick(k);
        m4f_can_set_time(&port_state, k / M4F_TICK_HZ,
                         (k % M4F_TICK_HZ) * (1000000u / M4F_TICK_HZ));
        m4f_stack_paint();
        __asm__ volatile("mov %0, sp" : "=r"(sp));
        c0 = M4F_SYST_CVR;
        bad += (uint32_t)node_tick(in, n_in, phi, dphi, &u, &port, !bench);
        c1 = M4F_SYST_CVR;
        if (bench) m4f_put_row("tick ", k, m4f_systick_elapsed(c0, c1), 0u, m4f_stack_used(sp));
        states[node.state]++;
        if (u > jc.u_max || u < -jc.u_max) bad++;
        if (k == 205u && node.state != SNAKE_JN_SAFE_HOLD) bad++;
        if (k == 250u && node.state != SNAKE_JN_LIMP) bad++;
        if (k == 271u && node.state != SNAKE_JN_OK) bad++;
        dphi += 0.01f * (u - 0.1f * dphi) / 0.01f; /* the plant, outside the measured part */
        phi += 0.01f * dphi;
        if (m4f_systick_ticks() > k) overruns++;
    }
    m4f_sh_puts(2, "snake_joint: ticks OK ");
    m4f_sh_put_u32(2, states[0]);
    m4f_sh_puts(2, " STALE_REF ");
    m4f_sh_put_u32(2, states[1]);
    m4f_sh_puts(2, " SAFE_HOLD ");
    m4f_sh_put_u32(2, states[2]);
    m4f_sh_puts(2, " LIMP ");
    m4f_sh_put_u32(2, states[3]);
    m4f_sh_puts(2, " FAULT ");
    m4f_sh_put_u32(2, states[4]);
    m4f_sh_puts(2, " overruns ");
    m4f_sh_put_u32(2, overruns);
    m4f_sh_puts(2, " failed-checks ");
    m4f_sh_put_u32(2, bad);
    m4f_sh_puts(2, "\n");
    return (overruns || bad) ? 1 : 0;
}
