/* SPDX-License-Identifier: MIT
 * envmap.c - the environment-adaptive motion generator (envmap.h section 5):
 * configuration defaults and checks, init, and the tick that runs the other
 * jobs (env_map.c, env_scan.c, env_place.c, env_react.c) in named phases.
 */
#include "env_internal.h"

#include <stddef.h>

FW_COLD snake_status_t snake_env_config_default(snake_env_config_t *cfg, float link_length)
{
    if (cfg == NULL) return SNAKE_E_NULL;
    if (!fw_finite(link_length)) return SNAKE_E_NONFINITE;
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
    cfg->escape_omega = 1.22173047f;  /* 70 deg/s: the float nearest 70 pi / 180 rad/s */
    cfg->escape_delta = -0.69813168f; /* -40 deg, the same (70.0f * SNAKE_PI / 180.0f: 1 ulp off) */
    cfg->escape_k = 0.5f;
    cfg->escape_max_off = 30.0f * SNAKE_PI / 180.0f;
    cfg->escape_blend = 0.5f;
    cfg->escape_force = 0.0f;
    cfg->escape_tau = 3.0f;
    return SNAKE_OK;
}

static FW_COLD snake_status_t check_escape(const snake_env_config_t *c)
{
    if (!fw_finite(c->escape_amp) || !fw_finite(c->escape_omega) || !fw_finite(c->escape_delta) ||
        !fw_finite(c->escape_k) || !fw_finite(c->escape_max_off) || !fw_finite(c->escape_blend) ||
        !fw_finite(c->escape_force) || !fw_finite(c->escape_tau)) {
        return SNAKE_E_NONFINITE;
    }
    if (c->escape_amp < 0.0f || c->escape_amp > 0.5f * SNAKE_PI) return SNAKE_E_RANGE;
    if (!(c->escape_omega > 0.0f) || c->escape_omega > 20.0f) return SNAKE_E_RANGE;
    if (c->escape_delta < -SNAKE_PI || !(c->escape_delta < 0.0f)) return SNAKE_E_RANGE;
    if (c->escape_k < 0.0f || c->escape_k > 10.0f) return SNAKE_E_RANGE;
    if (c->escape_max_off < 0.0f || c->escape_max_off > 0.5f * SNAKE_PI) return SNAKE_E_RANGE;
    if (!(c->escape_blend > 0.0f) || c->escape_blend > 10.0f) return SNAKE_E_RANGE;
    if (c->escape_force < 0.0f || c->escape_force > 1.0e4f) return SNAKE_E_RANGE;
    if (!(c->escape_tau > 0.0f) || c->escape_tau > 100.0f) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

static FW_COLD snake_status_t check_cfg(const snake_env_config_t *c)
{
    snake_status_t st;
    if (!fw_finite(c->r_link) || !fw_finite(c->r_assumed) || !fw_finite(c->press) ||
        !fw_finite(c->adv_min) || !fw_finite(c->adv_max) || !fw_finite(c->lat_min) ||
        !fw_finite(c->lat_max) || !fw_finite(c->merge_dist) || !fw_finite(c->lead_max)) {
        return SNAKE_E_NONFINITE;
    }
    if (c->r_link < 0.0f || c->r_link > 1.0f || c->r_assumed < 0.0f || c->r_assumed > 1.0f) {
        return SNAKE_E_RANGE;
    }
    if (c->press < 0.0f || c->press > 0.1f || !(c->merge_dist > 0.0f)) return SNAKE_E_RANGE;
    if (c->lead_max < 0.0f || c->lead_max > 1.0e6f) return SNAKE_E_RANGE;
    if (!fw_finite(c->behind) || c->behind < 0.0f || c->behind > 100.0f) return SNAKE_E_RANGE;
    if (!fw_finite(c->slack) || c->slack < 0.0f || c->slack > 0.1f) return SNAKE_E_RANGE;
    if (!fw_finite(c->fb_gain) || !fw_finite(c->fb_force) || !fw_finite(c->fb_tau)) {
        return SNAKE_E_NONFINITE;
    }
    if (c->fb_tau < 0.0f || c->fb_tau > 10.0f) return SNAKE_E_RANGE;
    if (c->fb_gain < -1.0f || c->fb_gain > 1.0f) return SNAKE_E_RANGE;
    if (!(c->fb_force > 0.0f) || c->fb_force > 1.0e4f) return SNAKE_E_RANGE;
    if (!fw_finite(c->search_gain)) return SNAKE_E_NONFINITE;
    if (c->search_gain < 1.0f || c->search_gain > 4.0f) return SNAKE_E_RANGE;
    st = check_escape(c);
    if (st != SNAKE_OK) return st;
    if (!(c->adv_min > 0.0f) || !(c->adv_max > c->adv_min) || c->adv_max > 1000.0f)
        return SNAKE_E_RANGE;
    if (c->lat_min < 0.0f || !(c->lat_max > c->lat_min) || c->lat_max > 1000.0f)
        return SNAKE_E_RANGE;
    return SNAKE_OK;
}

FW_COLD snake_status_t snake_env_init(snake_env_t *e, const snake_mg_config_t *mg_cfg,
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
    e->base = *gait;
    e->cfg = *cfg;
    e->map.n = 0u;
    e->map.origin = e->mg.curve.origin;
    e->map.dir_psi = 0.0f;
    e->map.dir = fw_v2(1.0f, 0.0f); /* fw_dir(0) */
    e->scan.n = 0u;
    e->scan.active = 0u;
    e->scan.f = fw_v2(1.0f, 0.0f);
    e->scan.lead = 0.0f;
    e->scan.shift_total = 0.0f;
    e->place.last_side = 0;
    e->place.have_target = 0u;
    e->place.target = fw_v2(0.0f, 0.0f);
    e->place.target_obst = -1;
    e->place.fb_k = 0u;
    e->place.placed = 0u;
    e->place.fallbacks = 0u;
    e->place.refused_gaps = 0u;
    e->place.refused_plans = 0u;
    for (i = 0; i < SNAKE_MAX_LINKS; ++i) {
        e->react.fb[i] = 0.0f;
        e->react.fb_lp[i] = 0.0f;
        e->react.escape_ref[i] = 0.0f;
    }
    e->react.escape = esc;
    e->react.escape_w = 0.0f;
    e->react.escape_t = 0.0f;
    e->tick.support = 0u;
    e->tick.support_last = 0u;
    e->tick.quiet_ticks = 0u;
    e->tick.force_tick = 0.0f;
    e->tick.force_lp = 0.0f;
    e->tick.ticks = 0u;
    e->body.on = 0u; /* section 6: off until snake_env_body_init */
    e->body.n_ct = 0u;
    e->body.hold = 0.0f;
    return SNAKE_OK;
}

/* (env_internal.h) */
snake_status_t env_state_check(const snake_env_t *e)
{
    if (e->map.n > SNAKE_ENV_MAP_CAPACITY || e->scan.n > SNAKE_ENV_SCAN_CAPACITY ||
        e->base.n != 4u || e->mg.gait_next >= e->base.n || e->body.n_ct > SNAKE_POSE_MAX_CONTACTS) {
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

/* Phase 2 of the tick: the contacts reported since the last one. */
static void tick_count(snake_env_t *e, float dt)
{
    snake_env_tick_t *t = &e->tick;
    t->support_last = t->support;
    if (t->support > 0u)
        t->quiet_ticks = 0u;
    else if (t->quiet_ticks < 0xFFFFFFFFu)
        t->quiet_ticks++;
    t->support = 0u;
    /* the weight first: (force - lp) dt overflows for a force near FLT_MAX */
    t->force_lp += (t->force_tick - t->force_lp) * (dt / (e->cfg.escape_tau + dt));
    t->force_tick = 0.0f;
    if (t->ticks < 0xFFFFFFFFu) t->ticks++;
}

/* Phase 3 of the tick: snake_mg_step on the planned gait entry k; a plan
 * the curve refuses as singular gives way to the base gait's entry in the
 * same tick (snake_mg_step changed nothing), *dir := 0. The gait is the
 * base gait again after it. */
static snake_status_t tick_step(snake_env_t *e, uint16_t k, float dt, float theta_bar,
                                float theta_ref, float *phi_ref, uint16_t n_joints, float *dir)
{
    snake_status_t st;
    env_place_plan(e, dt, theta_bar, theta_ref, dir);
    st = snake_mg_step(&e->mg, dt, theta_bar, theta_ref, phi_ref, n_joints);
    /* a plan: a chosen crossing, or the apex of one (whose entry may since have been
     * evicted, and which the real body's registration moves with the map) */
    if (st == SNAKE_E_SINGULAR &&
        (e->place.target_obst >= 0 || ((k & 1u) != 0u && e->place.have_target))) {
        env_place_refused(e, k);
        *dir = 0.0f;
        st = snake_mg_step(&e->mg, dt, theta_bar, theta_ref, phi_ref, n_joints);
    }
    env_place_unplan(e, k);
    return st;
}

snake_status_t snake_env_step(snake_env_t *e, float dt, float theta_bar, float theta_ref,
                              const snake_env_meas_t *meas, float *phi_ref, uint16_t n_joints)
{
    snake_pose_input_t in;
    snake_env_place_t saved_place;
    snake_env_tick_t saved_tick;
    snake_vec2_t saved_dir;
    float dir = 0.0f, saved_psi;
    uint32_t before;
    uint8_t saved_flip;
    uint16_t k;
    snake_status_t st;

    /* snake_mg_step's own checks, before anything changes: a refused call
     * changes nothing (the contacts still count next tick) */
    if (e == NULL || phi_ref == NULL) return SNAKE_E_NULL;
    if (!fw_finite(dt) || !fw_finite(theta_ref - theta_bar)) return SNAKE_E_NONFINITE;
    if (!(dt > 0.0f) || n_joints + 1u != e->mg.cfg.n_links) return SNAKE_E_RANGE;
    if (env_state_check(e) != SNAKE_OK) return SNAKE_E_RANGE; /* corrupted: nothing indexed */
    st = env_body_check(e, meas, dt, &in);                    /* the pose's inputs (section 6) */
    if (st != SNAKE_OK) return st;
    theta_bar = env_body_heading(e, theta_bar); /* section 6: the estimated travel direction */

    /* 1. Follow a recentred curve; keep what the tick may have to undo. */
    env_map_sync(e);
    saved_place = e->place;
    saved_tick = e->tick;
    saved_dir = e->map.dir; /* the frame's cache (env_map_dir), written by the plan */
    saved_psi = e->map.dir_psi;
    saved_flip = e->body.flip;
    k = e->mg.gait_next;
    before = e->mg.scps_appended;

    /* 2. Fold in the contacts since the last tick; a jam's side flip at a crossing. */
    tick_count(e, dt);
    if (e->body.on && e->body.flip && (k & 1u) == 0u) {
        e->place.last_side = (int8_t)-e->place.last_side;
        e->body.flip = 0u;
    }

    /* 3. Plan the gait entry due next and step the generator; a refused
     * step undoes phases 2 and 3 (snake_mg_step changed nothing). */
    st = tick_step(e, k, dt, theta_bar, theta_ref, phi_ref, n_joints, &dir);
    if (st != SNAKE_OK) {
        e->place = saved_place;
        e->tick = saved_tick;
        e->map.dir = saved_dir;
        e->map.dir_psi = saved_psi;
        e->body.flip = saved_flip;
        return st;
    }

    /* 4. The contacts' reaction on the references. */
    if (e->cfg.fb_gain != 0.0f && n_joints < SNAKE_MAX_LINKS)
        env_react_feedback(e, dt, phi_ref, n_joints);
    if (e->cfg.escape_amp > 0.0f && n_joints < SNAKE_MAX_LINKS)
        env_react_escape(e, dt, theta_bar, theta_ref, phi_ref, n_joints);

    /* 5. Commit the plan of an appended SCP; follow a recentring of the step. */
    env_place_commit(e, k, dir, e->mg.scps_appended > before);
    env_map_sync(e);

    /* 6. The real body: pose, registration, contacts, jams (env_body.c). */
    if (e->body.on) env_body_tick(e, &in, theta_ref);
    return SNAKE_OK;
}
