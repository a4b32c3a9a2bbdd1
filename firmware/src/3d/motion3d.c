/* SPDX-License-Identifier: MIT
 * motion3d.c - the motion generators on the 3-D curve: the configuration
 * check, the trim, the room check and the head's walk are motion.c's
 * (motion_internal.h, motion_walk.h).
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

/* The new SCP's frame angle by (18) after the newest one's, psi_last. */
static float next_psi(const snake_mg3_t *mg, float psi_last, float theta_bar, float theta_ref)
{
    const float err = snake_wrap_angle(theta_ref - theta_bar);
    return mg->cfg.dir_mode == SNAKE_DIR_RELATIVE
               ? snake_wrap_angle(psi_last + mg->cfg.k_theta * err)
               : snake_wrap_angle(mg->cfg.k_theta * err);
}

/* Gait SCP k after last, in frame psi. */
static snake_status_t place_k(const snake_mg3_t *mg, uint16_t k, const snake_scp3_t *last,
                              float psi, snake_scp3_t *next)
{
    return snake_scp3_place(last, mg->gait.dx[k], mg->gait.dy[k], mg->gait.dz[k], psi,
                            mg->gait.alpha[k], mg->gait.beta[k], next);
}

/* The state of a tick's walk (motion_walk.h): in a dry run (on_mg = 0) the
 * curve as it would be, else that of the append in progress on mg. */
typedef struct {
    snake_scp3_t last; /* the curve's newest SCP */
    snake_seg3_t g;    /* the segment into it, once appended > 0 */
    uint32_t made;     /* scps_appended */
    uint16_t count, dropped, next, appended;
    uint8_t on_mg;
} mg3_walk_t;

/* *w from mg as it is (appended and on_mg aside). */
static snake_status_t walk_sync(const snake_mg3_t *mg, mg3_walk_t *w)
{
    w->made = mg->scps_appended;
    w->count = mg->curve.count;
    w->dropped = 0u;
    w->next = mg->gait_next;
    return snake_curve3_last(&mg->curve, &w->last);
}

/* What snake_curve3_append checks of the next SCP, and its segment. */
static snake_status_t next_segment(const mg3_walk_t *w, const snake_scp3_t *next, snake_seg3_t *g)
{
    const snake_status_t st = snake_scp3_check(next);
    if (st != SNAKE_OK) return st;
    if (w->count >= SNAKE_CURVE_CAPACITY) return SNAKE_E_FULL;
    return snake_seg3_from_scps(&w->last, next, g);
}

/* The next SCP of the gait after w->last and its segment, into *w. A turn
 * that would make a singular (planar) segment is refused. On failure *w is
 * partly written (the tick is refused and *w dropped). */
static snake_status_t next_scp(const snake_mg3_t *mg, mg3_walk_t *w, float theta_bar,
                               float theta_ref)
{
    snake_scp3_t next;
    snake_status_t st;
    const uint16_t k = w->next;
    st = place_k(mg, k, &w->last, next_psi(mg, w->last.psi, theta_bar, theta_ref), &next);
    if (st == SNAKE_OK) st = next_segment(w, &next, &w->g);
    if (st == SNAKE_E_SINGULAR) {
        st = place_k(mg, k, &w->last, w->last.psi, &next);
        if (st == SNAKE_OK) st = next_segment(w, &next, &w->g);
    }
    if (st != SNAKE_OK) return st;
    w->last = next;
    w->count++;
    w->made++;
    w->next = (uint16_t)((k + 1u) % mg->gait.n);
    w->appended++;
    return SNAKE_OK;
}

/* How many SCPs trim_behind_tail would drop now (0 if none). */
static uint16_t droppable(const snake_mg3_t *mg)
{
    return fw_mg_droppable(mg->vs.n_links, mg->vs.inside[0], mg->vs.s[0], mg->curve.count);
}

/* Drop the n SCPs wholly behind the tail (motion.c's, the same shift and
 * recentring in x and y); returns n, or 0 if the curve refused. */
static uint16_t drop_behind_tail(snake_mg3_t *mg, uint16_t n)
{
    uint16_t k;
    float dx, dy;
    if (snake_curve3_drop(&mg->curve, n) != SNAKE_OK) return 0u;
    fw_mg_shift(&mg->s_head, mg->vs.s, mg->vs.inside, mg->vs.n_links, n);
    if (fw_mg_recentre_by(mg->vs.point[0].x, mg->vs.point[0].y, &dx, &dy) &&
        snake_curve3_recentre(&mg->curve, dx, dy, 0.0f) == SNAKE_OK) {
        const snake_vec3_t d = fw_v3(dx, dy, 0.0f);
        for (k = 0; k <= mg->vs.n_links; ++k) mg->vs.point[k] = fw_sub3(mg->vs.point[k], d);
    }
    return n;
}

/* Drop what lies wholly behind the tail; returns the number dropped. */
static uint16_t trim_behind_tail(snake_mg3_t *mg)
{
    const uint16_t n = droppable(mg);
    return n == 0u ? 0u : drop_behind_tail(mg, n);
}

/* The room for the rest of this step's appends (fw_mg_check_room; the 3-D
 * gait has no half-amplitude entry). */
static snake_status_t check_room(const snake_mg3_t *mg, float dist)
{
    return fw_mg_check_room(mg->curve.count, droppable(mg), mg->gait.dx, mg->gait.dy, mg->gait.dz,
                            mg->gait.n, mg->gait_next, 0u, 0u, dist);
}

/* The new SCP of *w on mg: the trim's drop when w->dropped, the SCP and its
 * segment, the counters. */
static void commit(snake_mg3_t *mg, const mg3_walk_t *w)
{
    if (w->dropped > 0u) (void)drop_behind_tail(mg, w->dropped);
    fw_curve3_push(&mg->curve, &w->last, &w->g);
    mg->gait_next = w->next;
    mg->scps_appended = w->made;
}

/* A dry run's trim_behind_tail when the ring is full, in *w: the numbering
 * (and *s) shifted by the SCPs dropped, the newest SCP by the recentring. */
static void dry_trim(const snake_mg3_t *mg, mg3_walk_t *w, float *s)
{
    float rx, ry;
    const uint16_t n = fw_mg_droppable(mg->vs.n_links, mg->vs.inside[0], mg->vs.s[0], w->count);
    if (n == 0u || w->dropped > 0u) return; /* (a second trim in a tick drops nothing) */
    w->dropped = n;
    w->count = (uint16_t)(w->count - n);
    *s -= (float)n;
    if (fw_mg_recentre_by(mg->vs.point[0].x, mg->vs.point[0].y, &rx, &ry)) {
        w->last.p = fw_sub3(w->last.p, fw_v3(rx, ry, 0.0f));
    }
}

/* The 3-D curve for the head's walk (motion_walk.h). */
#define FW_WALK_MG  snake_mg3_t
#define FW_WALK_SEG snake_seg3_t
#define FW_WALK_DRY mg3_walk_t
static inline float walk_speed(const snake_seg3_t *g, float t)
{
    return fw_norm3(fw_seg3_d_at(g, t));
}
static inline float walk_arc(const snake_seg3_t *g, float t0, float t1)
{
    return fw_seg3_arc(g, t0, t1);
}
static inline float walk_s_max(const snake_mg3_t *mg, const mg3_walk_t *w)
{
    return w->on_mg ? snake_curve3_s_max(&mg->curve) : (float)(w->count - 1u);
}
static inline const snake_seg3_t *walk_segment(const snake_mg3_t *mg, const mg3_walk_t *w,
                                               uint16_t i)
{
    const snake_seg3_t *g = &mg->curve.seg[0];
    if (!w->on_mg && w->appended > 0u) return &w->g; /* the newest: i = count - 2 */
    (void)snake_curve3_segment(&mg->curve, i, &g);   /* i < count - 1 here */
    return g;
}
static snake_status_t walk_grow(snake_mg3_t *mg, mg3_walk_t *w, float *s, float theta_bar,
                                float theta_ref)
{
    snake_status_t st;
    if (!w->on_mg) {
        if (w->count >= SNAKE_CURVE_CAPACITY) dry_trim(mg, w, s);
        return next_scp(mg, w, theta_bar, theta_ref);
    }
    if (mg->curve.count >= SNAKE_CURVE_CAPACITY) *s -= (float)trim_behind_tail(mg);
    st = walk_sync(mg, w);
    if (st == SNAKE_OK) st = next_scp(mg, w, theta_bar, theta_ref);
    if (st == SNAKE_OK) commit(mg, w);
    return st;
}
#include "../motion_walk.h"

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
    mg3_walk_t w;
    float dist, s_head;
    if (mg == NULL || yaw_ref == NULL || pitch_ref == NULL) return SNAKE_E_NULL;
    if (!fw_finite(dt) || !fw_finite(theta_bar) || !fw_finite(theta_ref)) return SNAKE_E_NONFINITE;
    if (!(dt > 0.0f) || n_joints + 1u != mg->cfg.n_links) return SNAKE_E_RANGE;
    if (mg->curve.count < 1u || fw_ring_check(mg->curve.first, mg->curve.count) != SNAKE_OK)
        return SNAKE_E_RANGE; /* corrupted: nothing below may read the ring */
    if (mg->gait.n < 1u || mg->gait.n > SNAKE_GAIT_MAX_SCPS || mg->gait_next >= mg->gait.n)
        return SNAKE_E_RANGE; /* corrupted: nor index the gait */
    dist = mg->cfg.v_shape * dt;
    if (!fw_finite(dist)) return SNAKE_E_NONFINITE;
    st = walk_sync(mg, &w);
    if (st != SNAKE_OK) return st;
    w.appended = 0u;
    w.on_mg = 0u;
    st = advance_head(mg, &w, dist, theta_bar, theta_ref, &s_head); /* changes nothing */
    if (st != SNAKE_OK) return st;
    if (w.appended == 1u) {
        commit(mg, &w); /* the dry run's one SCP, as the walk on mg would append it */
    } else if (w.appended > 1u) {
        w.on_mg = 1u;
        st = advance_head(mg, &w, dist, theta_bar, theta_ref, &s_head);
        if (st != SNAKE_OK) return st; /* not reached: the dry run passed */
    }
    mg->s_head = s_head;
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
