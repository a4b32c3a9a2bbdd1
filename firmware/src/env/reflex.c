/* SPDX-License-Identifier: MIT
 * reflex.c - the decentralized contact-reflex controller (reflex.h).
 */
#include "snake/reflex.h"

#include <math.h>
#include <stddef.h>

#define RFX_PI     3.14159265f
#define RFX_TWO_PI 6.28318531f
#define RFX_DEG    (RFX_PI / 180.0f)

static int in_range(float x, float lo, float hi)
{
    return x >= lo && x <= hi;
}

static float clampf(float x, float lim)
{
    return x > lim ? lim : (x < -lim ? -lim : x);
}

snake_status_t snake_rfx_config_default(snake_rfx_config_t *c, uint16_t n_links, float link,
                                        float dt)
{
    if (c == NULL) return SNAKE_E_NULL;
    if (!isfinite(link) || !isfinite(dt)) return SNAKE_E_NONFINITE;
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS || !in_range(link, 1e-6f, 10.0f) ||
        !in_range(dt, 1e-4f, 1.0f)) {
        return SNAKE_E_RANGE;
    }
    c->n_links = n_links;
    c->link = link;
    c->dt = dt;
    c->amp = 60.0f * RFX_DEG; /* amp and gain: tuned on training fields 21-60 (docs/reflex.md) */
    c->omega = 70.0f * RFX_DEG;
    c->v = link * c->omega / (40.0f * RFX_DEG);
    if (c->v < 0.01f) c->v = 0.01f;
    if (c->v > 10.0f) c->v = 10.0f;
    c->follow = 0.0f;
    c->gain = -0.6f;
    c->f_sat = 5.0f;
    c->tau_f = 0.1f;
    c->k_heading = 0.5f;
    c->max_offset = 30.0f * RFX_DEG;
    c->joint_limit = 90.0f * RFX_DEG;
    return SNAKE_OK;
}

static snake_status_t check_config(const snake_rfx_config_t *c)
{
    const float f[12] = {c->link, c->dt,    c->amp,   c->omega,     c->v,          c->follow,
                         c->gain, c->f_sat, c->tau_f, c->k_heading, c->max_offset, c->joint_limit};
    size_t i;
    for (i = 0; i < sizeof f / sizeof f[0]; ++i) {
        if (!isfinite(f[i])) return SNAKE_E_NONFINITE;
    }
    if (c->n_links < 2u || c->n_links > SNAKE_MAX_LINKS || !in_range(c->link, 1e-6f, 10.0f) ||
        !in_range(c->dt, 1e-4f, 1.0f) || !in_range(c->amp, 0.0f, 0.5f * RFX_PI) ||
        !in_range(c->omega, 0.0f, 100.0f) || !in_range(c->v, 0.01f, 10.0f) ||
        !in_range(c->follow, 0.0f, 1.0f) || !in_range(c->gain, -1.0f, 1.0f) ||
        !in_range(c->f_sat, 1e-3f, 1e4f) || !in_range(c->tau_f, 0.0f, 10.0f) ||
        !in_range(c->k_heading, 0.0f, 10.0f) || !in_range(c->max_offset, 0.0f, 0.5f * RFX_PI) ||
        !(c->joint_limit > 0.0f) || c->joint_limit > RFX_PI || c->amp > c->joint_limit) {
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

snake_status_t snake_rfx_init(snake_rfx_t *r, const snake_rfx_config_t *c)
{
    snake_status_t st;
    float d, e;
    uint16_t j, k;
    if (r == NULL || c == NULL) return SNAKE_E_NULL;
    st = check_config(c);
    if (st != SNAKE_OK) return st;
    d = (c->link / c->v) / c->dt; /* <= 10 / 0.01 / 1e-4 = 1e7 ticks */
    e = ceilf(d / (float)(SNAKE_RFX_RING - 2u));
    r->cfg = *c;
    r->phase = 0.0f;
    r->delay = d;
    r->every = e < 1.0f ? 1u : (uint32_t)e;
    r->since = r->every - 1u; /* the first tick samples */
    r->head = 0u;
    for (j = 0; j < SNAKE_MAX_JOINTS; ++j) {
        for (k = 0; k < SNAKE_RFX_RING; ++k) r->ring[j][k] = 0.0f;
        r->ref[j] = 0.0f;
        r->rfx[j] = 0.0f;
    }
    return SNAKE_OK;
}

/* The sensed state: finite, in range, consistent with the controller. */
static snake_status_t check_sense(const snake_rfx_t *r, const snake_rfx_sense_t *in, uint16_t nj)
{
    const uint16_t n = r->cfg.n_links;
    const float lim = 1.01f * 0.5f * r->cfg.link;
    uint16_t k;
    if (in->phi == NULL || ((in->force == NULL) != (in->side == NULL))) return SNAKE_E_NULL;
    if (nj != n - 1u) return SNAKE_E_RANGE;
    if (!isfinite(in->theta_bar) || !isfinite(in->theta_ref)) return SNAKE_E_NONFINITE;
    for (k = 0; k < nj; ++k) {
        if (!isfinite(in->phi[k])) return SNAKE_E_NONFINITE;
    }
    if (in->force == NULL) return SNAKE_OK;
    for (k = 0; k < n; ++k) {
        const float f = in->force[k], d = in->side[k], s = in->pos != NULL ? in->pos[k] : 0.0f;
        if (!isfinite(f) || !isfinite(d) || !isfinite(s)) return SNAKE_E_NONFINITE;
        if (f < 0.0f || (d != 0.0f && d != 1.0f && d != -1.0f) || fabsf(s) > lim) {
            return SNAKE_E_RANGE;
        }
    }
    return SNAKE_OK;
}

/* q_j: the reflex targets of the tick from the contacts (0 without). */
static void reflex_targets(const snake_rfx_t *r, const snake_rfx_sense_t *in, float *q)
{
    const uint16_t n = r->cfg.n_links;
    const float l = 0.5f * r->cfg.link;
    uint16_t k;
    for (k = 0; k + 1u < n; ++k) q[k] = 0.0f;
    if (in->force == NULL || r->cfg.gain == 0.0f) return;
    for (k = 0; k < n; ++k) { /* link k + 1: tail joint k - 1, head joint k (0-based) */
        const float f = in->force[k], d = in->side[k];
        float s = in->pos != NULL ? clampf(in->pos[k], l) : 0.0f, c, w;
        if (d == 0.0f || !(f > 0.0f)) continue;
        c = d * (f < r->cfg.f_sat ? f / r->cfg.f_sat : 1.0f);
        w = 0.5f * (1.0f + s / l); /* head joint's share */
        if (k >= 1u) q[k - 1u] -= r->cfg.gain * c * (1.0f - w);
        if (k + 1u < n) q[k] -= r->cfg.gain * c * w;
    }
}

/* u_{j}(t - D) from joint j's delay line, the newest sample `since` ticks old. */
static float delayed(const snake_rfx_t *r, const float *ring, uint32_t since, uint16_t head)
{
    const float x = (r->delay - (float)since) / (float)r->every;
    float i0f, fr;
    uint32_t i0;
    if (!(x > 0.0f)) return ring[head];
    i0f = floorf(x);
    if (i0f >= (float)(SNAKE_RFX_RING - 1u)) {
        return ring[(head + 1u) % SNAKE_RFX_RING]; /* the oldest */
    }
    i0 = (uint32_t)i0f;
    fr = x - i0f;
    return (1.0f - fr) * ring[(head + SNAKE_RFX_RING - i0) % SNAKE_RFX_RING] +
           fr * ring[(head + SNAKE_RFX_RING - i0 - 1u) % SNAKE_RFX_RING];
}

static float heading_offset(const snake_rfx_config_t *c, float theta_bar, float theta_ref)
{
    const float e = theta_ref - theta_bar;
    const float w = atan2f(sinf(e), cosf(e));
    return clampf(-c->k_heading * w, c->max_offset);
}

/* What travels from joint j: the reference it was given or the angle it took. */
static float travelling(const snake_rfx_config_t *c, float phi, float ref)
{
    return clampf(c->follow * phi + (1.0f - c->follow) * ref, RFX_PI);
}

snake_status_t snake_rfx_step(snake_rfx_t *r, const snake_rfx_sense_t *in, float *phi_ref,
                              uint16_t nj)
{
    float rn[SNAKE_MAX_JOINTS], out[SNAKE_MAX_JOINTS], ring[SNAKE_RFX_RING], u, phase, alpha;
    uint32_t since;
    uint16_t head, j, k, h;
    int push;
    snake_status_t st;
    /* 1. Checks: nothing changes before all pass. */
    if (r == NULL || in == NULL || phi_ref == NULL) return SNAKE_E_NULL;
    if (r->cfg.n_links < 2u || r->cfg.n_links > SNAKE_MAX_LINKS || r->head >= SNAKE_RFX_RING)
        return SNAKE_E_RANGE; /* corrupted behind the API: what the step indexes with */
    st = check_sense(r, in, nj);
    if (st != SNAKE_OK) return st;
    h = (uint16_t)(nj - 1u);
    /* 2. The reflex targets, low-passed (in place). */
    reflex_targets(r, in, rn);
    alpha = r->cfg.dt / (r->cfg.tau_f + r->cfg.dt);
    for (j = 0; j < nj; ++j) rn[j] = r->rfx[j] + alpha * (rn[j] - r->rfx[j]);
    /* 3. The delay line's bookkeeping: sample u_j this tick? */
    since = r->since + 1u;
    push = since >= r->every;
    if (push) since = 0u;
    head = push ? (uint16_t)((r->head + 1u) % SNAKE_RFX_RING) : r->head;
    /* 4. The head's wave, then tail-ward: each joint the delayed value of its
     * head-ward neighbour (this tick's sample u included), plus its reflex. */
    phase = fmodf(r->phase + r->cfg.omega * r->cfg.dt, RFX_TWO_PI);
    if (phase < 0.0f) phase = 0.0f;
    out[h] = clampf(r->cfg.amp * sinf(phase) +
                        heading_offset(&r->cfg, in->theta_bar, in->theta_ref) + rn[h],
                    r->cfg.joint_limit);
    for (j = h; j-- > 0u;) {
        u = travelling(&r->cfg, in->phi[j + 1u], out[j + 1u]);
        for (k = 0; k < SNAKE_RFX_RING; ++k) ring[k] = r->ring[j + 1u][k];
        if (push) ring[head] = u;
        out[j] = clampf(delayed(r, ring, since, head) + rn[j], r->cfg.joint_limit);
    }
    /* 5. Commit. */
    for (j = 0; j < nj; ++j) {
        if (push) r->ring[j][head] = travelling(&r->cfg, in->phi[j], out[j]);
        r->ref[j] = out[j];
        r->rfx[j] = rn[j];
        phi_ref[j] = out[j];
    }
    r->phase = phase;
    r->since = since;
    r->head = head;
    return SNAKE_OK;
}
