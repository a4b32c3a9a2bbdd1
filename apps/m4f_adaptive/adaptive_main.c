/* SPDX-License-Identifier: MIT
 * adaptive_main.c - the full adaptive controller image for the Cortex-M4F
 * (QEMU mps2-an386): the head controller of a 20-link snake with the
 * environment-adaptive generator (snake/envmap.h) behind the controller node
 * of the bus (snake/ctrl_node.h), at 100 Hz on SysTick, its references out
 * through the target CAN port. Built with SNAKE_MAX_LINKS = 20 (the
 * controller's state for N = 20; make target-budgets, docs/target.md).
 *
 * The robot is synthetic, outside the measured part: the virtual snake
 * itself (perfect tracking), in a field of pegs of about 8 per m^2 (a
 * jittered grid, one peg per 0.354 m cell, radius 0.03 to 0.07 m, from
 * x = -1.5 m on). Each tick it sends the controller what a robot would: one
 * JOINT_FB_i per joint (the angle of the last reference, fresh counters) and
 * an IMU frame (the head link's yaw); it finds the links whose capsule
 * (radius 0.03 m) overlaps a peg (contact at the closest point, 20 N) and,
 * every 10th tick, the pegs within 1 m ahead of the head (the range sensor).
 * The measured part is the controller's tick: every frame through
 * snake_cn_rx, snake_cn_estimate, the contacts and the scan, snake_env_step
 * (with the real body on, envmap.h section 6: the pose update from the
 * node's joint feedback and IMU, the registration, the jams),
 * snake_cn_publish and the send of its frames.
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
#include <math.h>
#include <stdint.h>
#include "snake/ctrl_node.h"
#include "snake/envmap.h"
#include "snake/gait.h"
#include "can_port_m4f.h"
#include "semihost.h"
#include "systick.h"

#define NL     20u
#define NJ     (NL - 1u)
#define LINK   0.2f
#define CELL   0.354f
#define R_LINK 0.03f
#define RANGE  1.0f
#define SCAN_N 16u
#define N_RX   (NJ + 1u)

typedef struct {
    uint16_t link[NL];
    float s[NL], side[NL];
    uint16_t n;
} contacts_t;

typedef struct {
    float fwd[SCAN_N], lat[SCAN_N], r[SCAN_N];
    uint16_t n;
} scan_t;

static snake_env_t env;
static snake_cn_t cn;
static m4f_can_t port_state;
/* The tick's frames: those received (as a classic controller receives
 * them), all read before the first of those sent is written (control_tick),
 * so the two share their storage. */
static union {
    snake_can_frame_t rx[N_RX];
    snake_canfd_frame_t tx[SNAKE_CN_MAX_FRAMES];
} frames;
static contacts_t ct;
static scan_t sc;
static snake_env_meas_t meas;
static const float zero_rate[NJ] = {0.0f};

/* The peg of grid cell (i, j): a hash of the cell picks its jitter and
 * radius; 0 where the field does not extend (x < -1.5 m). */
static int peg(int32_t i, int32_t j, snake_vec2_t *c, float *r)
{
    uint32_t h = (uint32_t)i * 73856093u ^ (uint32_t)j * 19349663u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    c->x = ((float)i + 0.2f + 0.6f * (float)(h & 0xFFu) / 255.0f) * CELL;
    c->y = ((float)j + 0.2f + 0.6f * (float)((h >> 8) & 0xFFu) / 255.0f) * CELL;
    *r = 0.03f + 0.04f * (float)((h >> 16) & 0xFFu) / 255.0f;
    return c->x > -1.5f;
}

/* Link i (1-based) from a to b against the pegs near it: the first overlap. */
static void link_contact(snake_vec2_t a, snake_vec2_t b, uint16_t i)
{
    const snake_vec2_t m = {0.5f * (a.x + b.x), 0.5f * (a.y + b.y)};
    const float tx_ = (b.x - a.x) / LINK, ty = (b.y - a.y) / LINK;
    const int32_t ci = (int32_t)floorf(m.x / CELL), cj = (int32_t)floorf(m.y / CELL);
    int32_t di, dj;
    for (di = -1; di <= 1; ++di) {
        for (dj = -1; dj <= 1; ++dj) {
            snake_vec2_t c;
            float r, u, dx, dy;
            if (!peg(ci + di, cj + dj, &c, &r)) continue;
            u = (c.x - m.x) * tx_ + (c.y - m.y) * ty;
            u = u > 0.5f * LINK ? 0.5f * LINK : (u < -0.5f * LINK ? -0.5f * LINK : u);
            dx = c.x - (m.x + u * tx_);
            dy = c.y - (m.y + u * ty);
            if (dx * dx + dy * dy < (r + R_LINK) * (r + R_LINK)) {
                ct.link[ct.n] = i;
                ct.s[ct.n] = u;
                ct.side[ct.n] = (tx_ * dy - ty * dx) > 0.0f ? 1.0f : -1.0f;
                ct.n++;
                return;
            }
        }
    }
}

/* The world's contacts with the virtual body (o: the curve's origin). */
static void sense(const snake_vsnake_t *vs, snake_vec2_t o)
{
    uint16_t i;
    ct.n = 0u;
    for (i = 1u; i <= vs->n_links; ++i) {
        const snake_vec2_t a = {vs->point[i - 1u].x + o.x, vs->point[i - 1u].y + o.y};
        const snake_vec2_t b = {vs->point[i].x + o.x, vs->point[i].y + o.y};
        link_contact(a, b, i);
    }
}

/* The range sensor: pegs within RANGE ahead of the head, in its frame. */
static void scan_world(const snake_vsnake_t *vs, snake_vec2_t o)
{
    const uint16_t n = vs->n_links;
    const snake_vec2_t h = {vs->point[n].x + o.x, vs->point[n].y + o.y};
    const float c_ = cosf(vs->theta[n - 1u]), s_ = sinf(vs->theta[n - 1u]);
    const int32_t ci = (int32_t)floorf(h.x / CELL), cj = (int32_t)floorf(h.y / CELL);
    const int32_t w = (int32_t)(RANGE / CELL) + 1;
    int32_t di, dj;
    sc.n = 0u;
    for (di = -w; di <= w; ++di) {
        for (dj = -w; dj <= w; ++dj) {
            snake_vec2_t c;
            float r, f, l;
            if (!peg(ci + di, cj + dj, &c, &r) || sc.n >= SCAN_N) continue;
            f = (c.x - h.x) * c_ + (c.y - h.y) * s_;
            l = -(c.x - h.x) * s_ + (c.y - h.y) * c_;
            if (f > 0.0f && f * f + l * l < RANGE * RANGE) {
                sc.fwd[sc.n] = f;
                sc.lat[sc.n] = l;
                sc.r[sc.n] = r;
                sc.n++;
            }
        }
    }
}

/* The robot's frames of tick k: JOINT_FB_1..NJ (each joint at its last
 * reference) and the IMU (the head link's yaw). Returns the count. */
static uint32_t robot_frames(uint32_t k)
{
    const snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, NJ};
    const snake_vsnake_t *vs = &env.mg.vs;
    snake_can_imu_t imu;
    uint32_t m = 0u;
    snake_canfd_frame_t f;
    uint16_t i;
    for (i = 0u; i < NJ; ++i) {
        snake_can_fb_t fb;
        fb.joint = (uint8_t)(i + 1u);
        fb.phi = cn.last_ref[i];
        fb.phi_dot = 0.0f;
        fb.torque = 0.0f;
        fb.state = 0u;
        fb.no_ref = k == 1u;
        fb.counter = (uint8_t)(k % 16u);
        fb.ref_seq = (uint8_t)(k - 1u);
        if (snake_can_encode_fb(&c, &fb, &f) == SNAKE_OK &&
            snake_canfd_to_classic(&f, &frames.rx[m]) == SNAKE_OK) {
            m++;
        }
    }
    imu.yaw = vs->n_links == NL ? vs->theta[NL - 1u] : 0.0f;
    imu.yaw_rate = 0.0f;
    imu.counter = (uint8_t)k;
    imu.valid = 1u;
    if (snake_can_encode_imu(&c, &imu, &f) == SNAKE_OK &&
        snake_canfd_to_classic(&f, &frames.rx[m]) == SNAKE_OK)
        m++;
    return m;
}

/* The controller's work of one tick (measured), in three phases, each its
 * own function so that their locals do not add up in one frame (the LTO
 * link inlines the library into them). Each returns nonzero on a refusal. */

/* 1. The frames received (rx[0 .. n_rx - 1]), the estimate, the
 * measurements for the generator. */
static int __attribute__((noinline)) tick_rx(uint32_t n_rx, float *theta_bar)
{
    size_t i;
    int bad = 0;
    for (i = 0; i < n_rx; ++i) {
        snake_canfd_frame_t f;
        bad |= snake_canfd_from_classic(&frames.rx[i], &f) != SNAKE_OK;
        bad |= snake_cn_rx(&cn, &f) != SNAKE_OK;
    }
    bad |= snake_cn_estimate(&cn, 0.0f, theta_bar) != SNAKE_OK;
    meas.phi = cn.fb_phi;  /* the joint feedback, the IMU: what the node received */
    meas.dphi = zero_rate; /* (the synthetic robot reports no speeds) */
    meas.n_joints = NJ;
    meas.yaw = cn.imu_yaw;
    meas.yaw_rate = cn.imu_rate;
    return bad;
}

/* 2. The contacts, a scan, the generator's step. */
static int __attribute__((noinline))
tick_env(int scan, float theta_bar, float *phi, snake_status_t *st)
{
    int bad = 0;
    uint16_t j;
    for (j = 0; j < ct.n; ++j) {
        bad |= snake_env_contact_force(&env, ct.link[j], ct.s[j], ct.side[j], 20.0f) != SNAKE_OK;
    }
    if (scan) {
        bad |= snake_env_scan_begin(&env) != SNAKE_OK;
        for (j = 0; j < sc.n; ++j) {
            bad |= snake_env_observe_rel(&env, sc.fwd[j], sc.lat[j], sc.r[j]) != SNAKE_OK;
        }
        bad |= snake_env_scan_end(&env) != SNAKE_OK;
    }
    *st = snake_env_step(&env, 0.01f, theta_bar, 0.0f, &meas, phi, NJ);
    return bad | (*st != SNAKE_OK);
}

/* 3. The node's publish (into tx, over the frames received) and the send. */
static int __attribute__((noinline))
tick_tx(const snake_can_port_t *port, const float *phi, snake_status_t st, uint32_t *n_sent)
{
    size_t n_tx = 0u, i;
    int bad = snake_cn_publish(&cn, phi, NJ, SNAKE_CAN_MODE_RUN, st, frames.tx, SNAKE_CN_MAX_FRAMES,
                               &n_tx) != SNAKE_OK;
    for (i = 0; i < n_tx; ++i) {
        snake_can_frame_t f;
        bad |= snake_canfd_to_classic(&frames.tx[i], &f) != SNAKE_OK;
        bad |= port->send(port->ctx, &f) != SNAKE_OK;
    }
    *n_sent = (uint32_t)n_tx;
    return bad;
}

static int __attribute__((noinline))
control_tick(uint32_t n_rx, int scan, const snake_can_port_t *port, float *phi, uint32_t *n_sent)
{
    float theta_bar = 0.0f;
    snake_status_t st = SNAKE_OK;
    int bad = tick_rx(n_rx, &theta_bar);
    bad |= tick_env(scan, theta_bar, phi, &st);
    bad |= tick_tx(port, phi, st, n_sent);
    return bad;
}

/* The generator as the snakesim defaults that cost most (apex mode,
 * contact feedback, the escape), lateral undulation at 0.3 m/s; the node on
 * the default bus. Returns 0 on success. */
static int __attribute__((noinline)) setup(void)
{
    snake_mg_config_t mcfg;
    snake_env_config_t ecfg;
    snake_cn_config_t ccfg;
    snake_env_body_config_t bcfg;
    snake_gait_t gait;
    if (snake_mg_config_default(&mcfg, NL, LINK) != SNAKE_OK ||
        snake_gait_lateral_undulation(&gait, LINK) != SNAKE_OK ||
        snake_env_config_default(&ecfg, LINK) != SNAKE_OK ||
        snake_cn_config_default(&ccfg, NL) != SNAKE_OK ||
        snake_env_body_config_default(&bcfg, NL, LINK) != SNAKE_OK) {
        return 1;
    }
    bcfg.pose.mu_t = 0.2f; /* the peg field's isotropic ground */
    bcfg.pose.mu_n = 0.2f;
    bcfg.jam_window = 3.0f;
    mcfg.v_shape = 0.3f;
    ecfg.adv_max = 1.0f;
    ecfg.lat_max = 0.8f;
    ecfg.slack = 0.04f;
    ecfg.fb_gain = -0.5f;
    ecfg.fb_tau = 0.3f;
    ecfg.search_ticks = 300u;
    ecfg.escape_amp = 30.0f * 3.14159265f / 180.0f;
    ecfg.escape_force = 5.0f;
    return snake_env_init(&env, &mcfg, &gait, &ecfg) != SNAKE_OK ||
           snake_env_body_init(&env, &bcfg, 0.0f, 0.0f) != SNAKE_OK ||
           snake_cn_init(&cn, &ccfg) != SNAKE_OK;
}

static int refs_ok(const float *phi)
{
    uint32_t i;
    for (i = 0; i < NJ; ++i) {
        if (!isfinite(phi[i]) || fabsf(phi[i]) > env.mg.cfg.joint_limit) return 0;
    }
    return 1;
}

/* The arguments: --ticks K, --candump (kept out of main's frame). */
static void __attribute__((noinline)) parse(uint32_t *ticks, int *candump)
{
    char cl[128];
    if (m4f_sh_cmdline(cl, sizeof cl) != 0) return;
    *candump = m4f_sh_has_word(cl, "--candump");
    (void)m4f_sh_word_u32(cl, "--ticks", ticks);
}

int main(void)
{
    snake_can_port_t port;
    float phi[NJ] = {0.0f};
    uint32_t ticks = 3000u, k, bad = 0u, overruns = 0u, n_contacts = 0u;
    int candump = 0;
    m4f_sh_init();
    parse(&ticks, &candump);
    m4f_can_init(&port_state, candump ? m4f_can_candump_sink : 0, 0, &port);
    if (setup() != 0) {
        m4f_sh_puts(2, "snake_adaptive: bad configuration\n");
        return 2;
    }
    m4f_calibrate();
    for (k = 1u; k <= ticks; ++k) {
        const uint32_t n_rx = robot_frames(k);
        const int scan = k > 1u && k % 10u == 0u;
        uint32_t c0, c1, n_sent = 0u;
        if (env.mg.vs.n_links > 0u) sense(&env.mg.vs, env.mg.curve.origin);
        if (scan) scan_world(&env.mg.vs, env.mg.curve.origin);
        m4f_wait_tick(k);
        m4f_can_set_time(&port_state, k / M4F_TICK_HZ,
                         (k % M4F_TICK_HZ) * (1000000u / M4F_TICK_HZ));
        c0 = M4F_SYST_CVR;
        bad += (uint32_t)control_tick(n_rx, scan, &port, phi, &n_sent);
        c1 = M4F_SYST_CVR;
        if (!candump) m4f_put_row("tick ", k, m4f_systick_elapsed(c0, c1), ct.n, n_sent);
        bad += (uint32_t)!refs_ok(phi);
        n_contacts += ct.n;
        if (m4f_systick_ticks() > k) overruns++;
    }
    m4f_systick_stop();
    m4f_sh_puts(2, "snake_adaptive: ticks ");
    m4f_sh_put_u32(2, ticks);
    m4f_sh_puts(2, " contacts ");
    m4f_sh_put_u32(2, n_contacts);
    m4f_sh_puts(2, " map ");
    m4f_sh_put_u32(2, env.map.n);
    m4f_sh_puts(2, " frames ");
    m4f_sh_put_u32(2, port_state.sent);
    m4f_sh_puts(2, " overruns ");
    m4f_sh_put_u32(2, overruns);
    m4f_sh_puts(2, " failed ");
    m4f_sh_put_u32(2, bad);
    m4f_sh_puts(2, "\n");
    return (bad != 0u || overruns != 0u) ? 1 : 0;
}
