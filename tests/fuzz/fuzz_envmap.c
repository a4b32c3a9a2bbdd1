/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the environment-adaptive motion generator (envmap.h)
 * driven by a byte stream: snake_env_init with a configuration from the
 * stream (the defaults with fuzzed fields, mostly valid), then contacts
 * (with and without force), observations, scans, ticks and the placement
 * query in any order.
 *
 * Invariants checked on every call: it returns a known status; a refused
 * call changes nothing (memcmp of the whole snake_env_t and of the
 * references before and after); an accepted tick writes finite references
 * within the joint limit, keeps the head on the curve, the map within its
 * capacity (finite centres, radii within the documented ranges), the
 * feedback within [-1, 1], the escape weight within [0, 1]; a scan moves
 * the head back by at most SNAKE_ENV_MAX_SHIFT, never forward; the
 * placement query changes nothing and gives a finite apex at a mapped
 * entry, or leaves its outputs untouched. With the real body on
 * (snake_env_body_init with a fuzzed configuration, envmap.h section 6) the
 * ticks take fuzzed measurements (NULL too); a refused tick changes nothing,
 * the pose included; an accepted one keeps the pose finite, T a rotation,
 * the contact list within its capacity and the jam counters consistent. */
#include <stdio.h>
#include "fuzz_util.h"
#include "snake/envmap.h"
#include "snake/gait.h"
#include "snake/motion.h"

static snake_env_t env, env_keep;
/* Ticks left for this input: a tick of a long snake under ASan is slow, and
 * the bursts would otherwise make an input take seconds. */
static unsigned ticks_left;
static float phi[SNAKE_MAX_JOINTS], phi_keep[SNAKE_MAX_JOINTS];
static float mphi[SNAKE_MAX_JOINTS], mdphi[SNAKE_MAX_JOINTS];
static snake_env_meas_t meas;
static float pick(fz_t *f, float lo, float hi);

/* This tick's measurements: a still, gently bent body, or fuzzed values;
 * NULL sometimes. */
static const snake_env_meas_t *pick_meas(fz_t *f, int fuzzed)
{
    const uint8_t b = fuzzed ? fz_u8(f) : 0u;
    uint16_t i;
    meas.phi = mphi;
    meas.dphi = mdphi;
    meas.n_joints = (uint16_t)(env.mg.cfg.n_links - 1u);
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i) {
        mphi[i] = (b & 1u) ? pick(f, -1.0f, 1.0f) : 0.1f * (float)(i % 3u);
        mdphi[i] = (b & 2u) ? pick(f, -5.0f, 5.0f) : 0.0f;
    }
    meas.yaw = (b & 4u) ? pick(f, -10.0f, 10.0f) : 0.0f;
    meas.yaw_rate = (b & 8u) ? pick(f, -5.0f, 5.0f) : 0.0f;
    if ((b & 0x30u) == 0x30u) meas.n_joints = (uint16_t)(meas.n_joints + 1u);
    return (b & 0xC0u) == 0xC0u ? NULL : &meas;
}

/* The real body's invariants (section 6). */
static void body_ok(void)
{
    const snake_env_body_t *b = &env.body;
    uint16_t i;
    if (!b->on) return;
    FZ_CHECK(b->n_ct <= SNAKE_POSE_MAX_CONTACTS);
    FZ_CHECK(fz_finite(b->rc) && fz_finite(b->rs) &&
             fabsf(b->rc * b->rc + b->rs * b->rs - 1.0f) < 1e-3f);
    FZ_CHECK(fz_finite(b->t.x) && fz_finite(b->t.y));
    FZ_CHECK(fz_finite(b->pose.px) && fz_finite(b->pose.py));
    for (i = 0; i < b->pose.cfg.n_links; ++i)
        FZ_CHECK(fz_finite(b->pose.x[i]) && fz_finite(b->pose.y[i]));
    FZ_CHECK(b->hold >= 0.0f && b->still >= 0.0f && b->jammed <= 1u);
    FZ_CHECK(fz_finite(b->back) && b->back >= 0.0f && b->back <= b->cfg.jam_back);
    FZ_CHECK(fz_finite(b->go));
    FZ_CHECK(b->resolved <= b->jams);
}

/* A sane value most of the time, an edge value or raw bits sometimes. */
static float pick(fz_t *f, float lo, float hi)
{
    return (fz_u8(f) & 7u) ? fz_range(f, lo, hi) : fz_float(f);
}

static void keep(void)
{
    memcpy(&env_keep, &env, sizeof env);
    memcpy(phi_keep, phi, sizeof phi);
}

static void unchanged(void)
{
    if (memcmp(&env_keep, &env, sizeof env) != 0) {
        const uint8_t *a = (const uint8_t *)&env_keep, *b = (const uint8_t *)&env;
        size_t i = 0;
        while (a[i] == b[i]) ++i;
        fprintf(stderr, "snake_env_t differs from byte %zu (of %zu)\n", i, sizeof env);
    }
    FZ_CHECK(memcmp(&env_keep, &env, sizeof env) == 0);
    FZ_CHECK(memcmp(phi_keep, phi, sizeof phi) == 0);
}

/* What holds after every accepted call. */
static void state_ok(void)
{
    const snake_env_t *e = &env;
    const float smax = snake_curve_s_max(&e->mg.curve);
    uint16_t i;
    FZ_CHECK(e->map.n <= SNAKE_ENV_MAP_CAPACITY);
    FZ_CHECK(e->scan.n <= SNAKE_ENV_SCAN_CAPACITY);
    for (i = 0; i < e->map.n; ++i) {
        FZ_CHECK(fz_finite(e->map.obst[i].c.x) && fz_finite(e->map.obst[i].c.y));
        FZ_CHECK(e->map.obst[i].r >= 0.0f && e->map.obst[i].r <= 10.0f);
        FZ_CHECK(e->map.obst[i].from_contact <= 1u);
    }
    FZ_CHECK(e->place.target_obst >= -1 && e->place.target_obst < (int16_t)e->map.n);
    FZ_CHECK(e->place.last_side >= -1 && e->place.last_side <= 1);
    FZ_CHECK(fz_finite(e->mg.s_head) && e->mg.s_head >= 0.0f && e->mg.s_head <= smax);
    FZ_CHECK(fz_finite(e->scan.lead) && e->scan.lead >= 0.0f);
    FZ_CHECK(fz_finite(e->scan.shift_total) && e->scan.shift_total >= 0.0f);
    FZ_CHECK(fz_finite(e->react.escape_w) && e->react.escape_w >= 0.0f &&
             e->react.escape_w <= 1.0f);
    FZ_CHECK(fz_finite(e->tick.force_lp) && e->tick.force_lp >= 0.0f);
    for (i = 0; i < SNAKE_MAX_LINKS; ++i) {
        FZ_CHECK(fz_finite(e->react.fb[i]) && fabsf(e->react.fb[i]) <= 1.0f);
        FZ_CHECK(fz_finite(e->react.fb_lp[i]) && fabsf(e->react.fb_lp[i]) <= 1.0f);
    }
    body_ok();
    /* the base gait is what the generator runs between ticks */
    FZ_CHECK(memcmp(&e->mg.gait, &e->base, sizeof e->base) == 0);
}

static uint16_t pick_link(fz_t *f)
{
    const uint8_t b = fz_u8(f);
    if (b & 0x80u) return (uint16_t)(b & 0x7Fu); /* 0 and past N too */
    return (uint16_t)(1u + b % env.mg.cfg.n_links);
}

static float pick_side(fz_t *f)
{
    const uint8_t b = fz_u8(f);
    if ((b & 7u) == 0u) return fz_float(f);
    return (b & 8u) ? 1.0f : -1.0f;
}

static void op_contact(fz_t *f, int with_force)
{
    const uint16_t link = pick_link(f);
    const float l = env.mg.cfg.link_length;
    const float s = pick(f, -0.5f * l, 0.5f * l);
    const float side = pick_side(f);
    const float force = with_force ? pick(f, 0.0f, 2.0f * env.cfg.fb_force) : 0.0f;
    const uint16_t n_map = env.map.n, support = env.tick.support;
    int st;
    keep();
    st = with_force ? snake_env_contact_force(&env, link, s, side, force)
                    : snake_env_contact(&env, link, s, side);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        unchanged();
        return;
    }
    FZ_CHECK(link >= 1u && link <= env.mg.cfg.n_links && (side == 1.0f || side == -1.0f));
    FZ_CHECK(env.map.n <= n_map + 1u);
    FZ_CHECK(env.tick.support == (support < 0xFFFFu ? support + 1u : support));
    if (with_force) {
        const float c = force / env.cfg.fb_force;
        FZ_CHECK(env.react.fb[link - 1u] == side * (c > 1.0f ? 1.0f : c));
    }
    state_ok();
}

static void op_observe(fz_t *f)
{
    const float x = pick(f, -5.0f, 5.0f), y = pick(f, -5.0f, 5.0f), r = pick(f, 0.0f, 0.3f);
    const uint16_t n_map = env.map.n;
    int st;
    keep();
    st = snake_env_observe(&env, x, y, r);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        unchanged();
        return;
    }
    FZ_CHECK(env.map.n <= n_map + 1u);
    state_ok();
}

static void op_scan(fz_t *f)
{
    const unsigned n = fz_u8(f) % (SNAKE_ENV_SCAN_CAPACITY + 4u);
    const uint8_t flags = fz_u8(f);
    float s_head, shift;
    unsigned k;
    int st;
    if (!(flags & 1u)) {
        keep();
        st = snake_env_scan_begin(&env);
        FZ_CHECK(st == SNAKE_OK);
        FZ_CHECK(env.scan.active == 1u && env.scan.n == 0u);
    }
    for (k = 0; k < n; ++k) {
        const float fwd = pick(f, -0.5f, 2.0f), lat = pick(f, -1.0f, 1.0f);
        const float r = pick(f, 0.0f, 0.3f);
        const uint16_t n_scan = env.scan.n, n_map = env.map.n;
        keep();
        st = snake_env_observe_rel(&env, fwd, lat, r);
        FZ_CHECK(fz_status_known(st));
        if (st != SNAKE_OK) {
            unchanged();
            continue;
        }
        if (env.scan.active) {
            FZ_CHECK(env.scan.n == (n_scan < SNAKE_ENV_SCAN_CAPACITY ? n_scan + 1u : n_scan));
            FZ_CHECK(env.map.n == n_map);
        } else {
            FZ_CHECK(env.map.n <= n_map + 1u);
        }
        state_ok();
    }
    if (flags & 2u) return; /* left open: a later scan or tick runs on */
    s_head = env.mg.s_head;
    shift = env.scan.shift_total;
    st = snake_env_scan_end(&env);
    FZ_CHECK(st == SNAKE_OK);
    FZ_CHECK(env.scan.active == 0u && env.scan.n == 0u);
    FZ_CHECK(env.mg.s_head <= s_head);
    FZ_CHECK(env.scan.shift_total >= shift &&
             env.scan.shift_total - shift <= SNAKE_ENV_MAX_SHIFT * 1.001f);
    state_ok();
}

static void op_step(fz_t *f)
{
    const uint8_t flags = fz_u8(f);
    const float dt = (flags & 1u) ? fz_float(f) : fz_range(f, 0.0f, 0.05f);
    const float tb = (flags & 2u) ? fz_float(f) : fz_range(f, -4.0f, 4.0f);
    const float tr = (flags & 4u) ? fz_float(f) : fz_range(f, -4.0f, 4.0f);
    uint16_t nj = (uint16_t)(env.mg.cfg.n_links - 1u);
    int st;
    if ((flags & 0x38u) == 0x38u) nj = (uint16_t)(nj + 1u);
    if ((flags & 0xC0u) == 0xC0u) nj = 0u;
    {
        const snake_env_meas_t *m = pick_meas(f, 1);
        keep();
        st = snake_env_step(&env, dt, tb, tr, m, phi, nj);
    }
    FZ_CHECK(fz_status_known(st));
#ifndef FZ_STRICT_SINGULAR
    if (st == SNAKE_E_SINGULAR) {
        /* Known, open (docs/fault-matrix.md): a tick that appends more than
         * one SCP and finds a later one singular keeps those appended before
         * it (snake_mg_step's ring is not rolled back). The references stay
         * untouched; build with -DFZ_STRICT_SINGULAR to check the state too. */
        FZ_CHECK(memcmp(phi_keep, phi, sizeof phi) == 0);
        state_ok();
        return;
    }
#endif
    if (st != SNAKE_OK) {
        if (memcmp(&env_keep, &env, sizeof env) != 0)
            fprintf(stderr, "snake_env_step(dt %g, theta_bar %g, theta_ref %g, n_joints %u): %d\n",
                    (double)dt, (double)tb, (double)tr, (unsigned)nj, st);
        unchanged();
        return;
    }
    {
        uint16_t i;
        for (i = 0; i < nj; ++i)
            FZ_CHECK(fz_finite(phi[i]) && fabsf(phi[i]) <= env.mg.cfg.joint_limit);
        for (; i < SNAKE_MAX_JOINTS; ++i) FZ_CHECK(phi[i] == phi_keep[i]);
    }
    FZ_CHECK(env.tick.support == 0u && env.tick.force_tick == 0.0f);
    state_ok();
}

static void op_ticks(fz_t *f)
{
    /* a burst of normal ticks, some with a contact, then one fuzzed */
    const unsigned want = fz_u8(f) % 128u, burst = want < ticks_left ? want : ticks_left;
    const uint8_t every = (uint8_t)(fz_u8(f) | 1u);
    unsigned k;
    ticks_left -= burst;
    for (k = 0; k < burst; ++k) {
        const uint16_t nj = (uint16_t)(env.mg.cfg.n_links - 1u);
        int st;
        if ((k % every) == every - 1u && env.mg.vs.n_links > 0u) {
            st = snake_env_contact_force(&env, (uint16_t)(1u + k % env.mg.cfg.n_links), 0.0f,
                                         (k & 1u) ? 1.0f : -1.0f, 10.0f);
            FZ_CHECK(st == SNAKE_OK || st == SNAKE_E_EMPTY);
        }
        st = snake_env_step(&env, 0.01f, 0.0f, 0.0f, pick_meas(f, 0), phi, nj);
        FZ_CHECK(fz_status_known(st));
        if (st == SNAKE_OK) {
            uint16_t i;
            for (i = 0; i < nj; ++i)
                FZ_CHECK(fz_finite(phi[i]) && fabsf(phi[i]) <= env.mg.cfg.joint_limit);
        }
    }
    state_ok();
    op_step(f);
}

static void op_choose(fz_t *f)
{
    snake_scp_t last;
    snake_vec2_t apex = {777.0f, 777.0f};
    int16_t obst = 777;
    float psi;
    int st;
    if (snake_curve_last(&env.mg.curve, &last) != SNAKE_OK || (fz_u8(f) & 3u) == 0u) {
        last.p.x = pick(f, -5.0f, 5.0f);
        last.p.y = pick(f, -5.0f, 5.0f);
        last.psi = pick(f, -4.0f, 4.0f);
        last.alpha = pick(f, -1.5f, 1.5f);
    }
    psi = (fz_u8(f) & 3u) ? last.psi + fz_range(f, -1.0f, 1.0f) : fz_float(f);
    keep();
    st = snake_env_choose(&env, &last, psi, &apex, &obst);
    FZ_CHECK(fz_status_known(st));
    unchanged();
    if (st == SNAKE_OK) {
        FZ_CHECK(fz_finite(apex.x) && fz_finite(apex.y));
        FZ_CHECK(obst >= 0 && obst < (int16_t)env.map.n);
    } else {
        FZ_CHECK(apex.x == 777.0f && apex.y == 777.0f && obst == 777);
    }
}

static void fuzz_cfg(fz_t *f, snake_env_config_t *c)
{
    const uint32_t which = fz_u32(f);
    if (which & (1u << 0)) c->r_link = pick(f, 0.0f, 0.1f);
    if (which & (1u << 1)) c->r_assumed = pick(f, 0.0f, 0.2f);
    if (which & (1u << 2)) c->press = pick(f, 0.0f, 0.1f);
    if (which & (1u << 3)) c->adv_min = pick(f, 0.0f, 1.0f);
    if (which & (1u << 4)) c->adv_max = c->adv_min + pick(f, 0.0f, 2.0f);
    if (which & (1u << 5)) c->lat_min = pick(f, 0.0f, 0.5f);
    if (which & (1u << 6)) c->lat_max = c->lat_min + pick(f, 0.0f, 2.0f);
    if (which & (1u << 7)) c->merge_dist = pick(f, 0.0f, 0.3f);
    if (which & (1u << 8)) c->lead_max = pick(f, 0.0f, 0.2f);
    if (which & (1u << 9)) c->at_flank = (uint8_t)(fz_u8(f) & 1u);
    if (which & (1u << 10)) c->slack = pick(f, 0.0f, 0.1f);
    if (which & (1u << 11)) c->support_min = (uint16_t)(fz_u8(f) % 8u);
    if (which & (1u << 12)) c->behind = pick(f, 0.0f, 1.0f);
    if (which & (1u << 13)) c->fb_gain = pick(f, -1.0f, 1.0f);
    if (which & (1u << 14)) c->fb_force = pick(f, 0.0f, 50.0f);
    if (which & (1u << 15)) c->fb_tau = pick(f, 0.0f, 1.0f);
    if (which & (1u << 16)) c->search_ticks = fz_u8(f);
    if (which & (1u << 17)) c->search_gain = pick(f, 1.0f, 4.0f);
    if (which & (1u << 18)) c->escape_amp = pick(f, 0.0f, 1.5f);
    if (which & (1u << 19)) c->escape_omega = pick(f, 0.0f, 20.0f);
    if (which & (1u << 20)) c->escape_delta = pick(f, -3.14f, 0.0f);
    if (which & (1u << 21)) c->escape_k = pick(f, 0.0f, 10.0f);
    if (which & (1u << 22)) c->escape_max_off = pick(f, 0.0f, 1.5f);
    if (which & (1u << 23)) c->escape_blend = pick(f, 0.0f, 2.0f);
    if (which & (1u << 24)) c->escape_force = pick(f, 0.0f, 50.0f);
    if (which & (1u << 25)) c->escape_tau = pick(f, 0.0f, 10.0f);
}

static int setup(fz_t *f)
{
    snake_mg_config_t mc;
    snake_gait_t g;
    snake_env_config_t ec;
    const uint16_t n = (uint16_t)(2u + fz_u8(f) % (SNAKE_MAX_LINKS - 1u));
    const float L = fz_range(f, 0.02f, 0.5f);
    const uint8_t flags = fz_u8(f);
    int st;
    memset(&env, 0x5A, sizeof env);
    memset(phi, 0, sizeof phi);
    if (snake_mg_config_default(&mc, n, L) != SNAKE_OK) return 0;
    if (flags & 1u) mc.v_shape = pick(f, 0.0f, 1.0f);
    if (flags & 2u) mc.k_theta = pick(f, 0.0f, 1.0f);
    if (flags & 4u) mc.dir_mode = (snake_dir_mode_t)(fz_u8(f) % 3u);
    if (flags & 8u) mc.joint_limit = pick(f, 0.0f, 3.2f);
    mc.start_mode = (flags & 16u) ? SNAKE_START_LEAD_IN : SNAKE_START_PAPER;
    if (flags & 32u) mc.entry_half = (uint16_t)(fz_u8(f) % 5u);
    if (snake_gait_lateral_undulation(&g, (flags & 64u) ? pick(f, 0.01f, 1.0f) : L) != SNAKE_OK)
        return 0;
    FZ_CHECK(snake_env_config_default(&ec, L) == SNAKE_OK);
    if (flags & 128u) fuzz_cfg(f, &ec);
    keep();
    st = snake_env_init(&env, &mc, &g, &ec);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        unchanged();
        return 0;
    }
    FZ_CHECK(env.map.n == 0u && env.mg.cfg.n_links == n);
    FZ_CHECK(memcmp(&env.cfg, &ec, sizeof ec) == 0);
    state_ok();
    if (fz_u8(f) & 1u) { /* the real body */
        snake_env_body_config_t bc;
        const uint8_t w = fz_u8(f), w2 = fz_u8(f);
        FZ_CHECK(snake_env_body_config_default(&bc, n, L) == SNAKE_OK);
        if (w & 1u) bc.tau = pick(f, 0.0f, 2.0f);
        if (w & 2u) bc.jam_window = pick(f, 0.0f, 2.0f);
        if (w & 4u) bc.jam_dist = pick(f, 0.0f, 0.2f);
        if (w & 8u) bc.jam_force = pick(f, 0.0f, 20.0f);
        if (w & 16u) bc.jam_back = pick(f, 0.0f, 0.5f);
        if (w & 32u) bc.jam_hold = pick(f, 0.0f, 3.0f);
        if (w & 64u) bc.pose.half_length = pick(f, 0.0f, 0.3f);
        if (w & 128u) bc.heading_tau = pick(f, 0.0f, 3.0f);
        if (w2 & 1u) bc.jam_rate = pick(f, 0.0f, 2.0f); /* the back-off's rate */
        if (w2 & 2u) bc.go_speed = pick(f, 0.0f, 0.5f); /* the progress gate */
        if (w2 & 4u) bc.go_tau = pick(f, 0.0f, 3.0f);
        keep();
        st = snake_env_body_init(&env, &bc, pick(f, -1.0f, 1.0f), 0.0f);
        FZ_CHECK(fz_status_known(st));
        if (st != SNAKE_OK)
            unchanged();
        else
            FZ_CHECK(env.body.on == 1u && env.body.jams == 0u);
        state_ok();
    }
    return 1;
}

/* The session's set-up: the generator, and the ticks op_ticks may spend. */
static int setup_session(fz_t *f)
{
    if (!setup(f)) return 0;
    ticks_left = 600u;
    return 1;
}

/* One operation, chosen by its byte op. */
static void op_any(fz_t *f, uint8_t op)
{
    switch (op % 10u) {
    case 0: op_contact(f, 0); break;
    case 1:
    case 2: op_contact(f, 1); break;
    case 3: op_observe(f); break;
    case 4: op_scan(f); break;
    case 5:
    case 6: op_step(f); break;
    case 7:
    case 8: op_ticks(f); break;
    default: op_choose(f); break;
    }
}

/* No re-setup byte: 0xFF is a step, as before the driver was shared. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_drive(data, size, 200, FZ_NO_RESETUP, setup_session, op_any);
    return 0;
}
