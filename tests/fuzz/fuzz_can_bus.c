/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the protocol-2 bus nodes (snake/can_bus.h,
 * snake/joint_node.h, snake/ctrl_node.h) fed frames off the wire.
 *
 * Input: a joint node's and a controller node's configuration (valid ones
 * mostly, sometimes corrupt; a refused init leaves the node untouched and
 * the default configuration is used), then up to 96 operations: a raw
 * classical or FD frame (any id, length, flags, payload) to both nodes; a
 * well-formed frame built by an encoder from fuzzed fields (sometimes with
 * one byte or its length spoilt) to both nodes; a joint-node tick (step +
 * feedback, the feedback frame to the controller); a controller tick
 * (estimate + publish, its frames to the joint node); the can_bus.h decoders
 * on a raw frame for a fuzzed cfg, with re-encoding; the encoders on fuzzed
 * fields, with decoding.
 *
 * Invariants: every status is a snake_status_t; a refused call leaves the
 * node, and its outputs, byte-identical (memcmp), but for what the headers
 * say it counts (refs_refused, bad_frames, dup_frames) or sets (a non-finite
 * sample puts the joint node in FAULT, u = 0); the joint node's watchdog
 * state and freshness follow the header's table (a model of since_ref kept
 * here); torques are finite and within +-u_max, zero in LIMP and FAULT; the
 * reference acted on is within +-joint_limit and is the frame's value;
 * feedback decodes back to the node's state; the controller's theta_bar is
 * finite and in (-pi, pi] (theta_ref itself when frozen, relative), its
 * CTRL_HEALTH is consistent with its ages; what it publishes is a valid
 * frame of its own ID range, its references finite, within +-3.2767 rad and
 * the phi_ref given (to 0.5e-4 rad), FD or classical as configured; decoders
 * and encoders round trip to the wire's quantisation. */
#include <stdio.h>
#include "fuzz_util.h"
#include "snake/can_bus.h"
#include "snake/ctrl_node.h"
#include "snake/joint_node.h"

#define PI_HI 3.14159274f /* float(pi): wrap_pi's bound, rounded up */
/* half a step of the 0.0001 rad scale, and the float rounding of x * 1e4 and
 * of both values (a few ulp at 3.3 rad) */
#define Q_REF 0.506e-4f

typedef struct {
    snake_jn_t jn;
    snake_cn_t cn;
    uint16_t since; /* the model of jn.since_ref */
} bus_t;

static float sample(fz_t *f)
{
    return (fz_u8(f) & 3u) ? fz_range(f, -4.0f, 4.0f) : fz_float(f);
}

/* theta_ref: mostly sane, sometimes any float (huge ones included). */
static float heading(fz_t *f)
{
    return (fz_u8(f) & 3u) ? fz_range(f, -10.0f, 10.0f) : fz_float(f);
}

static float clampf(float x, float lim)
{
    return x > lim ? lim : (x < -lim ? -lim : x);
}

static float sat(float x, float lim)
{
    return clampf(x, lim);
}

/* ---- configurations ---------------------------------------------------- */

static void make_nodes(fz_t *f, bus_t *b)
{
    snake_jn_config_t jc;
    snake_cn_config_t cc;
    snake_jn_t keep_jn;
    snake_cn_t keep_cn;
    snake_jc_config_t gains = {20.0f, 1.0f, 5.0f};
    const uint8_t how = fz_u8(f);
    uint16_t n = (uint16_t)(1u + fz_u8(f) % SNAKE_CAN_MAX_JOINTS);
    int st;

    memset(&jc, 0, sizeof jc);
    jc.can.base_id = (uint16_t)(fz_u16(f) % (SNAKE_CAN_BUS_MAX_BASE_ID + 1u));
    jc.can.n_joints = n;
    jc.joint = (uint8_t)(1u + fz_u8(f) % n);
    jc.jc.kp = fz_range(f, 0.0f, 200.0f);
    jc.jc.kd = fz_range(f, 0.0f, 20.0f);
    jc.jc.u_max = fz_range(f, 0.01f, 50.0f);
    jc.joint_limit = fz_range(f, 0.01f, 3.14159f);
    jc.t_hold = (uint16_t)(1u + fz_u8(f) % 20u);
    jc.t_limp = (uint16_t)(jc.t_hold + 1u + fz_u8(f) % 100u);
    if ((how & 7u) == 0u) { /* corrupt one field */
        switch (fz_u8(f) % 9u) {
        case 0: jc.can.base_id = fz_u16(f); break;
        case 1: jc.can.n_joints = fz_u16(f); break;
        case 2: jc.joint = fz_u8(f); break;
        case 3: jc.jc.kp = fz_float(f); break;
        case 4: jc.jc.kd = fz_float(f); break;
        case 5: jc.jc.u_max = fz_float(f); break;
        case 6: jc.joint_limit = fz_float(f); break;
        case 7: jc.t_hold = fz_u16(f); break;
        default: jc.t_limp = fz_u16(f); break;
        }
    }
    memset(&b->jn, 0x5A, sizeof b->jn);
    keep_jn = b->jn;
    st = snake_jn_init(&b->jn, &jc);
    FZ_CHECK(fz_status_known(st));
    FZ_CHECK(st == snake_jn_config_check(&jc));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&b->jn, &keep_jn, sizeof b->jn) == 0);
        FZ_CHECK(snake_jn_config_default(&jc, 1u, n, &gains) == SNAKE_OK);
        FZ_CHECK(snake_jn_init(&b->jn, &jc) == SNAKE_OK);
    }
    FZ_CHECK(b->jn.state == SNAKE_JN_LIMP && !b->jn.have_ref && b->jn.version_ok);
    b->since = b->jn.since_ref;

    FZ_CHECK(snake_cn_config_default(&cc, (uint16_t)(b->jn.cfg.can.n_joints + 1u)) == SNAKE_OK);
    cc.tx.can.base_id = b->jn.cfg.can.base_id;
    cc.tx.period_us = fz_u16(f);
    cc.tx.status_every = (uint16_t)(1u + fz_u8(f) % 16u);
    cc.tx.heartbeat_every = (uint16_t)(1u + fz_u8(f) % 16u);
    cc.fb_stale_ticks = (uint8_t)(1u + fz_u8(f) % 10u);
    cc.imu_stale_ticks = (uint8_t)(1u + fz_u8(f) % 10u);
    cc.fd = (uint8_t)(fz_u8(f) & 1u);
    cc.lockstep = (uint8_t)(fz_u8(f) & 1u);
    cc.dir_relative = (uint8_t)(fz_u8(f) & 1u);
    if ((how & 0x38u) == 0u) {
        switch (fz_u8(f) % 8u) {
        case 0: cc.tx.can.base_id = fz_u16(f); break;
        case 1: cc.tx.can.n_joints = fz_u16(f); break;
        case 2: cc.tx.status_every = fz_u16(f); break;
        case 3: cc.tx.heartbeat_every = fz_u16(f); break;
        case 4: cc.fb_stale_ticks = fz_u8(f); break;
        case 5: cc.imu_stale_ticks = fz_u8(f); break;
        case 6: cc.fd = fz_u8(f); break;
        default: cc.dir_relative = fz_u8(f); break;
        }
    }
    memset(&b->cn, 0x3C, sizeof b->cn);
    keep_cn = b->cn;
    st = snake_cn_init(&b->cn, &cc);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&b->cn, &keep_cn, sizeof b->cn) == 0);
        FZ_CHECK(snake_cn_config_default(&cc, (uint16_t)(b->jn.cfg.can.n_joints + 1u)) == SNAKE_OK);
        cc.tx.can.base_id = b->jn.cfg.can.base_id;
        FZ_CHECK(snake_cn_init(&b->cn, &cc) == SNAKE_OK);
    }
    FZ_CHECK(b->cn.health_sent_flags == 0xFFu && !b->cn.imu_have);
}

/* ---- the joint node ---------------------------------------------------- */

/* The reference value a frame carries for joint `joint`, if it decodes. */
static int frame_ref(const snake_can_cfg_t *cfg, const snake_canfd_frame_t *fr, uint8_t joint,
                     uint8_t *seq, float *phi)
{
    const uint8_t slot = (uint8_t)(joint - 1u);
    snake_can_frame_t cf;
    snake_can_ref_t r;
    snake_can_ref_fd_t rf;
    if (snake_canfd_to_classic(fr, &cf) == SNAKE_OK && snake_can_decode_ref(cfg, &cf, &r) == 0 &&
        slot >= r.first_joint && slot < r.first_joint + r.count) {
        *seq = r.seq;
        *phi = r.phi[slot - r.first_joint];
        return 1;
    }
    if (snake_can_decode_ref_fd(cfg, fr, &rf) == SNAKE_OK && slot >= rf.first_joint &&
        slot < rf.first_joint + rf.count) {
        *seq = rf.seq;
        *phi = rf.phi[slot - rf.first_joint];
        return 1;
    }
    return 0;
}

static void jn_rx(bus_t *b, const snake_canfd_frame_t *fr)
{
    snake_jn_t *jn = &b->jn;
    snake_jn_t keep = *jn;
    uint8_t ix = 0u, seq = 0u;
    float phi = 0.0f;
    const snake_can_bus_kind_t kind = snake_can_bus_classify(&jn->cfg.can, fr->id, &ix);
    const uint8_t slot = (uint8_t)(jn->cfg.joint - 1u);
    const int mine = (kind == SNAKE_CAN_BUS_HEARTBEAT) ||
                     (kind == SNAKE_CAN_BUS_REF && ix == slot / SNAKE_CAN_JOINTS_PER_FRAME) ||
                     (kind == SNAKE_CAN_BUS_REF_FD && ix == slot / SNAKE_CAN_FD_JOINTS_PER_FRAME);
    const int st = snake_jn_rx(jn, fr);

    FZ_CHECK(fz_status_known(st));
    FZ_CHECK(st == SNAKE_OK || st == SNAKE_E_NOT_FOUND || st == SNAKE_E_RANGE);
    if (!mine) FZ_CHECK(st == SNAKE_E_NOT_FOUND);
    if (st == SNAKE_E_NOT_FOUND) {
        FZ_CHECK(memcmp(jn, &keep, sizeof keep) == 0);
        return;
    }
    FZ_CHECK(mine);
    if (kind == SNAKE_CAN_BUS_HEARTBEAT) {
        /* OK: version right (version_ok = 1); RANGE, counted: a wrong
         * version (version_ok = 0) or a malformed frame (version kept). */
        if (st == SNAKE_OK) {
            FZ_CHECK(jn->version_ok == 1u && jn->refs_refused == keep.refs_refused);
        } else {
            FZ_CHECK(jn->refs_refused == keep.refs_refused + 1u);
            if (fr->len == 8u && !(fr->flags & SNAKE_CANFD_FDF)) {
                FZ_CHECK(jn->version_ok == 0u && fr->data[5] != SNAKE_CAN_PROTOCOL_VERSION);
            } else {
                FZ_CHECK(jn->version_ok == keep.version_ok);
            }
        }
        keep.version_ok = jn->version_ok;
        keep.refs_refused = jn->refs_refused;
        FZ_CHECK(memcmp(jn, &keep, sizeof keep) == 0);
        return;
    }
    /* a reference frame for this node */
    if (st == SNAKE_E_RANGE) {
        FZ_CHECK(jn->refs_refused == keep.refs_refused + 1u);
        FZ_CHECK(!keep.version_ok || !frame_ref(&jn->cfg.can, fr, jn->cfg.joint, &seq, &phi));
        keep.refs_refused = jn->refs_refused;
        FZ_CHECK(memcmp(jn, &keep, sizeof keep) == 0);
        return;
    }
    FZ_CHECK(keep.version_ok);
    FZ_CHECK(frame_ref(&jn->cfg.can, fr, jn->cfg.joint, &seq, &phi));
    {
        const uint8_t d = (uint8_t)(seq - keep.ref_seq);
        const int ahead = d != 0u && d < 128u;
        const int fresh = !keep.have_ref || ahead || (keep.since_ref >= keep.cfg.t_hold && d != 0u);
        if (fresh) {
            FZ_CHECK(jn->refs_accepted == keep.refs_accepted + 1u);
            FZ_CHECK(jn->ref == clampf(phi, jn->cfg.joint_limit));
            FZ_CHECK(fz_finite(jn->ref) && fabsf(jn->ref) <= jn->cfg.joint_limit);
            FZ_CHECK(jn->ref_seq == seq && jn->have_ref && jn->fresh);
            FZ_CHECK(snake_jn_has_ref(jn, seq) == 1);
            keep.refs_accepted = jn->refs_accepted;
            keep.ref = jn->ref;
            keep.ref_seq = seq;
            keep.have_ref = 1u;
            keep.fresh = 1u;
        } else {
            FZ_CHECK(jn->refs_old == keep.refs_old + 1u);
            keep.refs_old = jn->refs_old;
        }
    }
    FZ_CHECK(memcmp(jn, &keep, sizeof keep) == 0);
}

static void cn_rx(bus_t *b, const snake_canfd_frame_t *fr);

static void jn_tick(fz_t *f, bus_t *b)
{
    snake_jn_t *jn = &b->jn;
    const snake_jn_t keep = *jn;
    const float phi = sample(f), phi_dot = sample(f);
    float u = -777.0f;
    snake_canfd_frame_t fr;
    snake_can_fb_t fb;
    int st, want_state;

    b->since = keep.fresh ? 0u : (b->since < 0xFFFFu ? (uint16_t)(b->since + 1u) : b->since);
    st = snake_jn_step(jn, phi, phi_dot, &u);
    FZ_CHECK(fz_status_known(st));
    FZ_CHECK(jn->since_ref == b->since && jn->ticks == keep.ticks + 1u && !jn->fresh);
    if (!fz_finite(phi) || !fz_finite(phi_dot)) {
        FZ_CHECK(st == SNAKE_E_NONFINITE);
        FZ_CHECK(u == 0.0f && jn->torque == 0.0f && jn->state == SNAKE_JN_FAULT);
    } else {
        FZ_CHECK(st == SNAKE_OK);
        if (!jn->version_ok)
            want_state = SNAKE_JN_FAULT;
        else if (!jn->have_ref || b->since >= jn->cfg.t_limp)
            want_state = SNAKE_JN_LIMP;
        else if (b->since >= jn->cfg.t_hold)
            want_state = SNAKE_JN_SAFE_HOLD;
        else
            want_state = b->since > 0u ? SNAKE_JN_STALE_REF : SNAKE_JN_OK;
        FZ_CHECK(jn->state == want_state);
        FZ_CHECK(fz_finite(u) && fabsf(u) <= jn->cfg.jc.u_max && u == jn->torque);
        if (want_state == SNAKE_JN_LIMP || want_state == SNAKE_JN_FAULT) {
            FZ_CHECK(u == 0.0f);
        } else {
            float ref = jn->ref, p = phi, pd = phi_dot, v = 0.0f;
            FZ_CHECK(snake_jc_torques(&jn->cfg.jc, 1u, &ref, &p, &pd, &v) == SNAKE_OK);
            FZ_CHECK(u == v);
        }
    }
    /* the rest is as before */
    {
        snake_jn_t t = keep;
        t.since_ref = jn->since_ref;
        t.fresh = 0u;
        t.ticks = jn->ticks;
        t.state = jn->state;
        t.torque = jn->torque;
        FZ_CHECK(memcmp(jn, &t, sizeof t) == 0);
    }
    /* feedback: sometimes with another angle than the one stepped on */
    {
        const float fphi = (fz_u8(f) & 7u) ? phi : sample(f);
        const float fdot = phi_dot;
        const uint8_t c0 = jn->fb_counter;
        memset(&fr, 0xA5, sizeof fr);
        st = snake_jn_feedback(jn, fphi, fdot, &fr);
        FZ_CHECK(st == SNAKE_OK);
        FZ_CHECK(jn->fb_counter == ((c0 + 1u) & 0x0Fu));
        FZ_CHECK(snake_can_decode_fb(&jn->cfg.can, &fr, &fb) == SNAKE_OK);
        FZ_CHECK(fb.joint == jn->cfg.joint && fb.counter == c0 && fb.ref_seq == jn->ref_seq);
        FZ_CHECK(fb.no_ref == (jn->have_ref ? 0u : 1u));
        if (fz_finite(fphi) && fabsf(fphi) <= SNAKE_CAN_REF_MAX_RAD) {
            FZ_CHECK(fb.state == jn->state && fabsf(fb.phi - fphi) <= Q_REF);
        } else {
            FZ_CHECK(fb.state == SNAKE_JN_FAULT && fb.phi == 0.0f);
        }
        FZ_CHECK(fabsf(fb.torque - sat(jn->torque, 32.767f)) <= 0.506e-3f);
        FZ_CHECK(fabsf(fb.phi_dot - (fz_finite(fdot) ? sat(fdot, 32.767f) : 0.0f)) <= 0.506e-3f);
        cn_rx(b, &fr);
    }
}

/* ---- the controller node ----------------------------------------------- */

static void cn_rx(bus_t *b, const snake_canfd_frame_t *fr)
{
    snake_cn_t *cn = &b->cn;
    snake_cn_t keep = *cn;
    const snake_can_bus_kind_t kind = snake_can_bus_classify(&cn->cfg.tx.can, fr->id, NULL);
    const int st = snake_cn_rx(cn, fr);
    snake_can_fb_t fb;
    snake_can_imu_t imu;

    FZ_CHECK(fz_status_known(st));
    FZ_CHECK(st == SNAKE_OK || st == SNAKE_E_NOT_FOUND || st == SNAKE_E_RANGE);
    if (kind != SNAKE_CAN_BUS_FB && kind != SNAKE_CAN_BUS_IMU) FZ_CHECK(st == SNAKE_E_NOT_FOUND);
    if (st == SNAKE_E_NOT_FOUND) {
        FZ_CHECK(memcmp(cn, &keep, sizeof keep) == 0);
        return;
    }
    if (st == SNAKE_E_RANGE) {
        FZ_CHECK(cn->bad_frames == keep.bad_frames + 1u);
        if (kind == SNAKE_CAN_BUS_FB)
            FZ_CHECK(snake_can_decode_fb(&cn->cfg.tx.can, fr, &fb) != SNAKE_OK);
        else
            FZ_CHECK(snake_can_decode_imu(&cn->cfg.tx.can, fr, &imu) != SNAKE_OK || !imu.valid);
        keep.bad_frames = cn->bad_frames;
        FZ_CHECK(memcmp(cn, &keep, sizeof keep) == 0);
        return;
    }
    if (kind == SNAKE_CAN_BUS_FB) {
        uint8_t j;
        FZ_CHECK(snake_can_decode_fb(&cn->cfg.tx.can, fr, &fb) == SNAKE_OK);
        j = (uint8_t)(fb.joint - 1u);
        if (keep.fb_have[j] && keep.fb_counter[j] == fb.counter) {
            FZ_CHECK(cn->dup_frames == keep.dup_frames + 1u);
            keep.dup_frames = cn->dup_frames;
        } else {
            FZ_CHECK(cn->fb_phi[j] == fb.phi && cn->fb_torque[j] == fb.torque);
            FZ_CHECK(cn->fb_state[j] == fb.state && cn->fb_counter[j] == fb.counter);
            FZ_CHECK(cn->fb_have[j] == 1u && cn->fb_age[j] == 0u);
            FZ_CHECK(cn->fb_frames == keep.fb_frames + 1u);
            keep.fb_phi[j] = fb.phi;
            keep.fb_torque[j] = fb.torque;
            keep.fb_state[j] = fb.state;
            keep.fb_counter[j] = fb.counter;
            keep.fb_have[j] = 1u;
            keep.fb_age[j] = 0u;
            keep.fb_frames = cn->fb_frames;
        }
    } else {
        FZ_CHECK(snake_can_decode_imu(&cn->cfg.tx.can, fr, &imu) == SNAKE_OK && imu.valid);
        FZ_CHECK(imu.yaw > -PI_HI && imu.yaw <= PI_HI); /* every raw yaw decodes into (-pi, pi] */
        if (keep.imu_have && keep.imu_counter == imu.counter) {
            FZ_CHECK(cn->dup_frames == keep.dup_frames + 1u);
            keep.dup_frames = cn->dup_frames;
        } else {
            FZ_CHECK(cn->imu_yaw == imu.yaw && cn->imu_rate == imu.yaw_rate);
            FZ_CHECK(cn->imu_counter == imu.counter && cn->imu_have && cn->imu_age == 0u);
            FZ_CHECK(cn->imu_frames == keep.imu_frames + 1u);
            keep.imu_yaw = imu.yaw;
            keep.imu_rate = imu.yaw_rate;
            keep.imu_counter = imu.counter;
            keep.imu_have = 1u;
            keep.imu_age = 0u;
            keep.imu_frames = cn->imu_frames;
        }
    }
    FZ_CHECK(memcmp(cn, &keep, sizeof keep) == 0);
}

static int wrapped(float a)
{
    return fz_finite(a) && a > -PI_HI && a <= PI_HI;
}

/* An angle in (-pi, pi] rounded to the wire's 0.0001 rad. */
static int wrapped_q(float a)
{
    return fz_finite(a) && fabsf(a) <= PI_HI + Q_REF;
}

static void cn_estimate(fz_t *f, bus_t *b)
{
    snake_cn_t *cn = &b->cn;
    snake_cn_t keep = *cn;
    const float theta_ref = heading(f);
    const uint16_t nj = cn->cfg.tx.can.n_joints;
    const snake_can_health_t *h = &cn->health;
    float tb = -999.0f;
    unsigned n_stale = 0u, first = 0u, age_max = 0u, i;
    int frozen, st;

    st = snake_cn_estimate(cn, theta_ref, &tb);
    FZ_CHECK(fz_status_known(st));
    if (!fz_finite(theta_ref)) {
        FZ_CHECK(st == SNAKE_E_NONFINITE && tb == -999.0f);
        FZ_CHECK(memcmp(cn, &keep, sizeof keep) == 0);
        return;
    }
    FZ_CHECK(st == SNAKE_OK);
    for (i = 0; i < nj; ++i) {
        if (!cn->fb_have[i] || cn->fb_age[i] >= cn->cfg.fb_stale_ticks) {
            n_stale++;
            if (first == 0u) first = i + 1u;
        }
        if (cn->fb_age[i] > age_max) age_max = cn->fb_age[i];
    }
    frozen = !cn->imu_have || cn->imu_age >= cn->cfg.imu_stale_ticks;
    FZ_CHECK(h->flags <= 0x0Fu);
    FZ_CHECK(h->n_stale == n_stale && h->first_stale == first && h->fb_age_max == age_max);
    FZ_CHECK(!!(h->flags & SNAKE_CAN_HEALTH_FB_STALE) == (n_stale > 0u));
    FZ_CHECK(!!(h->flags & SNAKE_CAN_HEALTH_IMU_STALE) == frozen);
    FZ_CHECK(!!(h->flags & SNAKE_CAN_HEALTH_DIR_FROZEN) == frozen);
    FZ_CHECK(!!(h->flags & SNAKE_CAN_HEALTH_LOCKSTEP) == cn->cfg.lockstep);
    FZ_CHECK(h->imu_age == cn->imu_age);
    FZ_CHECK(wrapped(h->heading));
    if (frozen && cn->cfg.dir_relative) {
        FZ_CHECK(tb == theta_ref);
    } else {
        FZ_CHECK(wrapped(tb));
        if (!frozen) FZ_CHECK(tb == h->heading);
    }
    if (frozen)
        FZ_CHECK(memcmp(&cn->e_last, &keep.e_last, sizeof keep.e_last) == 0);
    else
        FZ_CHECK(wrapped(cn->e_last));
    keep.health = cn->health;
    keep.e_last = cn->e_last;
    FZ_CHECK(memcmp(cn, &keep, sizeof keep) == 0);
}

static void cn_publish(fz_t *f, bus_t *b)
{
    snake_cn_t *cn = &b->cn;
    snake_cn_t keep = *cn;
    snake_canfd_frame_t out[SNAKE_CN_MAX_FRAMES + 2u], okeep[SNAKE_CN_MAX_FRAMES + 2u];
    float phi[SNAKE_CAN_MAX_JOINTS];
    const uint16_t nj_cfg = cn->cfg.tx.can.n_joints;
    const uint8_t how = fz_u8(f);
    uint16_t nj = nj_cfg;
    uint8_t mode = (uint8_t)(fz_u8(f) % 4u);
    snake_status_t step = SNAKE_OK;
    size_t cap = SNAKE_CN_MAX_FRAMES, n_out = 12345u, i;
    int st, encodable = 1, n_ref = 0, n_ref_fd = 0, n_health = 0;
    const snake_can_cfg_t *cfg = &cn->cfg.tx.can;

    for (i = 0; i < SNAKE_CAN_MAX_JOINTS; ++i) {
        phi[i] = (how & 0x40u) ? sample(f) : fz_range(f, -1.6f, 1.6f);
    }
    if ((how & 3u) == 0u) nj = fz_u8(f);
    if ((how & 0x0Cu) == 0u) mode = fz_u8(f);
    if ((how & 0x30u) == 0u) step = (snake_status_t)(int8_t)fz_u8(f);
    if ((how & 0x80u) && (fz_u8(f) & 3u) == 0u) cap = fz_u8(f) % (SNAKE_CN_MAX_FRAMES + 3u);
    memset(out, 0xA5, sizeof out);
    memcpy(okeep, out, sizeof out);

    st = snake_cn_publish(cn, phi, nj, mode, step, out, cap, &n_out);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(st == SNAKE_E_RANGE);
        FZ_CHECK(cap < SNAKE_CN_MAX_FRAMES || nj != nj_cfg || mode > SNAKE_CAN_MODE_MAX ||
                 !fz_status_known(step));
        FZ_CHECK(n_out == 12345u && memcmp(out, okeep, sizeof out) == 0);
        FZ_CHECK(memcmp(cn, &keep, sizeof keep) == 0);
        return;
    }
    FZ_CHECK(cap >= SNAKE_CN_MAX_FRAMES && nj == nj_cfg && mode <= SNAKE_CAN_MODE_MAX &&
             fz_status_known(step));
    FZ_CHECK(n_out <= cap && n_out <= SNAKE_CN_MAX_FRAMES);
    FZ_CHECK(memcmp(&out[n_out], &okeep[n_out],
                    (SNAKE_CN_MAX_FRAMES + 2u - n_out) * sizeof out[0]) == 0);
    for (i = 0; i < nj; ++i) {
        if (!fz_finite(phi[i]) || !(fabsf(phi[i]) * SNAKE_CAN_REF_PER_RAD < 32767.5f))
            encodable = 0;
    }
    FZ_CHECK(cn->tx.tick == keep.tx.tick + 1u);
    FZ_CHECK(cn->tx.rejected == keep.tx.rejected + (encodable ? 0u : 1u));
    for (i = 0; i < n_out; ++i) {
        const snake_canfd_frame_t *fr = &out[i];
        uint8_t ix = 0u;
        const snake_can_bus_kind_t kind = snake_can_bus_classify(cfg, fr->id, &ix);
        FZ_CHECK(fr->id >= cfg->base_id && fr->id - cfg->base_id < SNAKE_CAN_BUS_ID_SPAN);
        if (fr->flags & SNAKE_CANFD_FDF) {
            FZ_CHECK(fr->flags == (SNAKE_CANFD_FDF | SNAKE_CANFD_BRS) && fr->len == 64u);
            FZ_CHECK(kind == SNAKE_CAN_BUS_REF_FD);
        } else {
            FZ_CHECK(fr->flags == 0u && fr->len == 8u);
        }
        if (kind == SNAKE_CAN_BUS_REF_FD) {
            snake_can_ref_fd_t r;
            unsigned k;
            FZ_CHECK(cn->cfg.fd && encodable);
            FZ_CHECK(snake_can_decode_ref_fd(cfg, fr, &r) == SNAKE_OK);
            FZ_CHECK(r.seq == keep.tx.seq && r.group == (unsigned)n_ref_fd);
            for (k = 0; k < r.count; ++k) {
                const float p = r.phi[k];
                FZ_CHECK(fz_finite(p) && fabsf(p) <= SNAKE_CAN_REF_MAX_RAD);
                FZ_CHECK(fabsf(p - phi[r.first_joint + k]) <= Q_REF);
            }
            n_ref_fd++;
        } else if (kind == SNAKE_CAN_BUS_REF) {
            snake_can_frame_t cf;
            snake_can_ref_t r;
            unsigned k;
            FZ_CHECK(!cn->cfg.fd && encodable);
            FZ_CHECK(snake_canfd_to_classic(fr, &cf) == SNAKE_OK);
            FZ_CHECK(snake_can_decode_ref(cfg, &cf, &r) == SNAKE_OK);
            FZ_CHECK(r.seq == keep.tx.seq && r.group == (unsigned)n_ref);
            for (k = 0; k < r.count; ++k) {
                const float p = r.phi[k];
                FZ_CHECK(fz_finite(p) && fabsf(p) <= SNAKE_CAN_REF_MAX_RAD);
                FZ_CHECK(fabsf(p - phi[r.first_joint + k]) <= Q_REF);
            }
            n_ref++;
        } else if (kind == SNAKE_CAN_BUS_STATUS) {
            snake_can_frame_t cf;
            snake_can_status_t s;
            FZ_CHECK(snake_canfd_to_classic(fr, &cf) == SNAKE_OK);
            FZ_CHECK(snake_can_decode_status(cfg, &cf, &s) == SNAKE_OK);
            FZ_CHECK(s.mode == mode && s.n_joints == nj_cfg);
        } else if (kind == SNAKE_CAN_BUS_HEARTBEAT) {
            snake_can_frame_t cf;
            snake_can_heartbeat_t hb;
            FZ_CHECK(snake_canfd_to_classic(fr, &cf) == SNAKE_OK);
            FZ_CHECK(snake_can_decode_heartbeat(cfg, &cf, &hb) == SNAKE_OK);
            FZ_CHECK(hb.version == SNAKE_CAN_PROTOCOL_VERSION && hb.tick == keep.tx.tick);
        } else {
            snake_can_health_t h;
            FZ_CHECK(kind == SNAKE_CAN_BUS_HEALTH && n_health++ == 0);
            FZ_CHECK(i == n_out - 1u);
            FZ_CHECK(snake_can_decode_health(cfg, fr, &h) == SNAKE_OK);
            FZ_CHECK(h.flags == cn->health.flags && h.n_stale == cn->health.n_stale);
            FZ_CHECK(h.first_stale == cn->health.first_stale && h.imu_age == cn->health.imu_age);
            FZ_CHECK(h.fb_age_max == cn->health.fb_age_max);
            FZ_CHECK(fabsf(h.heading - cn->health.heading) <= Q_REF);
            FZ_CHECK(cn->health_sent_flags == cn->health.flags);
        }
    }
    if (encodable) {
        if (cn->cfg.fd)
            FZ_CHECK((unsigned)n_ref_fd == snake_can_fd_ref_frame_count(nj_cfg) && n_ref == 0);
        else
            FZ_CHECK((unsigned)n_ref == snake_can_ref_frame_count(nj_cfg) && n_ref_fd == 0);
    } else {
        FZ_CHECK(n_ref == 0 && n_ref_fd == 0);
    }
    if (keep.tx.tick % cn->cfg.tx.status_every == 0u || keep.health.flags != keep.health_sent_flags)
        FZ_CHECK(n_health == 1);
    else
        FZ_CHECK(n_health == 0);
    for (i = 0; i < nj_cfg; ++i) {
        FZ_CHECK(cn->last_ref[i] == (encodable ? phi[i] : keep.last_ref[i]));
        FZ_CHECK(cn->fb_age[i] == (keep.fb_age[i] < 255u ? keep.fb_age[i] + 1u : 255u));
    }
    FZ_CHECK(cn->imu_age == (keep.imu_age < 255u ? keep.imu_age + 1u : 255u));
    FZ_CHECK(cn->tx.seq == (uint8_t)(keep.tx.seq + 1u) && cn->tx.last_mode == mode);
    /* nothing else changed */
    keep.tx = cn->tx;
    memcpy(keep.last_ref, cn->last_ref, sizeof keep.last_ref);
    memcpy(keep.fb_age, cn->fb_age, sizeof keep.fb_age);
    keep.imu_age = cn->imu_age;
    keep.health_sent_flags = cn->health_sent_flags;
    FZ_CHECK(memcmp(cn, &keep, sizeof keep) == 0);
    /* the node's frames on the bus, to the joint node */
    for (i = 0; i < n_out; ++i) jn_rx(b, &out[i]);
}

/* ---- frames ------------------------------------------------------------ */

static const uint8_t fd_lens[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};

static void raw_frame(fz_t *f, uint16_t base, snake_canfd_frame_t *fr)
{
    const uint8_t how = fz_u8(f);
    unsigned i;
    memset(fr, 0, sizeof *fr);
    if ((how & 3u) == 0u)
        fr->id = fz_u32(f);
    else if ((how & 3u) == 1u)
        fr->id = fz_u16(f) & 0x7FFu;
    else
        fr->id = (uint32_t)base + fz_u8(f) % 0xA0u;
    if (how & 4u) {
        fr->flags = (how & 8u) ? fz_u8(f) : (uint8_t)(SNAKE_CANFD_FDF | SNAKE_CANFD_BRS);
        fr->len = (how & 16u) ? fz_u8(f) : fd_lens[fz_u8(f) & 15u];
    } else {
        fr->flags = 0u;
        fr->len = (how & 16u) ? fz_u8(f) : (uint8_t)(fz_u8(f) % 9u);
    }
    for (i = 0; i < fr->len && i < SNAKE_CANFD_MAX_LEN; ++i) fr->data[i] = fz_u8(f);
}

/* A frame of each kind through the encoders, fields fuzzed; 0 if refused. */
static int built_frame(fz_t *f, const bus_t *b, snake_canfd_frame_t *fr)
{
    const snake_can_cfg_t *cfg = &b->jn.cfg.can;
    const uint8_t kind = fz_u8(f);
    float phi[SNAKE_CAN_MAX_JOINTS];
    snake_can_frame_t cf[SNAKE_CAN_MAX_REF_FRAMES];
    snake_canfd_frame_t ff[SNAKE_CAN_FD_MAX_REF_FRAMES];
    size_t n = 0, i;
    int ok = 0;
    switch (kind % 6u) {
    case 0: {
        snake_can_fb_t fb;
        fb.joint = (uint8_t)(1u + fz_u8(f) % cfg->n_joints);
        fb.phi = sample(f);
        fb.phi_dot = sample(f);
        fb.torque = sample(f);
        fb.state = (uint8_t)(fz_u8(f) % 5u);
        fb.no_ref = (uint8_t)(fz_u8(f) & 1u);
        fb.counter = (uint8_t)(fz_u8(f) & 15u);
        fb.ref_seq = fz_u8(f);
        ok = snake_can_encode_fb(cfg, &fb, fr) == SNAKE_OK;
        break;
    }
    case 1: {
        snake_can_imu_t imu;
        imu.yaw = heading(f);
        imu.yaw_rate = sample(f);
        imu.counter = fz_u8(f);
        imu.valid = (uint8_t)(fz_u8(f) % 3u ? 1u : 0u);
        ok = snake_can_encode_imu(cfg, &imu, fr) == SNAKE_OK;
        break;
    }
    case 2:
    case 3: {
        const uint8_t seq = fz_u8(f);
        const uint8_t which = fz_u8(f);
        for (i = 0; i < SNAKE_CAN_MAX_JOINTS; ++i) phi[i] = sample(f);
        if (kind % 6u == 2u) {
            ok = snake_can_encode_refs(cfg, seq, phi, cf, SNAKE_CAN_MAX_REF_FRAMES, &n) == 0 &&
                 snake_canfd_from_classic(&cf[which % n], fr) == SNAKE_OK;
        } else {
            ok = snake_can_encode_refs_fd(cfg, seq, phi, ff, SNAKE_CAN_FD_MAX_REF_FRAMES, &n) == 0;
            if (ok) *fr = ff[which % n];
        }
        break;
    }
    case 4: {
        snake_can_heartbeat_t hb;
        hb.tick = fz_u32(f);
        hb.counter = fz_u8(f);
        hb.version = 0u;
        ok = snake_can_encode_heartbeat(cfg, &hb, cf) == SNAKE_OK &&
             snake_canfd_from_classic(&cf[0], fr) == SNAKE_OK;
        if (ok && (fz_u8(f) & 3u) == 0u) fr->data[5] = fz_u8(f); /* another version */
        break;
    }
    default: {
        snake_can_health_t h;
        h.flags = (uint8_t)(fz_u8(f) & 15u);
        h.n_stale = fz_u8(f);
        h.first_stale = fz_u8(f);
        h.imu_age = fz_u8(f);
        h.heading = fz_range(f, -3.2f, 3.2f);
        h.fb_age_max = fz_u8(f);
        ok = snake_can_encode_health(cfg, &h, fr) == SNAKE_OK;
        break;
    }
    }
    if (ok && (fz_u8(f) & 7u) == 0u) { /* spoil it */
        const uint8_t w = fz_u8(f);
        if (w & 1u)
            fr->len = fz_u8(f);
        else if (w & 2u)
            fr->flags ^= SNAKE_CANFD_FDF;
        else
            fr->data[fz_u8(f) % SNAKE_CANFD_MAX_LEN] = fz_u8(f);
    }
    return ok;
}

/* ---- the decoders and encoders directly -------------------------------- */

static void fuzz_cfg(fz_t *f, const bus_t *b, snake_can_cfg_t *cfg)
{
    const uint8_t how = fz_u8(f);
    *cfg = b->jn.cfg.can;
    if (how & 1u) cfg->base_id = (how & 2u) ? fz_u16(f) : (uint16_t)(fz_u16(f) % 0x762u);
    if (how & 4u) cfg->n_joints = (how & 8u) ? fz_u16(f) : (uint16_t)(1u + fz_u8(f) % 63u);
}

/* A saturating int16 field re-encoded: the same raw, but -32768 (decodable)
 * comes back as -32767 (the encoders saturate at +-32767). */
static int same_sat16(const uint8_t *re, const uint8_t *orig)
{
    if (orig[0] == 0x00u && orig[1] == 0x80u) return re[0] == 0x01u && re[1] == 0x80u;
    return re[0] == orig[0] && re[1] == orig[1];
}

static void decoders(fz_t *f, const bus_t *b)
{
    snake_can_cfg_t cfg;
    snake_canfd_frame_t fr, re;
    snake_can_fb_t fb, fb2, fbk;
    snake_can_imu_t imu, imu2, imuk;
    snake_can_health_t h, h2, hk;
    snake_can_ref_fd_t rf, rfk;
    uint8_t ix = 0xEEu;
    const int cfg_ok = (fuzz_cfg(f, b, &cfg), snake_can_bus_cfg_check(&cfg) == SNAKE_OK);
    snake_can_bus_kind_t kind;
    int st;

    raw_frame(f, cfg.base_id, &fr);
    kind = snake_can_bus_classify(&cfg, fr.id, &ix);
    FZ_CHECK(kind <= SNAKE_CAN_BUS_FB);
    if (!cfg_ok) FZ_CHECK(kind == SNAKE_CAN_BUS_UNKNOWN);
    if (kind == SNAKE_CAN_BUS_FB) FZ_CHECK(ix >= 1u && ix <= cfg.n_joints);
    if (kind == SNAKE_CAN_BUS_REF) FZ_CHECK(ix < snake_can_ref_frame_count(cfg.n_joints));
    if (kind == SNAKE_CAN_BUS_REF_FD) FZ_CHECK(ix < snake_can_fd_ref_frame_count(cfg.n_joints));
    if (kind == SNAKE_CAN_BUS_UNKNOWN) FZ_CHECK(ix == 0u || ix == 0xEEu);

    memset(&fb, 0x77, sizeof fb);
    fbk = fb;
    st = snake_can_decode_fb(&cfg, &fr, &fb);
    FZ_CHECK(fz_status_known(st));
    if (kind == SNAKE_CAN_BUS_FB && !(fr.flags & SNAKE_CANFD_FDF) && fr.len == 8u &&
        (fr.data[6] & 7u) <= SNAKE_JN_STATE_MAX)
        FZ_CHECK(st == SNAKE_OK);
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&fb, &fbk, sizeof fb) == 0);
        if (kind == SNAKE_CAN_BUS_FB) FZ_CHECK(st == SNAKE_E_RANGE);
    } else {
        FZ_CHECK(kind == SNAKE_CAN_BUS_FB && fb.joint == ix && fb.state <= SNAKE_JN_STATE_MAX);
        FZ_CHECK(fb.no_ref <= 1u && fb.counter <= 15u);
        FZ_CHECK(fabsf(fb.phi) <= 3.2768f && fabsf(fb.phi_dot) <= 32.768f &&
                 fabsf(fb.torque) <= 32.768f);
        st = snake_can_encode_fb(&cfg, &fb, &re);
        if (fr.data[0] == 0x00u && fr.data[1] == 0x80u) {
            FZ_CHECK(st == SNAKE_E_RANGE); /* -3.2768 rad: decodable, not encodable */
        } else {
            FZ_CHECK(st == SNAKE_OK && re.id == fr.id && re.len == 8u && re.flags == 0u);
            FZ_CHECK(snake_can_decode_fb(&cfg, &re, &fb2) == SNAKE_OK);
            FZ_CHECK(fb2.phi == fb.phi && fb2.state == fb.state && fb2.counter == fb.counter);
            FZ_CHECK(fb2.no_ref == fb.no_ref && fb2.ref_seq == fb.ref_seq);
            FZ_CHECK(same_sat16(&re.data[2], &fr.data[2]) && same_sat16(&re.data[4], &fr.data[4]));
        }
    }

    memset(&imu, 0x77, sizeof imu);
    imuk = imu;
    st = snake_can_decode_imu(&cfg, &fr, &imu);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&imu, &imuk, sizeof imu) == 0);
    } else {
        FZ_CHECK(kind == SNAKE_CAN_BUS_IMU && fr.len == 8u && imu.valid <= 1u);
        FZ_CHECK(fabsf(imu.yaw) <= 3.2768f && fabsf(imu.yaw_rate) <= 32.768f);
        FZ_CHECK(snake_can_encode_imu(&cfg, &imu, &re) == SNAKE_OK);
        FZ_CHECK(snake_can_decode_imu(&cfg, &re, &imu2) == SNAKE_OK);
        FZ_CHECK(wrapped_q(imu2.yaw) && imu2.counter == imu.counter && imu2.valid == imu.valid);
        FZ_CHECK(same_sat16(&re.data[2], &fr.data[2]));
        {
            float d = imu2.yaw - imu.yaw;
            while (d > 3.2f) d -= 6.28318531f;
            while (d < -3.2f) d += 6.28318531f;
            FZ_CHECK(fabsf(d) <= 1.001e-4f);
        }
    }

    memset(&h, 0x77, sizeof h);
    hk = h;
    st = snake_can_decode_health(&cfg, &fr, &h);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&h, &hk, sizeof h) == 0);
    } else {
        FZ_CHECK(kind == SNAKE_CAN_BUS_HEALTH && h.flags <= 0x0Fu && fabsf(h.heading) <= 3.2768f);
        st = snake_can_encode_health(&cfg, &h, &re);
        if (fr.data[4] == 0x00u && fr.data[5] == 0x80u) {
            FZ_CHECK(st == SNAKE_E_RANGE);
        } else {
            FZ_CHECK(st == SNAKE_OK && snake_can_decode_health(&cfg, &re, &h2) == SNAKE_OK);
            FZ_CHECK(memcmp(re.data, fr.data, 7) == 0 || (fr.data[0] & 0xF0u));
            FZ_CHECK(h2.heading == h.heading && h2.flags == h.flags && h2.n_stale == h.n_stale);
        }
    }

    memset(&rf, 0x77, sizeof rf);
    rfk = rf;
    st = snake_can_decode_ref_fd(&cfg, &fr, &rf);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&rf, &rfk, sizeof rf) == 0);
    } else {
        float phi[SNAKE_CAN_MAX_JOINTS];
        snake_canfd_frame_t ff[SNAKE_CAN_FD_MAX_REF_FRAMES];
        size_t n = 0, k;
        FZ_CHECK(kind == SNAKE_CAN_BUS_REF_FD && rf.group == ix && fr.len == 64u);
        FZ_CHECK(rf.n_joints == cfg.n_joints && rf.first_joint == 31u * ix);
        FZ_CHECK(rf.count >= 1u && rf.count <= 31u && rf.first_joint + rf.count <= cfg.n_joints);
        for (k = 0; k < SNAKE_CAN_MAX_JOINTS; ++k) phi[k] = 0.0f;
        for (k = 0; k < rf.count; ++k) {
            FZ_CHECK(fz_finite(rf.phi[k]) && fabsf(rf.phi[k]) <= SNAKE_CAN_REF_MAX_RAD);
            phi[rf.first_joint + k] = rf.phi[k];
        }
        FZ_CHECK(snake_can_encode_refs_fd(&cfg, rf.seq, phi, ff, 3u, &n) == SNAKE_OK);
        FZ_CHECK(rf.group < n && ff[rf.group].id == fr.id);
        FZ_CHECK(memcmp(ff[rf.group].data, fr.data, 64) == 0);
    }

    { /* classical <-> bus frame */
        snake_can_frame_t cf, cfk;
        snake_canfd_frame_t back;
        memset(&cf, 0x77, sizeof cf);
        cfk = cf;
        st = snake_canfd_to_classic(&fr, &cf);
        FZ_CHECK(fz_status_known(st));
        if (st != SNAKE_OK) {
            FZ_CHECK(memcmp(&cf, &cfk, sizeof cf) == 0);
            FZ_CHECK((fr.flags & SNAKE_CANFD_FDF) || fr.len > 8u);
        } else {
            FZ_CHECK(cf.id == fr.id && cf.dlc == fr.len && fr.len <= 8u);
            FZ_CHECK(snake_canfd_from_classic(&cf, &back) == SNAKE_OK);
            FZ_CHECK(back.id == fr.id && back.len == fr.len && back.flags == 0u);
            FZ_CHECK(memcmp(back.data, fr.data, fr.len) == 0);
        }
    }
}

static void encoders(fz_t *f, const bus_t *b)
{
    snake_can_cfg_t cfg;
    snake_canfd_frame_t fr, keep;
    const int cfg_ok = (fuzz_cfg(f, b, &cfg), snake_can_bus_cfg_check(&cfg) == SNAKE_OK);
    const uint8_t which = fz_u8(f);
    int st;
    memset(&fr, 0x6B, sizeof fr);
    keep = fr;
    if (which % 4u == 0u) {
        snake_can_fb_t fb, d;
        int ints_ok, fin;
        fb.joint = fz_u8(f);
        if (fb.joint & 0x80u) fb.joint = (uint8_t)(1u + fb.joint % (cfg_ok ? cfg.n_joints : 63u));
        fb.phi = sample(f);
        fb.phi_dot = sample(f);
        fb.torque = (fz_u8(f) & 1u) ? fz_range(f, -40.0f, 40.0f) : fz_float(f);
        fb.state = (uint8_t)(fz_u8(f) % 7u);
        fb.no_ref = (uint8_t)(fz_u8(f) % 3u);
        fb.counter = (uint8_t)(fz_u8(f) % 18u);
        fb.ref_seq = fz_u8(f);
        st = snake_can_encode_fb(&cfg, &fb, &fr);
        FZ_CHECK(fz_status_known(st));
        ints_ok = cfg_ok && fb.joint >= 1u && fb.joint <= cfg.n_joints && fb.state <= 4u &&
                  fb.no_ref <= 1u && fb.counter <= 15u;
        fin = fz_finite(fb.phi) && fz_finite(fb.phi_dot) && fz_finite(fb.torque);
        if (st != SNAKE_OK) {
            FZ_CHECK(memcmp(&fr, &keep, sizeof fr) == 0);
            FZ_CHECK(!ints_ok || !fin || fabsf(fb.phi) > 3.27674f);
            if (ints_ok && !fin) FZ_CHECK(st == SNAKE_E_NONFINITE);
            return;
        }
        FZ_CHECK(ints_ok && fin);
        FZ_CHECK(snake_can_decode_fb(&cfg, &fr, &d) == SNAKE_OK);
        FZ_CHECK(d.joint == fb.joint && d.state == fb.state && d.no_ref == fb.no_ref);
        FZ_CHECK(d.counter == fb.counter && d.ref_seq == fb.ref_seq);
        FZ_CHECK(fabsf(d.phi - fb.phi) <= Q_REF);
        FZ_CHECK(fabsf(d.phi_dot - sat(fb.phi_dot, 32.767f)) <= 0.506e-3f);
        FZ_CHECK(fabsf(d.torque - sat(fb.torque, 32.767f)) <= 0.506e-3f);
    } else if (which % 4u == 1u) {
        snake_can_imu_t imu, d;
        imu.yaw = heading(f);
        imu.yaw_rate = sample(f);
        imu.counter = fz_u8(f);
        imu.valid = (uint8_t)(fz_u8(f) % 3u);
        st = snake_can_encode_imu(&cfg, &imu, &fr);
        FZ_CHECK(fz_status_known(st));
        if (st != SNAKE_OK) {
            FZ_CHECK(memcmp(&fr, &keep, sizeof fr) == 0);
            FZ_CHECK(!cfg_ok || imu.valid > 1u || !fz_finite(imu.yaw) || !fz_finite(imu.yaw_rate) ||
                     fabsf(imu.yaw) > 1e6f);
            return;
        }
        FZ_CHECK(snake_can_decode_imu(&cfg, &fr, &d) == SNAKE_OK);
        FZ_CHECK(d.counter == imu.counter && d.valid == imu.valid && wrapped_q(d.yaw));
        FZ_CHECK(fabsf(d.yaw_rate - sat(imu.yaw_rate, 32.767f)) <= 0.506e-3f);
        if (fabsf(imu.yaw) <= 3.14159f) FZ_CHECK(fabsf(d.yaw - imu.yaw) <= Q_REF);
        FZ_CHECK(fr.data[6] == 0u && fr.data[7] == 0u);
    } else if (which % 4u == 2u) {
        snake_can_health_t h, d;
        h.flags = fz_u8(f);
        if (h.flags & 0x80u) h.flags &= 0x0Fu;
        h.n_stale = fz_u8(f);
        h.first_stale = fz_u8(f);
        h.imu_age = fz_u8(f);
        h.heading = sample(f);
        h.fb_age_max = fz_u8(f);
        st = snake_can_encode_health(&cfg, &h, &fr);
        FZ_CHECK(fz_status_known(st));
        if (st != SNAKE_OK) {
            FZ_CHECK(memcmp(&fr, &keep, sizeof fr) == 0);
            FZ_CHECK(!cfg_ok || h.flags > 0x0Fu || !fz_finite(h.heading) ||
                     fabsf(h.heading) > 3.27674f);
            return;
        }
        FZ_CHECK(snake_can_decode_health(&cfg, &fr, &d) == SNAKE_OK);
        FZ_CHECK(d.flags == h.flags && d.n_stale == h.n_stale && d.first_stale == h.first_stale);
        FZ_CHECK(d.imu_age == h.imu_age && d.fb_age_max == h.fb_age_max);
        FZ_CHECK(fabsf(d.heading - h.heading) <= Q_REF && fr.data[7] == 0u);
    } else {
        float phi[SNAKE_CAN_MAX_JOINTS];
        snake_canfd_frame_t ff[SNAKE_CAN_FD_MAX_REF_FRAMES + 1u],
            fk[SNAKE_CAN_FD_MAX_REF_FRAMES + 1u];
        const uint8_t seq = fz_u8(f);
        const size_t cap = (fz_u8(f) & 3u) ? 3u : fz_u8(f) % 5u;
        size_t n = 777u, k, j;
        for (k = 0; k < SNAKE_CAN_MAX_JOINTS; ++k) phi[k] = sample(f);
        memset(ff, 0x6B, sizeof ff);
        memcpy(fk, ff, sizeof ff);
        st = snake_can_encode_refs_fd(&cfg, seq, phi, ff, cap, &n);
        FZ_CHECK(fz_status_known(st));
        FZ_CHECK(snake_can_fd_ref_frame_count(cfg.n_joints) ==
                 ((cfg.n_joints >= 1u && cfg.n_joints <= 63u) ? (cfg.n_joints + 30u) / 31u : 0u));
        if (st != SNAKE_OK) {
            FZ_CHECK(n == 777u && memcmp(ff, fk, sizeof ff) == 0);
            return;
        }
        FZ_CHECK(cfg_ok && n == snake_can_fd_ref_frame_count(cfg.n_joints) && n <= cap);
        FZ_CHECK(memcmp(&ff[n], &fk[n], sizeof ff[0]) == 0);
        for (k = 0; k < n; ++k) {
            snake_can_ref_fd_t r;
            FZ_CHECK(snake_can_decode_ref_fd(&cfg, &ff[k], &r) == SNAKE_OK);
            FZ_CHECK(r.seq == seq && r.group == k);
            for (j = 0; j < r.count; ++j)
                FZ_CHECK(fabsf(r.phi[j] - phi[r.first_joint + j]) <= Q_REF);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static bus_t b;
    snake_canfd_frame_t fr;
    fz_t f;
    int k = 0;
    f.p = data;
    f.n = size;
    make_nodes(&f, &b);
    while (f.n > 0 && k++ < 96) {
        const uint8_t op = fz_u8(&f);
        switch (op % 8u) {
        case 0:
        case 1:
            raw_frame(&f, b.jn.cfg.can.base_id, &fr);
            jn_rx(&b, &fr);
            cn_rx(&b, &fr);
            break;
        case 2:
            if (built_frame(&f, &b, &fr)) {
                jn_rx(&b, &fr);
                cn_rx(&b, &fr);
            }
            break;
        case 3: jn_tick(&f, &b); break;
        case 4:
            cn_estimate(&f, &b);
            cn_publish(&f, &b);
            break;
        case 5: cn_publish(&f, &b); break;
        case 6: decoders(&f, &b); break;
        default: encoders(&f, &b); break;
        }
    }
    return 0;
}
