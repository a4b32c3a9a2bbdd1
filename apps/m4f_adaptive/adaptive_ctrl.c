/* SPDX-License-Identifier: MIT
 * adaptive_ctrl.c - the adaptive controller's set-up and tick (adaptive_ctrl.h):
 * every frame received through snake_cn_rx, snake_cn_estimate, the contacts
 * and the scan, snake_env_step (with the real body on, envmap.h section 6:
 * the pose update from the node's joint feedback and IMU, the registration,
 * the jams), snake_cn_publish and the send of its frames.
 */
#include <math.h>
#include "adaptive_ctrl.h"
#include "snake/gait.h"

snake_env_t adaptive_env;
snake_cn_t adaptive_cn;
adaptive_frames_t adaptive_frames;
adaptive_contacts_t adaptive_ct;
adaptive_scan_t adaptive_sc;
static snake_env_meas_t meas;
static const float zero_rate[ADAPT_NJ] = {0.0f};

/* The controller's work of one tick, in three phases, each its own function
 * so that their locals do not add up in one frame (the LTO link inlines the
 * library into them). Each returns nonzero on a refusal. */

/* 1. The frames received (rx[0 .. n_rx - 1]), the estimate, the
 * measurements for the generator. */
static int __attribute__((noinline)) tick_rx(uint32_t n_rx, float *theta_bar)
{
    size_t i;
    int bad = 0;
    for (i = 0; i < n_rx; ++i) {
        snake_canfd_frame_t f;
        bad |= snake_canfd_from_classic(&adaptive_frames.rx[i], &f) != SNAKE_OK;
        bad |= snake_cn_rx(&adaptive_cn, &f) != SNAKE_OK;
    }
    bad |= snake_cn_estimate(&adaptive_cn, 0.0f, theta_bar) != SNAKE_OK;
    meas.phi = adaptive_cn.fb_phi; /* the joint feedback, the IMU: what the node received */
    meas.dphi = zero_rate;         /* (the synthetic robot reports no speeds) */
    meas.n_joints = ADAPT_NJ;
    meas.yaw = adaptive_cn.imu_yaw;
    meas.yaw_rate = adaptive_cn.imu_rate;
    return bad;
}

/* 2. The contacts, a scan, the generator's step. */
static int __attribute__((noinline))
tick_env(int scan, float theta_bar, float *phi, snake_status_t *st)
{
    int bad = 0;
    uint16_t j;
    for (j = 0; j < adaptive_ct.n; ++j) {
        bad |= snake_env_contact_force(&adaptive_env, adaptive_ct.link[j], adaptive_ct.s[j],
                                       adaptive_ct.side[j], 20.0f) != SNAKE_OK;
    }
    if (scan) {
        bad |= snake_env_scan_begin(&adaptive_env) != SNAKE_OK;
        for (j = 0; j < adaptive_sc.n; ++j) {
            bad |= snake_env_observe_rel(&adaptive_env, adaptive_sc.fwd[j], adaptive_sc.lat[j],
                                         adaptive_sc.r[j]) != SNAKE_OK;
        }
        bad |= snake_env_scan_end(&adaptive_env) != SNAKE_OK;
    }
    *st = snake_env_step(&adaptive_env, 0.01f, theta_bar, 0.0f, &meas, phi, ADAPT_NJ);
    return bad | (*st != SNAKE_OK);
}

/* 3. The node's publish (into tx, over the frames received) and the send. */
static int __attribute__((noinline))
tick_tx(const snake_can_port_t *port, const float *phi, snake_status_t st, uint32_t *n_sent)
{
    size_t n_tx = 0u, i;
    int bad = snake_cn_publish(&adaptive_cn, phi, ADAPT_NJ, SNAKE_CAN_MODE_RUN, st,
                               adaptive_frames.tx, SNAKE_CN_MAX_FRAMES, &n_tx) != SNAKE_OK;
    for (i = 0; i < n_tx; ++i) {
        snake_can_frame_t f;
        bad |= snake_canfd_to_classic(&adaptive_frames.tx[i], &f) != SNAKE_OK;
        bad |= port->send(port->ctx, &f) != SNAKE_OK;
    }
    *n_sent = (uint32_t)n_tx;
    return bad;
}

int __attribute__((noinline))
adaptive_tick(uint32_t n_rx, int scan, const snake_can_port_t *port, float *phi, uint32_t *n_sent)
{
    float theta_bar = 0.0f;
    snake_status_t st = SNAKE_OK;
    int bad = tick_rx(n_rx, &theta_bar);
    bad |= tick_env(scan, theta_bar, phi, &st);
    bad |= tick_tx(port, phi, st, n_sent);
    return bad;
}

int __attribute__((noinline)) adaptive_setup(void)
{
    snake_mg_config_t mcfg;
    snake_env_config_t ecfg;
    snake_cn_config_t ccfg;
    snake_env_body_config_t bcfg;
    snake_gait_t gait;
    if (snake_mg_config_default(&mcfg, ADAPT_NL, ADAPT_LINK) != SNAKE_OK ||
        snake_gait_lateral_undulation(&gait, ADAPT_LINK) != SNAKE_OK ||
        snake_env_config_default(&ecfg, ADAPT_LINK) != SNAKE_OK ||
        snake_cn_config_default(&ccfg, ADAPT_NL) != SNAKE_OK ||
        snake_env_body_config_default(&bcfg, ADAPT_NL, ADAPT_LINK) != SNAKE_OK) {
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
    return snake_env_init(&adaptive_env, &mcfg, &gait, &ecfg) != SNAKE_OK ||
           snake_env_body_init(&adaptive_env, &bcfg, 0.0f, 0.0f) != SNAKE_OK ||
           snake_cn_init(&adaptive_cn, &ccfg) != SNAKE_OK;
}

int adaptive_refs_ok(const float *phi)
{
    uint32_t i;
    for (i = 0; i < ADAPT_NJ; ++i) {
        if (!isfinite(phi[i]) || fabsf(phi[i]) > adaptive_env.mg.cfg.joint_limit) return 0;
    }
    return 1;
}
