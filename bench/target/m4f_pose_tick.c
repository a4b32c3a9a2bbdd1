/* SPDX-License-Identifier: MIT
 * m4f_pose_tick.c - the body pose estimator (snake/env_pose.h) on the
 * Cortex-M4F (QEMU mps2-an386): instructions and stack of one
 * snake_pose_update at N = 20 links of 0.2 m (make bench-fwpose, gated by
 * test-fwpose-budget; docs/pose.md).
 *
 * The inputs are a travelling wave, phi_i = 30 deg sin(2 t - 0.6 i) with its
 * rate, the head's yaw and yaw rate of a slow turn, and on every other tick
 * two contacts (one on a link's side, one on an end cap, 15 N each), so
 * that both contact paths and the damped Newton steps run. The estimator
 * uses snakesim's isotropic peg-field ground (mu 0.2): its Newton steps
 * take the longest there.
 *
 *   --ticks K   updates to run (default 3000: 30 s at 10 ms)
 *
 * stdout: a "calib 400000 counts 0 0" row, then per update "tick k counts
 * contacts stack" (SysTick counts of the update, the contacts given, the
 * painted-stack high-water mark in bytes), the format of
 * bench/target/env_tick_budget.py. stderr: a summary. Exit 0; 1 if an
 * update was refused or the estimate was not finite.
 */
#include <math.h>
#include <stdint.h>
#include "snake/env_pose.h"
#include "semihost.h"
#include "systick.h"

#define NL   20u
#define NJ   (NL - 1u)
#define DT   0.01f
#define AMP  0.5235988f /* 30 deg */
#define OMEG 2.0f

static snake_pose_t est;

static void inputs(uint32_t k, float *phi, float *dphi, snake_pose_input_t *in,
                   snake_pose_contact_t *c)
{
    const float t = (float)k * DT;
    uint16_t i;
    for (i = 0; i < NJ; ++i) {
        phi[i] = AMP * sinf(OMEG * t - 0.6f * (float)i);
        dphi[i] = AMP * OMEG * cosf(OMEG * t - 0.6f * (float)i);
    }
    in->phi = phi;
    in->dphi = dphi;
    in->n_joints = NJ;
    in->yaw = 0.3f * sinf(0.2f * t) + 0.4f * sinf(OMEG * t);
    in->yaw_rate = 0.06f * cosf(0.2f * t) + 0.8f * cosf(OMEG * t);
    in->dt = DT;
    c[0].link = (uint16_t)(1u + k % NL);
    c[0].s = 0.02f;
    c[0].side = (k / 50u) % 2u ? 1.0f : -1.0f;
    c[0].force = 15.0f;
    c[1].link = 1u;
    c[1].s = -0.1f;
    c[1].side = 1.0f;
    c[1].force = 15.0f;
    in->contacts = c;
    in->n_contacts = k % 2u ? 2u : 0u;
}

static uint32_t __attribute__((noinline)) update(const snake_pose_input_t *in)
{
    return snake_pose_update(&est, in) != SNAKE_OK;
}

int main(void)
{
    static float phi[NJ], dphi[NJ];
    static snake_pose_contact_t c[2];
    snake_pose_config_t cfg;
    snake_pose_input_t in;
    uint32_t ticks = 3000u, k, c0, c1, sp, bad = 0u;
    char cl[128];
    m4f_sh_init();
    if (m4f_sh_cmdline(cl, sizeof cl) == 0) (void)m4f_sh_word_u32(cl, "--ticks", &ticks);
    if (snake_pose_config_default(&cfg, NL, 0.1f) != SNAKE_OK) return 1;
    cfg.mu_t = cfg.mu_n = 0.2f;
    if (snake_pose_init(&est, &cfg, 0.0f, 0.0f) != SNAKE_OK) return 1;
    m4f_calibrate();
    for (k = 1u; k <= ticks; ++k) {
        inputs(k, phi, dphi, &in, c);
        m4f_wait_tick(k);
        m4f_stack_paint();
        __asm__ volatile("mov %0, sp" : "=r"(sp));
        c0 = M4F_SYST_CVR;
        bad += update(&in);
        c1 = M4F_SYST_CVR;
        m4f_put_row("tick ", k, m4f_systick_elapsed(c0, c1), in.n_contacts, m4f_stack_used(sp));
        bad += !(isfinite(est.px) && isfinite(est.py));
    }
    m4f_systick_stop();
    m4f_sh_puts(2, "m4f_pose_tick: updates ");
    m4f_sh_put_u32(2, ticks);
    m4f_sh_puts(2, " not converged ");
    m4f_sh_put_u32(2, est.not_converged);
    m4f_sh_puts(2, " failed ");
    m4f_sh_put_u32(2, bad);
    m4f_sh_puts(2, "\n");
    return bad != 0u ? 1 : 0;
}
