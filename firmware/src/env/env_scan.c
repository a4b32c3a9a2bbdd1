/* SPDX-License-Identifier: MIT
 * env_scan.c - range readings into the map of the environment-adaptive
 * generator, and the registration of the virtual head (envmap.h section 2).
 */
#include "env_internal.h"

#include <stddef.h>

snake_status_t snake_env_scan_begin(snake_env_t *e)
{
    if (e == NULL) return SNAKE_E_NULL;
    e->scan.active = 1u;
    e->scan.n = 0u;
    return SNAKE_OK;
}

snake_status_t snake_env_observe_rel(snake_env_t *e, float fwd, float lat, float r)
{
    snake_env_scan_t *sc;
    const snake_vsnake_t *vs;
    snake_vec2_t h, f, c;
    if (e == NULL) return SNAKE_E_NULL;
    if (!fw_finite(fwd) || !fw_finite(lat) || !fw_finite(r)) return SNAKE_E_NONFINITE;
    if (r < 0.0f || r > 10.0f || fabsf(fwd) > 100.0f || fabsf(lat) > 100.0f) return SNAKE_E_RANGE;
    if (env_state_check(e) != SNAKE_OK) return SNAKE_E_RANGE;
    vs = &e->mg.vs;
    if (vs->n_links == 0u) return SNAKE_E_EMPTY;
    env_map_sync(e);
    sc = &e->scan;
    env_body_head(e, &h, &f); /* the estimated head, or the virtual one */
    if (sc->active && sc->n > 0u) {
        f = sc->f; /* the head does not move within a scan: its frame once */
    } else {
        sc->f = f;
    }
    c = fw_v2(h.x + fwd * f.x - lat * f.y, h.y + fwd * f.y + lat * f.x);
    if (!sc->active) {
        env_map_insert(e, c, r, 0u);
    } else if (sc->n < SNAKE_ENV_SCAN_CAPACITY) {
        sc->obs[sc->n].c = c;
        sc->obs[sc->n].r = r;
        sc->obs[sc->n].from_contact = 0u;
        sc->n++;
    }
    return SNAKE_OK;
}

/* The seen map entries (not felt) by ascending x, ties in index order:
 * ord[0 .. return). Insertion sort: the map holds at most 32. */
static uint16_t seen_by_x(const snake_env_map_t *m, uint16_t *ord)
{
    uint16_t n = 0u, j, k;
    for (j = 0; j < m->n; ++j) {
        if (m->obst[j].from_contact) continue;
        for (k = n; k > 0u && m->obst[ord[k - 1u]].c.x > m->obst[j].c.x; --k) ord[k] = ord[k - 1u];
        ord[k] = j;
        n++;
    }
    return n;
}

/* Matches the scan to the seen map entries (nearest within the gate, the
 * lowest index among equals): match[i] the entry of observation i or -1;
 * *d their mean offset. Returns the number matched. Only entries with
 * |q.x| < the gate can match (|q.x| >= the gate gives |q|^2 >= g2 >= best
 * in floats too: rounding is monotone), and since o.x - m.x is monotone in
 * m.x they are a run of the entries sorted by x: each observation scans
 * that run alone (a binary search finds its start). */
static int scan_match(const snake_env_t *e, int16_t *match, snake_vec2_t *d)
{
    const float g2 = SNAKE_ENV_MATCH_GATE * SNAKE_ENV_MATCH_GATE;
    const snake_env_scan_t *sc = &e->scan;
    const snake_env_map_t *m = &e->map;
    uint16_t ord[SNAKE_ENV_MAP_CAPACITY];
    const uint16_t ns = seen_by_x(m, ord);
    float sx = 0.0f, sy = 0.0f;
    int n = 0;
    uint16_t i;
    for (i = 0; i < sc->n; ++i) {
        const snake_vec2_t o = sc->obs[i].c;
        float best = g2;
        uint16_t lo = 0u, hi = ns, k;
        match[i] = -1;
        while (lo < hi) { /* the first entry with o.x - m.x < the gate */
            const uint16_t mid = (uint16_t)((lo + hi) / 2u);
            if (o.x - m->obst[ord[mid]].c.x >= SNAKE_ENV_MATCH_GATE)
                lo = (uint16_t)(mid + 1u);
            else
                hi = mid;
        }
        for (k = lo; k < ns; ++k) {
            const uint16_t j = ord[k];
            const snake_vec2_t q = fw_sub(o, m->obst[j].c);
            float dd;
            if (q.x <= -SNAKE_ENV_MATCH_GATE) break; /* this and every later: |q.x| >= the gate */
            dd = fw_dot(q, q);
            if (dd < best || (match[i] >= 0 && dd == best && (int16_t)j < match[i])) {
                best = dd;
                match[i] = (int16_t)j;
            }
        }
        if (match[i] >= 0) {
            sx += o.x - m->obst[match[i]].c.x;
            sy += o.y - m->obst[match[i]].c.y;
            n++;
        }
    }
    *d = n > 0 ? fw_v2(sx / (float)n, sy / (float)n) : fw_v2(0.0f, 0.0f);
    return n;
}

/* Moves the head back along the curve by `arc` metres (or forward for a
 * negative arc), keeping s_head in [0, s_max]; returns the metres moved. */
float env_scan_move_head(snake_env_t *e, float arc)
{
    snake_vec2_t dS;
    float sp, s;
    const float smax = snake_curve_s_max(&e->mg.curve);
    if (e->mg.curve.count < 2u || snake_curve_deriv(&e->mg.curve, e->mg.s_head, &dS) != SNAKE_OK)
        return 0.0f;
    sp = fw_norm(dS);
    if (!(sp > 1e-6f)) return 0.0f;
    s = e->mg.s_head - arc / sp;
    if (s < 0.0f) s = 0.0f;
    if (s > smax) s = smax;
    arc = (e->mg.s_head - s) * sp;
    e->mg.s_head = s;
    return arc;
}

/* The registration (envmap.h): the lead from the mean offset d of the
 * matched observations, the head moved back past lead_max; *t := the
 * curve's unit tangent at the head. Returns the metres moved. */
static float register_head(snake_env_t *e, snake_vec2_t d, snake_vec2_t *t)
{
    snake_env_scan_t *sc = &e->scan;
    snake_vec2_t dS;
    float moved = 0.0f, sp;
    if (e->mg.curve.count < 2u || snake_curve_deriv(&e->mg.curve, e->mg.s_head, &dS) != SNAKE_OK ||
        !(fw_dot(dS, dS) > 0.0f)) {
        return 0.0f;
    }
    sp = fw_norm(dS);
    *t = fw_v2(dS.x / sp, dS.y / sp);
    /* registration only while the body has something to push on: a robot
     * that is not yet held must let its shape run ahead to find support */
    sc->lead = e->tick.support >= e->cfg.support_min ? sc->lead + fw_dot(d, *t) : 0.0f;
    if (sc->lead > e->cfg.lead_max) {
        float excess = sc->lead - e->cfg.lead_max;
        if (excess > SNAKE_ENV_MAX_SHIFT) excess = SNAKE_ENV_MAX_SHIFT;
        moved = env_scan_move_head(e, excess);
        sc->lead -= moved;
        sc->shift_total += moved;
    }
    if (sc->lead < 0.0f) sc->lead = 0.0f;
    return moved;
}

snake_status_t snake_env_scan_end(snake_env_t *e)
{
    int16_t match[SNAKE_ENV_SCAN_CAPACITY];
    env_evict_t ev; /* one run of inserts (env_internal.h) */
    snake_env_scan_t *sc;
    snake_vec2_t d, t = fw_v2(1.0f, 0.0f);
    float moved = 0.0f;
    uint16_t i;
    if (e == NULL) return SNAKE_E_NULL;
    if (env_state_check(e) != SNAKE_OK) return SNAKE_E_RANGE;
    sc = &e->scan;
    if (!sc->active) return SNAKE_OK;
    sc->active = 0u;
    if (scan_match(e, match, &d) > 0) moved = register_head(e, d, &t);
    ev.valid = 0u;
    for (i = 0; i < sc->n; ++i) { /* the map takes the corrected scan */
        const snake_vec2_t c = fw_v2(sc->obs[i].c.x - moved * t.x, sc->obs[i].c.y - moved * t.y);
        if (match[i] >= 0) {
            e->map.obst[match[i]].c = c;
            e->map.obst[match[i]].r = sc->obs[i].r;
            env_map_run_moved(e, &ev, (uint16_t)match[i]);
        } else {
            env_map_insert_run(e, c, sc->obs[i].r, 0u, &ev);
        }
    }
    sc->n = 0u;
    return SNAKE_OK;
}
