/*
 * motion.c - the motion generators of Section IV-F.
 */
#include "snake/motion.h"
#include "snake/joint_ctrl.h"
#include "motion_internal.h"

FW_COLD snake_status_t snake_mg_config_default(snake_mg_config_t *cfg, uint16_t n_links,
                                               float link_length)
{
    if (cfg == NULL) return SNAKE_E_NULL;
    if (!fw_finite(link_length)) return SNAKE_E_NONFINITE;
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS || !(link_length > 0.0f) ||
        link_length > SNAKE_MAX_LINK_M) {
        return SNAKE_E_RANGE;
    }
    cfg->n_links = n_links;
    cfg->link_length = link_length;
    cfg->v_shape = 0.15f;
    cfg->k_theta = 0.2f;
    cfg->dir_mode = SNAKE_DIR_RELATIVE;
    (void)snake_dirctl_config_default(&cfg->dirctl);
    cfg->start_mode = SNAKE_START_PAPER;
    cfg->entry_half = 0u;
    cfg->joint_limit = 0.5f * SNAKE_PI;
    cfg->start.p = fw_v2(0.0f, 0.0f);
    cfg->start.psi = 0.0f;
    cfg->start.alpha = 0.0f;
    return SNAKE_OK;
}

static snake_status_t check_gait(const snake_gait_t *g)
{
    uint16_t k;
    if (g == NULL) return SNAKE_E_NULL;
    if (g->n < 1u || g->n > SNAKE_GAIT_MAX_SCPS) return SNAKE_E_RANGE;
    for (k = 0; k < g->n; ++k) {
        if (!fw_finite(g->dx[k] + g->dy[k] + g->alpha[k]))
            return SNAKE_E_NONFINITE; /* (as above) */
    }
    return SNAKE_OK;
}

/* snake_gait_init checked every transition inside the cycle; the ones from
 * the start SCP into the first gait SCPs (and through the half-amplitude
 * entry into the full wave) depend on the config. */
static snake_status_t check_entry(const snake_mg_config_t *cfg, const snake_gait_t *gait)
{
    snake_scp_t prev = cfg->start, next;
    snake_bezier_t bz;
    snake_status_t st = SNAKE_OK;
    uint16_t i;
    for (i = 0; i <= cfg->entry_half && st == SNAKE_OK; ++i) {
        const uint16_t k = (uint16_t)(i % gait->n);
        const float w = (i < cfg->entry_half) ? 0.5f : 1.0f;
        st = snake_scp_place(&prev, gait->dx[k], w * gait->dy[k], cfg->start.psi,
                             w * gait->alpha[k], &next);
        if (st == SNAKE_OK) st = snake_bezier_from_scps(&prev, &next, &bz);
        prev = next;
    }
    return st;
}

/* The lead-in: SCPs straight behind the start SCP along its frame, one body
 * length plus one link in all, so the virtual snake lies on the curve at
 * once. About two links apart: one long segment would cost the chord search
 * precision and time (its points lie metres from the control points). */
static uint16_t lead_count(const snake_mg_config_t *cfg)
{
    return cfg->start_mode == SNAKE_START_LEAD_IN ? (uint16_t)((cfg->n_links + 2u) / 2u) : 0u;
}

FW_COLD snake_status_t snake_mg_init(snake_mg_t *mg, const snake_mg_config_t *cfg,
                                     const snake_gait_t *gait)
{
    snake_status_t st;
    snake_dirctl_t dc;
    snake_scp_t start;
    snake_vec2_t step;
    uint16_t i, lead;
    if (mg == NULL) return SNAKE_E_NULL;
    st = fw_mg_config_check(cfg);
    if (st != SNAKE_OK) return st;
    start = cfg->start; /* stored frames are wrapped (snake_dirctl_frame relies on it) */
    start.psi = snake_wrap_angle(start.psi);
    st = check_gait(gait);
    if (st != SNAKE_OK) return st;
    st = snake_dirctl_init(&dc, &cfg->dirctl);
    if (st != SNAKE_OK) return st;
    lead = lead_count(cfg);
    if (lead + 2u > SNAKE_CURVE_CAPACITY) return SNAKE_E_RANGE;
    step = fw_v2(0.0f, 0.0f); /* the lead-in's SCP i lies i steps behind the start */
    if (lead > 0u) {
        step = fw_scale(fw_dir(start.psi + start.alpha),
                        (float)(cfg->n_links + 1u) * cfg->link_length / (float)lead);
        if (!fw_finite2(fw_sub(start.p, fw_scale(step, (float)lead)))) return SNAKE_E_NONFINITE;
    }
    st = check_entry(cfg, gait);
    if (st != SNAKE_OK) return st;

    mg->cfg = *cfg;
    mg->gait = *gait;
    mg->gait_next = 0u;
    (void)snake_curve_init(&mg->curve);
    /* (collinear SCPs in frame order: straight segments, never singular) */
    for (i = lead; i > 0u; --i) {
        snake_scp_t scp = start;
        scp.p = fw_sub(start.p, fw_scale(step, (float)i));
        (void)snake_curve_append(&mg->curve, &scp);
    }
    (void)snake_curve_append(&mg->curve, &start);
    mg->s_head = snake_curve_s_max(&mg->curve); /* at the start SCP */
    mg->vs.n_links = 0u;                        /* no alignment yet */
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i) mg->phi_ref[i] = 0.0f;
    mg->scps_appended = lead; /* the lead-in's SCPs count as made: see snake_mg_segment */
    mg->turns_refused = 0u;
    mg->dc = dc;
    return SNAKE_OK;
}

/* The new SCP's frame from the selected directional controller dc, on the
 * curve as fw_dirctl_observe_view sees it (dropped, count, the newest SCP's
 * frame psi_last). */
static snake_status_t next_frame(const snake_mg_t *mg, snake_dirctl_t *dc, uint16_t dropped,
                                 uint16_t count, float psi_last, float theta_bar, float theta_ref,
                                 float *psi)
{
    float theta_v = theta_bar, psi_body = psi_last; /* no alignment yet: nothing known */
    if (mg->cfg.dir_mode != SNAKE_DIR_PREDICTIVE) {
        const float turn = mg->cfg.k_theta * snake_wrap_angle(theta_ref - theta_bar);
        *psi = snake_wrap_angle(mg->cfg.dir_mode == SNAKE_DIR_RELATIVE ? psi_last + turn : turn);
        return SNAKE_OK;
    }
    if (mg->vs.n_links == mg->cfg.n_links) { /* kept on failure */
        (void)fw_dirctl_observe_view(&mg->curve, dropped, count, psi_last, &mg->vs, &theta_v,
                                     &psi_body);
    }
    return snake_dirctl_frame(dc, psi_last, psi_body, theta_bar, theta_v, theta_ref, psi);
}

/* The entry: the first `entry_half` SCPs at half amplitude, so that the
 * wave is centred on the lead-in's axis (made: the SCPs made before). */
static float entry_weight(const snake_mg_t *mg, uint32_t made)
{
    return made < mg->cfg.entry_half + lead_count(&mg->cfg) ? 0.5f : 1.0f;
}

/* Append the next SCP of the gait segment, its frame from the directional
 * controller. A turn that would make a singular segment is refused
 * (the frame keeps the previous angle) rather than stopping the gait. */
static FW_COLD snake_status_t append_next(snake_mg_t *mg, float theta_bar, float theta_ref)
{
    snake_scp_t last, next;
    snake_status_t st;
    const uint16_t k = mg->gait_next;
    float psi, dy, alpha, w;

    st = snake_curve_last(&mg->curve, &last);
    if (st != SNAKE_OK) return st;
    st = next_frame(mg, &mg->dc, 0u, mg->curve.count, last.psi, theta_bar, theta_ref, &psi);
    if (st != SNAKE_OK) return st;
    w = entry_weight(mg, mg->scps_appended);
    dy = w * mg->gait.dy[k];
    alpha = w * mg->gait.alpha[k];
    st = snake_scp_place(&last, mg->gait.dx[k], dy, psi, alpha, &next);
    if (st == SNAKE_OK) st = snake_curve_append(&mg->curve, &next);
    if (st == SNAKE_E_SINGULAR) {
        st = snake_scp_place(&last, mg->gait.dx[k], dy, last.psi, alpha, &next);
        if (st == SNAKE_OK) st = snake_curve_append(&mg->curve, &next);
        if (st == SNAKE_OK) mg->turns_refused++; /* a refused step counts nothing */
    }
    if (st != SNAKE_OK) return st;
    mg->gait_next = (uint16_t)((k + 1u) % mg->gait.n);
    mg->scps_appended++;
    return SNAKE_OK;
}

/* A dry run of a tick's walk (motion_walk.h): the curve as it would be. */
typedef struct {
    snake_scp_t last;  /* its newest SCP */
    snake_bezier_t bz; /* the segment into it, once appended > 0 */
    snake_dirctl_t dc; /* the directional controller's state */
    uint32_t made;     /* scps_appended */
    uint32_t refused;  /* turns_refused */
    uint16_t count, dropped, next, appended;
} mg_dry_t;

/* What snake_curve_append checks of the next SCP, and its segment. */
static snake_status_t dry_segment(const mg_dry_t *d, const snake_scp_t *next, snake_bezier_t *bz)
{
    const snake_status_t st = snake_scp_check(next);
    if (st != SNAKE_OK) return st;
    if (d->count >= SNAKE_CURVE_CAPACITY) return SNAKE_E_FULL;
    return snake_bezier_from_scps(&d->last, next, bz);
}

/* walk_grow of a dry run: trim_behind_tail and append_next on *d. */
static FW_COLD snake_status_t dry_grow(const snake_mg_t *mg, mg_dry_t *d, float *s, float theta_bar,
                                       float theta_ref)
{
    snake_scp_t next;
    snake_bezier_t bz;
    snake_status_t st;
    const uint16_t k = d->next;
    float psi, dy, alpha, w, rx, ry;
    if (d->count >= SNAKE_CURVE_CAPACITY && d->dropped == 0u) { /* (a second trim drops 0) */
        const uint16_t n = fw_mg_droppable(mg->vs.n_links, mg->vs.inside[0], mg->vs.s[0], d->count);
        if (n > 0u) {
            d->dropped = n;
            d->count = (uint16_t)(d->count - n);
            *s -= (float)n;
            if (fw_mg_recentre_by(mg->vs.point[0].x, mg->vs.point[0].y, &rx, &ry)) {
                d->last.p.x -= rx;
                d->last.p.y -= ry;
            }
        }
    }
    st = next_frame(mg, &d->dc, d->dropped, d->count, d->last.psi, theta_bar, theta_ref, &psi);
    if (st != SNAKE_OK) return st;
    w = entry_weight(mg, d->made);
    dy = w * mg->gait.dy[k];
    alpha = w * mg->gait.alpha[k];
    st = snake_scp_place(&d->last, mg->gait.dx[k], dy, psi, alpha, &next);
    if (st == SNAKE_OK) st = dry_segment(d, &next, &bz);
    if (st == SNAKE_E_SINGULAR) {
        st = snake_scp_place(&d->last, mg->gait.dx[k], dy, d->last.psi, alpha, &next);
        if (st == SNAKE_OK) st = dry_segment(d, &next, &bz);
        if (st == SNAKE_OK) d->refused++;
    }
    if (st != SNAKE_OK) return st;
    d->last = next;
    d->bz = bz;
    d->count++;
    d->made++;
    d->next = (uint16_t)((k + 1u) % mg->gait.n);
    d->appended++;
    return SNAKE_OK;
}

/* How many SCPs trim_behind_tail would drop now (0 if none). */
static uint16_t droppable(const snake_mg_t *mg)
{
    return fw_mg_droppable(mg->vs.n_links, mg->vs.inside[0], mg->vs.s[0], mg->curve.count);
}

/* Drop the n SCPs wholly behind the tail of the virtual snake and shift
 * every curve parameter we hold by the same integer (exact in float). Once
 * every few seconds (recentring rides on a drop). Returns the number
 * dropped (n, or 0 if the curve refused). */
static FW_COLD uint16_t drop_behind_tail(snake_mg_t *mg, uint16_t n)
{
    uint16_t k;
    float dx, dy;
    if (snake_curve_drop(&mg->curve, n) != SNAKE_OK) return 0u;
    fw_mg_shift(&mg->s_head, mg->vs.s, mg->vs.inside, mg->vs.n_links, n);
    if (fw_mg_recentre_by(mg->vs.point[0].x, mg->vs.point[0].y, &dx, &dy) &&
        snake_curve_recentre(&mg->curve, dx, dy) == SNAKE_OK) {
        for (k = 0; k <= mg->vs.n_links; ++k) {
            mg->vs.point[k].x -= dx;
            mg->vs.point[k].y -= dy;
        }
    }
    return n;
}

/* Drop what lies wholly behind the tail; returns the number dropped. */
static uint16_t trim_behind_tail(snake_mg_t *mg)
{
    const uint16_t n = droppable(mg);
    return n == 0u ? 0u : drop_behind_tail(mg, n);
}

/* The room for the rest of this step's appends (fw_mg_check_room). */
static snake_status_t check_room(const snake_mg_t *mg, float dist)
{
    return fw_mg_check_room(mg->curve.count, droppable(mg), mg->gait.dx, mg->gait.dy, NULL,
                            mg->gait.n, mg->gait_next, mg->scps_appended,
                            (uint32_t)mg->cfg.entry_half + lead_count(&mg->cfg), dist);
}

/* The planar curve for the head's walk (motion_walk.h). */
#define FW_WALK_MG  snake_mg_t
#define FW_WALK_SEG snake_bezier_t
#define FW_WALK_DRY mg_dry_t
static inline float walk_speed(const snake_bezier_t *bz, float t)
{
    return fw_norm(fw_bezier_d_at(bz, t));
}
static inline float walk_arc(const snake_bezier_t *bz, float t0, float t1)
{
    return fw_bezier_arc(bz, t0, t1);
}
static inline float walk_s_max(const snake_mg_t *mg, const mg_dry_t *dry)
{
    return dry != NULL ? (float)(dry->count - 1u) : snake_curve_s_max(&mg->curve);
}
static inline const snake_bezier_t *walk_segment(const snake_mg_t *mg, const mg_dry_t *dry,
                                                 uint16_t i)
{
    const snake_bezier_t *bz = &mg->curve.seg[0];
    if (dry != NULL && dry->appended > 0u) return &dry->bz; /* the newest: i = count - 2 */
    (void)snake_curve_segment(&mg->curve, i, &bz);          /* i < count - 1 here */
    return bz;
}
static snake_status_t walk_grow(snake_mg_t *mg, mg_dry_t *dry, float *s, float theta_bar,
                                float theta_ref)
{
    if (dry != NULL) return dry_grow(mg, dry, s, theta_bar, theta_ref);
    if (mg->curve.count >= SNAKE_CURVE_CAPACITY) *s -= (float)trim_behind_tail(mg);
    return append_next(mg, theta_bar, theta_ref);
}
#include "motion_walk.h"

/* What the walk on mg does in a tick of one append, from its dry run: the
 * trim (when it dropped SCPs), the new SCP and its segment, the counters and
 * the directional controller. The same numbers, without making them twice. */
static FW_COLD void commit_one(snake_mg_t *mg, const mg_dry_t *d)
{
    if (d->dropped > 0u) (void)drop_behind_tail(mg, d->dropped);
    fw_curve_push(&mg->curve, &d->last, &d->bz);
    mg->gait_next = d->next;
    mg->scps_appended = d->made;
    mg->turns_refused = d->refused;
    mg->dc = d->dc;
}

snake_status_t snake_mg_step(snake_mg_t *mg, float dt, float theta_bar, float theta_ref,
                             float *phi_ref, uint16_t n_joints)
{
    snake_status_t st;
    mg_dry_t dry;
    float dist, s_head;
    uint16_t i;

    if (mg == NULL || phi_ref == NULL) return SNAKE_E_NULL;
    if (!fw_finite(dt) || !fw_finite(theta_ref - theta_bar)) return SNAKE_E_NONFINITE;
    if (!(dt > 0.0f) || n_joints + 1u != mg->cfg.n_links) return SNAKE_E_RANGE;
    if (mg->curve.count < 1u || fw_ring_check(mg->curve.first, mg->curve.count) != SNAKE_OK)
        return SNAKE_E_RANGE; /* corrupted: nothing below may read the ring */

    /* 1. Advance the head by v_shape dt of arc length, growing the curve
     * whenever the head reaches its end: all or nothing (check_room, and a dry
     * run first, motion_walk.h). */
    dist = mg->cfg.v_shape * dt;
    if (!fw_finite(dist)) return SNAKE_E_NONFINITE;
    st = snake_curve_last(&mg->curve, &dry.last);
    if (st != SNAKE_OK) return st;
    dry.dc = mg->dc;
    dry.made = mg->scps_appended;
    dry.count = mg->curve.count;
    dry.dropped = 0u;
    dry.next = mg->gait_next;
    dry.appended = 0u;
    dry.refused = mg->turns_refused;
    st = advance_head(mg, &dry, dist, theta_bar, theta_ref, &s_head); /* changes nothing */
    if (st != SNAKE_OK) return st;
    if (dry.appended == 1u) {
        commit_one(mg, &dry);
    } else if (dry.appended > 1u) {
        st = advance_head(mg, NULL, dist, theta_bar, theta_ref, &s_head);
        if (st != SNAKE_OK) return st; /* not reached: the dry run passed */
    }
    mg->s_head = s_head;

    /* 2. Align the virtual snake from the head. */
    st = snake_vsnake_align_head(&mg->curve, mg->cfg.n_links, mg->cfg.link_length, mg->s_head,
                                 &mg->vs);
    if (st != SNAKE_OK) return st;

    /* 3. Forget what lies wholly behind the tail. */
    (void)trim_behind_tail(mg);

    /* 4. Clamp to the joint limits and publish. */
    for (i = 0; i < n_joints; ++i) mg->phi_ref[i] = mg->vs.phi[i];
    st = snake_clamp_refs(mg->cfg.joint_limit, n_joints, mg->phi_ref);
    if (st != SNAKE_OK) return st;
    for (i = 0; i < n_joints; ++i) phi_ref[i] = mg->phi_ref[i];
    return SNAKE_OK;
}

FW_COLD snake_status_t snake_deform_init(snake_deform_t *d, uint16_t n_links, float link_length,
                                         uint16_t joint, float s_joint, float joint_limit)
{
    uint16_t i;
    if (d == NULL) return SNAKE_E_NULL;
    if (!fw_finite(link_length + s_joint + joint_limit)) return SNAKE_E_NONFINITE; /* (one sum) */
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS || joint > n_links) return SNAKE_E_RANGE;
    if (!(link_length > 0.0f) || link_length > SNAKE_MAX_LINK_M || s_joint < 0.0f)
        return SNAKE_E_RANGE;
    if (!(joint_limit > 0.0f) || joint_limit > SNAKE_PI) return SNAKE_E_RANGE;
    (void)snake_curve_init(&d->curve);
    d->n_links = n_links;
    d->link_length = link_length;
    d->joint = joint;
    d->s_joint = s_joint;
    d->joint_limit = joint_limit;
    d->vs.n_links = 0u;
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i) d->phi_ref[i] = 0.0f;
    return SNAKE_OK;
}

snake_status_t snake_deform_step(snake_deform_t *d, const snake_scp_t *scps, uint16_t k,
                                 float *phi_ref, uint16_t n_joints)
{
    snake_status_t st;
    snake_bezier_t bz;
    uint16_t i;

    if (d == NULL || scps == NULL || phi_ref == NULL) return SNAKE_E_NULL;
    if (k < 2u || k > SNAKE_CURVE_CAPACITY || n_joints + 1u != d->n_links) return SNAKE_E_RANGE;
    if (d->s_joint > (float)(k - 1u)) return SNAKE_E_RANGE;
    /* Check the whole new curve before replacing the old one. */
    for (i = 0; i + 1u < k; ++i) {
        st = snake_bezier_from_scps(&scps[i], &scps[i + 1u], &bz);
        if (st != SNAKE_OK) return st;
    }
    (void)snake_curve_init(&d->curve);
    for (i = 0; i < k; ++i) (void)snake_curve_append(&d->curve, &scps[i]);

    st = snake_vsnake_align_joint(&d->curve, d->n_links, d->link_length, d->joint, d->s_joint,
                                  &d->vs);
    if (st != SNAKE_OK) return st;
    for (i = 0; i < n_joints; ++i) d->phi_ref[i] = d->vs.phi[i];
    st = snake_clamp_refs(d->joint_limit, n_joints, d->phi_ref);
    if (st != SNAKE_OK) return st;
    for (i = 0; i < n_joints; ++i) phi_ref[i] = d->phi_ref[i];
    return SNAKE_OK;
}

snake_status_t snake_mg_segments_appended(const snake_mg_t *mg, uint32_t *n)
{
    if (mg == NULL || n == NULL) return SNAKE_E_NULL;
    *n = mg->scps_appended;
    return SNAKE_OK;
}

snake_status_t snake_mg_origin(const snake_mg_t *mg, snake_vec2_t *origin)
{
    if (mg == NULL || origin == NULL) return SNAKE_E_NULL;
    *origin = mg->curve.origin;
    return SNAKE_OK;
}

/* Stored SCPs are the newest curve.count of the 1 + scps_appended made, so
 * segment k is stored at curve index k - (1 + scps_appended - count). */
snake_status_t snake_mg_segment(const snake_mg_t *mg, uint32_t k, snake_bezier_t *seg,
                                snake_vec2_t *origin)
{
    const snake_bezier_t *bz;
    uint32_t oldest;

    if (mg == NULL || seg == NULL) return SNAKE_E_NULL;
    if (mg->curve.count < 2u || k >= mg->scps_appended) return SNAKE_E_RANGE;
    if (1u + mg->scps_appended < mg->curve.count) return SNAKE_E_RANGE; /* corrupted */
    oldest = 1u + mg->scps_appended - mg->curve.count;
    if (k < oldest) return SNAKE_E_RANGE;
    if (snake_curve_segment(&mg->curve, (uint16_t)(k - oldest), &bz) != SNAKE_OK)
        return SNAKE_E_RANGE;
    *seg = *bz;
    if (origin != NULL) *origin = mg->curve.origin;
    return SNAKE_OK;
}

snake_status_t snake_deform_segment_count(const snake_deform_t *d, uint16_t *n)
{
    if (d == NULL || n == NULL) return SNAKE_E_NULL;
    *n = d->curve.count >= 2u ? (uint16_t)(d->curve.count - 1u) : 0u;
    return SNAKE_OK;
}

snake_status_t snake_deform_segment(const snake_deform_t *d, uint16_t i, snake_bezier_t *seg,
                                    snake_vec2_t *origin)
{
    const snake_bezier_t *bz;

    if (d == NULL || seg == NULL) return SNAKE_E_NULL;
    if (snake_curve_segment(&d->curve, i, &bz) != SNAKE_OK) return SNAKE_E_RANGE;
    *seg = *bz;
    if (origin != NULL) *origin = d->curve.origin;
    return SNAKE_OK;
}
