/* SPDX-License-Identifier: MIT
 * ctrl_node.c - the head controller's view of the bus (snake/ctrl_node.h).
 */
#include "snake/ctrl_node.h"

#include "../fw_internal.h"
#include "bus_internal.h"

snake_status_t snake_cn_config_default(snake_cn_config_t *c, uint16_t n_links)
{
    snake_cn_config_t t;
    if (c == NULL) return SNAKE_E_NULL;
    if (n_links < 2u || n_links > SNAKE_CN_MAX_JOINTS + 1u) return SNAKE_E_RANGE;
    if (snake_can_tx_config_default(&t.tx, (uint16_t)(n_links - 1u)) != SNAKE_OK)
        return SNAKE_E_RANGE;
    t.fb_stale_ticks = SNAKE_CN_DEFAULT_STALE_TICKS;
    t.imu_stale_ticks = SNAKE_CN_DEFAULT_STALE_TICKS;
    t.fd = 0u;
    t.lockstep = 0u;
    t.dir_relative = 1u;
    *c = t;
    return SNAKE_OK;
}

snake_status_t snake_cn_init(snake_cn_t *cn, const snake_cn_config_t *c)
{
    snake_can_tx_t tx;
    snake_status_t st;
    uint16_t i;
    if (cn == NULL || c == NULL) return SNAKE_E_NULL;
#if SNAKE_CN_MAX_JOINTS < SNAKE_CAN_MAX_JOINTS
    if (c->tx.can.n_joints > SNAKE_CN_MAX_JOINTS) return SNAKE_E_RANGE;
#endif
    if (snake_can_bus_cfg_check(&c->tx.can) != SNAKE_OK || c->fb_stale_ticks < 1u ||
        c->imu_stale_ticks < 1u || c->fd > 1u || c->lockstep > 1u || c->dir_relative > 1u) {
        return SNAKE_E_RANGE;
    }
    st = snake_can_tx_init(&tx, &c->tx);
    if (st != SNAKE_OK) return st;
    cn->cfg = *c;
    cn->tx = tx;
    for (i = 0; i < SNAKE_CN_MAX_JOINTS; ++i) {
        cn->fb_phi[i] = 0.0f;
        cn->fb_torque[i] = 0.0f;
        cn->last_ref[i] = 0.0f;
        cn->fb_age[i] = 255u;
        cn->fb_counter[i] = 0u;
        cn->fb_state[i] = SNAKE_JN_LIMP;
        cn->fb_have[i] = 0u;
    }
    cn->imu_yaw = cn->imu_rate = 0.0f;
    cn->imu_age = 255u;
    cn->imu_counter = 0u;
    cn->imu_have = 0u;
    cn->e_last = 0.0f;
    cn->health.flags =
        SNAKE_CAN_HEALTH_IMU_STALE | SNAKE_CAN_HEALTH_FB_STALE | SNAKE_CAN_HEALTH_DIR_FROZEN;
    cn->health.n_stale = (uint8_t)c->tx.can.n_joints;
    cn->health.first_stale = 1u;
    cn->health.imu_age = 255u;
    cn->health.heading = 0.0f;
    cn->health.fb_age_max = 255u;
    cn->health_sent_flags = 0xFFu;
    cn->fb_frames = cn->imu_frames = cn->dup_frames = cn->bad_frames = 0u;
    return SNAKE_OK;
}

/* SNAKE_E_RANGE for a node corrupted behind the API: the joint count the
 * per-joint arrays are indexed with out of range or not the schedule's,
 * or a STATUS period of 0. */
static snake_status_t cn_state_check(const snake_cn_t *cn)
{
    if (snake_can_bus_cfg_check(&cn->cfg.tx.can) != SNAKE_OK ||
        cn->tx.cfg.can.n_joints != cn->cfg.tx.can.n_joints || cn->cfg.tx.status_every == 0u) {
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

/* A frame classified as JOINT_FB_joint (snake_cn_rx): decoded without
 * classifying it again (bus_internal.h). */
static snake_status_t rx_fb(snake_cn_t *cn, const snake_canfd_frame_t *frame, uint8_t joint)
{
    snake_can_fb_t fb;
    uint8_t j;
    if (fw_can_decode_fb_joint(frame, joint, &fb) != SNAKE_OK) {
        cn->bad_frames++;
        return SNAKE_E_RANGE;
    }
    j = (uint8_t)(fb.joint - 1u);
    if (cn->fb_have[j] && cn->fb_counter[j] == fb.counter) {
        cn->dup_frames++; /* a duplicate, or an old frame arriving late */
        return SNAKE_OK;
    }
    cn->fb_phi[j] = fb.phi;
    cn->fb_torque[j] = fb.torque;
    cn->fb_state[j] = fb.state;
    cn->fb_counter[j] = fb.counter;
    cn->fb_have[j] = 1u;
    cn->fb_age[j] = 0u;
    cn->fb_frames++;
    return SNAKE_OK;
}

static snake_status_t rx_imu(snake_cn_t *cn, const snake_canfd_frame_t *frame)
{
    snake_can_imu_t imu;
    if (snake_can_decode_imu(&cn->cfg.tx.can, frame, &imu) != SNAKE_OK || !imu.valid) {
        cn->bad_frames++;
        return SNAKE_E_RANGE;
    }
    if (cn->imu_have && cn->imu_counter == imu.counter) {
        cn->dup_frames++;
        return SNAKE_OK;
    }
    cn->imu_yaw = imu.yaw;
    cn->imu_rate = imu.yaw_rate;
    cn->imu_counter = imu.counter;
    cn->imu_have = 1u;
    cn->imu_age = 0u;
    cn->imu_frames++;
    return SNAKE_OK;
}

snake_status_t snake_cn_rx(snake_cn_t *cn, const snake_canfd_frame_t *frame)
{
    uint8_t joint = 0u;
    if (cn == NULL || frame == NULL) return SNAKE_E_NULL;
    switch (snake_can_bus_classify(&cn->cfg.tx.can, frame->id, &joint)) {
    case SNAKE_CAN_BUS_FB: return rx_fb(cn, frame, joint);
    case SNAKE_CAN_BUS_IMU: return rx_imu(cn, frame);
    default: return SNAKE_E_NOT_FOUND;
    }
}

int snake_cn_have_tick(const snake_cn_t *cn, uint32_t tick)
{
    uint16_t i;
    if (cn == NULL || cn_state_check(cn) != SNAKE_OK) return 0;
    if (!cn->imu_have || cn->imu_age != 0u || cn->imu_counter != (uint8_t)(tick & 0xFFu)) return 0;
    for (i = 0; i < cn->cfg.tx.can.n_joints; ++i) {
        if (!cn->fb_have[i] || cn->fb_age[i] != 0u ||
            cn->fb_counter[i] != (uint8_t)(tick & 0x0Fu)) {
            return 0;
        }
    }
    return 1;
}

snake_status_t snake_cn_estimate(snake_cn_t *cn, float theta_ref, float *theta_bar)
{
    const uint16_t nj = cn != NULL ? cn->cfg.tx.can.n_joints : 0u;
    snake_can_health_t h;
    float theta, sum, est;
    uint16_t i;
    if (cn == NULL || theta_bar == NULL) return SNAKE_E_NULL;
    if (!fw_finite(theta_ref)) return SNAKE_E_NONFINITE;
    if (cn_state_check(cn) != SNAKE_OK) return SNAKE_E_RANGE;
    h.flags = 0u;
    h.n_stale = 0u;
    h.first_stale = 0u;
    h.fb_age_max = 0u;
    h.imu_age = cn->imu_age;
    theta = cn->imu_yaw; /* theta_N */
    sum = theta;
    for (i = nj; i-- > 0u;) { /* joint i + 1 joins links i + 1 and i + 2 */
        int stale = !cn->fb_have[i] || cn->fb_age[i] >= cn->cfg.fb_stale_ticks;
        if (stale) {
            h.n_stale++;
            h.first_stale = (uint8_t)(i + 1u);
        }
        if (cn->fb_age[i] > h.fb_age_max) h.fb_age_max = cn->fb_age[i];
        theta += stale ? cn->last_ref[i] : cn->fb_phi[i];
        sum += theta;
    }
    est = fw_wrap_pi(sum / (float)(nj + 1u));
    if (h.n_stale > 0u) h.flags |= SNAKE_CAN_HEALTH_FB_STALE;
    if (!cn->imu_have || cn->imu_age >= cn->cfg.imu_stale_ticks) {
        h.flags |= SNAKE_CAN_HEALTH_IMU_STALE | SNAKE_CAN_HEALTH_DIR_FROZEN;
        *theta_bar = cn->cfg.dir_relative ? theta_ref : fw_wrap_pi(theta_ref - cn->e_last);
    } else {
        cn->e_last = fw_wrap_pi(theta_ref - est);
        *theta_bar = est;
    }
    if (cn->cfg.lockstep) h.flags |= SNAKE_CAN_HEALTH_LOCKSTEP;
    h.heading = est;
    cn->health = h;
    return SNAKE_OK;
}

/* Replace the classical reference frames of a built tick by FD ones. */
static snake_status_t to_fd(snake_cn_t *cn, const snake_can_frame_t *cf, size_t nc,
                            const float *phi_ref, snake_canfd_frame_t *out, size_t *n)
{
    size_t i, nf = 0u, k = 0u;
    int had_refs = 0;
    for (i = 0; i < nc; ++i) {
        if (snake_can_classify(&cn->cfg.tx.can, &cf[i], NULL) == SNAKE_CAN_KIND_REF) had_refs = 1;
    }
    if (had_refs) {
        uint8_t seq = (uint8_t)(cn->tx.seq - 1u); /* the tick just built */
        snake_status_t st = snake_can_encode_refs_fd(&cn->cfg.tx.can, seq, phi_ref, out,
                                                     SNAKE_CAN_FD_MAX_REF_FRAMES, &nf);
        if (st != SNAKE_OK) return st;
    }
    k = nf;
    for (i = 0; i < nc; ++i) {
        if (snake_can_classify(&cn->cfg.tx.can, &cf[i], NULL) == SNAKE_CAN_KIND_REF) continue;
        (void)snake_canfd_from_classic(&cf[i], &out[k++]);
    }
    *n = k;
    return SNAKE_OK;
}

snake_status_t snake_cn_publish(snake_cn_t *cn, const float *phi_ref, uint16_t n_joints,
                                uint8_t mode, snake_status_t step_status, snake_canfd_frame_t *out,
                                size_t cap, size_t *n_out)
{
    snake_can_frame_t cf[SNAKE_CAN_TX_MAX_FRAMES];
    snake_can_tx_t saved;
    size_t nc = 0u, n = 0u, i;
    uint32_t t;
    snake_status_t st;
    if (cn == NULL || phi_ref == NULL || out == NULL || n_out == NULL) return SNAKE_E_NULL;
    if (cap < SNAKE_CN_MAX_FRAMES || cn_state_check(cn) != SNAKE_OK) return SNAKE_E_RANGE;
    saved = cn->tx;
    t = cn->tx.tick;
    st = snake_can_tx_build(&cn->tx, phi_ref, n_joints, mode, step_status, cf,
                            SNAKE_CAN_TX_MAX_FRAMES, &nc);
    if (st != SNAKE_OK) return st;
    if (cn->cfg.fd) {
        st = to_fd(cn, cf, nc, phi_ref, out, &n);
        if (st != SNAKE_OK) {
            cn->tx = saved;
            return st;
        }
    } else {
        for (i = 0; i < nc; ++i) (void)snake_canfd_from_classic(&cf[i], &out[n++]);
    }
    if (t % cn->cfg.tx.status_every == 0u || cn->health.flags != cn->health_sent_flags) {
        if (snake_can_encode_health(&cn->cfg.tx.can, &cn->health, &out[n]) == SNAKE_OK) {
            cn->health_sent_flags = cn->health.flags;
            n++;
        }
    }
    if (cn->tx.rejected == saved.rejected) {
        for (i = 0; i < n_joints; ++i) cn->last_ref[i] = phi_ref[i];
    }
    for (i = 0; i < n_joints; ++i) {
        if (cn->fb_age[i] < 255u) cn->fb_age[i]++;
    }
    if (cn->imu_age < 255u) cn->imu_age++;
    *n_out = n;
    return SNAKE_OK;
}
