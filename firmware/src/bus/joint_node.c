/* SPDX-License-Identifier: MIT
 * joint_node.c - one joint module on the bus (snake/joint_node.h).
 */
#include "snake/joint_node.h"

#include "../fw_internal.h"

snake_status_t snake_jn_config_check(const snake_jn_config_t *c)
{
    snake_status_t st;
    if (c == NULL) return SNAKE_E_NULL;
    st = snake_can_bus_cfg_check(&c->can);
    if (st != SNAKE_OK) return st;
    st = snake_jc_config_check(&c->jc);
    if (st != SNAKE_OK) return st;
    if (!fw_finite(c->joint_limit)) return SNAKE_E_NONFINITE;
    if (c->joint < 1u || c->joint > c->can.n_joints || !(c->joint_limit > 0.0f) ||
        c->joint_limit > SNAKE_PI || c->t_hold < 1u || c->t_limp <= c->t_hold) {
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

snake_status_t snake_jn_config_default(snake_jn_config_t *c, uint8_t joint, uint16_t n_joints,
                                       const snake_jc_config_t *jc)
{
    snake_jn_config_t t;
    snake_status_t st;
    if (c == NULL || jc == NULL) return SNAKE_E_NULL;
    t.can.base_id = SNAKE_CAN_DEFAULT_BASE_ID;
    t.can.n_joints = n_joints;
    t.joint = joint;
    t.jc = *jc;
    t.joint_limit = 1.57079633f;
    t.t_hold = SNAKE_JN_DEFAULT_T_HOLD;
    t.t_limp = SNAKE_JN_DEFAULT_T_LIMP;
    st = snake_jn_config_check(&t);
    if (st == SNAKE_E_RANGE &&
        (joint < 1u || joint > n_joints || n_joints > SNAKE_CAN_MAX_JOINTS)) {
        return SNAKE_E_RANGE;
    }
    if (st != SNAKE_OK) return st;
    *c = t;
    return SNAKE_OK;
}

snake_status_t snake_jn_init(snake_jn_t *jn, const snake_jn_config_t *c)
{
    snake_status_t st;
    if (jn == NULL) return SNAKE_E_NULL;
    st = snake_jn_config_check(c);
    if (st != SNAKE_OK) return st;
    jn->cfg = *c;
    jn->ref = 0.0f;
    jn->torque = 0.0f;
    jn->ref_seq = 0u;
    jn->have_ref = 0u;
    jn->fresh = 0u;
    jn->version_ok = 1u;
    jn->state = SNAKE_JN_LIMP;
    jn->fb_counter = 0u;
    jn->since_ref = c->t_limp;
    jn->ticks = 0u;
    jn->refs_accepted = 0u;
    jn->refs_old = 0u;
    jn->refs_refused = 0u;
    return SNAKE_OK;
}

/* Take reference phi with Seq seq for this node. */
static snake_status_t take_ref(snake_jn_t *jn, uint8_t seq, float phi)
{
    int8_t ahead;
    uint8_t d = (uint8_t)(seq - jn->ref_seq);
    if (!jn->version_ok) {
        jn->refs_refused++;
        return SNAKE_E_RANGE;
    }
    ahead = (d >= 128u) ? -1 : (int8_t)d; /* serial-number order */
    if (jn->have_ref && !(ahead > 0 || (jn->since_ref >= jn->cfg.t_hold && d != 0u))) {
        jn->refs_old++;
        return SNAKE_OK;
    }
    if (phi > jn->cfg.joint_limit) phi = jn->cfg.joint_limit;
    if (phi < -jn->cfg.joint_limit) phi = -jn->cfg.joint_limit;
    jn->ref = phi;
    jn->ref_seq = seq;
    jn->have_ref = 1u;
    jn->fresh = 1u;
    jn->refs_accepted++;
    return SNAKE_OK;
}

static snake_status_t rx_heartbeat(snake_jn_t *jn, const snake_canfd_frame_t *frame)
{
    snake_can_frame_t cf;
    snake_can_heartbeat_t hb;
    snake_can_cfg_t c = jn->cfg.can;
    if (snake_canfd_to_classic(frame, &cf) != SNAKE_OK) {
        jn->refs_refused++;
        return SNAKE_E_RANGE;
    }
    if (c.base_id > SNAKE_CAN_MAX_BASE_ID) return SNAKE_E_NOT_FOUND;
    if (snake_can_decode_heartbeat(&c, &cf, &hb) != SNAKE_OK) {
        jn->refs_refused++;
        return SNAKE_E_RANGE;
    }
    jn->version_ok = (hb.version == SNAKE_CAN_PROTOCOL_VERSION) ? 1u : 0u;
    if (!jn->version_ok) jn->refs_refused++;
    return jn->version_ok ? SNAKE_OK : SNAKE_E_RANGE;
}

static snake_status_t rx_ref(snake_jn_t *jn, const snake_canfd_frame_t *frame, uint8_t g)
{
    snake_can_frame_t cf;
    snake_can_ref_t r;
    uint8_t slot = (uint8_t)(jn->cfg.joint - 1u);
    if (g != slot / SNAKE_CAN_JOINTS_PER_FRAME) return SNAKE_E_NOT_FOUND;
    if (snake_canfd_to_classic(frame, &cf) != SNAKE_OK ||
        snake_can_decode_ref(&jn->cfg.can, &cf, &r) != SNAKE_OK) {
        jn->refs_refused++;
        return SNAKE_E_RANGE;
    }
    return take_ref(jn, r.seq, r.phi[slot - r.first_joint]);
}

static snake_status_t rx_ref_fd(snake_jn_t *jn, const snake_canfd_frame_t *frame, uint8_t h)
{
    snake_can_ref_fd_t r;
    uint8_t slot = (uint8_t)(jn->cfg.joint - 1u);
    if (h != slot / SNAKE_CAN_FD_JOINTS_PER_FRAME) return SNAKE_E_NOT_FOUND;
    if (snake_can_decode_ref_fd(&jn->cfg.can, frame, &r) != SNAKE_OK) {
        jn->refs_refused++;
        return SNAKE_E_RANGE;
    }
    return take_ref(jn, r.seq, r.phi[slot - r.first_joint]);
}

snake_status_t snake_jn_rx(snake_jn_t *jn, const snake_canfd_frame_t *frame)
{
    uint8_t ix = 0u;
    if (jn == NULL || frame == NULL) return SNAKE_E_NULL;
    switch (snake_can_bus_classify(&jn->cfg.can, frame->id, &ix)) {
    case SNAKE_CAN_BUS_HEARTBEAT: return rx_heartbeat(jn, frame);
    case SNAKE_CAN_BUS_REF: return rx_ref(jn, frame, ix);
    case SNAKE_CAN_BUS_REF_FD: return rx_ref_fd(jn, frame, ix);
    default: return SNAKE_E_NOT_FOUND;
    }
}

int snake_jn_has_ref(const snake_jn_t *jn, uint8_t seq)
{
    return (jn != NULL && jn->fresh && jn->ref_seq == seq) ? 1 : 0;
}

/* The watchdog's state for the current since_ref. */
static uint8_t watchdog_state(const snake_jn_t *jn)
{
    if (!jn->version_ok) return SNAKE_JN_FAULT;
    if (!jn->have_ref || jn->since_ref >= jn->cfg.t_limp) return SNAKE_JN_LIMP;
    if (jn->since_ref >= jn->cfg.t_hold) return SNAKE_JN_SAFE_HOLD;
    return (jn->since_ref > 0u) ? SNAKE_JN_STALE_REF : SNAKE_JN_OK;
}

snake_status_t snake_jn_step(snake_jn_t *jn, float phi, float phi_dot, float *u)
{
    float ref, v = 0.0f;
    if (jn == NULL || u == NULL) return SNAKE_E_NULL;
    if (jn->fresh)
        jn->since_ref = 0u;
    else if (jn->since_ref < 0xFFFFu)
        jn->since_ref++;
    jn->fresh = 0u;
    jn->ticks++;
    if (!fw_finite(phi) || !fw_finite(phi_dot)) {
        jn->state = SNAKE_JN_FAULT;
        jn->torque = 0.0f;
        *u = 0.0f;
        return SNAKE_E_NONFINITE;
    }
    jn->state = watchdog_state(jn);
    if (jn->state != SNAKE_JN_LIMP && jn->state != SNAKE_JN_FAULT) {
        ref = jn->ref;
        if (snake_jc_torques(&jn->cfg.jc, 1u, &ref, &phi, &phi_dot, &v) != SNAKE_OK) v = 0.0f;
    }
    jn->torque = v;
    *u = v;
    return SNAKE_OK;
}

snake_status_t snake_jn_feedback(snake_jn_t *jn, float phi, float phi_dot,
                                 snake_canfd_frame_t *frame)
{
    snake_can_fb_t fb;
    if (jn == NULL || frame == NULL) return SNAKE_E_NULL;
    fb.joint = jn->cfg.joint;
    fb.phi = phi;
    fb.phi_dot = fw_finite(phi_dot) ? phi_dot : 0.0f;
    fb.torque = jn->torque;
    fb.state = jn->state;
    fb.no_ref = jn->have_ref ? 0u : 1u;
    fb.counter = (uint8_t)(jn->fb_counter & 0x0Fu);
    fb.ref_seq = jn->ref_seq;
    if (!fw_finite(phi) || fabsf(phi) > SNAKE_CAN_REF_MAX_RAD) {
        fb.phi = 0.0f;
        fb.state = SNAKE_JN_FAULT;
    }
    if (snake_can_encode_fb(&jn->cfg.can, &fb, frame) != SNAKE_OK) return SNAKE_E_RANGE;
    jn->fb_counter = (uint8_t)((jn->fb_counter + 1u) & 0x0Fu);
    return SNAKE_OK;
}
