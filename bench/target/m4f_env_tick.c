/* SPDX-License-Identifier: MIT
 * m4f_env_tick.c - the environment-adaptive generator (snake/envmap.h) on
 * the Cortex-M4F (QEMU mps2-an386): instructions and stack per control tick
 * (make bench-fwenv, gated by test-fwenv-budget).
 *
 * N = 10 links of 0.2 m, lateral undulation at 0.3 m/s, the generator with
 * the snakesim defaults that cost most (apex mode, contact feedback, the
 * escape on its quiet and weak-contact triggers), in a field of pegs of
 * about 8 per m^2 (a jittered grid, one peg per 0.354 m cell, radius 0.03
 * to 0.07 m, from x = -1.5 m on). There is no physics: the robot is the
 * virtual snake itself (perfect tracking; theta_bar is its mean link
 * angle). Outside the measured part, each tick finds the links whose
 * capsule (radius 0.03 m) overlaps a peg (contact at the closest point,
 * 20 N) and, every 10th tick, the pegs within 1 m ahead of the head (the
 * forward range sensor, relative to the head). The measured part is what
 * the robot's controller does with them: snake_env_contact_force per
 * contact, the scan (snake_env_scan_begin / _observe_rel / _end) and
 * snake_env_step, which with the real body on (the default, envmap.h
 * section 6) includes the pose update from the tick's measurements (the
 * virtual snake's joint angles, their rates by difference, the head's
 * angle as the IMU yaw), the registration and the jam detection (window
 * 3 s). The map fills to its capacity within seconds.
 *
 *   --ticks K   ticks to run (default 3000: 30 s)
 *   --flank     crossings at the obstacles (the firmware's default mode)
 *   --no-body   without the real body (the virtual snake's frame)
 *
 * stdout: a "calib 400000 counts 0 0" row (400,000 instructions must read
 * 10,000 SysTick counts under -icount shift=0), then per tick
 * "tick k counts contacts stack" (SysTick counts of the measured part, the
 * number of contacts, the painted-stack high-water mark in bytes). stderr:
 * a summary. Exit 0; 1 if a call was refused or a reference was NaN or
 * beyond the joint limit.
 */
#include <math.h>
#include <stdint.h>
#include "snake/envmap.h"
#include "snake/gait.h"
#include "semihost.h"
#include "synth_pegs.h"
#include "systick.h"

#define NL     10u
#define NJ     (NL - 1u)
#define LINK   0.2f
#define CELL   SYNTH_PEG_CELL
#define R_LINK 0.03f
#define RANGE  1.0f
#define PI_F   3.14159265f

static snake_env_t env;
static float m_phi[NJ], m_dphi[NJ], m_prev[NJ];

typedef struct {
    uint16_t link[NL];
    float s[NL], side[NL];
    uint16_t n;
} contacts_t;

/* Link i (1-based) against the pegs near it: the first overlap. */
static void link_contact(const snake_vec2_t a, const snake_vec2_t b, uint16_t i, contacts_t *ct)
{
    float s, side;
    if (!synth_link_contact(a, b, LINK, R_LINK, &s, &side)) return;
    ct->link[ct->n] = i;
    ct->s[ct->n] = s;
    ct->side[ct->n] = side;
    ct->n++;
}

/* The world's side of a tick: the contacts of the virtual body. */
static void sense(const snake_vsnake_t *vs, snake_vec2_t o, contacts_t *ct)
{
    uint16_t i;
    ct->n = 0u;
    for (i = 1u; i <= vs->n_links; ++i) {
        const snake_vec2_t a = {vs->point[i - 1u].x + o.x, vs->point[i - 1u].y + o.y};
        const snake_vec2_t b = {vs->point[i].x + o.x, vs->point[i].y + o.y};
        link_contact(a, b, i, ct);
    }
}

typedef struct {
    float fwd[64], lat[64], r[64];
    uint16_t n;
} scan_t;

/* The range sensor: pegs within RANGE ahead of the head, in its frame. */
static void scan_world(const snake_vsnake_t *vs, snake_vec2_t o, scan_t *sc)
{
    const snake_vec2_t h = {vs->point[vs->n_links].x + o.x, vs->point[vs->n_links].y + o.y};
    const float ct = cosf(vs->theta[vs->n_links - 1u]), st = sinf(vs->theta[vs->n_links - 1u]);
    const int32_t ci = (int32_t)floorf(h.x / CELL), cj = (int32_t)floorf(h.y / CELL);
    const int32_t w = (int32_t)(RANGE / CELL) + 1;
    int32_t di, dj;
    sc->n = 0u;
    for (di = -w; di <= w; ++di) {
        for (dj = -w; dj <= w; ++dj) {
            snake_vec2_t c;
            float r, f, l;
            if (!synth_peg(ci + di, cj + dj, &c, &r) || sc->n >= 64u) continue;
            f = (c.x - h.x) * ct + (c.y - h.y) * st;
            l = -(c.x - h.x) * st + (c.y - h.y) * ct;
            if (f > 0.0f && f * f + l * l < RANGE * RANGE) {
                sc->fwd[sc->n] = f;
                sc->lat[sc->n] = l;
                sc->r[sc->n] = r;
                sc->n++;
            }
        }
    }
}

/* The controller's work of one tick (measured). Returns 0 on success. */
static int __attribute__((noinline))
control_tick(const contacts_t *ct, const scan_t *sc, float theta_bar, const snake_env_meas_t *m,
             float *phi)
{
    int bad = 0;
    uint16_t i;
    for (i = 0; i < ct->n; ++i) {
        bad |= snake_env_contact_force(&env, ct->link[i], ct->s[i], ct->side[i], 20.0f) != SNAKE_OK;
    }
    if (sc != (const scan_t *)0) {
        bad |= snake_env_scan_begin(&env) != SNAKE_OK;
        for (i = 0; i < sc->n; ++i) {
            bad |= snake_env_observe_rel(&env, sc->fwd[i], sc->lat[i], sc->r[i]) != SNAKE_OK;
        }
        bad |= snake_env_scan_end(&env) != SNAKE_OK;
    }
    bad |= snake_env_step(&env, 0.01f, theta_bar, 0.0f, m, phi, NJ) != SNAKE_OK;
    return bad;
}

static int setup(int flank, int body)
{
    snake_env_body_config_t bcfg;
    snake_mg_config_t mcfg;
    snake_env_config_t ecfg;
    snake_gait_t gait;
    if (snake_mg_config_default(&mcfg, NL, LINK) != SNAKE_OK ||
        snake_gait_lateral_undulation(&gait, LINK) != SNAKE_OK ||
        snake_env_config_default(&ecfg, LINK) != SNAKE_OK) {
        return 1;
    }
    mcfg.v_shape = 0.3f;
    ecfg.at_flank = (uint8_t)flank;
    ecfg.adv_max = 1.0f;
    ecfg.lat_max = 0.8f;
    ecfg.slack = 0.04f;
    ecfg.fb_gain = -0.5f;
    ecfg.fb_tau = 0.3f;
    ecfg.search_ticks = 300u;
    ecfg.escape_amp = 30.0f * PI_F / 180.0f;
    ecfg.escape_force = 5.0f;
    if (snake_env_init(&env, &mcfg, &gait, &ecfg) != SNAKE_OK) return 1;
    if (!body) return 0;
    if (snake_env_body_config_default(&bcfg, NL, LINK) != SNAKE_OK) return 1;
    bcfg.pose.mu_t = 0.2f; /* the peg field's isotropic ground */
    bcfg.pose.mu_n = 0.2f;
    bcfg.jam_window = 3.0f;
    return snake_env_body_init(&env, &bcfg, 0.0f, 0.0f) != SNAKE_OK;
}

/* The tick's measurements of the robot (the virtual snake): joint angles,
 * their rates by difference, the head link's angle and rate. */
static const snake_env_meas_t *measure(snake_env_meas_t *m, float *yaw_prev, uint32_t k)
{
    const snake_vsnake_t *vs = &env.mg.vs;
    uint16_t i;
    if (vs->n_links != NL) {
        for (i = 0; i < NJ; ++i) m_phi[i] = m_dphi[i] = 0.0f;
        m->yaw = m->yaw_rate = 0.0f;
    } else {
        for (i = 0; i < NJ; ++i) {
            m_phi[i] = vs->theta[i] - vs->theta[i + 1u];
            m_dphi[i] = k > 1u ? (m_phi[i] - m_prev[i]) / 0.01f : 0.0f;
            m_prev[i] = m_phi[i];
        }
        m->yaw = vs->theta[NL - 1u];
        m->yaw_rate = k > 1u ? (m->yaw - *yaw_prev) / 0.01f : 0.0f;
        *yaw_prev = m->yaw;
    }
    m->phi = m_phi;
    m->dphi = m_dphi;
    m->n_joints = NJ;
    return m;
}

static float mean_angle(const snake_vsnake_t *vs)
{
    float sx = 0.0f, sy = 0.0f;
    uint16_t i;
    for (i = 0; i < vs->n_links; ++i) {
        sx += cosf(vs->theta[i]);
        sy += sinf(vs->theta[i]);
    }
    return atan2f(sy, sx);
}

static void parse(uint32_t *ticks, int *flank, int *body)
{
    char cl[128];
    if (m4f_sh_cmdline(cl, sizeof cl) != 0) return;
    *flank = m4f_sh_has_word(cl, "--flank");
    *body = !m4f_sh_has_word(cl, "--no-body");
    (void)m4f_sh_word_u32(cl, "--ticks", ticks);
}

static int refs_ok(const float *phi)
{
    uint32_t i;
    for (i = 0; i < NJ; ++i) {
        if (!isfinite(phi[i]) || fabsf(phi[i]) > env.mg.cfg.joint_limit) return 0;
    }
    return 1;
}

int main(void)
{
    static contacts_t ct;
    static scan_t sc;
    float phi[NJ] = {0.0f};
    uint32_t ticks = 3000u, k, c0, c1, sp, bad = 0u, n_contacts = 0u;
    snake_env_meas_t meas;
    float yaw_prev = 0.0f;
    int flank = 0, body = 1;
    m4f_sh_init();
    parse(&ticks, &flank, &body);
    if (setup(flank, body) != 0) {
        m4f_sh_puts(2, "m4f_env_tick: bad configuration\n");
        return 1;
    }
    m4f_calibrate();
    for (k = 1u; k <= ticks; ++k) {
        const int scan = k > 1u && k % 10u == 0u;
        const float th = env.mg.vs.n_links > 0u ? mean_angle(&env.mg.vs) : 0.0f;
        const snake_env_meas_t *m =
            body ? measure(&meas, &yaw_prev, k) : (const snake_env_meas_t *)0;
        ct.n = 0u;
        if (env.mg.vs.n_links > 0u) sense(&env.mg.vs, env.mg.curve.origin, &ct);
        if (scan) scan_world(&env.mg.vs, env.mg.curve.origin, &sc);
        m4f_wait_tick(k);
        m4f_stack_paint();
        __asm__ volatile("mov %0, sp" : "=r"(sp));
        c0 = M4F_SYST_CVR;
        bad += (uint32_t)control_tick(&ct, scan ? &sc : (const scan_t *)0, th, m, phi);
        c1 = M4F_SYST_CVR;
        m4f_put_row("tick ", k, m4f_systick_elapsed(c0, c1), ct.n, m4f_stack_used(sp));
        bad += (uint32_t)!refs_ok(phi);
        n_contacts += ct.n;
    }
    m4f_systick_stop();
    m4f_sh_puts(2, "m4f_env_tick: ticks ");
    m4f_sh_put_u32(2, ticks);
    m4f_sh_puts(2, " contacts ");
    m4f_sh_put_u32(2, n_contacts);
    m4f_sh_puts(2, " map ");
    m4f_sh_put_u32(2, env.map.n);
    m4f_sh_puts(2, " placed ");
    m4f_sh_put_u32(2, env.place.placed);
    m4f_sh_puts(2, " fallbacks ");
    m4f_sh_put_u32(2, env.place.fallbacks);
    m4f_sh_puts(2, " jams ");
    m4f_sh_put_u32(2, env.body.jams);
    m4f_sh_puts(2, " failed ");
    m4f_sh_put_u32(2, bad);
    m4f_sh_puts(2, "\n");
    return bad != 0u ? 1 : 0;
}
