/*
 * motion3d.c - the motion generators on the 3-D curve (mirrors motion.c;
 * the configuration check is motion.c's, from motion_internal.h).
 */
#include "snake/motion3d.h"
#include "fw_internal3d.h"
#include "../motion_internal.h"

static snake_status_t check_gait3(const snake_gait3_t *g)
{
    uint16_t k;
    if (g == NULL) return SNAKE_E_NULL;
    if (g->n < 1u || g->n > SNAKE_GAIT_MAX_SCPS) return SNAKE_E_RANGE;
    for (k = 0; k < g->n; ++k) {
        if (!fw_finite(g->dx[k]) || !fw_finite(g->dy[k]) || !fw_finite(g->dz[k]) ||
            !fw_finite(g->alpha[k]) || !fw_finite(g->beta[k])) {
            return SNAKE_E_NONFINITE;
        }
        if (!(fabsf(g->beta[k]) < 0.5f * SNAKE_PI)) return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

snake_status_t snake_mg3_init(snake_mg3_t *mg, const snake_mg_config_t *cfg,
                              const snake_gait3_t *gait)
{
    snake_status_t st;
    snake_scp3_t start, first;
    snake_seg3_t g;
    uint16_t i;
    if (mg == NULL) return SNAKE_E_NULL;
    st = fw_mg_config_check(cfg);
    if (st != SNAKE_OK) return st;
    /* the 3-D generator has (18) only, and the paper's start */
    if (cfg->dir_mode == SNAKE_DIR_PREDICTIVE || cfg->start_mode != SNAKE_START_PAPER)
        return SNAKE_E_RANGE;
    st = check_gait3(gait);
    if (st != SNAKE_OK) return st;
    st = snake_scp3_from_planar(&cfg->start, &start);
    if (st == SNAKE_OK) {
        st = snake_scp3_place(&start, gait->dx[0], gait->dy[0], gait->dz[0], start.psi,
                              gait->alpha[0], gait->beta[0], &first);
    }
    if (st == SNAKE_OK) st = snake_seg3_from_scps(&start, &first, &g);
    if (st != SNAKE_OK) return st;
    mg->cfg = *cfg;
    mg->gait = *gait;
    mg->gait_next = 0u;
    (void)snake_curve3_init(&mg->curve);
    (void)snake_curve3_append(&mg->curve, &start);
    mg->s_head = 0.0f;
    mg->vs.n_links = 0u;
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i) {
        mg->yaw_ref[i] = 0.0f;
        mg->pitch_ref[i] = 0.0f;
    }
    mg->scps_appended = 0u;
    return SNAKE_OK;
}

static snake_status_t append_next(snake_mg3_t *mg, float theta_bar, float theta_ref)
{
    snake_scp3_t last, next;
    snake_status_t st;
    const uint16_t k = mg->gait_next;
    const float err = snake_wrap_angle(theta_ref - theta_bar);
    float psi;
    st = snake_curve3_last(&mg->curve, &last);
    if (st != SNAKE_OK) return st;
    psi = mg->cfg.dir_mode == SNAKE_DIR_RELATIVE
              ? snake_wrap_angle(last.psi + mg->cfg.k_theta * err)
              : snake_wrap_angle(mg->cfg.k_theta * err);
    st = snake_scp3_place(&last, mg->gait.dx[k], mg->gait.dy[k], mg->gait.dz[k], psi,
                          mg->gait.alpha[k], mg->gait.beta[k], &next);
    if (st == SNAKE_OK) st = snake_curve3_append(&mg->curve, &next);
    if (st == SNAKE_E_SINGULAR) {
        /* a turn that would make a singular (planar) segment is refused */
        st = snake_scp3_place(&last, mg->gait.dx[k], mg->gait.dy[k], mg->gait.dz[k], last.psi,
                              mg->gait.alpha[k], mg->gait.beta[k], &next);
        if (st == SNAKE_OK) st = snake_curve3_append(&mg->curve, &next);
    }
    if (st != SNAKE_OK) return st;
    mg->gait_next = (uint16_t)((k + 1u) % mg->gait.n);
    mg->scps_appended++;
    return SNAKE_OK;
}

static float advance_in_segment(const snake_seg3_t *g, float t0, float dist)
{
    float lo = t0, hi = 1.0f, t;
    int it;
    const float speed0 = fw_norm3(fw_seg3_d_at(g, t0));
    t = speed0 > 0.0f ? t0 + dist / speed0 : 0.5f * (t0 + 1.0f);
    for (it = 0; it < 12; ++it) {
        float e, de;
        if (!(t > lo && t < hi)) t = 0.5f * (lo + hi);
        e = fw_seg3_arc(g, t0, t) - dist;
        if (e > 0.0f)
            hi = t;
        else
            lo = t;
        de = fw_norm3(fw_seg3_d_at(g, t));
        if (fabsf(e) <= 1e-7f * (dist + 1e-3f)) break;
        t = de > 0.0f ? t - e / de : 0.5f * (lo + hi);
    }
    return t < t0 ? t0 : (t > 1.0f ? 1.0f : t);
}

/* How many SCPs trim_behind_tail would drop now (0 if none). */
static uint16_t droppable(const snake_mg3_t *mg)
{
    uint16_t n;
    if (mg->vs.n_links == 0u || !mg->vs.inside[0]) return 0u;
    n = (uint16_t)floorf(mg->vs.s[0]);
    return n + 1u >= mg->curve.count ? 0u : n;
}

/* Drop what lies wholly behind the tail; returns the number dropped. */
static uint16_t trim_behind_tail(snake_mg3_t *mg)
{
    uint16_t k;
    const uint16_t n = droppable(mg);
    if (n == 0u || snake_curve3_drop(&mg->curve, n) != SNAKE_OK) return 0u;
    mg->s_head -= (float)n;
    for (k = 0; k <= mg->vs.n_links; ++k) {
        if (mg->vs.inside[k]) mg->vs.s[k] -= (float)n;
    }
    {
        const snake_vec3_t tail = mg->vs.point[0];
        if (fabsf(tail.x) >= RECENTRE_M || fabsf(tail.y) >= RECENTRE_M) {
            const snake_vec3_t d = fw_v3(truncf(tail.x), truncf(tail.y), 0.0f);
            if (snake_curve3_recentre(&mg->curve, d.x, d.y, 0.0f) == SNAKE_OK) {
                for (k = 0; k <= mg->vs.n_links; ++k) mg->vs.point[k] = fw_sub3(mg->vs.point[k], d);
            }
        }
    }
    return n;
}

/* The head has reached the end of the curve with `dist` metres to go: will
 * the SCPs the rest of this step appends fit the ring (motion.c's
 * check_room)? Each new segment is at least as long as its chord
 * |(dx_k, dy_k, dz_k)|, so counting chords bounds the appends from above;
 * the room is the free slots plus what trim_behind_tail can drop. */
static snake_status_t check_room(const snake_mg3_t *mg, float dist)
{
    const uint32_t room = (uint32_t)(SNAKE_CURVE_CAPACITY - mg->curve.count) + droppable(mg);
    uint32_t needed = 0u;
    uint16_t k = mg->gait_next;
    float covered = 0.0f;
    while (covered <= dist) {
        if (++needed > room) return SNAKE_E_RANGE;
        covered += 0.999f * fw_norm3(fw_v3(mg->gait.dx[k], mg->gait.dy[k], mg->gait.dz[k]));
        k = (uint16_t)((k + 1u) % mg->gait.n);
    }
    return SNAKE_OK;
}

/* Advance the head by dist along the curve, growing it at its end. Nothing
 * in mg changes before check_room has passed (all or nothing, as
 * snake_mg_step). */
static snake_status_t advance_head(snake_mg3_t *mg, float dist, float theta_bar, float theta_ref)
{
    uint16_t guard;
    float s = mg->s_head;
    int checked = 0;
    for (guard = 0; guard <= SNAKE_CURVE_CAPACITY; ++guard) {
        const snake_seg3_t *g;
        float t0, rem;
        uint16_t seg;
        if (s >= snake_curve3_s_max(&mg->curve)) {
            snake_status_t st;
            if (!checked) {
                st = check_room(mg, dist);
                if (st != SNAKE_OK) return st;
                checked = 1;
            }
            if (mg->curve.count >= SNAKE_CURVE_CAPACITY) s -= (float)trim_behind_tail(mg);
            st = append_next(mg, theta_bar, theta_ref);
            if (st != SNAKE_OK) return st;
        }
        seg = (uint16_t)floorf(s);
        t0 = s - (float)seg;
        (void)snake_curve3_segment(&mg->curve, seg, &g);
        /* The midpoint step on ds/dt = v / |B'| only for steps of less than
         * 1/8 of the segment's parameter (as motion.c): for long ones the
         * estimate can land anywhere. */
        {
            const float sp0 = fw_norm3(fw_seg3_d_at(g, t0));
            if (dist < 0.125f * sp0) {
                const float sp_mid = fw_norm3(fw_seg3_d_at(g, t0 + 0.5f * dist / sp0));
                const float t1 = sp_mid > 0.0f ? t0 + dist / sp_mid : 2.0f;
                if (t1 < 1.0f) {
                    mg->s_head = (float)seg + t1;
                    return SNAKE_OK;
                }
            }
        }
        rem = fw_seg3_arc(g, t0, 1.0f);
        if (dist < rem) {
            mg->s_head = (float)seg + advance_in_segment(g, t0, dist);
            return SNAKE_OK;
        }
        dist -= rem;
        s = (float)(seg + 1u);
    }
    return SNAKE_E_RANGE;
}

static float clampf(float x, float limit)
{
    return x > limit ? limit : (x < -limit ? -limit : x);
}

/* Check both channels first, then clamp and publish both (or neither): no
 * temporary arrays, so the tick's stack stays small. */
static snake_status_t publish(const snake_vsnake3_t *vs, float limit, uint16_t n, float *keep_yaw,
                              float *keep_pitch, float *yaw_ref, float *pitch_ref)
{
    uint16_t i;
    for (i = 0; i < n; ++i) {
        if (!fw_finite(vs->yaw[i]) || !fw_finite(vs->pitch[i])) return SNAKE_E_NONFINITE;
    }
    for (i = 0; i < n; ++i) {
        keep_yaw[i] = yaw_ref[i] = clampf(vs->yaw[i], limit);
        keep_pitch[i] = pitch_ref[i] = clampf(vs->pitch[i], limit);
    }
    return SNAKE_OK;
}

snake_status_t snake_mg3_step(snake_mg3_t *mg, float dt, float theta_bar, float theta_ref,
                              float *yaw_ref, float *pitch_ref, uint16_t n_joints)
{
    snake_status_t st;
    float dist;
    if (mg == NULL || yaw_ref == NULL || pitch_ref == NULL) return SNAKE_E_NULL;
    if (!fw_finite(dt) || !fw_finite(theta_bar) || !fw_finite(theta_ref)) return SNAKE_E_NONFINITE;
    if (!(dt > 0.0f) || n_joints + 1u != mg->cfg.n_links) return SNAKE_E_RANGE;
    if (mg->curve.count < 1u || fw_ring_check(mg->curve.first, mg->curve.count) != SNAKE_OK)
        return SNAKE_E_RANGE; /* corrupted: nothing below may read the ring */
    if (mg->gait.n < 1u || mg->gait.n > SNAKE_GAIT_MAX_SCPS || mg->gait_next >= mg->gait.n)
        return SNAKE_E_RANGE; /* corrupted: nor index the gait */
    dist = mg->cfg.v_shape * dt;
    if (!fw_finite(dist)) return SNAKE_E_NONFINITE;
    st = advance_head(mg, dist, theta_bar, theta_ref);
    if (st != SNAKE_OK) return st;
    st = snake_vsnake3_align_head(&mg->curve, mg->cfg.n_links, mg->cfg.link_length, mg->s_head,
                                  &mg->vs);
    if (st != SNAKE_OK) return st;
    (void)trim_behind_tail(mg);
    return publish(&mg->vs, mg->cfg.joint_limit, n_joints, mg->yaw_ref, mg->pitch_ref, yaw_ref,
                   pitch_ref);
}

snake_status_t snake_deform3_init(snake_deform3_t *d, uint16_t n_links, float link_length,
                                  uint16_t joint, float s_joint, float joint_limit)
{
    uint16_t i;
    if (d == NULL) return SNAKE_E_NULL;
    if (!fw_finite(link_length) || !fw_finite(s_joint) || !fw_finite(joint_limit))
        return SNAKE_E_NONFINITE;
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS || joint > n_links) return SNAKE_E_RANGE;
    if (!(link_length > 0.0f) || s_joint < 0.0f) return SNAKE_E_RANGE;
    if (!(joint_limit > 0.0f) || joint_limit > SNAKE_PI) return SNAKE_E_RANGE;
    (void)snake_curve3_init(&d->curve);
    d->n_links = n_links;
    d->link_length = link_length;
    d->joint = joint;
    d->s_joint = s_joint;
    d->joint_limit = joint_limit;
    d->vs.n_links = 0u;
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i) {
        d->yaw_ref[i] = 0.0f;
        d->pitch_ref[i] = 0.0f;
    }
    return SNAKE_OK;
}

snake_status_t snake_deform3_step(snake_deform3_t *d, const snake_scp3_t *scps, uint16_t k,
                                  float *yaw_ref, float *pitch_ref, uint16_t n_joints)
{
    snake_status_t st;
    snake_seg3_t g;
    uint16_t i;
    if (d == NULL || scps == NULL || yaw_ref == NULL || pitch_ref == NULL) return SNAKE_E_NULL;
    if (k < 2u || k > SNAKE_CURVE_CAPACITY || n_joints + 1u != d->n_links) return SNAKE_E_RANGE;
    if (d->s_joint > (float)(k - 1u)) return SNAKE_E_RANGE;
    for (i = 0; i + 1u < k; ++i) {
        st = snake_seg3_from_scps(&scps[i], &scps[i + 1u], &g);
        if (st != SNAKE_OK) return st;
    }
    (void)snake_curve3_init(&d->curve);
    for (i = 0; i < k; ++i) (void)snake_curve3_append(&d->curve, &scps[i]);
    st = snake_vsnake3_align_joint(&d->curve, d->n_links, d->link_length, d->joint, d->s_joint,
                                   &d->vs);
    if (st != SNAKE_OK) return st;
    return publish(&d->vs, d->joint_limit, n_joints, d->yaw_ref, d->pitch_ref, yaw_ref, pitch_ref);
}
