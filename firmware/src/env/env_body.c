/* SPDX-License-Identifier: MIT
 * env_body.c - the real body in the environment-adaptive generator
 * (envmap.h section 6): the pose estimate of the tick, the registration of
 * the map (frame E of the estimate) onto the curve (frame V), the contacts
 * and range readings through the estimated body, the jams.
 */
#include "env_internal.h"

#include <stddef.h>

FW_COLD snake_status_t snake_env_body_config_default(snake_env_body_config_t *c, uint16_t n_links,
                                                     float link_length)
{
    snake_pose_config_t pc;
    snake_status_t st;
    if (c == NULL) return SNAKE_E_NULL;
    st = snake_pose_config_default(&pc, n_links, 0.5f * link_length);
    if (st != SNAKE_OK) return st;
    c->pose = pc;
    c->tau = 0.0f;
    c->jam_window = 0.0f;
    c->jam_dist = 0.05f;
    c->jam_force = 5.0f;
    c->jam_back = 0.1f;
    c->jam_hold = 2.0f;
    c->jam_rate =
        0.6f; /* 6 mm a 10-ms tick: the reference steps of the gait's own (make test-ref-step) */
    c->go_speed = 0.0f;
    c->go_tau = 1.0f;
    c->heading_tau = 0.0f;
    c->heading_speed = 0.02f;
    return SNAKE_OK;
}

static FW_COLD snake_status_t body_cfg_check(const snake_env_t *e, const snake_env_body_config_t *c)
{
    const float l2 = 2.0f * c->pose.half_length, ll = e->mg.cfg.link_length;
    if (!fw_finite(c->tau) || !fw_finite(c->jam_window) || !fw_finite(c->jam_dist) ||
        !fw_finite(c->jam_force) || !fw_finite(c->jam_back) || !fw_finite(c->jam_hold) ||
        !fw_finite(c->jam_rate) || !fw_finite(c->pose.half_length) || !fw_finite(c->heading_tau) ||
        !fw_finite(c->heading_speed) || !fw_finite(c->go_speed) || !fw_finite(c->go_tau)) {
        return SNAKE_E_NONFINITE;
    }
    if (c->tau < 0.0f || c->tau > 100.0f || c->jam_window < 0.0f || c->jam_window > 1.0e4f)
        return SNAKE_E_RANGE;
    if (!(c->jam_dist > 0.0f) || c->jam_dist > 100.0f || c->jam_force < 0.0f ||
        c->jam_force > 1.0e5f || c->jam_back < 0.0f || c->jam_back > 10.0f || c->jam_hold < 0.0f ||
        c->jam_hold > 1.0e4f || c->jam_rate < 0.0f || c->jam_rate > 100.0f) {
        return SNAKE_E_RANGE;
    }
    if (c->heading_tau < 0.0f || c->heading_tau > 100.0f || c->heading_speed < 0.0f ||
        c->heading_speed > 10.0f || c->go_speed < 0.0f || c->go_speed > 10.0f ||
        !(c->go_tau > 0.0f) || c->go_tau > 100.0f)
        return SNAKE_E_RANGE;
    if (c->pose.n_links != e->mg.cfg.n_links || fabsf(l2 - ll) > 1.0e-3f * ll) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

FW_COLD snake_status_t snake_env_body_init(snake_env_t *e, const snake_env_body_config_t *c,
                                           float px, float py)
{
    snake_env_body_t *b;
    snake_status_t st;
    if (e == NULL || c == NULL) return SNAKE_E_NULL;
    if (!fw_finite(px) || !fw_finite(py)) return SNAKE_E_NONFINITE;
    if (env_state_check(e) != SNAKE_OK) return SNAKE_E_RANGE;
    st = body_cfg_check(e, c);
    if (st != SNAKE_OK) return st;
    b = &e->body;
    st = snake_pose_init(&b->pose, &c->pose, px, py); /* checks first, all or nothing */
    if (st != SNAKE_OK) return st;
    b->cfg = *c;
    b->on = 1u;
    b->n_ct = 0u;
    b->rc = 1.0f;
    b->rs = 0.0f;
    b->t = fw_v2(0.0f, 0.0f);
    b->pose_refused = 0u;
    b->anchor = fw_v2(px, py);
    b->still = b->jam_age = b->hold = b->back = b->go = 0.0f;
    b->jammed = b->flip = 0u;
    b->jams = b->retries = b->resolved = 0u;
    b->resolve_s = 0.0f;
    b->w = fw_v2(0.0f, 0.0f);
    return SNAKE_OK;
}

/* (env_internal.h) */
void env_body_record(snake_env_t *e, uint16_t link, float s, float side, float force)
{
    snake_env_body_t *b = &e->body;
    const float l = b->pose.cfg.half_length;
    snake_pose_contact_t *k;
    if (b->n_ct >= SNAKE_POSE_MAX_CONTACTS) return;
    k = &b->ct[b->n_ct++];
    k->link = link;
    k->s = env_clamp(s, -l, l);
    k->side = side;
    k->force = env_clamp(force, 0.0f, 1.0e5f);
}

/* T(q) - origin: a point of E in the curve's stored coordinates. */
static snake_vec2_t to_stored(const snake_env_t *e, snake_vec2_t q)
{
    const snake_env_body_t *b = &e->body;
    return fw_v2(b->rc * q.x - b->rs * q.y + b->t.x - e->map.origin.x,
                 b->rs * q.x + b->rc * q.y + b->t.y - e->map.origin.y);
}

snake_vec2_t env_body_point(const snake_env_t *e, float x, float y)
{
    if (!e->body.on) return fw_sub(fw_v2(x, y), e->map.origin);
    return to_stored(e, fw_v2(x, y));
}

void env_body_head(const snake_env_t *e, snake_vec2_t *h, snake_vec2_t *f)
{
    const snake_env_body_t *b = &e->body;
    const snake_vsnake_t *vs = &e->mg.vs;
    const uint16_t j = (uint16_t)(vs->n_links - 1u);
    snake_vec2_t d;
    if (!b->on || b->pose.updates == 0u) {
        *h = vs->point[vs->n_links];
        *f = fw_dir(vs->theta[j]);
        return;
    }
    d = fw_v2(b->pose.work.c[j], b->pose.work.s[j]); /* cos, sin of the last update's theta */
    *h = to_stored(e, fw_v2(b->pose.x[j] + b->pose.cfg.half_length * d.x,
                            b->pose.y[j] + b->pose.cfg.half_length * d.y));
    *f = fw_v2(b->rc * d.x - b->rs * d.y, b->rs * d.x + b->rc * d.y);
}

snake_status_t env_body_check(const snake_env_t *e, const snake_env_meas_t *m, float dt,
                              snake_pose_input_t *in)
{
    const snake_env_body_t *b = &e->body;
    if (!b->on) return SNAKE_OK;
    if (m == NULL) return SNAKE_E_NULL;
    if (b->n_ct > SNAKE_POSE_MAX_CONTACTS) return SNAKE_E_RANGE; /* corrupted */
    in->phi = m->phi;
    in->dphi = m->dphi;
    in->n_joints = m->n_joints;
    in->yaw = m->yaw;
    in->yaw_rate = m->yaw_rate;
    in->dt = dt;
    in->contacts = b->ct;
    in->n_contacts = b->n_ct;
    return snake_pose_check(&b->pose, in);
}

/* The Procrustes fit of the estimated link centres onto the virtual
 * snake's (envmap.h section 6) into *c, *s, *t; 0 without a virtual snake
 * or for a degenerate fit. */
static int fit(const snake_env_t *e, float *c, float *s, snake_vec2_t *t)
{
    const snake_vsnake_t *vs = &e->mg.vs;
    const snake_pose_t *p = &e->body.pose;
    const snake_vec2_t o = e->mg.curve.origin;
    const uint16_t n = p->cfg.n_links;
    float qx = 0.0f, qy = 0.0f, vx = 0.0f, vy = 0.0f, sd = 0.0f, sx = 0.0f, h;
    uint16_t i;
    if (vs->n_links != n) return 0;
    for (i = 0; i < n; ++i) {
        qx += p->x[i];
        qy += p->y[i];
        vx += 0.5f * (vs->point[i].x + vs->point[i + 1u].x);
        vy += 0.5f * (vs->point[i].y + vs->point[i + 1u].y);
    }
    qx /= (float)n;
    qy /= (float)n;
    vx /= (float)n;
    vy /= (float)n;
    for (i = 0; i < n; ++i) {
        const float ax = p->x[i] - qx, ay = p->y[i] - qy;
        const float bx = 0.5f * (vs->point[i].x + vs->point[i + 1u].x) - vx;
        const float by = 0.5f * (vs->point[i].y + vs->point[i + 1u].y) - vy;
        sd += ax * bx + ay * by;
        sx += ax * by - ay * bx;
    }
    h = sqrtf(sd * sd + sx * sx);
    if (!(h > 1.0e-9f) || !fw_finite(h)) return 0;
    *c = sd / h;
    *s = sx / h;
    vx += o.x;
    vy += o.y;
    *t = fw_v2(vx - (*c * qx - *s * qy), vy - (*s * qx + *c * qy));
    return 1;
}

/* Moves p (stored coordinates) by D = T' T^-1: p' = R_d p + u. */
static snake_vec2_t move_by(snake_vec2_t p, float cd, float sd, snake_vec2_t u)
{
    return fw_v2(cd * p.x - sd * p.y + u.x, sd * p.x + cd * p.y + u.y);
}

/* The registration: T low-passed towards the fit, and the map and a scan
 * in progress moved with it (not the placement's target: the apex due
 * stays where its crossing, already in the curve, was placed for it). */
static void body_register(snake_env_t *e, float dt)
{
    snake_env_body_t *b = &e->body;
    const snake_vec2_t o = e->mg.curve.origin;
    float c, s, h, cd, sd, a;
    snake_vec2_t t, u;
    uint16_t i;
    if (!fit(e, &c, &s, &t)) return;
    a = b->pose.updates <= 1u ? 1.0f : dt / (b->cfg.tau + dt);
    c = b->rc + a * (c - b->rc);
    s = b->rs + a * (s - b->rs);
    h = sqrtf(c * c + s * s);
    if (!(h > 1.0e-6f)) return;
    c /= h;
    s /= h;
    t = fw_v2(b->t.x + a * (t.x - b->t.x), b->t.y + a * (t.y - b->t.y));
    cd = c * b->rc + s * b->rs; /* R_d = R' R^T */
    sd = s * b->rc - c * b->rs;
    /* stored: p' = R_d (p + o) + t' - R_d t - o */
    u = fw_v2(cd * (o.x - b->t.x) - sd * (o.y - b->t.y) + t.x - o.x,
              sd * (o.x - b->t.x) + cd * (o.y - b->t.y) + t.y - o.y);
    for (i = 0; i < e->map.n; ++i) {
        const snake_vec2_t m = move_by(e->map.obst[i].c, cd, sd, u);
        if (fw_finite(m.x) && fw_finite(m.y)) e->map.obst[i].c = m; /* else left where it was */
    }
    for (i = 0; i < e->scan.n; ++i) {
        const snake_vec2_t m = move_by(e->scan.obs[i].c, cd, sd, u);
        if (fw_finite(m.x) && fw_finite(m.y)) e->scan.obs[i].c = m;
    }
    if (e->scan.active && e->scan.n > 0u)
        e->scan.f = fw_v2(cd * e->scan.f.x - sd * e->scan.f.y, sd * e->scan.f.x + cd * e->scan.f.y);
    b->rc = c;
    b->rs = s;
    b->t = t;
}

/* The tick's contacts into the map through the estimated links (one run of
 * inserts; its own frame: env_evict_t's keys). */
static FW_NOINLINE void body_contacts(snake_env_t *e)
{
    snake_env_body_t *b = &e->body;
    const float d0 = e->cfg.r_link + e->cfg.r_assumed;
    env_evict_t ev; /* one run of inserts (env_internal.h) */
    uint16_t i;
    ev.valid = 0u;
    for (i = 0; i < b->n_ct; ++i) {
        const snake_pose_contact_t *k = &b->ct[i];
        const uint16_t j = (uint16_t)(k->link - 1u);
        const float c = b->pose.work.c[j], s = b->pose.work.s[j], d = k->side * d0;
        const snake_vec2_t q =
            fw_v2(b->pose.x[j] + k->s * c - d * s, b->pose.y[j] + k->s * s + d * c);
        const snake_vec2_t m = to_stored(e, q);
        if (fw_finite(m.x) && fw_finite(m.y)) env_map_insert_run(e, m, e->cfg.r_assumed, 1u, &ev);
    }
}

/* A jam's reaction (envmap.h section 6). */
static void body_unjam(snake_env_t *e)
{
    snake_env_body_t *b = &e->body;
    b->flip = 1u;
    b->back = b->cfg.jam_back;
    b->hold = b->cfg.jam_hold;
}

/* The back-off still due: jam_rate dt of it this tick (all of it at rate 0). */
static void body_back(snake_env_t *e, float dt)
{
    snake_env_body_t *b = &e->body;
    float d;
    if (!(b->back > 0.0f)) return;
    d = b->cfg.jam_rate > 0.0f && b->cfg.jam_rate * dt < b->back ? b->cfg.jam_rate * dt : b->back;
    b->back -= d;
    (void)env_scan_move_head(e, d);
}

/* Jam detection and resolution, counted. */
static void body_jams(snake_env_t *e, float dt)
{
    snake_env_body_t *b = &e->body;
    const snake_vec2_t p = fw_v2(b->pose.px, b->pose.py), d = fw_sub(p, b->anchor);
    if (!(b->cfg.jam_window > 0.0f)) return;
    b->hold = b->hold > dt ? b->hold - dt : 0.0f;
    body_back(e, dt);
    if (b->jammed) b->jam_age += dt;
    if (fw_dot(d, d) >= b->cfg.jam_dist * b->cfg.jam_dist) {
        b->anchor = p;
        b->still = 0.0f;
        if (b->jammed) {
            b->resolved++;
            b->resolve_s += b->jam_age;
            b->jammed = 0u;
        }
        return;
    }
    b->still += dt;
    if (b->still < b->cfg.jam_window || e->tick.force_lp < b->cfg.jam_force) return;
    if (b->jammed) {
        if (b->retries < 0xFFFFFFFFu) b->retries++;
    } else {
        if (b->jams < 0xFFFFFFFFu) b->jams++;
        b->jammed = 1u;
        b->jam_age = 0.0f;
    }
    b->still = 0.0f;
    body_unjam(e);
    if (!(b->cfg.jam_rate > 0.0f)) body_back(e, dt); /* all at once, in the jam's tick */
}

float env_body_heading(const snake_env_t *e, float theta_bar)
{
    const snake_env_body_t *b = &e->body;
    if (!b->on || !(b->cfg.heading_tau > 0.0f)) return theta_bar;
    if (fw_dot(b->w, b->w) < b->cfg.heading_speed * b->cfg.heading_speed) return theta_bar;
    return atan2f(b->w.y, b->w.x);
}

void env_body_tick(snake_env_t *e, const snake_pose_input_t *in, float theta_ref)
{
    snake_env_body_t *b = &e->body;
    if (env_pose_update_checked(&b->pose, in) != SNAKE_OK) {
        if (b->pose_refused < 0xFFFFFFFFu) b->pose_refused++;
        b->n_ct = 0u;
        return;
    }
    if (b->cfg.heading_tau > 0.0f) {
        const float a = in->dt / (b->cfg.heading_tau + in->dt);
        b->w = fw_v2(b->w.x + a * (b->pose.vx - b->w.x), b->w.y + a * (b->pose.vy - b->w.y));
    }
    if (b->cfg.go_speed > 0.0f) {
        const snake_vec2_t u = fw_dir(theta_ref);
        const float v = b->pose.vx * u.x + b->pose.vy * u.y;
        b->go += (v - b->go) * (in->dt / (b->cfg.go_tau + in->dt));
    }
    body_register(e, in->dt);
    body_contacts(e);
    b->n_ct = 0u;
    body_jams(e, in->dt);
}
