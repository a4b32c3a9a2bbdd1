/*
 * envmap.c - the environment-adaptive motion generator (envmap.h).
 */
#include "snake/envmap.h"

#include <float.h>
#include <math.h>
#include <stddef.h>

#define ENV_PI       3.14159265358979f
#define ENV_MAX_BETA 1.3962634f /* 80 deg: steepest crossing tangent */

static int env_finite(float v)
{
    return isfinite(v) ? 1 : 0;
}
static snake_vec2_t v2(float x, float y)
{
    snake_vec2_t v;
    v.x = x;
    v.y = y;
    return v;
}
static snake_vec2_t vsub(snake_vec2_t a, snake_vec2_t b)
{
    return v2(a.x - b.x, a.y - b.y);
}
static float vdot(snake_vec2_t a, snake_vec2_t b)
{
    return a.x * b.x + a.y * b.y;
}
static snake_vec2_t vdir(float a)
{
    return v2(cosf(a), sinf(a));
}
static float clampf(float v, float lo, float hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

static snake_vec2_t vleft(snake_vec2_t d)
{
    return v2(-d.y, d.x);
}

snake_status_t snake_env_config_default(snake_env_config_t *cfg, float link_length)
{
    if (cfg == NULL) return SNAKE_E_NULL;
    if (!env_finite(link_length)) return SNAKE_E_NONFINITE;
    if (!(link_length > 0.0f) || link_length > 100.0f) return SNAKE_E_RANGE;
    cfg->r_link = 0.03f;
    cfg->r_assumed = 0.05f;
    cfg->press = 0.01f;
    cfg->adv_min = 1.5f * link_length;
    cfg->adv_max = 5.0f * link_length;
    cfg->lat_min = 0.5f * link_length;
    cfg->lat_max = 4.0f * link_length;
    cfg->merge_dist = 0.05f;
    cfg->lead_max = 1.0e6f;
    cfg->behind = 0.0f;
    cfg->support_min = 2u;
    cfg->at_flank = 1u;
    cfg->slack = 0.0f;
    cfg->fb_gain = 0.0f;
    cfg->fb_force = 20.0f;
    cfg->fb_tau = 0.0f;
    cfg->search_ticks = 1000u;
    cfg->search_gain = 1.0f;
    cfg->escape_amp = 0.0f;
    cfg->escape_omega = 70.0f * ENV_PI / 180.0f;
    cfg->escape_delta = -40.0f * ENV_PI / 180.0f;
    cfg->escape_k = 0.5f;
    cfg->escape_max_off = 30.0f * ENV_PI / 180.0f;
    cfg->escape_blend = 0.5f;
    cfg->escape_force = 0.0f;
    cfg->escape_tau = 3.0f;
    return SNAKE_OK;
}

static snake_status_t check_escape(const snake_env_config_t *c)
{
    if (!env_finite(c->escape_amp) || !env_finite(c->escape_omega) ||
        !env_finite(c->escape_delta) || !env_finite(c->escape_k) ||
        !env_finite(c->escape_max_off) || !env_finite(c->escape_blend) ||
        !env_finite(c->escape_force) || !env_finite(c->escape_tau)) {
        return SNAKE_E_NONFINITE;
    }
    if (c->escape_amp < 0.0f || c->escape_amp > 0.5f * ENV_PI) return SNAKE_E_RANGE;
    if (!(c->escape_omega > 0.0f) || c->escape_omega > 20.0f) return SNAKE_E_RANGE;
    if (c->escape_delta < -ENV_PI || !(c->escape_delta < 0.0f)) return SNAKE_E_RANGE;
    if (c->escape_k < 0.0f || c->escape_k > 10.0f) return SNAKE_E_RANGE;
    if (c->escape_max_off < 0.0f || c->escape_max_off > 0.5f * ENV_PI) return SNAKE_E_RANGE;
    if (!(c->escape_blend > 0.0f) || c->escape_blend > 10.0f) return SNAKE_E_RANGE;
    if (c->escape_force < 0.0f || c->escape_force > 1.0e4f) return SNAKE_E_RANGE;
    if (!(c->escape_tau > 0.0f) || c->escape_tau > 100.0f) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

static snake_status_t check_cfg(const snake_env_config_t *c)
{
    if (!env_finite(c->r_link) || !env_finite(c->r_assumed) || !env_finite(c->press) ||
        !env_finite(c->adv_min) || !env_finite(c->adv_max) || !env_finite(c->lat_min) ||
        !env_finite(c->lat_max) || !env_finite(c->merge_dist) || !env_finite(c->lead_max)) {
        return SNAKE_E_NONFINITE;
    }
    if (c->r_link < 0.0f || c->r_link > 1.0f || c->r_assumed < 0.0f || c->r_assumed > 1.0f) {
        return SNAKE_E_RANGE;
    }
    if (c->press < 0.0f || c->press > 0.1f || !(c->merge_dist > 0.0f)) return SNAKE_E_RANGE;
    if (c->lead_max < 0.0f || c->lead_max > 1.0e6f) return SNAKE_E_RANGE;
    if (!env_finite(c->behind) || c->behind < 0.0f || c->behind > 100.0f) return SNAKE_E_RANGE;
    if (!env_finite(c->slack) || c->slack < 0.0f || c->slack > 0.1f) return SNAKE_E_RANGE;
    if (!env_finite(c->fb_gain) || !env_finite(c->fb_force) || !env_finite(c->fb_tau)) {
        return SNAKE_E_NONFINITE;
    }
    if (c->fb_tau < 0.0f || c->fb_tau > 10.0f) return SNAKE_E_RANGE;
    if (c->fb_gain < -1.0f || c->fb_gain > 1.0f) return SNAKE_E_RANGE;
    if (!(c->fb_force > 0.0f) || c->fb_force > 1.0e4f) return SNAKE_E_RANGE;
    if (!env_finite(c->search_gain)) return SNAKE_E_NONFINITE;
    if (c->search_gain < 1.0f || c->search_gain > 4.0f) return SNAKE_E_RANGE;
    if (check_escape(c) != SNAKE_OK) return check_escape(c);
    if (!(c->adv_min > 0.0f) || !(c->adv_max > c->adv_min) || c->adv_max > 1000.0f)
        return SNAKE_E_RANGE;
    if (c->lat_min < 0.0f || !(c->lat_max > c->lat_min) || c->lat_max > 1000.0f)
        return SNAKE_E_RANGE;
    return SNAKE_OK;
}

snake_status_t snake_env_init(snake_env_t *e, const snake_mg_config_t *mg_cfg,
                              const snake_gait_t *gait, const snake_env_config_t *cfg)
{
    snake_serpenoid_t esc;
    snake_status_t st;
    uint16_t i;
    if (e == NULL || mg_cfg == NULL || gait == NULL || cfg == NULL) return SNAKE_E_NULL;
    st = check_cfg(cfg);
    if (st != SNAKE_OK) return st;
    if (gait->n != 4u) return SNAKE_E_RANGE;
    st = snake_serpenoid_init(&esc, cfg->escape_amp, cfg->escape_omega, cfg->escape_delta, 0.0f,
                              mg_cfg->joint_limit);
    if (st != SNAKE_OK) return st;
    st = snake_mg_init(&e->mg, mg_cfg, gait);
    if (st != SNAKE_OK) return st;
    e->escape = esc;
    e->base = *gait;
    e->cfg = *cfg;
    e->n_map = 0u;
    e->origin = e->mg.curve.origin;
    e->last_side = 0;
    e->have_target = 0u;
    e->target = v2(0.0f, 0.0f);
    e->target_obst = -1;
    e->fb_k = 0u;
    e->n_scan = 0u;
    e->scanning = 0u;
    e->scan_f = v2(1.0f, 0.0f);
    e->shift_total = 0.0f;
    e->lead = 0.0f;
    e->support = 0u;
    e->support_last = 0u;
    e->placed = 0u;
    e->refused_plans = 0u;
    e->fallbacks = 0u;
    e->refused_gaps = 0u;
    for (i = 0; i < SNAKE_MAX_LINKS; ++i) {
        e->fb[i] = 0.0f;
        e->fb_lp[i] = 0.0f;
    }
    e->quiet_ticks = 0u;
    e->escape_w = 0.0f;
    e->escape_t = 0.0f;
    for (i = 0; i < SNAKE_MAX_LINKS; ++i) e->escape_ref[i] = 0.0f;
    e->force_tick = 0.0f;
    e->force_lp = 0.0f;
    e->ticks = 0u;
    return SNAKE_OK;
}

/* The map follows the curve when it is recentred (stored = global - origin). */
static void sync_origin(snake_env_t *e)
{
    const snake_vec2_t o = e->mg.curve.origin;
    const snake_vec2_t d = vsub(e->origin, o);
    uint16_t i;
    if (d.x == 0.0f && d.y == 0.0f) return;
    for (i = 0; i < e->n_map; ++i) {
        e->map[i].c.x += d.x;
        e->map[i].c.y += d.y;
    }
    e->target.x += d.x;
    e->target.y += d.y;
    e->origin = o;
}

/* Where the head is going: the newest SCP and its frame. */
static void head_frame(const snake_env_t *e, snake_vec2_t *p, snake_vec2_t *f)
{
    snake_scp_t last;
    if (snake_curve_last(&e->mg.curve, &last) != SNAKE_OK) {
        *p = v2(0.0f, 0.0f);
        *f = v2(1.0f, 0.0f);
        return;
    }
    *p = last.p;
    *f = vdir(last.psi);
}

/* Eviction order for an entry a metres ahead of the newest SCP (negative:
 * behind): everything behind goes first, the furthest behind first; then
 * the furthest ahead. */
static float evict_key(float a)
{
    return a < 0.0f ? 1.0e6f - a : a;
}

/* Inserts (stored coordinates) with merging and eviction (envmap.h). */
static void map_insert(snake_env_t *e, snake_vec2_t c, float r, uint8_t from_contact)
{
    snake_vec2_t hp, hf;
    uint16_t i, worst = 0u;
    float worst_a = 0.0f;
    for (i = 0; i < e->n_map; ++i) {
        snake_env_obst_t *o = &e->map[i];
        const snake_vec2_t d = vsub(o->c, c);
        if (vdot(d, d) < e->cfg.merge_dist * e->cfg.merge_dist) {
            if (o->from_contact && !from_contact) { /* a seen obstacle beats a felt one */
                o->c = c;
                o->r = r;
                o->from_contact = 0u;
            } else if (from_contact == o->from_contact) {
                /* halves first: the same mean, without overflow near FLT_MAX */
                o->c = v2(0.5f * o->c.x + 0.5f * c.x, 0.5f * o->c.y + 0.5f * c.y);
                o->r = r > o->r ? r : o->r;
            }
            return;
        }
    }
    if (e->n_map < SNAKE_ENV_MAP_CAPACITY) {
        e->map[e->n_map].c = c;
        e->map[e->n_map].r = r;
        e->map[e->n_map].from_contact = from_contact;
        e->n_map++;
        return;
    }
    head_frame(e, &hp, &hf);
    for (i = 0; i < e->n_map; ++i) {
        const float a = evict_key(vdot(vsub(e->map[i].c, hp), hf));
        if (i == 0u || a > worst_a) {
            worst_a = a;
            worst = i;
        }
    }
    if (evict_key(vdot(vsub(c, hp), hf)) >= worst_a) return; /* the new one would go first */
    if (e->target_obst == (int16_t)worst) e->target_obst = -1;
    e->map[worst].c = c;
    e->map[worst].r = r;
    e->map[worst].from_contact = from_contact;
}

snake_status_t snake_env_observe(snake_env_t *e, float x, float y, float r)
{
    if (e == NULL) return SNAKE_E_NULL;
    if (!env_finite(x) || !env_finite(y) || !env_finite(r)) return SNAKE_E_NONFINITE;
    if (r < 0.0f || r > 10.0f) return SNAKE_E_RANGE;
    sync_origin(e);
    map_insert(e, vsub(v2(x, y), e->origin), r, 0u);
    return SNAKE_OK;
}

snake_status_t snake_env_scan_begin(snake_env_t *e)
{
    if (e == NULL) return SNAKE_E_NULL;
    e->scanning = 1u;
    e->n_scan = 0u;
    return SNAKE_OK;
}

snake_status_t snake_env_observe_rel(snake_env_t *e, float fwd, float lat, float r)
{
    const snake_vsnake_t *vs;
    snake_vec2_t h, f, c;
    if (e == NULL) return SNAKE_E_NULL;
    if (!env_finite(fwd) || !env_finite(lat) || !env_finite(r)) return SNAKE_E_NONFINITE;
    if (r < 0.0f || r > 10.0f || fabsf(fwd) > 100.0f || fabsf(lat) > 100.0f) return SNAKE_E_RANGE;
    vs = &e->mg.vs;
    if (vs->n_links == 0u) return SNAKE_E_EMPTY;
    sync_origin(e);
    h = vs->point[vs->n_links];
    if (e->scanning && e->n_scan > 0u) {
        f = e->scan_f; /* the head does not move within a scan: its frame once */
    } else {
        f = vdir(vs->theta[vs->n_links - 1u]);
        e->scan_f = f;
    }
    c = v2(h.x + fwd * f.x - lat * f.y, h.y + fwd * f.y + lat * f.x);
    if (!e->scanning) {
        map_insert(e, c, r, 0u);
    } else if (e->n_scan < SNAKE_ENV_SCAN_CAPACITY) {
        e->scan[e->n_scan].c = c;
        e->scan[e->n_scan].r = r;
        e->scan[e->n_scan].from_contact = 0u;
        e->n_scan++;
    }
    return SNAKE_OK;
}

/* Matches the scan to the mapped sensor entries (nearest within the gate):
 * match[i] the entry of observation i or -1; *d their mean offset. Returns
 * the number matched. */
static int scan_match(const snake_env_t *e, int16_t *match, snake_vec2_t *d)
{
    const float g2 = SNAKE_ENV_MATCH_GATE * SNAKE_ENV_MATCH_GATE;
    float sx = 0.0f, sy = 0.0f;
    int m = 0;
    uint16_t i, j;
    for (i = 0; i < e->n_scan; ++i) {
        float best = g2;
        match[i] = -1;
        for (j = 0; j < e->n_map; ++j) {
            const snake_vec2_t q = vsub(e->scan[i].c, e->map[j].c);
            const float dd = vdot(q, q);
            if (!e->map[j].from_contact && dd < best) {
                best = dd;
                match[i] = (int16_t)j;
            }
        }
        if (match[i] >= 0) {
            sx += e->scan[i].c.x - e->map[match[i]].c.x;
            sy += e->scan[i].c.y - e->map[match[i]].c.y;
            m++;
        }
    }
    *d = m > 0 ? v2(sx / (float)m, sy / (float)m) : v2(0.0f, 0.0f);
    return m;
}

/* Moves the head back along the curve by `arc` metres (or forward for a
 * negative arc), keeping s_head in [0, s_max]; returns the metres moved. */
static float move_head(snake_env_t *e, float arc)
{
    snake_vec2_t dS;
    float sp, s;
    const float smax = snake_curve_s_max(&e->mg.curve);
    if (e->mg.curve.count < 2u || snake_curve_deriv(&e->mg.curve, e->mg.s_head, &dS) != SNAKE_OK)
        return 0.0f;
    sp = sqrtf(vdot(dS, dS));
    if (!(sp > 1e-6f)) return 0.0f;
    s = e->mg.s_head - arc / sp;
    if (s < 0.0f) s = 0.0f;
    if (s > smax) s = smax;
    arc = (e->mg.s_head - s) * sp;
    e->mg.s_head = s;
    return arc;
}

snake_status_t snake_env_scan_end(snake_env_t *e)
{
    int16_t match[SNAKE_ENV_SCAN_CAPACITY];
    snake_vec2_t d, dS, t = v2(1.0f, 0.0f);
    float moved = 0.0f;
    uint16_t i;
    if (e == NULL) return SNAKE_E_NULL;
    if (!e->scanning) return SNAKE_OK;
    e->scanning = 0u;
    if (scan_match(e, match, &d) > 0 && e->mg.curve.count >= 2u &&
        snake_curve_deriv(&e->mg.curve, e->mg.s_head, &dS) == SNAKE_OK && vdot(dS, dS) > 0.0f) {
        const float sp = sqrtf(vdot(dS, dS));
        t = v2(dS.x / sp, dS.y / sp);
        /* registration only while the body has something to push on: a robot
         * that is not yet held must let its shape run ahead to find support */
        e->lead = e->support >= e->cfg.support_min ? e->lead + vdot(d, t) : 0.0f;
        if (e->lead > e->cfg.lead_max) {
            float excess = e->lead - e->cfg.lead_max;
            if (excess > SNAKE_ENV_MAX_SHIFT) excess = SNAKE_ENV_MAX_SHIFT;
            moved = move_head(e, excess);
            e->lead -= moved;
            e->shift_total += moved;
        }
        if (e->lead < 0.0f) e->lead = 0.0f;
    }
    for (i = 0; i < e->n_scan; ++i) { /* the map takes the corrected scan */
        const snake_vec2_t c = v2(e->scan[i].c.x - moved * t.x, e->scan[i].c.y - moved * t.y);
        if (match[i] >= 0) {
            e->map[match[i]].c = c;
            e->map[match[i]].r = e->scan[i].r;
        } else {
            map_insert(e, c, e->scan[i].r, 0u);
        }
    }
    e->n_scan = 0u;
    return SNAKE_OK;
}

snake_status_t snake_env_contact(snake_env_t *e, uint16_t link, float s, float side)
{
    const snake_vsnake_t *vs;
    snake_vec2_t a, b, t, mid;
    float len, d;
    if (e == NULL) return SNAKE_E_NULL;
    if (!env_finite(s) || !env_finite(side)) return SNAKE_E_NONFINITE;
    vs = &e->mg.vs;
    if (vs->n_links == 0u) return SNAKE_E_EMPTY;
    if (link < 1u || link > vs->n_links || (side != 1.0f && side != -1.0f)) return SNAKE_E_RANGE;
    if (fabsf(s) > 0.5f * e->mg.cfg.link_length * 1.001f) return SNAKE_E_RANGE;
    sync_origin(e);
    a = vs->point[link - 1u];
    b = vs->point[link];
    t = vsub(b, a);
    len = sqrtf(vdot(t, t));
    if (!(len > 0.0f)) return SNAKE_E_EMPTY;
    t = v2(t.x / len, t.y / len);
    mid = v2(0.5f * (a.x + b.x) + s * t.x, 0.5f * (a.y + b.y) + s * t.y);
    d = side * (e->cfg.r_link + e->cfg.r_assumed);
    map_insert(e, v2(mid.x - d * t.y, mid.y + d * t.x), e->cfg.r_assumed, 1u);
    if (e->support < 0xFFFFu) e->support++;
    return SNAKE_OK;
}

snake_status_t snake_env_contact_force(snake_env_t *e, uint16_t link, float s, float side,
                                       float force)
{
    snake_status_t st;
    float c;
    if (e == NULL) return SNAKE_E_NULL;
    if (!env_finite(force)) return SNAKE_E_NONFINITE;
    if (force < 0.0f) return SNAKE_E_RANGE;
    st = snake_env_contact(e, link, s, side);
    if (st != SNAKE_OK) return st;
    /* saturating: forces finite one by one may overflow summed */
    e->force_tick = force < FLT_MAX - e->force_tick ? e->force_tick + force : FLT_MAX;
    c = force / e->cfg.fb_force;
    e->fb[link - 1u] = side * (c > 1.0f ? 1.0f : c);
    return SNAKE_OK;
}

/* Adds the contact feedback to the references and clears it (envmap.h). */
static void apply_feedback(snake_env_t *e, float dt, float *phi_ref, uint16_t n_joints)
{
    const float lim = e->mg.cfg.joint_limit, g = e->cfg.fb_gain;
    const float a = dt / (e->cfg.fb_tau + dt);
    uint16_t i;
    for (i = 0; i <= n_joints; ++i) {
        e->fb_lp[i] += a * (e->fb[i] - e->fb_lp[i]);
        e->fb[i] = 0.0f;
    }
    for (i = 0; i < n_joints; ++i) { /* joint i+1 (1-based) sits between links i+1 and i+2 */
        float p = phi_ref[i] - g * (e->fb_lp[i] + e->fb_lp[i + 1u]);
        phi_ref[i] = p > lim ? lim : (p < -lim ? -lim : p);
    }
}

/* The escape gait's weight, time and share of the references (envmap.h). */
static void apply_escape(snake_env_t *e, float dt, float theta_bar, float theta_ref, float *phi_ref,
                         uint16_t n_joints)
{
    const snake_env_config_t *c = &e->cfg;
    const float lim = e->mg.cfg.joint_limit, period = 2.0f * ENV_PI / c->escape_omega;
    const int weak =
        c->escape_force > 0.0f && e->ticks >= c->search_ticks && e->force_lp < c->escape_force;
    const float want = (e->quiet_ticks >= c->search_ticks || weak) ? 1.0f : 0.0f;
    const float step = dt / c->escape_blend;
    float err = theta_ref - theta_bar, off;
    uint16_t i;
    if (want > e->escape_w) e->escape_w = clampf(e->escape_w + step, 0.0f, 1.0f);
    if (want < e->escape_w) e->escape_w = clampf(e->escape_w - step, 0.0f, 1.0f);
    if (e->escape_w < 0.5f * step) e->escape_w = 0.0f; /* float residue of the steps */
    if (e->escape_w > 1.0f - 0.5f * step) e->escape_w = 1.0f;
    if (!(e->escape_w > 0.0f)) return;
    err = atan2f(sinf(err), cosf(err));
    off = clampf(-c->escape_k * err, -c->escape_max_off, c->escape_max_off);
    e->escape_t = fmodf(e->escape_t + dt, period);
    if (snake_serpenoid_set_offset(&e->escape, off) != SNAKE_OK ||
        snake_serpenoid_refs(&e->escape, e->escape_t, n_joints, e->escape_ref) != SNAKE_OK) {
        return; /* cannot happen for a checked configuration: the curve's references stand */
    }
    for (i = 0; i < n_joints; ++i) {
        const float p = (1.0f - e->escape_w) * phi_ref[i] + e->escape_w * e->escape_ref[i];
        phi_ref[i] = clampf(p, -lim, lim);
    }
}

/* Squared distance from q to the segment a-b. */
static float seg_dist2(snake_vec2_t q, snake_vec2_t a, snake_vec2_t b)
{
    const snake_vec2_t ab = vsub(b, a), aq = vsub(q, a);
    const float l2 = vdot(ab, ab);
    float u = l2 > 0.0f ? vdot(aq, ab) / l2 : 0.0f;
    snake_vec2_t d;
    u = u < 0.0f ? 0.0f : (u > 1.0f ? 1.0f : u);
    d = v2(aq.x - u * ab.x, aq.y - u * ab.y);
    return vdot(d, d);
}

/* 1 if the path L -> M -> P keeps every obstacle but `skip` at r + r_link
 * (the target itself: its clearance, less 1 cm, from L -> M in apex mode;
 * in flank mode the curve touches its clearance circle at M only). */
static int path_clear(const snake_env_t *e, snake_vec2_t L, snake_vec2_t M, snake_vec2_t P,
                      int16_t skip)
{
    /* each segment's bounding circle (centre, half length + 1 mm): an
     * obstacle outside both by its clearance cannot block, so the exact
     * distances are only taken near the path (same verdicts) */
    const snake_vec2_t c1 = v2(0.5f * (L.x + M.x), 0.5f * (L.y + M.y));
    const snake_vec2_t c2 = v2(0.5f * (M.x + P.x), 0.5f * (M.y + P.y));
    const float h1 = 0.5f * sqrtf(vdot(vsub(M, L), vsub(M, L))) + 1e-3f;
    const float h2 = 0.5f * sqrtf(vdot(vsub(P, M), vsub(P, M))) + 1e-3f;
    uint16_t j;
    for (j = 0; j < e->n_map; ++j) {
        const snake_env_obst_t *o = &e->map[j];
        float need = o->r + e->cfg.r_link - e->cfg.slack, a1, a2;
        if ((int16_t)j == skip) {
            need -= e->cfg.press + 0.01f;
            if (!e->cfg.at_flank && seg_dist2(o->c, L, M) < need * need) return 0;
            continue;
        }
        a1 = fabsf(need) + h1;
        a2 = fabsf(need) + h2;
        if (vdot(vsub(o->c, c1), vsub(o->c, c1)) > a1 * a1 &&
            vdot(vsub(o->c, c2), vsub(o->c, c2)) > a2 * a2) {
            continue;
        }
        if (seg_dist2(o->c, L, M) < need * need || seg_dist2(o->c, M, P) < need * need) return 0;
    }
    return 1;
}

/* A placement: the crossing SCP M (curve angle beta from the frame), the
 * apex P after it, the lateral direction of the crossing (+1 towards the
 * left), and the sort key (forward distance). */
typedef struct {
    snake_vec2_t M, P;
    float beta, key, dir;
    int16_t obst;
} place_t;

/* Obstacle i on side `side` (+1: on the left of the curve) from the last
 * SCP L in the frame f (envmap.h): 1 and *pl if it qualifies. Flank mode:
 * the crossing passes the obstacle at the clearance, normal to its tangent
 * beta (twice the slope of the chord L -> M, found by two fixed-point
 * passes), and the apex is M's mirror of L; apex mode: the apex is beside
 * the obstacle and the crossing half-way, beta twice the chord's slope. */
static int candidate(const snake_env_t *e, uint16_t i, float side, snake_vec2_t L, snake_vec2_t f,
                     place_t *pl, int *blocked)
{
    const snake_env_obst_t *o = &e->map[i];
    const snake_vec2_t n = vleft(f), rel = vsub(o->c, L);
    const float clear = o->r + e->cfg.r_link - e->cfg.press;
    const float a = vdot(rel, f), h = vdot(rel, n);
    float ma, mh, beta = 0.0f, dir;
    int it;
    if (e->cfg.at_flank) {
        /* |ma - a| and |side mh - side h| stay within |clear| (below): out
         * of the windows by more than that, no need for the iteration */
        const float ac = fabsf(clear) + 1e-4f;
        if (2.0f * (a + ac) < e->cfg.adv_min || 2.0f * (a - ac) > e->cfg.adv_max ||
            2.0f * (side * h + ac) < e->cfg.lat_min || 2.0f * (side * h - ac) > e->cfg.lat_max) {
            return 0;
        }
        ma = a;
        mh = h - side * clear;
        for (it = 0; it < 2; ++it) {
            beta = clampf(atan2f(2.0f * mh, ma), -ENV_MAX_BETA, ENV_MAX_BETA);
            ma = a + side * clear * sinf(beta);
            mh = h - side * clear * cosf(beta);
        }
        dir = side;
    } else {
        ma = 0.5f * a;
        mh = 0.5f * (h - side * clear);
        dir = -side;
    }
    /* windows on the apex step (2 ma, 2 mh), as for the gait's own */
    if (2.0f * ma < -e->cfg.behind || 2.0f * ma > e->cfg.adv_max) return 0;
    if (2.0f * ma < e->cfg.adv_min) return 0;
    if (2.0f * dir * mh < e->cfg.lat_min || 2.0f * dir * mh > e->cfg.lat_max) return 0;
    beta = clampf(atan2f(2.0f * mh, ma), -ENV_MAX_BETA, ENV_MAX_BETA);
    pl->M = v2(L.x + ma * f.x + mh * n.x, L.y + ma * f.y + mh * n.y);
    pl->P = v2(L.x + 2.0f * (ma * f.x + mh * n.x), L.y + 2.0f * (ma * f.y + mh * n.y));
    if (!path_clear(e, L, pl->M, pl->P, (int16_t)i)) {
        *blocked = 1;
        return 0;
    }
    pl->beta = beta;
    pl->key = ma;
    pl->dir = dir;
    pl->obst = (int16_t)i;
    return 1;
}

/* Nearest qualifying obstacle whose crossing turns the other way from the
 * last; *blocked counts refusals. */
static int choose(const snake_env_t *e, snake_vec2_t L, float psi, place_t *best, uint32_t *blocked)
{
    const snake_vec2_t f = vdir(psi);
    int found = 0;
    uint16_t i;
    int sd;
    for (i = 0; i < e->n_map; ++i) {
        for (sd = -1; sd <= 1; sd += 2) {
            place_t pl;
            int bl = 0;
            const float dir = e->cfg.at_flank ? (float)sd : (float)-sd;
            if (e->last_side != 0 && (float)e->last_side == dir) continue; /* alternate */
            if (candidate(e, i, (float)sd, L, f, &pl, &bl) && (!found || pl.key < best->key)) {
                found = 1;
                *best = pl;
            }
            *blocked += (uint32_t)bl;
        }
    }
    return found;
}

/* psi of the next SCP, as the directional controller (18) will make it. */
static float next_psi(const snake_env_t *e, float last_psi, float theta_bar, float theta_ref)
{
    float err = theta_ref - theta_bar, psi;
    err = atan2f(sinf(err), cosf(err));
    psi = e->mg.cfg.dir_mode == SNAKE_DIR_RELATIVE ? last_psi + e->mg.cfg.k_theta * err
                                                   : e->mg.cfg.k_theta * err;
    return atan2f(sinf(psi), cosf(psi));
}

snake_status_t snake_env_choose(const snake_env_t *e, const snake_scp_t *last, float psi,
                                snake_vec2_t *apex, int16_t *obst)
{
    place_t pl;
    uint32_t bl = 0u;
    if (e == NULL || last == NULL || apex == NULL || obst == NULL) return SNAKE_E_NULL;
    if (!env_finite(psi) || snake_scp_check(last) != SNAKE_OK) return SNAKE_E_NONFINITE;
    if (!choose(e, last->p, psi, &pl, &bl)) return SNAKE_E_NOT_FOUND;
    *apex = pl.P;
    *obst = pl.obst;
    return SNAKE_OK;
}

/* Writes gait entry k as the SCP at stored point P with curve angle alpha,
 * relative to the last SCP (its frame gives dx, dy). */
static void write_entry(snake_env_t *e, uint16_t k, const snake_scp_t *last, snake_vec2_t P,
                        float alpha)
{
    const snake_vec2_t f = vdir(last->psi), n = vleft(f), rel = vsub(P, last->p);
    e->mg.gait.dx[k] = vdot(rel, f);
    e->mg.gait.dy[k] = vdot(rel, n);
    e->mg.gait.alpha[k] = alpha;
}

/* Gait entry k := base entry kb (lateral step scaled while searching). */
static void copy_base(snake_env_t *e, uint16_t k, uint8_t kb)
{
    const float g = e->quiet_ticks >= e->cfg.search_ticks ? e->cfg.search_gain : 1.0f;
    kb = (uint8_t)(kb % 4u);
    e->mg.gait.dx[k] = g * e->base.dx[kb];
    e->mg.gait.dy[k] = g * e->base.dy[kb];
    e->mg.gait.alpha[k] = e->base.alpha[kb];
}

/* Sets the gait entry due next from the map (envmap.h). */
static void plan(snake_env_t *e, float theta_bar, float theta_ref, float *dir)
{
    const uint16_t k = e->mg.gait_next;
    snake_scp_t last;
    float psi;
    e->mg.gait = e->base;
    if (snake_curve_last(&e->mg.curve, &last) != SNAKE_OK) return;
    psi = next_psi(e, last.psi, theta_bar, theta_ref);
    if ((k & 1u) == 0u) { /* crossing: pick the next obstacle */
        place_t pl;
        e->have_target = 0u;
        e->target_obst = -1;
        const int searching = e->cfg.search_gain > 1.0f && e->quiet_ticks >= e->cfg.search_ticks;
        if (searching || !choose(e, last.p, psi, &pl, &e->refused_gaps)) {
            /* fall back to the gait's crossing that keeps the sides alternating */
            e->fb_k = (uint8_t)(e->last_side < 0 ? 0u : (e->last_side > 0 ? 2u : k));
            copy_base(e, k, e->fb_k);
            return;
        }
        write_entry(e, k, &last, pl.M, pl.beta);
        e->target = pl.P;
        e->target_obst = pl.obst;
        *dir = pl.dir;
    } else if (e->have_target) { /* apex, tangent along the frame */
        write_entry(e, k, &last, e->target, 0.0f);
    } else {
        copy_base(e, k, (uint8_t)(e->fb_k + 1u));
    }
}

/* What a tick changes before snake_mg_step (the bookkeeping and plan()),
 * kept so that a tick it refuses changes nothing (envmap.h). */
typedef struct {
    snake_vec2_t target;
    uint32_t quiet_ticks, ticks, refused_gaps, refused_plans;
    float force_tick, force_lp;
    uint16_t support, support_last;
    int16_t target_obst;
    uint8_t have_target, fb_k;
} tick_state_t;

static void tick_save(const snake_env_t *e, tick_state_t *t)
{
    t->target = e->target;
    t->quiet_ticks = e->quiet_ticks;
    t->ticks = e->ticks;
    t->refused_gaps = e->refused_gaps;
    t->refused_plans = e->refused_plans;
    t->force_tick = e->force_tick;
    t->force_lp = e->force_lp;
    t->support = e->support;
    t->support_last = e->support_last;
    t->target_obst = e->target_obst;
    t->have_target = e->have_target;
    t->fb_k = e->fb_k;
}

static void tick_restore(snake_env_t *e, const tick_state_t *t)
{
    e->target = t->target;
    e->quiet_ticks = t->quiet_ticks;
    e->ticks = t->ticks;
    e->refused_gaps = t->refused_gaps;
    e->refused_plans = t->refused_plans;
    e->force_tick = t->force_tick;
    e->force_lp = t->force_lp;
    e->support = t->support;
    e->support_last = t->support_last;
    e->target_obst = t->target_obst;
    e->have_target = t->have_target;
    e->fb_k = t->fb_k;
}

snake_status_t snake_env_step(snake_env_t *e, float dt, float theta_bar, float theta_ref,
                              float *phi_ref, uint16_t n_joints)
{
    const uint16_t k = e != NULL ? e->mg.gait_next : 0u;
    const uint32_t before = e != NULL ? e->mg.scps_appended : 0u;
    float side = 0.0f;
    tick_state_t saved;
    snake_status_t st;
    if (e == NULL || phi_ref == NULL) return SNAKE_E_NULL;
    if (!env_finite(dt) || !env_finite(theta_ref - theta_bar)) return SNAKE_E_NONFINITE;
    /* snake_mg_step's own range checks, before the tick's bookkeeping: a
     * refused call changes nothing (the contacts still count next tick) */
    if (!(dt > 0.0f) || n_joints + 1u != e->mg.cfg.n_links) return SNAKE_E_RANGE;
    sync_origin(e);
    tick_save(e, &saved);
    e->support_last = e->support;
    if (e->support > 0u)
        e->quiet_ticks = 0u;
    else if (e->quiet_ticks < 0xFFFFFFFFu)
        e->quiet_ticks++;
    e->support = 0u;
    /* the weight first: (force - lp) dt overflows for a force near FLT_MAX */
    e->force_lp += (e->force_tick - e->force_lp) * (dt / (e->cfg.escape_tau + dt));
    e->force_tick = 0.0f;
    if (e->ticks < 0xFFFFFFFFu) e->ticks++;
    plan(e, theta_bar, theta_ref, &side);
    st = snake_mg_step(&e->mg, dt, theta_bar, theta_ref, phi_ref, n_joints);
    if (st == SNAKE_E_SINGULAR && e->target_obst >= 0) {
        /* the placed SCP makes a segment the curve refuses: drop the plan and
         * take the gait's entry this tick (snake_mg_step changed nothing) */
        e->refused_plans++;
        e->target_obst = -1;
        e->have_target = 0u;
        side = 0.0f;
        e->mg.gait = e->base;
        if ((k & 1u) == 0u) {
            e->fb_k = (uint8_t)(e->last_side < 0 ? 0u : (e->last_side > 0 ? 2u : k));
        } else { /* the apex after the planned crossing: that of the gait's crossing turning the
                    same way */
            e->fb_k = (uint8_t)(e->last_side > 0 ? 0u : 2u);
        }
        copy_base(e, k, (k & 1u) == 0u ? e->fb_k : (uint8_t)(e->fb_k + 1u));
        st = snake_mg_step(&e->mg, dt, theta_bar, theta_ref, phi_ref, n_joints);
    }
    e->mg.gait = e->base;
    if (st != SNAKE_OK) { /* snake_mg_step changed nothing: undo the tick's bookkeeping */
        tick_restore(e, &saved);
        return st;
    }
    if (e->cfg.fb_gain != 0.0f && n_joints < SNAKE_MAX_LINKS)
        apply_feedback(e, dt, phi_ref, n_joints);
    if (e->cfg.escape_amp > 0.0f && n_joints < SNAKE_MAX_LINKS)
        apply_escape(e, dt, theta_bar, theta_ref, phi_ref, n_joints);
    if (e->mg.scps_appended > before) {
        if ((k & 1u) == 0u) { /* the crossing went in: commit its target */
            e->have_target = (uint8_t)(e->target_obst >= 0 && side != 0.0f);
            if (e->have_target) e->last_side = (int8_t)side;
        } else {
            if (e->have_target)
                e->placed++;
            else {
                e->fallbacks++;
                /* the gait's crossing 0 turns left, 2 right */
                e->last_side = (int8_t)((e->fb_k % 4u) == 0u ? 1 : -1);
            }
            e->have_target = 0u;
        }
    } else if ((k & 1u) == 0u) {
        e->have_target = 0u; /* chosen afresh next tick */
    }
    sync_origin(e);
    return SNAKE_OK;
}
