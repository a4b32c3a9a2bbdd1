/* SPDX-License-Identifier: MIT
 * env_react.c - what the environment-adaptive generator does with the
 * contacts it is told of (envmap.h section 4): their place in the map, the
 * joint feedback, and the escape gait when the body has nothing to push on.
 */
#include "env_internal.h"

#include <float.h>
#include <stddef.h>

/* snake_env_contact with the force (N, checked) for the real body's list. */
static snake_status_t contact_at(snake_env_t *e, uint16_t link, float s, float side, float force)
{
    const snake_vsnake_t *vs;
    snake_vec2_t a, b, t, mid;
    float len, d;
    if (e == NULL) return SNAKE_E_NULL;
    if (!fw_finite(s) || !fw_finite(side)) return SNAKE_E_NONFINITE;
    if (env_state_check(e) != SNAKE_OK) return SNAKE_E_RANGE;
    vs = &e->mg.vs;
    if (vs->n_links == 0u) return SNAKE_E_EMPTY;
    if (link < 1u || link > vs->n_links || (side != 1.0f && side != -1.0f)) return SNAKE_E_RANGE;
    if (fabsf(s) > 0.5f * e->mg.cfg.link_length * 1.001f) return SNAKE_E_RANGE;
    a = vs->point[link - 1u];
    b = vs->point[link];
    t = fw_sub(b, a);
    len = fw_norm(t);
    if (!(len > 0.0f)) return SNAKE_E_EMPTY;
    if (e->body.on) { /* placed at the tick, through the estimated link */
        env_body_record(e, link, s, side, force);
        if (e->tick.support < 0xFFFFu) e->tick.support++;
        return SNAKE_OK;
    }
    env_map_sync(e);
    t = fw_v2(t.x / len, t.y / len);
    mid = fw_v2(0.5f * (a.x + b.x) + s * t.x, 0.5f * (a.y + b.y) + s * t.y);
    d = side * (e->cfg.r_link + e->cfg.r_assumed);
    env_map_insert(e, fw_v2(mid.x - d * t.y, mid.y + d * t.x), e->cfg.r_assumed, 1u);
    if (e->tick.support < 0xFFFFu) e->tick.support++;
    return SNAKE_OK;
}

snake_status_t snake_env_contact(snake_env_t *e, uint16_t link, float s, float side)
{
    return contact_at(e, link, s, side, 0.0f);
}

snake_status_t snake_env_contact_force(snake_env_t *e, uint16_t link, float s, float side,
                                       float force)
{
    snake_status_t st;
    float c;
    if (e == NULL) return SNAKE_E_NULL;
    if (!fw_finite(force)) return SNAKE_E_NONFINITE;
    if (force < 0.0f) return SNAKE_E_RANGE;
    st = contact_at(e, link, s, side, force);
    if (st != SNAKE_OK) return st;
    /* saturating: forces finite one by one may overflow summed */
    e->tick.force_tick =
        force < FLT_MAX - e->tick.force_tick ? e->tick.force_tick + force : FLT_MAX;
    c = force / e->cfg.fb_force;
    e->react.fb[link - 1u] = side * (c > 1.0f ? 1.0f : c);
    return SNAKE_OK;
}

void env_react_feedback(snake_env_t *e, float dt, float *phi_ref, uint16_t n_joints)
{
    snake_env_react_t *r = &e->react;
    const float lim = e->mg.cfg.joint_limit, g = e->cfg.fb_gain;
    const float a = dt / (e->cfg.fb_tau + dt);
    uint16_t i;
    for (i = 0; i <= n_joints; ++i) {
        r->fb_lp[i] += a * (r->fb[i] - r->fb_lp[i]);
        r->fb[i] = 0.0f;
    }
    for (i = 0; i < n_joints; ++i) { /* joint i+1 (1-based) sits between links i+1 and i+2 */
        const float p = phi_ref[i] - g * (r->fb_lp[i] + r->fb_lp[i + 1u]);
        phi_ref[i] = env_clamp(p, -lim, lim);
    }
}

/* The escape's weight after this tick: towards 1 while the body has nothing
 * to push on (envmap.h), else towards 0, by dt / escape_blend. */
static void escape_weight(snake_env_t *e, float dt)
{
    const snake_env_config_t *c = &e->cfg;
    snake_env_react_t *r = &e->react;
    const int weak = c->escape_force > 0.0f && e->tick.ticks >= c->search_ticks &&
                     e->tick.force_lp < c->escape_force;
    const float want =
        (!env_going(e) && (env_quiet(e) || weak || e->body.hold > 0.0f)) ? 1.0f : 0.0f;
    const float step = dt / c->escape_blend;
    if (want > r->escape_w) r->escape_w = env_clamp(r->escape_w + step, 0.0f, 1.0f);
    if (want < r->escape_w) r->escape_w = env_clamp(r->escape_w - step, 0.0f, 1.0f);
    if (r->escape_w < 0.5f * step) r->escape_w = 0.0f; /* float residue of the steps */
    if (r->escape_w > 1.0f - 0.5f * step) r->escape_w = 1.0f;
}

void env_react_escape(snake_env_t *e, float dt, float theta_bar, float theta_ref, float *phi_ref,
                      uint16_t n_joints)
{
    const snake_env_config_t *c = &e->cfg;
    snake_env_react_t *r = &e->react;
    const float lim = e->mg.cfg.joint_limit, period = 2.0f * SNAKE_PI / c->escape_omega;
    float off;
    uint16_t i;
    escape_weight(e, dt);
    if (!(r->escape_w > 0.0f)) return;
    off = env_clamp(-c->escape_k * env_wrap(theta_ref - theta_bar), -c->escape_max_off,
                    c->escape_max_off);
    r->escape_t = fmodf(r->escape_t + dt, period);
    if (snake_serpenoid_set_offset(&r->escape, off) != SNAKE_OK ||
        snake_serpenoid_refs(&r->escape, r->escape_t, n_joints, r->escape_ref) != SNAKE_OK) {
        return; /* cannot happen for a checked configuration: the curve's references stand */
    }
    for (i = 0; i < n_joints; ++i) {
        const float p = (1.0f - r->escape_w) * phi_ref[i] + r->escape_w * r->escape_ref[i];
        phi_ref[i] = env_clamp(p, -lim, lim);
    }
}
